#pragma once

#include <string>
#include <vector>

#include "uav_mdp_nav/core/planning/transition_graph.h"

namespace uav_mdp_nav
{
namespace core
{
/// The reward paid on a hop's success outcome (docs/mdp.md explains each).
enum class RewardKind
{
  R1GoalReached,  ///< eq. 10 as we read it: 1 on arriving at the goal, else 0. gamma = 1: V = P(reach goal)
  /// R2, the planner's: 1 on arriving at the goal, every hop discounting what follows by exp(-lambda T(s,s')),
  /// lambda = ln 2 / time_half_life_s. V = E[success * exp(-lambda T)] > 0 wherever the goal is reachable.
  R2TimeDiscounted,
  R2TimePenalized,    ///< eq. 11 as a cost: [s' = g] - time_weight * T(s,s') / MaxT (R1's tie-break; can be < 0)
  Eq10LiteralPerHop,  ///< eq. 10 read literally: 1 on every hop. Circling pays; kept to show it (not for planning)
  Eq11LiteralPerHop,  ///< eq. 11 read literally: MaxT - T(s,s') on every hop. Circling pays too
};
const char* toString(RewardKind kind);

/// The MDP's parameters. Defaults are the ones we plan with.
struct MdpParams
{
  RewardKind reward = RewardKind::R2TimeDiscounted;
  double time_weight = 0.5;  ///< R2TimePenalized only: >= 0; 0 gives R1
  /// R2TimeDiscounted only, s, > 0: a route this much slower is worth half as much (lambda = ln 2 / this).
  double time_half_life_s = 240.0;
  double discount = 1.0;  ///< gamma of eq. 1, in (0, 1]
  /// MaxT of eq. 11 (R2's time normalizer), s, >= 0; 0: the graph's largest hop time. Set it to solve a derived
  /// graph (arrival_heading_mdp.h, whose hop times include turns) with the roadmap's own MaxT.
  double max_time_s = 0.0;
  /// Empty when valid, otherwise a message naming the bad field and its value.
  std::string validate() const;
};

/// The exact MDP of docs/mdp.md over a transition graph: states 0..N-1 and FAIL (= N); the goal and FAIL are
/// terminal with value 0; at s != g the action "go to s'" (one per hop) reaches s' with p(s,s') and earns the
/// success reward, re-attaches to the state of each miss with its probability (earning the goal's reward if that
/// is the goal), or reaches FAIL with the rest and earns 0.
class MdpModel
{
public:
  /// A miss outcome of an action: the state it re-attaches to, with its probability and reward.
  struct Miss
  {
    int next_state;
    double probability;
    double reward;
  };
  /// One action "go to next_state"; actions of a state are sorted by next_state (the tie-break order).
  struct Action
  {
    int next_state;
    double success_probability;
    double nominal_time_s;
    double success_reward;
    double discount;  ///< what the value after the hop is multiplied by: gamma (R2TimeDiscounted: * exp(-lambda T))
    std::vector<Miss> misses;
  };

  /// Builds the model; throws std::invalid_argument naming the bad edge, field or goal.
  MdpModel(const TransitionGraph& graph, int goal, const MdpParams& params);

  int numStates() const { return num_states_; }  ///< graph states; FAIL is not counted
  int failState() const { return num_states_; }  ///< the id of the absorbing FAIL state
  int goal() const { return goal_; }
  const MdpParams& params() const { return params_; }
  double maxNominalTime() const { return max_nominal_time_s_; }

  /// The actions at s (empty at the goal, which is terminal).
  const std::vector<Action>& actions(int state) const { return actions_[state]; }

  /// True when some path of hops with p > 0 leads from s to the goal (the goal itself included). Solvers give
  /// the other states no action (-1) and value 0.
  bool goalReachable(int state) const { return goal_reachable_[state] != 0; }

  /// Expected return of taking `action` and then collecting `value` (eq. 1's sum): FAIL and its reward are 0, so
  /// Q = p (R + d V(s')) + sum over misses of p_m (R_m + d V(m)). A zero-probability outcome is worth 0 whatever
  /// the value after it is (even infinite).
  double actionValue(const Action& action, const std::vector<double>& value) const
  {
    double q = action.success_probability > 0.0
                   ? action.success_probability * (action.success_reward + action.discount * value[action.next_state])
                   : 0.0;
    for (const Miss& miss : action.misses)
    {
      q += miss.probability > 0.0 ? miss.probability * (miss.reward + action.discount * value[miss.next_state]) : 0.0;
    }
    return q;
  }

  /// Index of the action of `state` that goes to `next_state`, or -1.
  int actionIndex(int state, int next_state) const;

private:
  double successReward(int next_state, double nominal_time_s) const;
  double missReward(int next_state, double nominal_time_s) const;
  double actionDiscount(double nominal_time_s) const;

  int num_states_;
  int goal_;
  MdpParams params_;
  double max_nominal_time_s_;
  std::vector<std::vector<Action>> actions_;
  std::vector<char> goal_reachable_;
};

/// The policy type shared by the solvers: policy[s] is the neighbour s goes to, -1 for no action.
using Policy = std::vector<int>;

/// The result of a solver.
struct MdpSolution
{
  std::vector<double> value;  ///< V(s) of eq. 1; 0 at the goal and where the goal is unreachable
  Policy policy;              ///< eq. 2: the neighbour to go to; -1 at the goal and where the goal is unreachable
  int iterations = 0;         ///< policy improvements (policy iteration) or sweeps (value iteration)
  bool converged = false;     ///< false when the iteration guard stopped the solver
};

/// The tree of most probable paths to the goal: Dijkstra from the goal over reversed hops with p > 0, on the
/// product of p (the same order as the sum of -log p). probability[s] is the largest product of p over paths
/// s -> goal (0 if none), next_state[s] the first hop of one such path (-1 at the goal and where none exists).
/// Deterministic: states settle in order of (probability, lower id first) and a hop replaces one only if better.
struct MostProbablePaths
{
  std::vector<double> probability;
  Policy next_state;
};
MostProbablePaths mostProbablePaths(const MdpModel& model);

}  // namespace core
}  // namespace uav_mdp_nav
