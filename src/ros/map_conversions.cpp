#include "uav_mdp_nav/ros/map_conversions.h"

namespace uav_mdp_nav
{
using namespace core;  // this file glues the core to ROS

nav_msgs::OccupancyGrid toMsg(const OccupancyMap& map, const std::string& frame_id)
{
  nav_msgs::OccupancyGrid msg;
  msg.header.frame_id = frame_id;
  msg.info.resolution = static_cast<float>(map.resolution());
  msg.info.width = static_cast<uint32_t>(map.width());
  msg.info.height = static_cast<uint32_t>(map.height());
  msg.info.origin.position.x = map.originX();
  msg.info.origin.position.y = map.originY();
  msg.info.origin.orientation.w = 1.0;
  msg.data.assign(map.data().begin(), map.data().end());  // same layout: row-major, row 0 at the bottom
  return msg;
}

uav_mdp_nav::Roadmap toMsg(const core::Roadmap& roadmap, double footprint_radius_m)
{
  uav_mdp_nav::Roadmap msg;
  msg.header.frame_id = roadmap.frameId();
  msg.footprint_radius_m = footprint_radius_m;
  for (const core::RoadmapNode& node : roadmap.nodes())
  {
    uav_mdp_nav::RoadmapNode n;
    n.id = node.id;
    n.x = node.x;
    n.y = node.y;
    msg.nodes.push_back(n);
  }
  for (const core::RoadmapEdge& edge : roadmap.edges())
  {
    uav_mdp_nav::RoadmapEdge e;
    e.from_id = edge.from;
    e.to_id = edge.to;
    e.length_m = edge.length_m;
    msg.edges.push_back(e);
  }
  return msg;
}

core::Roadmap fromMsg(const uav_mdp_nav::Roadmap& msg)
{
  core::Roadmap roadmap(msg.header.frame_id);
  for (const auto& n : msg.nodes)
  {
    roadmap.addNode(n.id, n.x, n.y);
  }
  for (const auto& e : msg.edges)
  {
    roadmap.addEdge(e.from_id, e.to_id, e.length_m);
  }
  return roadmap;
}

visualization_msgs::MarkerArray roadmapMarkers(const core::Roadmap& roadmap, double node_scale_m)
{
  visualization_msgs::MarkerArray array;
  visualization_msgs::Marker states;
  states.header.frame_id = roadmap.frameId();
  states.ns = "states";
  states.type = visualization_msgs::Marker::SPHERE_LIST;
  states.pose.orientation.w = 1.0;
  states.scale.x = states.scale.y = states.scale.z = node_scale_m;
  states.color.r = 0.1f;
  states.color.g = 0.4f;
  states.color.b = 0.9f;
  states.color.a = 1.0f;

  visualization_msgs::Marker edges = states;
  edges.ns = "edges";
  edges.type = visualization_msgs::Marker::LINE_LIST;
  edges.scale.x = 0.02;
  edges.color.r = edges.color.g = edges.color.b = 0.5f;
  edges.color.a = 0.8f;

  for (const core::RoadmapNode& node : roadmap.nodes())
  {
    geometry_msgs::Point p;
    p.x = node.x;
    p.y = node.y;
    states.points.push_back(p);

    visualization_msgs::Marker id = states;
    id.ns = "ids";
    id.id = node.id;
    id.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
    id.points.clear();
    id.pose.position.x = node.x + 0.12;
    id.pose.position.y = node.y + 0.12;
    id.pose.position.z = 0.1;
    id.scale.z = 0.18;
    id.color.r = id.color.g = id.color.b = 0.0f;
    id.text = std::to_string(node.id);
    array.markers.push_back(id);
  }
  for (const core::RoadmapEdge& edge : roadmap.edges())
  {
    for (int end : {edge.from, edge.to})
    {
      geometry_msgs::Point p;
      p.x = roadmap.node(end).x;
      p.y = roadmap.node(end).y;
      edges.points.push_back(p);
    }
  }
  array.markers.push_back(states);
  array.markers.push_back(edges);
  return array;
}

}  // namespace uav_mdp_nav
