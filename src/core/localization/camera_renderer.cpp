#include "uav_mdp_nav/core/localization/camera_renderer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

#include "uav_mdp_nav/core/localization/observation_model.h"

namespace uav_mdp_nav
{
namespace core
{
namespace
{
// Bitmaps at 1, 2, 4, ... 32 px per marker cell (a mipmap). Each marker is warped from the largest one not bigger
// than its image, so the warp only magnifies: bilinear minification aliases the edges and biases the range by cm.
constexpr int kMipLevels = 6;
constexpr int kQuietZoneCells = 1;  // white border around the black square, in cells
constexpr double kNearPlaneM = 0.05;

/// A point in the camera frame (x right, y down, z forward) of a camera at pose, height camera_height_m.
cv::Point3d toCamera(const Pose2D& pose, double camera_height_m, double x, double y, double z)
{
  const double dx = x - pose.x;
  const double dy = y - pose.y;
  const double c = std::cos(pose.theta);
  const double s = std::sin(pose.theta);
  const double forward = c * dx + s * dy;
  const double left = -s * dx + c * dy;
  return {-left, camera_height_m - z, forward};
}
}  // namespace

std::string CameraRendererParams::validate() const
{
  return checkFields("renderer", *this)
      .require(max_incidence_rad < M_PI / 2, "'max_incidence_rad' must be below pi/2")
      .error();
}

CameraRenderer::CameraRenderer(const CameraRendererParams& params, const MarkerMap& markers,
                               LineOfSightFn line_of_sight)
  : params_(params), markers_(markers), line_of_sight_(std::move(line_of_sight)), rng_(params.seed)
{
  const std::string error = params_.validate();
  if (!error.empty())
  {
    throw std::invalid_argument(error);
  }
  const cv::Ptr<cv::aruco::Dictionary> dictionary = cv::aruco::getPredefinedDictionary(markers_.dictionaryId());
  const int marker_cells = dictionary->markerSize + 2;  // data bits plus the one-cell black border
  quiet_zone_scale_ = static_cast<double>(marker_cells + 2 * kQuietZoneCells) / marker_cells;
  bordered_cells_ = marker_cells + 2 * kQuietZoneCells;
  for (const MarkerPose& marker : markers_.markers())
  {
    std::vector<cv::Mat> levels;
    for (int level = 0; level < kMipLevels; ++level)
    {
      const int cell_px = 1 << level;
      cv::Mat black_square;
      cv::aruco::drawMarker(dictionary, marker.id, marker_cells * cell_px, black_square, 1);
      cv::Mat bitmap;
      const int border_px = kQuietZoneCells * cell_px;
      cv::copyMakeBorder(black_square, bitmap, border_px, border_px, border_px, border_px, cv::BORDER_CONSTANT,
                         cv::Scalar(255));
      levels.push_back(bitmap);
    }
    bitmaps_.push_back(levels);
  }
}

cv::Mat CameraRenderer::render(const Pose2D& pose, std::vector<int>* visible_ids, std::vector<int>* drawn_ids)
{
  const PinholeCamera& cam = params_.camera;
  cv::Mat frame(cam.height_px, cam.width_px, CV_8UC1, cv::Scalar(params_.wall_grey));
  const int horizon_row = std::clamp(static_cast<int>(std::lround(cam.cy_px)), 0, cam.height_px);
  frame.rowRange(horizon_row, cam.height_px).setTo(params_.floor_grey);
  if (visible_ids != nullptr)
  {
    visible_ids->clear();
  }
  if (drawn_ids != nullptr)
  {
    drawn_ids->clear();
  }

  struct Candidate
  {
    std::size_t index;
    double depth_m;
    std::array<cv::Point2f, 4> corners;
  };
  std::vector<Candidate> candidates;
  const cv::Rect image_rect(0, 0, cam.width_px, cam.height_px);
  for (std::size_t i = 0; i < markers_.markers().size(); ++i)
  {
    const MarkerPose& m = markers_.markers()[i];
    if (observation::incidenceAngle(m.x, m.y, m.yaw, pose.x, pose.y) > params_.max_incidence_rad)
    {
      continue;  // seen edge-on or from behind
    }
    const double z = m.heightOr(cam.height_m);
    const cv::Point3d centre = toCamera(pose, cam.height_m, m.x, m.y, z);
    if (centre.z <= kNearPlaneM)
    {
      continue;
    }
    // Corners of the bordered square, in ArUco order (top-left, top-right, bottom-right, bottom-left) as seen
    // facing the marker: the viewer's right is the normal turned by +90 degrees.
    const double half = 0.5 * m.size_m * quiet_zone_scale_;
    const double right_x = -std::sin(m.yaw);
    const double right_y = std::cos(m.yaw);
    const double offsets[4][2] = {{-half, half}, {half, half}, {half, -half}, {-half, -half}};
    Candidate candidate{i, centre.z, {}};
    bool in_front = true;
    for (int k = 0; k < 4; ++k)
    {
      const cv::Point3d p =
          toCamera(pose, cam.height_m, m.x + offsets[k][0] * right_x, m.y + offsets[k][0] * right_y, z + offsets[k][1]);
      if (p.z <= kNearPlaneM)
      {
        in_front = false;
        break;
      }
      candidate.corners[k] = cv::Point2f(static_cast<float>(cam.cx_px + cam.fx_px * p.x / p.z),
                                         static_cast<float>(cam.cy_px + cam.fy_px * p.y / p.z));
    }
    if (!in_front)
    {
      continue;
    }
    if (line_of_sight_ && !line_of_sight_(pose.x, pose.y, m.x + params_.occlusion_margin_m * std::cos(m.yaw),
                                          m.y + params_.occlusion_margin_m * std::sin(m.yaw)))
    {
      continue;  // behind a wall
    }
    candidates.push_back(candidate);
  }

  // Painter's order: far markers first, so a near one covers them.
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& b) { return a.depth_m > b.depth_m; });
  for (const Candidate& c : candidates)
  {
    double longest_side_px = 0.0;
    for (int k = 0; k < 4; ++k)
    {
      longest_side_px = std::max(longest_side_px, cv::norm(c.corners[(k + 1) % 4] - c.corners[k]));
    }
    int level = 0;
    while (level + 1 < kMipLevels && (2 << level) * bordered_cells_ <= longest_side_px)
    {
      ++level;
    }
    const cv::Mat& bitmap = bitmaps_[c.index][level];
    const float edge = static_cast<float>(bitmap.cols) - 0.5f;  // outer edges of the bitmap's edge pixels
    const cv::Point2f source[4] = {{-0.5f, -0.5f}, {edge, -0.5f}, {edge, edge}, {-0.5f, edge}};
    const cv::Rect bounds = cv::boundingRect(std::vector<cv::Point2f>(c.corners.begin(), c.corners.end()));
    const cv::Rect roi = (bounds + cv::Size(2, 2) - cv::Point(1, 1)) & image_rect;
    if (roi.empty())
    {
      continue;
    }
    cv::Point2f target[4];
    for (int k = 0; k < 4; ++k)
    {
      target[k] = c.corners[k] - cv::Point2f(static_cast<float>(roi.x), static_cast<float>(roi.y));
    }
    cv::Mat patch = frame(roi);
    // Warp into the bounding rectangle only; BORDER_TRANSPARENT leaves the background outside the marker.
    cv::warpPerspective(bitmap, patch, cv::getPerspectiveTransform(source, target), roi.size(), cv::INTER_LINEAR,
                        cv::BORDER_TRANSPARENT);
    if (drawn_ids != nullptr)
    {
      drawn_ids->push_back(markers_.markers()[c.index].id);
    }
    if (visible_ids != nullptr && bounds == (bounds & image_rect))
    {
      visible_ids->push_back(markers_.markers()[c.index].id);
    }
  }

  if (params_.blur_sigma_px > 0.0)
  {
    cv::GaussianBlur(frame, frame, cv::Size(), params_.blur_sigma_px);
  }
  if (params_.pixel_noise_std > 0.0)
  {
    cv::Mat noise(frame.size(), CV_16SC1);
    rng_.fill(noise, cv::RNG::NORMAL, 0.0, params_.pixel_noise_std);
    cv::Mat noisy;
    cv::add(frame, noise, noisy, cv::noArray(), CV_8UC1);
    frame = noisy;
  }
  return frame;
}

}  // namespace core
}  // namespace uav_mdp_nav
