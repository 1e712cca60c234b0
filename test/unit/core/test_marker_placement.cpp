// Markers for any map (marker_placement.h, marker_map_check.h, marker_sheet.h) on small drawn maps.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

#include "uav_mdp_nav/core/localization/marker_coverage.h"
#include "uav_mdp_nav/core/localization/marker_map_check.h"
#include "uav_mdp_nav/core/localization/marker_placement.h"
#include "uav_mdp_nav/core/localization/marker_sheet.h"
#include "uav_mdp_nav/core/map/line_of_sight.h"

namespace
{
using namespace uav_mdp_nav::core;

constexpr double kResolution = 0.05;

/// Marks the cells whose centres lie in [x0, x1] x [y0, y1] (world metres) occupied.
void block(OccupancyMap& map, double x0, double y0, double x1, double y1)
{
  for (int iy = 0; iy < map.height(); ++iy)
  {
    for (int ix = 0; ix < map.width(); ++ix)
    {
      double x = 0.0;
      double y = 0.0;
      map.cellCentre(CellIndex{ix, iy}, x, y);
      if (x >= x0 && x <= x1 && y >= y0 && y <= y1)
      {
        map.setValue(CellIndex{ix, iy}, kCellOccupied);
      }
    }
  }
}

/// A room of size_x by size_y metres with 0.1 m walls, its inner faces at x = 0.1, size_x - 0.1 and y = 0.1,
/// size_y - 0.1 (origin at 0, 0).
OccupancyMap room(double size_x, double size_y)
{
  OccupancyMap map(static_cast<int>(std::lround(size_x / kResolution)),
                   static_cast<int>(std::lround(size_y / kResolution)), kResolution, 0.0, 0.0);
  block(map, 0.0, 0.0, size_x, 0.1);
  block(map, 0.0, size_y - 0.1, size_x, size_y);
  block(map, 0.0, 0.0, 0.1, size_y);
  block(map, size_x - 0.1, 0.0, size_x, size_y);
  return map;
}

/// Places on a grid every step metres inside [x0, x1] x [y0, y1], ids 0, 1, ...
std::vector<ViewPoint> grid(double x0, double y0, double x1, double y1, double step)
{
  std::vector<ViewPoint> places;
  for (double y = y0; y <= y1 + 1e-9; y += step)
  {
    for (double x = x0; x <= x1 + 1e-9; x += step)
    {
      places.push_back(ViewPoint{static_cast<int>(places.size()), x, y});
    }
  }
  return places;
}

std::vector<MarkerProblem::Kind> kindsFor(const std::vector<MarkerProblem>& problems, int id)
{
  std::vector<MarkerProblem::Kind> kinds;
  for (const MarkerProblem& p : problems)
  {
    if (p.id == id)
    {
      kinds.push_back(p.kind);
    }
  }
  return kinds;
}
}  // namespace

TEST(WallFaces, TheFourInnerFacesOfARoomFaceIntoIt)
{
  const OccupancyMap map = room(4.0, 3.0);
  const std::vector<WallFace> faces = wallFacesFacingFreeSpace(map, 0.4);
  ASSERT_EQ(faces.size(), 4u);  // the outer faces border the edge of the grid, not free space
  std::multiset<long> lengths_cm;
  for (const WallFace& f : faces)
  {
    lengths_cm.insert(std::lround(100.0 * f.length()));
    const double mid_x = 0.5 * (f.x0 + f.x1);
    const double mid_y = 0.5 * (f.y0 + f.y1);
    EXPECT_TRUE(isOnWallFace(map, mid_x, mid_y, f.yaw)) << mid_x << ", " << mid_y << " yaw " << f.yaw;
    EXPECT_FALSE(isOnWallFace(map, mid_x, mid_y, f.yaw + M_PI)) << "reversed";
    // The face's normal points towards the room's centre.
    EXPECT_GT(std::cos(f.yaw) * (2.0 - mid_x) + std::sin(f.yaw) * (1.5 - mid_y), 0.0);
  }
  EXPECT_EQ(lengths_cm, (std::multiset<long>{380, 380, 280, 280}));
}

TEST(WallFaces, ShortFacesAreLeftOut)
{
  OccupancyMap map = room(4.0, 3.0);
  block(map, 1.9, 1.4, 2.1, 1.6);  // a 0.2 m pillar
  EXPECT_EQ(wallFacesFacingFreeSpace(map, 0.4).size(), 4u);
  EXPECT_EQ(wallFacesFacingFreeSpace(map, 0.2).size(), 8u);
}

TEST(PlaceMarkers, ARoomIsCoveredByItsWallMarkersAlone)
{
  const OccupancyMap map = room(4.0, 3.0);
  const std::vector<ViewPoint> places = grid(0.8, 0.8, 3.2, 2.2, 0.7);
  RandomSource rng(1);
  const MarkerPlacement placement = placeMarkers(map, places, MarkerPlacementOptions{}, rng);
  // round(3.8 / 1.5) = 3 on the long faces, max(2, round(2.8 / 1.5)) = 2 on the short ones.
  EXPECT_EQ(placement.on_faces, 10u);
  EXPECT_EQ(placement.filled_in, 0u);
  EXPECT_EQ(placement.markers.dictionaryName(), "DICT_4X4_50");
  EXPECT_EQ(placement.coverage.covered, places.size());
  EXPECT_TRUE(placement.uncoverable.empty());
  for (std::size_t i = 0; i < placement.markers.markers().size(); ++i)
  {
    EXPECT_EQ(placement.markers.markers()[i].id, static_cast<int>(i));
    EXPECT_DOUBLE_EQ(placement.markers.markers()[i].size_m, 0.2);
  }
  const MarkerMapFile file{placement.markers.dictionaryName(), placement.markers.markers()};
  for (const MarkerProblem& p : validateMarkerMap(map, file))
  {
    ADD_FAILURE() << p.message;
  }
}

// A corridor with wide spacing leaves parts of it blind; the greedy additions fill them in, for every seed.
TEST(PlaceMarkers, AdditionsCoverWhatTheSpacedMarkersLeaveBlind)
{
  const OccupancyMap map = room(16.0, 1.4);
  const std::vector<ViewPoint> places = grid(0.6, 0.7, 15.4, 0.7, 0.4);
  MarkerPlacementOptions options;
  options.spacing_m = 20.0;  // one or two per face
  const LineOfSightFn line_of_sight = mapLineOfSight(map);
  for (std::uint64_t seed = 1; seed <= 3; ++seed)
  {
    RandomSource rng(seed);
    const MarkerPlacement placement = placeMarkers(map, places, options, rng);
    EXPECT_EQ(placement.on_faces, 8u) << seed;  // 2 on every face (faces from twice min_face_m get two)
    EXPECT_GT(placement.filled_in, 0u) << seed;
    EXPECT_EQ(placement.coverage.covered, places.size()) << "seed " << seed;
    // The spaced markers alone (2 per face: at 4 m and 12 m along the long faces) leave parts of it blind.
    std::vector<MarkerPose> spaced(placement.markers.markers().begin(),
                                   placement.markers.markers().begin() + placement.on_faces);
    EXPECT_LT(markerCoverage(spaced, places, line_of_sight).covered + 5, places.size()) << seed;
    // Added markers keep size_m + 0.1 m apart.
    const auto& all = placement.markers.markers();
    for (std::size_t i = placement.on_faces; i < all.size(); ++i)
    {
      for (std::size_t j = 0; j < i; ++j)
      {
        EXPECT_GE(std::hypot(all[i].x - all[j].x, all[i].y - all[j].y), 0.3 - 1e-9) << i << " " << j;
      }
    }
  }
}

TEST(PlaceMarkers, OpenGroundFarFromWallsIsReportedUncoverable)
{
  const OccupancyMap map = room(12.0, 12.0);
  const std::vector<ViewPoint> places = {{7, 6.0, 6.0}, {8, 1.0, 1.0}};
  RandomSource rng(1);
  const MarkerPlacement placement = placeMarkers(map, places, MarkerPlacementOptions{}, rng);
  EXPECT_EQ(placement.uncoverable, std::vector<int>{7});
  EXPECT_EQ(placement.coverage.uncovered, std::vector<int>{7});
  EXPECT_EQ(placement.coverage.covered, 1u);
}

TEST(PlaceMarkers, ADictionaryThatRunsOutNamesThePlacesLeftUncovered)
{
  // A 120 m corridor needs more than DICT_4X4_50's 50 markers for two in view every 0.5 m (each marker counts for
  // about 3 m of it).
  const OccupancyMap map = room(120.0, 1.4);
  const std::vector<ViewPoint> places = grid(0.6, 0.7, 119.4, 0.7, 0.5);
  MarkerPlacementOptions options;
  options.spacing_m = 100.0;
  options.dictionary = "DICT_4X4_50";
  RandomSource rng(1);
  try
  {
    placeMarkers(map, places, options, rng);
    ADD_FAILURE() << "no error";
  }
  catch (const std::runtime_error& e)
  {
    const std::string message = e.what();
    EXPECT_NE(message.find("DICT_4X4_50"), std::string::npos) << message;
    EXPECT_NE(message.find("still without two markers in view"), std::string::npos) << message;
  }
  options.dictionary = "DICT_4X4_250";
  RandomSource rng_larger(1);
  const MarkerPlacement placement = placeMarkers(map, places, options, rng_larger);
  EXPECT_GT(placement.markers.markers().size(), 50u);
  EXPECT_EQ(placement.coverage.covered, places.size());
}

TEST(PlaceMarkers, InvalidOptionsNameTheField)
{
  const OccupancyMap map = room(4.0, 3.0);
  MarkerPlacementOptions options;
  options.spacing_m = -1.0;
  RandomSource rng(1);
  try
  {
    placeMarkers(map, {}, options, rng);
    ADD_FAILURE() << "no error";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("spacing_m"), std::string::npos) << e.what();
  }
  options = MarkerPlacementOptions{};
  options.dictionary = "DICT_9X9_7";
  EXPECT_THROW(placeMarkers(map, {}, options, rng), std::invalid_argument);
}

TEST(ValidateMarkerMap, ReportsEveryProblemWithTheMarkerId)
{
  OccupancyMap map = room(4.0, 3.0);
  block(map, 1.5, 1.0, 2.5, 2.0);  // a 1 m pillar
  MarkerMapFile file;
  file.dictionary = "DICT_4X4_50";
  const double face = M_PI / 2;  // the south wall's inner face at y = 0.1 faces +y
  file.markers = {
      {0, 1.0, 0.1, face, 0.2, {}},   // good
      {1, 2.0, 1.5, face, 0.2, {}},   // inside the pillar
      {2, 3.0, 0.1, -face, 0.2, {}},  // on the face, turned into the wall
      {3, 3.2, 1.5, 0.0, 0.2, {}},    // in the free space beside the pillar
      {0, 3.9, 1.5, M_PI, 0.2, {}},   // duplicate of id 0, on the east wall
      {60, 0.1, 2.0, 0.0, 0.2, {}},   // outside DICT_4X4_50, on the west wall
      {5, 1.1, 0.1, face, 0.2, {}},   // overlaps id 0
      {6, 9.0, 1.0, 0.0, 0.2, {}},    // off the map
  };
  const std::vector<MarkerProblem> problems = validateMarkerMap(map, file);
  using Kind = MarkerProblem::Kind;
  EXPECT_EQ(kindsFor(problems, 1), std::vector<Kind>{Kind::InsideWall});
  EXPECT_EQ(kindsFor(problems, 2), std::vector<Kind>{Kind::FacingWall});
  EXPECT_EQ(kindsFor(problems, 3), std::vector<Kind>{Kind::NotOnWall});
  EXPECT_EQ(kindsFor(problems, 0), std::vector<Kind>{Kind::DuplicateId});
  EXPECT_EQ(kindsFor(problems, 60), std::vector<Kind>{Kind::IdOutsideDictionary});
  EXPECT_EQ(kindsFor(problems, 5), std::vector<Kind>{Kind::Overlap});
  EXPECT_EQ(kindsFor(problems, 6), std::vector<Kind>{Kind::OutsideMap});
  EXPECT_EQ(problems.size(), 7u);
  for (const MarkerProblem& p : problems)
  {
    EXPECT_NE(p.message.find("(id " + std::to_string(p.id) + ")"), std::string::npos) << p.message;
  }
  const std::vector<MarkerProblem> good = validateMarkerMap(map, MarkerMapFile{"DICT_4X4_50", {file.markers[0]}});
  EXPECT_TRUE(good.empty());
  const std::vector<MarkerProblem> unknown = validateMarkerMap(map, MarkerMapFile{"DICT_4X4_7", {file.markers[0]}});
  ASSERT_EQ(unknown.size(), 1u);
  EXPECT_EQ(unknown[0].kind, Kind::UnknownDictionary);
  EXPECT_NE(unknown[0].message.find("DICT_4X4_7"), std::string::npos);
}

TEST(MarkerSheet, PrintsTheMarkerAtItsSizeAndItDecodes)
{
  const MarkerMap markers("DICT_4X4_50", {{7, 1.0, 0.1, M_PI / 2, 0.2, {}}});
  const cv::Mat sheet = markerSheet(markers.markers()[0], markers, 300.0);
  const int square_px = printedPixels(0.2, 300.0);
  EXPECT_EQ(square_px, 2362);  // 0.2 m = 7.874 in
  ASSERT_GT(sheet.cols, square_px);
  ASSERT_GT(sheet.rows, square_px);
  std::vector<std::vector<cv::Point2f>> corners;
  std::vector<int> ids;
  cv::Mat small;
  cv::resize(sheet, small, cv::Size(), 0.25, 0.25, cv::INTER_AREA);
  cv::aruco::detectMarkers(small, cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50), corners, ids);
  ASSERT_EQ(ids, std::vector<int>{7});
  EXPECT_NEAR(4.0 * cv::norm(corners[0][1] - corners[0][0]), square_px, 8.0);
  // The black square's top row starts one quiet-zone cell below the sheet's top.
  const int cell_px = square_px / 6;
  EXPECT_EQ(sheet.at<std::uint8_t>(cell_px - 2, sheet.cols / 2), 255);
  EXPECT_EQ(sheet.at<std::uint8_t>(cell_px + 2, sheet.cols / 2), 0);
}
