#pragma once

// The roadmap MDP with the turn in place priced in. The executive turns the drone to face s' at every state before
// the hop (the Markov manoeuvre), so the time of going s -> s' depends on the heading it arrived at s with, i.e.
// on the state before s: not Markov in s. Its states here are (the state, the hop it arrived by), where it is
// Markov again: the hop p(s, s') is unchanged (it starts facing s' whatever came before), and T(s, s') gains the
// turn from the arrival heading (docs/mdp.md, "Turns in place"). The turn's and the final alignment's risks are
// priced into p, a hop's misses lead to a state "(k, heading unknown)" per re-attachment state k.
#include <functional>
#include <limits>
#include <vector>

#include "uav_mdp_nav/core/planning/mdp_model.h"
#include "uav_mdp_nav/core/planning/transition_graph.h"
#include "uav_mdp_nav/core/motion/turn_time.h"

namespace uav_mdp_nav
{
namespace core
{
/// A state's position (the heading of a hop is the direction between two of them).
struct PlanarPoint
{
  double x = 0.0;
  double y = 0.0;
};

/// What the derived graph prices besides the hops, per roadmap-graph state, the state the drone arrived from (-1:
/// unknown: the start or a re-attachment) and turn (rad, NaN: heading unknown): P(the turn in place succeeds) and,
/// at the goal, P(the final alignment succeeds). Empty functions: 1.
struct PhasePricing
{
  std::function<double(int from, int state, double turn_rad)> turn_success;
  std::function<double(int from, int state, double turn_rad)> final_align_success;
  /// The heading asked for at the goal; NaN: the last hop's (no final turn).
  double goal_heading_rad = std::numeric_limits<double>::quiet_NaN();
};

/// The derived graph: a state per hop u -> s into a non-goal s ("at s, facing away from u"), one for the start
/// (at the start, with the start heading), one for the goal (every arrival at it, terminal), and one "(k, heading
/// unknown)" per state k some hop's miss re-attaches to. From (u -> s) the hop s -> s' arrives at (s -> s') with
/// turn(s, delta) p(s, s') [* align(g, goal turn) into the goal], misses to (k, unknown) with turn(s, delta)
/// p_miss, and takes turn time + T(s, s') [+ the final turn's time into the goal]. From (k, unknown) the turn's
/// risk is the NaN turn's (the worst bin) and its time the half turn (the worst case); (g, unknown) has one hop,
/// the final alignment to the goal with the NaN turn's risk and the half turn's time.
struct ArrivalHeadingGraph
{
  static constexpr int kReattached = -2;  ///< arrived_from of a "(k, heading unknown)" state
  TransitionGraph graph;
  std::vector<int> state;         ///< the roadmap-graph state each derived state is at
  std::vector<int> arrived_from;  ///< the state it came from; -1 for the start and the goal, kReattached
  int start = -1;
  int goal = -1;
};

/// Builds it. positions[s]: state s's position; start_heading_rad: the heading at the start (NaN: unknown, the
/// first turn is free and its risk the worst bin). Throws std::invalid_argument when the sizes disagree, start or
/// goal is not a state, start == goal, or the graph is invalid.
ArrivalHeadingGraph buildArrivalHeadingGraph(const TransitionGraph& graph, const std::vector<PlanarPoint>& positions,
                                             int start, double start_heading_rad, int goal, const TurnTimeTable& turns,
                                             const PhasePricing& pricing = {});

/// The roadmap states the derived policy visits from the derived start, every hop succeeding (start ... goal).
/// Empty when it does not reach the goal or visits a roadmap state twice (a per-state policy cannot fly that).
std::vector<int> arrivalHeadingRoute(const ArrivalHeadingGraph& derived, const Policy& policy);

/// The derived policy a per-state roadmap policy flies: at every derived state at s, the hop to next[s] (the goal
/// after a re-attachment at it: the final alignment). What evaluating a flown policy with every outcome needs.
Policy inducedPolicy(const ArrivalHeadingGraph& derived, const Policy& next);

/// Turn in place at `via` between the hops from -> via and via -> to, s (the executive's manoeuvre).
double turnTimeAt(const std::vector<PlanarPoint>& positions, int from, int via, int to, const TurnTimeTable& turns);

}  // namespace core
}  // namespace uav_mdp_nav
