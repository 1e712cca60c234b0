#include "uav_mdp_nav/core/planning/policy_iteration.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include "uav_mdp_nav/core/common/field_check.h"

namespace uav_mdp_nav
{
namespace core
{
namespace
{
constexpr double kImprovementMargin = 1e-12;

/// A state's miss outcomes under the policy: v(s) gains factor * v(state) for each.
struct ChainMiss
{
  int state;
  double factor;  ///< d * p_m
};

/// A policy as one hop per state: v(s) = reward + factor * v(successor) + the misses' terms, successor -1 for
/// none. The successor orders the sweeps and finds the improper cycles (of certain hops, which have no misses).
struct PolicyChain
{
  std::vector<int> successor;      ///< next state when the hop can succeed (p > 0), else -1
  std::vector<double> reward;      ///< p * R + sum p_m R_m: the expected immediate reward
  std::vector<double> factor;      ///< d * p
  std::vector<double> raw_reward;  ///< R on success, for the improper-cycle test
  std::vector<char> certain;       ///< p == 1
  std::vector<std::vector<ChainMiss>> misses;
};

PolicyChain makeChain(const MdpModel& model, const Policy& policy)
{
  const int n = model.numStates();
  if (static_cast<int>(policy.size()) != n)
  {
    std::ostringstream error;
    error << "policy has " << policy.size() << " entries for " << n << " states";
    throw std::invalid_argument(error.str());
  }
  PolicyChain chain;
  chain.successor.assign(n, -1);
  chain.reward.assign(n, 0.0);
  chain.factor.assign(n, 0.0);
  chain.raw_reward.assign(n, 0.0);
  chain.certain.assign(n, 0);
  chain.misses.assign(n, {});
  for (int state = 0; state < n; ++state)
  {
    if (policy[state] < 0)
    {
      continue;
    }
    const int index = model.actionIndex(state, policy[state]);
    if (index < 0)
    {
      std::ostringstream error;
      error << "policy at state " << state << " goes to " << policy[state] << ", which is not an action of " << state;
      throw std::invalid_argument(error.str());
    }
    const MdpModel::Action& action = model.actions(state)[index];
    for (const MdpModel::Miss& miss : action.misses)
    {
      if (miss.probability > 0.0)
      {
        chain.reward[state] += miss.probability * miss.reward;
        chain.misses[state].push_back({miss.next_state, action.discount * miss.probability});
      }
    }
    if (action.success_probability <= 0.0)
    {
      continue;  // the hop surely does not arrive: only its misses count
    }
    chain.successor[state] = action.next_state;
    chain.reward[state] += action.success_probability * action.success_reward;
    chain.factor[state] = action.discount * action.success_probability;
    chain.raw_reward[state] = action.success_reward;
    chain.certain[state] = action.success_probability >= 1.0 && action.discount >= 1.0 ? 1 : 0;
  }
  return chain;
}

/// With gamma = 1, fixes the values of cycles of certain hops (never terminating) and of the states that lead
/// into an infinite one. Returns the mask of fixed states; their values are written into `value`.
std::vector<char> fixImproperStates(const PolicyChain& chain, std::vector<double>& value)
{
  const int n = static_cast<int>(chain.successor.size());
  std::vector<char> fixed(n, 0);
  std::vector<char> mark(n, 0);  // 0 unvisited, 1 on the current walk, 2 done
  std::vector<int> walk;
  for (int start = 0; start < n; ++start)
  {
    walk.clear();
    int state = start;
    while (state >= 0 && mark[state] == 0)
    {
      mark[state] = 1;
      walk.push_back(state);
      state = chain.successor[state];
    }
    if (state >= 0 && mark[state] == 1)
    {
      // A cycle from `state` to the end of the walk.
      const auto first = std::find(walk.begin(), walk.end(), state);
      bool all_certain = true;
      bool all_zero = true;
      double total = 0.0;
      for (auto it = first; it != walk.end(); ++it)
      {
        all_certain = all_certain && chain.certain[*it];
        all_zero = all_zero && chain.raw_reward[*it] == 0.0;
        total += chain.raw_reward[*it];
      }
      if (all_certain)
      {
        const double cycle_value = all_zero ? 0.0
                                            : (total > 0.0 ? std::numeric_limits<double>::infinity()
                                                           : -std::numeric_limits<double>::infinity());
        for (auto it = first; it != walk.end(); ++it)
        {
          fixed[*it] = 1;
          value[*it] = cycle_value;
        }
      }
    }
    for (int visited : walk)
    {
      mark[visited] = 2;
    }
  }
  return fixed;
}

/// States in successors-first order: a reverse breadth-first search from the chain ends (no successor, or a fixed
/// one), then the rest (on or leading into contracting cycles) in id order. Fixed states are left out. A state
/// whose successor has an infinite value is fixed to it here: it reaches that cycle with probability > 0.
std::vector<int> successorsFirstOrder(const PolicyChain& chain, std::vector<char>& fixed, std::vector<double>& value)
{
  const int n = static_cast<int>(chain.successor.size());
  std::vector<int> head(n + 1, 0);  // predecessors in compressed rows
  for (int state = 0; state < n; ++state)
  {
    if (!fixed[state] && chain.successor[state] >= 0)
    {
      ++head[chain.successor[state] + 1];
    }
  }
  for (int state = 0; state < n; ++state)
  {
    head[state + 1] += head[state];
  }
  std::vector<int> predecessors(head[n]);
  std::vector<int> fill(head.begin(), head.end() - 1);
  for (int state = 0; state < n; ++state)
  {
    if (!fixed[state] && chain.successor[state] >= 0)
    {
      predecessors[fill[chain.successor[state]]++] = state;
    }
  }

  std::vector<int> order;
  order.reserve(n);
  std::vector<char> placed(n, 0);
  for (int state = 0; state < n; ++state)
  {
    const int next = chain.successor[state];
    if (!fixed[state] && (next < 0 || fixed[next]))
    {
      order.push_back(state);
      placed[state] = 1;
    }
  }
  for (std::size_t i = 0; i < order.size(); ++i)
  {
    const int state = order[i];
    for (int k = head[state]; k < head[state + 1]; ++k)
    {
      placed[predecessors[k]] = 1;
      order.push_back(predecessors[k]);
    }
  }
  // Infinite values flow upstream; the order has each state after its successor.
  for (int state : order)
  {
    const int next = chain.successor[state];
    if (next >= 0 && std::isinf(value[next]))
    {
      value[state] = value[next];
      fixed[state] = 1;
    }
  }
  order.erase(std::remove_if(order.begin(), order.end(), [&fixed](int state) { return fixed[state] != 0; }),
              order.end());
  for (int state = 0; state < n; ++state)
  {
    if (!placed[state] && !fixed[state])
    {
      order.push_back(state);
    }
  }
  return order;
}

/// Returns false if the sweep guard stopped it before the tolerance was met.
bool solveGaussSeidel(const PolicyChain& chain, const std::vector<int>& order, const PolicyIterationOptions& options,
                      std::vector<double>& value)
{
  for (int sweep = 0; sweep < options.max_gauss_seidel_sweeps; ++sweep)
  {
    double largest_change = 0.0;
    for (int state : order)
    {
      const int next = chain.successor[state];
      double updated = chain.reward[state] + (next >= 0 ? chain.factor[state] * value[next] : 0.0);
      for (const ChainMiss& miss : chain.misses[state])
      {
        updated += miss.factor * value[miss.state];
      }
      largest_change = std::max(largest_change, std::abs(updated - value[state]));
      value[state] = updated;
    }
    if (largest_change <= options.gauss_seidel_tolerance)
    {
      return true;
    }
  }
  return false;
}

void solveSparseLu(const PolicyChain& chain, const std::vector<int>& unknowns, const std::vector<char>& fixed,
                   std::vector<double>& value)
{
  const int n = static_cast<int>(chain.successor.size());
  const int m = static_cast<int>(unknowns.size());
  std::vector<int> row_of(n, -1);
  for (int row = 0; row < m; ++row)
  {
    row_of[unknowns[row]] = row;
  }
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(2 * m);
  Eigen::VectorXd rhs(m);
  for (int row = 0; row < m; ++row)
  {
    const int state = unknowns[row];
    const int next = chain.successor[state];
    entries.emplace_back(row, row, 1.0);
    rhs[row] = chain.reward[state];
    if (next >= 0 && !fixed[next])
    {
      entries.emplace_back(row, row_of[next], -chain.factor[state]);  // (I - gamma P_pi) v = r_pi
    }
    else if (next >= 0)
    {
      rhs[row] += chain.factor[state] * value[next];  // a zero-reward certain cycle: finite, known
    }
    for (const ChainMiss& miss : chain.misses[state])
    {
      if (row_of[miss.state] >= 0)
      {
        entries.emplace_back(row, row_of[miss.state], -miss.factor);
      }
      else
      {
        rhs[row] += miss.factor * value[miss.state];
      }
    }
  }
  Eigen::SparseMatrix<double> system(m, m);
  system.setFromTriplets(entries.begin(), entries.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(system);
  if (lu.info() != Eigen::Success)
  {
    throw std::runtime_error("policy evaluation: SparseLU could not factor (I - gamma P_pi)");
  }
  const Eigen::VectorXd solution = lu.solve(rhs);
  for (int row = 0; row < m; ++row)
  {
    value[unknowns[row]] = solution[row];
  }
}

}  // namespace

std::string PolicyIterationOptions::validate() const
{
  return FieldCheck("policy iteration")
      .positive("gauss_seidel_tolerance", gauss_seidel_tolerance)
      .atLeast("max_gauss_seidel_sweeps", max_gauss_seidel_sweeps, 1)
      .atLeast("max_improvements", max_improvements, 1)
      .error();
}

std::vector<double> evaluatePolicy(const MdpModel& model, const Policy& policy, const PolicyIterationOptions& options)
{
  const PolicyChain chain = makeChain(model, policy);
  std::vector<double> value(model.numStates(), 0.0);
  std::vector<char> fixed = fixImproperStates(chain, value);
  const std::vector<int> order = successorsFirstOrder(chain, fixed, value);
  if (options.evaluation == PolicyEvaluationMethod::SparseLu)
  {
    solveSparseLu(chain, order, fixed, value);
  }
  else if (!solveGaussSeidel(chain, order, options, value))
  {
    // A cycle with a product of gamma * p close to 1 contracts too slowly: finish exactly rather than return
    // values off by more than the tolerance.
    solveSparseLu(chain, order, fixed, value);
  }
  return value;
}

MdpSolution solvePolicyIteration(const MdpModel& model, const PolicyIterationOptions& options)
{
  const std::string options_error = options.validate();
  if (!options_error.empty())
  {
    throw std::invalid_argument(options_error);
  }
  MdpSolution solution;
  solution.policy = mostProbablePaths(model).next_state;  // proper: every hop on it has p > 0 and leads closer
  const int n = model.numStates();
  for (solution.iterations = 1; solution.iterations <= options.max_improvements; ++solution.iterations)
  {
    solution.value = evaluatePolicy(model, solution.policy, options);
    bool changed = false;
    for (int state = 0; state < n; ++state)
    {
      if (state == model.goal() || !model.goalReachable(state))
      {
        continue;
      }
      const auto& actions = model.actions(state);
      const int current = model.actionIndex(state, solution.policy[state]);
      int best = current;  // -1 where only misses lead to the goal (no most probable path): worth 0 until improved
      double best_value = current >= 0 ? model.actionValue(actions[current], solution.value) : 0.0;
      for (int index = 0; index < static_cast<int>(actions.size()); ++index)
      {
        const double candidate = model.actionValue(actions[index], solution.value);
        // Relative below 1: R2's values can be tiny (a short half-life), and must still be ordered.
        if (index != current && candidate > best_value + kImprovementMargin * std::min(1.0, std::abs(best_value)))
        {
          best = index;
          best_value = candidate;
        }
      }
      if (best != current)
      {
        solution.policy[state] = actions[best].next_state;
        changed = true;
      }
    }
    if (!changed)
    {
      solution.converged = true;
      return solution;
    }
  }
  solution.iterations = options.max_improvements;
  return solution;
}

MdpSolution solveSafestThenFastest(const TransitionGraph& graph, int goal, const PolicyIterationOptions& options)
{
  MdpParams safest;
  safest.reward = RewardKind::R1GoalReached;
  const MdpModel r1(graph, goal, safest);
  MdpSolution solution = solvePolicyIteration(r1, options);

  // Keep only the V-greedy hops; among them every proper policy reaches the goal with probability V, and a
  // policy circling certain hops costs infinite time, so minimizing time picks a proper one.
  TransitionGraph greedy(graph.num_states);
  for (int s = 0; s < graph.num_states; ++s)
  {
    for (const TransitionEdge& edge : s == goal ? std::vector<TransitionEdge>{} : graph.out_edges[s])
    {
      const double q = r1.actionValue(r1.actions(s)[r1.actionIndex(s, edge.to)], solution.value);
      if (q > 0.0 && q >= solution.value[s] - kImprovementMargin)
      {
        greedy.addEdge(s, edge.to, edge.success_probability, edge.nominal_time_s, edge.misses);
      }
    }
  }
  if (greedy.numEdges() == 0)
  {
    return solution;  // the goal is reachable from nowhere (or only the goal itself): nothing to break
  }
  MdpParams fastest;
  fastest.reward = RewardKind::R2TimePenalized;
  fastest.time_weight = 1.0;  // any weight > 0: the success term is the same for every candidate policy
  const MdpSolution tie_broken = solvePolicyIteration(MdpModel(greedy, goal, fastest), options);
  solution.policy = tie_broken.policy;
  solution.iterations += tie_broken.iterations;
  solution.converged = solution.converged && tie_broken.converged;
  return solution;
}

}  // namespace core
}  // namespace uav_mdp_nav
