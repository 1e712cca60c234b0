// waypoint_follower: the foundation's main job. Sends a list of target poses to the switching controller one by
// one, waits for ARRIVED, measures the ground-truth error at each, prints a summary and shuts down.
// (The full mission executive replaces it once the planner exists.)
//
// Subscribes: controller/status (uav_mdp_nav/ControllerStatus), ground_truth/odom (nav_msgs/Odometry)
// Publishes:  controller/target (geometry_msgs/PoseStamped), /diagnostics (the waypoint flown, WARN after a timeout)
// Parameters: waypoints ([[x, y, theta], ...]), settle_time_s, waypoint_timeout_s, world_frame, summary_file
#include <algorithm>
#include <cmath>
#include <fstream>
#include <vector>

#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>

#include "uav_mdp_nav/ControllerStatus.h"
#include "uav_mdp_nav/core/motion/switching_controller.h"
#include "uav_mdp_nav/ros/conversions.h"
#include "uav_mdp_nav/ros/node_diagnostics.h"
#include "uav_mdp_nav/ros/node_main.h"
#include "uav_mdp_nav/ros/param_fields_ros.h"
#include "uav_mdp_nav/ros/waypoint_follower_params.h"
#include "uav_mdp_nav/ros/param_loading.h"

namespace uav_mdp_nav
{
using namespace core;  // this file glues the core to ROS

namespace
{
/// Reads [[x, y, theta], ...]; throws ParamError naming the entry.
std::vector<Pose2D> loadWaypoints(const ros::NodeHandle& pnh)
{
  XmlRpc::XmlRpcValue list;
  noteKnownParam(pnh, "waypoints");
  if (!pnh.getParam("waypoints", list) || list.getType() != XmlRpc::XmlRpcValue::TypeArray || list.size() == 0)
  {
    throw ParamError("parameter '" + pnh.resolveName("waypoints") + "' must be a non-empty list of [x, y, theta]");
  }
  std::vector<Pose2D> waypoints;
  for (int i = 0; i < list.size(); ++i)
  {
    XmlRpc::XmlRpcValue& entry = list[i];
    double values[3];
    bool ok = entry.getType() == XmlRpc::XmlRpcValue::TypeArray && entry.size() == 3;
    for (int k = 0; ok && k < 3; ++k)
    {
      const auto type = entry[k].getType();
      ok = type == XmlRpc::XmlRpcValue::TypeDouble || type == XmlRpc::XmlRpcValue::TypeInt;
      if (ok)
      {
        values[k] =
            type == XmlRpc::XmlRpcValue::TypeDouble ? static_cast<double>(entry[k]) : static_cast<int>(entry[k]);
        ok = std::isfinite(values[k]);
      }
    }
    if (!ok)
    {
      throw ParamError("parameter '" + pnh.resolveName("waypoints") + "' entry " + std::to_string(i) +
                       " must be [x, y, theta] with finite numbers");
    }
    waypoints.push_back({values[0], values[1], values[2]});
  }
  return waypoints;
}
}  // namespace

class WaypointFollowerNode
{
public:
  WaypointFollowerNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh), waypoints_(loadWaypoints(pnh)), diagnostics_(nh, pnh)
  {
    diagnostics_.add("waypoints", [this](DiagnosticStatus& status) { reportWaypoints(status); });
    settings_ = loadValidFields<WaypointFollowerParams>(pnh);
    target_pub_ = nh_.advertise<geometry_msgs::PoseStamped>("controller/target", 1, true);
    status_sub_ = nh_.subscribe("controller/status", 10, &WaypointFollowerNode::onStatus, this);
    truth_sub_ = nh_.subscribe("ground_truth/odom", 10, &WaypointFollowerNode::onGroundTruth, this);
    timer_ = nh_.createTimer(ros::Duration(0.1), &WaypointFollowerNode::onTimer, this);
    ROS_INFO("waypoint_follower: %zu waypoints", waypoints_.size());
  }

private:
  struct Outcome
  {
    Pose2D target;
    bool arrived = false;
    double time_s = 0.0;
    TargetError error;
  };

  void reportWaypoints(DiagnosticStatus& status) const
  {
    const auto timed_out =
        std::count_if(outcomes_.begin(), outcomes_.end(), [](const Outcome& o) { return !o.arrived; });
    status.summary(timed_out > 0 ? DiagnosticStatus::WARN : DiagnosticStatus::OK,
                   "waypoint " + std::to_string(std::min(current_ + 1, waypoints_.size())) + "/" +
                       std::to_string(waypoints_.size()) + ", " + std::to_string(timed_out) + " timed out");
  }

  void onStatus(const uav_mdp_nav::ControllerStatus::ConstPtr& msg) { status_ = *msg; }
  void onGroundTruth(const nav_msgs::Odometry::ConstPtr& msg)
  {
    truth_ = fromMsg(msg->pose.pose);
    has_truth_ = true;
  }

  void sendTarget()
  {
    geometry_msgs::PoseStamped target;
    target.header.stamp = ros::Time::now();
    target.header.frame_id = settings_.world_frame;
    target.pose = toMsg(waypoints_[current_]);
    target_pub_.publish(target);
    sent_time_ = ros::Time::now();
    arrived_since_ = ros::Time();
    ROS_INFO("waypoint_follower: waypoint %zu/%zu -> (%.2f, %.2f, %.2f)", current_ + 1, waypoints_.size(),
             waypoints_[current_].x, waypoints_[current_].y, waypoints_[current_].theta);
  }

  bool statusIsForCurrentTarget() const
  {
    const Pose2D& w = waypoints_[current_];
    return std::abs(status_.target.x - w.x) < 1e-9 && std::abs(status_.target.y - w.y) < 1e-9 &&
           std::abs(wrapAngle(status_.target.theta - w.theta)) < 1e-9;
  }

  void onTimer(const ros::TimerEvent&)
  {
    const ros::Time now = ros::Time::now();
    if (!has_truth_ || now.isZero())
    {
      return;  // the simulator is not up yet
    }
    if (!started_)
    {
      started_ = true;
      sendTarget();
      return;
    }
    const bool arrived = status_.mode == uav_mdp_nav::ControllerStatus::ARRIVED && statusIsForCurrentTarget();
    if (arrived && arrived_since_.isZero())
    {
      arrived_since_ = now;
    }
    else if (!arrived)
    {
      arrived_since_ = ros::Time();
    }
    const bool settled = arrived && (now - arrived_since_).toSec() >= settings_.settle_time_s;
    const bool timed_out = (now - sent_time_).toSec() > settings_.waypoint_timeout_s;
    if (!settled && !timed_out)
    {
      return;
    }
    Outcome outcome;
    outcome.target = waypoints_[current_];
    outcome.arrived = settled;
    outcome.time_s = (now - sent_time_).toSec();
    outcome.error = targetError(truth_, outcome.target);
    ROS_INFO("waypoint_follower: waypoint %zu %s after %.1f s: ground-truth error %.3f m, %.3f rad", current_ + 1,
             settled ? "reached" : "TIMED OUT", outcome.time_s, outcome.error.position, outcome.error.theta);
    outcomes_.push_back(outcome);
    if (++current_ < waypoints_.size())
    {
      sendTarget();
      return;
    }
    printSummary();
    ros::shutdown();
  }

  void printSummary() const
  {
    std::ostringstream text;
    int reached = 0;
    double worst_position = 0.0, worst_heading = 0.0;
    text << "waypoint  target(x,y,theta)        result    time_s  pos_err_m  head_err_rad\n";
    for (size_t i = 0; i < outcomes_.size(); ++i)
    {
      const Outcome& o = outcomes_[i];
      reached += o.arrived ? 1 : 0;
      worst_position = std::max(worst_position, o.error.position);
      worst_heading = std::max(worst_heading, std::abs(o.error.theta));
      char line[160];
      std::snprintf(line, sizeof(line), "%8zu  (%6.2f,%6.2f,%6.2f)  %-8s %7.1f  %9.3f  %12.3f\n", i + 1, o.target.x,
                    o.target.y, o.target.theta, o.arrived ? "reached" : "timeout", o.time_s, o.error.position,
                    o.error.theta);
      text << line;
    }
    char line[200];
    std::snprintf(line, sizeof(line),
                  "summary: %d/%zu waypoints reached, worst ground-truth error %.3f m and %.3f rad\n", reached,
                  outcomes_.size(), worst_position, worst_heading);
    text << line;
    ROS_INFO_STREAM("waypoint_follower: final errors\n" << text.str());
    if (!settings_.summary_file.empty())
    {
      std::ofstream(settings_.summary_file) << text.str();
    }
  }

  ros::NodeHandle nh_;
  std::vector<Pose2D> waypoints_;
  ros::Publisher target_pub_;
  ros::Subscriber status_sub_, truth_sub_;
  ros::Timer timer_;
  uav_mdp_nav::ControllerStatus status_;
  Pose2D truth_;
  bool has_truth_ = false, started_ = false;
  size_t current_ = 0;
  ros::Time sent_time_, arrived_since_;
  std::vector<Outcome> outcomes_;
  WaypointFollowerParams settings_;
  NodeDiagnostics diagnostics_;
};
}  // namespace uav_mdp_nav

int main(int argc, char** argv)
{
  return uav_mdp_nav::runNode<uav_mdp_nav::WaypointFollowerNode>(argc, argv, "waypoint_follower");
}
