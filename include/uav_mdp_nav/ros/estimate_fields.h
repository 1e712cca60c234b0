#pragma once

// The transition estimate is made for the flown nodes' settings (the controller's gains, the EKF's noise, the
// detector's eq. 6 noise: the fields declared .estimate(), core/common/param_fields.h). Those settings change only
// on restart; each flown node sets its own on the parameter server (~estimate_fields, JSON of its declared estimate
// fields), and mdp_planner compares them with the estimate's key before every plan: it refuses (ESTIMATE_MISMATCH,
// naming the node and the field) to serve a plan for nodes that fly otherwise than its rollouts.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <ros/node_handle.h>

#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/ros/param_loading.h"

namespace uav_mdp_nav
{
/// The private parameter a flown node publishes its estimate fields on.
inline const char* estimateFieldsParam()
{
  return "estimate_fields";
}

/// Sets ~estimate_fields of a flown node: params' fields declared .estimate(), as JSON text.
template <typename Params>
void publishEstimateFields(const ros::NodeHandle& pnh, const Params& params)
{
  pnh.setParam(estimateFieldsParam(), core::estimateFieldsJson(params).dump());
  noteKnownParam(pnh, estimateFieldsParam());  // set by the node itself: not an unknown parameter
}

/// A flown node and the prefix its fields carry in the estimate's key ("controller/").
struct FlownNode
{
  std::string name;    ///< node name, resolved against the planner's namespace ("switching_controller")
  std::string prefix;  ///< its keys' prefix in the estimate
};

/// The flown nodes of launch/include/navigation.launch: controller, EKF, detector.
std::vector<FlownNode> defaultFlownNodes();

/// Why node_fields (a node's published estimate fields) disagree with the estimate's key, naming the node and the
/// first differing field; empty when every field the key has under prefix agrees. Fields only one side has are not
/// compared (the key drops those its settings leave unused: the EKF's without belief_model ekf).
std::string estimateFieldMismatch(const nlohmann::json& estimate_key, const std::string& prefix,
                                  const std::string& node, const nlohmann::json& node_fields);

/// The result of comparing the flown nodes with the estimate.
struct FlownNodesCheck
{
  std::string mismatch;                  ///< empty: no node differs
  std::vector<std::string> unpublished;  ///< nodes without ~estimate_fields (not running, or not started yet)
};

/// Reads each node's ~estimate_fields (resolved against nh) and compares it with estimate_key.
FlownNodesCheck checkFlownNodes(const ros::NodeHandle& nh, const nlohmann::json& estimate_key,
                                const std::vector<FlownNode>& nodes);

}  // namespace uav_mdp_nav
