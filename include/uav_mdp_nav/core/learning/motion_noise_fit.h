#pragma once

// Maximum-likelihood fit of eq. 4's motion noise, std(n) = eta * |u| + sigma per channel (V, w; errata E4), from a
// flight: from the true poses when a (simulated) flight has them, otherwise from the odometry's velocity readings
// with their own reading noise in the likelihood (docs/learning_from_flights.md).
#include <cstddef>
#include <string>
#include <vector>

#include "uav_mdp_nav/core/common/pose2d.h"

namespace uav_mdp_nav
{
namespace core
{
/// One observed residual r of one channel over an interval, with its variance under eq. 3-4 in closed form:
/// var(r) = eta^2 * a2 + 2 * eta * sigma * a1 + sigma^2 * a0 + extra_variance (a2, a1, a0: integrals of |u|^2, |u|
/// and 1 over the interval, scaled as r is).
struct NoiseResidual
{
  double residual = 0.0;
  double a2 = 0.0;
  double a1 = 0.0;
  double a0 = 0.0;
  double extra_variance = 0.0;  ///< noise not of eq. 4 (the odometry's reading noise), known
};

/// The fit of (eta, sigma) for one channel.
struct NoiseChannelFit
{
  double eta = 0.0;
  double sigma = 0.0;
  double eta_std_error = 0.0;  ///< from the observed Fisher information (the expected one if it is not positive)
  double sigma_std_error = 0.0;
  double eta_ci95_low = 0.0, eta_ci95_high = 0.0;  ///< Wald intervals, eta, sigma >= 0
  double sigma_ci95_low = 0.0, sigma_ci95_high = 0.0;
  double log_likelihood = 0.0;
  int samples = 0;
  int iterations = 0;
  bool converged = false;
};

/// Maximises the Gaussian likelihood of the residuals over eta >= 0, sigma >= 0 (Fisher scoring with a line
/// search). Throws std::invalid_argument when fewer than 3 residuals are given or they cannot identify a variance.
NoiseChannelFit fitNoiseChannel(const std::vector<NoiseResidual>& residuals);

/// Residuals of the linear (V) and angular (w) channels.
struct ChannelResiduals
{
  std::vector<NoiseResidual> linear;
  std::vector<NoiseResidual> angular;
};

/// Both channels' fits: the motion noise a flight gives back.
struct MotionNoiseFit
{
  NoiseChannelFit linear;
  NoiseChannelFit angular;
};
MotionNoiseFit fitMotionNoise(const ChannelResiduals& residuals);

/// A true pose and the command being flown from it (the simulator's ground_truth/odom: pose, twist).
struct TruthSample
{
  double time_s = 0.0;
  Pose2D pose;
  Velocity2D command;
};

/// Residuals between consecutive true poses: the distance flown along the mean heading minus V*dt, and the turn
/// minus w*dt (u: the mean of the two samples' commands), each of variance std(n)^2 * dt (eq. 3). Intervals not in
/// (0, max_gap_s] are skipped.
ChannelResiduals truthResiduals(const std::vector<TruthSample>& samples, double max_gap_s);

/// A velocity reading of the odometry (the mean velocity flown since the previous one, plus reading noise).
struct OdometryReading
{
  double time_s = 0.0;
  Velocity2D velocity;
};

/// A velocity command as sent (cmd_vel), at the time it arrived.
struct CommandRecord
{
  double time_s = 0.0;
  Velocity2D command;
};

/// The odometry's own noise per reading (standard deviations).
struct ReadingNoise
{
  double linear_mps = 0.0;
  double angular_radps = 0.0;
};

/// Residuals between each reading and the mean command over its period (the latest command, zero once older than
/// command_timeout_s): var = integral of std(n)^2 dt / T^2 + the reading noise^2. The first reading, and periods not
/// in (0, max_gap_s], are skipped. Readings and commands must be in time order.
ChannelResiduals odometryResiduals(const std::vector<OdometryReading>& readings,
                                   const std::vector<CommandRecord>& commands, double command_timeout_s,
                                   const ReadingNoise& reading_noise, double max_gap_s);

/// Integrals over [start_s, end_s) of the piecewise-constant command in effect (the latest command, zero once older
/// than command_timeout_s): of u, u^2 and |u| per channel.
struct CommandIntegrals
{
  Velocity2D integral;
  double linear_squared = 0.0, linear_abs = 0.0;
  double angular_squared = 0.0, angular_abs = 0.0;
};
/// next_command: the index of the first command after the previous call's end (0 at first); advanced past end_s.
CommandIntegrals integrateCommands(const std::vector<CommandRecord>& commands, double start_s, double end_s,
                                   double command_timeout_s, std::size_t* next_command);

/// Appends the residuals of a mean velocity flown over a period against the commanded integrals over it, with the
/// measurement's own variance per channel (velocity units).
void appendPeriodResiduals(const Velocity2D& flown, double period_s, const CommandIntegrals& commanded,
                           const Velocity2D& extra_variance, ChannelResiduals* out);

}  // namespace core
}  // namespace uav_mdp_nav
