#pragma once

// The mission executive's goal inputs as one inbox: the navigate action (uav_mdp_nav/NavigateToState) and the
// move_base action (move_base_msgs/MoveBase). A goal on the move_base_simple/goal topic (rviz's "2D Nav Goal") is
// relayed into the move_base action server as move_base does it (a MoveBaseActionGoal on move_base/goal), so it has
// a status on move_base/status and move_base/cancel stops it. The newest goal wins; a cancel or a newer goal
// interrupts the running mission; the result goes back to where the goal came from (the outcome code and its text
// in the actionlib state).
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>

#include <actionlib/server/simple_action_server.h>
#include <geometry_msgs/PoseStamped.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <ros/ros.h>

#include "uav_mdp_nav/NavigateToStateAction.h"

namespace uav_mdp_nav
{
/// One goal, from whichever input.
struct MissionRequest
{
  enum class Source
  {
    Navigate,
    MoveBase,  ///< also move_base_simple/goal, relayed
  };
  Source source = Source::Navigate;
  int goal_state = -1;
  bool pose_goal = false;  ///< true: `pose` is the goal, taken to the nearest state
  geometry_msgs::PoseStamped pose;
  std::string algorithm;  ///< "" = the executive's default
  double goal_heading_rad = std::numeric_limits<double>::quiet_NaN();
};

/// How a mission ended: an outcome code of NavigateToStateResult and why.
struct MissionEnding
{
  std::uint32_t outcome = NavigateToStateResult::SUCCESS;
  std::string message;
};

class MissionGoalInbox
{
public:
  /// Advertises navigate and move_base and relays move_base_simple/goal on nh into move_base. `on_cancel` runs (in an
  /// actionlib thread) when a client cancels or preempts: stop the drone at once, before the worker notices.
  MissionGoalInbox(ros::NodeHandle nh, std::function<void()> on_cancel);

  /// The newest goal not yet taken, if any (accepting it on its action server).
  std::optional<MissionRequest> next();

  /// Why the running mission must end now: its client cancelled it, or a newer goal arrived on any input.
  std::optional<MissionEnding> interruption(const MissionRequest& running);

  /// Sends the result back to the goal's action server with `text` as its status text.
  void finish(const MissionRequest& request, const MissionEnding& ending, const NavigateToStateResult& result,
              const std::string& text);

  /// Feedback to the goal's client: `navigate` gets `feedback`, move_base the belief as `base_position`.
  void publishFeedback(const MissionRequest& request, const NavigateToStateFeedback& feedback,
                       const geometry_msgs::PoseStamped& base_position);

private:
  void onSimpleGoal(const geometry_msgs::PoseStamped::ConstPtr& msg);

  actionlib::SimpleActionServer<NavigateToStateAction> navigate_server_;
  actionlib::SimpleActionServer<move_base_msgs::MoveBaseAction> move_base_server_;
  ros::Subscriber simple_goal_sub_;
  ros::Publisher move_base_goal_pub_;  // move_base/goal: the relay into move_base_server_
};

}  // namespace uav_mdp_nav
