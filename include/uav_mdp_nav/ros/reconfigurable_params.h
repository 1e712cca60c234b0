#pragma once

// dynamic_reconfigure for a declared params struct (core/common/param_fields.h), without a .cfg: the fields
// declared .reconfigurable() are described, served and checked from their one declaration. The node's private
// namespace gets dynamic_reconfigure's interface (the set_parameters service, the latched parameter_descriptions and
// parameter_updates topics), so rqt_reconfigure, `rosrun dynamic_reconfigure dynparam` and
// dynamic_reconfigure.client work as with a generated server. A change is validated on a copy by the struct's own
// validate(): a rejected change keeps every old value and logs the message naming the field; an accepted one is
// written back to the parameter server and handed to the node's callback. A field that enters the transition
// estimate is never served (the node refuses to start if one is declared reconfigurable): those change only on
// restart, and the planner compares them with its estimate (docs/parameters.md).
#include <functional>
#include <limits>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include <dynamic_reconfigure/Config.h>
#include <dynamic_reconfigure/ConfigDescription.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <ros/ros.h>

#include "uav_mdp_nav/core/common/param_fields.h"

namespace uav_mdp_nav
{
namespace detail
{
/// The dynamic_reconfigure type name of a field type; empty for one that cannot be reconfigured.
template <typename T>
std::string reconfigureType()
{
  if constexpr (std::is_same_v<T, bool>)
  {
    return "bool";
  }
  else if constexpr (std::is_same_v<T, int>)
  {
    return "int";
  }
  else if constexpr (std::is_same_v<T, double>)
  {
    return "double";
  }
  else if constexpr (std::is_same_v<T, std::string>)
  {
    return "str";
  }
  else
  {
    return "";
  }
}

/// Adds (name, value) to the matching list of a Config.
template <typename T>
void addToConfig(dynamic_reconfigure::Config& config, const std::string& name, const T& value)
{
  if constexpr (std::is_same_v<T, bool>)
  {
    dynamic_reconfigure::BoolParameter entry;
    entry.name = name;
    entry.value = value;
    config.bools.push_back(entry);
  }
  else if constexpr (std::is_same_v<T, int>)
  {
    dynamic_reconfigure::IntParameter entry;
    entry.name = name;
    entry.value = value;
    config.ints.push_back(entry);
  }
  else if constexpr (std::is_same_v<T, double>)
  {
    dynamic_reconfigure::DoubleParameter entry;
    entry.name = name;
    entry.value = value;
    config.doubles.push_back(entry);
  }
  else
  {
    dynamic_reconfigure::StrParameter entry;
    entry.name = name;
    entry.value = value;
    config.strs.push_back(entry);
  }
}

/// The bounds a declared rule gives a slider (rqt_reconfigure); the rule itself is checked by validate().
inline std::pair<double, double> ruleBounds(const core::FieldSpec& spec)
{
  const double infinity = std::numeric_limits<double>::infinity();
  switch (spec.rule)
  {
    case core::FieldRule::Positive:
    case core::FieldRule::NonNegative:
      return {0.0, infinity};
    case core::FieldRule::AtLeast:
      return {spec.low, infinity};
    case core::FieldRule::InRange:
      return {spec.low, spec.high};
    case core::FieldRule::Any:
    case core::FieldRule::Finite:
      break;
  }
  return {-infinity, infinity};
}

/// Visitor: the reconfigurable fields as a ConfigDescription (one group) and the current values as a Config.
class ReconfigureDescriber
{
public:
  explicit ReconfigureDescriber(std::string context) : context_(std::move(context)) {}

  template <typename T>
  void field(const core::FieldSpec& spec, T& value)
  {
    if (!spec.runtime_changeable)
    {
      return;
    }
    if (spec.in_estimate)
    {
      throw std::logic_error(context_ + " '" + spec.key +
                             "' is declared reconfigurable but enters the transition estimate: it may change only "
                             "on restart");
    }
    const std::string type = reconfigureType<T>();
    if (type.empty())
    {
      throw std::logic_error(context_ + " '" + spec.key +
                             "' is declared reconfigurable but is not bool, int, "
                             "double or string");
    }
    dynamic_reconfigure::ParamDescription param;
    param.name = spec.key;
    param.type = type;
    param.level = 0;
    param.description = spec.description + (spec.unit.empty() ? "" : " [" + spec.unit + "]");
    group_.parameters.push_back(param);
    if constexpr (std::is_same_v<T, int> || std::is_same_v<T, double>)
    {
      const auto [low, high] = ruleBounds(spec);
      if constexpr (std::is_same_v<T, int>)
      {
        const auto clampInt = [](double bound)
        {
          return bound <= std::numeric_limits<int>::lowest()
                     ? std::numeric_limits<int>::lowest()
                     : (bound >= std::numeric_limits<int>::max() ? std::numeric_limits<int>::max()
                                                                 : static_cast<int>(bound));
        };
        addToConfig(min_, spec.key, clampInt(low));
        addToConfig(max_, spec.key, clampInt(high));
      }
      else
      {
        addToConfig(min_, spec.key, low);
        addToConfig(max_, spec.key, high);
      }
    }
    else
    {
      addToConfig(min_, spec.key, value);
      addToConfig(max_, spec.key, value);
    }
    addToConfig(current_, spec.key, value);
  }

  template <typename Params>
  void group(const std::string& prefix, Params& nested, bool in_estimate = true)
  {
    core::visitPrefixed(*this, prefix, nested, in_estimate);
  }

  /// The description with `defaults` as dflt (the values at start).
  dynamic_reconfigure::ConfigDescription description(const dynamic_reconfigure::Config& defaults) const
  {
    dynamic_reconfigure::ConfigDescription description;
    dynamic_reconfigure::Group group = group_;
    group.name = "Default";
    group.type = "";
    group.id = 0;
    group.parent = 0;
    description.groups.push_back(group);
    description.min = withGroup(min_);
    description.max = withGroup(max_);
    description.dflt = defaults;
    return description;
  }

  /// The current values (with the one group's state, as dynamic_reconfigure's clients expect).
  dynamic_reconfigure::Config config() const { return withGroup(current_); }

  std::size_t size() const { return group_.parameters.size(); }

private:
  static dynamic_reconfigure::Config withGroup(dynamic_reconfigure::Config config)
  {
    dynamic_reconfigure::GroupState state;
    state.name = "Default";
    state.state = true;
    state.id = 0;
    state.parent = 0;
    config.groups.push_back(state);
    return config;
  }

  std::string context_;
  dynamic_reconfigure::Group group_;
  dynamic_reconfigure::Config min_, max_, current_;
};

/// Visitor: sets the reconfigurable fields named in a requested Config (an int given for a double is taken), and
/// records the names it used and any value of the wrong type.
class ReconfigureApplier
{
public:
  explicit ReconfigureApplier(const dynamic_reconfigure::Config& request) : request_(request) {}

  template <typename T>
  void field(const core::FieldSpec& spec, T& value)
  {
    if (!spec.runtime_changeable || spec.in_estimate)
    {
      return;
    }
    if constexpr (std::is_same_v<T, bool>)
    {
      take(request_.bools, spec.key, value);
      wrongList(request_.ints, spec.key) || wrongList(request_.doubles, spec.key) || wrongList(request_.strs, spec.key);
    }
    else if constexpr (std::is_same_v<T, int>)
    {
      take(request_.ints, spec.key, value);
      wrongList(request_.bools, spec.key) || wrongList(request_.doubles, spec.key) ||
          wrongList(request_.strs, spec.key);
    }
    else if constexpr (std::is_same_v<T, double>)
    {
      take(request_.doubles, spec.key, value);
      int whole = 0;
      if (take(request_.ints, spec.key, whole))
      {
        value = whole;
      }
      wrongList(request_.bools, spec.key) || wrongList(request_.strs, spec.key);
    }
    else if constexpr (std::is_same_v<T, std::string>)
    {
      take(request_.strs, spec.key, value);
      wrongList(request_.bools, spec.key) || wrongList(request_.ints, spec.key) ||
          wrongList(request_.doubles, spec.key);
    }
  }

  template <typename Params>
  void group(const std::string& prefix, Params& nested, bool in_estimate = true)
  {
    core::visitPrefixed(*this, prefix, nested, in_estimate);
  }

  /// The requested names that are not reconfigurable fields of the struct, and those of the wrong type.
  std::string unknownNames() const
  {
    std::string names;
    const auto note = [&](const auto& list)
    {
      for (const auto& entry : list)
      {
        if (used_.count(entry.name) == 0 && wrong_type_.count(entry.name) == 0)
        {
          names += (names.empty() ? "'" : ", '") + entry.name + "'";
        }
      }
    };
    note(request_.bools);
    note(request_.ints);
    note(request_.doubles);
    note(request_.strs);
    return names;
  }
  const std::set<std::string>& wrongType() const { return wrong_type_; }
  bool changedAny() const { return !used_.empty(); }

private:
  template <typename List, typename T>
  bool take(const List& list, const std::string& name, T& value)
  {
    for (const auto& entry : list)
    {
      if (entry.name == name)
      {
        value = entry.value;
        used_.insert(name);
        return true;
      }
    }
    return false;
  }

  template <typename List>
  bool wrongList(const List& list, const std::string& name)
  {
    for (const auto& entry : list)
    {
      if (entry.name == name)
      {
        wrong_type_.insert(name);
        return true;
      }
    }
    return false;
  }

  const dynamic_reconfigure::Config& request_;
  std::set<std::string> used_, wrong_type_;
};

/// Visitor: writes the reconfigurable fields to the parameter server under nh (so `rosparam get` agrees).
class ReconfigureParamWriter
{
public:
  explicit ReconfigureParamWriter(const ros::NodeHandle& nh) : nh_(nh) {}

  template <typename T>
  void field(const core::FieldSpec& spec, T& value)
  {
    if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, int> || std::is_same_v<T, double> ||
                  std::is_same_v<T, std::string>)
    {
      if (spec.runtime_changeable && !spec.in_estimate)
      {
        nh_.setParam(spec.key, value);
      }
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
}  // namespace detail

/// The outcome of one requested change: empty error when accepted.
struct ReconfigureOutcome
{
  bool accepted = false;
  std::string error;  ///< names the field (validate()'s message), an unknown name or a wrong type
};

/// Applies a requested Config to a copy of params and validates it (ROS-free but for the message types, so that it
/// is unit-tested without a master). On rejection *params is unchanged.
template <typename Params>
ReconfigureOutcome applyReconfigure(const dynamic_reconfigure::Config& request, Params* params)
{
  Params candidate = *params;
  detail::ReconfigureApplier applier(request);
  visitFields(candidate, applier);
  ReconfigureOutcome outcome;
  if (!applier.wrongType().empty())
  {
    outcome.error = "'" + *applier.wrongType().begin() + "' given with the wrong type";
    return outcome;
  }
  const std::string unknown = applier.unknownNames();
  if (!unknown.empty())
  {
    outcome.error = "not a reconfigurable parameter: " + unknown;
    return outcome;
  }
  outcome.error = candidate.validate();
  if (outcome.error.empty())
  {
    *params = std::move(candidate);
    outcome.accepted = true;
  }
  return outcome;
}

/// The Config of params' reconfigurable fields; throws std::logic_error on one declared reconfigurable that enters
/// the estimate (or of a type dynamic_reconfigure has not).
template <typename Params>
dynamic_reconfigure::Config reconfigureConfig(const Params& params, const std::string& context)
{
  detail::ReconfigureDescriber describer(context);
  visitFields(const_cast<Params&>(params), describer);  // the describer only reads
  return describer.config();
}

/// The dynamic_reconfigure server of one params struct under a node's private handle.
template <typename Params>
class ReconfigurableParams
{
public:
  /// Called on the spinner thread with the accepted params, after they became current().
  using OnChange = std::function<void(const Params&)>;

  /// Serves the reconfigurable fields of `initial` under pnh; `context` names them in messages
  /// ("mission_executive parameter"). Throws std::logic_error on a field declared reconfigurable that enters the
  /// estimate.
  ReconfigurableParams(ros::NodeHandle pnh, std::string context, Params initial, OnChange on_change = {})
    : pnh_(std::move(pnh)), context_(std::move(context)), current_(std::move(initial)), on_change_(std::move(on_change))
  {
    detail::ReconfigureDescriber describer(context_);
    visitFields(current_, describer);
    const dynamic_reconfigure::Config defaults = describer.config();
    descriptions_pub_ = pnh_.advertise<dynamic_reconfigure::ConfigDescription>("parameter_descriptions", 1, true);
    updates_pub_ = pnh_.advertise<dynamic_reconfigure::Config>("parameter_updates", 1, true);
    descriptions_pub_.publish(describer.description(defaults));
    updates_pub_.publish(defaults);
    service_ = pnh_.advertiseService("set_parameters", &ReconfigurableParams::onSetParameters, this);
  }

  ReconfigurableParams(const ReconfigurableParams&) = delete;
  ReconfigurableParams& operator=(const ReconfigurableParams&) = delete;

  /// A copy of the current values (safe from any thread).
  Params current() const
  {
    std::lock_guard<std::mutex> lock(mutex_);
    return current_;
  }

private:
  bool onSetParameters(dynamic_reconfigure::Reconfigure::Request& request,
                       dynamic_reconfigure::Reconfigure::Response& response)
  {
    Params accepted;
    ReconfigureOutcome outcome;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      outcome = applyReconfigure(request.config, &current_);
      accepted = current_;
      response.config = reconfigureConfig(current_, context_);
    }
    if (!outcome.accepted)
    {
      ROS_ERROR("%s: dynamic_reconfigure: change rejected, keeping every old value: %s", pnh_.getNamespace().c_str(),
                outcome.error.c_str());
      return true;  // the reply carries the values in force
    }
    detail::ReconfigureParamWriter writer(pnh_);
    visitFields(accepted, writer);
    updates_pub_.publish(response.config);
    ROS_INFO("%s: dynamic_reconfigure: change accepted", pnh_.getNamespace().c_str());
    if (on_change_)
    {
      on_change_(accepted);
    }
    return true;
  }

  ros::NodeHandle pnh_;
  std::string context_;
  mutable std::mutex mutex_;
  Params current_;
  OnChange on_change_;
  ros::Publisher descriptions_pub_, updates_pub_;
  ros::ServiceServer service_;
};

}  // namespace uav_mdp_nav
