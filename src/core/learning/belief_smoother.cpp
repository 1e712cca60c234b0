#include "uav_mdp_nav/core/learning/belief_smoother.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

#include "uav_mdp_nav/core/common/angles.h"
#include "uav_mdp_nav/core/motion/unicycle_model.h"

namespace uav_mdp_nav
{
namespace core
{
namespace
{
/// One step of the forward pass: the prediction into it (from the previous step, Jacobian A) and the estimate
/// after its corrections.
struct FilterStep
{
  Eigen::Vector3d predicted = Eigen::Vector3d::Zero();
  Eigen::Matrix3d predicted_covariance = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d jacobian = Eigen::Matrix3d::Identity();
  Eigen::Vector3d filtered = Eigen::Vector3d::Zero();
  Eigen::Matrix3d filtered_covariance = Eigen::Matrix3d::Identity();
};

Pose2D poseOf(const Eigen::Vector3d& x)
{
  return {x(0), x(1), x(2)};
}

Eigen::Vector3d difference(const Eigen::Vector3d& a, const Eigen::Vector3d& b)
{
  Eigen::Vector3d d = a - b;
  d(2) = wrapAngle(d(2));
  return d;
}

/// The prediction over dt under a reading of period T: the reading's error (std rho, constant over its period)
/// shared out so that the parts of one period add up to its variance, rho^2 T^2 in distance and turn.
FilterStep predictStep(const FilterStep& from, const Velocity2D& reading, double dt, double period_s,
                       const ReadingNoise& noise)
{
  FilterStep step;
  const Pose2D pose = poseOf(from.filtered);
  const Pose2D next = unicycle::propagate(pose, reading, dt);  // eq. 3
  step.predicted = {next.x, next.y, next.theta};
  step.jacobian = unicycle::stateJacobian(pose, reading, dt);
  const Eigen::Matrix<double, 3, 2> input = unicycle::inputJacobian(pose, dt);
  const Eigen::Vector2d velocity_variance(noise.linear_mps * noise.linear_mps * period_s / dt,
                                          noise.angular_radps * noise.angular_radps * period_s / dt);
  step.predicted_covariance = step.jacobian * from.filtered_covariance * step.jacobian.transpose() +
                              input * velocity_variance.asDiagonal() * input.transpose();
  step.filtered = step.predicted;
  step.filtered_covariance = step.predicted_covariance;
  return step;
}
}  // namespace

SmoothedFlight smoothFlight(const BeliefSmootherInput& input, double max_gap_s)
{
  if (input.readings.size() < 2)
  {
    throw std::invalid_argument("the belief smoother needs at least 2 odometry readings, got " +
                                std::to_string(input.readings.size()));
  }
  EkfParams ekf_params;
  ekf_params.gate_chi2 = input.gate_chi2;
  ekf_params.relocalize_after_gated = 0;
  ekf_params.camera_in_base = input.camera_in_base;
  EkfLocalizer ekf(ekf_params);
  ekf.setGatedReasons(false);
  SmoothedFlight flight;

  std::vector<FilterStep> steps(1);
  steps[0].filtered = {input.initial_pose.x, input.initial_pose.y, input.initial_pose.theta};
  steps[0].filtered_covariance = input.initial_covariance;
  steps[0].predicted = steps[0].filtered;
  steps[0].predicted_covariance = steps[0].filtered_covariance;
  const std::string invalid = ekf.initialize(input.initial_pose, input.initial_covariance);
  if (!invalid.empty())
  {
    throw std::invalid_argument("the belief smoother's initial estimate: " + invalid);
  }
  // bridge: the Brownian bridge's covariance in pose space at the frame (along the heading, and the heading).
  const bool at_base = observation::cameraAtBase(input.camera_in_base);
  const auto correct = [&](FilterStep& step, const TimedObservations& frame, const Eigen::Matrix3d& bridge)
  {
    ekf.initialize(poseOf(step.filtered), step.filtered_covariance);
    for (MarkerObservation observation : frame.observations)
    {
      const auto landmark = input.landmarks.find(observation.id);
      if (landmark == input.landmarks.end())
      {
        ++flight.unknown_markers;
        continue;
      }
      const Pose2D pose = ekf.pose();
      const Eigen::Matrix<double, 2, 3> h =
          at_base ? observation::jacobian(pose, landmark->second)
                  : Eigen::Matrix<double, 2, 3>(
                        observation::jacobian(observation::cameraPose(pose, input.camera_in_base), landmark->second) *
                        observation::cameraPoseJacobian(pose, input.camera_in_base));
      observation.covariance += h * bridge * h.transpose();
      const CorrectionResult result = ekf.correct(observation, landmark->second);  // eqs. 15-17
      result.status == CorrectionStatus::Accepted ? ++flight.corrections : ++flight.gated;
    }
    step.filtered = ekf.mean();
    step.filtered_covariance = ekf.covariance();
  };

  std::vector<std::size_t> reading_step = {0};
  std::size_t next_frame = 0;
  while (next_frame < input.observations.size() && input.observations[next_frame].time_s <= input.readings[0].time_s)
  {
    ++next_frame;  // before the first reading: no prediction to correct
  }
  for (std::size_t k = 1; k < input.readings.size(); ++k)
  {
    const double start = input.readings[k - 1].time_s, end = input.readings[k].time_s;
    const double period = end - start;
    double t = start;
    const auto advanceTo = [&](double time_s)
    {
      if (time_s > t && period > 0.0)
      {
        steps.push_back(predictStep(steps.back(), input.readings[k].velocity, time_s - t, period, input.reading_noise));
        t = time_s;
      }
    };
    const Velocity2D bridge_std = unicycle::noiseStd(input.bridge_noise, input.readings[k].velocity);
    while (next_frame < input.observations.size() && input.observations[next_frame].time_s <= end)
    {
      const double tau = input.observations[next_frame].time_s - start;
      advanceTo(input.observations[next_frame].time_s);
      const double share = period > 0.0 ? std::max(tau * (period - tau) / period, 0.0) : 0.0;
      const double heading = steps.back().filtered(2);
      const Eigen::Vector3d along(std::cos(heading), std::sin(heading), 0.0);
      Eigen::Matrix3d bridge = bridge_std.linear * bridge_std.linear * share * along * along.transpose();
      bridge(2, 2) += bridge_std.angular * bridge_std.angular * share;
      correct(steps.back(), input.observations[next_frame], bridge);
      ++next_frame;
    }
    advanceTo(end);
    reading_step.push_back(steps.size() - 1);
  }

  // Rauch-Tung-Striebel: smoothed means and covariances, and the gains that chain the cross-covariances.
  const std::size_t n = steps.size();
  std::vector<Eigen::Vector3d> smoothed(n);
  std::vector<Eigen::Matrix3d> smoothed_covariance(n);
  std::vector<Eigen::Matrix3d> gain(n, Eigen::Matrix3d::Zero());
  smoothed[n - 1] = steps[n - 1].filtered;
  smoothed_covariance[n - 1] = steps[n - 1].filtered_covariance;
  for (std::size_t i = n - 1; i-- > 0;)
  {
    const FilterStep& next = steps[i + 1];
    gain[i] = steps[i].filtered_covariance * next.jacobian.transpose() * next.predicted_covariance.inverse();
    smoothed[i] = steps[i].filtered + gain[i] * difference(smoothed[i + 1], next.predicted);
    smoothed[i](2) = wrapAngle(smoothed[i](2));
    smoothed_covariance[i] = steps[i].filtered_covariance +
                             gain[i] * (smoothed_covariance[i + 1] - next.predicted_covariance) * gain[i].transpose();
  }

  for (std::size_t k = 1; k < input.readings.size(); ++k)
  {
    const double start = input.readings[k - 1].time_s, end = input.readings[k].time_s;
    if (!(end - start > 0.0) || end - start > max_gap_s)
    {
      continue;
    }
    const std::size_t a = reading_step[k - 1], b = reading_step[k];
    // The distance flown is the sum of the steps' moves along their own headings (eq. 3 moves along the heading
    // at the start of a step): D = sum_i h_i . (x_i+1 - x_i) = sum_i c_i . x_i, a linear function of the states
    // to first order (a heading error turns a move sideways, not shorter).
    std::vector<Eigen::Vector3d> weight(b - a + 1, Eigen::Vector3d::Zero());
    double distance = 0.0;
    for (std::size_t i = a; i < b; ++i)
    {
      const Eigen::Vector3d along(std::cos(smoothed[i](2)), std::sin(smoothed[i](2)), 0.0);
      distance += along.dot(difference(smoothed[i + 1], smoothed[i]));
      weight[i - a] -= along;
      weight[i + 1 - a] += along;
    }
    // Var(sum c_i . x_i) with Cov(x_i, x_j | all) = G_i G_i+1 ... G_j-1 P_j|all for i <= j.
    double distance_variance = 0.0;
    for (std::size_t j = a; j <= b; ++j)
    {
      Eigen::Matrix3d cross = smoothed_covariance[j];
      distance_variance += weight[j - a].dot(cross * weight[j - a]);
      for (std::size_t i = j; i-- > a;)
      {
        cross = gain[i] * cross;
        distance_variance += 2.0 * weight[i - a].dot(cross * weight[j - a]);
      }
    }
    Eigen::Matrix3d cross_ab = smoothed_covariance[b];
    for (std::size_t i = b; i-- > a;)
    {
      cross_ab = gain[i] * cross_ab;
    }
    const Eigen::Matrix3d turn_covariance =
        smoothed_covariance[a] + smoothed_covariance[b] - cross_ab - cross_ab.transpose();
    SmoothedIncrement increment;
    increment.start_s = start;
    increment.end_s = end;
    increment.distance_m = distance;
    increment.turn_rad = wrapAngle(smoothed[b](2) - smoothed[a](2));
    increment.distance_variance = distance_variance;
    increment.turn_variance = turn_covariance(2, 2);
    flight.increments.push_back(increment);
  }
  return flight;
}

ChannelResiduals beliefResiduals(const std::vector<SmoothedIncrement>& increments,
                                 const std::vector<CommandRecord>& commands, double command_timeout_s)
{
  ChannelResiduals out;
  std::size_t next_command = 0;
  for (const SmoothedIncrement& increment : increments)
  {
    const double period = increment.end_s - increment.start_s;
    const CommandIntegrals commanded =
        integrateCommands(commands, increment.start_s, increment.end_s, command_timeout_s, &next_command);
    const double p2 = period * period;
    appendPeriodResiduals({increment.distance_m / period, increment.turn_rad / period}, period, commanded,
                          {increment.distance_variance / p2, increment.turn_variance / p2}, &out);
  }
  return out;
}

}  // namespace core
}  // namespace uav_mdp_nav
