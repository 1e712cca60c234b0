// Fuzz target: parameter loading. The input is a YAML mapping of parameters (keys as the nodes read them, a nested
// key "controller/kp1" also as a nested mapping), loaded into every core params struct the nodes load by the rules
// of ros/param_fields_ros.h (the declared type, enums by name, wider integers as an int >= 0) and validated by the
// struct's validate(), the check the nodes run. A value of the wrong type must be refused naming its key, and an
// invalid struct must be refused naming a field ('<key>'); a valid estimator setting must also give its cache key.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <yaml-cpp/yaml.h>

#include "uav_mdp_nav/core/bebop/bebop_command_scaling.h"
#include "uav_mdp_nav/core/bebop/bebop_odometry.h"
#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/core/estimation/transition_cache.h"
#include "uav_mdp_nav/core/estimation/transition_estimator.h"
#include "uav_mdp_nav/core/localization/aruco_detector.h"
#include "uav_mdp_nav/core/localization/camera_renderer.h"
#include "uav_mdp_nav/core/localization/timed_ekf.h"
#include "uav_mdp_nav/core/mission/localization_hold.h"
#include "uav_mdp_nav/core/mission/mission_supervisor.h"
#include "uav_mdp_nav/core/mission/policy_follower.h"
#include "uav_mdp_nav/core/motion/switching_controller.h"
#include "uav_mdp_nav/core/motion/unicycle_simulator.h"
#include "uav_mdp_nav/core/planning/planner.h"
#include "uav_mdp_nav/core/roadmap/prm_builder.h"
#include "uav_mdp_nav/core/visualization/trajectory_decimator.h"

namespace
{
using uav_mdp_nav::core::FieldSpec;

/// The parameter under `key` ('/'-separated namespaces, or the whole key as one name); an undefined node if unset.
YAML::Node lookUp(const YAML::Node& root, const std::string& key)
{
  if (root[key])
  {
    return root[key];
  }
  YAML::Node node = root;
  std::istringstream parts(key);
  for (std::string part; std::getline(parts, part, '/');)
  {
    if (!node.IsMap() || !node[part])
    {
      return YAML::Node(YAML::NodeType::Undefined);
    }
    node = node[part];
  }
  return node;
}

/// Visitor: overrides each declared field present in the YAML, as RosFieldLoader does from the parameter server.
class YamlFieldLoader
{
public:
  explicit YamlFieldLoader(const YAML::Node& root) : root_(root) {}

  template <typename T>
  void field(const FieldSpec& spec, T& value)
  {
    const YAML::Node node = lookUp(root_, spec.key);
    if (!node.IsDefined() || node.IsNull())
    {
      return;
    }
    try
    {
      if constexpr (std::is_enum_v<T>)
      {
        const std::string name = node.as<std::string>();
        if (!uav_mdp_nav::core::parseEnumField(spec, name, &value))
        {
          throw std::runtime_error("must be one of " + spec.choices + ", got '" + name + "'");
        }
      }
      else if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, int> || std::is_same_v<T, double> ||
                         std::is_same_v<T, std::string>)
      {
        value = node.as<T>();
      }
      else
      {
        const int number = node.as<int>();
        if (number < 0)
        {
          throw std::runtime_error("must be >= 0, got " + std::to_string(number));
        }
        value = static_cast<T>(number);
      }
    }
    catch (const YAML::Exception& e)
    {
      throw std::runtime_error("parameter '" + spec.key + "' has the wrong type: " + e.what());
    }
    catch (const std::runtime_error& e)
    {
      throw std::runtime_error("parameter '" + spec.key + "' " + e.what());
    }
  }

  template <typename Params>
  void group(const std::string& prefix, Params& nested, bool in_estimate = true)
  {
    uav_mdp_nav::core::visitPrefixed(*this, prefix, nested, in_estimate);
  }

private:
  const YAML::Node& root_;
};

/// An error must name a field or parameter in quotes.
void expectNamesAField(const std::string& message)
{
  static const std::regex quoted_name("'[A-Za-z_][A-Za-z0-9_/]*'");
  if (!std::regex_search(message, quoted_name))
  {
    std::fprintf(stderr, "fuzz: the error names no field: %s\n", message.c_str());
    std::abort();
  }
}

/// The struct's validate(): its error message, or its exception's (PrmParams throws).
template <typename Params>
std::string validationError(const Params& params)
{
  if constexpr (std::is_void_v<decltype(params.validate())>)
  {
    try
    {
      params.validate();
    }
    catch (const std::exception& e)
    {
      return e.what();
    }
    return "";
  }
  else
  {
    return params.validate();
  }
}

template <typename Params>
void loadAndValidate(const YAML::Node& root)
{
  Params params;
  YamlFieldLoader loader(root);
  try
  {
    visitFields(params, loader);
  }
  catch (const std::runtime_error& e)
  {
    expectNamesAField(e.what());
    return;
  }
  const std::string error = validationError(params);
  if (!error.empty())
  {
    expectNamesAField(error);
    return;
  }
  if constexpr (std::is_same_v<Params, uav_mdp_nav::core::TransitionEstimatorParams>)
  {
    (void)uav_mdp_nav::core::estimateKeyJson(params).dump();
  }
  (void)uav_mdp_nav::core::fieldsJson(params).dump();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  using namespace uav_mdp_nav::core;
  YAML::Node root;
  try
  {
    root = YAML::Load(std::string(reinterpret_cast<const char*>(data), size));
  }
  catch (const YAML::Exception&)
  {
    return 0;  // not YAML: roslaunch / rosparam refuse it before a node sees it
  }
  if (!root.IsMap())
  {
    return 0;
  }
  loadAndValidate<TransitionEstimatorParams>(root);
  loadAndValidate<PlannerParams>(root);
  loadAndValidate<MissionSupervisorParams>(root);
  loadAndValidate<PolicyFollowerParams>(root);
  loadAndValidate<LocalizationHoldParams>(root);
  loadAndValidate<TimedEkfParams>(root);
  loadAndValidate<ArucoDetectorParams>(root);
  loadAndValidate<CameraRendererParams>(root);
  loadAndValidate<SimulatorParams>(root);
  loadAndValidate<ControllerParams>(root);
  loadAndValidate<PrmParams>(root);
  loadAndValidate<TrajectoryDecimatorParams>(root);
  loadAndValidate<BebopCommandScalingParams>(root);
  loadAndValidate<BebopOdometryParams>(root);
  return 0;
}
