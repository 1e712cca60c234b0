// cmd_vel_watchdog: the drone side's guard on the link to the ground station (docs/two_hosts.md). It sits between
// the controller and the drone and passes velocity commands only while the executive's heartbeat is fresh, by this
// node's own clock (core judgeHeartbeat); otherwise it holds the drone: zero velocity (the Bebop's hover) at
// stop_rate_hz until a heartbeat arrives again.
//
// Subscribes: cmd_vel_in (geometry_msgs/Twist, the controller's), heartbeat (std_msgs/Header, mission_executive's)
// Publishes:  cmd_vel (geometry_msgs/Twist: cmd_vel_in while the heartbeat is fresh, else zero),
//             /diagnostics (the heartbeat's rate; the link: WARN before the first heartbeat, ERROR while held)
// Parameters: config/cmd_vel_watchdog.yaml; heartbeat_timeout_s and stop_rate_hz also through dynamic_reconfigure.
#include <mutex>
#include <optional>
#include <string>

#include <geometry_msgs/Twist.h>
#include <ros/ros.h>
#include <std_msgs/Header.h>

#include "uav_mdp_nav/core/mission/heartbeat_watchdog.h"
#include "uav_mdp_nav/ros/cmd_vel_watchdog_params.h"
#include "uav_mdp_nav/ros/node_diagnostics.h"
#include "uav_mdp_nav/ros/node_main.h"
#include "uav_mdp_nav/ros/param_fields_ros.h"
#include "uav_mdp_nav/ros/reconfigurable_params.h"

namespace uav_mdp_nav
{
class CmdVelWatchdogNode
{
public:
  CmdVelWatchdogNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : cmd_pub_(nh.advertise<geometry_msgs::Twist>("cmd_vel", 10)),
      settings_(loadValidFields<CmdVelWatchdogParams>(pnh)),
      diagnostics_(nh, pnh),
      heartbeat_rate_(diagnostics_.addRate("heartbeat", settings_.min_heartbeat_rate_hz))
  {
    diagnostics_.add("link", [this](DiagnosticStatus& status) { reportLink(status); });
    heartbeat_sub_ = nh.subscribe("heartbeat", 10, &CmdVelWatchdogNode::onHeartbeat, this);
    cmd_sub_ = nh.subscribe("cmd_vel_in", 10, &CmdVelWatchdogNode::onCommand, this);
    timer_ = nh.createTimer(ros::Duration(1.0 / settings_.stop_rate_hz), &CmdVelWatchdogNode::onTimer, this);
    reconfigure_.emplace(pnh, "cmd_vel_watchdog parameter", settings_,
                         [this](const CmdVelWatchdogParams& accepted) { onReconfigure(accepted); });
    ROS_INFO("cmd_vel_watchdog: %s -> %s while %s is younger than %.2f s", nh.resolveName("cmd_vel_in").c_str(),
             nh.resolveName("cmd_vel").c_str(), nh.resolveName("heartbeat").c_str(), settings_.heartbeat_timeout_s);
  }

private:
  void onReconfigure(const CmdVelWatchdogParams& accepted)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    settings_ = accepted;
    timer_.setPeriod(ros::Duration(1.0 / settings_.stop_rate_hz));
  }

  void onHeartbeat(const std_msgs::Header::ConstPtr& /*msg*/)
  {
    heartbeat_rate_.tick();
    std::lock_guard<std::mutex> lock(mutex_);
    // Arrival by this node's clock: the sender's stamp is the ground host's clock, which may lag or stop.
    last_heartbeat_s_ = ros::Time::now().toSec();
  }

  void onCommand(const geometry_msgs::Twist::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (judge().pass)
    {
      cmd_pub_.publish(*msg);
    }
  }

  void onTimer(const ros::TimerEvent& /*event*/)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!judge().pass)
    {
      cmd_pub_.publish(geometry_msgs::Twist());
    }
  }

  /// The verdict now, logging each change between passing and holding.
  core::HeartbeatVerdict judge()
  {
    core::HeartbeatVerdict verdict =
        core::judgeHeartbeat(last_heartbeat_s_, ros::Time::now().toSec(), settings_.heartbeat_timeout_s);
    if (verdict.pass != passing_ || first_verdict_)
    {
      if (verdict.pass)
      {
        ROS_INFO("cmd_vel_watchdog: heartbeat fresh: passing cmd_vel_in");
      }
      else if (verdict.ever)
      {
        ROS_ERROR("cmd_vel_watchdog: %s: holding the drone (zero cmd_vel)", verdict.reason.c_str());
      }
      else
      {
        ROS_WARN("cmd_vel_watchdog: %s: holding the drone (zero cmd_vel)", verdict.reason.c_str());
      }
      passing_ = verdict.pass;
      first_verdict_ = false;
    }
    return verdict;
  }

  void reportLink(DiagnosticStatus& status)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const core::HeartbeatVerdict verdict = judge();
    if (verdict.pass)
    {
      status.summary(DiagnosticStatus::OK, "heartbeat fresh: passing cmd_vel_in");
    }
    else
    {
      status.summary(verdict.ever ? DiagnosticStatus::ERROR : DiagnosticStatus::WARN,
                     "holding the drone: " + verdict.reason);
    }
    status.add("heartbeat age (s)", verdict.age_s);
    status.add("heartbeat_timeout_s", settings_.heartbeat_timeout_s);
  }

  ros::Publisher cmd_pub_;
  ros::Subscriber heartbeat_sub_, cmd_sub_;
  ros::Timer timer_;
  CmdVelWatchdogParams settings_;
  NodeDiagnostics diagnostics_;
  StreamRate& heartbeat_rate_;
  std::optional<ReconfigurableParams<CmdVelWatchdogParams>> reconfigure_;

  std::mutex mutex_;  // callbacks and the timer may run on different spinner threads
  std::optional<double> last_heartbeat_s_;
  bool passing_ = false, first_verdict_ = true;
};
}  // namespace uav_mdp_nav

int main(int argc, char** argv)
{
  return uav_mdp_nav::runNode<uav_mdp_nav::CmdVelWatchdogNode>(argc, argv, "cmd_vel_watchdog");
}
