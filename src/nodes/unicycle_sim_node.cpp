// unicycle_sim: the kinematic stand-in for the Bebop2 (paper eq. 3-4). Thin node around core UnicycleSimulator.
//
// Subscribes: cmd_vel (geometry_msgs/Twist; linear.x = V, angular.z = w; non-finite values stop the drone)
// Publishes:  ground_truth/odom (nav_msgs/Odometry, frame map_frame: the true pose, evaluation only; its twist is
//             the command being flown), odom (nav_msgs/Odometry at odom_rate_hz: noisy velocity readings like the
//             Bebop's optical flow, with a pose dead-reckoned from them in odom_frame) and its tf odom_frame ->
//             base_frame (REP-105: the odometry source publishes it, at the odom stamp), /clock when use_sim_time,
//             tf map_frame -> ground_truth_frame; with map_file, ground_truth/collision (std_msgs/Bool, latched:
//             true once the footprint_radius_m disc touches an occupied cell; the drone then stays put, crashed).
//             With marker_map_file set, the front camera at camera_rate_hz: camera/image_raw (sensor_msgs/Image mono8)
//             + camera/camera_info (K, P, no distortion), rendered with the map's ArUco markers (walls of map_file
//             hide them), or with publish_ideal_observations markers/observations (uav_mdp_nav/MarkerObservationArray)
//             sampled from eq. 5-6, from the camera mounted where tf's base_frame -> camera_mount_frame says; all
//             stamped with the sim time of the pose they show, frame camera_frame.
// The camera (SimCamera, sim_camera.h) renders on its own thread, so the 100 Hz loop never waits for it.
// Fault injection: sim/camera_blackout (std_msgs/Float64, seconds from now during which no marker is seen),
// sim/camera_stop (std_msgs/Float64, seconds from now during which no camera frame is published at all).
// /diagnostics: the rates of cmd_vel (received), odom and the camera (published).
// start_state + roadmap_file put the drone at a roadmap state (initial_theta stays).
// Parameters: see config/unicycle_sim.yaml.
#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Float64.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include "uav_mdp_nav/core/map/footprint_collision.h"
#include "uav_mdp_nav/core/map/line_of_sight.h"
#include "uav_mdp_nav/core/localization/localization_flight.h"
#include "uav_mdp_nav/core/localization/marker_map.h"
#include "uav_mdp_nav/core/localization/observation_model.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"
#include "uav_mdp_nav/core/motion/unicycle_simulator.h"
#include "uav_mdp_nav/ros/conversions.h"
#include "uav_mdp_nav/ros/frame_transforms.h"
#include "uav_mdp_nav/ros/node_diagnostics.h"
#include "uav_mdp_nav/ros/param_fields_ros.h"
#include "uav_mdp_nav/ros/param_loading.h"
#include "uav_mdp_nav/ros/sim_camera.h"
#include "uav_mdp_nav/ros/unicycle_sim_params.h"

namespace uav_mdp_nav
{
using namespace core;  // this file glues the core to ROS

class UnicycleSimNode
{
public:
  UnicycleSimNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh), diagnostics_(nh, pnh), simulator_(loadSimulatorParams(pnh))
  {
    settings_ = loadValidFields<SimNodeParams>(pnh);
    cmd_vel_rate_ = &diagnostics_.addRate("cmd_vel", settings_.min_cmd_vel_rate_hz);
    odom_rate_ = &diagnostics_.addRate("odom", 0.5 * settings_.odom_rate_hz);
    nh_.param("/use_sim_time", use_sim_time_, false);
    if (!use_sim_time_ && settings_.real_time_factor != 1.0)
    {
      ROS_WARN("real_time_factor %.2f ignored: it needs use_sim_time (wall time cannot be sped up)",
               settings_.real_time_factor);
      settings_.real_time_factor = 1.0;
    }

    ground_truth_pub_ = nh_.advertise<nav_msgs::Odometry>("ground_truth/odom", 10);
    odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odom", 10);
    if (use_sim_time_)
    {
      clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
    }
    cmd_sub_ = nh_.subscribe("cmd_vel", 10, &UnicycleSimNode::onCommand, this);
    setUpMapAndCamera(pnh);
    const Pose2D& start = simulator_.pose();
    ROS_INFO("unicycle_sim: start (%.2f, %.2f, %.2f), %.0f Hz integration, odom %.1f Hz, %s, real-time factor %.1f",
             start.x, start.y, start.theta, settings_.sim_rate_hz, settings_.odom_rate_hz,
             use_sim_time_ ? "sim time" : "wall time", settings_.real_time_factor);
  }

  /// Integrates until shutdown; callbacks run on an AsyncSpinner thread, rendering on the camera thread.
  void run()
  {
    const double dt = 1.0 / settings_.sim_rate_hz;
    ros::WallRate rate(settings_.sim_rate_hz * settings_.real_time_factor);
    double time_s = use_sim_time_ ? 0.0 : ros::WallTime::now().toSec();
    double next_odom_s = time_s, next_ground_truth_s = time_s, next_frame_s = time_s;
    LoopReport report{ros::WallTime::now(), time_s};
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
        if (!crashed_)  // a crashed drone lies still: no motion, and no hover noise either
        {
          const Pose2D last_free = simulator_.pose();
          simulator_.step(time_s, step_s);
          holdBackAtObstacle(last_free, time_s);
        }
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
        next_ground_truth_s += 1.0 / settings_.ground_truth_rate_hz;
        publishGroundTruth(stamp);
      }
      if (time_s >= next_odom_s)
      {
        next_odom_s += 1.0 / settings_.odom_rate_hz;
        publishVelocityReading(stamp);
      }
      checkCollision(time_s);
      if (camera_ && time_s >= next_frame_s)
      {
        next_frame_s += 1.0 / camera_->rateHz();
        Pose2D pose;
        bool stopped = false;
        {
          std::lock_guard<std::mutex> lock(mutex_);
          pose = simulator_.pose();
          stopped = time_s < camera_stopped_until_s_;
        }
        if (!stopped)
        {
          camera_->requestFrame(observation::cameraPose(pose, camera_in_base_), stamp);
          camera_rate_->tick();
        }
      }
      report.update(time_s, settings_.real_time_factor, settings_.report_period_s, *this);
      rate.sleep();
    }
  }

private:
  /// Measures how fast sim time really advances against wall time, and reports it every report_period_s.
  struct LoopReport
  {
    ros::WallTime start_wall;
    double start_sim_s;

    double longest_gap_s = 0.0;  // longest wall time between two loop iterations: a stall shows here
    ros::WallTime last_iteration = start_wall;

    void update(double sim_s, double target_factor, double period_s, UnicycleSimNode& node)
    {
      const ros::WallTime now = ros::WallTime::now();
      longest_gap_s = std::max(longest_gap_s, (now - last_iteration).toSec());
      last_iteration = now;
      const double wall_s = (now - start_wall).toSec();
      if (wall_s < period_s)
      {
        return;
      }
      const double factor = (sim_s - start_sim_s) / wall_s;
      if (factor < 0.9 * target_factor)
      {
        ROS_WARN("unicycle_sim: sim time ran at %.2f x wall time over %.0f s, behind the real_time_factor %.2f", factor,
                 wall_s, target_factor);
      }
      if (node.camera_)
      {
        const SimCamera::Stats stats = node.camera_->takeStats();
        ROS_INFO(
            "unicycle_sim: sim/wall factor %.3f (target %.2f), longest loop gap %.1f ms (nominal %.1f); camera "
            "frames %ld (%.1f per sim s), dropped %ld (camera thread busy), %s per frame median %.2f ms",
            factor, target_factor, 1000.0 * longest_gap_s, nominalGapMs(node), stats.rendered,
            stats.rendered / std::max(sim_s - start_sim_s, 1e-9), stats.dropped,
            node.camera_->publishesImages() ? "render" : "sampling", core::percentile(stats.render_ms, 50.0));
      }
      else
      {
        ROS_INFO("unicycle_sim: sim/wall factor %.3f (target %.2f), longest loop gap %.1f ms (nominal %.1f)", factor,
                 target_factor, 1000.0 * longest_gap_s, nominalGapMs(node));
      }
      longest_gap_s = 0.0;
      start_wall = now;
      start_sim_s = sim_s;
    }

    static double nominalGapMs(const UnicycleSimNode& node)
    {
      return 1000.0 / (node.settings_.sim_rate_hz * node.settings_.real_time_factor);
    }
  };

  void setUpMapAndCamera(const ros::NodeHandle& pnh)
  {
    const std::string& map_file = settings_.map_file;
    // Ground truth for tests and evaluation: the disc footprint against the map's cells (FCL, exact).
    const double footprint_radius_m = settings_.footprint_radius_m;
    LineOfSightFn line_of_sight;
    if (!map_file.empty())
    {
      try
      {
        occupancy_map_ = std::make_unique<OccupancyMap>(OccupancyMap::loadFromYaml(map_file));
      }
      catch (const MapLoadError& e)
      {
        throw ParamError("parameter '" + pnh.resolveName("map_file") + "': " + e.what());
      }
      const OccupancyMap* map = occupancy_map_.get();
      line_of_sight = [map](double x0, double y0, double x1, double y1)
      { return lineOfSightFree(*map, x0, y0, x1, y1); };
      collision_checker_ = std::make_unique<FclCollisionChecker>(*occupancy_map_, footprint_radius_m);
      collision_pub_ = nh_.advertise<std_msgs::Bool>("ground_truth/collision", 1, true);
      std_msgs::Bool no;
      no.data = false;
      collision_pub_.publish(no);
    }
    const MarkerMap markers = loadMarkerMapParam(pnh, "marker_map_file", false);
    int seed = 1;
    loadParam(pnh, "seed", seed);
    const SimCamera::Settings camera = SimCamera::loadSettings(pnh, seed);  // read even without a camera
    if (markers.markers().empty())
    {
      ROS_INFO("unicycle_sim: no marker_map_file: no camera");
      return;
    }
    {
      tf2_ros::Buffer buffer;
      tf2_ros::TransformListener listener(buffer);
      camera_in_base_ = waitForCameraMount(buffer, settings_.base_frame, settings_.camera_mount, "unicycle_sim");
    }
    camera_ = std::make_unique<SimCamera>(nh_, camera, markers, line_of_sight);
    camera_rate_ = &diagnostics_.addRate("camera", 0.5 * camera_->rateHz());
    blackout_sub_ = nh_.subscribe("sim/camera_blackout", 10, &UnicycleSimNode::onBlackout, this);
    camera_stop_sub_ = nh_.subscribe("sim/camera_stop", 10, &UnicycleSimNode::onCameraStop, this);
  }

  /// A fault's end (sim time): now + msg->data seconds, or nothing (logged) when the duration is not finite and >= 0.
  std::optional<double> faultEnd(const std_msgs::Float64& msg, const char* topic)
  {
    if (!(std::isfinite(msg.data) && msg.data >= 0.0))
    {
      ROS_ERROR("unicycle_sim: rejected %s %f: must be finite and >= 0 s", topic, msg.data);
      return std::nullopt;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    return now_s_ + msg.data;
  }

  /// Fault injection: no marker is seen for the next msg->data seconds of sim time.
  void onBlackout(const std_msgs::Float64::ConstPtr& msg)
  {
    if (const std::optional<double> until_s = faultEnd(*msg, "sim/camera_blackout"))
    {
      camera_->setBlackoutUntil(*until_s);
      ROS_WARN("unicycle_sim: camera blackout for %.1f s (until sim time %.2f s): no marker is seen", msg->data,
               *until_s);
    }
  }

  /// Fault injection: no camera frame at all for the next msg->data seconds of sim time (a dead camera driver).
  void onCameraStop(const std_msgs::Float64::ConstPtr& msg)
  {
    if (const std::optional<double> until_s = faultEnd(*msg, "sim/camera_stop"))
    {
      std::lock_guard<std::mutex> lock(mutex_);
      camera_stopped_until_s_ = *until_s;
      ROS_WARN("unicycle_sim: camera stopped for %.1f s (until sim time %.2f s): no frame is published", msg->data,
               *until_s);
    }
  }

  /// With obstacles_hold_back, a step into an obstacle is undone: the drone stays at last_free (the mutex held).
  void holdBackAtObstacle(const Pose2D& last_free, double time_s)
  {
    if (!settings_.obstacles_hold_back || !collision_checker_ ||
        collision_checker_->isFree(simulator_.pose().x, simulator_.pose().y) ||
        !collision_checker_->isFree(last_free.x, last_free.y))
    {
      return;
    }
    simulator_.holdBack(last_free.x, last_free.y);
    ROS_WARN_THROTTLE(2.0, "unicycle_sim: an obstacle holds the drone back at (%.3f, %.3f), sim time %.2f s",
                      last_free.x, last_free.y, time_s);
  }

  /// Once the footprint touches an occupied cell the drone has crashed: it stops dead and ignores commands.
  void checkCollision(double time_s)
  {
    if (!collision_checker_ || crashed_)
    {
      return;
    }
    Pose2D pose;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      pose = simulator_.pose();
    }
    if (collision_checker_->isFree(pose.x, pose.y))
    {
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      crashed_ = true;
      simulator_.stop(time_s);
    }
    ROS_ERROR("unicycle_sim: COLLISION at (%.3f, %.3f, %.3f), sim time %.2f s: the drone crashed and stays put", pose.x,
              pose.y, pose.theta, time_s);
    std_msgs::Bool yes;
    yes.data = true;
    collision_pub_.publish(yes);
  }

  static SimulatorParams loadSimulatorParams(const ros::NodeHandle& pnh)
  {
    SimulatorParams params;
    loadFields(pnh, params);
    loadStartStateParam(pnh, &params.initial_pose);
    return requireValid(pnh, params);
  }

  void onCommand(const geometry_msgs::Twist::ConstPtr& msg)
  {
    cmd_vel_rate_->tick();
    std::lock_guard<std::mutex> lock(mutex_);
    const std::string bad_field = firstNonFiniteField(*msg);
    if (!bad_field.empty())
    {
      ROS_ERROR_THROTTLE(1.0, "unicycle_sim: rejected cmd_vel with non-finite %s: stopping the drone",
                         bad_field.c_str());
      simulator_.stop(now_s_);
      return;
    }
    if (crashed_)
    {
      return;  // a crashed drone does not fly again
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
    msg.header.frame_id = settings_.map_frame;
    msg.child_frame_id = settings_.base_frame;
    msg.twist.twist = toMsg(command);
    ground_truth_pub_.publish(msg);

    if (settings_.publish_ground_truth_tf)
    {
      geometry_msgs::TransformStamped tf;
      tf.header = msg.header;
      tf.child_frame_id = settings_.ground_truth_frame;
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
    msg.header.frame_id = settings_.odom_frame;
    msg.child_frame_id = settings_.base_frame;
    msg.pose.pose = toMsg(dead_reckoned_);
    msg.twist.twist = toMsg(reading.velocity);
    odom_pub_.publish(msg);
    if (settings_.publish_odom_tf)
    {
      tf_broadcaster_.sendTransform(odometryTransform(msg));
    }
    odom_rate_->tick();
  }

  ros::NodeHandle nh_;
  ros::Publisher ground_truth_pub_, odom_pub_, clock_pub_;
  ros::Subscriber cmd_sub_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  NodeDiagnostics diagnostics_;
  StreamRate *cmd_vel_rate_ = nullptr, *odom_rate_ = nullptr, *camera_rate_ = nullptr;

  std::mutex mutex_;  // guards simulator_, now_s_ and camera_stopped_until_s_ between the loop and the callbacks
  UnicycleSimulator simulator_;
  double now_s_ = 0.0;
  Pose2D dead_reckoned_;
  Pose2D camera_in_base_;  // the camera's mount: frames are rendered / sampled from there

  SimNodeParams settings_;
  bool use_sim_time_ = false;
  bool command_was_fresh_ = false, warned_no_command_ = false;

  // The map (only with map_file): walls hide markers, and the footprint checker reports collisions.
  std::unique_ptr<OccupancyMap> occupancy_map_;
  std::unique_ptr<FclCollisionChecker> collision_checker_;
  ros::Publisher collision_pub_;
  bool crashed_ = false;  // guarded by mutex_ (written by the loop, read by the cmd_vel callback)
  // The camera (only with marker_map_file).
  std::unique_ptr<SimCamera> camera_;
  ros::Subscriber blackout_sub_, camera_stop_sub_;
  double camera_stopped_until_s_ = -1.0;  // sim time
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
    uav_mdp_nav::warnUnknownParams(pnh);
    node.run();
  }
  catch (const uav_mdp_nav::ParamError& e)
  {
    ROS_FATAL("unicycle_sim: %s", e.what());
    return 1;
  }
  return 0;
}
