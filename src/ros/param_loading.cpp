#include "uav_mdp_nav/ros/param_loading.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <set>
#include <sstream>

#include <ros/console.h>
#include <ros/this_node.h>

#include "uav_mdp_nav/core/roadmap/roadmap.h"
#include "uav_mdp_nav/ros/param_fields_ros.h"

namespace uav_mdp_nav
{
using namespace core;  // this file glues the core to ROS

namespace
{
std::mutex known_params_mutex;
std::set<std::string> known_params;  // resolved names
}  // namespace

void noteKnownParam(const ros::NodeHandle& nh, const std::string& name)
{
  const std::lock_guard<std::mutex> lock(known_params_mutex);
  known_params.insert(nh.resolveName(name));
}

std::vector<std::string> unknownParams(const ros::NodeHandle& nh, const std::vector<std::string>& borrowed)
{
  std::vector<std::string> names;
  if (!nh.getParamNames(names))
  {
    return {};
  }
  const std::string root = nh.getNamespace() == "/" ? "/" : nh.getNamespace() + "/";
  std::vector<std::string> unknown;
  const std::lock_guard<std::mutex> lock(known_params_mutex);
  for (const std::string& name : names)
  {
    if (name.rfind(root, 0) != 0 || known_params.count(name) != 0)
    {
      continue;
    }
    const std::string relative = name.substr(root.size());
    const bool is_borrowed =
        std::any_of(borrowed.begin(), borrowed.end(),
                    [&relative](const std::string& ns) { return relative.rfind(ns + "/", 0) == 0; });
    if (!is_borrowed)
    {
      unknown.push_back(relative);
    }
  }
  std::sort(unknown.begin(), unknown.end());
  return unknown;
}

void warnUnknownParams(const ros::NodeHandle& nh, const std::vector<std::string>& borrowed)
{
  for (const std::string& key : unknownParams(nh, borrowed))
  {
    ROS_WARN("%s: unknown parameter '%s' (not read by this node: misspelt, or meant for another node?)",
             ros::this_node::getName().c_str(), nh.resolveName(key).c_str());
  }
}

double loadPositiveParam(const ros::NodeHandle& nh, const std::string& name, double default_value)
{
  double value = default_value;
  loadParam(nh, name, value);
  if (!(std::isfinite(value) && value > 0.0))
  {
    std::ostringstream error;
    error << "parameter '" << nh.resolveName(name) << "' must be finite and > 0, got " << value;
    throw ParamError(error.str());
  }
  return value;
}

ControllerParams loadControllerParams(const ros::NodeHandle& nh)
{
  return loadValidFields<ControllerParams>(nh);
}

MotionNoiseParams loadMotionNoiseParams(const ros::NodeHandle& nh)
{
  return loadValidFields<MotionNoiseParams>(nh);
}

ObservationNoiseParams loadObservationNoiseParams(const ros::NodeHandle& nh)
{
  return loadValidFields<ObservationNoiseParams>(nh);
}

ArucoDetectorParams loadArucoDetectorParams(const ros::NodeHandle& nh, const PinholeCamera& camera)
{
  ArucoDetectorParams params;
  params.camera = camera;
  return loadValidFields(nh, params);
}

MarkerMap loadMarkerMapParam(const ros::NodeHandle& nh, const std::string& name, bool required)
{
  std::string path;
  loadParam(nh, name, path);
  if (path.empty())
  {
    if (required)
    {
      throw ParamError("parameter '" + nh.resolveName(name) + "' is required: the marker map YAML");
    }
    return MarkerMap();
  }
  try
  {
    return MarkerMap::loadYaml(path);
  }
  catch (const std::exception& e)
  {
    throw ParamError("parameter '" + nh.resolveName(name) + "': " + e.what());
  }
}

void loadStartStateParam(const ros::NodeHandle& nh, Pose2D* initial)
{
  int start_state = -1;
  loadParam(nh, "start_state", start_state);
  noteKnownParam(nh, "roadmap_file");  // read with start_state >= 0 only
  if (start_state < 0)
  {
    return;
  }
  std::string roadmap_file;
  loadParam(nh, "roadmap_file", roadmap_file);
  if (roadmap_file.empty())
  {
    throw ParamError("parameter '" + nh.resolveName("roadmap_file") + "' is required with '" +
                     nh.resolveName("start_state") + "' >= 0");
  }
  Roadmap roadmap;
  try
  {
    roadmap = Roadmap::load(roadmap_file);
  }
  catch (const std::exception& e)
  {
    throw ParamError("parameter '" + nh.resolveName("roadmap_file") + "': " + e.what());
  }
  if (!roadmap.hasNode(start_state))
  {
    throw ParamError("parameter '" + nh.resolveName("start_state") + "': " + std::to_string(start_state) +
                     " is not a state of " + roadmap_file);
  }
  initial->x = roadmap.node(start_state).x;
  initial->y = roadmap.node(start_state).y;
}

}  // namespace uav_mdp_nav
