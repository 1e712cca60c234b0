#pragma once

// Throttled logging on wall time. rosconsole's ROS_*_THROTTLE macros compare ros::Time::now() with "last hit + period"
// starting from 0, so on sim time they swallow every message of the first `period` seconds (a NaN in the first
// second of a test is never reported), and they follow the speed of sim time. These let the first message through
// and throttle on wall time.
#include <ros/console.h>
#include <ros/time.h>

namespace uav_mdp_nav
{
/// One call site's throttle: allow() is true for the first call and then at most once per period of wall time.
class WallLogThrottle
{
public:
  bool allow(double period_s)
  {
    const ros::WallTime now = ros::WallTime::now();
    if (has_hit_ && (now - last_hit_).toSec() < period_s)
    {
      return false;
    }
    has_hit_ = true;
    last_hit_ = now;
    return true;
  }

private:
  bool has_hit_ = false;
  ros::WallTime last_hit_;
};
}  // namespace uav_mdp_nav

#define UAV_LOG_WALL_THROTTLE(period_s, log_macro, ...)           \
  do                                                              \
  {                                                               \
    static ::uav_mdp_nav::WallLogThrottle uav_call_site_throttle; \
    if (uav_call_site_throttle.allow(period_s))                   \
    {                                                             \
      log_macro(__VA_ARGS__);                                     \
    }                                                             \
  } while (false)

#define UAV_ERROR_THROTTLE(period_s, ...) UAV_LOG_WALL_THROTTLE(period_s, ROS_ERROR, __VA_ARGS__)
#define UAV_WARN_THROTTLE(period_s, ...) UAV_LOG_WALL_THROTTLE(period_s, ROS_WARN, __VA_ARGS__)
