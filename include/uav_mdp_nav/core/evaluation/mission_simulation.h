#pragma once

// One complete closed-loop mission in one process, the logic the ROS graph runs (issue 6/7): the noisy unicycle
// simulator (eq. 3-4, 4 Hz velocity readings), observations (eq. 5-6 with walls hiding markers, or a rendered frame
// through the real cv::aruco detector), the EKF (TimedEkf, prediction from the readings as ekf_localization does),
// the switching controller acting on the *belief* (eq. 7) and the MissionSupervisor (the mission executive's logic:
// the follower, the localization hold, the settle at the goal, hop timeouts; docs/mission_supervisor.md).
// Ground truth is used only to judge: the disc footprint against the map's distance field, and Algorithm 1's
// margin r at the end of each hop.
#include <cstdint>
#include <functional>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "uav_mdp_nav/core/localization/aruco_detector.h"
#include "uav_mdp_nav/core/localization/camera_renderer.h"
#include "uav_mdp_nav/core/map/footprint_collision.h"
#include "uav_mdp_nav/core/localization/marker_map.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"
#include "uav_mdp_nav/core/planning/planner.h"
#include "uav_mdp_nav/core/mission/mission_supervisor.h"
#include "uav_mdp_nav/core/roadmap/roadmap.h"
#include "uav_mdp_nav/core/motion/switching_controller.h"
#include "uav_mdp_nav/core/localization/timed_ekf.h"
#include "uav_mdp_nav/core/motion/unicycle_simulator.h"

namespace uav_mdp_nav
{
namespace core
{
/// How a mission ended.
enum class MissionOutcome
{
  Succeeded,         ///< the supervisor reached the goal state and its heading, settled
  Collision,         ///< the true footprint touched an obstacle
  Timeout,           ///< max_mission_time_s passed
  LostLocalization,  ///< the supervisor held (belief too uncertain, not finite) longer than its recovery timeout
  Aborted,           ///< the supervisor gave up otherwise (its reason: too many missed hops, no attachable state, ...)
  InvalidInput,      ///< the configuration or the plan was not usable (nothing flown)
  Fault,             ///< an exception inside the run (its message is the reason); other runs are unaffected
};
const char* toString(MissionOutcome outcome);

/// Where the observations come from.
enum class ObservationSource
{
  Ideal,   ///< eq. 5-6 sampled around the true pose, walls hide markers (ideal_observations.h)
  Camera,  ///< the rendered 640x480 frame through ArucoDetector (localization_flight.h's chain)
};

/// Everything that is not the plan. Defaults are the shipped nodes' (config/*.yaml).
struct MissionConfig
{
  SimulatorParams simulator;  ///< noise and reading noise; initial_pose and seed are set per mission
  ControllerParams controller;
  MissionSupervisorParams supervisor;  ///< the executive's: the same defaults as config/mission_executive.yaml
  TimedEkfParams ekf = defaultEkf();
  CameraRendererParams renderer = defaultRenderer();
  ArucoDetectorParams detector;
  ObservationSource observations = ObservationSource::Ideal;
  double dt_s = 0.05;                   ///< control and integration step (the controller node's 20 Hz)
  double camera_period_s = 1.0 / 15.0;  ///< time between frames / observation sets (mission.launch's 15 Hz)
  double odometry_period_s = 0.25;      ///< the Bebop's 4 Hz velocity readings
  double max_mission_time_s = 300.0;    ///< the simulated horizon: a mission not done by then is a Timeout
  double margin_m = 0.2;  ///< Algorithm 1's r: a hop counts as arrived when it ends within r of s' by ground truth
  /// The EKF starts at the true start pose with this covariance (ekf_localization.yaml's initial sigmas, 0.1)...
  Eigen::Matrix3d initial_covariance = Eigen::Vector3d(0.1 * 0.1, 0.1 * 0.1, 0.1 * 0.1).asDiagonal();
  /// ... plus, when set, an error drawn from it (a placement error: the ROS mission has none, its EKF starts at the
  /// simulator's initial pose).
  bool initial_belief_error = false;
  /// An obstacle holds the drone back at its last free pose (a guarded drone against a net or a pane it was not
  /// told of) instead of ending the mission Collision: the hop into it misses, as live re-planning's tests need.
  bool obstacles_hold_back = false;
  bool record_trajectory = false;
  double record_period_s = 0.1;  ///< trajectory sample spacing when recorded

  /// The EKF of ekf_localization.yaml: Q of eq. 4 with the sigmas raised by the readings' own noise.
  static TimedEkfParams defaultEkf();
  /// The renderer of the simulator's camera (walls hide markers, pixel noise 2, blur 0.5 px).
  static CameraRendererParams defaultRenderer();
  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const;
};

/// What the follower needs from a plan, in roadmap ids.
struct MissionPlan
{
  std::unordered_map<int, StatePosition> states;
  std::unordered_map<int, int> next_state;                    ///< the policy: next state per state (-1: none)
  std::unordered_map<std::uint64_t, double> nominal_time_s;   ///< per hop (hopKey), for the hop timeouts ...
  std::unordered_map<std::uint64_t, double> hop_turn_time_s;  ///< ... with the turn before the hop (FlightPlan)
  /// Per hop (hopKey), the estimate's success probability: live re-planning's prior.
  std::unordered_map<std::uint64_t, double> hop_success_probability;
  /// What a re-plan solves with (MissionWorld::planner).
  PlanningAlgorithm algorithm = PlanningAlgorithm::MdpR2;
  int start_state = -1;
  int goal_state = -1;
  double goal_heading_rad = 0.0;  ///< NaN: keep the heading the last hop arrives with
  Pose2D start_pose;              ///< the true start pose of the drone
  std::vector<int> planned_path;  ///< the plan's path (for the strict-success judgement)
};

/// The mission for a plan: the whole policy, nominal hop times from the estimates and the turn before each policy
/// hop from the plan (policy_turn_time_s), the drone at the start state
/// facing start_heading_rad, the goal heading that of the plan's last hop (the heading it arrives with).
/// Throws std::invalid_argument when the plan has no path (not worth flying) or names states the roadmap lacks.
MissionPlan missionPlanFor(const Roadmap& roadmap, const PlanResult& plan, const std::vector<HopEstimate>& estimates,
                           double start_heading_rad = 0.0);

/// The world a mission flies in, shared read-only by every mission (thread-safe to share).
struct MissionWorld
{
  const OccupancyMap* map = nullptr;                ///< walls hide markers (null: nothing hides)
  const DistanceFieldChecker* collision = nullptr;  ///< the true footprint's collision test (required)
  const MarkerMap* markers = nullptr;               ///< required
  /// Live re-planning (the supervisor's replan_on_failure) re-solves on it with the flown hops' posteriors, from the
  /// state re-attached to, instantly in simulated time; null: the first plan is flown throughout. The planner's
  /// estimates need not be of this world's map (a world with an obstacle the planner never saw).
  const Planner* planner = nullptr;
};

/// One hop the follower flew (from its start after the turn to its end).
struct MissionHopRecord
{
  int from = -1;
  int to = -1;
  bool arrived = false;        ///< the controller reported arrival before the hop timed out
  bool within_margin = false;  ///< ended within margin_m of s' by ground truth, without a collision
  bool collided = false;
  double end_error_m = 0.0;  ///< true distance to s' when the hop ended
  double time_s = 0.0;       ///< the hop's duration
  /// Where the hop really started against Algorithm 1's Markov start (at s, facing s'): true pose - that pose
  /// (heading wrapped); and the belief's error then (belief - truth). The rollouts assume both small.
  Pose2D start_offset{0.0, 0.0, 0.0};
  Pose2D start_belief_error{0.0, 0.0, 0.0};
};

/// A recorded sample.
struct MissionSample
{
  double time_s = 0.0;
  Pose2D truth;
  Pose2D belief;
  double position_std_m = 0.0;
  FollowerPhase phase = FollowerPhase::Idle;
};

struct MissionResult
{
  MissionOutcome outcome = MissionOutcome::InvalidInput;
  std::string reason;  ///< why it ended (empty on success)
  std::string where;   ///< the follower's phase and hop when it ended, e.g. "HOPPING 12 -> 14"
  /// The follower's last flight phase (Turning, Hopping or FinalAlign; Idle if it never flew): where a collision
  /// or an abort happened (failurePhase, mission_statistics.h).
  FollowerPhase last_flight_phase = FollowerPhase::Idle;
  double time_s = 0.0;                   ///< flight time until the end
  Pose2D final_pose;                     ///< ground truth
  double final_position_error_m = 0.0;   ///< ground truth against the goal state
  double final_heading_error_rad = 0.0;  ///< ground truth against the final target heading, wrapped, >= 0
  std::vector<MissionHopRecord> hops;
  std::vector<int> visited_states;  ///< start, then every state a hop ended at (the path taken)
  int reattachments = 0;
  /// Every re-plan's reason ("hop 12->15 failed 2 of 2: p 0.93 -> 0.66; route now 12 -> 14 -> 19"), or why the
  /// planner could not answer (the flight then goes on with the policy it had).
  std::vector<std::string> replans;
  long frames = 0;  ///< camera frames rendered and searched (Camera; frames with no marker in view skipped)
  long corrections_accepted = 0;
  long corrections_gated = 0;
  double max_position_std_m = 0.0;
  std::vector<MissionSample> trajectory;  ///< with record_trajectory

  /// Succeeded with exactly the hops of the planned path flown in order, each within the margin: what the MDP's
  /// model calls a success (it counts a missed hop as a failure; turns in place are not part of it).
  bool strictSuccess(const std::vector<int>& planned_path) const;
};

/// Called after each step with the time (a test's or the tool's fault injection; may throw).
using MissionStepHook = std::function<void(double time_s)>;

/// Flies one mission. Never throws: invalid input is InvalidInput, an exception inside the run is Fault, both with
/// the reason. Same (config, plan, world, seed) -> same result.
MissionResult runMission(const MissionConfig& config, const MissionPlan& plan, const MissionWorld& world,
                         std::uint64_t seed, const MissionStepHook& hook = {});

}  // namespace core
}  // namespace uav_mdp_nav
