#pragma once

namespace uav_mdp_nav
{
namespace core
{
/// A planar pose in a world frame (REP-103: metres, radians, counter-clockwise from +x).
struct Pose2D
{
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

/// A unicycle velocity: forward speed and yaw rate (the paper's u = (V, w)).
struct Velocity2D
{
  double linear = 0.0;   ///< m/s along the heading
  double angular = 0.0;  ///< rad/s, counter-clockwise
};

}  // namespace core
}  // namespace uav_mdp_nav
