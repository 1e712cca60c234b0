#pragma once

// ArUco markers for any occupancy map: on the faces of structure that face free space, then where the places the
// drone localizes from (the roadmap's states) still lack two markers in view. The rule of the shipped marker maps
// (scripts/generate_maps.py), for marker_tool.
#include <cstddef>
#include <string>
#include <vector>

#include "uav_mdp_nav/core/common/random.h"
#include "uav_mdp_nav/core/localization/marker_coverage.h"
#include "uav_mdp_nav/core/localization/marker_map.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"

namespace uav_mdp_nav
{
namespace core
{
/// One straight face of occupied cells with free cells in front of it, on the face surface from (x0, y0) to
/// (x1, y1); yaw points into the free space.
struct WallFace
{
  double x0 = 0.0;
  double y0 = 0.0;
  double x1 = 0.0;
  double y1 = 0.0;
  double yaw = 0.0;

  double length() const;
};

/// Every straight face of occupied cells (walls, shelves, pillars) facing free cells, at least min_length_m long
/// (shorter ones are wall ends at doorways).
std::vector<WallFace> wallFacesFacingFreeSpace(const OccupancyMap& map, double min_length_m);

/// How a marker sits on a wall: free space this far in front of its centre, structure this far behind (the thinnest
/// shipped walls are 10 cm).
constexpr double kMarkerFreeInFrontM = 0.1;
constexpr double kMarkerWallBehindM = 0.04;

/// True if the cell at (x, y) is occupied, unknown or outside the map.
bool isBlockedAt(const OccupancyMap& map, double x, double y);

/// True if a marker at (x, y) facing yaw hangs on a wall face: free kMarkerFreeInFrontM in front, blocked
/// kMarkerWallBehindM behind.
bool isOnWallFace(const OccupancyMap& map, double x, double y, double yaw);

struct MarkerPlacementOptions
{
  double size_m = 0.2;                ///< side of each marker's black square, m
  double spacing_m = 1.5;             ///< markers about this far apart along every face, m
  double min_face_m = 0.4;            ///< faces shorter than this get none (one up to twice it, then two or more), m
  double candidate_spacing_m = 0.25;  ///< where additional markers may go along the faces, m
  /// ArUco dictionary; empty: the smallest DICT_4X4_* that holds the markers (at most DICT_4X4_1000's 1,000).
  std::string dictionary;
  MarkerCoverageParams coverage;  ///< what a covered place is

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const;
};

struct MarkerPlacement
{
  MarkerMap markers;             ///< ids 0, 1, ... in placement order, positions rounded to 1 cm
  std::size_t on_faces = 0;      ///< markers spaced along the faces
  std::size_t filled_in = 0;     ///< markers added where places lacked two in view
  std::vector<int> uncoverable;  ///< places no position on a face can cover (open ground beyond 3.5 m of walls)
  MarkerCoverage coverage;       ///< of the places by markers
};

/// Places markers on every face of wallFacesFacingFreeSpace about spacing_m apart, then adds markers from positions
/// every candidate_spacing_m along the faces, greedily, until every place that any position could cover sees two
/// markers in one field of view (markerCoverage). Each pick completes a pair for the most uncovered places (one
/// that only starts a pair counts a quarter); ties are broken with rng. An added marker keeps size_m + 0.1 m from
/// the others. Throws std::invalid_argument on invalid options and std::runtime_error, naming the places left
/// uncovered, when the dictionary runs out first.
MarkerPlacement placeMarkers(const OccupancyMap& map, const std::vector<ViewPoint>& places,
                             const MarkerPlacementOptions& options, RandomSource& rng);

}  // namespace core
}  // namespace uav_mdp_nav
