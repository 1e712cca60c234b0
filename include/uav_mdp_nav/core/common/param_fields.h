#pragma once

// Parameter declarations (docs/parameters.md). Each params struct declares its fields once, in a free function
//   template <class V> void visitFields(ControllerParams& p, V& v)
//   { v.field(param("kp1", "1/s^2", "DFL proportional gain along x, eq. 19").positive().estimate(), p.kp1); ... }
// next to the struct: the key (ROS parameter and JSON name), unit, valid range, description, whether the field enters
// the transition estimate, and the command-line flag of plan / evaluate if it has one; .reconfigurable() marks a
// field dynamic_reconfigure may change while the node runs. A nested struct is visited with v.group(prefix, p.nested):
// its keys get the prefix ("controller/", "ekf_"). Validation (checkFields), the ROS loader (ros/param_fields_ros.h),
// the tools' flags, the transition cache key (estimateFieldsJson) and the parameter docs (fieldDocs) are visitors over
// that list, so a field is written once.
#include <cstdint>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>

#include <nlohmann/json.hpp>

#include "uav_mdp_nav/core/common/field_check.h"

namespace uav_mdp_nav
{
namespace core
{
/// The valid values of a numeric field.
enum class FieldRule
{
  Any,
  Finite,       ///< finite
  Positive,     ///< finite and > 0
  NonNegative,  ///< finite and >= 0
  AtLeast,      ///< >= low
  InRange,      ///< in [low, high], or (low, high] with low_open
};

/// One field's declaration.
struct FieldSpec
{
  std::string key;          ///< ROS parameter (relative to the node's private namespace) and JSON name
  std::string unit;         ///< "m", "rad/s", "" for unitless
  std::string description;  ///< one line for the docs
  FieldRule rule = FieldRule::Any;
  double low = 0.0;
  double high = 0.0;
  bool low_open = false;
  bool in_estimate = false;  ///< changes the transition estimate when the struct is part of the estimator's
  std::string flag;          ///< command-line flag of plan / evaluate ("--samples"), empty: none
  std::string choices;       ///< enums: the names in the enum's order, '|'-separated ("per_step|per_rollout")
  /// served by the node's dynamic_reconfigure (ros/reconfigurable_params.h); never a field in the estimate
  bool runtime_changeable = false;

  FieldSpec finite() const { return withRule(FieldRule::Finite); }
  FieldSpec positive() const { return withRule(FieldRule::Positive); }
  FieldSpec nonNegative() const { return withRule(FieldRule::NonNegative); }
  FieldSpec atLeast(double minimum) const
  {
    FieldSpec spec = withRule(FieldRule::AtLeast);
    spec.low = minimum;
    return spec;
  }
  FieldSpec inRange(double minimum, double maximum, bool open_at_minimum = false) const
  {
    FieldSpec spec = withRule(FieldRule::InRange);
    spec.low = minimum;
    spec.high = maximum;
    spec.low_open = open_at_minimum;
    return spec;
  }
  FieldSpec estimate() const
  {
    FieldSpec spec = *this;
    spec.in_estimate = true;
    return spec;
  }
  /// May change while the node runs (dynamic_reconfigure); never a field that enters the estimate.
  FieldSpec reconfigurable() const
  {
    FieldSpec spec = *this;
    spec.runtime_changeable = true;
    return spec;
  }
  FieldSpec cli(std::string flag_name) const
  {
    FieldSpec spec = *this;
    spec.flag = std::move(flag_name);
    return spec;
  }
  FieldSpec oneOf(std::string names) const
  {
    FieldSpec spec = *this;
    spec.choices = std::move(names);
    return spec;
  }

  /// The rule in words, as FieldCheck words it ("finite and > 0"); empty for Any.
  std::string ruleText() const
  {
    std::ostringstream text;
    switch (rule)
    {
      case FieldRule::Any:
        break;
      case FieldRule::Finite:
        text << "finite";
        break;
      case FieldRule::Positive:
        text << "finite and > 0";
        break;
      case FieldRule::NonNegative:
        text << "finite and >= 0";
        break;
      case FieldRule::AtLeast:
        text << ">= " << low;
        break;
      case FieldRule::InRange:
        text << "in " << (low_open ? "(" : "[") << low << ", " << high << "]";
        break;
    }
    return text.str();
  }

private:
  FieldSpec withRule(FieldRule new_rule) const
  {
    FieldSpec spec = *this;
    spec.rule = new_rule;
    return spec;
  }
};

/// Starts a declaration: param("kp1", "1/s^2", "DFL gain along x").positive().estimate().
inline FieldSpec param(std::string key, std::string unit, std::string description)
{
  FieldSpec spec;
  spec.key = std::move(key);
  spec.unit = std::move(unit);
  spec.description = std::move(description);
  return spec;
}

/// The name of enum value `value` (the enum's own toString, found by ADL).
template <typename Enum>
std::string enumName(Enum value)
{
  return toString(value);
}

/// Parses one of spec.choices into an enum whose values are 0, 1, ... in that order; false on anything else.
template <typename Enum>
bool parseEnumField(const FieldSpec& spec, const std::string& text, Enum* value)
{
  std::istringstream names(spec.choices);
  std::string name;
  for (int i = 0; std::getline(names, name, '|'); ++i)
  {
    if (name == text && enumName(static_cast<Enum>(i)) == text)
    {
      *value = static_cast<Enum>(i);
      return true;
    }
  }
  return false;
}

/// A visitor seen through a group: prefixes keys and ANDs the group's estimate flag into each field's.
template <typename Visitor>
class PrefixedVisitor
{
public:
  PrefixedVisitor(Visitor& inner, std::string prefix, bool in_estimate)
    : inner_(inner), prefix_(std::move(prefix)), in_estimate_(in_estimate)
  {
  }

  template <typename T>
  void field(FieldSpec spec, T& value)
  {
    spec.key = prefix_ + spec.key;
    spec.in_estimate = spec.in_estimate && in_estimate_;
    inner_.field(spec, value);
  }

  template <typename Params>
  void group(const std::string& prefix, Params& nested, bool in_estimate = true)
  {
    inner_.group(prefix_ + prefix, nested, in_estimate_ && in_estimate);
  }

private:
  Visitor& inner_;
  std::string prefix_;
  bool in_estimate_;
};

/// Visits the fields of `nested` through v with the keys prefixed: the group() of visitors that flatten.
template <typename Visitor, typename Params>
void visitPrefixed(Visitor& v, const std::string& prefix, Params& nested, bool in_estimate)
{
  PrefixedVisitor<Visitor> prefixed(v, prefix, in_estimate);
  visitFields(nested, prefixed);
}

namespace detail
{
/// Applies each field's rule; a group is checked by its own validate() (its context and cross-field rules).
class FieldValidator
{
public:
  FieldValidator(std::string context, bool check_groups) : check_(std::move(context)), check_groups_(check_groups) {}

  template <typename T>
  void field(const FieldSpec& spec, T& value)
  {
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>)
    {
      const double number = static_cast<double>(value);
      switch (spec.rule)
      {
        case FieldRule::Any:
          break;
        case FieldRule::Finite:
          check_.finite(spec.key.c_str(), number);
          break;
        case FieldRule::Positive:
          check_.positive(spec.key.c_str(), number);
          break;
        case FieldRule::NonNegative:
          check_.nonNegative(spec.key.c_str(), number);
          break;
        case FieldRule::AtLeast:
          check_.atLeast(spec.key.c_str(), number, spec.low);
          break;
        case FieldRule::InRange:
          check_.inRange(spec.key.c_str(), number, spec.low, spec.high, spec.low_open);
          break;
      }
    }
  }

  template <typename Params>
  void group(const std::string&, Params& nested, bool = true)
  {
    if (check_groups_)
    {
      check_.include(nested.validate());
    }
  }

  FieldCheck& check() { return check_; }

private:
  FieldCheck check_;
  bool check_groups_;
};

/// Writes every field's value (enums by name) into one flat JSON object keyed by the prefixed key.
class FieldJsonWriter
{
public:
  explicit FieldJsonWriter(bool estimate_only) : estimate_only_(estimate_only) {}

  template <typename T>
  void field(const FieldSpec& spec, T& value)
  {
    if (estimate_only_ && !spec.in_estimate)
    {
      return;
    }
    if constexpr (std::is_enum_v<T>)
    {
      json_[spec.key] = enumName(value);
    }
    else if constexpr (std::is_floating_point_v<T>)
    {
      json_[spec.key] = value == 0.0 ? 0.0 : value;  // -0.0 and 0.0 fly the same
    }
    else
    {
      json_[spec.key] = value;
    }
  }

  template <typename Params>
  void group(const std::string& prefix, Params& nested, bool in_estimate = true)
  {
    visitPrefixed(*this, prefix, nested, in_estimate);
  }

  nlohmann::json& json() { return json_; }

private:
  bool estimate_only_;
  nlohmann::json json_ = nlohmann::json::object();
};

/// One JSON object per field: key, type, default (the value visited), unit, rule, description, estimate,
/// reconfigurable, flag.
class FieldDocWriter
{
public:
  template <typename T>
  void field(const FieldSpec& spec, T& value)
  {
    nlohmann::json doc = {{"key", spec.key},
                          {"unit", spec.unit},
                          {"rule", spec.ruleText()},
                          {"description", spec.description},
                          {"estimate", spec.in_estimate},
                          {"reconfigurable", spec.runtime_changeable},
                          {"flag", spec.flag}};
    if constexpr (std::is_enum_v<T>)
    {
      doc["type"] = "string";
      doc["default"] = enumName(value);
      doc["rule"] = "one of " + spec.choices;
    }
    else if constexpr (std::is_same_v<T, bool>)
    {
      doc["type"] = "bool";
      doc["default"] = value;
    }
    else if constexpr (std::is_integral_v<T>)
    {
      doc["type"] = "int";
      doc["default"] = value;
    }
    else if constexpr (std::is_floating_point_v<T>)
    {
      doc["type"] = "double";
      doc["default"] = value;
    }
    else
    {
      doc["type"] = "string";
      doc["default"] = value;
    }
    docs_.push_back(std::move(doc));
  }

  template <typename Params>
  void group(const std::string& prefix, Params& nested, bool in_estimate = true)
  {
    visitPrefixed(*this, prefix, nested, in_estimate);
  }

  nlohmann::json& docs() { return docs_; }

private:
  nlohmann::json docs_ = nlohmann::json::array();
};
}  // namespace detail

/// The declared rules of params' fields, checked in declaration order, nested structs by their validate(); chain
/// cross-field rules after it: return checkFields("controller parameter", *this).require(...).error();
template <typename Params>
FieldCheck checkFields(const std::string& context, const Params& params)
{
  detail::FieldValidator validator(context, true);
  visitFields(const_cast<Params&>(params), validator);  // the validator only reads
  return validator.check();
}

/// checkFields with the keys prefixed as the owner's group places them, so that a nested struct's messages name the
/// ROS key ('ekf_hop_start_pilot_hops'); nested groups inside it are checked by their validate().
template <typename Params>
FieldCheck checkFieldsUnder(const std::string& context, const std::string& prefix, const Params& params)
{
  detail::FieldValidator validator(context, true);
  PrefixedVisitor<detail::FieldValidator> prefixed(validator, prefix, true);
  visitFields(const_cast<Params&>(params), prefixed);  // the validator only reads
  return validator.check();
}

/// The declared rules of params' own fields only (nested structs not visited): for a validate() that checks its
/// nested structs itself, under conditions.
template <typename Params>
FieldCheck checkOwnFields(const std::string& context, const Params& params)
{
  detail::FieldValidator validator(context, false);
  visitFields(const_cast<Params&>(params), validator);
  return validator.check();
}

/// Every declared field of params (nested ones under their prefixed keys) as one flat JSON object.
template <typename Params>
nlohmann::json fieldsJson(const Params& params)
{
  detail::FieldJsonWriter writer(false);
  visitFields(const_cast<Params&>(params), writer);  // the writer only reads
  return writer.json();
}

/// The fields declared to enter the transition estimate, as one flat JSON object (keys sorted: canonical).
template <typename Params>
nlohmann::json estimateFieldsJson(const Params& params)
{
  detail::FieldJsonWriter writer(true);
  visitFields(const_cast<Params&>(params), writer);
  return writer.json();
}

/// The declarations of params' fields with params' values as defaults: a JSON array (the parameter docs).
template <typename Params>
nlohmann::json fieldDocs(const Params& params)
{
  detail::FieldDocWriter writer;
  visitFields(const_cast<Params&>(params), writer);
  return writer.docs();
}

}  // namespace core
}  // namespace uav_mdp_nav
