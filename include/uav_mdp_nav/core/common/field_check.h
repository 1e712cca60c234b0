#pragma once

#include <cmath>
#include <sstream>
#include <string>

namespace uav_mdp_nav
{
namespace core
{
/// Checks a parameter struct's fields in order and keeps the first violation, worded
/// "<context> '<field>' must be <rule>, got <value>", so every validate() names the bad field the same way:
///   return FieldCheck("controller parameter").positive("kp1", kp1).nonNegative("eta", eta).error();
class FieldCheck
{
public:
  explicit FieldCheck(std::string context) : context_(std::move(context)) {}

  /// Finite.
  FieldCheck& finite(const char* field, double value) { return check(std::isfinite(value), field, "finite", value); }
  /// Finite and > 0.
  FieldCheck& positive(const char* field, double value)
  {
    return check(std::isfinite(value) && value > 0.0, field, "finite and > 0", value);
  }
  /// Finite and >= 0.
  FieldCheck& nonNegative(const char* field, double value)
  {
    return check(std::isfinite(value) && value >= 0.0, field, "finite and >= 0", value);
  }
  /// >= minimum (counts, iteration limits).
  FieldCheck& atLeast(const char* field, double value, double minimum)
  {
    std::ostringstream rule;
    rule << ">= " << minimum;
    return check(value >= minimum, field, rule.str(), value);
  }
  /// In [low, high] (open at low when low_open).
  FieldCheck& inRange(const char* field, double value, double low, double high, bool low_open = false)
  {
    std::ostringstream rule;
    rule << "in " << (low_open ? "(" : "[") << low << ", " << high << "]";
    return check((low_open ? value > low : value >= low) && value <= high, field, rule.str(), value);
  }
  /// A relation between fields; the message is used as it is, after the context.
  FieldCheck& require(bool ok, const std::string& message)
  {
    if (error_.empty() && !ok)
    {
      error_ = context_ + " " + message;
    }
    return *this;
  }
  /// The error of a nested struct's validate(), if none came before.
  FieldCheck& include(const std::string& nested_error)
  {
    if (error_.empty())
    {
      error_ = nested_error;
    }
    return *this;
  }

  /// Empty when every check passed.
  const std::string& error() const { return error_; }

private:
  FieldCheck& check(bool ok, const char* field, const std::string& rule, double value)
  {
    if (error_.empty() && !ok)
    {
      std::ostringstream message;
      message << context_ << " '" << field << "' must be " << rule << ", got " << value;
      error_ = message.str();
    }
    return *this;
  }

  std::string context_;
  std::string error_;
};

}  // namespace core
}  // namespace uav_mdp_nav
