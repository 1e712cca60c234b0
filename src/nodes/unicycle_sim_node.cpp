// unicycle_sim: the kinematic stand-in for the Bebop2 (paper eq. 3-4). Thin node around core UnicycleSimulator.
//
// Subscribes: cmd_vel (geometry_msgs/Twist; linear.x = V, angular.z = w; non-finite values stop the drone)
// Publishes:  ground_truth/odom (nav_msgs/Odometry, frame map_frame: the true pose, evaluation only; its twist is
//             the command being flown), odom (nav_msgs/Odometry at odom_rate_hz: noisy velocity readings like the
//             Bebop's optical flow, with a pose dead-reckoned from them in odom_frame), /clock when use_sim_time,
//             tf map_frame -> ground_truth_frame.
// Parameters: see config/unicycle_sim.yaml.
#include <mutex>

#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <tf2_ros/transform_broadcaster.h>

#include "uav_mdp_nav/core/unicycle_simulator.h"
#include "uav_mdp_nav/ros/conversions.h"
#include "uav_mdp_nav/ros/param_loading.h"

namespace uav_mdp_nav
{
using namespace core;  // this file glues the core to ROS

class UnicycleSimNode
{
public:
  UnicycleSimNode(ros::NodeHandle nh, ros::NodeHandle pnh) : nh_(nh), simulator_(loadSimulatorParams(pnh))
  {
    sim_rate_hz_ = loadPositiveParam(pnh, "sim_rate_hz", 100.0);
    odom_rate_hz_ = loadPositiveParam(pnh, "odom_rate_hz", 4.0);
    ground_truth_rate_hz_ = loadPositiveParam(pnh, "ground_truth_rate_hz", 50.0);
    real_time_factor_ = loadPositiveParam(pnh, "real_time_factor", 1.0);
    loadParam(pnh, "map_frame", map_frame_);
    loadParam(pnh, "odom_frame", odom_frame_);
    loadParam(pnh, "base_frame", base_frame_);
    loadParam(pnh, "ground_truth_frame", ground_truth_frame_);
    loadParam(pnh, "publish_ground_truth_tf", publish_ground_truth_tf_);
    nh_.param("/use_sim_time", use_sim_time_, false);
    if (!use_sim_time_ && real_time_factor_ != 1.0)
    {
      ROS_WARN("real_time_factor %.2f ignored: it needs use_sim_time (wall time cannot be sped up)", real_time_factor_);
      real_time_factor_ = 1.0;
    }

    ground_truth_pub_ = nh_.advertise<nav_msgs::Odometry>("ground_truth/odom", 10);
    odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odom", 10);
    if (use_sim_time_)
    {
      clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
    }
    cmd_sub_ = nh_.subscribe("cmd_vel", 10, &UnicycleSimNode::onCommand, this);
    const Pose2D& start = simulator_.pose();
    ROS_INFO("unicycle_sim: start (%.2f, %.2f, %.2f), %.0f Hz integration, odom %.1f Hz, %s, real-time factor %.1f",
             start.x, start.y, start.theta, sim_rate_hz_, odom_rate_hz_, use_sim_time_ ? "sim time" : "wall time",
             real_time_factor_);
  }

  /// Integrates until shutdown; callbacks run on an AsyncSpinner thread.
  void run()
  {
    const double dt = 1.0 / sim_rate_hz_;
    ros::WallRate rate(sim_rate_hz_ * real_time_factor_);
    double time_s = use_sim_time_ ? 0.0 : ros::WallTime::now().toSec();
    double next_odom_s = time_s, next_ground_truth_s = time_s;
    while (ros::ok())
    {
      double step_s = dt;
      if (!use_sim_time_)
      {
        const double now_s = ros::WallTime::now().toSec();
        step_s = std::min(std::max(now_s - time_s, 0.0), 5.0 * dt);  // a stalled loop must not teleport the drone
      }
      {
        std::lock_guard<std::mutex> lock(mutex_);
        simulator_.step(time_s, step_s);
        time_s += step_s;
        now_s_ = time_s;
      }
      const ros::Time stamp(time_s);
      if (use_sim_time_)
      {
        rosgraph_msgs::Clock clock;
        clock.clock = stamp;
        clock_pub_.publish(clock);
      }
      if (time_s >= next_ground_truth_s)
      {
        next_ground_truth_s += 1.0 / ground_truth_rate_hz_;
        publishGroundTruth(stamp);
      }
      if (time_s >= next_odom_s)
      {
        next_odom_s += 1.0 / odom_rate_hz_;
        publishVelocityReading(stamp);
      }
      rate.sleep();
    }
  }

private:
  static SimulatorParams loadSimulatorParams(const ros::NodeHandle& pnh)
  {
    SimulatorParams params;
    loadParam(pnh, "initial_x", params.initial_pose.x);
    loadParam(pnh, "initial_y", params.initial_pose.y);
    loadParam(pnh, "initial_theta", params.initial_pose.theta);
    params.noise = loadMotionNoiseParams(pnh);
    loadParam(pnh, "reading_noise_linear_mps", params.reading_noise_linear_mps);
    loadParam(pnh, "reading_noise_angular_radps", params.reading_noise_angular_radps);
    params.command_timeout_s = loadPositiveParam(pnh, "cmd_vel_timeout_s", params.command_timeout_s);
    int seed = static_cast<int>(params.seed);
    loadParam(pnh, "seed", seed);
    params.seed = static_cast<std::uint64_t>(seed);
    const std::string error = params.validate();
    if (!error.empty())
    {
      throw ParamError(pnh.getNamespace() + ": " + error);
    }
    return params;
  }

  void onCommand(const geometry_msgs::Twist::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::string bad_field = firstNonFiniteField(*msg);
    if (!bad_field.empty())
    {
      ROS_ERROR_THROTTLE(1.0, "unicycle_sim: rejected cmd_vel with non-finite %s: stopping the drone",
                         bad_field.c_str());
      simulator_.stop(now_s_);
      return;
    }
    simulator_.setCommand(fromMsg(*msg), now_s_);
  }

  void publishGroundTruth(const ros::Time& stamp)
  {
    nav_msgs::Odometry msg;
    Velocity2D command;
    bool timed_out = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      msg.pose.pose = toMsg(simulator_.pose());
      command = simulator_.commandInEffect(now_s_);
      timed_out = simulator_.commandTimedOut(now_s_);
    }
    if (timed_out && (command_was_fresh_ || !warned_no_command_))
    {
      ROS_WARN("unicycle_sim: no fresh cmd_vel: holding still");
      warned_no_command_ = true;
    }
    command_was_fresh_ = !timed_out;
    msg.header.stamp = stamp;
    msg.header.frame_id = map_frame_;
    msg.child_frame_id = base_frame_;
    msg.twist.twist = toMsg(command);
    ground_truth_pub_.publish(msg);

    if (publish_ground_truth_tf_)
    {
      geometry_msgs::TransformStamped tf;
      tf.header = msg.header;
      tf.child_frame_id = ground_truth_frame_;
      tf.transform.translation.x = msg.pose.pose.position.x;
      tf.transform.translation.y = msg.pose.pose.position.y;
      tf.transform.rotation = msg.pose.pose.orientation;
      tf_broadcaster_.sendTransform(tf);
    }
  }

  void publishVelocityReading(const ros::Time& stamp)
  {
    VelocityReading reading;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      reading = simulator_.takeVelocityReading();
    }
    if (reading.period_s <= 0.0)
    {
      return;
    }
    dead_reckoned_ = unicycle::propagate(dead_reckoned_, reading.velocity, reading.period_s);
    nav_msgs::Odometry msg;
    msg.header.stamp = stamp;
    msg.header.frame_id = odom_frame_;
    msg.child_frame_id = base_frame_;
    msg.pose.pose = toMsg(dead_reckoned_);
    msg.twist.twist = toMsg(reading.velocity);
    odom_pub_.publish(msg);
  }

  ros::NodeHandle nh_;
  ros::Publisher ground_truth_pub_, odom_pub_, clock_pub_;
  ros::Subscriber cmd_sub_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;

  std::mutex mutex_;  // guards simulator_ and now_s_ between the loop and the cmd_vel callback
  UnicycleSimulator simulator_;
  double now_s_ = 0.0;
  Pose2D dead_reckoned_;

  double sim_rate_hz_ = 100.0, odom_rate_hz_ = 4.0, ground_truth_rate_hz_ = 50.0, real_time_factor_ = 1.0;
  bool use_sim_time_ = false, publish_ground_truth_tf_ = true;
  bool command_was_fresh_ = false, warned_no_command_ = false;
  std::string map_frame_ = "map", odom_frame_ = "odom", base_frame_ = "base_link";
  std::string ground_truth_frame_ = "base_link_ground_truth";
};
}  // namespace uav_mdp_nav

int main(int argc, char** argv)
{
  ros::init(argc, argv, "unicycle_sim");
  ros::AsyncSpinner spinner(1);
  spinner.start();
  // Handles that outlive the node: the last handle going away shuts ROS down, and the fatal log with it.
  ros::NodeHandle nh, pnh("~");
  try
  {
    uav_mdp_nav::UnicycleSimNode node(nh, pnh);
    node.run();
  }
  catch (const uav_mdp_nav::ParamError& e)
  {
    ROS_FATAL("unicycle_sim: %s", e.what());
    return 1;
  }
  return 0;
}
