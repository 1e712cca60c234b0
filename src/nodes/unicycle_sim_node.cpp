// unicycle_sim: the kinematic stand-in for the Bebop2 (paper eq. 3-4). Thin node around core UnicycleSimulator.
//
// Subscribes: cmd_vel (geometry_msgs/Twist; linear.x = V, angular.z = w; non-finite values stop the drone)
// Publishes:  ground_truth/odom (nav_msgs/Odometry, frame map_frame: the true pose, evaluation only; its twist is
//             the command being flown), odom (nav_msgs/Odometry at odom_rate_hz: noisy velocity readings like the
//             Bebop's optical flow, with a pose dead-reckoned from them in odom_frame), /clock when use_sim_time,
//             tf map_frame -> ground_truth_frame.
//             With marker_map_file set, the front camera at camera_rate_hz: camera/image_raw (sensor_msgs/Image mono8)
//             + camera/camera_info (K, P, no distortion), rendered with the map's ArUco markers (walls of map_file
//             hide them), or with publish_ideal_observations markers/observations (uav_mdp_nav/MarkerObservationArray)
//             sampled from eq. 5-6; all stamped with the sim time of the pose they show, frame camera_frame.
// Rendering runs on its own thread, handed the pose by the integration loop, so the 100 Hz loop never waits for it.
// Parameters: see config/unicycle_sim.yaml.
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <cv_bridge/cv_bridge.h>
#include <image_transport/image_transport.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/image_encodings.h>
#include <tf2_ros/transform_broadcaster.h>

#include "uav_mdp_nav/MarkerObservationArray.h"
#include "uav_mdp_nav/core/camera_renderer.h"
#include "uav_mdp_nav/core/ideal_observations.h"
#include "uav_mdp_nav/core/line_of_sight.h"
#include "uav_mdp_nav/core/localization_flight.h"
#include "uav_mdp_nav/core/marker_map.h"
#include "uav_mdp_nav/core/occupancy_map.h"
#include "uav_mdp_nav/core/unicycle_simulator.h"
#include "uav_mdp_nav/ros/conversions.h"
#include "uav_mdp_nav/ros/observation_conversions.h"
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
    report_period_s_ = loadPositiveParam(pnh, "report_period_s", report_period_s_);
    setUpCamera(pnh);
    const Pose2D& start = simulator_.pose();
    ROS_INFO("unicycle_sim: start (%.2f, %.2f, %.2f), %.0f Hz integration, odom %.1f Hz, %s, real-time factor %.1f",
             start.x, start.y, start.theta, sim_rate_hz_, odom_rate_hz_, use_sim_time_ ? "sim time" : "wall time",
             real_time_factor_);
  }

  ~UnicycleSimNode()
  {
    {
      std::lock_guard<std::mutex> lock(frame_mutex_);
      stop_camera_ = true;
    }
    frame_ready_.notify_one();
    if (camera_thread_.joinable())
    {
      camera_thread_.join();
    }
  }

  /// Integrates until shutdown; callbacks run on an AsyncSpinner thread, rendering on the camera thread.
  void run()
  {
    const double dt = 1.0 / sim_rate_hz_;
    ros::WallRate rate(sim_rate_hz_ * real_time_factor_);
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
      if (camera_enabled_ && time_s >= next_frame_s)
      {
        next_frame_s += 1.0 / camera_rate_hz_;
        requestFrame(stamp);
      }
      report.update(time_s, real_time_factor_, report_period_s_, *this);
      rate.sleep();
    }
  }

private:
  /// The pose and time of a frame to render, handed from the integration loop to the camera thread.
  struct FrameRequest
  {
    Pose2D pose;
    ros::Time stamp;
  };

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
      long rendered = 0, dropped = 0;
      std::vector<double> render_ms;
      {
        std::lock_guard<std::mutex> lock(node.frame_mutex_);
        std::swap(rendered, node.frames_rendered_);
        std::swap(dropped, node.frames_dropped_);
        render_ms.swap(node.render_ms_);
      }
      if (factor < 0.9 * target_factor)
      {
        ROS_WARN("unicycle_sim: sim time ran at %.2f x wall time over %.0f s, behind the real_time_factor %.2f", factor,
                 wall_s, target_factor);
      }
      if (node.camera_enabled_)
      {
        ROS_INFO(
            "unicycle_sim: sim/wall factor %.3f (target %.2f), longest loop gap %.1f ms (nominal %.1f); camera "
            "frames %ld (%.1f per sim s), dropped %ld (camera thread busy), %s per frame median %.2f ms",
            factor, target_factor, 1000.0 * longest_gap_s, nominalGapMs(node), rendered,
            rendered / std::max(sim_s - start_sim_s, 1e-9), dropped, node.publish_images_ ? "render" : "sampling",
            core::percentile(render_ms, 50.0));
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
      return 1000.0 / (node.sim_rate_hz_ * node.real_time_factor_);
    }
  };

  void setUpCamera(const ros::NodeHandle& pnh)
  {
    markers_ = loadMarkerMapParam(pnh, "marker_map_file", false);
    if (markers_.markers().empty())
    {
      ROS_INFO("unicycle_sim: no marker_map_file: no camera");
      return;
    }
    std::string map_file;
    loadParam(pnh, "map_file", map_file);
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
    }
    camera_rate_hz_ = loadPositiveParam(pnh, "camera_rate_hz", camera_rate_hz_);
    loadParam(pnh, "publish_images", publish_images_);
    loadParam(pnh, "publish_ideal_observations", publish_ideal_observations_);
    if (publish_images_ == publish_ideal_observations_)
    {
      throw ParamError("parameters '" + pnh.resolveName("publish_images") + "' and '" +
                       pnh.resolveName("publish_ideal_observations") + "': exactly one must be true");
    }
    loadParam(pnh, "camera_frame", camera_frame_);

    CameraRendererParams renderer;
    PinholeCamera& camera = renderer.camera;
    loadParam(pnh, "image_width_px", camera.width_px);
    loadParam(pnh, "image_height_px", camera.height_px);
    loadParam(pnh, "fx_px", camera.fx_px);
    loadParam(pnh, "fy_px", camera.fy_px);
    loadParam(pnh, "cx_px", camera.cx_px);
    loadParam(pnh, "cy_px", camera.cy_px);
    loadParam(pnh, "camera_height_m", camera.height_m);
    if (camera.width_px <= 0 || camera.height_px <= 0)
    {
      throw ParamError("parameters '" + pnh.resolveName("image_width_px") + "' and '" +
                       pnh.resolveName("image_height_px") + "' must be > 0");
    }
    loadParam(pnh, "blur_sigma_px", renderer.blur_sigma_px);
    loadParam(pnh, "pixel_noise_std", renderer.pixel_noise_std);
    loadParam(pnh, "max_incidence_rad", renderer.max_incidence_rad);
    int seed = 1;
    loadParam(pnh, "seed", seed);
    renderer.seed = RandomSource::streamSeed(static_cast<std::uint64_t>(seed), 1);  // not the motion noise's stream
    const std::string error = renderer.validate();
    if (!error.empty())
    {
      throw ParamError(pnh.getNamespace() + ": " + error);
    }
    // Ideal observations: the detector's field of view, range limit and eq. 6 noise, without the image.
    ideal_params_ = loadArucoDetectorParams(pnh, camera);
    ideal_rng_ = RandomSource(RandomSource::streamSeed(static_cast<std::uint64_t>(seed), 2));
    renderer_.emplace(renderer, markers_, line_of_sight);
    line_of_sight_ = line_of_sight;

    camera_info_ = cameraInfo(camera);
    if (publish_images_)
    {
      image_transport_.emplace(nh_);
      camera_pub_ = image_transport_->advertiseCamera("camera/image_raw", 2);
    }
    else
    {
      observations_pub_ = nh_.advertise<uav_mdp_nav::MarkerObservationArray>("markers/observations", 10);
    }
    camera_enabled_ = true;
    camera_thread_ = std::thread(&UnicycleSimNode::cameraLoop, this);
    ROS_INFO("unicycle_sim: camera %dx%d at %.0f Hz, %zu markers, walls %s, publishing %s", camera.width_px,
             camera.height_px, camera_rate_hz_, markers_.markers().size(), map_file.empty() ? "none" : map_file.c_str(),
             publish_images_ ? "images" : "ideal eq. 5-6 observations");
  }

  sensor_msgs::CameraInfo cameraInfo(const PinholeCamera& camera) const
  {
    sensor_msgs::CameraInfo info;
    info.header.frame_id = camera_frame_;
    info.width = static_cast<std::uint32_t>(camera.width_px);
    info.height = static_cast<std::uint32_t>(camera.height_px);
    info.distortion_model = "plumb_bob";
    info.D.assign(5, 0.0);  // the renderer draws an ideal pinhole
    info.K = {camera.fx_px, 0.0, camera.cx_px, 0.0, camera.fy_px, camera.cy_px, 0.0, 0.0, 1.0};
    info.R = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
    info.P = {camera.fx_px, 0.0, camera.cx_px, 0.0, 0.0, camera.fy_px, camera.cy_px, 0.0, 0.0, 0.0, 1.0, 0.0};
    return info;
  }

  /// Called by the integration loop: hands the current pose to the camera thread without waiting for it. A frame
  /// still pending (the thread is busy) is replaced and counted as dropped.
  void requestFrame(const ros::Time& stamp)
  {
    FrameRequest request{{}, stamp};
    {
      std::lock_guard<std::mutex> lock(mutex_);
      request.pose = simulator_.pose();
    }
    {
      std::lock_guard<std::mutex> lock(frame_mutex_);
      frames_dropped_ += pending_frame_.has_value();
      pending_frame_ = request;
    }
    frame_ready_.notify_one();
  }

  void cameraLoop()
  {
    while (true)
    {
      FrameRequest request;
      {
        std::unique_lock<std::mutex> lock(frame_mutex_);
        frame_ready_.wait(lock, [this] { return stop_camera_ || pending_frame_.has_value(); });
        if (stop_camera_)
        {
          return;
        }
        request = *pending_frame_;
        pending_frame_.reset();
      }
      const auto start = std::chrono::steady_clock::now();
      if (publish_images_)
      {
        if (camera_pub_.getNumSubscribers() == 0)
        {
          continue;  // nobody looks: save the CPU
        }
        std_msgs::Header header;
        header.stamp = request.stamp;
        header.frame_id = camera_frame_;
        const cv::Mat frame = renderer_->render(request.pose);
        sensor_msgs::ImagePtr image =
            cv_bridge::CvImage(header, sensor_msgs::image_encodings::MONO8, frame).toImageMsg();
        sensor_msgs::CameraInfo info = camera_info_;
        info.header = header;
        camera_pub_.publish(*image, info);
      }
      else
      {
        uav_mdp_nav::MarkerObservationArray msg;
        msg.header.stamp = request.stamp;
        msg.header.frame_id = camera_frame_;
        for (const core::MarkerObservation& o : sampleIdealObservations(
                 request.pose, markers_, ideal_params_, renderer_->params(), ideal_rng_, line_of_sight_))
        {
          msg.observations.push_back(toMsg(o));
        }
        observations_pub_.publish(msg);
      }
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
      std::lock_guard<std::mutex> lock(frame_mutex_);
      ++frames_rendered_;
      render_ms_.push_back(ms);
    }
  }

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
  double report_period_s_ = 30.0;

  // Camera (only with marker_map_file). The camera thread owns renderer_ and ideal_rng_.
  bool camera_enabled_ = false, publish_images_ = true, publish_ideal_observations_ = false;
  double camera_rate_hz_ = 30.0;
  std::string camera_frame_ = "camera";
  MarkerMap markers_;
  std::unique_ptr<OccupancyMap> occupancy_map_;
  LineOfSightFn line_of_sight_;
  std::optional<CameraRenderer> renderer_;
  ArucoDetectorParams ideal_params_;
  RandomSource ideal_rng_;
  sensor_msgs::CameraInfo camera_info_;
  std::optional<image_transport::ImageTransport> image_transport_;
  image_transport::CameraPublisher camera_pub_;
  ros::Publisher observations_pub_;
  std::thread camera_thread_;
  std::mutex frame_mutex_;  // guards the hand-over below and the frame statistics
  std::condition_variable frame_ready_;
  std::optional<FrameRequest> pending_frame_;
  bool stop_camera_ = false;
  long frames_rendered_ = 0, frames_dropped_ = 0;
  std::vector<double> render_ms_;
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
