#include "uav_mdp_nav/core/planning/planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <queue>
#include <sstream>
#include <utility>

#include "uav_mdp_nav/core/planning/astar.h"
#include "uav_mdp_nav/core/planning/policy_path.h"

namespace uav_mdp_nav
{
namespace core
{
namespace
{
double secondsSince(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// Least nominal time to the goal from every state and the first hop of it (Dijkstra from the goal over reversed
/// hops): A*'s answer for every start at once, so A* has a whole policy to report like the MDPs.
void leastTimeTree(const TransitionGraph& graph, int goal, std::vector<double>* time_to_goal, Policy* next)
{
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<std::pair<int, double>>> incoming(graph.num_states);
  for (int s = 0; s < graph.num_states; ++s)
  {
    for (const TransitionEdge& edge : graph.out_edges[s])
    {
      incoming[edge.to].push_back({s, edge.nominal_time_s});
    }
  }
  time_to_goal->assign(graph.num_states, inf);
  next->assign(graph.num_states, -1);
  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  (*time_to_goal)[goal] = 0.0;
  open.push({0.0, goal});
  while (!open.empty())
  {
    const auto [time, state] = open.top();
    open.pop();
    if (time > (*time_to_goal)[state])
    {
      continue;
    }
    for (const auto& [from, hop_time] : incoming[state])
    {
      if (time + hop_time < (*time_to_goal)[from])
      {
        (*time_to_goal)[from] = time + hop_time;
        (*next)[from] = state;
        open.push({time + hop_time, from});
      }
    }
  }
}
}  // namespace

const char* toString(PlanningAlgorithm algorithm)
{
  switch (algorithm)
  {
    case PlanningAlgorithm::Astar:
      return "astar";
    case PlanningAlgorithm::MdpR1:
      return "mdp_r1";
    case PlanningAlgorithm::MdpR2:
      return "mdp_r2";
  }
  return "unknown";
}

bool parsePlanningAlgorithm(const std::string& text, PlanningAlgorithm* algorithm)
{
  for (PlanningAlgorithm candidate : {PlanningAlgorithm::Astar, PlanningAlgorithm::MdpR1, PlanningAlgorithm::MdpR2})
  {
    if (text == toString(candidate))
    {
      *algorithm = candidate;
      return true;
    }
  }
  return false;
}

std::string PlannerParams::validate() const
{
  std::ostringstream error;
  const std::string field_error = checkFields("planner", *this).error();
  if (!field_error.empty())
  {
    return field_error;
  }
  if (!(std::isfinite(max_linear_speed_mps) && max_linear_speed_mps > 0.0))
  {
    error << "planner 'max_linear_speed_mps' must be finite and > 0, got " << max_linear_speed_mps;
  }
  else if (!(std::isfinite(control_dt_s) && control_dt_s > 0.0))
  {
    error << "planner 'control_dt_s' must be finite and > 0, got " << control_dt_s;
  }
  if (!error.str().empty())
  {
    return error.str();
  }
  const std::string controller_error = controller.validate();
  return controller_error.empty() ? policy_iteration.validate() : controller_error;
}

namespace
{
const PlannerParams& validated(const PlannerParams& params)
{
  const std::string error = params.validate();
  if (!error.empty())
  {
    throw std::invalid_argument(error);
  }
  return params;
}
}  // namespace

Planner::Planner(const Roadmap& roadmap, const std::vector<HopEstimate>& estimates, const PlannerParams& params,
                 const PhaseRisks& risks)
  : roadmap_(roadmap),
    estimates_(estimates),
    params_(validated(params)),
    risks_(risks),
    graph_(buildTransitionGraph(roadmap, estimates)),
    turns_(params.controller, params.control_dt_s)
{
  for (int s = 0; s < graph_.index.size(); ++s)
  {
    const RoadmapNode& node = roadmap_.node(graph_.index.idOf(s));
    positions_.push_back({node.x, node.y});
  }
}

TransitionGraph Planner::unknownHeadingGraph(int goal, double goal_heading_rad) const
{
  TransitionGraph priced = graph_.graph;
  for (int s = 0; s < priced.num_states; ++s)
  {
    const double turn_p = risks_.turn.successProbability(graph_.index.idOf(s), std::nan(""));
    for (TransitionEdge& edge : priced.out_edges[s])
    {
      edge.success_probability *= turn_p;
      for (MissOutcome& miss : edge.misses)
      {
        miss.probability *= turn_p;
      }
      if (edge.to == goal)
      {
        const double hop_heading =
            std::atan2(positions_[goal].y - positions_[s].y, positions_[goal].x - positions_[s].x);
        const double goal_turn_rad =
            std::isnan(goal_heading_rad) ? 0.0 : std::remainder(goal_heading_rad - hop_heading, 2.0 * M_PI);
        edge.success_probability *=
            risks_.finalAlignSuccess(graph_.index.idOf(s), graph_.index.idOf(goal), goal_turn_rad);
      }
    }
  }
  return priced;
}

ArrivalHeadingGraph Planner::arrivalHeadingGraph(int start, int goal, double start_heading_rad,
                                                 double goal_heading_rad) const
{
  PhasePricing pricing;
  // By roadmap id; the incoming hop's own cells where the estimate has them (PhaseRisks::turnSuccess).
  const auto id = [this](int index) { return index >= 0 ? graph_.index.idOf(index) : -1; };
  pricing.turn_success = [this, id](int from, int state, double turn_rad)
  { return risks_.turnSuccess(id(from), id(state), turn_rad); };
  pricing.final_align_success = [this, id](int from, int state, double turn_rad)
  { return risks_.finalAlignSuccess(id(from), id(state), turn_rad); };
  pricing.goal_heading_rad = goal_heading_rad;
  return buildArrivalHeadingGraph(graph_.graph, positions_, start, start_heading_rad, goal, turns_, pricing);
}

double Planner::heuristicTime(int from_id, int goal_id) const
{
  const RoadmapNode& from = roadmap_.node(from_id);
  const RoadmapNode& goal = roadmap_.node(goal_id);
  return std::hypot(goal.x - from.x, goal.y - from.y) / params_.max_linear_speed_mps;
}

int Planner::indexOrThrow(int id, const char* role) const
{
  const int index = graph_.index.indexOf(id);
  if (index < 0)
  {
    throw PlanningError(std::string(role) + " state " + std::to_string(id) + " is not a state of the roadmap");
  }
  return index;
}

PlanResult Planner::plan(int start_id, int goal_id, PlanningAlgorithm algorithm, double start_heading_rad,
                         double goal_heading_rad) const
{
  const int start = indexOrThrow(start_id, "start");
  const int goal = indexOrThrow(goal_id, "goal");
  if (std::isinf(start_heading_rad))
  {
    throw PlanningError("start heading must be finite (or NaN: unknown), got " + std::to_string(start_heading_rad));
  }
  if (std::isinf(goal_heading_rad))
  {
    throw PlanningError("goal heading must be finite (or NaN: the last hop's), got " +
                        std::to_string(goal_heading_rad));
  }
  const auto clock = std::chrono::steady_clock::now();
  PlanResult result = algorithm == PlanningAlgorithm::Astar
                          ? planAstar(start, goal, start_heading_rad, goal_heading_rad)
                          : planMdp(start, goal, algorithm, start_heading_rad, goal_heading_rad);
  result.solve_time_s = secondsSince(clock);
  result.algorithm = algorithm;
  result.start_id = start_id;
  result.goal_id = goal_id;
  return result;
}

PlanResult Planner::planAstar(int start, int goal, double start_heading_rad, double goal_heading_rad) const
{
  const int goal_id = graph_.index.idOf(goal);
  const auto heuristic = [this, goal_id](int state) { return heuristicTime(graph_.index.idOf(state), goal_id); };
  const AstarResult astar = astarShortestTime(graph_.graph, start, goal, heuristic);
  if (!astar.found)
  {
    throw PlanningError("goal state " + std::to_string(goal_id) + " is unreachable from start state " +
                        std::to_string(graph_.index.idOf(start)) + " (no roadmap path)");
  }
  PlanResult result;
  std::vector<int> route = astar.path;
  result.value_at_start = astar.nominal_time_s;
  result.iterations = astar.expanded_states;
  std::unique_ptr<ArrivalHeadingGraph> derived;
  if (params_.price_turns && start != goal)
  {
    // The same clock as the MDPs: the least hop + turn (+ final turn) time, on the arrival-heading graph. Turns
    // add time >= 0, so the Euclidean bound stays admissible.
    derived =
        std::make_unique<ArrivalHeadingGraph>(arrivalHeadingGraph(start, goal, start_heading_rad, goal_heading_rad));
    const ArrivalHeadingGraph& d = *derived;
    const AstarResult timed =
        astarShortestTime(d.graph, d.start, d.goal, [&d, &heuristic](int state) { return heuristic(d.state[state]); });
    std::vector<int> timed_route;
    std::vector<char> visited(graph_.index.size(), 0);
    for (int state : timed.path)
    {
      timed_route.push_back(d.state[state]);
      if (visited[d.state[state]])
      {
        timed_route.clear();  // a turn-avoiding loop through a state: a per-state policy cannot fly it
        break;
      }
      visited[d.state[state]] = 1;
    }
    if (!timed_route.empty())
    {
      route = timed_route;
      result.value_at_start = timed.nominal_time_s;
      result.iterations += timed.expanded_states;
    }
    else
    {
      result.message = "the least hop + turn time route revisits a state; flying the least hop time route";
    }
  }
  std::vector<double> time_to_goal;
  Policy next;
  leastTimeTree(graph_.graph, goal, &time_to_goal, &next);
  for (std::size_t k = 0; k + 1 < route.size(); ++k)  // ties and turns: the tree may differ; the route wins
  {
    next[route[k]] = route[k + 1];
  }
  const TransitionGraph priced = unknownHeadingGraph(goal, goal_heading_rad);
  fillPolicy(priced, next, goal, time_to_goal, &result);
  fillPath(route, start_heading_rad, &result);
  fillPrediction(next, start, route, derived.get(), &result);
  return result;
}

Planner Planner::withHopOverrides(const std::vector<HopOverride>& overrides) const
{
  Planner overridden = *this;
  for (const HopOverride& hop : overrides)
  {
    const std::string name = "hop override " + std::to_string(hop.from) + "->" + std::to_string(hop.to);
    if (!(hop.probability >= 0.0 && hop.probability <= 1.0))
    {
      throw std::invalid_argument(name + ": probability must be in [0, 1], got " + std::to_string(hop.probability));
    }
    const int from = graph_.index.indexOf(hop.from);
    const int to = graph_.index.indexOf(hop.to);
    TransitionEdge* edge = nullptr;
    if (from >= 0 && to >= 0)
    {
      for (TransitionEdge& candidate : overridden.graph_.graph.out_edges[from])
      {
        if (candidate.to == to)
        {
          edge = &candidate;
          break;
        }
      }
    }
    if (edge == nullptr)
    {
      throw std::invalid_argument(name + ": not an estimated hop of the roadmap");
    }
    // The misses keep their ratio to the arrivals; what the override takes away fails.
    double miss_scale = edge->success_probability > 0.0 ? hop.probability / edge->success_probability : 1.0;
    double missed = 0.0;
    for (const MissOutcome& miss : edge->misses)
    {
      missed += miss.probability;
    }
    if (missed > 0.0 && hop.probability + miss_scale * missed > 1.0)
    {
      miss_scale = (1.0 - hop.probability) / missed;
    }
    edge->success_probability = hop.probability;
    for (MissOutcome& miss : edge->misses)
    {
      miss.probability *= miss_scale;
    }
    for (HopEstimate& estimate : overridden.estimates_)
    {
      if (estimate.from == hop.from && estimate.to == hop.to)
      {
        estimate.probability = hop.probability;
      }
    }
  }
  return overridden;
}

MdpModel Planner::mdpModel(int goal_id, PlanningAlgorithm algorithm) const
{
  if (algorithm == PlanningAlgorithm::Astar)
  {
    throw std::invalid_argument("A* has no MDP: ask for mdp_r1 or mdp_r2");
  }
  const int goal = indexOrThrow(goal_id, "goal");
  return MdpModel(unknownHeadingGraph(goal, std::nan("")), goal, mdpParams(algorithm));
}

MdpParams Planner::mdpParams(PlanningAlgorithm algorithm) const
{
  MdpParams mdp;
  mdp.reward = algorithm == PlanningAlgorithm::MdpR1 ? RewardKind::R1GoalReached : RewardKind::R2TimeDiscounted;
  mdp.time_half_life_s = params_.time_half_life_s;
  return mdp;
}

MdpSolution Planner::solve(const TransitionGraph& graph, int goal, PlanningAlgorithm algorithm) const
{
  if (algorithm == PlanningAlgorithm::MdpR1)
  {
    return solveSafestThenFastest(graph, goal, params_.policy_iteration);
  }
  return solvePolicyIteration(MdpModel(graph, goal, mdpParams(algorithm)), params_.policy_iteration);
}

PlanResult Planner::planMdp(int start, int goal, PlanningAlgorithm algorithm, double start_heading_rad,
                            double goal_heading_rad) const
{
  if (!MdpModel(graph_.graph, goal, mdpParams(PlanningAlgorithm::MdpR1)).goalReachable(start))
  {
    throw PlanningError("goal state " + std::to_string(graph_.index.idOf(goal)) + " is unreachable from start state " +
                        std::to_string(graph_.index.idOf(start)) + " (no path of hops with success probability > 0)");
  }
  // Every state's policy on the roadmap graph, heading unknown (what is flown after a miss); then, with turns
  // priced, the start's route from the arrival-heading MDP overrides it on the route's states.
  const TransitionGraph priced_graph = unknownHeadingGraph(goal, goal_heading_rad);
  MdpSolution solution = solve(priced_graph, goal, algorithm);
  PlanResult result;
  result.iterations = solution.iterations;
  result.value_at_start = solution.value[start];
  std::vector<int> route;
  std::unique_ptr<ArrivalHeadingGraph> derived;
  if (params_.price_turns && start != goal)
  {
    derived =
        std::make_unique<ArrivalHeadingGraph>(arrivalHeadingGraph(start, goal, start_heading_rad, goal_heading_rad));
    const MdpSolution priced = solve(derived->graph, derived->goal, algorithm);
    result.iterations += priced.iterations;
    result.value_at_start = priced.value[derived->start];
    route = arrivalHeadingRoute(*derived, priced.policy);
    for (int d = derived->start; !route.empty() && d != derived->goal; d = priced.policy[d])
    {
      solution.policy[derived->state[d]] = derived->state[priced.policy[d]];
      solution.value[derived->state[d]] = priced.value[d];
    }
    if (route.empty())
    {
      // Only if the arrival-heading policy revisits a state (never seen): fly the roadmap graph's policy instead.
      result.message = "the turn-priced route revisits a state; flying the hop-time policy";
      result.value_at_start = solution.value[start];
    }
  }
  const PolicyPath path = followPolicy(solution.policy, start, goal);
  if (path.end != PathEnd::ReachedGoal)
  {
    // Proven not to happen without misses (docs/mdp.md); with them a policy may count on a miss to get on.
    result.message = std::string("the policy's path from start state ") + std::to_string(graph_.index.idOf(start)) +
                     " does not reach the goal when every hop arrives (" + toString(path.end) +
                     "): it counts on re-attachments";
  }
  fillPolicy(priced_graph, solution.policy, goal, solution.value, &result);
  fillPath(path.states, start_heading_rad, &result);
  fillPrediction(solution.policy, start, route.empty() ? path.states : route, derived.get(), &result);
  return result;
}

void Planner::fillPolicy(const TransitionGraph& graph, const Policy& policy, int goal,
                         const std::vector<double>& values, PlanResult* result) const
{
  TurnTimeFn turn_time_s;
  if (params_.price_turns)
  {
    turn_time_s = [this](int from, int via, int to) { return turnTimeAt(positions_, from, via, to, turns_); };
  }
  const PolicyOutcomes outcomes = policyOutcomes(graph, policy, goal, turn_time_s);
  for (int s = 0; s < graph_.index.size(); ++s)
  {
    result->policy_states.push_back(graph_.index.idOf(s));
    result->policy_next.push_back(policy[s] < 0 ? -1 : graph_.index.idOf(policy[s]));
    result->policy_values.push_back(values[s]);
  }
  result->policy_success_probability = outcomes.success_probability;
  result->policy_time_to_goal_s = outcomes.time_to_goal_s;

  const int n = graph_.index.size();
  const double half_turn_s = turns_.seconds(0.0, M_PI);
  result->policy_hop_time_s.assign(n, std::numeric_limits<double>::quiet_NaN());
  result->policy_turn_time_s.assign(n, std::numeric_limits<double>::quiet_NaN());
  result->policy_hop_probability.assign(n, std::numeric_limits<double>::quiet_NaN());
  std::vector<bool> entered(n, false);
  for (int s = 0; s < n; ++s)
  {
    if (policy[s] < 0)
    {
      continue;
    }
    result->policy_hop_time_s[s] = graph_.graph.findEdge(s, policy[s])->nominal_time_s;
    result->policy_hop_probability[s] = graph_.graph.findEdge(s, policy[s])->success_probability;
    const int via = policy[s];
    if (policy[via] >= 0)  // the turn at `via` after arriving from s
    {
      const double turn_s = turnTimeAt(positions_, s, via, policy[via], turns_);
      result->policy_turn_time_s[via] = entered[via] ? std::max(result->policy_turn_time_s[via], turn_s) : turn_s;
      entered[via] = true;
    }
  }
  for (int s = 0; s < n; ++s)
  {
    if (policy[s] >= 0 && !entered[s])
    {
      result->policy_turn_time_s[s] = half_turn_s;
    }
  }
}

void Planner::fillPrediction(const Policy& policy, int start, const std::vector<int>& route,
                             const ArrivalHeadingGraph* derived, PlanResult* result) const
{
  if (derived == nullptr)  // no turns priced (or start == goal): the roadmap-level outcomes
  {
    result->predicted_success_probability = result->policy_success_probability[start];
    result->predicted_time_s = result->policy_time_to_goal_s[start];
    return;
  }
  // The per-state policy as flown: arriving by a hop on the route, heading known; re-attached, heading unknown.
  const Policy induced = inducedPolicy(*derived, policy);
  const PolicyOutcomes outcomes = policyOutcomes(derived->graph, induced, derived->goal);
  std::size_t k = 0;
  for (int d = derived->start; d >= 0 && k < route.size() && derived->state[d] == route[k]; d = induced[d], ++k)
  {
    result->policy_success_probability[route[k]] = outcomes.success_probability[d];
    result->policy_time_to_goal_s[route[k]] = outcomes.time_to_goal_s[d];
    if (d == derived->goal)
    {
      break;
    }
  }
  result->predicted_success_probability = outcomes.success_probability[derived->start];
  result->predicted_time_s = outcomes.time_to_goal_s[derived->start];
}

void Planner::fillPath(const std::vector<int>& index_path, double start_heading_rad, PlanResult* result) const
{
  result->path.clear();
  result->hop_probabilities.clear();
  result->path_turn_time_s = 0.0;
  for (std::size_t k = 0; k < index_path.size(); ++k)
  {
    result->path.push_back(graph_.index.idOf(index_path[k]));
    if (k + 1 < index_path.size())
    {
      result->hop_probabilities.push_back(graph_.graph.findEdge(index_path[k], index_path[k + 1])->success_probability);
      const PlanarPoint& from = positions_[index_path[k]];
      const PlanarPoint& to = positions_[index_path[k + 1]];
      const double hop_heading = std::atan2(to.y - from.y, to.x - from.x);
      result->path_turn_time_s +=
          k == 0 ? turns_.seconds(start_heading_rad, hop_heading)
                 : turnTimeAt(positions_, index_path[k - 1], index_path[k], index_path[k + 1], turns_);
    }
  }
  result->path_success_probability = pathSuccessProbability(graph_.graph, index_path);
  result->path_nominal_time_s = pathNominalTime(graph_.graph, index_path);
}

}  // namespace core
}  // namespace uav_mdp_nav
