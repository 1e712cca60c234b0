#pragma once

#include <cstdint>
#include <string>

#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/core/common/pose2d.h"
#include "uav_mdp_nav/core/common/random.h"
#include "uav_mdp_nav/core/motion/unicycle_model.h"

namespace uav_mdp_nav
{
namespace core
{
/// Settings of the kinematic stand-in for the Bebop2.
struct SimulatorParams
{
  Pose2D initial_pose;
  MotionNoiseParams noise;
  /// Noise added to each velocity reading (the Bebop's optical flow), on top of the motion noise.
  double reading_noise_linear_mps = 0.02;
  double reading_noise_angular_radps = 0.02;
  /// A command older than this is replaced by zero velocity (the link to the ground station dropped).
  double command_timeout_s = 0.5;
  std::uint64_t seed = 1;

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const;
};

/// The declaration of SimulatorParams' fields (common/param_fields.h): the keys of config/unicycle_sim.yaml.
template <typename Visitor>
void visitFields(SimulatorParams& p, Visitor& v)
{
  v.field(param("initial_x", "m", "initial pose in the map frame"), p.initial_pose.x);
  v.field(param("initial_y", "m", "initial pose in the map frame"), p.initial_pose.y);
  v.field(param("initial_theta", "rad", "initial heading"), p.initial_pose.theta);
  v.group("", p.noise);
  v.field(param("reading_noise_linear_mps", "m/s", "noise of each velocity reading on top of the motion noise")
              .nonNegative(),
          p.reading_noise_linear_mps);
  v.field(param("reading_noise_angular_radps", "rad/s", "the same for w").nonNegative(), p.reading_noise_angular_radps);
  v.field(param("cmd_vel_timeout_s", "s", "a command older than this is replaced by zero velocity").positive(),
          p.command_timeout_s);
  v.field(param("seed", "", "seed of the motion and reading noise"), p.seed);
}

/// A velocity reading: the mean velocity really flown since the previous reading, plus reading noise.
struct VelocityReading
{
  Velocity2D velocity;
  double period_s = 0.0;  ///< time the reading averages over
};

/// Integrates eq. 3 under the latest command; time is an argument (docs/style.md 2), so it runs at any speed.
class UnicycleSimulator
{
public:
  explicit UnicycleSimulator(const SimulatorParams& params);

  /// Latest command and the time it arrived. Non-finite commands must be rejected by the caller.
  void setCommand(const Velocity2D& command, double time_s);
  /// Replaces the command by zero velocity (an invalid command arrived).
  void stop(double time_s) { setCommand({}, time_s); }

  /// Advances the drone by dt under the command in effect at time_s.
  void step(double time_s, double dt);

  /// The command being flown at time_s: the latest one, or zero once it is older than command_timeout_s.
  Velocity2D commandInEffect(double time_s) const;
  bool commandTimedOut(double time_s) const;

  /// Takes the velocity reading accumulated since the previous call.
  VelocityReading takeVelocityReading();

  const Pose2D& pose() const { return pose_; }
  void resetPose(const Pose2D& pose) { pose_ = pose; }
  /// An obstacle stopped the last step's translation: the drone back at (x, y) with the step's heading (it still
  /// turns in place), the step's distance out of the next velocity reading (the drone did not move).
  void holdBack(double x, double y);

private:
  SimulatorParams params_;
  NoisyUnicycle motion_;
  RandomSource rng_;
  Pose2D pose_;
  Velocity2D command_;
  double command_time_s_ = -1e300;  // no command yet: zero velocity
  // Velocity-reading accumulator: distance and turn really flown, and the time they took.
  double flown_distance_m_ = 0.0;
  double flown_turn_rad_ = 0.0;
  double flown_time_s_ = 0.0;
  double last_step_distance_m_ = 0.0;
};

}  // namespace core
}  // namespace uav_mdp_nav
