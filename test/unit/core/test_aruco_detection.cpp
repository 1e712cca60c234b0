// Detection on rendered frames at known poses: the renderer and the detector checked against each other and
// against the geometry of eq. 5.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "uav_mdp_nav/core/common/angles.h"
#include "uav_mdp_nav/core/localization/aruco_detector.h"
#include "uav_mdp_nav/core/localization/camera_renderer.h"
#include "uav_mdp_nav/core/localization/detector_error.h"
#include "uav_mdp_nav/core/map/line_of_sight.h"
#include "uav_mdp_nav/core/localization/localization_flight.h"
#include "uav_mdp_nav/core/localization/observation_model.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"
#include "uav_mdp_nav/core/common/random.h"

namespace
{
using namespace uav_mdp_nav::core;

constexpr double kDeg = M_PI / 180.0;

/// One marker at the origin on a wall x = 0, facing +x.
MarkerMap singleMarker(int id = 7, double size_m = 0.2)
{
  return MarkerMap("DICT_4X4_50", {{id, 0.0, 0.0, 0.0, size_m, {}}});
}

/// A drone at distance_m from the marker at the origin, viewing_angle_rad off its normal, looking at it with
/// the marker bearing_rad off the optical axis.
Pose2D viewpoint(double distance_m, double viewing_angle_rad, double bearing_rad = 0.0)
{
  const double x = distance_m * std::cos(viewing_angle_rad);
  const double y = distance_m * std::sin(viewing_angle_rad);
  return {x, y, wrapAngle(std::atan2(-y, -x) - bearing_rad)};
}

CameraRendererParams realisticRendering()
{
  CameraRendererParams params;
  params.blur_sigma_px = 0.5;
  params.pixel_noise_std = 2.0;
  params.seed = 11;
  return params;
}

struct ViewError
{
  int frames = 0;
  int detected = 0;
  double max_range_error_m = 0.0;
  double max_bearing_error_rad = 0.0;
  double sum_range_error_m = 0.0;
  double sum_bearing_error_rad = 0.0;
};

ViewError measure(CameraRenderer& renderer, const ArucoDetector& detector, const Pose2D& pose,
                  const Eigen::Vector2d& landmark, int frames)
{
  ViewError error;
  const Eigen::Vector2d truth = observation::predict(pose, landmark);
  for (int f = 0; f < frames; ++f)
  {
    const MarkerDetections detections = detector.detect(renderer.render(pose));
    ++error.frames;
    if (detections.observations.size() != 1)
    {
      continue;
    }
    ++error.detected;
    const double range_error = std::abs(detections.observations[0].range_m - truth(0));
    const double bearing_error = std::abs(wrapAngle(detections.observations[0].bearing_rad - truth(1)));
    error.max_range_error_m = std::max(error.max_range_error_m, range_error);
    error.max_bearing_error_rad = std::max(error.max_bearing_error_rad, bearing_error);
    error.sum_range_error_m += range_error;
    error.sum_bearing_error_rad += bearing_error;
  }
  return error;
}
}  // namespace

TEST(ArucoDetection, FrontalViewsBetweenOneAndThreeMetres)
{
  const MarkerMap map = singleMarker();
  CameraRenderer renderer(realisticRendering(), map);
  const ArucoDetector detector(ArucoDetectorParams{}, map);
  for (double distance = 1.0; distance <= 3.0 + 1e-9; distance += 0.25)
  {
    for (double bearing_deg : {-20.0, 0.0, 20.0})
    {
      const Pose2D pose = viewpoint(distance, 0.0, bearing_deg * kDeg);
      const ViewError error = measure(renderer, detector, pose, {0.0, 0.0}, 5);
      EXPECT_EQ(error.detected, error.frames) << distance << " m, bearing " << bearing_deg;
      EXPECT_LT(error.max_range_error_m, 0.03) << distance << " m, bearing " << bearing_deg;
      EXPECT_LT(error.max_bearing_error_rad, 1.0 * kDeg) << distance << " m, bearing " << bearing_deg;
    }
  }
}

TEST(ArucoDetection, IncidenceAngleIsMeasured)
{
  const MarkerMap map = singleMarker();
  CameraRenderer renderer(CameraRendererParams{}, map);
  const ArucoDetector detector(ArucoDetectorParams{}, map);
  for (double angle_deg : {0.0, 30.0, 50.0})
  {
    const MarkerDetections d = detector.detect(renderer.render(viewpoint(1.5, angle_deg * kDeg)));
    ASSERT_EQ(d.observations.size(), 1u) << angle_deg;
    EXPECT_NEAR(d.observations[0].incidence_rad, angle_deg * kDeg, 5.0 * kDeg) << angle_deg;
    // eq. 6 covariance comes with the observation.
    const Eigen::Matrix2d expected = observation::noiseCovariance(detector.params().noise, d.observations[0].range_m,
                                                                  d.observations[0].incidence_rad);
    EXPECT_TRUE(d.observations[0].covariance.isApprox(expected));
  }
}

TEST(ArucoDetection, SweepDistanceAndViewingAngle)
{
  // The error table of docs/localization_notes.md: mean (max) errors over 3 bearings x 4 noisy frames.
  const MarkerMap map = singleMarker();
  CameraRenderer renderer(realisticRendering(), map);
  ArucoDetectorParams params;
  params.max_range_m = 10.0;  // measure beyond the default cut-off too
  const ArucoDetector detector(params, map);
  std::printf("| distance m | angle deg | detected | range err mean (max) cm | bearing err mean (max) deg |\n");
  std::printf("|---|---|---|---|---|\n");
  for (double distance : {0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 5.0})
  {
    for (double angle_deg : {0.0, 20.0, 40.0, 60.0, 70.0})
    {
      ViewError total;
      for (double bearing_deg : {-15.0, 0.0, 15.0})
      {
        const ViewError e =
            measure(renderer, detector, viewpoint(distance, angle_deg * kDeg, bearing_deg * kDeg), {0.0, 0.0}, 4);
        total.frames += e.frames;
        total.detected += e.detected;
        total.sum_range_error_m += e.sum_range_error_m;
        total.sum_bearing_error_rad += e.sum_bearing_error_rad;
        total.max_range_error_m = std::max(total.max_range_error_m, e.max_range_error_m);
        total.max_bearing_error_rad = std::max(total.max_bearing_error_rad, e.max_bearing_error_rad);
      }
      const int n = std::max(total.detected, 1);
      std::printf("| %.1f | %.0f | %d/%d | %.2f (%.2f) | %.2f (%.2f) |\n", distance, angle_deg, total.detected,
                  total.frames, 100 * total.sum_range_error_m / n, 100 * total.max_range_error_m,
                  total.sum_bearing_error_rad / n / kDeg, total.max_bearing_error_rad / kDeg);
      if (distance <= 3.0 && angle_deg <= 60.0)
      {
        EXPECT_EQ(total.detected, total.frames) << distance << " m at " << angle_deg << " deg";
      }
      // Range error grows with distance squared (a fixed sub-pixel corner bias on a shrinking square).
      if (total.detected > 0 && (distance <= 2.0 || (distance <= 3.0 && angle_deg <= 20.0)))
      {
        EXPECT_LT(total.max_range_error_m, 0.05) << distance << " m at " << angle_deg << " deg";
        EXPECT_LT(total.max_bearing_error_rad, 1.0 * kDeg) << distance << " m at " << angle_deg << " deg";
      }
    }
  }
}

// The figures behind eq. 6's model (docs/localization_notes.md): the range error is a bias growing about as range
// squared that stays from frame to frame, and the declared model follows it.
TEST(DetectorError, RangeBiasGrowsWithRangeSquaredAndPersists)
{
  DetectorErrorStudyParams params;
  params.ranges_m = {1.0, 2.0, 3.0};
  params.viewing_angles_rad = {0.0};
  params.bearings_rad = {0.0};
  params.frames_per_track = 6;
  params.renderer = realisticRendering();
  const DetectorErrorStudy study = measureDetectorError(params);
  ASSERT_EQ(study.cells.size(), 3u);
  for (const DetectorErrorCell& cell : study.cells)
  {
    EXPECT_EQ(cell.detected, cell.frames) << cell.range_m;
    EXPECT_GT(cell.range_bias_m, 2.0 * cell.range_std_m) << cell.range_m << " m: a bias, not white noise";
    // The declared model (without the correlation inflation) within a factor 3 of the measured rms error (the fit
    // is pulled up by the oblique far cells: 2-2.7 x head-on).
    const double model_std = std::sqrt(observation::noiseCovariance(ObservationNoiseParams{}, cell.range_m, 0.0)(0, 0) /
                                       ObservationNoiseParams{}.correlated_frames);
    EXPECT_GT(model_std, 0.75 * cell.range_rms_m) << cell.range_m;
    EXPECT_LT(model_std, 3.0 * cell.range_rms_m) << cell.range_m;
  }
  EXPECT_GT(study.cells[2].range_bias_m, 5.0 * study.cells[0].range_bias_m);  // (3 / 1)^2 = 9
  EXPECT_GT(study.range_correlation, 0.8);
  EXPECT_LT(study.cells[2].bearing_rms_rad, 0.002);
}

TEST(DetectorError, FitRecoversANonNegativeModel)
{
  std::vector<double> ranges, angles, rms;
  for (double r : {0.5, 1.0, 2.0, 3.0})
  {
    for (double a : {0.0, 0.5, 1.0})
    {
      ranges.push_back(r);
      angles.push_back(a);
      rms.push_back(0.002 + 0.005 * r * r + 0.02 * a);
    }
  }
  const ErrorModelFit fit = fitErrorModel(ranges, angles, rms);
  EXPECT_NEAR(fit.base, 0.002, 1e-9);
  EXPECT_NEAR(fit.per_m2, 0.005, 1e-9);
  EXPECT_NEAR(fit.per_rad, 0.02, 1e-9);
  // An error falling with the angle: the angle term is clamped at zero, not negative.
  for (std::size_t i = 0; i < rms.size(); ++i)
  {
    rms[i] = 0.05 - 0.02 * angles[i];
  }
  const ErrorModelFit clamped = fitErrorModel(ranges, angles, rms);
  EXPECT_GE(clamped.per_rad, 0.0);
  EXPECT_GE(clamped.per_m2, 0.0);
  EXPECT_GT(clamped.base, 0.0);
}

TEST(DetectorError, EmptyGridIsAClearError)
{
  DetectorErrorStudyParams params;
  params.ranges_m.clear();
  try
  {
    measureDetectorError(params);
    FAIL() << "expected std::invalid_argument";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("ranges_m"), std::string::npos) << e.what();
  }
}

TEST(CameraRenderer, DrawsOnlyMarkersInFrontFacingAndInsideTheImage)
{
  const MarkerMap map("DICT_4X4_50", {{1, 0.0, 0.0, 0.0, 0.2, {}},        // wall x = 0, facing +x
                                      {2, 2.0, 3.0, -M_PI / 2, 0.2, {}},  // facing -y
                                      {3, 4.0, 0.0, M_PI, 0.2, {}}});     // facing -x
  CameraRenderer renderer(CameraRendererParams{}, map);
  std::vector<int> visible;
  renderer.render({2.0, 0.0, M_PI}, &visible);  // looking at marker 1; marker 3 behind; marker 2 out of view
  EXPECT_EQ(visible, std::vector<int>({1}));
  renderer.render({2.0, 0.0, 0.0}, &visible);  // looking at marker 3
  EXPECT_EQ(visible, std::vector<int>({3}));
  renderer.render({0.5, 1.0, -0.05}, &visible);  // marker 3 at ~76 deg incidence... beyond the image, none
  EXPECT_TRUE(std::find(visible.begin(), visible.end(), 1) == visible.end());
  // From behind marker 1 (x < 0, looking +x): its back is not drawn.
  renderer.render({-2.0, 0.0, 0.0}, &visible);
  EXPECT_TRUE(std::find(visible.begin(), visible.end(), 1) == visible.end());
  EXPECT_TRUE(std::find(visible.begin(), visible.end(), 3) != visible.end());
}

TEST(CameraRenderer, IncidenceBeyondLimitIsNotDrawn)
{
  const MarkerMap map = singleMarker();
  CameraRenderer renderer(CameraRendererParams{}, map);
  std::vector<int> visible;
  renderer.render(viewpoint(2.0, 70.0 * kDeg), &visible);
  EXPECT_EQ(visible.size(), 1u);
  renderer.render(viewpoint(2.0, 84.0 * kDeg), &visible);
  EXPECT_TRUE(visible.empty());
}

TEST(CameraRenderer, LineOfSightHidesMarkersBehindWalls)
{
  const MarkerMap map = singleMarker();
  int calls = 0;
  // A wall along x = 1 between y = -1 and 1.
  CameraRenderer renderer(CameraRendererParams{}, map,
                          [&calls](double x0, double, double x1, double)
                          {
                            ++calls;
                            return !((x0 - 1.0) * (x1 - 1.0) < 0.0);
                          });
  std::vector<int> visible;
  renderer.render(viewpoint(2.0, 0.0), &visible);
  EXPECT_TRUE(visible.empty());
  EXPECT_TRUE(
      ArucoDetector(ArucoDetectorParams{}, map).detect(renderer.render(viewpoint(2.0, 0.0))).observations.empty());
  renderer.render(viewpoint(0.8, 0.0), &visible);
  EXPECT_EQ(visible.size(), 1u);
  EXPECT_GT(calls, 0);
}

TEST(CameraRenderer, SeededNoiseIsReproducible)
{
  const MarkerMap map = singleMarker();
  CameraRenderer a(realisticRendering(), map), b(realisticRendering(), map);
  const cv::Mat fa = a.render(viewpoint(1.5, 0.2));
  const cv::Mat fb = b.render(viewpoint(1.5, 0.2));
  EXPECT_EQ(cv::norm(fa, fb, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(fa, a.render(viewpoint(1.5, 0.2)), cv::NORM_INF), 0.0);  // fresh noise each frame
}

TEST(ArucoDetection, UnknownIdsAreReturnedSeparately)
{
  const MarkerMap world("DICT_4X4_50", {{5, 0.0, 0.3, 0.0, 0.2, {}}, {9, 0.0, -0.3, 0.0, 0.2, {}}});
  const MarkerMap known("DICT_4X4_50", {{5, 0.0, 0.3, 0.0, 0.2, {}}});
  CameraRenderer renderer(CameraRendererParams{}, world);
  const ArucoDetector detector(ArucoDetectorParams{}, known);
  const MarkerDetections d = detector.detect(renderer.render(viewpoint(1.5, 0.0)));
  ASSERT_EQ(d.observations.size(), 1u);
  EXPECT_EQ(d.observations[0].id, 5);
  EXPECT_EQ(d.unknown_ids, std::vector<int>({9}));
}

TEST(ArucoDetection, RejectsWrongImages)
{
  const MarkerMap map = singleMarker();
  const ArucoDetector detector(ArucoDetectorParams{}, map);
  EXPECT_THROW(detector.detect(cv::Mat(100, 100, CV_8UC1, cv::Scalar(0))), std::invalid_argument);
  EXPECT_THROW(detector.detect(cv::Mat(480, 640, CV_8UC3, cv::Scalar(0))), std::invalid_argument);
  EXPECT_TRUE(detector.detect(cv::Mat(480, 640, CV_8UC1, cv::Scalar(128))).observations.empty());
  ArucoDetectorParams bad;
  bad.camera.fx_px = std::nan("");
  EXPECT_THROW(ArucoDetector(bad, map), std::invalid_argument);
}

namespace
{
/// True when every cell within clearance_m of (x, y) is free: the drone's body fits there.
bool hasClearance(const OccupancyMap& map, double x, double y, double clearance_m)
{
  for (double dx = -clearance_m; dx <= clearance_m; dx += map.resolution())
  {
    for (double dy = -clearance_m; dy <= clearance_m; dy += map.resolution())
    {
      const CellIndex c = map.worldToCell(x + dx, y + dy);
      if (!map.contains(c) || map.isBlocked(c))
      {
        return false;
      }
    }
  }
  return true;
}

/// Poses of the check: half along localization_eval's scripted loop (0,0) -> (4,0) -> (4,6) -> (0,6) -> (0,0),
/// heading along the leg give or take 0.4 rad; half anywhere in the room, looking at a random marker up to 0.7 rad
/// off (oblique views, and up to the room's diagonal away: far beyond max_range_m). Only poses with 0.2 m of free
/// space around them.
std::vector<Pose2D> paperRoomViews(const OccupancyMap& map, const MarkerMap& markers, int count, RandomSource& rng)
{
  const double loop[5][2] = {{0.0, 0.0}, {4.0, 0.0}, {4.0, 6.0}, {0.0, 6.0}, {0.0, 0.0}};
  std::vector<Pose2D> poses;
  while (static_cast<int>(poses.size()) < count)
  {
    Pose2D pose;
    if (poses.size() % 2 == 0)
    {
      const int leg = static_cast<int>(rng.uniform01() * 4.0) % 4;
      const double along = rng.uniform01();
      const double dx = loop[leg + 1][0] - loop[leg][0];
      const double dy = loop[leg + 1][1] - loop[leg][1];
      pose = {loop[leg][0] + along * dx, loop[leg][1] + along * dy,
              wrapAngle(std::atan2(dy, dx) + 0.8 * (rng.uniform01() - 0.5))};
    }
    else
    {
      const MarkerPose& target =
          markers.markers()[static_cast<std::size_t>(rng.uniform01() * markers.markers().size())];
      pose.x = map.originX() + rng.uniform01() * map.sizeX();
      pose.y = map.originY() + rng.uniform01() * map.sizeY();
      pose.theta = wrapAngle(std::atan2(target.y - pose.y, target.x - pose.x) + 1.4 * (rng.uniform01() - 0.5));
    }
    if (hasClearance(map, pose.x, pose.y, 0.2))
    {
      poses.push_back(pose);
    }
  }
  return poses;
}
}  // namespace

// The detector must never report a marker that is not there: a wrong id would pull the EKF to another wall's
// marker (the gate catches only gross ones). Every reported id, unknown ones included, must be one the renderer
// drew in this frame, and where it says: bearing within 1 deg, range within 0.5 m of the truth (a misread of one
// marker as another marker that is also in view would otherwise pass).
TEST(ArucoDetection, NoWrongIdsOverSeededPaperRoomViews)
{
  const OccupancyMap map = OccupancyMap::loadFromYaml(std::string(UAV_SOURCE_DIR) + "/maps/paper_room.yaml");
  const MarkerMap markers = MarkerMap::loadYaml(std::string(UAV_SOURCE_DIR) + "/maps/paper_room_markers.yaml");
  CameraRenderer renderer(realisticRendering(), markers,
                          [&map](double x0, double y0, double x1, double y1)
                          { return lineOfSightFree(map, x0, y0, x1, y1); });
  const ArucoDetector detector(ArucoDetectorParams{}, markers);
  RandomSource rng(2024);
  const std::vector<Pose2D> poses = paperRoomViews(map, markers, 300, rng);

  int correct = 0, wrong = 0, visible_in_range = 0, detected_in_range = 0;
  std::vector<double> detect_ms;
  for (const Pose2D& pose : poses)
  {
    std::vector<int> whole, drawn;
    const cv::Mat frame = renderer.render(pose, &whole, &drawn);
    const auto start = std::chrono::steady_clock::now();
    const MarkerDetections detections = detector.detect(frame);
    detect_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    for (int id : detections.unknown_ids)
    {
      ++wrong;
      ADD_FAILURE() << "id " << id << " (not in the map) detected from (" << pose.x << ", " << pose.y << ", "
                    << pose.theta << ")";
    }
    for (const MarkerObservation& o : detections.observations)
    {
      const MarkerPose* marker = markers.find(o.id);
      const Eigen::Vector2d truth = observation::predict(pose, {marker->x, marker->y});
      const bool was_drawn = std::find(drawn.begin(), drawn.end(), o.id) != drawn.end();
      const bool in_place =
          std::abs(wrapAngle(o.bearing_rad - truth(1))) < 1.0 * kDeg && std::abs(o.range_m - truth(0)) < 0.5;
      if (was_drawn && in_place)
      {
        ++correct;
        continue;
      }
      ++wrong;
      ADD_FAILURE() << "id " << o.id << (was_drawn ? " drawn but" : " not drawn,") << " detected at range " << o.range_m
                    << " bearing " << o.bearing_rad << " (truth " << truth(0) << ", " << truth(1) << ") from ("
                    << pose.x << ", " << pose.y << ", " << pose.theta << ")";
    }
    for (int id : whole)
    {
      const MarkerPose* marker = markers.find(id);
      if (std::hypot(marker->x - pose.x, marker->y - pose.y) <= detector.params().max_range_m)
      {
        ++visible_in_range;
        detected_in_range += std::any_of(detections.observations.begin(), detections.observations.end(),
                                         [id](const MarkerObservation& o) { return o.id == id; });
      }
    }
  }
  std::printf(
      "%zu frames: %d correct detections, %d wrong; %d/%d whole markers within range detected; detect "
      "median %.2f ms, p99 %.2f ms\n",
      poses.size(), correct, wrong, detected_in_range, visible_in_range, percentile(detect_ms, 50.0),
      percentile(detect_ms, 99.0));
  EXPECT_EQ(wrong, 0);
  // Not vacuous: the views do show markers, and most whole ones in range are found.
  EXPECT_GT(correct, 300);
  EXPECT_GT(detected_in_range, 0.85 * visible_in_range);
}

// The warehouse's 965 markers need DICT_4X4_1000, whose codes lie closer to each other than DICT_4X4_50's: the
// renderer must draw them and the detector must read them without taking one for another. Views from 0.8-3.5 m in
// front of random markers (up to 60 deg off their normal, the marker up to 0.4 rad off the optical axis).
TEST(ArucoDetection, NoWrongIdsOverSeededWarehouseViews)
{
  const OccupancyMap map = OccupancyMap::loadFromYaml(std::string(UAV_SOURCE_DIR) + "/maps/warehouse.yaml");
  const MarkerMap markers = MarkerMap::loadYaml(std::string(UAV_SOURCE_DIR) + "/maps/warehouse_markers.yaml");
  ASSERT_EQ(markers.dictionaryName(), "DICT_4X4_1000");
  ASSERT_GT(markers.markers().size(), 250u);
  CameraRenderer renderer(realisticRendering(), markers, mapLineOfSight(map));
  const ArucoDetector detector(ArucoDetectorParams{}, markers);
  RandomSource rng(7);
  int frames = 0, correct = 0, wrong = 0, high_ids = 0;
  while (frames < 200)
  {
    const MarkerPose& target = markers.markers()[static_cast<std::size_t>(rng.uniform01() * markers.markers().size())];
    const double distance = 0.8 + 2.7 * rng.uniform01();
    const double off_normal = target.yaw + (2.0 * rng.uniform01() - 1.0) * 60.0 * kDeg;
    Pose2D pose{target.x + distance * std::cos(off_normal), target.y + distance * std::sin(off_normal), 0.0};
    pose.theta = wrapAngle(std::atan2(target.y - pose.y, target.x - pose.x) + 0.8 * (rng.uniform01() - 0.5));
    if (!hasClearance(map, pose.x, pose.y, 0.2))
    {
      continue;
    }
    ++frames;
    std::vector<int> whole, drawn;
    const MarkerDetections detections = detector.detect(renderer.render(pose, &whole, &drawn));
    wrong += static_cast<int>(detections.unknown_ids.size());
    for (const MarkerObservation& o : detections.observations)
    {
      const MarkerPose* marker = markers.find(o.id);
      const Eigen::Vector2d truth = observation::predict(pose, {marker->x, marker->y});
      const bool ok = std::find(drawn.begin(), drawn.end(), o.id) != drawn.end() &&
                      std::abs(wrapAngle(o.bearing_rad - truth(1))) < 1.0 * kDeg &&
                      std::abs(o.range_m - truth(0)) < 0.5;
      (ok ? correct : wrong) += 1;
      high_ids += ok && o.id >= 250;
      EXPECT_TRUE(ok) << "id " << o.id << " from (" << pose.x << ", " << pose.y << ", " << pose.theta << ")";
    }
  }
  std::printf("%d warehouse frames: %d correct detections (%d of ids >= 250), %d wrong\n", frames, correct, high_ids,
              wrong);
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(correct, 200);  // not vacuous: most frames show their target
  EXPECT_GT(high_ids, 50);  // ids beyond DICT_4X4_250 are drawn and read
}
