#include "uav_mdp_nav/core/ideal_observations.h"

#include <cmath>

#include "uav_mdp_nav/core/angles.h"

namespace uav_mdp_nav
{
namespace core
{
std::vector<MarkerObservation> sampleIdealObservations(const Pose2D& truth, const MarkerMap& markers,
                                                       const ArucoDetectorParams& detector,
                                                       const CameraRendererParams& renderer, RandomSource& rng,
                                                       const LineOfSightFn& line_of_sight)
{
  const double half_fov = std::atan2(0.5 * detector.camera.width_px, detector.camera.fx_px);
  std::vector<MarkerObservation> observations;
  for (const MarkerPose& m : markers.markers())
  {
    const Eigen::Vector2d z = observation::predict(truth, {m.x, m.y});
    const double incidence = observation::incidenceAngle(m.x, m.y, m.yaw, truth.x, truth.y);
    if (std::abs(z(1)) > half_fov || z(0) > detector.max_range_m || incidence > renderer.max_incidence_rad)
    {
      continue;
    }
    if (line_of_sight && !line_of_sight(truth.x, truth.y, m.x + renderer.occlusion_margin_m * std::cos(m.yaw),
                                        m.y + renderer.occlusion_margin_m * std::sin(m.yaw)))
    {
      continue;  // behind a wall
    }
    MarkerObservation o;
    o.id = m.id;
    o.incidence_rad = incidence;
    o.covariance = observation::noiseCovariance(detector.noise, z(0), incidence);
    o.range_m = z(0) + rng.standardNormal() * std::sqrt(o.covariance(0, 0));
    o.bearing_rad = wrapAngle(z(1) + rng.standardNormal() * std::sqrt(o.covariance(1, 1)));
    observations.push_back(o);
  }
  return observations;
}

}  // namespace core
}  // namespace uav_mdp_nav
