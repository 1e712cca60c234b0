#include "uav_mdp_nav/ros/executive_supervision.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "uav_mdp_nav/core/common/angles.h"
#include "uav_mdp_nav/ros/conversions.h"
#include "uav_mdp_nav/ros/mission_conversions.h"

namespace uav_mdp_nav
{
ExecutiveSupervision::ExecutiveSupervision(const core::MissionSupervisorParams& params, const std::string& map_frame)
  : supervisor_(params), map_frame_(map_frame)
{
}

void ExecutiveSupervision::onBelief(const geometry_msgs::PoseWithCovarianceStamped& msg, double receipt_s)
{
  std::lock_guard<std::mutex> lock(mutex_);
  if (!firstNonFiniteField(msg.pose.pose).empty() || !checkQuaternion(msg.pose.pose.orientation).empty() ||
      (!msg.header.frame_id.empty() && msg.header.frame_id != map_frame_))
  {
    supervisor_.onBeliefRejected("belief rejected (non-finite, non-unit quaternion or not in " + map_frame_ + ")");
    return;
  }
  if (supervisor_.onBelief(fromMsg(msg.pose.pose), positionStd(msg.pose.covariance), receipt_s))
  {
    last_good_belief_ = msg;
  }
}

void ExecutiveSupervision::onControllerStatus(const uav_mdp_nav::ControllerStatus& msg, double receipt_s,
                                              bool hears_targets)
{
  std::lock_guard<std::mutex> lock(mutex_);
  status_ = msg;
  status_time_s_ = receipt_s;
  has_status_ = true;
  if (hears_targets)
  {
    supervisor_.onControllerStatus(receipt_s);
  }
}

void ExecutiveSupervision::onCollision()
{
  std::lock_guard<std::mutex> lock(mutex_);
  supervisor_.onCollision();
}

std::string ExecutiveSupervision::localizationProblem(double now_s) const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return supervisor_.localizationProblem(now_s);
}

bool ExecutiveSupervision::controllerAlive(double now_s, double max_age_s) const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return has_status_ && now_s - status_time_s_ <= max_age_s;
}

core::Pose2D ExecutiveSupervision::belief() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return supervisor_.belief();
}

std::string ExecutiveSupervision::missingInputs(double now_s, bool has_roadmap, bool controller_connected) const
{
  std::string missing = has_roadmap ? "" : " roadmap";
  if (!controllerAlive(now_s, 2.0) || !controller_connected)
  {
    missing += " controller";
  }
  const std::string localization = localizationProblem(now_s);
  return localization.empty() ? missing : missing + " localization (" + localization + ")";
}

int ExecutiveSupervision::startState(const core::Roadmap& roadmap, std::string* why)
{
  std::lock_guard<std::mutex> lock(mutex_);
  states_.clear();
  for (const core::RoadmapNode& node : roadmap.nodes())
  {
    states_[node.id] = {node.x, node.y};
  }
  supervisor_.setPlan(core::FlightPlan{states_, {}, {}, {}, {}});
  const core::Pose2D& belief = supervisor_.belief();
  const int start = supervisor_.nearestState(belief.x, belief.y);
  if (start < 0)
  {
    std::ostringstream text;
    text << "the belief (" << belief.x << ", " << belief.y << ") is farther than attach_radius_m ("
         << supervisor_.params().follower.attach_radius_m << " m) from every roadmap state";
    *why = text.str();
  }
  return start;
}

void ExecutiveSupervision::setPolicy(const core::PlanReply& reply)
{
  std::lock_guard<std::mutex> lock(mutex_);
  core::FlightPlan plan = reply.plan;
  plan.states = states_;
  supervisor_.setPlan(std::move(plan));
}

core::ReplanRequest ExecutiveSupervision::replanRequest() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return supervisor_.replanRequest();
}

core::SupervisorStep ExecutiveSupervision::replan(const core::PlanReply& reply, double time_s)
{
  std::lock_guard<std::mutex> lock(mutex_);
  core::FlightPlan plan = reply.plan;
  plan.states = states_;
  const core::SupervisorStep step = supervisor_.replan(std::move(plan), time_s);
  sent(step, time_s);
  return step;
}

void ExecutiveSupervision::setPlan(core::FlightPlan plan)
{
  std::lock_guard<std::mutex> lock(mutex_);
  supervisor_.setPlan(std::move(plan));
}

int ExecutiveSupervision::nearestState(double x, double y) const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return supervisor_.nearestState(x, y);
}

void ExecutiveSupervision::sent(const core::SupervisorStep& step, double time_s)
{
  if (step.command == core::SupervisorCommand::SetTarget)
  {
    sent_target_ = step.target;
    target_sent_s_ = time_s;
  }
}

bool ExecutiveSupervision::arrived() const
{
  const core::Pose2D& t = sent_target_;
  return has_status_ && status_.mode == uav_mdp_nav::ControllerStatus::ARRIVED && status_time_s_ >= target_sent_s_ &&
         std::abs(status_.target.x - t.x) < 1e-6 && std::abs(status_.target.y - t.y) < 1e-6 &&
         std::abs(core::wrapAngle(status_.target.theta - t.theta)) < 1e-6;
}

core::SupervisorStep ExecutiveSupervision::start(int goal_state, double goal_heading_rad, double time_s,
                                                 const core::GoalApproach* approach)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const core::SupervisorStep& step = supervisor_.start(goal_state, goal_heading_rad, time_s, approach);
  sent(step, time_s);
  return step;
}

core::SupervisorStep ExecutiveSupervision::step(double time_s, bool reset_listener)
{
  std::lock_guard<std::mutex> lock(mutex_);
  const core::SupervisorStep& step = supervisor_.step(time_s, arrived(), reset_listener);
  sent(step, time_s);
  return step;
}

core::SupervisorStep ExecutiveSupervision::cancel()
{
  std::lock_guard<std::mutex> lock(mutex_);
  return supervisor_.cancel();
}

core::FollowerOutput ExecutiveSupervision::follower() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return supervisor_.follower();
}

bool ExecutiveSupervision::holding() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return supervisor_.holding();
}

bool ExecutiveSupervision::approachFlown() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return supervisor_.approachFlown();
}

int ExecutiveSupervision::reattachments() const
{
  std::lock_guard<std::mutex> lock(mutex_);
  return supervisor_.reattachments();
}

geometry_msgs::PoseWithCovarianceStamped ExecutiveSupervision::resetMessage(double stamp_s) const
{
  std::lock_guard<std::mutex> lock(mutex_);
  geometry_msgs::PoseWithCovarianceStamped msg = last_good_belief_;
  msg.header.stamp = ros::Time(stamp_s);
  msg.header.frame_id = map_frame_;
  // The drone was held still since: the last good belief, with a covariance that covers the stop.
  const core::MissionSupervisorParams& p = supervisor_.params();
  const double position_variance = p.reinit_position_std_m * p.reinit_position_std_m;
  Eigen::Matrix3d covariance = planarCovarianceFromMsg(msg.pose.covariance);
  covariance(0, 0) = std::max(covariance(0, 0), 0.0) + position_variance;
  covariance(1, 1) = std::max(covariance(1, 1), 0.0) + position_variance;
  covariance(2, 2) = std::max(covariance(2, 2), 0.0) + p.reinit_heading_std_rad * p.reinit_heading_std_rad;
  msg.pose.covariance = planarCovarianceToMsg(covariance);
  return msg;
}

}  // namespace uav_mdp_nav
