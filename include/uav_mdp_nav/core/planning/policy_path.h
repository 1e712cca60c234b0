#pragma once

#include <functional>
#include <vector>

#include "uav_mdp_nav/core/planning/mdp_model.h"
#include "uav_mdp_nav/core/planning/transition_graph.h"

namespace uav_mdp_nav
{
namespace core
{
/// Why following a policy stopped.
enum class PathEnd
{
  ReachedGoal,    ///< the last state is the goal
  NoAction,       ///< the policy has no action (-1) at the last state
  RepeatedState,  ///< the next state is already on the path: the policy loops
};
const char* toString(PathEnd end);

/// A path of states and how it ended.
struct PolicyPath
{
  std::vector<int> states;  ///< from the start; with RepeatedState the repeated state is not appended again
  PathEnd end = PathEnd::NoAction;
};

/// Follows `policy` from `start` assuming every hop succeeds. Throws std::invalid_argument if start or goal are
/// not states of the policy.
PolicyPath followPolicy(const Policy& policy, int start, int goal);

/// Product of p over the path's hops (1 for a single state). Throws std::invalid_argument naming a missing hop.
double pathSuccessProbability(const TransitionGraph& graph, const std::vector<int>& path);

/// Sum of nominal times over the path's hops, s. Throws std::invalid_argument naming a missing hop.
double pathNominalTime(const TransitionGraph& graph, const std::vector<int>& path);

/// The expected discounted reward of flying `path` under the model's rewards, a failed hop ending the flight
/// (eq. 1 along one fixed path): sum over hops k of gamma^k * P(first k hops succeed) * p_k * R_k.
double pathExpectedValue(const MdpModel& model, const std::vector<int>& path);

/// The expected nominal time flown before the flight ends (at the goal or in a failed hop, whose time is not
/// counted, as R2 pays on success only): sum over hops k of P(hops 0..k succeed) * T_k. R2 trades this against
/// the success probability.
double pathExpectedSuccessfulTime(const TransitionGraph& graph, const std::vector<int>& path);

/// What following a policy promises from every state (the executive's feedback: predicted success, time left).
struct PolicyOutcomes
{
  /// P(reach the goal) from each state following the policy over every outcome of its hops: arrive, a miss
  /// re-attached to a state from where the policy goes on, or FAIL (1 at the goal; 0 where the policy has no
  /// action or loops). Without misses: the product of the hops' p along the policy's path.
  std::vector<double> success_probability;
  /// E[time to the goal | it is reached], s (0 at the goal; +inf where it never is): the hops' times plus, with a
  /// turn-time function, the turns in place between hops that arrived (not the first one, whose heading is the
  /// drone's, nor one after a miss, whose heading it does not know). Without misses: the path's time.
  std::vector<double> time_to_goal_s;
};

/// The turn in place at `via` between the hops from -> via and via -> to, s.
using TurnTimeFn = std::function<double(int from, int via, int to)>;

/// PolicyOutcomes for every state of `graph` (policy.size() must equal graph.num_states), by sweeps in
/// successors-first order to 1e-13 (one exact sweep without misses); a loop of the policy is worth 0, not followed
/// forever.
/// Throws std::invalid_argument when the sizes differ, the goal is not a state, or a policy hop is not an edge.
PolicyOutcomes policyOutcomes(const TransitionGraph& graph, const Policy& policy, int goal,
                              const TurnTimeFn& turn_time_s = {});

}  // namespace core
}  // namespace uav_mdp_nav
