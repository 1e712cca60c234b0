#pragma once

// The main() every spinning node shares: init, construct the node (which validates its parameters), spin; a
// node that refuses to start logs why and exits 1.
#include <cstdint>
#include <exception>
#include <string>
#include <type_traits>
#include <vector>

#include <ros/ros.h>

#include "uav_mdp_nav/ros/param_loading.h"

namespace uav_mdp_nav
{
namespace detail
{
/// Node::borrowedParamNamespaces() if the node declares it (sub-namespaces holding another node's file, read in
/// part, e.g. the planner's controller/), else none.
template <typename Node, typename = void>
struct BorrowedParamNamespaces
{
  static std::vector<std::string> get() { return {}; }
};
template <typename Node>
struct BorrowedParamNamespaces<Node, std::void_t<decltype(Node::borrowedParamNamespaces())>>
{
  static std::vector<std::string> get() { return Node::borrowedParamNamespaces(); }
};
}  // namespace detail

/// Runs Node(nh, private_nh) until shutdown, warning once constructed on every private parameter it did not read
/// (warnUnknownParams). ParamError, MapLoadError, RoadmapError... all derive from
/// std::exception and name the file, parameter or field, so their message is the whole diagnosis. init_options are
/// ros::init's (ros::init_options::NoSigintHandler for a node that must act on Ctrl-C before it shuts down).
template <typename Node>
int runNode(int argc, char** argv, const char* name, uint32_t init_options = 0)
{
  ros::init(argc, argv, name, init_options);
  // Handles that outlive the node: the last handle going away shuts ROS down, and the fatal log with it.
  ros::NodeHandle nh, pnh("~");
  try
  {
    Node node(nh, pnh);
    warnUnknownParams(pnh, detail::BorrowedParamNamespaces<Node>::get());
    ros::spin();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("%s: %s", name, e.what());
    return 1;
  }
  return 0;
}

}  // namespace uav_mdp_nav
