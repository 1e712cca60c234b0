#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/core/map/line_of_sight.h"
#include "uav_mdp_nav/core/localization/marker_map.h"
#include "uav_mdp_nav/core/localization/pinhole_camera.h"
#include "uav_mdp_nav/core/common/pose2d.h"

namespace uav_mdp_nav
{
namespace core
{
/// Settings of the synthetic front-camera image.
struct CameraRendererParams
{
  PinholeCamera camera;
  int wall_grey = 140;               ///< background above the horizon
  int floor_grey = 100;              ///< background below the horizon
  double max_incidence_rad = 1.396;  ///< about 80 degrees: markers seen more obliquely are not drawn
  double blur_sigma_px = 0.0;        ///< Gaussian blur of the frame; 0 = none
  double pixel_noise_std = 0.0;      ///< additive Gaussian grey-level noise; 0 = none
  /// The line of sight is tested to a point this far in front of the marker, so the wall it hangs on does not hide
  /// it.
  double occlusion_margin_m = 0.1;
  std::uint64_t seed = 1;  ///< seeds the pixel noise

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const;
};

/// The declaration of CameraRendererParams' fields (common/param_fields.h): the simulator's camera keys. The seed
/// is derived from the simulator's.
template <typename Visitor>
void visitFields(CameraRendererParams& p, Visitor& v)
{
  v.group("", p.camera);
  v.field(param("wall_grey", "", "background grey above the horizon").inRange(0, 255), p.wall_grey);
  v.field(param("floor_grey", "", "background grey below the horizon").inRange(0, 255), p.floor_grey);
  v.field(param("max_incidence_rad", "rad", "markers seen more obliquely are not drawn (< pi/2)")
              .inRange(0.0, M_PI / 2, true),
          p.max_incidence_rad);
  v.field(param("blur_sigma_px", "px", "Gaussian blur of the frame (0: none)").nonNegative(), p.blur_sigma_px);
  v.field(param("pixel_noise_std", "", "additive Gaussian grey-level noise (0: none)").nonNegative(),
          p.pixel_noise_std);
  v.field(
      param("occlusion_margin_m", "m", "the line of sight is tested to this far in front of the marker").nonNegative(),
      p.occlusion_margin_m);
}

/// Renders what the front camera sees: a grey room with each visible marker drawn from its ArUco bitmap (white
/// quiet zone included) by a perspective warp of only its bounding rectangle.
class CameraRenderer
{
public:
  /// Throws std::invalid_argument when params are invalid. line_of_sight may be empty (nothing hides markers).
  CameraRenderer(const CameraRendererParams& params, const MarkerMap& markers, LineOfSightFn line_of_sight = {});

  /// Renders the 8-bit grey frame seen from the drone pose; visible_ids (optional) gets the ids drawn, whole
  /// markers only; drawn_ids (optional) every id drawn at all, also those cut by the image border (a detector may
  /// still find one whose black square is whole), in painter's order.
  cv::Mat render(const Pose2D& pose, std::vector<int>* visible_ids = nullptr, std::vector<int>* drawn_ids = nullptr);

  const CameraRendererParams& params() const { return params_; }

private:
  CameraRendererParams params_;
  const MarkerMap& markers_;
  LineOfSightFn line_of_sight_;
  std::vector<std::vector<cv::Mat>> bitmaps_;  // per marker (map order): mipmap levels, with the quiet zone
  int bordered_cells_ = 8;                     // cells across a bitmap, quiet zone included
  double quiet_zone_scale_ = 1.0;              // bordered side / marker side
  cv::RNG rng_;
};

}  // namespace core
}  // namespace uav_mdp_nav
