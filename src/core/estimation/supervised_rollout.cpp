#include "uav_mdp_nav/core/estimation/supervised_rollout.h"

#include <algorithm>

#include "uav_mdp_nav/core/common/field_check.h"
#include "uav_mdp_nav/core/mission/localization_hold.h"

namespace uav_mdp_nav
{
namespace core
{
const char* toString(HopTimeoutRule rule)
{
  return rule == HopTimeoutRule::TimeLimitFactor ? "time_limit_factor" : "supervisor";
}

std::string RolloutSupervisionParams::validate() const
{
  return FieldCheck("rollout supervision")
      .include(checkOwnFields("rollout supervision", *this).error())
      .include(supervisor.validate())
      .error();
}

std::shared_ptr<const PolicyFollower> attachRule(std::unordered_map<int, StatePosition> states,
                                                 const MissionSupervisorParams& supervisor)
{
  return std::make_shared<const PolicyFollower>(std::move(states), supervisor.follower);
}

std::unordered_map<int, StatePosition> hopStates(const std::vector<Hop>& hops)
{
  std::unordered_map<int, StatePosition> states;
  for (const Hop& hop : hops)
  {
    states[hop.from] = {hop.from_x, hop.from_y};
    states[hop.to] = {hop.to_x, hop.to_y};
  }
  return states;
}

namespace
{
const char* const kTooUncertain = "belief too uncertain (position std > max_position_std_m)";
}  // namespace

SupervisedFlight flySupervised(EkfRollout& ekf, const SupervisedPhase& phase, const ControllerParams& controller,
                               double dt_s, const MissionSupervisorParams& supervisor, const NoisyUnicycle& motion,
                               RandomSource& rng, const EkfRollout::StepVisitor& is_free)
{
  SupervisedFlight flight;
  const double max_std_m = supervisor.max_position_std_m;
  bool collided = false;
  bool uncertain = false;
  const auto visit = [&](double t, const Pose2D& pose, const ControlOutput& out)
  {
    if (!is_free(t, pose, out))
    {
      collided = true;
      return false;
    }
    uncertain = !(ekf.positionStd() <= max_std_m);  // the supervisor's belief check, every step
    return !uncertain;
  };
  enum class Stage
  {
    Flying,    // to the target, until ARRIVED
    Settling,  // holding the target for the settle window
  };
  Stage stage = Stage::Flying;
  double flown_s = 0.0;  // against the phase's deadline
  EkfRolloutResult step =
      phase.first ? ekf.fly(phase.start, phase.target, controller, dt_s, phase.time_limit_s, motion, rng, visit)
                  : ekf.flyOn(phase.start, phase.target, controller, dt_s, phase.time_limit_s, motion, rng, visit);
  for (;;)
  {
    flown_s += step.flight.time_s;
    flight.time_s += step.flight.time_s;
    flight.truth = step.flight.final_pose;
    if (collided)
    {
      flight.end = PhaseEnd::Collision;
      break;
    }
    if (uncertain)
    {
      // The supervisor stops the drone and holds (its LocalizationHold) until the belief is certain again.
      flight.held = true;
      uncertain = false;
      LocalizationHold hold(supervisor.holdParams());
      LocalizationSample sample;
      sample.problem = kTooUncertain;
      HoldAction action = hold.update(sample, flight.time_s);
      const double hold_start_s = flight.time_s;
      const auto hold_visit = [&](double t, const Pose2D& pose, const ControlOutput& out)
      {
        if (!is_free(t, pose, out))
        {
          collided = true;
          return false;
        }
        sample.problem = ekf.positionStd() <= max_std_m ? "" : kTooUncertain;
        action = hold.update(sample, hold_start_s + t);
        return action == HoldAction::Wait;
      };
      step = ekf.hover(flight.truth, dt_s, supervisor.localization_recovery_timeout_s + 2.0 * dt_s, motion, rng,
                       hold_visit);
      flight.time_s += step.flight.time_s;
      flight.truth = step.flight.final_pose;
      if (collided)
      {
        flight.end = PhaseEnd::Collision;
        break;
      }
      if (action != HoldAction::Resume)
      {
        flight.end = PhaseEnd::LostLocalization;
        break;
      }
      // Resumed: the follower starts the phase again with a fresh deadline.
      stage = Stage::Flying;
      flown_s = 0.0;
      step = ekf.flyOn(flight.truth, phase.target, controller, dt_s, phase.time_limit_s, motion, rng, visit);
      continue;
    }
    const double remaining_s = phase.time_limit_s - flown_s;
    const bool window_over = step.flight.time_s + 0.5 * dt_s >= phase.settle_s;
    if (stage == Stage::Settling && step.flight.arrived && window_over)
    {
      flight.end = PhaseEnd::Arrived;  // ARRIVED at the window's start and at its end
      break;
    }
    if (remaining_s <= 0.5 * dt_s || (stage == Stage::Flying && !step.flight.arrived))
    {
      flight.end = PhaseEnd::Timeout;
      break;
    }
    if (stage == Stage::Flying && phase.settle_s <= 0.0)
    {
      flight.end = PhaseEnd::Arrived;
      break;
    }
    if (stage == Stage::Flying)
    {
      stage = Stage::Settling;  // the window opens at the first ARRIVED
      step = ekf.holdOn(flight.truth, phase.target, controller, dt_s, std::min(phase.settle_s, remaining_s), motion,
                        rng, visit);
    }
    else
    {
      stage = Stage::Flying;  // the window closed without ARRIVED: it opens again at the next one
      step = ekf.flyOn(flight.truth, phase.target, controller, dt_s, remaining_s, motion, rng, visit);
    }
  }
  flight.belief = ekf.belief();
  return flight;
}

}  // namespace core
}  // namespace uav_mdp_nav
