#include "uav_mdp_nav/core/bebop/battery_monitor.h"

#include <cmath>
#include <stdexcept>

namespace uav_mdp_nav
{
namespace core
{
BatteryMonitor::BatteryMonitor(double land_battery_percent) : land_battery_percent_(land_battery_percent)
{
  if (!(land_battery_percent >= 0.0 && land_battery_percent <= 100.0))
  {
    throw std::invalid_argument("land_battery_percent must be in [0, 100], got " +
                                std::to_string(land_battery_percent));
  }
}

BatteryUpdate BatteryMonitor::update(int percent, double time_s)
{
  BatteryUpdate result;
  if (percent < 0 || percent > 100)
  {
    result.error = "battery percent " + std::to_string(percent) + " is outside [0, 100]";
    return result;
  }
  percent_ = percent;
  last_report_s_ = time_s;
  if (!low_ && percent <= land_battery_percent_)
  {
    low_ = true;
    result.land = true;
  }
  return result;
}

}  // namespace core
}  // namespace uav_mdp_nav
