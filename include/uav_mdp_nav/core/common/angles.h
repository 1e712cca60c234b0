#pragma once

#include <cmath>

namespace uav_mdp_nav
{
namespace core
{
/// Wraps an angle to [-pi, pi). Every angle difference and innovation goes through this (eq. 5, errata E5).
inline double wrapAngle(double angle_rad)
{
  constexpr double kTwoPi = 2.0 * M_PI;
  if (angle_rad >= -M_PI && angle_rad < M_PI)
  {
    return angle_rad;  // the common case, without fmod
  }
  double wrapped = std::fmod(angle_rad + M_PI, kTwoPi);
  if (wrapped < 0.0)
  {
    wrapped += kTwoPi;
  }
  return wrapped - M_PI;
}

}  // namespace core
}  // namespace uav_mdp_nav
