#include "uav_mdp_nav/core/planning/mdp_json.h"

#include <string>

namespace uav_mdp_nav
{
namespace core
{
nlohmann::json mdpToJson(const MdpModel& model)
{
  const int fail = model.failState();
  const MdpParams& params = model.params();

  nlohmann::json reward = {{"name", toString(params.reward)}, {"max_nominal_time_s", model.maxNominalTime()}};
  if (params.reward == RewardKind::R2TimePenalized)
  {
    reward["time_weight"] = params.time_weight;
  }
  if (params.reward == RewardKind::R2TimeDiscounted)
  {
    reward["time_half_life_s"] = params.time_half_life_s;
  }

  nlohmann::json states = nlohmann::json::array();
  for (int state = 0; state < model.numStates(); ++state)
  {
    nlohmann::json actions = nlohmann::json::array();
    for (const MdpModel::Action& action : model.actions(state))
    {
      nlohmann::json outcomes = nlohmann::json::array();
      outcomes.push_back({{"state", action.next_state},
                          {"probability", action.success_probability},
                          {"reward", action.success_reward}});
      double fail_probability = 1.0 - action.success_probability;
      for (const MdpModel::Miss& miss : action.misses)
      {
        outcomes.push_back({{"state", miss.next_state}, {"probability", miss.probability}, {"reward", miss.reward}});
        fail_probability -= miss.probability;
      }
      outcomes.push_back({{"state", fail}, {"probability", fail_probability}, {"reward", 0.0}});
      actions.push_back({
          {"name", "go_to_" + std::to_string(action.next_state)},
          {"target", action.next_state},
          {"nominal_time_s", action.nominal_time_s},
          {"discount", action.discount},
          {"outcomes", outcomes},
      });
    }
    states.push_back({{"id", state},
                      {"name", "s" + std::to_string(state)},
                      {"terminal", state == model.goal()},
                      {"goal_reachable", model.goalReachable(state)},
                      {"actions", actions}});
  }
  states.push_back({{"id", fail},
                    {"name", "FAIL"},
                    {"terminal", true},
                    {"goal_reachable", false},
                    {"actions", nlohmann::json::array()}});

  return {{"schema", "uav_mdp_nav/mdp"},
          {"version", 1},
          {"num_states", model.numStates() + 1},
          {"goal", model.goal()},
          {"fail_state", fail},
          {"terminal_states", {model.goal(), fail}},
          {"terminal_value", 0.0},
          {"discount", params.discount},
          {"reward", reward},
          {"states", states}};
}

void writeMdpJson(const MdpModel& model, std::ostream& out, int indent)
{
  out << mdpToJson(model).dump(indent) << '\n';
}

}  // namespace core
}  // namespace uav_mdp_nav
