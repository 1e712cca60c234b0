#pragma once

// Whether the markers of a map let the EKF localize at given places (the roadmap's states): the coverage test the
// shipped marker maps pass (test_shipped_files) and marker_tool prints.
#include <cmath>
#include <cstddef>
#include <vector>

#include "uav_mdp_nav/core/localization/ideal_observation_sampler.h"
#include "uav_mdp_nav/core/localization/marker_map.h"
#include "uav_mdp_nav/core/localization/pinhole_camera.h"
#include "uav_mdp_nav/core/map/line_of_sight.h"

namespace uav_mdp_nav
{
namespace core
{
/// A place the camera must localize from (a roadmap state), named by its id in messages.
struct ViewPoint
{
  int id = 0;
  double x = 0.0;  ///< m
  double y = 0.0;  ///< m
};

/// What counts as a covered place: at least two markers the ideal observations would give (visibility) inside the
/// camera's horizontal field of view together, for some heading. The visibility is all round (the heading is chosen
/// afterwards) and stops at 3.5 m, below the detector's 4 m, so no marker counts at the edge of its range.
struct MarkerCoverageParams
{
  IdealObservationParams visibility = allRoundVisibility();
  /// The whole horizontal field of view of the shipped camera, rad (2 atan2(320, 530) = 1.086 rad).
  double camera_fov_rad = 2.0 * std::atan2(0.5 * PinholeCamera().width_px, PinholeCamera().fx_px);

  static IdealObservationParams allRoundVisibility()
  {
    IdealObservationParams p;
    p.max_range_m = 3.5;
    p.half_fov_rad = M_PI;
    return p;
  }
};

/// The map-frame bearings (exact, rad) of the markers visible from (x, y) under params.visibility, in marker order.
std::vector<double> visibleMarkerBearings(const std::vector<MarkerPose>& markers, const LineOfSightFn& line_of_sight,
                                          double x, double y, const MarkerCoverageParams& params = {});

/// True if some heading puts at least two of these bearings inside a field of view fov_rad wide: two of them differ
/// by at most fov_rad (across the wrap at +-pi too).
bool twoFitInTheFieldOfView(std::vector<double> bearings, double fov_rad);

/// The coverage of a set of places.
struct MarkerCoverage
{
  std::vector<int> markers_seen;  ///< per place, the markers visible all round
  std::vector<int> uncovered;     ///< ids of the places with no two markers in one field of view
  std::size_t covered = 0;        ///< places with two markers in one field of view
  int min_seen = 0;               ///< fewest markers visible from a place (0 with no places)
  double mean_seen = 0.0;         ///< mean markers visible from a place

  /// covered / places (1 with no places).
  double fraction() const
  {
    return markers_seen.empty() ? 1.0 : static_cast<double>(covered) / static_cast<double>(markers_seen.size());
  }
};

MarkerCoverage markerCoverage(const std::vector<MarkerPose>& markers, const std::vector<ViewPoint>& places,
                              const LineOfSightFn& line_of_sight, const MarkerCoverageParams& params = {});

}  // namespace core
}  // namespace uav_mdp_nav
