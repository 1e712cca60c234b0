#pragma once

// The belief trajectory of a flight smoothed over the whole flight, for the motion-noise fit without ground truth
// (docs/learning_from_flights.md): the EKF's own prediction from the odometry's readings and its marker corrections
// (localization/ekf.h, eqs. 13-17) forward, a Rauch-Tung-Striebel pass backward, and the increments between
// consecutive readings with their smoothed covariance. The prediction's noise is the readings' own (the motion
// noise is what the fit looks for), so each increment is what the readings and the markers say was flown.
#include <map>
#include <vector>

#include <Eigen/Core>

#include "uav_mdp_nav/core/learning/motion_noise_fit.h"
#include "uav_mdp_nav/core/localization/ekf.h"
#include "uav_mdp_nav/core/localization/observation_model.h"
#include "uav_mdp_nav/core/motion/unicycle_model.h"

namespace uav_mdp_nav
{
namespace core
{
/// Marker observations taken at one time (one camera frame).
struct TimedObservations
{
  double time_s = 0.0;
  std::vector<MarkerObservation> observations;
};

struct BeliefSmootherInput
{
  std::vector<OdometryReading> readings;        ///< time order
  std::vector<TimedObservations> observations;  ///< time order
  std::map<int, Eigen::Vector2d> landmarks;     ///< marker id -> centre in the map frame
  Pose2D initial_pose;                          ///< at the first reading
  Eigen::Matrix3d initial_covariance = Eigen::Matrix3d::Identity();
  ReadingNoise reading_noise;
  /// The motion noise believed so far (eq. 4), for the path between two readings: the readings fix its ends, and in
  /// between the drone strays from the straight reading by a Brownian bridge of variance std(n)^2 tau (T - tau) / T,
  /// independent of the ends, added to each observation's covariance (iterate: fit, smooth again with the fit).
  MotionNoiseParams bridge_noise;
  double gate_chi2 = 9.21;  ///< the EKF's gate on each innovation
  Pose2D camera_in_base;    ///< the camera's mount (EkfParams::camera_in_base)
};

/// What the smoothed trajectory says was flown between two consecutive readings.
struct SmoothedIncrement
{
  double start_s = 0.0;
  double end_s = 0.0;
  double distance_m = 0.0;  ///< the smoothed steps' moves along their headings, summed
  double turn_rad = 0.0;
  double distance_variance = 0.0;  ///< smoothed variance of the increment, projected
  double turn_variance = 0.0;
};

struct SmoothedFlight
{
  std::vector<SmoothedIncrement> increments;
  int corrections = 0;  ///< marker corrections fused forward
  int gated = 0;        ///< rejected by the gate
  int unknown_markers = 0;
};

/// Forward EKF (prediction from each reading over its period, split at the observation times, each part with its
/// share of the reading noise; corrections at their times), backward RTS pass, then the increments between
/// consecutive readings (periods over max_gap_s skipped). Throws std::invalid_argument on fewer than 2 readings or
/// an invalid initial covariance.
SmoothedFlight smoothFlight(const BeliefSmootherInput& input, double max_gap_s);

/// Residuals of the smoothed increments against the mean command over each period, in the units of
/// odometryResiduals (velocity): (increment / T - mean command) with var = integral of std(n)^2 dt / T^2 + the
/// increment's smoothed variance / T^2.
ChannelResiduals beliefResiduals(const std::vector<SmoothedIncrement>& increments,
                                 const std::vector<CommandRecord>& commands, double command_timeout_s);

}  // namespace core
}  // namespace uav_mdp_nav
