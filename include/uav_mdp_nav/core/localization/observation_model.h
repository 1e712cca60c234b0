#pragma once

#include <string>

#include <Eigen/Core>

#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/core/common/pose2d.h"

namespace uav_mdp_nav
{
namespace core
{
/// Parameters of the observation noise of eq. 6, with a range-squared term for the range (the detector's corner error
/// on a shrinking square, docs/localization_notes.md): std_range = eta_d2 * range^2 + eta_d * range + eta_phi *
/// |incidence| + sigma, std_bearing = eta_d * range + eta_phi * |incidence| + sigma; R is then multiplied by
/// correlated_frames. The defaults are the fit to the rendered camera + detector (localization_eval
/// --detector-error, docs/localization_notes.md).
struct ObservationNoiseParams
{
  double eta_range_per_m2 = 0.0052;     ///< range std per square metre of range, 1/m
  double eta_range_per_m = 0.0;         ///< eta_rd: range std per metre of range (unitless)
  double eta_range_per_rad = 0.019;     ///< eta_r-phi: range std per radian of incidence, m/rad
  double sigma_range_m = 0.002;         ///< sigma_b^r: base range std, m
  double eta_bearing_per_m = 0.0;       ///< eta_theta-d: bearing std per metre of range, rad/m
  double eta_bearing_per_rad = 0.0003;  ///< eta_theta-phi: bearing std per radian of incidence (unitless)
  double sigma_bearing_rad = 0.0005;    ///< sigma_b^theta: base bearing std, rad
  /// The detector's error stays while the same marker stays in view (lag-1 correlation near 1 at 10-15 Hz): a
  /// filter fusing consecutive frames as independent would count one error that many times. R is multiplied by
  /// this many frames, so that their information adds up to one frame's; the ideal-observation sampler draws white
  /// noise from the same R, whose average over those frames has the detector's spread.
  double correlated_frames = 3.0;

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const;
};

/// The declaration of ObservationNoiseParams' fields (common/param_fields.h): the keys of config/aruco_detector.yaml.
/// The base stds must be > 0: a zero one would make R singular for a marker seen head-on at zero range.
template <typename Visitor>
void visitFields(ObservationNoiseParams& p, Visitor& v)
{
  v.field(param("eta_range_per_m2", "1/m", "range std per square metre of range").nonNegative().estimate(),
          p.eta_range_per_m2);
  v.field(param("eta_range_per_m", "", "eq. 6: range std per metre of range").nonNegative().estimate(),
          p.eta_range_per_m);
  v.field(param("eta_range_per_rad", "m/rad", "eq. 6: range std per radian of incidence").nonNegative().estimate(),
          p.eta_range_per_rad);
  v.field(param("sigma_range_m", "m", "eq. 6: base range std").positive().estimate(), p.sigma_range_m);
  v.field(param("eta_bearing_per_m", "rad/m", "eq. 6: bearing std per metre of range").nonNegative().estimate(),
          p.eta_bearing_per_m);
  v.field(param("eta_bearing_per_rad", "", "eq. 6: bearing std per radian of incidence").nonNegative().estimate(),
          p.eta_bearing_per_rad);
  v.field(param("sigma_bearing_rad", "rad", "eq. 6: base bearing std").positive().estimate(), p.sigma_bearing_rad);
  v.field(param("correlated_frames", "", "R is multiplied by this: frames over which the detector's error stays")
              .atLeast(1.0)
              .estimate(),
          p.correlated_frames);
}

/// One marker seen from the drone: the measurement z of eq. 5 and its covariance R of eq. 6.
struct MarkerObservation
{
  int id = 0;
  double range_m = 0.0;        ///< horizontal distance camera -> marker centre
  double bearing_rad = 0.0;    ///< marker centre from the optical axis, counter-clockwise positive
  double incidence_rad = 0.0;  ///< angle between the marker's normal and the line of sight
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Identity();  ///< R of eq. 6 for (range, bearing)
};

/// The range/bearing observation model, eq. 5 with the corrected bearing (errata E5): the marker seen from the
/// drone is atan2(L_y - y, L_x - x) - theta, not the paper's atan2(d2, d1) - theta with d = p - L.
namespace observation
{
/// h(x) = [||L - p||, wrap(atan2(L_y - y, L_x - x) - theta)] (eq. 5, corrected).
Eigen::Vector2d predict(const Pose2D& pose, const Eigen::Vector2d& landmark);

/// H = dh/dx (2x3) at pose; the paper's H of eq. 12 with gamma = atan2 of p - L (it is unchanged by the fix).
Eigen::Matrix<double, 2, 3> jacobian(const Pose2D& pose, const Eigen::Vector2d& landmark);

/// The camera's pose for the drone at `pose` with the camera mounted at `camera_in_base` (its planar pose in
/// base_link: x forward, y left, yaw about z; docs/frames.md). Zero: the camera at base_link looking along the
/// heading, eq. 5 as the paper writes it.
inline Pose2D cameraPose(const Pose2D& pose, const Pose2D& camera_in_base)
{
  return compose(pose, camera_in_base);
}

/// True when the camera sits at base_link (every component exactly zero).
inline bool cameraAtBase(const Pose2D& camera_in_base)
{
  return camera_in_base.x == 0.0 && camera_in_base.y == 0.0 && camera_in_base.theta == 0.0;
}

/// d cameraPose / d pose (3x3): the chain rule's factor that turns the H of eq. 12 at the camera into the H at the
/// drone's pose.
Eigen::Matrix3d cameraPoseJacobian(const Pose2D& pose, const Pose2D& camera_in_base);

/// R of eq. 6 for a marker at range_m seen at incidence_rad.
Eigen::Matrix2d noiseCovariance(const ObservationNoiseParams& params, double range_m, double incidence_rad);

/// Angle between a marker's outward normal (marker_yaw) and the direction from the marker to the viewer, rad.
double incidenceAngle(double marker_x, double marker_y, double marker_yaw, double viewer_x, double viewer_y);
}  // namespace observation

}  // namespace core
}  // namespace uav_mdp_nav
