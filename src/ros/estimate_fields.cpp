#include "uav_mdp_nav/ros/estimate_fields.h"

#include <algorithm>
#include <cmath>

namespace uav_mdp_nav
{
namespace
{
bool sameValue(const nlohmann::json& a, const nlohmann::json& b)
{
  if (a.is_number() && b.is_number())
  {
    const double x = a.get<double>();
    const double y = b.get<double>();
    // Loaded from the same YAML the values are identical; the tolerance only absorbs text round trips.
    return x == y || std::abs(x - y) <= 1e-12 * std::max({1.0, std::abs(x), std::abs(y)});
  }
  return a == b;
}
}  // namespace

std::vector<FlownNode> defaultFlownNodes()
{
  return {{"switching_controller", "controller/"}, {"ekf_localization", "ekf/"}, {"aruco_detector", "detector/"}};
}

std::string estimateFieldMismatch(const nlohmann::json& estimate_key, const std::string& prefix,
                                  const std::string& node, const nlohmann::json& node_fields)
{
  if (!node_fields.is_object())
  {
    return node + "'s " + estimateFieldsParam() + " is not a JSON object";
  }
  for (const auto& [key, value] : node_fields.items())
  {
    const auto expected = estimate_key.find(prefix + key);
    if (expected == estimate_key.end() || sameValue(*expected, value))
    {
      continue;
    }
    return node + " flies '" + key + "' = " + value.dump() + " but the transition estimate was made with '" + prefix +
           key + "' = " + expected->dump() +
           " (parameters in the estimate change only on restart: restart the node or the planner with the same "
           "file)";
  }
  return {};
}

FlownNodesCheck checkFlownNodes(const ros::NodeHandle& nh, const nlohmann::json& estimate_key,
                                const std::vector<FlownNode>& nodes)
{
  FlownNodesCheck check;
  for (const FlownNode& node : nodes)
  {
    const std::string name = nh.resolveName(node.name);
    std::string text;
    if (!nh.getParam(name + "/" + estimateFieldsParam(), text))
    {
      check.unpublished.push_back(name);
      continue;
    }
    const nlohmann::json fields = nlohmann::json::parse(text, nullptr, false);
    check.mismatch = estimateFieldMismatch(estimate_key, node.prefix, name, fields);
    if (!check.mismatch.empty())
    {
      break;
    }
  }
  return check;
}

}  // namespace uav_mdp_nav
