#include "uav_mdp_nav/core/planning/mdp_model.h"

#include <algorithm>
#include <cmath>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "uav_mdp_nav/core/common/field_check.h"

namespace uav_mdp_nav
{
namespace core
{
const char* toString(RewardKind kind)
{
  switch (kind)
  {
    case RewardKind::R1GoalReached:
      return "R1_goal_reached";
    case RewardKind::R2TimeDiscounted:
      return "R2_time_discounted";
    case RewardKind::R2TimePenalized:
      return "R2_time_penalized";
    case RewardKind::Eq10LiteralPerHop:
      return "eq10_literal_per_hop";
    case RewardKind::Eq11LiteralPerHop:
      return "eq11_literal_per_hop";
  }
  return "unknown";
}

std::string MdpParams::validate() const
{
  return FieldCheck("mdp")
      .inRange("discount", discount, 0.0, 1.0, /*low_open=*/true)
      .nonNegative("time_weight", time_weight)
      .nonNegative("max_time_s", max_time_s)
      .positive("time_half_life_s", time_half_life_s)
      .error();
}

MdpModel::MdpModel(const TransitionGraph& graph, int goal, const MdpParams& params)
  : num_states_(graph.num_states),
    goal_(goal),
    params_(params),
    max_nominal_time_s_(params.max_time_s > 0.0 ? params.max_time_s : graph.maxNominalTime())
{
  graph.throwIfInvalid();
  const std::string params_error = params.validate();
  if (!params_error.empty())
  {
    throw std::invalid_argument(params_error);
  }
  if (goal < 0 || goal >= num_states_)
  {
    std::ostringstream error;
    error << "mdp 'goal' state " << goal << " is not in [0, " << num_states_ << ")";
    throw std::invalid_argument(error.str());
  }

  actions_.resize(num_states_);
  for (int state = 0; state < num_states_; ++state)
  {
    if (state == goal_)
    {
      continue;  // terminal: no actions
    }
    for (const TransitionEdge& edge : graph.out_edges[state])
    {
      std::vector<Miss> misses;
      for (const MissOutcome& miss : edge.misses)
      {
        misses.push_back({miss.state, miss.probability, missReward(miss.state, edge.nominal_time_s)});
      }
      actions_[state].push_back({edge.to, edge.success_probability, edge.nominal_time_s,
                                 successReward(edge.to, edge.nominal_time_s), actionDiscount(edge.nominal_time_s),
                                 std::move(misses)});
    }
    std::sort(actions_[state].begin(), actions_[state].end(),
              [](const Action& a, const Action& b) { return a.next_state < b.next_state; });
  }

  // Backward search from the goal over hops with p > 0.
  std::vector<std::vector<int>> predecessors(num_states_);
  for (int state = 0; state < num_states_; ++state)
  {
    for (const Action& action : actions_[state])
    {
      if (action.success_probability > 0.0)
      {
        predecessors[action.next_state].push_back(state);
      }
      for (const Miss& miss : action.misses)
      {
        if (miss.probability > 0.0)
        {
          predecessors[miss.next_state].push_back(state);
        }
      }
    }
  }
  goal_reachable_.assign(num_states_, 0);
  std::vector<int> frontier{goal_};
  goal_reachable_[goal_] = 1;
  while (!frontier.empty())
  {
    const int state = frontier.back();
    frontier.pop_back();
    for (int predecessor : predecessors[state])
    {
      if (!goal_reachable_[predecessor])
      {
        goal_reachable_[predecessor] = 1;
        frontier.push_back(predecessor);
      }
    }
  }
}

double MdpModel::successReward(int next_state, double nominal_time_s) const
{
  const double at_goal = next_state == goal_ ? 1.0 : 0.0;
  switch (params_.reward)
  {
    case RewardKind::R1GoalReached:
      return at_goal;  // eq. 10, paid only on arrival
    case RewardKind::R2TimeDiscounted:
      return at_goal * actionDiscount(nominal_time_s) / params_.discount;  // 1, discounted by the hop's own time
    case RewardKind::R2TimePenalized:
      // eq. 11 as a cost: MaxT - T orders hops the same way, but a cost per hop is what keeps loops from paying.
      return at_goal - params_.time_weight * nominal_time_s / max_nominal_time_s_;
    case RewardKind::Eq10LiteralPerHop:
      return 1.0;  // eq. 10 literally
    case RewardKind::Eq11LiteralPerHop:
      return max_nominal_time_s_ - nominal_time_s;  // eq. 11 literally
  }
  return 0.0;
}

double MdpModel::missReward(int next_state, double nominal_time_s) const
{
  // A miss re-attached to the goal arrives there too: the rewards paid on arrival only are paid; the per-hop
  // literal readings pay on the success outcome alone.
  const bool arrival_reward =
      params_.reward == RewardKind::R1GoalReached || params_.reward == RewardKind::R2TimeDiscounted;
  return arrival_reward && next_state == goal_ ? successReward(next_state, nominal_time_s) : 0.0;
}

double MdpModel::actionDiscount(double nominal_time_s) const
{
  if (params_.reward != RewardKind::R2TimeDiscounted)
  {
    return params_.discount;
  }
  return params_.discount * std::exp(-std::log(2.0) / params_.time_half_life_s * nominal_time_s);
}

int MdpModel::actionIndex(int state, int next_state) const
{
  if (state < 0 || state >= num_states_)
  {
    return -1;
  }
  const auto& list = actions_[state];
  for (int index = 0; index < static_cast<int>(list.size()); ++index)
  {
    if (list[index].next_state == next_state)
    {
      return index;
    }
  }
  return -1;
}

MostProbablePaths mostProbablePaths(const MdpModel& model)
{
  const int n = model.numStates();
  struct Hop
  {
    int from;
    double probability;
  };
  std::vector<std::vector<Hop>> reversed(n);
  for (int state = 0; state < n; ++state)
  {
    for (const MdpModel::Action& action : model.actions(state))
    {
      if (action.success_probability > 0.0)
      {
        reversed[action.next_state].push_back({state, action.success_probability});
      }
    }
  }

  MostProbablePaths paths;
  paths.probability.assign(n, 0.0);
  paths.next_state.assign(n, -1);
  std::vector<char> settled(n, 0);
  // Max-product Dijkstra: p <= 1, so a product never grows along a path (the -log p weights are >= 0).
  using Entry = std::pair<double, int>;  // (probability, state): highest probability, then lowest id, first
  auto worse = [](const Entry& a, const Entry& b)
  { return a.first < b.first || (a.first == b.first && a.second > b.second); };
  std::priority_queue<Entry, std::vector<Entry>, decltype(worse)> open(worse);
  paths.probability[model.goal()] = 1.0;
  open.push({1.0, model.goal()});
  while (!open.empty())
  {
    const auto [probability, state] = open.top();
    open.pop();
    if (settled[state])
    {
      continue;
    }
    settled[state] = 1;
    for (const Hop& hop : reversed[state])
    {
      const double candidate = hop.probability * probability;
      if (!settled[hop.from] && candidate > paths.probability[hop.from])
      {
        paths.probability[hop.from] = candidate;
        paths.next_state[hop.from] = state;
        open.push({candidate, hop.from});
      }
    }
  }
  return paths;
}

}  // namespace core
}  // namespace uav_mdp_nav
