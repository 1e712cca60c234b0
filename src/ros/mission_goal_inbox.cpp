#include "uav_mdp_nav/ros/mission_goal_inbox.h"

#include <utility>

namespace uav_mdp_nav
{
namespace
{
using Outcome = NavigateToStateResult;

bool isStop(std::uint32_t outcome)
{
  return outcome == Outcome::CANCELED || outcome == Outcome::PREEMPTED;
}

/// The actionlib state of an ending: succeeded, preempted (a cancel or a newer goal) or aborted.
template <typename Server, typename Result>
void setResult(Server& server, const MissionEnding& ending, const Result& result, const std::string& text)
{
  if (ending.outcome == Outcome::SUCCESS)
  {
    server.setSucceeded(result, text);
  }
  else if (isStop(ending.outcome))
  {
    server.setPreempted(result, text);
  }
  else
  {
    server.setAborted(result, text);
  }
}
}  // namespace

MissionGoalInbox::MissionGoalInbox(ros::NodeHandle nh, std::function<void()> on_cancel)
  : navigate_server_(nh, "navigate", false), move_base_server_(nh, "move_base", false)
{
  move_base_goal_pub_ = nh.advertise<move_base_msgs::MoveBaseActionGoal>("move_base/goal", 1);
  simple_goal_sub_ = nh.subscribe("move_base_simple/goal", 1, &MissionGoalInbox::onSimpleGoal, this);
  navigate_server_.registerPreemptCallback(on_cancel);
  move_base_server_.registerPreemptCallback(std::move(on_cancel));
  navigate_server_.start();
  move_base_server_.start();
}

void MissionGoalInbox::onSimpleGoal(const geometry_msgs::PoseStamped::ConstPtr& msg)
{
  // As move_base relays it: an empty goal id and stamp, which the action server fills in.
  move_base_msgs::MoveBaseActionGoal action_goal;
  action_goal.header.stamp = ros::Time::now();
  action_goal.goal.target_pose = *msg;
  move_base_goal_pub_.publish(action_goal);
  ROS_INFO("mission_executive: goal on move_base_simple/goal (%.2f, %.2f), relayed to move_base", msg->pose.position.x,
           msg->pose.position.y);
}

std::optional<MissionRequest> MissionGoalInbox::next()
{
  MissionRequest m;
  if (navigate_server_.isNewGoalAvailable())
  {
    const auto goal = navigate_server_.acceptNewGoal();
    m.source = MissionRequest::Source::Navigate;
    m.goal_state = goal->goal_state;
    m.pose_goal = goal->goal_state < 0;
    m.pose = goal->target_pose;
    m.algorithm = goal->algorithm;
    m.goal_heading_rad = goal->goal_heading_rad;
    ROS_INFO("mission_executive: navigate goal: %s, algorithm '%s'",
             m.pose_goal ? "a pose" : ("state " + std::to_string(m.goal_state)).c_str(), m.algorithm.c_str());
    return m;
  }
  if (move_base_server_.isNewGoalAvailable())
  {
    const auto goal = move_base_server_.acceptNewGoal();
    m.source = MissionRequest::Source::MoveBase;
    m.pose_goal = true;
    m.pose = goal->target_pose;
    ROS_INFO("mission_executive: move_base goal (%.2f, %.2f)", m.pose.pose.position.x, m.pose.pose.position.y);
    return m;
  }
  return std::nullopt;
}

std::optional<MissionEnding> MissionGoalInbox::interruption(const MissionRequest& running)
{
  const bool navigate_new = navigate_server_.isNewGoalAvailable();
  const bool move_base_new = move_base_server_.isNewGoalAvailable();
  using Source = MissionRequest::Source;
  if (running.source == Source::Navigate && navigate_server_.isPreemptRequested() && !navigate_new)
  {
    return MissionEnding{Outcome::CANCELED, "cancelled by the navigate client"};
  }
  if (running.source == Source::MoveBase && move_base_server_.isPreemptRequested() && !move_base_new)
  {
    return MissionEnding{Outcome::CANCELED, "cancelled by the move_base client"};
  }
  if (navigate_new || move_base_new)
  {
    return MissionEnding{Outcome::PREEMPTED,
                         std::string("preempted by a new goal on ") + (navigate_new ? "navigate" : "move_base")};
  }
  return std::nullopt;
}

void MissionGoalInbox::finish(const MissionRequest& request, const MissionEnding& ending,
                              const NavigateToStateResult& result, const std::string& text)
{
  if (request.source == MissionRequest::Source::Navigate)
  {
    setResult(navigate_server_, ending, result, text);
  }
  else if (request.source == MissionRequest::Source::MoveBase)
  {
    setResult(move_base_server_, ending, move_base_msgs::MoveBaseResult{}, text);
  }
}

void MissionGoalInbox::publishFeedback(const MissionRequest& request, const NavigateToStateFeedback& feedback,
                                       const geometry_msgs::PoseStamped& base_position)
{
  if (request.source == MissionRequest::Source::Navigate)
  {
    navigate_server_.publishFeedback(feedback);
  }
  else if (request.source == MissionRequest::Source::MoveBase)
  {
    move_base_msgs::MoveBaseFeedback move_base_feedback;
    move_base_feedback.base_position = base_position;
    move_base_server_.publishFeedback(move_base_feedback);
  }
}

}  // namespace uav_mdp_nav
