#pragma once

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "uav_mdp_nav/core/motion/estimation_error.h"
#include "uav_mdp_nav/core/common/pose2d.h"
#include "uav_mdp_nav/core/common/random.h"
#include "uav_mdp_nav/core/motion/switching_controller.h"
#include "uav_mdp_nav/core/motion/unicycle_model.h"

namespace uav_mdp_nav
{
namespace core
{
/// Which controller closes the loop.
enum class ControllerKind
{
  Switching,  ///< eq. 7: DFL, then the heading controller
  DflOnly,    ///< DFL alone (the paper's Fig. 3-4 comparison)
};

/// Settings of one closed-loop flight from a start pose to a target.
struct ClosedLoopConfig
{
  ControllerKind controller = ControllerKind::Switching;
  double dt_s = 0.05;        ///< control and integration step (zero-order hold)
  double max_time_s = 60.0;  ///< the flight ends here if not arrived
  /// The controller acts on true pose + this error (the EKF's belief error); off by default. Needs an rng.
  EstimationErrorParams estimation_error;
  std::string validate() const;
};

/// How a flight ended.
struct ClosedLoopResult
{
  Pose2D final_pose;
  TargetError final_error;  ///< of the true final pose (not the belief, with an estimation error)
  double time_s = 0.0;
  long steps = 0;
  bool arrived = false;
  bool stopped_by_visitor = false;  ///< the visitor ended the flight early (e.g. a collision)
};

/// Flies controller + unicycle from start to target. The hot loop of the Monte Carlo estimator, so it is a
/// template: `visit(time_s, true_pose, control_output)` is called after each step, inlined, and returns false to
/// stop the flight (a collision check, a recorder). `noise` and `rng` may be null for a noise-free flight. With
/// config.estimation_error enabled (and an rng) the controller sees a belief = true pose + a Gauss-Markov error,
/// while collisions, arrival distance and the visitor use the true pose. Always inlined: the estimator's sampling loop
/// calls it through the rollout it is given (transition_estimator.h), where GCC would not inline it on its own.
template <typename Visitor>
[[gnu::always_inline]] inline ClosedLoopResult flyClosedLoop(const Pose2D& start, const Pose2D& target,
                                                             const ControllerParams& params,
                                                             const ClosedLoopConfig& config, const NoisyUnicycle* noise,
                                                             RandomSource* rng, Visitor&& visit)
{
  const bool with_belief_error = config.estimation_error.enabled() && rng != nullptr;
  GaussMarkovPoseError belief_error(config.estimation_error, config.dt_s);
  if (with_belief_error)
  {
    belief_error.start(*rng);
  }
  // The controller starts from what it sees, like every later step.
  const Pose2D seen_start = with_belief_error ? belief_error.belief(start) : start;
  SwitchingController switching(params);
  DflController dfl(params);
  switching.setTarget(target, seen_start);
  dfl.reset(seen_start, target);

  const double target_cos = std::cos(target.theta);  // the target is fixed: its heading's cos and sin once
  const double target_sin = std::sin(target.theta);
  ClosedLoopResult result;
  Pose2D pose = start;
  const long max_steps = static_cast<long>(config.max_time_s / config.dt_s + 0.5);
  for (long step = 0; step < max_steps; ++step)
  {
    const Pose2D seen = with_belief_error ? belief_error.belief(pose) : pose;
    ControlOutput out;
    if (config.controller == ControllerKind::Switching)
    {
      out = switching.update(seen, config.dt_s);
    }
    else
    {
      out.error = targetError(seen, target, target_cos, target_sin);
      out.mode = ControlMode::Dfl;
      if (out.error.position < params.approach_radius_m)  // where the switching controller would hand over
      {
        out.mode = ControlMode::Arrived;
      }
      else
      {
        out.command = dfl.compute(out.error, config.dt_s);
      }
    }
    if (out.mode == ControlMode::Arrived)
    {
      result.arrived = true;
      result.final_error = with_belief_error ? targetError(pose, target) : out.error;  // the truth, not the belief
      break;
    }
    pose = (noise != nullptr && rng != nullptr) ? noise->step(pose, out.command, config.dt_s, *rng)
                                                : unicycle::propagate(pose, out.command, config.dt_s);
    if (with_belief_error)
    {
      belief_error.advance(*rng);
    }
    result.steps = step + 1;
    if (!visit(result.steps * config.dt_s, pose, out))
    {
      result.stopped_by_visitor = true;
      break;
    }
  }
  result.final_pose = pose;
  result.time_s = result.steps * config.dt_s;
  if (!result.arrived)
  {
    result.final_error = targetError(pose, target);
  }
  return result;
}

/// A recorded flight sample.
struct TrajectorySample
{
  double time_s;
  Pose2D pose;
  ControlOutput control;
};

/// flyClosedLoop without a visitor (noise-free when noise is null), optionally recording every step.
ClosedLoopResult flyClosedLoop(const Pose2D& start, const Pose2D& target, const ControllerParams& params,
                               const ClosedLoopConfig& config, const NoisyUnicycle* noise = nullptr,
                               RandomSource* rng = nullptr, std::vector<TrajectorySample>* trajectory = nullptr);

}  // namespace core
}  // namespace uav_mdp_nav
