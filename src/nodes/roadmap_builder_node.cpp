// roadmap_builder: loads a map_server map (or takes the first map on map_topic), loads or builds (OMPL PRM) the
// roadmap, checks it with the drone's footprint (FCL), and publishes both, serving the map as map_server does.
// Thin node around core OccupancyMap, FclCollisionChecker, buildPrmRoadmap.
//
// Subscribes: without map_file, map_topic until its first message (nav_msgs/OccupancyGrid)
// Publishes (latched): map (nav_msgs/OccupancyGrid; only with map_file), map_metadata (nav_msgs/MapMetaData),
//                      roadmap (uav_mdp_nav/Roadmap), roadmap/markers (visualization_msgs/MarkerArray);
//                      /diagnostics (the roadmap published)
// Service: static_map (nav_msgs/GetMap), as map_server: amcl or a costmap can share the map
// Parameters: see config/roadmap_builder.yaml. A missing or malformed map or roadmap, a map with no free space
// for the footprint, or a roadmap whose states or edges collide, stops the node at start with an error naming the
// file, field or state ids. A free-space region that does not hold exactly one roadmap component is warned about
// with its bounding box.
#include <chrono>
#include <memory>
#include <string>

#include <nav_msgs/GetMap.h>
#include <nav_msgs/MapMetaData.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include "uav_mdp_nav/core/map/footprint_collision.h"
#include "uav_mdp_nav/core/map/free_space_regions.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"
#include "uav_mdp_nav/core/roadmap/prm_builder.h"
#include "uav_mdp_nav/core/roadmap/region_coverage.h"
#include "uav_mdp_nav/core/roadmap/roadmap.h"
#include "uav_mdp_nav/ros/map_conversions.h"
#include "uav_mdp_nav/ros/map_source.h"
#include "uav_mdp_nav/ros/node_diagnostics.h"
#include "uav_mdp_nav/ros/node_main.h"
#include "uav_mdp_nav/ros/param_fields_ros.h"
#include "uav_mdp_nav/ros/param_loading.h"
#include "uav_mdp_nav/ros/roadmap_builder_params.h"

namespace uav_mdp_nav
{
using namespace core;  // this file glues the core to ROS

class RoadmapBuilderNode
{
public:
  RoadmapBuilderNode(ros::NodeHandle nh, ros::NodeHandle pnh)
  {
    const RoadmapBuilderParams settings = loadValidFields<RoadmapBuilderParams>(pnh);
    const std::string& roadmap_file = settings.roadmap_file;
    const std::string& save_roadmap_file = settings.save_roadmap_file;
    const std::string& frame_id = settings.frame_id;
    const double footprint_radius_m = settings.footprint_radius_m;
    const PrmParams prm = loadPrmParams(pnh, frame_id);  // read even with a roadmap file: its keys are ours

    const MapSource source = loadMapSource(nh, settings.map_file, settings.map_topic, "roadmap_builder");
    const OccupancyMap& map = source.map;
    const std::string& map_name = source.description;
    const auto start = std::chrono::steady_clock::now();
    const DistanceFieldChecker field(map, footprint_radius_m);
    const FclCollisionChecker fcl_checker(map, footprint_radius_m);
    core::Roadmap roadmap = roadmap_file.empty() ? buildRoadmap(prm, map_name, map, field, fcl_checker)
                                                 : loadRoadmap(roadmap_file, fcl_checker);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!save_roadmap_file.empty())
    {
      roadmap.save(save_roadmap_file);
      ROS_INFO("roadmap_builder: saved the roadmap to %s", save_roadmap_file.c_str());
    }
    const std::size_t components = roadmap.componentCount();
    const RegionCoverage coverage = regionCoverage(roadmap, FreeSpaceRegions(field), prm.min_region_area_m2);
    ROS_INFO(
        "roadmap_builder: map %s (%d x %d cells at %.3f m), roadmap with %zu states, %zu edges, %zu component%s "
        "over %zu free-space component%s, footprint radius %.2f m, in %.2f s",
        map_name.c_str(), map.width(), map.height(), map.resolution(), roadmap.nodeCount(), roadmap.edgeCount(),
        components, components == 1 ? "" : "s", coverage.regions.size(), coverage.regions.size() == 1 ? "" : "s",
        footprint_radius_m, seconds);
    for (const std::size_t r : coverage.disconnected)
    {
      ROS_WARN(
          "roadmap_builder: the free-space region %s holds %zu roadmap components (expected 1): some goals "
          "there are unreachable from some starts",
          coverage.regions[r].boundingBoxText().c_str(), coverage.components_per_region[r]);
    }

    metadata_pub_ = nh.advertise<nav_msgs::MapMetaData>("map_metadata", 1, true);
    roadmap_pub_ = nh.advertise<uav_mdp_nav::Roadmap>("roadmap", 1, true);
    markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("roadmap/markers", 1, true);
    const ros::Time stamp = ros::Time::now();
    grid_ = toMsg(map, frame_id);
    grid_.header.stamp = stamp;
    grid_.info.map_load_time = stamp;
    if (!source.from_topic)  // a topic map already has its publisher
    {
      map_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
      map_pub_.publish(grid_);
    }
    metadata_pub_.publish(grid_.info);
    static_map_server_ = nh.advertiseService("static_map", &RoadmapBuilderNode::onStaticMap, this);
    uav_mdp_nav::Roadmap roadmap_msg = toMsg(roadmap, footprint_radius_m);
    roadmap_msg.header.stamp = stamp;
    roadmap_pub_.publish(roadmap_msg);
    markers_pub_.publish(roadmapMarkers(roadmap));
    diagnostics_ = std::make_unique<NodeDiagnostics>(nh, pnh);
    const std::string summary = "published: " + std::to_string(roadmap.nodeCount()) + " states, " +
                                std::to_string(roadmap.edgeCount()) + " edges, " + std::to_string(components) +
                                " component" + (components == 1 ? "" : "s");
    const auto level = components == 1 ? DiagnosticStatus::OK : DiagnosticStatus::WARN;
    diagnostics_->add("roadmap", [summary, level](DiagnosticStatus& status) { status.summary(level, summary); });
  }

private:
  bool onStaticMap(nav_msgs::GetMap::Request&, nav_msgs::GetMap::Response& response)
  {
    response.map = grid_;
    return true;
  }

  static core::Roadmap loadRoadmap(const std::string& roadmap_file, const FclCollisionChecker& fcl_checker)
  {
    core::Roadmap roadmap = core::Roadmap::load(roadmap_file);
    const std::vector<RoadmapProblem> problems = validateAgainstMap(roadmap, fcl_checker);
    if (!problems.empty())
    {
      std::string text = roadmap_file + ": " + std::to_string(problems.size()) + " states or edges collide:";
      for (std::size_t i = 0; i < problems.size() && i < 10; ++i)
      {
        text += "\n  " + problems[i].message;
      }
      throw RoadmapError(text);
    }
    return roadmap;
  }

  static PrmParams loadPrmParams(const ros::NodeHandle& pnh, const std::string& frame_id)
  {
    PrmParams params;
    params.frame_id = frame_id;
    loadFields(pnh, params);
    try
    {
      params.validate();
    }
    catch (const std::invalid_argument& e)
    {
      throw ParamError(pnh.getNamespace() + ": " + e.what());
    }
    return params;
  }

  static core::Roadmap buildRoadmap(const PrmParams& params, const std::string& map_name, const OccupancyMap& map,
                                    const DistanceFieldChecker& field, const FclCollisionChecker& fcl_checker)
  {
    seedOmplOnce(params.seed);
    ROS_INFO("roadmap_builder: building a %s roadmap of %zu states (seed %u)", toString(params.planner),
             params.node_count, params.seed);
    PrmResult result;
    try
    {
      result = buildPrmRoadmap(map, field, &fcl_checker, params);
    }
    catch (const RoadmapError& e)
    {
      throw RoadmapError(map_name + ": " + e.what());
    }
    if (result.connecting_nodes > 0)
    {
      ROS_INFO("roadmap_builder: %zu more states (narrow-passage sampling) to connect the free-space regions",
               result.connecting_nodes);
    }
    if (result.edges_rejected_by_fcl > 0)
    {
      ROS_INFO("roadmap_builder: FCL rejected %zu edges the distance field accepted", result.edges_rejected_by_fcl);
    }
    return result.roadmap;
  }

  ros::Publisher map_pub_, metadata_pub_, roadmap_pub_, markers_pub_;
  ros::ServiceServer static_map_server_;
  nav_msgs::OccupancyGrid grid_;                  // the map as published and served
  std::unique_ptr<NodeDiagnostics> diagnostics_;  // once the roadmap is out: a node that fails to build it exits
};
}  // namespace uav_mdp_nav

int main(int argc, char** argv)
{
  return uav_mdp_nav::runNode<uav_mdp_nav::RoadmapBuilderNode>(argc, argv, "roadmap_builder");
}
