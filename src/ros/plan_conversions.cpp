#include "uav_mdp_nav/ros/plan_conversions.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include <tf2/LinearMath/Quaternion.h>

#include "uav_mdp_nav/core/roadmap/goal_approach.h"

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
  response->status = uav_mdp_nav::Plan::Response::OK;
  response->success = true;
  response->message = result.message;
  response->path.assign(result.path.begin(), result.path.end());
  response->hop_probabilities = result.hop_probabilities;
  response->path_success_probability = result.path_success_probability;
  response->path_nominal_time_s = result.path_nominal_time_s;
  response->path_turn_time_s = result.path_turn_time_s;
  response->predicted_success_probability = result.predicted_success_probability;
  response->predicted_time_s = result.predicted_time_s;
  response->policy_states.assign(result.policy_states.begin(), result.policy_states.end());
  response->policy_next.assign(result.policy_next.begin(), result.policy_next.end());
  response->value = result.value_at_start;
  response->policy_success_probability = result.policy_success_probability;
  response->policy_time_to_goal_s = result.policy_time_to_goal_s;
  response->policy_hop_time_s = result.policy_hop_time_s;
  response->policy_turn_time_s = result.policy_turn_time_s;
  response->approach_success_probability = std::numeric_limits<double>::quiet_NaN();  // priced only when asked
  response->approach_nominal_time_s = std::numeric_limits<double>::quiet_NaN();
  response->policy_hop_probability = result.policy_hop_probability;
}

bool hopOverridesFromMsg(const uav_mdp_nav::Plan::Request& request, std::vector<core::HopOverride>* overrides,
                         std::string* error)
{
  const std::size_t n = request.override_from.size();
  if (request.override_to.size() != n || request.override_p.size() != n)
  {
    *error = "plan request: 'override_from', 'override_to' and 'override_p' have " + std::to_string(n) + ", " +
             std::to_string(request.override_to.size()) + " and " + std::to_string(request.override_p.size()) +
             " entries";
    return false;
  }
  overrides->clear();
  for (std::size_t i = 0; i < n; ++i)
  {
    if (!(request.override_p[i] >= 0.0 && request.override_p[i] <= 1.0))
    {
      *error = "plan request: 'override_p[" + std::to_string(i) + "]' must be in [0, 1], got " +
               std::to_string(request.override_p[i]);
      return false;
    }
    overrides->push_back({request.override_from[i], request.override_to[i], request.override_p[i]});
  }
  return true;
}

void setFailure(core::PlannerStatus status, const std::string& message, uav_mdp_nav::Plan::Response* response)
{
  response->status = static_cast<std::uint8_t>(status);
  response->success = false;
  response->message = message;
}

core::PlanReply fromMsg(const uav_mdp_nav::Plan::Response& response)
{
  core::PlanReply reply;
  if (!core::plannerStatusFromNumber(response.status, &reply.status))
  {
    throw std::invalid_argument("plan response: 'status' " + std::to_string(response.status) +
                                " is none of srv/Plan.srv's constants");
  }
  reply.message = response.message;
  if (reply.status != core::PlannerStatus::Ok)
  {
    return reply;
  }
  const std::size_t n = response.policy_states.size();
  for (const auto& [field, size] : {std::pair<const char*, std::size_t>{"policy_next", response.policy_next.size()},
                                    {"policy_hop_time_s", response.policy_hop_time_s.size()},
                                    {"policy_turn_time_s", response.policy_turn_time_s.size()},
                                    {"policy_success_probability", response.policy_success_probability.size()},
                                    {"policy_time_to_goal_s", response.policy_time_to_goal_s.size()}})
  {
    if (size != n)
    {
      throw std::invalid_argument(std::string("plan response: '") + field + "' has " + std::to_string(size) +
                                  " entries, 'policy_states' " + std::to_string(n));
    }
  }
  reply.path.assign(response.path.begin(), response.path.end());
  reply.path_success_probability = response.path_success_probability;
  reply.path_nominal_time_s = response.path_nominal_time_s;
  reply.path_turn_time_s = response.path_turn_time_s;
  reply.predicted_success_probability = response.predicted_success_probability;
  reply.predicted_time_s = response.predicted_time_s;
  for (std::size_t i = 0; i < n; ++i)
  {
    const int from = response.policy_states[i];
    const int to = response.policy_next[i];
    reply.plan.next_state[from] = to;
    reply.success_probability[from] = response.policy_success_probability[i];
    reply.time_to_goal_s[from] = response.policy_time_to_goal_s[i];
    if (to >= 0 && std::isfinite(response.policy_hop_time_s[i]))
    {
      reply.plan.hop_nominal_time_s[core::hopKey(from, to)] = response.policy_hop_time_s[i];
      reply.plan.hop_turn_time_s[core::hopKey(from, to)] = response.policy_turn_time_s[i];
    }
    if (to >= 0 && i < response.policy_hop_probability.size() && std::isfinite(response.policy_hop_probability[i]))
    {
      reply.plan.hop_success_probability[core::hopKey(from, to)] = response.policy_hop_probability[i];
    }
  }
  reply.approach_success_probability = response.approach_success_probability;
  if (!reply.path.empty() && std::isfinite(response.approach_nominal_time_s))
  {
    // The approach's timeout, as a hop's: from the goal state (the path's end) to the requested pose.
    reply.plan.hop_nominal_time_s[core::hopKey(reply.path.back(), core::kApproachTarget)] =
        response.approach_nominal_time_s;
  }
  return reply;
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
