#pragma once

// waypoint_follower's own settings, declared once (docs/parameters.md; config/waypoints.yaml holds each key). The
// `waypoints` list is read by its own loader (a list of [x, y, theta]). ROS-free, so that param_docs documents them.
#include <string>

#include "uav_mdp_nav/core/common/param_fields.h"

namespace uav_mdp_nav
{
struct WaypointFollowerParams
{
  double settle_time_s = 0.5;
  double waypoint_timeout_s = 90.0;
  std::string world_frame = "map";
  std::string summary_file;

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const { return core::checkFields("waypoint_follower parameter", *this).error(); }
};

template <typename Visitor>
void visitFields(WaypointFollowerParams& p, Visitor& v)
{
  using core::param;
  v.field(param("settle_time_s", "s", "time in ARRIVED before the next waypoint is sent").positive(), p.settle_time_s);
  v.field(param("waypoint_timeout_s", "s",
                "a waypoint not reached within this is recorded as a timeout and the next one sent")
              .positive(),
          p.waypoint_timeout_s);
  v.field(param("world_frame", "", "frame of the targets"), p.world_frame);
  v.field(param("summary_file", "", "also write the final-error table here (set by the launch files); empty: don't"),
          p.summary_file);
}

}  // namespace uav_mdp_nav
