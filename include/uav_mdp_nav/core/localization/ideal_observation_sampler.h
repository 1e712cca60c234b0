#pragma once

// Marker observations sampled from eq. 5-6 around the true pose, without images: the OpenCV-free half of
// ideal_observations.h, shared by it and by the EKF rollouts of the transition estimator (ekf_rollout.h).
#include <algorithm>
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

/// The camera at one pose and which markers it observes: centre inside the field of view, within max_range_m, seen
/// at most max_incidence_rad off its normal and (when line_of_sight is set) not behind a wall, tested to
/// occlusion_margin_m in front of the marker. The one visibility rule of the ideal observations, the EKF rollouts
/// and the marker coverage (marker_coverage.h).
class MarkerVisibility
{
public:
  MarkerVisibility(const Pose2D& camera, const IdealObservationParams& params, const LineOfSightFn& line_of_sight)
    : camera_(camera),
      params_(params),
      line_of_sight_(line_of_sight),
      prefilter_range_sq_(params.max_range_m * params.max_range_m * (1.0 + 1e-9)),
      prefilter_cos_fov_(std::cos(std::min(M_PI, params.half_fov_rad + 1e-6))),
      heading_cos_(std::cos(camera.theta)),
      heading_sin_(std::sin(camera.theta))
  {
  }

  /// True if the camera observes m; then *range_bearing holds eq. 5 (corrected bearing) and *incidence_rad the
  /// angle off the marker's normal.
  bool observes(const MarkerPose& m, Eigen::Vector2d* range_bearing, double* incidence_rad) const;

private:
  Pose2D camera_;
  const IdealObservationParams& params_;
  const LineOfSightFn& line_of_sight_;
  double prefilter_range_sq_;
  double prefilter_cos_fov_;
  double heading_cos_;
  double heading_sin_;
};

inline bool MarkerVisibility::observes(const MarkerPose& m, Eigen::Vector2d* range_bearing, double* incidence_rad) const
{
  // Cheap pre-tests, a little wider than the exact tests below so they never drop a marker those keep (the result
  // is the same with or without them): most markers of a map are far away or outside the field of view, and
  // atan2 is the costly part of the exact test (the EKF rollouts call this every frame).
  const double dx = m.x - camera_.x;
  const double dy = m.y - camera_.y;
  const double range_sq = dx * dx + dy * dy;
  if (range_sq > prefilter_range_sq_ ||
      dx * heading_cos_ + dy * heading_sin_ < std::sqrt(range_sq) * prefilter_cos_fov_)  // cos(bearing) < cos(fov)
  {
    return false;
  }
  *range_bearing = observation::predict(camera_, {m.x, m.y});
  *incidence_rad = observation::incidenceAngle(m.x, m.y, m.yaw, camera_.x, camera_.y);
  if (std::abs((*range_bearing)(1)) > params_.half_fov_rad || (*range_bearing)(0) > params_.max_range_m ||
      *incidence_rad > params_.max_incidence_rad)
  {
    return false;
  }
  return !line_of_sight_ || line_of_sight_(camera_.x, camera_.y, m.x + params_.occlusion_margin_m * std::cos(m.yaw),
                                           m.y + params_.occlusion_margin_m * std::sin(m.yaw));  // else behind a wall
}

/// Replaces *observations by eq. 5 (corrected bearing) with eq. 6 noise for every marker whose centre is inside
/// the field of view, within max_range_m, seen at most max_incidence_rad off its normal and (when line_of_sight is
/// set) not behind a wall. Draws two normals per observed marker from rng, in marker-map order.
void sampleIdealObservations(const Pose2D& truth, const MarkerMap& markers, const IdealObservationParams& params,
                             RandomSource& rng, const LineOfSightFn& line_of_sight,
                             std::vector<MarkerObservation>* observations);

}  // namespace core
}  // namespace uav_mdp_nav
