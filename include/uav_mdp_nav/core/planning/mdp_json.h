#pragma once

#include <ostream>

#include <nlohmann/json.hpp>

#include "uav_mdp_nav/core/planning/mdp_model.h"

namespace uav_mdp_nav
{
namespace core
{
/// The complete MDP as JSON (schema "uav_mdp_nav/mdp" version 1, documented in docs/mdp.md): every state
/// with FAIL named, every action with both outcomes (probability, reward), discount, terminal states, and the
/// reward's name and parameters.
nlohmann::json mdpToJson(const MdpModel& model);

/// Writes mdpToJson(model) to `out`, indented by `indent` spaces (-1: one line).
void writeMdpJson(const MdpModel& model, std::ostream& out, int indent = 2);

}  // namespace core
}  // namespace uav_mdp_nav
