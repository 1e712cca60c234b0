#pragma once

// The planning facade over an estimated roadmap: A* (the paper's baseline), MDP-R1 and MDP-R2 (Sec. II-A, III-A,
// eqs. 1-2, 10-11 as made exact in docs/mdp.md), answering in roadmap ids. The three share one clock: the hops'
// times and the turns in place (and the final alignment), so their predicted success and time compare.
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/core/planning/arrival_heading_mdp.h"
#include "uav_mdp_nav/core/planning/mdp_model.h"
#include "uav_mdp_nav/core/planning/policy_iteration.h"
#include "uav_mdp_nav/core/roadmap/phase_risk.h"
#include "uav_mdp_nav/core/roadmap/roadmap.h"
#include "uav_mdp_nav/core/planning/roadmap_graph.h"
#include "uav_mdp_nav/core/estimation/transition_estimator.h"
#include "uav_mdp_nav/core/motion/turn_time.h"

namespace uav_mdp_nav
{
namespace core
{
enum class PlanningAlgorithm
{
  Astar,  ///< least nominal hop + turn time, ignoring p (Table I's baseline on the MDPs' clock)
  MdpR1,  ///< policy iteration with R1: the largest probability of reaching the goal, then the least time
  MdpR2,  ///< policy iteration with R2: the largest E[success * exp(-lambda T)] (time_half_life_s)
};
const char* toString(PlanningAlgorithm algorithm);
/// Parses "astar" / "mdp_r1" / "mdp_r2"; false on anything else.
bool parsePlanningAlgorithm(const std::string& text, PlanningAlgorithm* algorithm);

/// A request the planner cannot answer: unknown or unreachable start/goal. The message names the id.
class PlanningError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

struct PlannerParams
{
  /// R2's time half-life, s (MdpParams::time_half_life_s, > 0): a route this much slower must be twice as likely
  /// to arrive to be preferred. The default's evidence is in docs/mdp.md ("Choosing the half-life").
  double time_half_life_s = 240.0;
  double max_linear_speed_mps = 0.4;  ///< A*'s heuristic: Euclidean distance / this (a lower bound on time)
  PolicyIterationOptions policy_iteration;
  /// Plan on the arrival-heading graph (arrival_heading_mdp.h): the turn in place at every state is timed and its
  /// risk (PhaseRisks::turn) priced by its size; R2 trades it against safety, R1 breaks its ties with it, A*
  /// minimises hop + turn time. false: the hops' times only (the paper's T of eq. 11) and every turn's risk that of
  /// an unknown heading (the worst bin).
  bool price_turns = true;
  ControllerParams controller;  ///< what the turns are timed with: the hops' controller (the estimator's)
  double control_dt_s = 0.05;   ///< its control step, s
  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const;
};

/// The declaration of PlannerParams' fields (common/param_fields.h): the keys of config/mdp_planner.yaml. The
/// heuristic speed, the controller and its step are the estimator's (copied, not parameters).
template <typename Visitor>
void visitFields(PlannerParams& p, Visitor& v)
{
  v.field(param("time_half_life_s", "s",
                "R2's time half-life: it maximises E[success * 2^(-T / this)], so a route this much slower "
                "must be twice as likely to arrive")
              .positive()
              .cli("--time-half-life"),
          p.time_half_life_s);
  v.field(param("price_turns", "",
                "A* and the MDPs time the turn in place at every state and price its risk by its size "
                "(false: the hops' times alone, the paper's T)"),
          p.price_turns);
}

/// One answer, in roadmap ids.
struct PlanResult
{
  PlanningAlgorithm algorithm = PlanningAlgorithm::Astar;
  int start_id = -1;
  int goal_id = -1;
  /// True for every reachable goal (R2's value is > 0 wherever the goal is reachable, docs/mdp.md); false only
  /// for a plan a caller refuses (evaluate under the supervisor's min_success_probability); `message` says why.
  bool worth_flying = true;
  std::string message;

  std::vector<int> path;                  ///< start ... goal
  std::vector<double> hop_probabilities;  ///< p of each hop of the path
  double path_success_probability = 0.0;  ///< product of hop_probabilities (1 for start == goal)
  double path_nominal_time_s = 0.0;       ///< sum of the hops' noise-free times
  /// Noise-free turns in place along the path, s: between its hops, and before the first when the start heading
  /// was given. Flown on top of path_nominal_time_s.
  double path_turn_time_s = 0.0;
  /// The whole policy: for every roadmap state (in roadmap order), the next state or -1 (goal, no way to it).
  /// A*: the least-time tree to the goal, agreeing with the A* path on its states.
  std::vector<int> policy_states;
  std::vector<int> policy_next;
  /// Per policy state: V(s) for the MDPs; for A* the least hop time to the goal (s; +inf where none).
  std::vector<double> policy_values;
  /// Per policy state, following the policy with every outcome (arrive, miss and re-attach, fail; the turns' and
  /// the final alignment's risks): P(reach the goal) and E[time to it | reached] (s, +inf where it never arrives).
  /// On the route's states with the heading it arrives with, elsewhere with the heading unknown. What the
  /// executive reports as predicted success and time left.
  std::vector<double> policy_success_probability;
  std::vector<double> policy_time_to_goal_s;
  /// Per policy state: the noise-free time of its hop to policy_next (NaN: none), and of the turn in place
  /// before it: the longest over the policy's hops into the state, the half turn where none leads in (a start or a
  /// re-attachment may face anywhere). The mission supervisor's hop timeout is based on their sum.
  std::vector<double> policy_hop_time_s;
  std::vector<double> policy_turn_time_s;
  /// Per policy state: the success probability its hop to policy_next is planned with (the estimate's or an
  /// override's; NaN: none): live re-planning's prior.
  std::vector<double> policy_hop_probability;
  /// What the plan sells: P(the mission reaches the goal and settles), following the policy from the start with
  /// every phase the planner models. What evaluate compares with the measured success.
  double predicted_success_probability = 0.0;
  /// E[time to the goal | it is reached] from the start, s: hops, turns in place and the final alignment.
  double predicted_time_s = 0.0;
  double value_at_start = 0.0;  ///< V(start); for A*, the route's hop + turn time (hop time alone without price_turns)
  double solve_time_s = 0.0;
  int iterations = 0;  ///< policy improvements (MDP) or expanded states (A*)
};

/// Plans on one estimated roadmap. Cheap to query many times: the graph is built once.
class Planner
{
public:
  /// Throws std::invalid_argument when an estimate is not a roadmap hop or the params are invalid.
  /// `risks`: the turns in place and the final alignment to price (empty: every phase succeeds).
  Planner(const Roadmap& roadmap, const std::vector<HopEstimate>& estimates, const PlannerParams& params = {},
          const PhaseRisks& risks = {});

  /// Throws PlanningError naming the id when start or goal is not a state, or the goal cannot be reached (A*: no
  /// hop path; MDP: no path of hops with p > 0). start_heading_rad: the drone's heading at the start (prices the
  /// first turn); NaN: unknown, the first turn is free. goal_heading_rad: the heading asked for at the goal (its
  /// final turn is timed and priced); NaN: the last hop's.
  PlanResult plan(int start_id, int goal_id, PlanningAlgorithm algorithm,
                  double start_heading_rad = std::numeric_limits<double>::quiet_NaN(),
                  double goal_heading_rad = std::numeric_limits<double>::quiet_NaN()) const;

  /// This planner with the hops' success probabilities overridden (live re-planning, docs/mission_supervisor.md):
  /// a hop's arrival probability becomes the override's, its misses scale with it (the miss : arrive split kept,
  /// the continuing mass capped at 1) and the rest is failure; nothing is estimated again. Throws
  /// std::invalid_argument naming the hop when it is not an estimated hop or the probability is outside [0, 1].
  Planner withHopOverrides(const std::vector<HopOverride>& overrides) const;

  /// The MDP solved for `algorithm` (R1 or R2) and goal, e.g. for mdp_json.h. Throws PlanningError for an
  /// unknown goal, std::invalid_argument for A* (it has no MDP).
  MdpModel mdpModel(int goal_id, PlanningAlgorithm algorithm) const;

  const Roadmap& roadmap() const { return roadmap_; }
  const StateIndex& index() const { return graph_.index; }
  const TransitionGraph& graph() const { return graph_.graph; }
  const std::vector<HopEstimate>& estimates() const { return estimates_; }
  const std::vector<HopEstimate>& unflyableHops() const { return graph_.unflyable_hops; }
  const PlannerParams& params() const { return params_; }
  const PhaseRisks& phaseRisks() const { return risks_; }

  /// A*'s heuristic from a roadmap state to the goal, s: Euclidean distance / max_linear_speed_mps.
  double heuristicTime(int from_id, int goal_id) const;

private:
  int indexOrThrow(int id, const char* role) const;
  ArrivalHeadingGraph arrivalHeadingGraph(int start, int goal, double start_heading_rad, double goal_heading_rad) const;
  PlanResult planAstar(int start, int goal, double start_heading_rad, double goal_heading_rad) const;
  PlanResult planMdp(int start, int goal, PlanningAlgorithm algorithm, double start_heading_rad,
                     double goal_heading_rad) const;
  MdpParams mdpParams(PlanningAlgorithm algorithm) const;
  MdpSolution solve(const TransitionGraph& graph, int goal, PlanningAlgorithm algorithm) const;
  /// graph_.graph priced for a heading unknown at every state (the NaN turn's risk) and for the final alignment
  /// into `goal` (heading goal_heading_rad, NaN: the hop's).
  TransitionGraph unknownHeadingGraph(int goal, double goal_heading_rad) const;
  void fillPath(const std::vector<int>& index_path, double start_heading_rad, PlanResult* result) const;
  void fillPolicy(const TransitionGraph& graph, const Policy& policy, int goal, const std::vector<double>& values,
                  PlanResult* result) const;
  /// predicted_success_probability and predicted_time_s from the start, and the per-state outcomes on the
  /// route's states, evaluating the flown per-state policy on the arrival-heading graph with every outcome.
  void fillPrediction(const Policy& policy, int start, const std::vector<int>& route,
                      const ArrivalHeadingGraph* derived, PlanResult* result) const;

  Roadmap roadmap_;
  std::vector<HopEstimate> estimates_;
  PlannerParams params_;
  PhaseRisks risks_;
  RoadmapTransitionGraph graph_;
  std::vector<PlanarPoint> positions_;  ///< per graph state
  TurnTimeTable turns_;
};

}  // namespace core
}  // namespace uav_mdp_nav
