#pragma once

// unicycle_sim's front camera: renders the map's ArUco markers (or samples ideal eq. 5-6 observations) on its own
// thread, handed the pose of each frame by the simulator's integration loop, which never waits for it.
//
// Publishes: camera/image_raw + camera/camera_info (publish_images) or markers/observations
//            (publish_ideal_observations), stamped with the sim time of the pose they show, frame camera_frame.
// A blackout (setBlackoutUntil: fault injection) renders frames with no marker (a uniform grey image, or empty
// observation arrays) until the given sim time. Parameters: the camera keys of config/unicycle_sim.yaml.
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <image_transport/image_transport.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>

#include "uav_mdp_nav/core/localization/aruco_detector.h"
#include "uav_mdp_nav/core/localization/camera_renderer.h"
#include "uav_mdp_nav/core/map/line_of_sight.h"
#include "uav_mdp_nav/core/localization/marker_map.h"
#include "uav_mdp_nav/core/common/pose2d.h"
#include "uav_mdp_nav/core/common/random.h"
#include "uav_mdp_nav/ros/sim_camera_params.h"

namespace uav_mdp_nav
{
class SimCamera
{
public:
  /// Frames handled since the last takeStats().
  struct Stats
  {
    long rendered = 0;
    long dropped = 0;  ///< replaced while the camera thread was busy
    std::vector<double> render_ms;
  };

  /// The camera's parameters: rate, output, frame, the renderer's (camera and image) and the ideal observations'.
  struct Settings
  {
    SimCameraParams output;               ///< rate, what a frame publishes, frame id
    core::CameraRendererParams renderer;  ///< its seed derived from the simulator's
    core::ArucoDetectorParams ideal;
    std::uint64_t ideal_seed = 0;
  };
  /// Reads and validates the camera parameters from pnh (throws ParamError naming one), seeds from `seed`. The
  /// simulator reads them with or without a camera, so that the keys of its file are known either way.
  static Settings loadSettings(const ros::NodeHandle& pnh, int seed);

  /// line_of_sight may be empty (nothing hides markers). Starts the camera thread.
  SimCamera(ros::NodeHandle nh, const Settings& settings, const core::MarkerMap& markers,
            core::LineOfSightFn line_of_sight);
  ~SimCamera();
  SimCamera(const SimCamera&) = delete;
  SimCamera& operator=(const SimCamera&) = delete;

  double rateHz() const { return rate_hz_; }
  bool publishesImages() const { return publish_images_; }

  /// Called by the integration loop: hands the pose over without waiting; a frame still pending is replaced.
  void requestFrame(const core::Pose2D& pose, const ros::Time& stamp);

  /// No marker is seen in frames stamped before this sim time.
  void setBlackoutUntil(double sim_time_s);

  Stats takeStats();

private:
  struct FrameRequest
  {
    core::Pose2D pose;
    ros::Time stamp;
  };

  void loop();
  void publish(const FrameRequest& request, bool blackout);
  sensor_msgs::CameraInfo cameraInfo(const core::PinholeCamera& camera) const;

  ros::NodeHandle nh_;
  bool publish_images_ = true, publish_ideal_observations_ = false;
  double rate_hz_ = 30.0;
  std::string camera_frame_ = "camera";
  core::MarkerMap markers_;
  core::LineOfSightFn line_of_sight_;
  std::optional<core::CameraRenderer> renderer_;  // owned by the camera thread, like ideal_rng_
  core::ArucoDetectorParams ideal_params_;
  core::RandomSource ideal_rng_;
  sensor_msgs::CameraInfo camera_info_;
  std::optional<image_transport::ImageTransport> image_transport_;
  image_transport::CameraPublisher camera_pub_;
  ros::Publisher observations_pub_;

  std::mutex mutex_;  // guards the hand-over, the blackout and the statistics
  std::condition_variable frame_ready_;
  std::optional<FrameRequest> pending_;
  double blackout_until_s_ = -1.0;
  bool stop_ = false;
  Stats stats_;
  std::thread thread_;
};

}  // namespace uav_mdp_nav
