#pragma once

// The localization chain inside a Monte Carlo rollout (TransitionEstimatorParams::belief_model = Ekf): the noisy
// unicycle of eq. 3-4 with its 4 Hz velocity readings, ideal marker observations (eq. 5-6, walls hiding markers),
// the EKF (eqs. 13-17, through TimedEkf as the ekf_localization node drives it) fusing them, and the switching
// controller acting on the EKF's belief. Collisions and arrival are judged on the true pose.
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <functional>

#include <Eigen/Core>

#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/core/localization/simulated_localization.h"
#include "uav_mdp_nav/core/mission/localization_hold.h"
#include "uav_mdp_nav/core/motion/closed_loop.h"
#include "uav_mdp_nav/core/localization/ideal_observation_sampler.h"
#include "uav_mdp_nav/core/map/line_of_sight.h"
#include "uav_mdp_nav/core/localization/marker_map.h"
#include "uav_mdp_nav/core/common/random.h"
#include "uav_mdp_nav/core/motion/switching_controller.h"
#include "uav_mdp_nav/core/localization/timed_ekf.h"
#include "uav_mdp_nav/core/motion/unicycle_model.h"

namespace uav_mdp_nav
{
namespace core
{
/// The filter the rollouts run when the EKF node's settings are not given (the planner node reads them under ekf/):
/// the node's defaults (Q of eq. 4 with sigma 0.0141 = the motion noise plus the readings' own noise, gate 9.21,
/// 0.05 s prediction steps) with readings averaging since the previous one (reading_period_s 0).
inline TimedEkfParams rolloutFilterDefaults()
{
  TimedEkfParams params = localizationNodeFilterDefaults();
  params.reading_period_s = 0.0;
  return params;
}

/// How the rollouts' hop start (the true pose's offset from s and the belief's error there) is set.
enum class HopStartMode
{
  Fixed,     ///< start_offset_* and initial_*_std as given
  Measured,  ///< measured by a pilot pass of rollouts (hop_start_measurement.h), then used for the estimate
};
const char* toString(HopStartMode mode);  ///< "fixed", "measured"
/// Parses "fixed" / "measured"; false on anything else.
bool parseHopStartMode(const std::string& text, HopStartMode* mode);

/// The pilot pass of HopStartMode::Measured: EKF rollouts of a deterministic subset of the hops, iterated as a
/// fixed point (each round starts from the previous round's measured hop start).
struct HopStartPilotParams
{
  int max_hops = 100;               ///< hops flown per round (an evenly spaced subset when there are more)
  int rollouts_per_hop = 50;        ///< rollouts per hop per round
  int max_rounds = 3;               ///< at most this many rounds ...
  double relative_tolerance = 0.1;  ///< ... or until no measured std changes by more than this fraction
  /// Floors of the measured stds used for the estimate (P0 must stay > 0), m and rad.
  double min_position_std_m = 0.002;
  double min_heading_std_rad = 0.001;
  /// A state gets its own hop start from this many arrivals of the pilot's hops into it (fewer: the pooled one).
  int min_state_arrivals = 50;

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const;
};

/// The declaration of HopStartPilotParams' fields (common/param_fields.h); the EKF rollouts prefix them with
/// "ekf_hop_start_pilot_".
template <typename Visitor>
void visitFields(HopStartPilotParams& p, Visitor& v)
{
  v.field(param("hops", "", "measured hop start: hops in the pilot (an evenly spaced subset)").positive().estimate(),
          p.max_hops);
  v.field(param("rollouts", "", "measured hop start: rollouts per pilot hop per round").positive().estimate(),
          p.rollouts_per_hop);
  v.field(param("rounds", "", "measured hop start: at most this many rounds").positive().estimate(), p.max_rounds);
  v.field(param("relative_tolerance", "", "measured hop start: stop when no std changes by more than this fraction")
              .nonNegative()
              .estimate(),
          p.relative_tolerance);
  v.field(param("min_position_std_m", "m", "floor of the measured position stds").positive().estimate(),
          p.min_position_std_m);
  v.field(param("min_heading_std_rad", "rad", "floor of the measured heading stds").positive().estimate(),
          p.min_heading_std_rad);
  v.field(param("min_state_arrivals", "", "a state gets its own hop start from this many pilot arrivals")
              .atLeast(1)
              .estimate(),
          p.min_state_arrivals);
}

/// The hop start at one state (the measured hop start, per state): replaces EkfRolloutParams' stds for hops from it.
struct StateHopStart
{
  double start_offset_position_std_m = 0.0;  ///< the belief's offset when belief_anchored_start
  double initial_position_std_m = 0.02;
  double initial_heading_std_rad = 0.015;
};

/// Settings of the EKF in the rollouts. Defaults: the shipped localization chain (localization.launch with ideal
/// observations). See docs/planning_notes.md, "The EKF in the rollouts".
struct EkfRolloutParams
{
  TimedEkfParams filter = rolloutFilterDefaults();  ///< EKF noise (Q), gate, time keeping
  double odometry_rate_hz = 4.0;                    ///< velocity readings (the Bebop's optical flow), Hz
  double reading_noise_linear_mps = 0.02;           ///< noise of each reading on top of the motion noise, m/s
  double reading_noise_angular_radps = 0.02;        ///< the same for w, rad/s
  /// Camera frames per second (localization.launch's 15 Hz); each frame is taken at the first control step at or
  /// after its time, so with dt = 0.05 s frames are 0.05 or 0.1 s apart, 15 per second on average.
  double camera_rate_hz = 15.0;
  IdealObservationParams observations;  ///< eq. 6 noise, range, field of view, incidence
  /// The belief at the start of a hop: its error is drawn from N(0, P0), P0 = diag(s_p^2, s_p^2, s_th^2), and the
  /// filter starts with covariance P0. Defaults: the EKF mode's own error on arrival, measured over paper_room's
  /// hops (docs/planning_notes.md), so a hop starts as the previous one ended.
  double initial_position_std_m = 0.02;
  double initial_heading_std_rad = 0.015;
  /// The true pose at the start of a hop: s + N(0, diag(s_o^2, s_o^2, s_oth^2)), the previous hop's arrival error
  /// (the belief is then drawn around this true start; with belief_anchored_start s_o is the belief's offset
  /// instead). 0 (default): the truth starts exactly at s.
  double start_offset_position_std_m = 0.0;
  double start_offset_heading_std_rad = 0.0;
  /// The executive's turn in place before a hop ends when the *belief* faces s' (PolicyFollower): then the belief's
  /// heading starts exactly at the hop's heading and the truth's is off by minus the belief's heading error
  /// (start_offset_heading_std_rad is not used). The measured hop start sets it; false (default): as above.
  bool heading_aimed_by_belief = false;
  /// The previous phase ended on the *belief* (the controller's ARRIVED judges the belief): the belief starts at
  /// s + N(0, diag(s_o^2, s_o^2)), within the controller's reach of s as at a real arrival, and the truth at the
  /// belief minus the filter's N(0, P0) error. The measured hop start sets it (s_o then measured on the belief).
  /// false (default): the truth at s plus the offset and the belief drawn around it.
  bool belief_anchored_start = false;
  /// Per state (roadmap id) hop starts that replace the stds above for the hops from that state: a state without a
  /// marker in view starts its hops less certain than the average (the measured hop start fills it). Empty or null:
  /// the stds above everywhere.
  std::shared_ptr<const std::map<int, StateHopStart>> hop_start_by_state;
  /// Fixed (default): the four stds above as given. Measured: estimateRoadmap replaces them by what a pilot pass
  /// measures at the rollouts' own arrivals (measureHopStart), so a hop starts as the previous one ended.
  HopStartMode hop_start = HopStartMode::Fixed;
  HopStartPilotParams hop_start_pilot;  ///< used only with HopStartMode::Measured
  /// Hover this long at s (true pose held, readings of zero motion, observations) before the hop starts, so the
  /// filter settles to what s itself can see. 0 (default): start the hop at once from the N(0, P0) draw.
  double warmup_s = 0.0;
  /// The landmarks (required for BeliefModel::Ekf; an empty map is allowed: dead reckoning).
  std::shared_ptr<const MarkerMap> markers;
  /// True (default): the map's walls hide markers. estimateRoadmap sets line_of_sight from its map accordingly.
  bool walls_hide_markers = true;
  /// Where the drone's footprint is free. A drawn start whose true footprint is not is drawn again (up to
  /// kStartDraws times): the previous phase ended in free space, and its collisions are that phase's failures,
  /// counted in its own rollouts. estimateRoadmap sets it from its checker; empty: every start is taken. It must be
  /// thread-safe.
  std::function<bool(double x, double y)> start_free;
  /// Whether a segment is free of walls; empty: nothing hides markers. Callers of estimateHop/estimateTransitions
  /// set it themselves (e.g. mapLineOfSight(map)); it must be thread-safe (it is called from every worker).
  LineOfSightFn line_of_sight;

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const;

  /// These settings for the hops from `state`: its hop_start_by_state entry, if it has one.
  EkfRolloutParams atState(int state) const;
};

/// The declaration of EkfRolloutParams' fields (common/param_fields.h). The filter's Q, gate and time keeping are
/// the EKF node's keys under "ekf/" (config/ekf_localization.yaml), eq. 6's noise the detector's under "detector/"
/// (config/aruco_detector.yaml): the rollouts fly the flown nodes' settings. The marker map, the line of sight and
/// the per-state hop starts are not parameters (the marker map's content enters the cache key by itself).
template <typename Visitor>
void visitFields(EkfRolloutParams& p, Visitor& v)
{
  v.group("ekf/", p.filter);
  v.field(param("ekf_odometry_rate_hz", "Hz", "velocity readings per second (the Bebop's optical flow)")
              .positive()
              .estimate(),
          p.odometry_rate_hz);
  v.field(param("ekf_reading_noise_linear_mps", "m/s", "noise of each reading on top of the motion noise")
              .nonNegative()
              .estimate(),
          p.reading_noise_linear_mps);
  v.field(param("ekf_reading_noise_angular_radps", "rad/s", "the same for w").nonNegative().estimate(),
          p.reading_noise_angular_radps);
  v.field(param("ekf_camera_rate_hz", "Hz", "ideal marker observations per second")
              .positive()
              .estimate()
              .cli("--camera-rate"),
          p.camera_rate_hz);
  v.group("ekf_", p.observations);
  v.group("detector/", p.observations.noise);
  v.field(param("ekf_initial_position_std_m", "m", "belief x, y error at the start of a hop (and the filter's std)")
              .positive()
              .estimate()
              .cli("--ekf-initial-position-std"),
          p.initial_position_std_m);
  v.field(param("ekf_initial_heading_std_rad", "rad", "the same for the heading")
              .positive()
              .estimate()
              .cli("--ekf-initial-heading-std"),
          p.initial_heading_std_rad);
  v.field(param("ekf_start_offset_position_std_m", "m", "true x, y offset from s at the start of a hop (0: at s)")
              .nonNegative()
              .estimate()
              .cli("--ekf-start-offset-position-std"),
          p.start_offset_position_std_m);
  v.field(param("ekf_start_offset_heading_std_rad", "rad", "the same for the true heading")
              .nonNegative()
              .estimate()
              .cli("--ekf-start-offset-heading-std"),
          p.start_offset_heading_std_rad);
  v.field(param("ekf_heading_aimed_by_belief", "", "the turn before a hop ends when the belief faces s'").estimate(),
          p.heading_aimed_by_belief);
  v.field(param("ekf_belief_anchored_start", "",
                "the belief (not the truth) starts at s plus the start offset, the truth at the belief minus its error")
              .estimate(),
          p.belief_anchored_start);
  v.field(param("ekf_hop_start", "", "fixed (the stds above as given) or measured (by a pilot pass of rollouts)")
              .oneOf("fixed|measured")
              .estimate()
              .cli("--ekf-hop-start"),
          p.hop_start);
  v.group("ekf_hop_start_pilot_", p.hop_start_pilot);
  v.field(param("ekf_warmup_s", "s", "hover this long at s, observing, before each hop")
              .nonNegative()
              .estimate()
              .cli("--ekf-warmup"),
          p.warmup_s);
  v.field(param("ekf_walls_hide_markers", "", "the map's walls hide markers").estimate(), p.walls_hide_markers);
}

/// Draws of a hop's start before one in free space is taken (EkfRolloutParams::start_free).
constexpr int kStartDraws = 64;

/// One EKF rollout's outcome.
struct EkfRolloutResult
{
  ClosedLoopResult flight;                                     ///< on the true pose, as flyClosedLoop reports it
  Pose2D final_belief_error{0, 0, 0};                          ///< belief - truth at the end (heading wrapped)
  Eigen::Matrix3d final_covariance = Eigen::Matrix3d::Zero();  ///< the filter's covariance at the end
  long observations = 0;                                       ///< marker observations offered to the filter
  long corrections_accepted = 0;
  /// Belief error the controller acted on, summed over the control steps (for the belief's RMSE).
  double sum_sq_position_error_m2 = 0.0;
  double sum_sq_heading_error_rad2 = 0.0;
  long control_steps = 0;  ///< controller updates (the sums' count)
};

/// Flies EKF rollouts of one hop after another; holds the filter and buffers, so build one per thread and reuse it.
/// Everything random is drawn from the rng passed in, so a rollout is determined by its seed.
class EkfRollout
{
public:
  /// Throws std::invalid_argument when params are invalid or have no marker map.
  explicit EkfRollout(const EkfRolloutParams& params);

  /// What fly() calls after each step: visit(time_s, true_pose, control_output), false to stop. A non-owning
  /// reference to any callable, so the rollout loop itself is compiled once, in ekf_rollout.cpp (as a template in
  /// every caller's translation unit it took the inliner's budget from the Gauss-Markov loop: ~6% slower there).
  class StepVisitor
  {
  public:
    template <typename F>
    StepVisitor(const F& f)  // NOLINT: implicit, so a lambda can be passed directly
      : object_(&f),
        call_([](const void* o, double t, const Pose2D& p, const ControlOutput& c)
              { return (*static_cast<const F*>(o))(t, p, c); })
    {
    }
    bool operator()(double t, const Pose2D& p, const ControlOutput& c) const { return call_(object_, t, p, c); }

  private:
    const void* object_;
    bool (*call_)(const void*, double, const Pose2D&, const ControlOutput&);
  };

  /// Flies from start (s: the true pose plus the start offset, if any) to target with the switching controller acting
  /// on the EKF's belief, at most max_time_s in steps of dt_s. `motion` must have had startRollout(rng) called for this
  /// rollout. `visit(time_s, true_pose, control_output)` after each step returns false to stop (a collision).
  EkfRolloutResult fly(const Pose2D& start, const Pose2D& target, const ControllerParams& controller_params,
                       double dt_s, double max_time_s, const NoisyUnicycle& motion, RandomSource& rng,
                       const StepVisitor& visit);

  /// Flies on from where the last fly() or flyOn() ended, with the same filter, readings and frames and the time
  /// going on: the executive's next manoeuvre (e.g. the turn in place at s' to face the next state). `truth`: the
  /// true pose the last flight ended at (its final_pose). time_s in the visitor and the result count from here.
  EkfRolloutResult flyOn(const Pose2D& truth, const Pose2D& target, const ControllerParams& controller_params,
                         double dt_s, double max_time_s, const NoisyUnicycle& motion, RandomSource& rng,
                         const StepVisitor& visit);

  /// As flyOn, but the controller holds the target for max_time_s whatever it reports (the supervisor's settle
  /// window at the goal): flight.arrived is whether the controller reported ARRIVED at the last step.
  EkfRolloutResult holdOn(const Pose2D& truth, const Pose2D& target, const ControllerParams& controller_params,
                          double dt_s, double max_time_s, const NoisyUnicycle& motion, RandomSource& rng,
                          const StepVisitor& visit);

  /// Hovers (zero command, the motion noise of eq. 3-4 on it) from `truth` for at most max_time_s, with the
  /// readings and frames going on: the supervisor's Stop while it holds for localization.
  EkfRolloutResult hover(const Pose2D& truth, double dt_s, double max_time_s, const NoisyUnicycle& motion,
                         RandomSource& rng, const StepVisitor& visit);

  /// The belief now (the filter's estimate extrapolated to the rollout's clock), as the supervisor receives it.
  Pose2D belief() const { return filter_.extrapolatedPoseTo(clock_s_); }
  /// The belief's position std now (beliefPositionStd of the filter's covariance), as the supervisor receives it.
  double positionStd() const;

private:
  enum class Steering
  {
    ToTarget,  ///< the controller flies to the target and the flight ends at ARRIVED
    Hold,      ///< the controller holds the target; the flight goes on after ARRIVED
    Hover,     ///< zero command
  };
  void run(Pose2D truth, const Pose2D& target, const ControllerParams& controller_params, double dt_s,
           double max_time_s, const NoisyUnicycle& motion, RandomSource& rng, const StepVisitor& visit,
           Steering steering, EkfRolloutResult* result);
  /// Draws the true start (s plus the start offset) and the initial belief around it, runs the warm-up; the hop
  /// then starts at time 0. Returns the true start.
  Pose2D startBelief(const Pose2D& start, double dt_s, RandomSource& rng, EkfRolloutResult* result);
  /// Observations of the true pose at time_s, fused.
  void observe(double time_s, const Pose2D& truth, RandomSource& rng, EkfRolloutResult* result);
  Velocity2D reading(double distance_m, double turn_rad, double period_s, RandomSource& rng) const;

  EkfRolloutParams params_;
  TimedEkf filter_;
  std::vector<MarkerObservation> observations_;
  double odometry_period_s_;
  double camera_period_s_;
  // Schedules in rollout time; reset by startBelief.
  SensorSchedule sensors_;  ///< the readings' and frames' times of the current rollout
  double clock_s_ = 0.0;    ///< rollout time now (0 at the hop's start)
  double flown_distance_m_ = 0.0, flown_turn_rad_ = 0.0, flown_time_s_ = 0.0;  // since the last reading
};

}  // namespace core
}  // namespace uav_mdp_nav
