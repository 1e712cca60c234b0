#pragma once

// The mission executive's calls into the core MissionSupervisor, one per callback, without a master: belief and
// controller-status messages in (checked and converted), the supervision step out, the reset message built from
// the last good belief. Thread-safe (the node's spinner threads feed it, its worker steps it); a gtest drives it
// with messages and times as the node does.
#include <mutex>
#include <string>

#include <geometry_msgs/PoseWithCovarianceStamped.h>

#include "uav_mdp_nav/ControllerStatus.h"
#include "uav_mdp_nav/core/mission/mission_supervisor.h"
#include "uav_mdp_nav/core/roadmap/roadmap.h"

namespace uav_mdp_nav
{
class ExecutiveSupervision
{
public:
  /// map_frame: beliefs in another (non-empty) frame are rejected. Throws std::invalid_argument on bad params.
  ExecutiveSupervision(const core::MissionSupervisorParams& params, const std::string& map_frame);

  /// A belief received at receipt_s (receipt, not stamp: a dead EKF must look stale whatever its stamps say).
  void onBelief(const geometry_msgs::PoseWithCovarianceStamped& msg, double receipt_s);
  /// A controller status received at receipt_s. hears_targets: the controller subscribes the target topic (a
  /// respawned controller that has not connected yet would lose the target the resumed flight sends), only then
  /// does the status count as the controller being alive (node_loss_timeout_s).
  void onControllerStatus(const uav_mdp_nav::ControllerStatus& msg, double receipt_s, bool hears_targets = true);
  void onCollision();

  /// Empty when localization is fine at now_s (fresh, certain), otherwise why not.
  std::string localizationProblem(double now_s) const;
  /// Whether a controller status came within max_age_s of now_s.
  bool controllerAlive(double now_s, double max_age_s) const;
  core::Pose2D belief() const;

  /// What the executive still waits for before planning (" roadmap", " controller", " localization (why)"), empty
  /// when nothing: has_roadmap, and controller_connected (it subscribes the target and the stop topics).
  std::string missingInputs(double now_s, bool has_roadmap, bool controller_connected) const;
  /// Takes the roadmap's states as the plan (no policy yet) and returns the state nearest the belief to start
  /// from, or -1 with *why (INVALID_START).
  int startState(const core::Roadmap& roadmap, std::string* why);
  /// Flies the reply's policy on the states of startState().
  void setPolicy(const core::PlanReply& reply);
  void setPlan(core::FlightPlan plan);
  int nearestState(double x, double y) const;
  /// The supervisor's start (a SetTarget is taken as sent at time_s).
  core::SupervisorStep start(int goal_state, double goal_heading_rad, double time_s,
                             const core::GoalApproach* approach = nullptr);
  /// One step: ARRIVED is the latest status at the last target sent, newer than it. reset_listener: see the core.
  core::SupervisorStep step(double time_s, bool reset_listener);
  core::SupervisorStep cancel();
  /// After a step with replan: what to ask the planner, then the reply's policy flown from the current state.
  core::ReplanRequest replanRequest() const;
  core::SupervisorStep replan(const core::PlanReply& reply, double time_s);
  core::FollowerOutput follower() const;
  bool holding() const;
  bool approachFlown() const;
  int reattachments() const;

  /// initialpose for a SendReset: the last good belief with the reinit stds added to its variances, at stamp_s.
  geometry_msgs::PoseWithCovarianceStamped resetMessage(double stamp_s) const;

private:
  void sent(const core::SupervisorStep& step, double time_s);
  bool arrived() const;

  mutable std::mutex mutex_;
  core::MissionSupervisor supervisor_;
  std::unordered_map<int, core::StatePosition> states_;
  std::string map_frame_;
  geometry_msgs::PoseWithCovarianceStamped last_good_belief_;
  uav_mdp_nav::ControllerStatus status_;
  bool has_status_ = false;
  double status_time_s_ = 0.0;
  core::Pose2D sent_target_;
  double target_sent_s_ = 0.0;
};

}  // namespace uav_mdp_nav
