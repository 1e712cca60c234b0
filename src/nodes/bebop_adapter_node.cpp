// bebop_adapter: the real Parrot Bebop2 behind the bebop_autonomy driver, seen as the unicycle our stack flies.
// Thin node around core BebopCommandScaling and BebopOdometryAdapter.
//
// Subscribes: cmd_vel (geometry_msgs/Twist: V = linear.x m/s, w = angular.z rad/s), bebop/odom (nav_msgs/Odometry,
//             the driver's, about 5 Hz)
// Publishes:  bebop/cmd_vel (geometry_msgs/Twist, normalized to [-1, 1], at command_rate_hz: the driver zeroes a
//             command older than its own cmd_vel_timeout, 0.2 s), odom (nav_msgs/Odometry: planar pose,
//             twist.linear.x = V, twist.angular.z = w, as ekf_localization consumes) and its tf odom_frame ->
//             base_frame at the odom stamp (REP-105; publish_odom_tf), bebop/takeoff and bebop/land
//             (std_msgs/Empty: auto_takeoff at start, land_on_shutdown on Ctrl-C), /diagnostics (the rates of
//             cmd_vel, bebop/odom and bebop/cmd_vel)
// Without a fresh valid cmd_vel (none yet, older than cmd_vel_timeout_s, or NaN/inf) it keeps sending the zero
// command: the Bebop hovers in place on its own. Parameters: see config/bebop_adapter.yaml.
#include <atomic>
#include <csignal>
#include <sstream>
#include <string>

#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <std_msgs/Empty.h>
#include <tf2_ros/transform_broadcaster.h>

#include "uav_mdp_nav/core/bebop/bebop_command_scaling.h"
#include "uav_mdp_nav/core/bebop/bebop_odometry.h"
#include "uav_mdp_nav/ros/bebop_adapter_params.h"
#include "uav_mdp_nav/ros/conversions.h"
#include "uav_mdp_nav/ros/frame_transforms.h"
#include "uav_mdp_nav/ros/log_throttle.h"
#include "uav_mdp_nav/ros/node_diagnostics.h"
#include "uav_mdp_nav/ros/node_main.h"
#include "uav_mdp_nav/ros/param_fields_ros.h"
#include "uav_mdp_nav/ros/param_loading.h"

namespace uav_mdp_nav
{
using namespace core;  // this file glues the core to ROS

namespace
{
/// Set by SIGINT/SIGTERM; the command timer lands the drone and shuts the node down (a signal handler may not
/// publish).
std::atomic<bool> g_stop_requested{false};
void requestStop(int)
{
  g_stop_requested = true;
}

BebopCommandScalingParams loadScalingParams(const ros::NodeHandle& pnh)
{
  return loadValidFields<BebopCommandScalingParams>(pnh);
}

BebopOdometryParams loadOdometryParams(const ros::NodeHandle& pnh)
{
  return loadValidFields<BebopOdometryParams>(pnh);
}

geometry_msgs::Twist toTwist(const BebopCommand& command)
{
  geometry_msgs::Twist msg;  // linear.y (roll) and linear.z (vertical) stay zero: the firmware holds altitude
  msg.linear.x = command.forward;
  msg.angular.z = command.yaw;
  return msg;
}

/// Counts for the periodic log line.
struct AdapterStats
{
  int commands = 0, saturated = 0, forward_saturated = 0, yaw_saturated = 0, rejected = 0, timeouts = 0;
  int odom_in = 0, odom_out = 0;
};
}  // namespace

class BebopAdapterNode
{
public:
  BebopAdapterNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh), diagnostics_(nh, pnh), scaling_(loadScalingParams(pnh)), odometry_(loadOdometryParams(pnh))
  {
    settings_ = loadValidFields<BebopAdapterParams>(pnh);
    cmd_vel_rate_ = &diagnostics_.addRate("cmd_vel", settings_.min_cmd_vel_rate_hz);
    bebop_odom_rate_ = &diagnostics_.addRate("bebop/odom", settings_.min_bebop_odom_rate_hz);
    bebop_cmd_rate_ = &diagnostics_.addRate("bebop/cmd_vel", 0.5 * settings_.command_rate_hz);

    bebop_cmd_pub_ = nh_.advertise<geometry_msgs::Twist>("bebop/cmd_vel", 1);
    takeoff_pub_ = nh_.advertise<std_msgs::Empty>("bebop/takeoff", 1);
    land_pub_ = nh_.advertise<std_msgs::Empty>("bebop/land", 1);
    odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odom", 20);
    cmd_sub_ = nh_.subscribe("cmd_vel", 10, &BebopAdapterNode::onCommand, this);
    bebop_odom_sub_ = nh_.subscribe("bebop/odom", 20, &BebopAdapterNode::onBebopOdometry, this);
    // Wall time: the drone and its driver live in it, and a stalled /clock must not stall the hover command.
    start_ = ros::WallTime::now();
    command_timer_ =
        nh_.createWallTimer(ros::WallDuration(1.0 / settings_.command_rate_hz), &BebopAdapterNode::onTimer, this);
    stats_timer_ =
        nh_.createWallTimer(ros::WallDuration(settings_.stats_period_s), &BebopAdapterNode::onStatsTimer, this);
    std::signal(SIGINT, requestStop);
    std::signal(SIGTERM, requestStop);

    const BebopCommandScalingParams& p = scaling_.params();
    ROS_INFO(
        "bebop_adapter: max tilt %.1f deg x %.3f m/s per deg = %.2f m/s at linear.x 1, max rotation %.0f deg/s "
        "(%.2f rad/s) at angular.z 1; %s at %.0f Hz, hover after %.2f s without cmd_vel; auto_takeoff %s, "
        "land_on_shutdown %s",
        p.max_tilt_deg, p.speed_per_tilt_mps_per_deg, p.fullTiltSpeedMps(), p.max_rotation_speed_deg_s,
        p.maxYawRateRadps(), bebop_cmd_pub_.getTopic().c_str(), settings_.command_rate_hz, settings_.cmd_vel_timeout_s,
        settings_.auto_takeoff ? "true" : "false", settings_.land_on_shutdown ? "true" : "false");
  }

private:
  void onCommand(const geometry_msgs::Twist::ConstPtr& msg)
  {
    cmd_vel_rate_->tick();
    last_command_time_ = ros::WallTime::now();
    has_command_ = true;
    ++stats_.commands;
    const std::string bad = firstNonFiniteField(*msg);
    if (!bad.empty())
    {
      command_ = BebopCommand{};
      ++stats_.rejected;
      UAV_ERROR_THROTTLE(1.0, "bebop_adapter: cmd_vel has non-finite %s: sending the zero command (hover)",
                         bad.c_str());
      return;
    }
    const BebopCommandResult result = scaling_.toNormalized(fromMsg(*msg));
    command_ = result.command;
    stats_.saturated += result.saturated() ? 1 : 0;
    stats_.forward_saturated += result.forward_saturated ? 1 : 0;
    stats_.yaw_saturated += result.yaw_saturated ? 1 : 0;
    if (result.saturated())
    {
      UAV_WARN_THROTTLE(5.0,
                        "bebop_adapter: cmd_vel (%.3f m/s, %.3f rad/s) needs linear.x %.2f, angular.z %.2f: clamped "
                        "to [-1, 1] (%.2f m/s, %.2f rad/s at full scale)",
                        msg->linear.x, msg->angular.z, result.unclamped.forward, result.unclamped.yaw,
                        scaling_.params().fullTiltSpeedMps(), scaling_.params().maxYawRateRadps());
    }
  }

  void onBebopOdometry(const nav_msgs::Odometry::ConstPtr& msg)
  {
    bebop_odom_rate_->tick();
    ++stats_.odom_in;
    std::string problem = firstNonFiniteField(msg->pose.pose);
    if (!problem.empty())
    {
      problem = "non-finite pose.pose." + problem;
    }
    else if (!(problem = checkQuaternion(msg->pose.pose.orientation)).empty())
    {
      problem = "pose.pose.orientation: " + problem;
    }
    if (!problem.empty())
    {
      UAV_ERROR_THROTTLE(1.0, "bebop_adapter: rejected bebop/odom: %s", problem.c_str());
      return;
    }
    BebopOdometryInput input;
    input.time_s = msg->header.stamp.toSec();
    input.pose = fromMsg(msg->pose.pose);
    input.linear_x_mps = msg->twist.twist.linear.x;
    input.linear_y_mps = msg->twist.twist.linear.y;
    input.angular_z_radps = msg->twist.twist.angular.z;
    const BebopOdometryResult result = odometry_.update(input);
    if (result.rejected)
    {
      UAV_ERROR_THROTTLE(1.0, "bebop_adapter: rejected bebop/odom: %s", result.reason.c_str());
      return;
    }
    if (!result.reading)
    {
      ROS_INFO("bebop_adapter: bebop/odom: %s", result.reason.c_str());
      return;
    }
    nav_msgs::Odometry out;
    out.header.stamp = msg->header.stamp;
    out.header.frame_id = settings_.odom_frame;
    out.child_frame_id = settings_.base_frame;
    out.pose.pose = toMsg(result.reading->pose);
    out.twist.twist = toMsg(result.reading->velocity);
    out.twist.twist.linear.y = result.reading->lateral_speed_mps;  // for inspection; the unicycle EKF ignores it
    odom_pub_.publish(out);
    if (settings_.publish_odom_tf)
    {
      tf_broadcaster_.sendTransform(odometryTransform(out));
    }
    ++stats_.odom_out;
  }

  void onTimer(const ros::WallTimerEvent&)
  {
    if (g_stop_requested)
    {
      stopAndShutdown();
      return;
    }
    if (settings_.auto_takeoff && !takeoff_done_)
    {
      tryTakeoff();
    }
    BebopCommand command;  // zero: the Bebop hovers
    const bool fresh =
        has_command_ && (ros::WallTime::now() - last_command_time_).toSec() <= settings_.cmd_vel_timeout_s;
    if (fresh)
    {
      command = command_;
    }
    else if (has_command_ && !timed_out_)
    {
      ++stats_.timeouts;
      ROS_WARN("bebop_adapter: no cmd_vel for %.2f s (cmd_vel_timeout_s): sending the zero command (hover)",
               settings_.cmd_vel_timeout_s);
    }
    if (fresh && timed_out_)
    {
      ROS_INFO("bebop_adapter: cmd_vel resumed");
    }
    timed_out_ = has_command_ && !fresh;
    bebop_cmd_pub_.publish(toTwist(command));
    bebop_cmd_rate_->tick();
  }

  void tryTakeoff()
  {
    if (takeoff_pub_.getNumSubscribers() > 0)
    {
      takeoff_pub_.publish(std_msgs::Empty());
      takeoff_done_ = true;
      ROS_WARN("bebop_adapter: auto_takeoff: sent %s", takeoff_pub_.getTopic().c_str());
    }
    else if ((ros::WallTime::now() - start_).toSec() > settings_.takeoff_wait_s)
    {
      takeoff_done_ = true;  // a take-off long after the start would surprise whoever stands near the drone
      ROS_ERROR("bebop_adapter: auto_takeoff: nobody subscribes %s after %.0f s (takeoff_wait_s): not taking off",
                takeoff_pub_.getTopic().c_str(), settings_.takeoff_wait_s);
    }
  }

  void stopAndShutdown()
  {
    command_timer_.stop();
    bebop_cmd_pub_.publish(toTwist(BebopCommand{}));
    if (settings_.land_on_shutdown)
    {
      land_pub_.publish(std_msgs::Empty());
      ROS_WARN("bebop_adapter: shutting down: sent the zero command and %s", land_pub_.getTopic().c_str());
    }
    else
    {
      ROS_WARN("bebop_adapter: shutting down: sent the zero command (hover); not landing (land_on_shutdown false)");
    }
    // Let the messages leave before the connections close.
    ros::WallDuration(0.3).sleep();
    ros::shutdown();
  }

  void onStatsTimer(const ros::WallTimerEvent&)
  {
    const auto percent = [this](int n) { return stats_.commands > 0 ? 100.0 * n / stats_.commands : 0.0; };
    ROS_INFO(
        "bebop_adapter: last %.0f s: %d cmd_vel, %.1f%% saturated (forward %.1f%%, yaw %.1f%%), %d rejected, "
        "%d timeouts to hover; bebop/odom %d in, %d out",
        settings_.stats_period_s, stats_.commands, percent(stats_.saturated), percent(stats_.forward_saturated),
        percent(stats_.yaw_saturated), stats_.rejected, stats_.timeouts, stats_.odom_in, stats_.odom_out);
    stats_ = AdapterStats{};
  }

  ros::NodeHandle nh_;
  ros::Publisher bebop_cmd_pub_, takeoff_pub_, land_pub_, odom_pub_;
  ros::Subscriber cmd_sub_, bebop_odom_sub_;
  ros::WallTimer command_timer_, stats_timer_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  NodeDiagnostics diagnostics_;
  StreamRate *cmd_vel_rate_ = nullptr, *bebop_odom_rate_ = nullptr, *bebop_cmd_rate_ = nullptr;

  const BebopCommandScaling scaling_;
  BebopOdometryAdapter odometry_;
  BebopCommand command_;
  ros::WallTime last_command_time_, start_;
  bool has_command_ = false, timed_out_ = false, takeoff_done_ = false;
  AdapterStats stats_;

  BebopAdapterParams settings_;
};
}  // namespace uav_mdp_nav

int main(int argc, char** argv)
{
  return uav_mdp_nav::runNode<uav_mdp_nav::BebopAdapterNode>(argc, argv, "bebop_adapter",
                                                             ros::init_options::NoSigintHandler);
}
