#include "uav_mdp_nav/core/localization/ideal_observation_sampler.h"

#include <algorithm>

#include "uav_mdp_nav/core/common/angles.h"
#include "uav_mdp_nav/core/common/field_check.h"

namespace uav_mdp_nav
{
namespace core
{
std::string IdealObservationParams::validate() const
{
  return FieldCheck("ideal observations")
      .include(noise.validate())
      .include(checkFields("ideal observations", *this).error())
      .error();
}

void sampleIdealObservations(const Pose2D& truth, const MarkerMap& markers, const IdealObservationParams& params,
                             RandomSource& rng, const LineOfSightFn& line_of_sight,
                             std::vector<MarkerObservation>* observations)
{
  observations->clear();
  // Cheap pre-tests, a little wider than the exact tests below so they never drop a marker those keep (the result
  // is the same with or without them): most markers of a map are far away or outside the field of view, and
  // atan2 is the costly part of the exact test (the EKF rollouts call this every frame).
  const double prefilter_range_sq = params.max_range_m * params.max_range_m * (1.0 + 1e-9);
  const double prefilter_cos_fov = std::cos(std::min(M_PI, params.half_fov_rad + 1e-6));
  const double heading_cos = std::cos(truth.theta);
  const double heading_sin = std::sin(truth.theta);
  for (const MarkerPose& m : markers.markers())
  {
    const double dx = m.x - truth.x;
    const double dy = m.y - truth.y;
    const double range_sq = dx * dx + dy * dy;
    if (range_sq > prefilter_range_sq ||
        dx * heading_cos + dy * heading_sin < std::sqrt(range_sq) * prefilter_cos_fov)  // cos(bearing) < cos(fov)
    {
      continue;
    }
    const Eigen::Vector2d z = observation::predict(truth, {m.x, m.y});
    const double incidence = observation::incidenceAngle(m.x, m.y, m.yaw, truth.x, truth.y);
    if (std::abs(z(1)) > params.half_fov_rad || z(0) > params.max_range_m || incidence > params.max_incidence_rad)
    {
      continue;
    }
    if (line_of_sight && !line_of_sight(truth.x, truth.y, m.x + params.occlusion_margin_m * std::cos(m.yaw),
                                        m.y + params.occlusion_margin_m * std::sin(m.yaw)))
    {
      continue;  // behind a wall
    }
    MarkerObservation o;
    o.id = m.id;
    o.incidence_rad = incidence;
    o.covariance = observation::noiseCovariance(params.noise, z(0), incidence);
    o.range_m = z(0) + rng.standardNormal() * std::sqrt(o.covariance(0, 0));
    o.bearing_rad = wrapAngle(z(1) + rng.standardNormal() * std::sqrt(o.covariance(1, 1)));
    observations->push_back(o);
  }
}

}  // namespace core
}  // namespace uav_mdp_nav
