#include "uav_mdp_nav/core/localization/marker_coverage.h"

#include <algorithm>

namespace uav_mdp_nav
{
namespace core
{
std::vector<double> visibleMarkerBearings(const std::vector<MarkerPose>& markers, const LineOfSightFn& line_of_sight,
                                          double x, double y, const MarkerCoverageParams& params)
{
  const MarkerVisibility visibility(Pose2D{x, y, 0.0}, params.visibility, line_of_sight);
  std::vector<double> bearings;
  Eigen::Vector2d range_bearing;
  double incidence = 0.0;
  for (const MarkerPose& m : markers)
  {
    if (visibility.observes(m, &range_bearing, &incidence))
    {
      bearings.push_back(std::atan2(m.y - y, m.x - x));
    }
  }
  return bearings;
}

bool twoFitInTheFieldOfView(std::vector<double> bearings, double fov_rad)
{
  std::sort(bearings.begin(), bearings.end());
  const std::size_t n = bearings.size();
  for (std::size_t i = 0; i < n && n >= 2; ++i)
  {
    const double next = i + 1 < n ? bearings[i + 1] : bearings[0] + 2.0 * M_PI;  // the wrap at +-pi
    if (next - bearings[i] <= fov_rad)
    {
      return true;
    }
  }
  return false;
}

MarkerCoverage markerCoverage(const std::vector<MarkerPose>& markers, const std::vector<ViewPoint>& places,
                              const LineOfSightFn& line_of_sight, const MarkerCoverageParams& params)
{
  MarkerCoverage coverage;
  double total_seen = 0.0;
  for (const ViewPoint& place : places)
  {
    const std::vector<double> bearings = visibleMarkerBearings(markers, line_of_sight, place.x, place.y, params);
    const int seen = static_cast<int>(bearings.size());
    coverage.min_seen = coverage.markers_seen.empty() ? seen : std::min(coverage.min_seen, seen);
    coverage.markers_seen.push_back(seen);
    total_seen += seen;
    if (twoFitInTheFieldOfView(bearings, params.camera_fov_rad))
    {
      ++coverage.covered;
    }
    else
    {
      coverage.uncovered.push_back(place.id);
    }
  }
  coverage.mean_seen = places.empty() ? 0.0 : total_seen / static_cast<double>(places.size());
  return coverage;
}

}  // namespace core
}  // namespace uav_mdp_nav
