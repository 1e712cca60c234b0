#include "uav_mdp_nav/core/motion/unicycle_simulator.h"

#include <cmath>
#include <sstream>

#include "uav_mdp_nav/core/common/field_check.h"

namespace uav_mdp_nav
{
namespace core
{
std::string SimulatorParams::validate() const
{
  return FieldCheck("simulator")
      .require(std::isfinite(initial_pose.x) && std::isfinite(initial_pose.y) && std::isfinite(initial_pose.theta),
               "'initial_pose' must be finite")
      .include(checkFields("simulator", *this).error())
      .error();
}

UnicycleSimulator::UnicycleSimulator(const SimulatorParams& params)
  : params_(params), motion_(params.noise), rng_(params.seed), pose_(params.initial_pose)
{
  motion_.startRollout(rng_);  // draws the per-rollout noise; unused in per-step mode
}

void UnicycleSimulator::setCommand(const Velocity2D& command, double time_s)
{
  command_ = command;
  command_time_s_ = time_s;
}

bool UnicycleSimulator::commandTimedOut(double time_s) const
{
  return time_s - command_time_s_ > params_.command_timeout_s;
}

Velocity2D UnicycleSimulator::commandInEffect(double time_s) const
{
  return commandTimedOut(time_s) ? Velocity2D{} : command_;
}

void UnicycleSimulator::step(double time_s, double dt)
{
  const Velocity2D actual = motion_.actualVelocity(commandInEffect(time_s), dt, rng_);
  pose_ = unicycle::propagate(pose_, actual, dt);  // eq. 3
  last_step_distance_m_ = actual.linear * dt;
  flown_distance_m_ += last_step_distance_m_;
  flown_turn_rad_ += actual.angular * dt;
  flown_time_s_ += dt;
}

void UnicycleSimulator::holdBack(double x, double y)
{
  pose_.x = x;
  pose_.y = y;
  flown_distance_m_ -= last_step_distance_m_;
  last_step_distance_m_ = 0.0;
}

VelocityReading UnicycleSimulator::takeVelocityReading()
{
  VelocityReading reading;
  reading.period_s = flown_time_s_;
  if (flown_time_s_ > 0.0)
  {
    reading.velocity.linear =
        flown_distance_m_ / flown_time_s_ + rng_.standardNormal() * params_.reading_noise_linear_mps;
    reading.velocity.angular =
        flown_turn_rad_ / flown_time_s_ + rng_.standardNormal() * params_.reading_noise_angular_radps;
  }
  flown_distance_m_ = flown_turn_rad_ = flown_time_s_ = 0.0;
  return reading;
}

}  // namespace core
}  // namespace uav_mdp_nav
