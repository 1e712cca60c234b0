// bebop_adapter: the real Parrot Bebop2 behind the bebop_autonomy driver, seen as the unicycle our stack flies.
// Thin node around core BebopCommandScaling, BebopOdometryAdapter and the safety core (FlightStateGate,
// BatteryMonitor, CommandMux, EstopLatch, safeCommand, FlightPhases).
//
// Subscribes: cmd_vel (geometry_msgs/Twist: V = linear.x m/s, w = angular.z rad/s), teleop/cmd_vel (the same, an
//             operator's: beats cmd_vel while younger than teleop_timeout_s), bebop/odom (nav_msgs/Odometry, the
//             driver's, about 5 Hz), bebop/states/ardrone3/PilotingState/FlyingStateChanged and
//             bebop/states/common/CommonState/BatteryStateChanged (the driver's, latched; vendored as
//             uav_mdp_nav/Ardrone3PilotingStateFlyingStateChanged and CommonCommonStateBatteryStateChanged with the
//             same md5sums), estop and estop_reset (std_msgs/Empty), mission/status (uav_mdp_nav/MissionStatus,
//             with land_at_mission_end)
// Publishes:  bebop/cmd_vel (geometry_msgs/Twist, normalized to [-1, 1], at command_rate_hz: the driver zeroes a
//             command older than its own cmd_vel_timeout, 0.2 s), odom (nav_msgs/Odometry: planar pose,
//             twist.linear.x = V, twist.angular.z = w, as ekf_localization consumes) and its tf odom_frame ->
//             base_frame at the odom stamp (REP-105; publish_odom_tf), bebop/takeoff and bebop/land
//             (std_msgs/Empty: auto_takeoff at start, land_on_shutdown on Ctrl-C, on low battery, on the e-stop, at
//             the mission's end), bebop/flight_phase (std_msgs/String, latched: FlightPhases), /diagnostics (the
//             rates of cmd_vel, bebop/odom and bebop/cmd_vel; the flight: state, phase, battery, command source)
// It sends the zero command (the Bebop hovers in place on its own) until the driver reports hovering or flying,
// while the e-stop is latched, and without a fresh valid command (none yet, older than its timeout, or NaN/inf).
// The e-stop lands at once and latches until estop_reset once landed, or a restart. Parameters: see
// config/bebop_adapter.yaml; the safety rules: docs/nodes/bebop_adapter.md.
#include <atomic>
#include <csignal>
#include <optional>
#include <sstream>
#include <string>

#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <std_msgs/Empty.h>
#include <std_msgs/String.h>
#include <tf2_ros/transform_broadcaster.h>

#include "uav_mdp_nav/Ardrone3PilotingStateFlyingStateChanged.h"
#include "uav_mdp_nav/CommonCommonStateBatteryStateChanged.h"
#include "uav_mdp_nav/MissionStatus.h"
#include "uav_mdp_nav/core/bebop/battery_monitor.h"
#include "uav_mdp_nav/core/bebop/bebop_command_scaling.h"
#include "uav_mdp_nav/core/bebop/bebop_odometry.h"
#include "uav_mdp_nav/core/bebop/command_mux.h"
#include "uav_mdp_nav/core/bebop/estop_latch.h"
#include "uav_mdp_nav/core/bebop/flight_phases.h"
#include "uav_mdp_nav/core/bebop/flight_state_gate.h"
#include "uav_mdp_nav/core/bebop/safe_command.h"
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
  int odom_in = 0, odom_out = 0, teleop_commands = 0;
};

double wallNowS()
{
  return ros::WallTime::now().toSec();
}

/// A mission is under way in these phases of mission/status; it has ended in SUCCEEDED and ABORTED.
bool missionFlying(uint8_t phase)
{
  return phase >= MissionStatus::PLANNING && phase <= MissionStatus::HOLDING;
}
bool missionEnded(uint8_t phase)
{
  return phase == MissionStatus::SUCCEEDED || phase == MissionStatus::ABORTED;
}
}  // namespace

class BebopAdapterNode
{
public:
  BebopAdapterNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh),
      diagnostics_(nh, pnh),
      scaling_(loadScalingParams(pnh)),
      odometry_(loadOdometryParams(pnh)),
      settings_(loadValidFields<BebopAdapterParams>(pnh)),
      battery_(settings_.land_battery_percent),
      mux_(settings_.cmd_vel_timeout_s, settings_.teleop_timeout_s)
  {
    cmd_vel_rate_ = &diagnostics_.addRate("cmd_vel", settings_.min_cmd_vel_rate_hz);
    bebop_odom_rate_ = &diagnostics_.addRate("bebop/odom", settings_.min_bebop_odom_rate_hz);
    bebop_cmd_rate_ = &diagnostics_.addRate("bebop/cmd_vel", 0.5 * settings_.command_rate_hz);
    diagnostics_.add("flight", [this](DiagnosticStatus& status) { reportFlight(status); });

    bebop_cmd_pub_ = nh_.advertise<geometry_msgs::Twist>("bebop/cmd_vel", 1);
    takeoff_pub_ = nh_.advertise<std_msgs::Empty>("bebop/takeoff", 1);
    land_pub_ = nh_.advertise<std_msgs::Empty>("bebop/land", 1);
    phase_pub_ = nh_.advertise<std_msgs::String>("bebop/flight_phase", 1, true);
    odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odom", 20);
    cmd_sub_ = nh_.subscribe("cmd_vel", 10, &BebopAdapterNode::onCommand, this);
    teleop_sub_ = nh_.subscribe("teleop/cmd_vel", 10, &BebopAdapterNode::onTeleop, this);
    bebop_odom_sub_ = nh_.subscribe("bebop/odom", 20, &BebopAdapterNode::onBebopOdometry, this);
    flying_state_sub_ = nh_.subscribe("bebop/states/ardrone3/PilotingState/FlyingStateChanged", 10,
                                      &BebopAdapterNode::onFlyingState, this);
    battery_sub_ =
        nh_.subscribe("bebop/states/common/CommonState/BatteryStateChanged", 10, &BebopAdapterNode::onBattery, this);
    estop_sub_ = nh_.subscribe("estop", 10, &BebopAdapterNode::onEstop, this);
    estop_reset_sub_ = nh_.subscribe("estop_reset", 10, &BebopAdapterNode::onEstopReset, this);
    if (settings_.land_at_mission_end)
    {
      mission_sub_ = nh_.subscribe("mission/status", 10, &BebopAdapterNode::onMissionStatus, this);
    }
    publishPhase();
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
    ROS_INFO(
        "bebop_adapter: zero command until %s reports hovering or flying; %s beats cmd_vel for %.2f s "
        "(teleop_timeout_s); landing at %.0f%% battery (land_battery_percent)%s; e-stop on %s, reset on %s",
        flying_state_sub_.getTopic().c_str(), teleop_sub_.getTopic().c_str(), settings_.teleop_timeout_s,
        settings_.land_battery_percent, settings_.land_at_mission_end ? " and at the mission's end" : "",
        estop_sub_.getTopic().c_str(), estop_reset_sub_.getTopic().c_str());
  }

private:
  /// cmd_vel or teleop/cmd_vel as the driver's command; NaN/inf gives the zero command (hover) and an error.
  BebopCommand scaled(const geometry_msgs::Twist& msg, const char* topic)
  {
    const std::string bad = firstNonFiniteField(msg);
    if (!bad.empty())
    {
      ++stats_.rejected;
      UAV_ERROR_THROTTLE(1.0, "bebop_adapter: %s has non-finite %s: sending the zero command (hover)", topic,
                         bad.c_str());
      return BebopCommand{};
    }
    const BebopCommandResult result = scaling_.toNormalized(fromMsg(msg));
    stats_.saturated += result.saturated() ? 1 : 0;
    stats_.forward_saturated += result.forward_saturated ? 1 : 0;
    stats_.yaw_saturated += result.yaw_saturated ? 1 : 0;
    if (result.saturated())
    {
      UAV_WARN_THROTTLE(5.0,
                        "bebop_adapter: %s (%.3f m/s, %.3f rad/s) needs linear.x %.2f, angular.z %.2f: clamped "
                        "to [-1, 1] (%.2f m/s, %.2f rad/s at full scale)",
                        topic, msg.linear.x, msg.angular.z, result.unclamped.forward, result.unclamped.yaw,
                        scaling_.params().fullTiltSpeedMps(), scaling_.params().maxYawRateRadps());
    }
    return result.command;
  }

  void onCommand(const geometry_msgs::Twist::ConstPtr& msg)
  {
    cmd_vel_rate_->tick();
    ++stats_.commands;
    mux_.setAutonomy(scaled(*msg, "cmd_vel"), wallNowS());
  }

  void onTeleop(const geometry_msgs::Twist::ConstPtr& msg)
  {
    ++stats_.teleop_commands;
    mux_.setTeleop(scaled(*msg, "teleop/cmd_vel"), wallNowS());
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

  void onFlyingState(const Ardrone3PilotingStateFlyingStateChanged::ConstPtr& msg)
  {
    const std::optional<BebopFlyingState> previous = flight_.state();
    if (!flight_.update(msg->state, wallNowS()))
    {
      UAV_ERROR_THROTTLE(1.0, "bebop_adapter: %s: unknown state %d (0..8): keeping %s",
                         flying_state_sub_.getTopic().c_str(), msg->state, flight_.describe());
      return;
    }
    if (flight_.state() != previous)
    {
      ROS_INFO("bebop_adapter: the driver reports %s%s", flight_.describe(),
               flight_.velocityAllowed() ? ": velocity commands pass" : ": sending the zero command");
    }
    phases_.onFlyingState(*flight_.state());
    publishPhase();
  }

  void onBattery(const CommonCommonStateBatteryStateChanged::ConstPtr& msg)
  {
    const BatteryUpdate update = battery_.update(msg->percent, wallNowS());
    if (!update.error.empty())
    {
      UAV_ERROR_THROTTLE(1.0, "bebop_adapter: %s: %s", battery_sub_.getTopic().c_str(), update.error.c_str());
      return;
    }
    if (update.land)
    {
      ROS_ERROR("bebop_adapter: battery at %d%%, at or below land_battery_percent %.0f%%: landing (%s)", msg->percent,
                settings_.land_battery_percent, land_pub_.getTopic().c_str());
      land("low battery");
    }
  }

  void onEstop(const std_msgs::Empty::ConstPtr&)
  {
    const bool first = estop_.engage(wallNowS());
    // At once, not at the next command tick; each e-stop message repeats the landing.
    bebop_cmd_pub_.publish(toTwist(BebopCommand{}));
    land("e-stop");
    if (first)
    {
      ROS_ERROR(
          "bebop_adapter: e-stop (%s): zero command and %s sent; no velocity until %s once landed, or a "
          "restart",
          estop_sub_.getTopic().c_str(), land_pub_.getTopic().c_str(), estop_reset_sub_.getTopic().c_str());
    }
  }

  void onEstopReset(const std_msgs::Empty::ConstPtr&)
  {
    if (!estop_.engaged())
    {
      ROS_INFO("bebop_adapter: %s: the e-stop is not engaged", estop_reset_sub_.getTopic().c_str());
    }
    else if (estop_.reset(flight_.state()))
    {
      ROS_WARN("bebop_adapter: e-stop released (%s): commands pass once the drone flies again",
               estop_reset_sub_.getTopic().c_str());
    }
    else
    {
      ROS_ERROR("bebop_adapter: e-stop reset refused: the driver reports %s, not landed", flight_.describe());
    }
  }

  void onMissionStatus(const MissionStatus::ConstPtr& msg)
  {
    const bool ended = missionFlying(mission_phase_) && missionEnded(msg->phase);
    mission_phase_ = msg->phase;
    if (ended && (phases_.phase() == FlightPhase::Airborne || phases_.phase() == FlightPhase::TakingOff))
    {
      ROS_WARN("bebop_adapter: the mission ended (%s: %s): landing (land_at_mission_end)", msg->phase_name.c_str(),
               msg->message.c_str());
      land("mission end");
    }
  }

  void land(const std::string& reason)
  {
    land_pub_.publish(std_msgs::Empty());
    phases_.onLandSent(reason);
    publishPhase();
  }

  void publishPhase()
  {
    const std::string phase = phases_.describe();
    if (phase != published_phase_)
    {
      std_msgs::String msg;
      msg.data = phase;
      phase_pub_.publish(msg);
      published_phase_ = phase;
    }
  }

  void reportFlight(DiagnosticStatus& status)
  {
    const double now_s = wallNowS();
    const SafeCommand sent = safeCommand(mux_.select(now_s), flight_, estop_);
    status.add("flying state", flight_.describe());
    status.add("flight phase", phases_.describe());
    status.add("battery percent", battery_.percent() ? std::to_string(*battery_.percent()) : "no report yet");
    status.add("command source", toString(sent.source));
    status.add("command held", sent.held.empty() ? "no" : sent.held);
    status.add("e-stop", estop_.engaged() ? "latched" : "released");
    if (estop_.engaged())
    {
      status.summary(DiagnosticStatus::ERROR, "e-stop latched: " + phases_.describe());
    }
    else if (flight_.state() == BebopFlyingState::Emergency)
    {
      status.summary(DiagnosticStatus::ERROR, "the driver reports an emergency");
    }
    else if (battery_.low())
    {
      status.summary(DiagnosticStatus::WARN, "low battery: " + phases_.describe());
    }
    else if (!flight_.state())
    {
      status.summary(DiagnosticStatus::WARN, "no flying state from the driver yet: zero command");
    }
    else
    {
      status.summary(DiagnosticStatus::OK, phases_.describe() + ", commands from " + toString(sent.source));
    }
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
    const double now_s = wallNowS();
    const bool fresh = mux_.autonomyFresh(now_s);
    const bool has_command = mux_.hasAutonomy();
    if (!fresh && has_command && !timed_out_)
    {
      ++stats_.timeouts;
      ROS_WARN("bebop_adapter: no cmd_vel for %.2f s (cmd_vel_timeout_s): sending the zero command (hover)",
               settings_.cmd_vel_timeout_s);
    }
    if (fresh && timed_out_)
    {
      ROS_INFO("bebop_adapter: cmd_vel resumed");
    }
    timed_out_ = has_command && !fresh;

    const SafeCommand sent = safeCommand(mux_.select(now_s), flight_, estop_);
    if (sent.source != last_source_ && (sent.source == CommandSource::Teleop || last_source_ == CommandSource::Teleop))
    {
      ROS_WARN("bebop_adapter: commands from %s (%s)", toString(sent.source),
               sent.source == CommandSource::Teleop ? "teleop/cmd_vel beats cmd_vel" : "teleop/cmd_vel timed out");
    }
    last_source_ = sent.source;
    bebop_cmd_pub_.publish(toTwist(sent.command));
    bebop_cmd_rate_->tick();
  }

  void tryTakeoff()
  {
    if (estop_.engaged() || battery_.low())
    {
      takeoff_done_ = true;
      ROS_ERROR("bebop_adapter: auto_takeoff: not taking off (%s)", estop_.engaged() ? "e-stop" : "low battery");
    }
    else if (takeoff_pub_.getNumSubscribers() > 0)
    {
      takeoff_pub_.publish(std_msgs::Empty());
      takeoff_done_ = true;
      phases_.onTakeoffSent();
      publishPhase();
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
      land("shutdown");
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
        "%d timeouts to hover; bebop/odom %d in, %d out; %d teleop/cmd_vel; %s, battery %s",
        settings_.stats_period_s, stats_.commands, percent(stats_.saturated), percent(stats_.forward_saturated),
        percent(stats_.yaw_saturated), stats_.rejected, stats_.timeouts, stats_.odom_in, stats_.odom_out,
        stats_.teleop_commands, phases_.describe().c_str(),
        battery_.percent() ? (std::to_string(*battery_.percent()) + "%").c_str() : "not reported");
    stats_ = AdapterStats{};
  }

  ros::NodeHandle nh_;
  ros::Publisher bebop_cmd_pub_, takeoff_pub_, land_pub_, phase_pub_, odom_pub_;
  ros::Subscriber cmd_sub_, teleop_sub_, bebop_odom_sub_, flying_state_sub_, battery_sub_, estop_sub_, estop_reset_sub_,
      mission_sub_;
  ros::WallTimer command_timer_, stats_timer_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  NodeDiagnostics diagnostics_;
  StreamRate *cmd_vel_rate_ = nullptr, *bebop_odom_rate_ = nullptr, *bebop_cmd_rate_ = nullptr;

  const BebopCommandScaling scaling_;
  BebopOdometryAdapter odometry_;
  const BebopAdapterParams settings_;
  FlightStateGate flight_;
  BatteryMonitor battery_;
  CommandMux mux_;
  EstopLatch estop_;
  FlightPhases phases_;
  CommandSource last_source_ = CommandSource::None;
  uint8_t mission_phase_ = MissionStatus::IDLE;
  std::string published_phase_;
  ros::WallTime start_;
  bool timed_out_ = false, takeoff_done_ = false;
  AdapterStats stats_;
};
}  // namespace uav_mdp_nav

int main(int argc, char** argv)
{
  return uav_mdp_nav::runNode<uav_mdp_nav::BebopAdapterNode>(argc, argv, "bebop_adapter",
                                                             ros::init_options::NoSigintHandler);
}
