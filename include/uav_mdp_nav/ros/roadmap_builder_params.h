#pragma once

// roadmap_builder's own settings, declared once (docs/parameters.md; config/roadmap_builder.yaml holds each key): the
// map, the roadmap's files, its frame and the footprint. The PRM's are PrmParams. ROS-free, so that param_docs
// documents them.
#include <string>

#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/core/map/footprint_collision.h"

namespace uav_mdp_nav
{
struct RoadmapBuilderParams
{
  std::string map_file;           // empty: the map of map_topic
  std::string map_topic;          // read only without map_file; empty: none
  std::string roadmap_file;       // empty: build a PRM
  std::string save_roadmap_file;  // empty: don't
  std::string frame_id = "map";
  double footprint_radius_m = core::kDefaultFootprintRadiusM;

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const
  {
    return core::checkFields("roadmap_builder parameter", *this)
        .require(!map_file.empty() || !map_topic.empty(),
                 "'map_file' (a map_server YAML file) or 'map_topic' (a nav_msgs/OccupancyGrid topic) is required")
        .error();
  }
};

template <typename Visitor>
void visitFields(RoadmapBuilderParams& p, Visitor& v)
{
  using core::param;
  v.field(param("map_file", "",
                "map_server YAML (image, resolution, origin [x, y, 0], negate, thresholds, mode); empty: the first "
                "message on `map_topic` (set by the launch files)"),
          p.map_file);
  v.field(param("map_topic", "",
                "without `map_file`: the nav_msgs/OccupancyGrid topic of the map (a map_server, a SLAM node), waited "
                "for; the map is then not republished on `map`"),
          p.map_topic);
  v.field(param("roadmap_file", "", "roadmap YAML to load; empty: build a PRM"), p.roadmap_file);
  v.field(param("save_roadmap_file", "", "write the roadmap in use (loaded or built) here; empty: don't"),
          p.save_roadmap_file);
  v.field(param("frame_id", "", "frame of the published map and roadmap"), p.frame_id);
  v.field(param("footprint_radius_m", "m", "radius of the drone's disc footprint (a Bebop2 with its hull)").positive(),
          p.footprint_radius_m);
}

}  // namespace uav_mdp_nav
