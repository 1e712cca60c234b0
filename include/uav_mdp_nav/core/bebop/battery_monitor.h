#pragma once

// The Bebop's battery as the bebop_autonomy driver reports it, and the one landing it asks for.
//
// The driver publishes bebop/states/common/CommonState/BatteryStateChanged (latched, on each change: percent,
// 0..100); msg/CommonCommonStateBatteryStateChanged.msg is that definition, vendored under its own name and fields.
// At or below land_battery_percent the adapter lands once; the Bebop's firmware lands by itself only when nearly
// empty.
#include <optional>
#include <string>

namespace uav_mdp_nav
{
namespace core
{
/// What one battery report asks for.
struct BatteryUpdate
{
  bool land = false;  ///< true once: the first report at or below the threshold
  std::string error;  ///< non-empty: the report was unusable (percent above 100), nothing changed
};

/// Watches the percentage against land_battery_percent. Time is an argument (docs/style.md 2).
class BatteryMonitor
{
public:
  /// land_battery_percent in [0, 100] (0: land only on an empty battery); throws std::invalid_argument otherwise.
  explicit BatteryMonitor(double land_battery_percent);

  BatteryUpdate update(int percent, double time_s);

  /// None before the first report.
  std::optional<int> percent() const { return percent_; }
  /// A report at or below the threshold has come (the landing was asked for).
  bool low() const { return low_; }
  /// Seconds since the last report (0 before the first).
  double ageS(double time_s) const { return percent_ ? time_s - last_report_s_ : 0.0; }
  double landBatteryPercent() const { return land_battery_percent_; }

private:
  double land_battery_percent_;
  std::optional<int> percent_;
  double last_report_s_ = 0.0;
  bool low_ = false;
};

}  // namespace core
}  // namespace uav_mdp_nav
