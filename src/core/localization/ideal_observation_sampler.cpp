#include "uav_mdp_nav/core/localization/ideal_observation_sampler.h"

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
  const MarkerVisibility visibility(truth, params, line_of_sight);
  Eigen::Vector2d z;
  double incidence = 0.0;
  for (const MarkerPose& m : markers.markers())
  {
    if (!visibility.observes(m, &z, &incidence))
    {
      continue;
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
