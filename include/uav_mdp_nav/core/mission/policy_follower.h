#pragma once

// The mission executive's logic, ROS-free: flies a policy state by state through the switching controller with
// the Markov manoeuvre of the transition estimator (turn in place to face s', then fly to s'), re-attaches to the
// nearest state when a hop misses, and says why when it must give up.
#include <cstdint>
#include <string>
#include <unordered_map>

#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/core/common/pose2d.h"
#include "uav_mdp_nav/core/roadmap/hop.h"

namespace uav_mdp_nav
{
namespace core
{
/// Settings of the follower; defaults are the shipped ones (declared in visitFields below).
struct PolicyFollowerParams
{
  double attach_radius_m = 0.6;
  double hop_time_factor = 3.0;
  double min_hop_timeout_s = 30.0;
  int max_reattachments = 5;

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const;
};

/// The follower's declared fields (docs/parameters.md); mission_executive reads them under these flat keys.
template <typename Visitor>
void visitFields(PolicyFollowerParams& p, Visitor& v)
{
  v.field(param("attach_radius_m", "m", "the belief must be within this of a state to start or re-attach").positive(),
          p.attach_radius_m);
  v.field(param("hop_time_factor", "",
                "a hop not done in this x (its nominal time + the turn before it, from the plan) has missed")
              .atLeast(1.0),
          p.hop_time_factor);
  v.field(param("min_hop_timeout_s", "s",
                "a turn not done in this has missed, and nothing misses before it (a first turn in place with no "
                "marker in view, then a correction, took 23 s)")
              .positive(),
          p.min_hop_timeout_s);
  v.field(param("max_reattachments", "", "more missed turns/hops than this abort MISSED_HOPS").atLeast(0),
          p.max_reattachments);
}

/// Where the follower is in a mission.
enum class FollowerPhase
{
  Idle,        ///< no mission
  Turning,     ///< at (or flying to) the current state, turning to face the next one
  Hopping,     ///< flying from the current state to the next one
  FinalAlign,  ///< at the goal (its state, or the requested pose after an approach), turning to the goal heading
  Approach,    ///< at the goal state, turning to face the requested pose, then flying to it (a pose goal's hop)
  Succeeded,
  Aborted,
};
const char* toString(FollowerPhase phase);

/// Why the follower aborted (the executive maps these to its outcome codes).
enum class FollowerAbort
{
  None,
  GoalNotAState,  ///< the goal is not a roadmap state
  OffRoadmap,     ///< the belief is farther than attach_radius_m from every state
  NoAction,       ///< the policy has no (known) action at the state attached to
  MissedHops,     ///< more missed hops than max_reattachments
};

/// What the follower wants now.
struct FollowerOutput
{
  FollowerPhase phase = FollowerPhase::Idle;
  bool has_target = false;  ///< send `target` to the controller (false: hold still)
  Pose2D target;
  int current_state = -1;
  int next_state = -1;
  int reattachments = 0;
  std::string reason;  ///< why it aborted, or what just happened (a re-attachment)
  FollowerAbort abort_kind = FollowerAbort::None;
};

/// A roadmap state's position.
struct StatePosition
{
  double x = 0.0;
  double y = 0.0;
};

/// Flies a policy: next_state[s] is the state to go to from s (-1: none). Time is an argument (docs/style.md 2).
class PolicyFollower
{
public:
  PolicyFollower(std::unordered_map<int, StatePosition> states, const PolicyFollowerParams& params);

  /// Starts a mission towards goal_state from the belief pose. goal_heading_rad: the heading to end with
  /// (NaN: keep the heading of the last hop). Returns the first output (Aborted if it cannot attach).
  /// fallback_state: attached to when no state is within attach_radius_m — after a localization gap mid-hop the
  /// nearer end of the interrupted hop, reachable along the hop's own (collision-free) segment; -1: none, abort.
  FollowerOutput start(const std::unordered_map<int, int>& next_state, int goal_state, double goal_heading_rad,
                       const Pose2D& belief, double time_s, int fallback_state = -1);

  /// One step: `arrived` is whether the controller reports ARRIVED at the target last output asked for.
  FollowerOutput update(const Pose2D& belief, bool arrived, double time_s);

  /// Ends the mission (Idle: hold still).
  void cancel();

  /// Flies another policy from the current state on (a re-solved plan): heads for its next state (or aligns at the
  /// goal), the re-attachments counted so far kept. Call setNominalHopTime for its hops first.
  FollowerOutput replacePolicy(const std::unordered_map<int, int>& next_state, const Pose2D& belief, double time_s);

  /// Noise-free time estimate of a hop, used for its timeout (nominal time of the transition estimator); the
  /// approach's under (goal state, kApproachTarget).
  void setNominalHopTime(int from, int to, double seconds);

  /// A pose goal's final approach: at the goal state, turn to face (x, y), fly there (a hop: its timeout, its miss),
  /// then align there. Kept over start() (a resumption re-flies it from the goal state); a missed approach is not
  /// flown again: the mission finishes at the goal state. clearApproach(): none.
  void setApproach(double x, double y);
  void clearApproach();
  /// Whether the approach was flown to its end (the final alignment is at the requested pose).
  bool approachFlown() const { return has_approach_ && approach_flown_; }

  /// Of the current hop's two states (or the current state alone), the one nearer to the belief; -1 without one.
  /// The fallback of start() when a localization gap interrupted the hop.
  int nearerEndOfCurrentHop(const Pose2D& belief) const;

  /// The state nearest to (x, y), or -1 if none is within attach_radius_m.
  int nearestState(double x, double y) const;

  const FollowerOutput& output() const { return out_; }

private:
  FollowerOutput abort(FollowerAbort kind, const std::string& reason);
  FollowerOutput attach(const Pose2D& belief, double time_s, int fallback_state = -1);
  FollowerOutput headFor(int state, double time_s);
  FollowerOutput alignAtGoal(const Pose2D& belief, double time_s);
  FollowerOutput arriveAtGoal(const Pose2D& belief, double time_s);
  void setTarget(FollowerPhase phase, const Pose2D& target, double time_s, double timeout_s);
  double hopTimeout(int from, int to) const;
  double hopTimeout(std::uint64_t key, double distance_m) const;

  std::unordered_map<int, StatePosition> states_;
  PolicyFollowerParams params_;
  std::unordered_map<int, int> next_state_;
  std::unordered_map<std::uint64_t, double> nominal_time_s_;
  int goal_state_ = -1;
  double goal_heading_rad_ = 0.0;
  double phase_deadline_s_ = 0.0;
  bool has_approach_ = false;
  StatePosition approach_;
  bool approach_turned_ = false;  ///< the approach faces the pose: flying to it
  bool approach_flown_ = false;   ///< arrived at the pose: aligning there
  bool approach_missed_ = false;  ///< timed out: finishing at the goal state
  FollowerOutput out_;
};

}  // namespace core
}  // namespace uav_mdp_nav
