#include "uav_mdp_nav/ros/sim_camera.h"

#include <chrono>

#include <cv_bridge/cv_bridge.h>
#include <sensor_msgs/image_encodings.h>

#include "uav_mdp_nav/MarkerObservationArray.h"
#include "uav_mdp_nav/core/localization/ideal_observations.h"
#include "uav_mdp_nav/ros/observation_conversions.h"
#include "uav_mdp_nav/ros/param_fields_ros.h"
#include "uav_mdp_nav/ros/param_loading.h"

namespace uav_mdp_nav
{
using namespace core;  // this file glues the core to ROS

SimCamera::Settings SimCamera::loadSettings(const ros::NodeHandle& pnh, int seed)
{
  Settings settings;
  settings.output = loadValidFields<SimCameraParams>(pnh);
  loadFields(pnh, settings.renderer);
  settings.renderer.seed = RandomSource::streamSeed(static_cast<std::uint64_t>(seed), 1);  // not the motion noise's
  settings.renderer = requireValid(pnh, settings.renderer);
  // Ideal observations: the detector's field of view, range limit and eq. 6 noise, without the image.
  settings.ideal = loadArucoDetectorParams(pnh, settings.renderer.camera);
  settings.ideal_seed = RandomSource::streamSeed(static_cast<std::uint64_t>(seed), 2);
  return settings;
}

SimCamera::SimCamera(ros::NodeHandle nh, const Settings& settings, const MarkerMap& markers,
                     LineOfSightFn line_of_sight)
  : nh_(nh),
    publish_images_(settings.output.publish_images),
    publish_ideal_observations_(settings.output.publish_ideal_observations),
    rate_hz_(settings.output.rate_hz),
    camera_frame_(settings.output.camera_frame),
    markers_(markers),
    line_of_sight_(std::move(line_of_sight))
{
  const PinholeCamera& camera = settings.renderer.camera;
  ideal_params_ = settings.ideal;
  ideal_rng_ = RandomSource(settings.ideal_seed);
  renderer_.emplace(settings.renderer, markers_, line_of_sight_);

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
  thread_ = std::thread(&SimCamera::loop, this);
  ROS_INFO("unicycle_sim: camera %dx%d at %.0f Hz, %zu markers, walls %s, publishing %s", camera.width_px,
           camera.height_px, rate_hz_, markers_.markers().size(), line_of_sight_ ? "hide markers" : "none",
           publish_images_ ? "images" : "ideal eq. 5-6 observations");
}

SimCamera::~SimCamera()
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  frame_ready_.notify_one();
  if (thread_.joinable())
  {
    thread_.join();
  }
}

sensor_msgs::CameraInfo SimCamera::cameraInfo(const PinholeCamera& camera) const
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

void SimCamera::requestFrame(const Pose2D& pose, const ros::Time& stamp)
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stats_.dropped += pending_.has_value();
    pending_ = FrameRequest{pose, stamp};
  }
  frame_ready_.notify_one();
}

void SimCamera::setBlackoutUntil(double sim_time_s)
{
  std::lock_guard<std::mutex> lock(mutex_);
  blackout_until_s_ = sim_time_s;
}

SimCamera::Stats SimCamera::takeStats()
{
  std::lock_guard<std::mutex> lock(mutex_);
  Stats taken;
  std::swap(taken, stats_);
  return taken;
}

void SimCamera::loop()
{
  while (true)
  {
    FrameRequest request;
    bool blackout = false;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      frame_ready_.wait(lock, [this] { return stop_ || pending_.has_value(); });
      if (stop_)
      {
        return;
      }
      request = *pending_;
      pending_.reset();
      blackout = request.stamp.toSec() < blackout_until_s_;
    }
    if (publish_images_ && camera_pub_.getNumSubscribers() == 0)
    {
      continue;  // nobody looks: save the CPU
    }
    const auto start = std::chrono::steady_clock::now();
    publish(request, blackout);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    std::lock_guard<std::mutex> lock(mutex_);
    ++stats_.rendered;
    stats_.render_ms.push_back(ms);
  }
}

void SimCamera::publish(const FrameRequest& request, bool blackout)
{
  std_msgs::Header header;
  header.stamp = request.stamp;
  header.frame_id = camera_frame_;
  if (publish_images_)
  {
    const PinholeCamera& camera = renderer_->params().camera;
    // A blacked-out camera still streams (the detector keeps running), but shows no marker: a covered lens.
    const cv::Mat frame = blackout ? cv::Mat(camera.height_px, camera.width_px, CV_8UC1, cv::Scalar(128))
                                   : renderer_->render(request.pose);
    sensor_msgs::ImagePtr image = cv_bridge::CvImage(header, sensor_msgs::image_encodings::MONO8, frame).toImageMsg();
    sensor_msgs::CameraInfo info = camera_info_;
    info.header = header;
    camera_pub_.publish(*image, info);
    return;
  }
  uav_mdp_nav::MarkerObservationArray msg;
  msg.header = header;
  if (!blackout)
  {
    for (const core::MarkerObservation& o : sampleIdealObservations(request.pose, markers_, ideal_params_,
                                                                    renderer_->params(), ideal_rng_, line_of_sight_))
    {
      msg.observations.push_back(toMsg(o));
    }
  }
  observations_pub_.publish(msg);
}

}  // namespace uav_mdp_nav
