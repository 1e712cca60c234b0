#pragma once

// The one ROS loader of declared parameters (core/common/param_fields.h): every field of a params struct is read
// from its declared key under a node handle (nested structs under their prefixes), a wrong type or an unknown enum
// name is an error naming the parameter, and the struct's validate() has the last word.
#include <cstdint>
#include <string>
#include <type_traits>

#include <ros/node_handle.h>

#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/ros/param_loading.h"

namespace uav_mdp_nav
{
/// Visitor: overrides each declared field with its parameter when set.
class RosFieldLoader
{
public:
  explicit RosFieldLoader(const ros::NodeHandle& nh) : nh_(nh) {}

  template <typename T>
  void field(const core::FieldSpec& spec, T& value)
  {
    if constexpr (std::is_enum_v<T>)
    {
      std::string name = core::enumName(value);
      loadParam(nh_, spec.key, name);
      if (!core::parseEnumField(spec, name, &value))
      {
        throw ParamError("parameter '" + nh_.resolveName(spec.key) + "' must be one of " + spec.choices + ", got '" +
                         name + "'");
      }
    }
    else if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, int> || std::is_same_v<T, double> ||
                       std::is_same_v<T, std::string>)
    {
      loadParam(nh_, spec.key, value);
    }
    else if constexpr (std::is_integral_v<T>)  // seeds and counts wider than int: read as int, >= 0
    {
      int number = static_cast<int>(value);
      loadParam(nh_, spec.key, number);
      if (number < 0)
      {
        throw ParamError("parameter '" + nh_.resolveName(spec.key) + "' must be >= 0, got " + std::to_string(number));
      }
      value = static_cast<T>(number);
    }
    else
    {
      static_assert(std::is_same_v<T, double>, "a declared field must be bool, an integer, double, string or enum");
    }
  }

  template <typename Params>
  void group(const std::string& prefix, Params& nested, bool in_estimate = true)
  {
    core::visitPrefixed(*this, prefix, nested, in_estimate);
  }

private:
  const ros::NodeHandle& nh_;
};

/// Overrides the declared fields of params from nh (not validated); throws ParamError naming the parameter.
template <typename Params>
void loadFields(const ros::NodeHandle& nh, Params& params)
{
  RosFieldLoader loader(nh);
  visitFields(params, loader);
}

/// params (the defaults, or values set beforehand) with every declared field overridden from nh, validated;
/// throws ParamError naming the parameter or the field.
template <typename Params>
Params loadValidFields(const ros::NodeHandle& nh, Params params = Params{})
{
  loadFields(nh, params);
  return requireValid(nh, std::move(params));
}

}  // namespace uav_mdp_nav
