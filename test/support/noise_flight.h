#pragma once

// A flight of the core simulator (motion/unicycle_simulator.h) at a known motion noise, sampled as the unicycle_sim
// node samples it: ground truth (pose and the command in effect) at ground_truth_rate_hz, velocity readings at
// odom_rate_hz, and the commands as they arrive. The noise fits are tested on it, directly and through a bag.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <vector>

#include "uav_mdp_nav/core/learning/belief_smoother.h"
#include "uav_mdp_nav/core/learning/motion_noise_fit.h"
#include "uav_mdp_nav/core/localization/observation_model.h"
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
  std::vector<core::TruthSample> frames;  ///< the true pose at each camera frame (markerObservations)
};

struct NoiseFlightSettings
{
  core::MotionNoiseParams noise;
  double duration_s = 300.0;
  double sim_rate_hz = 100.0;  ///< config/unicycle_sim.yaml's rates
  double ground_truth_rate_hz = 50.0;
  double odom_rate_hz = 4.0;
  double command_rate_hz = 20.0;
  double camera_rate_hz = 15.0;
  double segment_s = 2.0;  ///< a new (V, w) every this long, from a seeded draw
  std::uint64_t seed = 7;
};

/// A motion noise clearly apart from the shipped one (eta 0.1, sigma 0.01): what a fit must tell it from.
inline core::MotionNoiseParams highMotionNoise()
{
  core::MotionNoiseParams noise;
  noise.eta_v = 0.2;
  noise.eta_w = 0.15;
  noise.sigma_v = 0.02;
  noise.sigma_w = 0.03;
  return noise;
}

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
  const long frame_every = std::lround(settings.sim_rate_hz / settings.camera_rate_hz);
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
    if ((k + 1) % frame_every == 0)
    {
      flight.frames.push_back({after_s, simulator.pose(), {}});
    }
  }
  return flight;
}

/// Markers on a grid every spacing_m over the flight's area, and eq. 5 observations of those within max_range_m of
/// each frame's true pose (any bearing) with range and bearing noise of the given stds (the ideal camera of
/// unicycle_sim's publish_ideal_observations, without walls or field of view).
inline std::vector<core::TimedObservations> markerObservations(const NoiseFlight& flight, double spacing_m,
                                                               double max_range_m, double range_std_m,
                                                               double bearing_std_rad,
                                                               std::map<int, Eigen::Vector2d>* landmarks,
                                                               std::uint64_t seed = 11)
{
  double min_x = 0.0, max_x = 0.0, min_y = 0.0, max_y = 0.0;
  for (const core::TruthSample& f : flight.frames)
  {
    min_x = std::min(min_x, f.pose.x);
    max_x = std::max(max_x, f.pose.x);
    min_y = std::min(min_y, f.pose.y);
    max_y = std::max(max_y, f.pose.y);
  }
  landmarks->clear();
  int id = 0;
  for (double x = min_x - max_range_m; x <= max_x + max_range_m; x += spacing_m)
  {
    for (double y = min_y - max_range_m; y <= max_y + max_range_m; y += spacing_m)
    {
      (*landmarks)[id++] = Eigen::Vector2d(x, y);
    }
  }
  core::RandomSource noise(seed);
  std::vector<core::TimedObservations> frames;
  for (const core::TruthSample& f : flight.frames)
  {
    core::TimedObservations frame{f.time_s, {}};
    for (const auto& [marker, position] : *landmarks)
    {
      const Eigen::Vector2d z = core::observation::predict(f.pose, position);  // eq. 5
      if (z(0) > max_range_m)
      {
        continue;
      }
      core::MarkerObservation o;
      o.id = marker;
      o.range_m = z(0) + noise.standardNormal() * range_std_m;
      o.bearing_rad = core::wrapAngle(z(1) + noise.standardNormal() * bearing_std_rad);
      o.covariance = Eigen::Vector2d(range_std_m * range_std_m, bearing_std_rad * bearing_std_rad).asDiagonal();
      frame.observations.push_back(o);
    }
    frames.push_back(frame);
  }
  return frames;
}

}  // namespace test
}  // namespace uav_mdp_nav
