#pragma once

// Marker observations sampled from eq. 5-6 around the true pose, without images: the OpenCV-free half of
// ideal_observations.h, shared by it and by the EKF rollouts of the transition estimator (ekf_rollout.h).
#include <cmath>
#include <string>
#include <vector>

#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/core/map/line_of_sight.h"
#include "uav_mdp_nav/core/localization/marker_map.h"
#include "uav_mdp_nav/core/localization/observation_model.h"
#include "uav_mdp_nav/core/common/pose2d.h"
#include "uav_mdp_nav/core/common/random.h"

namespace uav_mdp_nav
{
namespace core
{
/// Which markers the camera sees, and how noisy their observations are. Defaults: the shipped camera and detector
/// (640 px wide at f = 530 px, markers up to 4 m, at most 80 degrees off their normal).
struct IdealObservationParams
{
  ObservationNoiseParams noise;  ///< R of eq. 6
  double max_range_m = 4.0;      ///< farther markers are not observed (the detector drops them)
  /// Half the horizontal field of view, rad: atan2(width / 2, fx) of the 640 px, fx = 530 px camera (0.543 rad).
  double half_fov_rad = std::atan2(0.5 * 640.0, 530.0);
  double max_incidence_rad = 1.396;  ///< markers seen more obliquely are not observed
  /// The line of sight is tested to a point this far in front of the marker, so its own wall does not hide it.
  double occlusion_margin_m = 0.1;

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const;
};

/// The declaration of IdealObservationParams' own fields (common/param_fields.h). The noise is not in it: its owner
/// places it (the EKF rollouts read it from the detector's keys).
template <typename Visitor>
void visitFields(IdealObservationParams& p, Visitor& v)
{
  v.field(param("max_range_m", "m", "markers farther away are not observed").positive().estimate(), p.max_range_m);
  v.field(param("half_fov_rad", "rad", "half the horizontal field of view").inRange(0.0, M_PI, true).estimate(),
          p.half_fov_rad);
  v.field(param("max_incidence_rad", "rad", "markers seen more obliquely are not observed")
              .inRange(0.0, M_PI / 2, true)
              .estimate(),
          p.max_incidence_rad);
  v.field(param("occlusion_margin_m", "m", "the line of sight is tested to this far in front of the marker")
              .nonNegative()
              .estimate(),
          p.occlusion_margin_m);
}

/// Replaces *observations by eq. 5 (corrected bearing) with eq. 6 noise for every marker whose centre is inside
/// the field of view, within max_range_m, seen at most max_incidence_rad off its normal and (when line_of_sight is
/// set) not behind a wall. Draws two normals per observed marker from rng, in marker-map order.
void sampleIdealObservations(const Pose2D& truth, const MarkerMap& markers, const IdealObservationParams& params,
                             RandomSource& rng, const LineOfSightFn& line_of_sight,
                             std::vector<MarkerObservation>* observations);

}  // namespace core
}  // namespace uav_mdp_nav
