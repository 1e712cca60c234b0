#pragma once

// A flight of the core simulator (motion/unicycle_simulator.h) at a known motion noise, sampled as the unicycle_sim
// node samples it: ground truth (pose and the command in effect) at ground_truth_rate_hz, velocity readings at
// odom_rate_hz, and the commands as they arrive. The noise fits are tested on it, directly and through a bag.
#include <cstdint>
#include <vector>

#include "uav_mdp_nav/core/learning/motion_noise_fit.h"
#include "uav_mdp_nav/core/motion/unicycle_simulator.h"

namespace uav_mdp_nav
{
namespace test
{
struct NoiseFlight
{
  std::vector<core::TruthSample> truth;
  std::vector<core::OdometryReading> odometry;
  std::vector<core::CommandRecord> commands;
};

struct NoiseFlightSettings
{
  core::MotionNoiseParams noise;
  double duration_s = 300.0;
  double sim_rate_hz = 100.0;  ///< config/unicycle_sim.yaml's rates
  double ground_truth_rate_hz = 50.0;
  double odom_rate_hz = 4.0;
  double command_rate_hz = 20.0;
  double segment_s = 2.0;  ///< a new (V, w) every this long, from a seeded draw
  std::uint64_t seed = 7;
};

/// Flies the settings' command profile: every segment_s a (V, w) from {0, 0.15, 0.3, 0.5} m/s x {0, +-0.2, +-0.6}
/// rad/s, sent at command_rate_hz.
inline NoiseFlight flyNoiseFlight(const NoiseFlightSettings& settings)
{
  core::SimulatorParams params;
  params.noise = settings.noise;
  params.seed = settings.seed;
  core::UnicycleSimulator simulator(params);
  core::RandomSource profile(settings.seed + 1000);
  const double speeds[] = {0.0, 0.15, 0.3, 0.5};
  const double turns[] = {0.0, 0.2, -0.2, 0.6, -0.6};
  NoiseFlight flight;
  const double dt = 1.0 / settings.sim_rate_hz;
  const long steps = static_cast<long>(settings.duration_s * settings.sim_rate_hz);
  const long truth_every = static_cast<long>(settings.sim_rate_hz / settings.ground_truth_rate_hz);
  const long odom_every = static_cast<long>(settings.sim_rate_hz / settings.odom_rate_hz);
  const long command_every = static_cast<long>(settings.sim_rate_hz / settings.command_rate_hz);
  const long segment_every = static_cast<long>(settings.segment_s * settings.sim_rate_hz);
  core::Velocity2D command;
  for (long k = 0; k < steps; ++k)
  {
    const double time_s = k * dt;
    if (k % segment_every == 0)
    {
      command = {speeds[static_cast<int>(profile.uniform01() * 4) % 4],
                 turns[static_cast<int>(profile.uniform01() * 5) % 5]};
    }
    if (k % command_every == 0)
    {
      simulator.setCommand(command, time_s);
      flight.commands.push_back({time_s, command});
    }
    simulator.step(time_s, dt);
    const double after_s = (k + 1) * dt;
    if ((k + 1) % truth_every == 0)
    {
      flight.truth.push_back({after_s, simulator.pose(), simulator.commandInEffect(after_s)});
    }
    if ((k + 1) % odom_every == 0)
    {
      flight.odometry.push_back({after_s, simulator.takeVelocityReading().velocity});
    }
  }
  return flight;
}

}  // namespace test
}  // namespace uav_mdp_nav
