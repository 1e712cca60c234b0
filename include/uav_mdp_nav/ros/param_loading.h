#pragma once

// Parameter loading for the nodes: defaults live in the core params structs, ROS only overrides them, and a wrong
// type is an error rather than a silent default (fuse's loadFromROS habit). Validation is the core's validate().
#include <stdexcept>
#include <string>
#include <vector>

#include <ros/node_handle.h>

#include "uav_mdp_nav/core/localization/aruco_detector.h"
#include "uav_mdp_nav/core/localization/marker_map.h"
#include "uav_mdp_nav/core/localization/observation_model.h"
#include "uav_mdp_nav/core/motion/switching_controller.h"
#include "uav_mdp_nav/core/motion/unicycle_model.h"

namespace uav_mdp_nav
{
/// A parameter that is set but has the wrong type, or an invalid value; the message names it.
class ParamError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// Records that the parameter `name` of nh is one the node reads (set or not), for warnUnknownParams.
void noteKnownParam(const ros::NodeHandle& nh, const std::string& name);

/// The parameters under nh's namespace that nothing has read through loadParam (or noted with noteKnownParam),
/// except those under the sub-namespaces `borrowed` (e.g. "controller": another node's file, read in part), sorted.
std::vector<std::string> unknownParams(const ros::NodeHandle& nh, const std::vector<std::string>& borrowed = {});

/// ROS_WARNs once per parameter of unknownParams(nh, borrowed), naming it and the node: a misspelt key would
/// otherwise leave a default in place silently. Call after every parameter is loaded.
void warnUnknownParams(const ros::NodeHandle& nh, const std::vector<std::string>& borrowed = {});

/// Overrides value with the parameter `name` of nh when it is set; throws ParamError when it has the wrong type.
template <typename T>
void loadParam(const ros::NodeHandle& nh, const std::string& name, T& value)
{
  noteKnownParam(nh, name);
  if (!nh.hasParam(name))
  {
    return;
  }
  if (!nh.getParam(name, value))
  {
    throw ParamError("parameter '" + nh.resolveName(name) + "' has the wrong type");
  }
}

/// Returns params if params.validate() finds nothing wrong; otherwise throws ParamError with its message, prefixed
/// by the node's namespace (validate() names the field).
template <typename Params>
Params requireValid(const ros::NodeHandle& nh, Params params)
{
  const std::string error = params.validate();
  if (!error.empty())
  {
    throw ParamError(nh.getNamespace() + ": " + error);
  }
  return params;
}

/// Reads a parameter that must be a finite number > 0 (a rate, a period, a timeout).
double loadPositiveParam(const ros::NodeHandle& nh, const std::string& name, double default_value);

/// Controller gains and limits (the field names of core::ControllerParams), validated; throws ParamError.
core::ControllerParams loadControllerParams(const ros::NodeHandle& nh);

/// Motion noise of eq. 4 (eta_v, eta_w, sigma_v, sigma_w, noise_mode), validated; throws ParamError.
core::MotionNoiseParams loadMotionNoiseParams(const ros::NodeHandle& nh);

/// Observation noise of eq. 6 (the field names of core::ObservationNoiseParams), validated; throws ParamError.
core::ObservationNoiseParams loadObservationNoiseParams(const ros::NodeHandle& nh);

/// Detector settings except the camera (max_range_m, threshold windows, corner refinement) and the eq. 6 noise,
/// validated with the given camera; throws ParamError.
core::ArucoDetectorParams loadArucoDetectorParams(const ros::NodeHandle& nh, const core::PinholeCamera& camera);

/// Loads the marker map named by the string parameter `name`; throws ParamError naming the parameter when it is
/// unset (and required), or the file when it cannot be read. Returns an empty map when optional and unset.
core::MarkerMap loadMarkerMapParam(const ros::NodeHandle& nh, const std::string& name, bool required);

/// The launch files start the drone (simulator) and the belief (EKF) at a roadmap state: with the int parameter
/// `start_state` >= 0, the (x, y) of that state of the roadmap file `roadmap_file` replace initial->x and y (the
/// heading stays). Unset or -1: unchanged. Throws ParamError naming the parameter (no roadmap_file, unreadable
/// file, unknown state).
void loadStartStateParam(const ros::NodeHandle& nh, core::Pose2D* initial);

}  // namespace uav_mdp_nav
