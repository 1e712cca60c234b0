#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "uav_mdp_nav/core/common/statistics.h"
#include "uav_mdp_nav/core/localization/aruco_detector.h"
#include "uav_mdp_nav/core/localization/camera_renderer.h"
#include "uav_mdp_nav/core/localization/ekf.h"
#include "uav_mdp_nav/core/localization/marker_map.h"
#include "uav_mdp_nav/core/motion/switching_controller.h"
#include "uav_mdp_nav/core/motion/unicycle_simulator.h"

namespace uav_mdp_nav
{
namespace core
{
/// What the EKF prediction is driven by.
enum class PredictionInput
{
  Command,   ///< the commanded velocity every control step, Q of eq. 4 (the model the simulator flies)
  Odometry,  ///< the simulator's 4 Hz velocity readings, held until the next one
};

/// One scripted flight: simulator -> camera renderer -> detector -> EKF, the controller flying waypoints on ground
/// truth. Observations come from rendered frames, or from eq. 5-6 directly (ideal_observations).
struct LocalizationFlightConfig
{
  SimulatorParams simulator;
  ControllerParams controller;
  CameraRendererParams renderer;
  ArucoDetectorParams detector;
  EkfParams ekf;
  std::vector<Pose2D> waypoints;
  Eigen::Matrix3d initial_covariance = Eigen::Vector3d(0.05 * 0.05, 0.05 * 0.05, 0.05 * 0.05).asDiagonal();
  PredictionInput prediction = PredictionInput::Command;
  double dt_s = 0.05;                ///< control and integration step
  double camera_period_s = 0.1;      ///< time between frames
  double odometry_period_s = 0.25;   ///< time between velocity readings (the Bebop's 4 Hz)
  double waypoint_timeout_s = 60.0;  ///< a waypoint not reached by then is skipped
  bool ideal_observations = false;   ///< sample z from eq. 5-6 instead of rendering and detecting
};

/// Error statistics of one or more flights.
struct LocalizationFlightStats
{
  long samples = 0;
  double sum_sq_position_m2 = 0.0;
  double sum_sq_heading_rad2 = 0.0;
  double sum_nees = 0.0;
  long frames = 0;
  long markers_visible = 0;   ///< whole markers in the rendered frames, within the detector's max range
  long markers_detected = 0;  ///< of those, detected with their id
  long corrections_accepted = 0;
  long corrections_gated = 0;
  long corrections_rejected = 0;
  long relocalizations = 0;          ///< covariance inflations after corrections stayed gated
  long position_within_3_sigma = 0;  ///< samples whose position error has Mahalanobis distance <= 3
  long waypoints_reached = 0;
  std::vector<double> detect_ms;  ///< detector time per frame
  std::set<int> unknown_ids;

  void merge(const LocalizationFlightStats& other);
  double rmsePosition() const;
  double rmseHeading() const;
  double neesMean() const;
  double detectionRate() const;
  double positionWithin3SigmaShare() const;
};

/// A scripted flight: where it starts and the waypoints it flies (x, y, then the heading of the next leg).
struct ScriptedFlight
{
  Pose2D start;
  std::vector<Pose2D> waypoints;
};

/// The collision-free waypoint loop of a shipped map (0.5 m or more from every wall, chosen from the map's
/// geometry): paper_room (through the central wall's middle gap, back by the east passage), office (from a room of
/// the south row through its doorway, east along the corridor into the third room and back), corridor (east
/// between the south wall and the pillar row, back west between the pillars and the north wall). Throws
/// std::invalid_argument naming the flight when it is not one of scriptedFlightNames().
ScriptedFlight scriptedFlight(const std::string& name);
std::vector<std::string> scriptedFlightNames();

/// Flies the waypoints once from config.simulator.initial_pose (the EKF starts there with initial_covariance) and
/// returns the statistics. Throws std::invalid_argument on invalid configuration.
LocalizationFlightStats runLocalizationFlight(const LocalizationFlightConfig& config, const MarkerMap& markers,
                                              std::uint64_t seed, const LineOfSightFn& line_of_sight = {});

}  // namespace core
}  // namespace uav_mdp_nav
