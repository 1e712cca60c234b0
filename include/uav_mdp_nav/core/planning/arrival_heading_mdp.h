#pragma once

// The roadmap MDP with the turn in place priced in. The executive turns the drone to face s' at every state before
// the hop (the Markov manoeuvre), so the time of going s -> s' depends on the heading it arrived at s with, i.e.
// on the state before s: not Markov in s. Its states here are (the state, the hop it arrived by), where it is
// Markov again: the hop p(s, s') is unchanged (it starts facing s' whatever came before), and T(s, s') gains the
// turn from the arrival heading (docs/mdp.md, "Turns in place").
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

/// The derived graph: a state per hop u -> s into a non-goal s ("at s, facing away from u"), one for the start
/// (at the start, with the start heading) and one for the goal (every arrival at it, terminal). Its hops are
/// the roadmap's: from (u -> s) the hop s -> s' with p(s, s') and time turn(u -> s, s -> s') + T(s, s').
struct ArrivalHeadingGraph
{
  TransitionGraph graph;
  std::vector<int> state;         ///< the roadmap-graph state each derived state is at
  std::vector<int> arrived_from;  ///< the state it came from; -1 for the start and the goal
  int start = -1;
  int goal = -1;
};

/// Builds it. positions[s]: state s's position; start_heading_rad: the heading at the start (NaN: unknown, the
/// first turn is free). Throws std::invalid_argument when the sizes disagree, start or goal is not a state,
/// start == goal, or the graph is invalid.
ArrivalHeadingGraph buildArrivalHeadingGraph(const TransitionGraph& graph, const std::vector<PlanarPoint>& positions,
                                             int start, double start_heading_rad, int goal, const TurnTimeTable& turns);

/// The roadmap states the derived policy visits from the derived start, every hop succeeding (start ... goal).
/// Empty when it does not reach the goal or visits a roadmap state twice (a per-state policy cannot fly that).
std::vector<int> arrivalHeadingRoute(const ArrivalHeadingGraph& derived, const Policy& policy);

/// Turn in place at `via` between the hops from -> via and via -> to, s (the executive's manoeuvre).
double turnTimeAt(const std::vector<PlanarPoint>& positions, int from, int via, int to, const TurnTimeTable& turns);

}  // namespace core
}  // namespace uav_mdp_nav
