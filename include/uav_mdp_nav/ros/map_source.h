#pragma once

// Where a node's map comes from: a map_server YAML file, or a nav_msgs/OccupancyGrid topic (a map_server, a SLAM
// node), waited for with a message every few seconds.
#include <string>

#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>

#include "uav_mdp_nav/core/map/occupancy_map.h"

namespace uav_mdp_nav
{
/// The grid of an OccupancyGrid message. @throws core::MapLoadError naming `source` (the topic) on a grid the core
/// cannot use: no cells, a resolution that is not positive, data not width x height, a rotated origin.
core::OccupancyMap fromMsg(const nav_msgs::OccupancyGrid& msg, const std::string& source);

/// A node's map and what it was read from.
struct MapSource
{
  core::OccupancyMap map;
  std::string description;  ///< "file /path/m.yaml" or "topic /map"
  /// The transition cache's map bytes: the YAML file's, or empty for a topic (the key hashes the cells either way).
  std::string yaml_bytes;
  bool from_topic = false;
};

/// The map of `map_file` when it is set, else the first message on `map_topic` (resolved with nh), waited for
/// with a WARN line at once and every 5 s of wall time ("<who>: waiting for the map on /map ..."). Throws
/// ParamError when both are empty, core::MapLoadError naming the file or topic, std::runtime_error on shutdown
/// while waiting.
MapSource loadMapSource(ros::NodeHandle& nh, const std::string& map_file, const std::string& map_topic,
                        const std::string& who);

}  // namespace uav_mdp_nav
