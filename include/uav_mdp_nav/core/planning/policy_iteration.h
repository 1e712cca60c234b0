#pragma once

#include <string>
#include <vector>

#include "uav_mdp_nav/core/planning/mdp_model.h"

namespace uav_mdp_nav
{
namespace core
{
/// How policy iteration evaluates a policy (measured in bench/mdp_bench.cpp, figures in docs/mdp.md).
enum class PolicyEvaluationMethod
{
  GaussSeidel,  ///< sweeps in successors-first order to a tolerance (default: the faster on our graphs); if the
                ///< sweep guard is reached first (a slowly contracting cycle) it finishes with the direct solve
  SparseLu,     ///< a direct solve of (I - gamma P_pi) v = r_pi with Eigen::SparseLU
};

/// Settings of policy iteration.
struct PolicyIterationOptions
{
  PolicyEvaluationMethod evaluation = PolicyEvaluationMethod::GaussSeidel;
  double gauss_seidel_tolerance = 1e-13;  ///< stop sweeping once no value changes by more than this
  int max_gauss_seidel_sweeps = 100000;   ///< guard for slowly contracting cycles
  int max_improvements = 10000;           ///< guard on the outer loop
  /// Empty when valid, otherwise a message naming the bad field and its value.
  std::string validate() const;
};

/// V of a fixed policy (eq. 1 without the max). With gamma = 1 a policy that circles hops of p = 1 forever never
/// reaches a terminal state: such a cycle is worth 0 if its rewards are all 0, else +-infinity, and the states
/// that lead into it inherit that; those values are set directly, not solved for, so no singular system is
/// formed. Throws std::invalid_argument if `policy` names a hop the model does not have.
std::vector<double> evaluatePolicy(const MdpModel& model, const Policy& policy, const PolicyIterationOptions& options);

/// Policy iteration (Sec. II-A, eqs. 1-2) from the most-probable-path tree, a proper policy. A state switches
/// action only when another one is better by more than 1e-12 (then the lowest next state wins), so the result is
/// deterministic and the loop ends.
MdpSolution solvePolicyIteration(const MdpModel& model, const PolicyIterationOptions& options = {});

/// R1 with its ties broken by time: the largest probability of reaching the goal (eq. 10), and among the actions
/// that keep it (Q within 1e-12 of V), the least expected time flown (R2's time cost alone, on the graph's hop
/// times). Without it R1 picks among equally safe routes (p = 1 everywhere) by state id. `value` is R1's V,
/// `policy` the tie-broken one (same V: every proper policy of V-greedy actions attains V); iterations sum both
/// solves. Throws std::invalid_argument like MdpModel for a bad graph or goal.
MdpSolution solveSafestThenFastest(const TransitionGraph& graph, int goal, const PolicyIterationOptions& options = {});

}  // namespace core
}  // namespace uav_mdp_nav
