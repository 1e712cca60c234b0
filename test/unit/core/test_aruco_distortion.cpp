// The detector on the Bebop2's stream: 856x480 with the driver's calibration (bebop_driver/data/
// bebop2_camera_calib.yaml), and lens distortion taken from camera_info's D. Frames are rendered undistorted, then
// distorted by resampling through the lens model.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "uav_mdp_nav/core/common/angles.h"
#include "uav_mdp_nav/core/localization/aruco_detector.h"
#include "uav_mdp_nav/core/localization/camera_renderer.h"
#include "uav_mdp_nav/core/localization/observation_model.h"
#include "paper_room.h"

namespace
{
using namespace uav_mdp_nav::core;

const std::vector<double> kBebop2Distortion = {0.004974, -0.000130, -0.001212, 0.002192, 0.0};
/// A wide-angle lens's barrel distortion, to make the model's effect large.
const std::vector<double> kBarrel = {-0.25, 0.08, 0.001, -0.001, 0.0};
/// Facing the paper room's west wall from 1.9 m: markers 19, 20, 21 (19 and 21 about 31-33 degrees off the axis).
const Pose2D kPose{1.0, 1.0, M_PI};

PinholeCamera bebop2Camera()
{
  PinholeCamera camera;
  camera.width_px = 856;
  camera.height_px = 480;
  camera.fx_px = 537.292878;
  camera.fy_px = 527.000348;
  camera.cx_px = 427.331854;
  camera.cy_px = 240.226888;
  return camera;
}

const MarkerMap& paperRoomMarkers()
{
  return *uav_mdp_nav::test::paperRoom().markers;
}

cv::Mat render(const PinholeCamera& camera)
{
  CameraRendererParams params;
  params.camera = camera;
  params.blur_sigma_px = 0.5;
  params.pixel_noise_std = 2.0;
  params.seed = 5;
  CameraRenderer renderer(params, paperRoomMarkers());
  return renderer.render(kPose);
}

/// The frame a lens with distortion d would have taken: each distorted pixel samples the undistorted frame where
/// its ray lands (cv::undistortPoints, iterated to convergence).
cv::Mat distort(const cv::Mat& undistorted, const PinholeCamera& camera, const std::vector<double>& d)
{
  std::vector<cv::Point2f> pixels;
  pixels.reserve(static_cast<std::size_t>(camera.width_px) * camera.height_px);
  for (int v = 0; v < camera.height_px; ++v)
  {
    for (int u = 0; u < camera.width_px; ++u)
    {
      pixels.emplace_back(static_cast<float>(u), static_cast<float>(v));
    }
  }
  std::vector<cv::Point2f> ideal;
  const cv::Mat k(camera.cameraMatrix());
  cv::undistortPoints(pixels, ideal, k, d, cv::noArray(), k,
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-8));
  cv::Mat map_x(camera.height_px, camera.width_px, CV_32FC1), map_y(camera.height_px, camera.width_px, CV_32FC1);
  for (int v = 0; v < camera.height_px; ++v)
  {
    for (int u = 0; u < camera.width_px; ++u)
    {
      const cv::Point2f& p = ideal[static_cast<std::size_t>(v) * camera.width_px + u];
      map_x.at<float>(v, u) = p.x;
      map_y.at<float>(v, u) = p.y;
    }
  }
  cv::Mat distorted;
  cv::remap(undistorted, distorted, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(120));
  return distorted;
}

/// Range error per detected id against eq. 5 from the true pose; the worst bearing error goes to *worst_bearing.
std::map<int, double> rangeErrors(const ArucoDetector& detector, const cv::Mat& frame, double* worst_bearing = nullptr)
{
  std::map<int, double> errors;
  double bearing = 0.0;
  for (const MarkerObservation& o : detector.detect(frame).observations)
  {
    const MarkerPose* marker = paperRoomMarkers().find(o.id);
    const Eigen::Vector2d truth = observation::predict(kPose, {marker->x, marker->y});
    errors[o.id] = std::abs(o.range_m - truth(0));
    bearing = std::max(bearing, std::abs(wrapAngle(o.bearing_rad - truth(1))));
  }
  if (worst_bearing != nullptr)
  {
    *worst_bearing = bearing;
  }
  return errors;
}

ArucoDetector detectorFor(const PinholeCamera& camera, const std::vector<double>& distortion)
{
  ArucoDetectorParams params;
  params.camera = camera;
  params.distortion_coefficients = distortion;
  return ArucoDetector(params, paperRoomMarkers());
}
}  // namespace

TEST(ArucoDistortion, Bebop2StreamSeesTheWiderFieldOfView)
{
  const PinholeCamera camera = bebop2Camera();
  double bearing = 0.0;
  const std::map<int, double> errors = rangeErrors(detectorFor(camera, {}), render(camera), &bearing);
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_LT(bearing, 0.005);
  for (int id : {19, 20, 21})
  {
    ASSERT_EQ(errors.count(id), 1u) << "marker " << id;
    EXPECT_LT(errors.at(id), 0.03) << "marker " << id;
  }
  // The simulator's 640x480 camera (f = 530 px) does not see marker 19 from here.
  const std::map<int, double> narrow = rangeErrors(detectorFor(PinholeCamera{}, {}), render(PinholeCamera{}));
  EXPECT_EQ(narrow.count(19), 0u);
  EXPECT_EQ(narrow.count(20), 1u);
}

TEST(ArucoDistortion, DistortionFromCameraInfoCorrectsTheRange)
{
  const PinholeCamera camera = bebop2Camera();
  const cv::Mat undistorted = render(camera);
  const cv::Mat barrel = distort(undistorted, camera, kBarrel);

  double bearing_with = 0.0, bearing_without = 0.0;
  const std::map<int, double> with_model = rangeErrors(detectorFor(camera, kBarrel), barrel, &bearing_with);
  const std::map<int, double> without = rangeErrors(detectorFor(camera, {}), barrel, &bearing_without);
  ASSERT_EQ(with_model.size(), 3u);
  EXPECT_LT(bearing_with, 0.01);
  EXPECT_GT(bearing_without, 0.02);  // the edge markers also appear closer to the axis than they are
  double worst_with = 0.0, worst_without = 0.0;
  for (const auto& [id, error] : with_model)
  {
    EXPECT_LT(error, 0.04) << "marker " << id;
    worst_with = std::max(worst_with, error);
  }
  for (const auto& [id, error] : without)
  {
    worst_without = std::max(worst_without, error);
  }
  // Ignoring the barrel distortion shrinks the edge markers in the image: their ranges come out long.
  EXPECT_GT(worst_without, 0.1);
  EXPECT_GT(worst_without, 3.0 * worst_with);
  std::printf(
      "barrel k1 = %.2f: worst range error %.3f m / bearing error %.4f rad with the model, %.3f m / %.4f rad "
      "without\n",
      kBarrel[0], worst_with, bearing_with, worst_without, bearing_without);

  // The Bebop2's own calibration: nearly rectified, the model changes the ranges by millimetres.
  const cv::Mat bebop = distort(undistorted, camera, kBebop2Distortion);
  double bearing_bebop = 0.0;
  const std::map<int, double> bebop_with = rangeErrors(detectorFor(camera, kBebop2Distortion), bebop, &bearing_bebop);
  EXPECT_LT(bearing_bebop, 0.005);
  const std::map<int, double> bebop_without = rangeErrors(detectorFor(camera, {}), bebop);
  ASSERT_EQ(bebop_with.size(), 3u);
  for (const auto& [id, error] : bebop_with)
  {
    EXPECT_LT(error, 0.03) << "marker " << id;
    std::printf("Bebop2 D, marker %d: range error %.4f m with the model, %.4f m without\n", id, error,
                bebop_without.count(id) ? bebop_without.at(id) : -1.0);
  }
}

TEST(ArucoDistortion, ValidationNamesTheCoefficients)
{
  ArucoDetectorParams params;
  params.distortion_coefficients = {0.1, 0.0, 0.0};
  EXPECT_NE(params.validate().find("'distortion_coefficients'"), std::string::npos) << params.validate();
  params.distortion_coefficients = {0.1, 0.0, std::nan(""), 0.0, 0.0};
  EXPECT_NE(params.validate().find("'distortion_coefficients[2]'"), std::string::npos) << params.validate();
  EXPECT_THROW(ArucoDetector(params, paperRoomMarkers()), std::invalid_argument);
  for (std::size_t n : {0u, 4u, 5u, 8u})
  {
    params.distortion_coefficients.assign(n, 0.01);
    EXPECT_EQ(params.validate(), "") << n;
  }
}
