#pragma once

#include <string>
#include <vector>

namespace uav_mdp_nav
{
namespace core
{
/// A hop that ended beyond r of s' without failing: the supervisor re-attached the drone to `state`, from where
/// the policy goes on (docs/mdp.md, "Outcomes").
struct MissOutcome
{
  int state = -1;
  double probability = 0.0;
};

/// One directed hop of the roadmap, as the Monte Carlo transition estimator measures it (paper Algorithm 1).
/// Its outcomes: arrive at `to` (success_probability), a miss re-attached to a state (misses), or FAIL (the rest).
struct TransitionEdge
{
  int to = -1;                       ///< the neighbour state s'
  double success_probability = 0.0;  ///< T(s, a, s') of Sec. II-A: the hop ends within r of s' without collision
  double nominal_time_s = 0.0;       ///< T(s, s') of eq. 11: noise-free traverse time, > 0
  std::vector<MissOutcome> misses;   ///< empty in the paper's model (every miss a failure)

  /// success_probability plus the misses': P(the flight goes on), <= 1.
  double continueProbability() const
  {
    double total = success_probability;
    for (const MissOutcome& miss : misses)
    {
      total += miss.probability;
    }
    return total;
  }
};

/// The planners' input: states 0..num_states-1 and their outgoing hops (adjacency lists). A plain struct so the
/// roadmap and transition estimator can fill it directly; validate() before use (every planner does).
struct TransitionGraph
{
  int num_states = 0;
  std::vector<std::vector<TransitionEdge>> out_edges;  ///< out_edges[s]: the hops from s

  TransitionGraph() = default;
  explicit TransitionGraph(int states) : num_states(states), out_edges(states > 0 ? states : 0) {}

  /// Appends the hop from -> to; throws std::invalid_argument naming the edge if `from` is not a state (the hop
  /// would have no list to go in). Values are checked by validate().
  void addEdge(int from, int to, double success_probability, double nominal_time_s,
               std::vector<MissOutcome> misses = {});

  /// Empty when valid, otherwise a message naming the first bad edge or field and its value. Rejects: a
  /// negative state count, adjacency lists not matching it, targets out of range, self-loops, duplicate hops,
  /// probabilities outside [0, 1] or NaN, times that are not finite and > 0, and misses into no state or whose
  /// probabilities with the success's exceed 1.
  std::string validate() const;

  /// Throws std::invalid_argument with validate()'s message when the graph is invalid.
  void throwIfInvalid() const;

  /// The largest nominal time over all hops (MaxT of eq. 11); 0 for a graph without hops.
  double maxNominalTime() const;

  /// The number of directed hops.
  int numEdges() const;

  /// The hop from -> to, or nullptr if there is none.
  const TransitionEdge* findEdge(int from, int to) const;
};

}  // namespace core
}  // namespace uav_mdp_nav
