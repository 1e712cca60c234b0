// aruco_detector: finds the map's ArUco markers in the front camera's images and publishes their range, bearing and
// incidence with the covariance of eq. 6. Thin node around core ArucoDetector.
//
// Subscribes: camera/image_raw (sensor_msgs/Image: mono8, or bgr8/rgb8 converted to grey), camera/camera_info
//             (sensor_msgs/CameraInfo: the intrinsics K, the distortion D and the image size; images wait for the
//             first one)
// Publishes:  markers/observations (uav_mdp_nav/MarkerObservationArray, stamped with the image's stamp and frame),
//             /diagnostics (the camera's rate, the camera_info)
// Ids the marker map does not know are reported once each and dropped; images that cannot be used (encoding, size,
// empty) are reported (throttled) and skipped. Parameters: see config/aruco_detector.yaml; the threshold windows and
// the corner refinement also through dynamic_reconfigure (docs/nodes/aruco_detector.md).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <set>
#include <vector>

#include <cv_bridge/cv_bridge.h>
#include <image_transport/image_transport.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/image_encodings.h>

#include "uav_mdp_nav/MarkerObservationArray.h"
#include "uav_mdp_nav/core/localization/aruco_detector.h"
#include "uav_mdp_nav/core/localization/localization_flight.h"
#include "uav_mdp_nav/ros/aruco_detector_node_params.h"
#include "uav_mdp_nav/ros/estimate_fields.h"
#include "uav_mdp_nav/ros/log_throttle.h"
#include "uav_mdp_nav/ros/node_diagnostics.h"
#include "uav_mdp_nav/ros/observation_conversions.h"
#include "uav_mdp_nav/ros/param_fields_ros.h"
#include "uav_mdp_nav/ros/node_main.h"
#include "uav_mdp_nav/ros/param_loading.h"
#include "uav_mdp_nav/ros/reconfigurable_params.h"

namespace uav_mdp_nav
{
using namespace core;  // this file glues the core to ROS

namespace
{
/// The pinhole of a CameraInfo (K row-major), or why it cannot be used. K's entries are named as in the message, so
/// a driver's uncalibrated all-zero K is recognisable.
std::string cameraFromInfo(const sensor_msgs::CameraInfo& info, double height_m, PinholeCamera* camera)
{
  const std::pair<int, const char*> focal_lengths[] = {{0, "fx"}, {4, "fy"}};
  for (const auto& [index, name] : focal_lengths)
  {
    if (!(std::isfinite(info.K[index]) && info.K[index] > 0.0))
    {
      return "K[" + std::to_string(index) + "] (" + name + ") must be finite and > 0, got " +
             std::to_string(info.K[index]);
    }
  }
  const std::pair<int, const char*> principal_point[] = {{2, "cx"}, {5, "cy"}};
  for (const auto& [index, name] : principal_point)
  {
    if (!std::isfinite(info.K[index]))
    {
      return "K[" + std::to_string(index) + "] (" + name + ") must be finite, got " + std::to_string(info.K[index]);
    }
  }
  camera->width_px = static_cast<int>(info.width);
  camera->height_px = static_cast<int>(info.height);
  camera->fx_px = info.K[0];
  camera->cx_px = info.K[2];
  camera->fy_px = info.K[4];
  camera->cy_px = info.K[5];
  camera->height_m = height_m;
  return camera->validate();
}

/// The lens distortion of a CameraInfo for the detector (D of a plumb_bob or rational_polynomial model; empty when D
/// is empty or all zero, as the simulator sends it), or why D cannot be used. A model OpenCV's pinhole functions do
/// not take (e.g. equidistant) is ignored with *note set: the detector still works, less accurately off the axis.
std::string distortionFromInfo(const sensor_msgs::CameraInfo& info, std::vector<double>* distortion, std::string* note)
{
  distortion->clear();
  note->clear();
  if (std::all_of(info.D.begin(), info.D.end(), [](double d) { return d == 0.0; }))
  {
    return {};
  }
  for (std::size_t i = 0; i < info.D.size(); ++i)
  {
    if (!std::isfinite(info.D[i]))
    {
      return "D[" + std::to_string(i) + "] must be finite, got " + std::to_string(info.D[i]);
    }
  }
  const std::size_t expected = info.distortion_model == "plumb_bob"             ? 5
                               : info.distortion_model == "rational_polynomial" ? 8
                                                                                : 0;
  if (expected == 0)
  {
    *note = "distortion_model '" + info.distortion_model +
            "' is not supported (plumb_bob, rational_polynomial): distortion ignored";
    return {};
  }
  if (info.D.size() != expected)
  {
    return "distortion_model '" + info.distortion_model + "' needs " + std::to_string(expected) +
           " entries in D, got " + std::to_string(info.D.size());
  }
  distortion->assign(info.D.begin(), info.D.end());
  return {};
}

bool sameCamera(const ArucoDetectorParams& a, const PinholeCamera& camera, const std::vector<double>& distortion)
{
  const PinholeCamera& b = a.camera;
  return b.width_px == camera.width_px && b.height_px == camera.height_px && b.fx_px == camera.fx_px &&
         b.fy_px == camera.fy_px && b.cx_px == camera.cx_px && b.cy_px == camera.cy_px &&
         a.distortion_coefficients == distortion;
}
}  // namespace

class ArucoDetectorNode
{
public:
  ArucoDetectorNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh), image_transport_(nh), diagnostics_(nh, pnh), markers_(loadMarkerMapParam(pnh, "marker_map_file", true))
  {
    settings_ = loadValidFields<ArucoDetectorNodeParams>(pnh);
    camera_rate_ = &diagnostics_.addRate("camera/image_raw", settings_.min_camera_rate_hz);
    diagnostics_.add("camera_info", [this](DiagnosticStatus& status) { reportCameraInfo(status); });
    // Validated now with a default camera, so a bad value stops the node at start, not at the first camera_info.
    PinholeCamera placeholder;
    placeholder.height_m = settings_.camera_height_m;
    params_ = loadArucoDetectorParams(pnh, placeholder);
    publishEstimateFields(pnh, params_);  // eq. 6's noise: the planner's EKF rollouts must observe alike
    reconfigure_.emplace(pnh, "aruco_detector parameter", params_,
                         [this](const ArucoDetectorParams& accepted) { onReconfigure(accepted); });

    observations_pub_ = nh_.advertise<uav_mdp_nav::MarkerObservationArray>("markers/observations", 10);
    info_sub_ = nh_.subscribe("camera/camera_info", 1, &ArucoDetectorNode::onCameraInfo, this);
    image_sub_ = image_transport_.subscribe("camera/image_raw", 2, &ArucoDetectorNode::onImage, this);
    stats_timer_ =
        nh_.createWallTimer(ros::WallDuration(settings_.stats_period_s), &ArucoDetectorNode::onStatsTimer, this);
    ROS_INFO("aruco_detector: %zu markers (%s) from %s, max range %.1f m", markers_.markers().size(),
             markers_.dictionaryName().c_str(), pnh.param<std::string>("marker_map_file", "").c_str(),
             params_.max_range_m);
  }

private:
  /// The detector settings changed: the camera and the lens stay those of the latest camera_info.
  void onReconfigure(const ArucoDetectorParams& accepted)
  {
    const PinholeCamera camera = params_.camera;
    const std::vector<double> distortion = params_.distortion_coefficients;
    params_ = accepted;
    params_.camera = camera;
    params_.distortion_coefficients = distortion;
    if (detector_)
    {
      detector_.emplace(params_, markers_);
    }
  }

  void reportCameraInfo(DiagnosticStatus& status) const
  {
    if (detector_)
    {
      status.summary(DiagnosticStatus::OK, "intrinsics received");
    }
    else if (rejected_camera_info_.empty())
    {
      status.summary(DiagnosticStatus::WARN, "no camera_info yet: images are skipped");
    }
    else
    {
      status.summary(DiagnosticStatus::WARN, "camera_info rejected: " + rejected_camera_info_);
    }
  }

  void onCameraInfo(const sensor_msgs::CameraInfo::ConstPtr& msg)
  {
    PinholeCamera camera;
    std::vector<double> distortion;
    std::string note;
    std::string problem = cameraFromInfo(*msg, settings_.camera_height_m, &camera);
    if (problem.empty())
    {
      problem = distortionFromInfo(*msg, &distortion, &note);
    }
    if (!problem.empty())
    {
      // The detector (if any) keeps the last valid intrinsics: one bad message must not stop detection.
      UAV_ERROR_THROTTLE(2.0, "aruco_detector: ignoring camera_info on %s: %s", info_sub_.getTopic().c_str(),
                         problem.c_str());
      rejected_camera_info_ = problem;
      return;
    }
    if (detector_ && sameCamera(detector_->params(), camera, distortion))
    {
      return;
    }
    if (!note.empty())
    {
      ROS_WARN("aruco_detector: camera_info on %s: %s", info_sub_.getTopic().c_str(), note.c_str());
    }
    params_.camera = camera;
    params_.distortion_coefficients = distortion;
    detector_.emplace(params_, markers_);
    std::string lens = "no distortion";
    if (!distortion.empty())
    {
      lens = msg->distortion_model + " D [";
      for (std::size_t i = 0; i < distortion.size(); ++i)
      {
        lens += (i > 0 ? ", " : "") + std::to_string(distortion[i]);
      }
      lens += "]";
    }
    ROS_INFO("aruco_detector: camera %dx%d, fx %.1f fy %.1f cx %.1f cy %.1f px, %s", camera.width_px, camera.height_px,
             camera.fx_px, camera.fy_px, camera.cx_px, camera.cy_px, lens.c_str());
  }

  /// Empty when the image can be detected on, else why not.
  std::string checkImage(const sensor_msgs::Image& msg) const
  {
    if (msg.width == 0 || msg.height == 0 || msg.data.empty())
    {
      return "empty image";
    }
    if (msg.data.size() < static_cast<std::size_t>(msg.step) * msg.height)
    {
      return "image data (" + std::to_string(msg.data.size()) + " bytes) shorter than step x height";
    }
    namespace enc = sensor_msgs::image_encodings;
    if (msg.encoding != enc::MONO8 && msg.encoding != enc::BGR8 && msg.encoding != enc::RGB8)
    {
      return "unsupported encoding '" + msg.encoding + "' (expected mono8, bgr8 or rgb8)";
    }
    // A row shorter than its pixels would make cv_bridge wrap rows into each other (or throw from cv::Mat).
    const std::size_t row_bytes = static_cast<std::size_t>(msg.width) * (msg.encoding == enc::MONO8 ? 1 : 3);
    if (msg.step < row_bytes)
    {
      return "image step " + std::to_string(msg.step) + " shorter than a row of " + std::to_string(msg.width) + " " +
             msg.encoding + " pixels (" + std::to_string(row_bytes) + " bytes)";
    }
    const PinholeCamera& camera = detector_->params().camera;
    if (static_cast<int>(msg.width) != camera.width_px || static_cast<int>(msg.height) != camera.height_px)
    {
      return "image is " + std::to_string(msg.width) + "x" + std::to_string(msg.height) + ", camera_info says " +
             std::to_string(camera.width_px) + "x" + std::to_string(camera.height_px);
    }
    return {};
  }

  void onImage(const sensor_msgs::Image::ConstPtr& msg)
  {
    const auto start = std::chrono::steady_clock::now();
    camera_rate_->tick();
    if (!detector_)
    {
      // Repeated (throttled), not once: a camera_info that never becomes valid must stay visible in the log.
      const std::string why =
          rejected_camera_info_.empty() ? "none received" : "last one rejected: " + rejected_camera_info_;
      UAV_WARN_THROTTLE(2.0,
                        "aruco_detector: no valid camera_info on %s yet (%s): waiting for the intrinsics, images are "
                        "skipped",
                        info_sub_.getTopic().c_str(), why.c_str());
      return;
    }
    const std::string problem = checkImage(*msg);
    if (!problem.empty())
    {
      UAV_ERROR_THROTTLE(2.0, "aruco_detector: skipping image: %s", problem.c_str());
      return;
    }
    cv_bridge::CvImageConstPtr grey;
    try
    {
      grey = cv_bridge::toCvShare(msg, sensor_msgs::image_encodings::MONO8);
    }
    catch (const cv_bridge::Exception& e)
    {
      UAV_ERROR_THROTTLE(2.0, "aruco_detector: skipping image: %s", e.what());
      return;
    }
    const MarkerDetections detections = detector_->detect(grey->image);
    for (int id : detections.unknown_ids)
    {
      if (reported_unknown_ids_.insert(id).second)
      {
        ROS_WARN("aruco_detector: detected marker id %d, which the marker map does not have: ignored", id);
      }
    }
    uav_mdp_nav::MarkerObservationArray out;
    out.header = msg->header;
    out.observations.reserve(detections.observations.size());
    for (const core::MarkerObservation& o : detections.observations)
    {
      out.observations.push_back(toMsg(o));
    }
    observations_pub_.publish(out);
    frame_ms_.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }

  void onStatsTimer(const ros::WallTimerEvent&)
  {
    if (frame_ms_.empty())
    {
      return;
    }
    ROS_INFO("aruco_detector: %zu frames in the last %.0f s, processing per frame median %.2f ms, p99 %.2f ms",
             frame_ms_.size(), settings_.stats_period_s, percentile(frame_ms_, 50.0), percentile(frame_ms_, 99.0));
    frame_ms_.clear();
  }

  ros::NodeHandle nh_;
  image_transport::ImageTransport image_transport_;
  image_transport::Subscriber image_sub_;
  ros::Subscriber info_sub_;
  ros::Publisher observations_pub_;
  ros::WallTimer stats_timer_;
  NodeDiagnostics diagnostics_;
  StreamRate* camera_rate_ = nullptr;

  const MarkerMap markers_;  // before detector_, which keeps a reference to it
  ArucoDetectorParams params_;
  std::optional<ArucoDetector> detector_;
  std::optional<ReconfigurableParams<ArucoDetectorParams>> reconfigure_;
  ArucoDetectorNodeParams settings_;
  std::string rejected_camera_info_;  // why the latest invalid camera_info was ignored, for the waiting warning
  std::set<int> reported_unknown_ids_;
  std::vector<double> frame_ms_;
};
}  // namespace uav_mdp_nav

int main(int argc, char** argv)
{
  return uav_mdp_nav::runNode<uav_mdp_nav::ArucoDetectorNode>(argc, argv, "aruco_detector");
}
