#include "uav_mdp_nav/ros/plan_conversions.h"

#include <algorithm>
#include <cmath>

#include <tf2/LinearMath/Quaternion.h>

namespace uav_mdp_nav
{
namespace
{
geometry_msgs::Point point(double x, double y)
{
  geometry_msgs::Point p;
  p.x = x;
  p.y = y;
  return p;
}

std_msgs::ColorRGBA probabilityColour(double p)
{
  std_msgs::ColorRGBA colour;
  const double clamped = std::isfinite(p) ? std::min(1.0, std::max(0.0, p)) : 0.0;
  colour.r = static_cast<float>(1.0 - clamped);
  colour.g = static_cast<float>(clamped);
  colour.b = 0.0f;
  colour.a = 1.0f;
  return colour;
}
}  // namespace

void toResponse(const core::PlanResult& result, uav_mdp_nav::Plan::Response* response)
{
  response->success = true;
  response->message = result.message;
  response->path.assign(result.path.begin(), result.path.end());
  response->hop_probabilities = result.hop_probabilities;
  response->path_success_probability = result.path_success_probability;
  response->path_nominal_time_s = result.path_nominal_time_s;
  response->path_turn_time_s = result.path_turn_time_s;
  response->policy_states.assign(result.policy_states.begin(), result.policy_states.end());
  response->policy_next.assign(result.policy_next.begin(), result.policy_next.end());
  response->value = result.value_at_start;
  response->policy_success_probability = result.policy_success_probability;
  response->policy_time_to_goal_s = result.policy_time_to_goal_s;
}

uav_mdp_nav::Policy toPolicyMsg(const core::PlanResult& result, const std::string& frame_id)
{
  uav_mdp_nav::Policy msg;
  msg.header.frame_id = frame_id;
  msg.algorithm = core::toString(result.algorithm);
  msg.start_state = result.start_id;
  msg.goal_state = result.goal_id;
  msg.states.assign(result.policy_states.begin(), result.policy_states.end());
  msg.next_states.assign(result.policy_next.begin(), result.policy_next.end());
  msg.values = result.policy_values;
  return msg;
}

nav_msgs::Path toPathMsg(const core::PlanResult& result, const core::Roadmap& roadmap, const std::string& frame_id)
{
  nav_msgs::Path path;
  path.header.frame_id = frame_id;
  double yaw = 0.0;
  for (std::size_t k = 0; k < result.path.size(); ++k)
  {
    const core::RoadmapNode& node = roadmap.node(result.path[k]);
    if (k + 1 < result.path.size())
    {
      const core::RoadmapNode& next = roadmap.node(result.path[k + 1]);
      yaw = std::atan2(next.y - node.y, next.x - node.x);
    }
    geometry_msgs::PoseStamped pose;
    pose.header.frame_id = frame_id;
    pose.pose.position = point(node.x, node.y);
    tf2::Quaternion q;
    q.setRPY(0.0, 0.0, yaw);
    pose.pose.orientation.x = q.x();
    pose.pose.orientation.y = q.y();
    pose.pose.orientation.z = q.z();
    pose.pose.orientation.w = q.w();
    path.poses.push_back(pose);
  }
  return path;
}

visualization_msgs::MarkerArray transitionMarkers(const core::Roadmap& roadmap,
                                                  const std::vector<core::HopEstimate>& estimates,
                                                  const std::vector<int>& path, const std::string& frame_id,
                                                  double offset_m)
{
  visualization_msgs::MarkerArray markers;
  visualization_msgs::Marker hops;
  hops.header.frame_id = frame_id;
  hops.ns = "hops";
  hops.id = 0;
  hops.type = visualization_msgs::Marker::LINE_LIST;
  hops.action = visualization_msgs::Marker::ADD;
  hops.pose.orientation.w = 1.0;
  hops.scale.x = 0.03;
  hops.color = probabilityColour(1.0);
  for (const core::HopEstimate& hop : estimates)
  {
    if (!roadmap.hasNode(hop.from) || !roadmap.hasNode(hop.to))
    {
      continue;
    }
    const core::RoadmapNode& a = roadmap.node(hop.from);
    const core::RoadmapNode& b = roadmap.node(hop.to);
    const double length = std::hypot(b.x - a.x, b.y - a.y);
    // To the right of the direction of flight: (dy, -dx) / length.
    const double right_x = length > 0 ? offset_m * (b.y - a.y) / length : 0.0;
    const double right_y = length > 0 ? -offset_m * (b.x - a.x) / length : 0.0;
    hops.points.push_back(point(a.x + right_x, a.y + right_y));
    hops.points.push_back(point(b.x + right_x, b.y + right_y));
    hops.colors.push_back(probabilityColour(hop.probability));
    hops.colors.push_back(probabilityColour(hop.probability));
  }
  markers.markers.push_back(hops);

  visualization_msgs::Marker line;
  line.header.frame_id = frame_id;
  line.ns = "path";
  line.id = 0;
  line.type = visualization_msgs::Marker::LINE_STRIP;
  line.action = path.size() >= 2 ? visualization_msgs::Marker::ADD : visualization_msgs::Marker::DELETE;
  line.pose.orientation.w = 1.0;
  line.scale.x = 0.1;
  line.color.r = 0.1f;
  line.color.g = 0.4f;
  line.color.b = 1.0f;
  line.color.a = 0.8f;
  for (int id : path)
  {
    if (roadmap.hasNode(id))
    {
      line.points.push_back(point(roadmap.node(id).x, roadmap.node(id).y));
    }
  }
  markers.markers.push_back(line);
  return markers;
}

}  // namespace uav_mdp_nav
