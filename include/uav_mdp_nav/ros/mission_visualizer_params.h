#pragma once

// mission_visualizer's own settings, declared once (docs/parameters.md; config/mission_visualizer.yaml holds each
// key): frames, the markers' and arrows' geometry and the publishing periods. The trajectories' decimation is core
// TrajectoryDecimatorParams; the marker map is read by its loader (ros/param_loading.h). ROS-free, so that
// param_docs documents them.
#include <string>

#include "uav_mdp_nav/core/common/param_fields.h"

namespace uav_mdp_nav
{
struct MissionVisualizerParams
{
  std::string frame_id = "map";
  double marker_default_height_m = 1.0;
  double marker_thickness_m = 0.05;
  double publish_period_s = 0.2;
  double policy_height_m = 0.05;
  double republish_delay_s = 1.0;  // wall time

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const { return core::checkFields("mission_visualizer parameter", *this).error(); }
};

template <typename Visitor>
void visitFields(MissionVisualizerParams& p, Visitor& v)
{
  using core::param;
  v.field(param("frame_id", "",
                "frame of the ArUco markers (trajectories keep the frame of their first message, arrows the "
                "roadmap's)"),
          p.frame_id);
  v.field(param("marker_default_height_m", "m", "height of markers whose entry has no `z`"), p.marker_default_height_m);
  v.field(param("marker_thickness_m", "m",
                "thickness of each marker's cube along its normal (thicker than a real marker, to show top-down)")
              .positive(),
          p.marker_thickness_m);
  v.field(param("publish_period_s", "s",
                "paths are published at most once per this much message time, and at every restart")
              .nonNegative(),
          p.publish_period_s);
  v.field(param("policy_height_m", "m", "height of the policy arrows above the map"), p.policy_height_m);
  v.field(
      param("republish_delay_s", "s", "after time jumped back, resend the latched markers after this much wall time")
          .positive(),
      p.republish_delay_s);
}

}  // namespace uav_mdp_nav
