#include "uav_mdp_nav/core/motion/unicycle_model.h"

#include "uav_mdp_nav/core/common/field_check.h"

namespace uav_mdp_nav
{
namespace core
{
std::string MotionNoiseParams::validate() const
{
  return checkFields("motion noise parameter", *this).error();
}

bool parseNoiseMode(const std::string& text, NoiseMode* mode)
{
  if (text == "per_step")
  {
    *mode = NoiseMode::PerStep;
    return true;
  }
  if (text == "per_rollout")
  {
    *mode = NoiseMode::PerRollout;
    return true;
  }
  return false;
}

const char* toString(NoiseMode mode)
{
  return mode == NoiseMode::PerStep ? "per_step" : "per_rollout";
}

namespace unicycle
{
Eigen::Matrix2d noiseCovariance(const MotionNoiseParams& params, const Velocity2D& command)
{
  const Velocity2D std_dev = noiseStd(params, command);
  Eigen::Matrix2d q = Eigen::Matrix2d::Zero();
  q(0, 0) = std_dev.linear * std_dev.linear;  // eq. 4
  q(1, 1) = std_dev.angular * std_dev.angular;
  return q;
}

Eigen::Matrix3d stateJacobian(const Pose2D& pose, const Velocity2D& velocity, double dt)
{
  return stateJacobian(headingTrig(pose), velocity, dt);
}

Eigen::Matrix3d stateJacobian(const HeadingTrig& trig, const Velocity2D& velocity, double dt)
{
  Eigen::Matrix3d a = Eigen::Matrix3d::Identity();
  a(0, 2) = -velocity.linear * dt * trig.sin;  // eq. 12, corrected sign
  a(1, 2) = velocity.linear * dt * trig.cos;
  return a;
}

Eigen::Matrix<double, 3, 2> inputJacobian(const Pose2D& pose, double dt)
{
  Eigen::Matrix<double, 3, 2> b = Eigen::Matrix<double, 3, 2>::Zero();
  b(0, 0) = dt * std::cos(pose.theta);
  b(1, 0) = dt * std::sin(pose.theta);
  b(2, 1) = dt;
  return b;
}

Eigen::Matrix<double, 3, 2> noiseJacobian(const Pose2D& pose, double dt)
{
  return noiseJacobian(headingTrig(pose), dt);
}

Eigen::Matrix<double, 3, 2> noiseJacobian(const HeadingTrig& trig, double dt)
{
  const double sqrt_dt = std::sqrt(dt);
  Eigen::Matrix<double, 3, 2> g = Eigen::Matrix<double, 3, 2>::Zero();
  g(0, 0) = sqrt_dt * trig.cos;
  g(1, 0) = sqrt_dt * trig.sin;
  g(2, 1) = sqrt_dt;
  return g;
}
}  // namespace unicycle

}  // namespace core
}  // namespace uav_mdp_nav
