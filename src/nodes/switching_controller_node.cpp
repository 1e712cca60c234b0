// switching_controller: drives the drone to /controller/target with the paper's switching controller (eq. 7).
// Thin node around core SwitchingController.
//
// Subscribes: pose_topic (nav_msgs/Odometry or geometry_msgs/PoseWithCovarianceStamped, parameter pose_type),
//             controller/target (geometry_msgs/PoseStamped, in world_frame),
//             controller/stop (std_msgs/Empty: drop the target and hold still, IDLE, until the next target)
// Publishes:  cmd_vel (geometry_msgs/Twist at control_rate_hz), controller/status (uav_mdp_nav/ControllerStatus),
//             /diagnostics (the pose's and cmd_vel's rates, the mode: WARN while STOPPED)
// It publishes zero velocity and says why (status.reason, log) whenever the pose is missing, stale or invalid, or
// the target was rejected, and drops its target when time jumps back (a restarted timeline). Parameters: see
// config/switching_controller.yaml.
#include <limits>
#include <mutex>
#include <optional>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <std_msgs/Empty.h>

#include "uav_mdp_nav/ControllerStatus.h"
#include "uav_mdp_nav/core/motion/switching_controller.h"
#include "uav_mdp_nav/ros/conversions.h"
#include "uav_mdp_nav/ros/node_diagnostics.h"
#include "uav_mdp_nav/ros/estimate_fields.h"
#include "uav_mdp_nav/ros/node_main.h"
#include "uav_mdp_nav/ros/param_fields_ros.h"
#include "uav_mdp_nav/ros/param_loading.h"
#include "uav_mdp_nav/ros/switching_controller_params.h"

namespace uav_mdp_nav
{
using namespace core;  // this file glues the core to ROS

/// Sim time going back by more than this (s) is a restarted timeline (a bag looped, the simulator restarted).
constexpr double kClockJumpBackS = 1.0;

class SwitchingControllerNode
{
public:
  SwitchingControllerNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh), cmd_pub_(nh.advertise<geometry_msgs::Twist>("cmd_vel", 10)), diagnostics_(nh, pnh)
  {
    status_pub_ = nh_.advertise<uav_mdp_nav::ControllerStatus>("controller/status", 10);
    try
    {
      controller_.emplace(loadControllerParams(pnh));
      publishEstimateFields(pnh, controller_->params());  // the planner's rollouts must fly alike
      settings_ = loadValidFields<SwitchingControllerNodeParams>(pnh);
    }
    catch (const ParamError& e)
    {
      // Refuse to fly, but leave the drone stopped rather than with whatever command it last had.
      stopBeforeExit();
      throw;
    }
    if (settings_.pose_type == "odometry")
    {
      pose_sub_ = nh_.subscribe(settings_.pose_topic, 10, &SwitchingControllerNode::onOdometry, this);
    }
    else  // pose_with_covariance (validated)
    {
      pose_sub_ = nh_.subscribe(settings_.pose_topic, 10, &SwitchingControllerNode::onPoseWithCovariance, this);
    }
    pose_rate_ = &diagnostics_.addRate(settings_.pose_topic, settings_.min_pose_rate_hz);
    cmd_vel_rate_ = &diagnostics_.addRate("cmd_vel", 0.5 * settings_.control_rate_hz);
    diagnostics_.add("control", [this](DiagnosticStatus& status) { reportMode(status); });
    target_sub_ = nh_.subscribe("controller/target", 10, &SwitchingControllerNode::onTarget, this);
    stop_sub_ = nh_.subscribe("controller/stop", 10, &SwitchingControllerNode::onStop, this);
    timer_ = nh_.createTimer(ros::Duration(1.0 / settings_.control_rate_hz), &SwitchingControllerNode::onTimer, this);
    ROS_INFO("switching_controller: pose from %s (%s), %.0f Hz, epsilon %.3f m",
             nh_.resolveName(settings_.pose_topic).c_str(), settings_.pose_type.c_str(), settings_.control_rate_hz,
             controller_->params().switch_radius_m);
  }

private:
  void stopBeforeExit()
  {
    // Give subscribers a moment to connect so the stop reaches the drone.
    for (int i = 0; i < 10 && ros::ok(); ++i)
    {
      cmd_pub_.publish(geometry_msgs::Twist());
      ros::WallDuration(0.05).sleep();
    }
  }

  void onOdometry(const nav_msgs::Odometry::ConstPtr& msg) { onPose(msg->header, msg->pose.pose); }
  void onPoseWithCovariance(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg)
  {
    onPose(msg->header, msg->pose.pose);
  }

  void onPose(const std_msgs::Header& header, const geometry_msgs::Pose& pose)
  {
    pose_rate_->tick();
    std::lock_guard<std::mutex> lock(mutex_);
    std::string problem = firstNonFiniteField(pose);
    if (!problem.empty())
    {
      problem = "pose on " + settings_.pose_topic + " has non-finite " + problem;
    }
    else if (!header.frame_id.empty() && header.frame_id != settings_.world_frame)
    {
      problem = "pose on " + settings_.pose_topic + " is in frame '" + header.frame_id + "', expected '" +
                settings_.world_frame + "'";
    }
    else
    {
      problem = checkQuaternion(pose.orientation);
    }
    if (!problem.empty())
    {
      pose_problem_ = problem;
      return;
    }
    pose_problem_.clear();
    pose_ = fromMsg(pose);
    // Receipt time, not header stamp: a stamp from a skewed clock must not make a dead stream look fresh.
    pose_time_ = ros::Time::now();
    has_pose_ = true;
  }

  void onTarget(const geometry_msgs::PoseStamped::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    std::string problem = firstNonFiniteField(msg->pose);
    if (!problem.empty())
    {
      problem = "rejected target with non-finite " + problem;
    }
    else if (!msg->header.frame_id.empty() && msg->header.frame_id != settings_.world_frame)
    {
      problem = "rejected target in frame '" + msg->header.frame_id + "', expected '" + settings_.world_frame + "'";
    }
    else if (!(problem = checkQuaternion(msg->pose.orientation)).empty())
    {
      problem = "rejected target: " + problem;
    }
    if (!problem.empty())
    {
      ROS_ERROR("switching_controller: %s; stopping the drone", problem.c_str());
      controller_->clearTarget();
      target_problem_ = problem;
      return;
    }
    target_problem_.clear();
    stop_reason_.clear();
    const Pose2D target = fromMsg(msg->pose);
    controller_->setTarget(target, pose_);
    ROS_INFO("switching_controller: new target (%.2f, %.2f, %.2f)", target.x, target.y, target.theta);
  }

  /// The mission executive (or anyone) stops the drone: no target, zero velocity (IDLE) until the next target.
  void onStop(const std_msgs::Empty::ConstPtr& /*msg*/)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stop_reason_.empty() || controller_->hasTarget())
    {
      ROS_INFO("switching_controller: stop requested on controller/stop: target dropped, zero velocity");
    }
    controller_->clearTarget();
    stop_reason_ = "stopped on controller/stop";
  }

  /// Why the controller cannot act safely now, or empty.
  std::string stopReason(const ros::Time& now) const
  {
    if (!target_problem_.empty())
    {
      return target_problem_;
    }
    if (!pose_problem_.empty())
    {
      return pose_problem_;
    }
    if (!has_pose_)
    {
      return "no pose received on " + settings_.pose_topic + " yet";
    }
    const double age_s = (now - pose_time_).toSec();
    if (age_s > settings_.pose_timeout_s)
    {
      return "pose on " + settings_.pose_topic + " is stale (" + std::to_string(age_s) + " s old, pose_timeout_s " +
             std::to_string(settings_.pose_timeout_s) + ")";
    }
    return {};
  }

  void onTimer(const ros::TimerEvent& event)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const ros::Time now = event.current_real;
    if (!last_tick_.isZero() && now.toSec() < last_tick_.toSec() - kClockJumpBackS)  // seconds: no negative Time
    {
      // The target and the pose belong to the old timeline: drop both, zero velocity until a fresh target.
      ROS_WARN("switching_controller: time jumped back %.1f s: target dropped, zero velocity until a new target",
               (last_tick_ - now).toSec());
      controller_->clearTarget();
      stop_reason_ = "time jumped back: target dropped";
      has_pose_ = false;
    }
    last_tick_ = now;
    uav_mdp_nav::ControllerStatus status;
    status.header.stamp = now;
    status.header.frame_id = settings_.world_frame;
    status.target.x = controller_->target().x;
    status.target.y = controller_->target().y;
    status.target.theta = controller_->target().theta;
    status.position_error_m = status.heading_error_rad = std::numeric_limits<double>::quiet_NaN();

    const std::string reason = stopReason(now);
    if (!reason.empty())
    {
      status.mode = uav_mdp_nav::ControllerStatus::STOPPED;
      status.reason = reason;
      if (reason != last_reason_)
      {
        ROS_WARN("switching_controller: %s: zero velocity", reason.c_str());
      }
      if (controller_->hasTarget())
      {
        controller_->setTarget(controller_->target(), pose_);  // restart DFL from rest once it is safe again
      }
    }
    else
    {
      // dt from the timer (sim or wall time); bounded so a hiccup does not integrate the compensator wildly.
      double dt = (event.current_real - event.last_real).toSec();
      if (!(dt > 0.0) || dt > 5.0 / settings_.control_rate_hz)
      {
        dt = 1.0 / settings_.control_rate_hz;
      }
      const ControlOutput out = controller_->update(pose_, dt);
      status.mode = static_cast<uint8_t>(out.mode);
      status.command = toMsg(out.command);
      if (out.mode != ControlMode::Idle)
      {
        status.position_error_m = out.error.position;
        status.heading_error_rad = out.error.theta;
      }
      else
      {
        status.reason = stop_reason_.empty() ? "no target on controller/target" : stop_reason_;
      }
      if (out.mode == ControlMode::Arrived && last_mode_ != ControlMode::Arrived)
      {
        ROS_INFO("switching_controller: arrived (position error %.3f m, heading error %.3f rad)", out.error.position,
                 out.error.theta);
      }
      last_mode_ = out.mode;
    }
    last_reason_ = reason;
    status.mode_name = status.mode == uav_mdp_nav::ControllerStatus::STOPPED
                           ? "STOPPED"
                           : toString(static_cast<ControlMode>(status.mode));
    cmd_pub_.publish(status.command);
    cmd_vel_rate_->tick();
    status_pub_.publish(status);
    last_status_ = status;
  }

  void reportMode(DiagnosticStatus& status)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const bool stopped = last_status_.mode == uav_mdp_nav::ControllerStatus::STOPPED;
    status.summary(stopped ? DiagnosticStatus::WARN : DiagnosticStatus::OK,
                   last_status_.mode_name + (last_status_.reason.empty() ? "" : ": " + last_status_.reason));
  }

  ros::NodeHandle nh_;
  ros::Publisher cmd_pub_, status_pub_;
  ros::Subscriber pose_sub_, target_sub_, stop_sub_;
  ros::Timer timer_;
  NodeDiagnostics diagnostics_;
  StreamRate *pose_rate_ = nullptr, *cmd_vel_rate_ = nullptr;

  std::mutex mutex_;  // callbacks and the timer may run on different spinner threads
  std::optional<SwitchingController> controller_;
  Pose2D pose_;
  ros::Time pose_time_;
  bool has_pose_ = false;
  ros::Time last_tick_;  // the timer's last time: a later tick before it is a jump back
  std::string pose_problem_, target_problem_, last_reason_, stop_reason_;
  ControlMode last_mode_ = ControlMode::Idle;
  uav_mdp_nav::ControllerStatus last_status_;  // for /diagnostics

  SwitchingControllerNodeParams settings_;
};
}  // namespace uav_mdp_nav

int main(int argc, char** argv)
{
  return uav_mdp_nav::runNode<uav_mdp_nav::SwitchingControllerNode>(argc, argv, "switching_controller");
}
