#include "uav_mdp_nav/core/estimation/ekf_rollout.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "uav_mdp_nav/core/common/field_check.h"

namespace uav_mdp_nav
{
namespace core
{
const char* toString(HopStartMode mode)
{
  return mode == HopStartMode::Measured ? "measured" : "fixed";
}

bool parseHopStartMode(const std::string& text, HopStartMode* mode)
{
  for (HopStartMode candidate : {HopStartMode::Fixed, HopStartMode::Measured})
  {
    if (text == toString(candidate))
    {
      *mode = candidate;
      return true;
    }
  }
  return false;
}

std::string HopStartPilotParams::validate() const
{
  return checkFields("hop start pilot", *this).error();
}

std::string EkfRolloutParams::validate() const
{
  // The nested structs under the keys the planner reads them by (visitFields(EkfRolloutParams&)).
  const std::string pilot_error =
      hop_start == HopStartMode::Measured
          ? checkFieldsUnder("hop start pilot", "ekf_hop_start_pilot_", hop_start_pilot).error()
          : std::string();
  return FieldCheck("ekf rollout")
      .include(checkFieldsUnder("ekf", "ekf/", filter).error())
      .include(observations.noise.validate())
      .include(checkFieldsUnder("ideal observations", "ekf_", observations).error())
      .include(checkOwnFields("ekf rollout", *this).error())
      .include(pilot_error)
      .require(markers != nullptr, "'markers' must be set: belief model ekf needs a marker map")
      .error();
}

EkfRolloutParams EkfRolloutParams::atState(int state) const
{
  EkfRolloutParams result = *this;
  if (hop_start_by_state)
  {
    const auto found = hop_start_by_state->find(state);
    if (found != hop_start_by_state->end())
    {
      result.start_offset_position_std_m = found->second.start_offset_position_std_m;  // the belief's if anchored
      result.initial_position_std_m = found->second.initial_position_std_m;
      result.initial_heading_std_rad = found->second.initial_heading_std_rad;
    }
  }
  return result;
}

namespace
{
const EkfRolloutParams& validated(const EkfRolloutParams& params)
{
  const std::string error = params.validate();
  if (!error.empty())
  {
    throw std::invalid_argument(error);
  }
  return params;
}
}  // namespace

EkfRollout::EkfRollout(const EkfRolloutParams& params)
  : params_(validated(params)),
    filter_(params_.filter),
    odometry_period_s_(1.0 / params.odometry_rate_hz),
    camera_period_s_(1.0 / params.camera_rate_hz),
    sensors_(odometry_period_s_, camera_period_s_)
{
  observations_.reserve(params_.markers->markers().size());
  filter_.setGatedReasons(false);  // observe() counts the statuses only
}

Velocity2D EkfRollout::reading(double distance_m, double turn_rad, double period_s, RandomSource& rng) const
{
  // As UnicycleSimulator::takeVelocityReading: the mean velocity really flown over the period, plus noise.
  Velocity2D velocity;
  if (period_s > 0.0)
  {
    velocity.linear = distance_m / period_s + rng.standardNormal() * params_.reading_noise_linear_mps;
    velocity.angular = turn_rad / period_s + rng.standardNormal() * params_.reading_noise_angular_radps;
  }
  return velocity;
}

void EkfRollout::observe(double time_s, const Pose2D& truth, RandomSource& rng, EkfRolloutResult* result)
{
  const MarkerMap& markers = *params_.markers;
  sampleIdealObservations(observation::cameraPose(truth, params_.filter.ekf.camera_in_base), markers,
                          params_.observations, rng, params_.line_of_sight, &observations_);
  CorrectionCounts counts;
  correctWithFrame(filter_, time_s, observations_, markers, &counts);
  result->observations += counts.observations;
  result->corrections_accepted += counts.accepted;
}

Pose2D EkfRollout::startBelief(const Pose2D& s, double dt_s, RandomSource& rng, EkfRolloutResult* result)
{
  // The offset from s where the previous phase left the drone (the truth's, or with belief_anchored_start the
  // belief's), and the belief's error there from the filter's own N(0, P0) (a consistent filter); drawn again
  // while the true footprint is not free. No offset draws when off, so those rollouts are as before.
  const double so = params_.start_offset_position_std_m;
  const double sto = params_.start_offset_heading_std_rad;
  const double sp = params_.initial_position_std_m;
  const double sh = params_.initial_heading_std_rad;
  Pose2D start = s;  // the truth
  double error_x = 0.0, error_y = 0.0, error_theta = 0.0;
  for (int draw = 0; draw < kStartDraws; ++draw)
  {
    Pose2D anchored = s;
    if (so > 0.0)
    {
      anchored.x += so * rng.standardNormal();
      anchored.y += so * rng.standardNormal();
    }
    if (sto > 0.0 && !params_.heading_aimed_by_belief)
    {
      anchored.theta = wrapAngle(anchored.theta + sto * rng.standardNormal());
    }
    error_x = sp * rng.standardNormal();  // drawn in this order (x, y, heading) in every mode
    error_y = sp * rng.standardNormal();
    error_theta = sh * rng.standardNormal();
    if (params_.heading_aimed_by_belief)
    {
      anchored.theta = wrapAngle(s.theta - error_theta);  // the turn in place aimed the belief, not the truth, at s'
    }
    start = anchored;
    if (params_.belief_anchored_start)
    {
      start.x -= error_x;
      start.y -= error_y;
    }
    if (!params_.start_free || params_.start_free(start.x, start.y))
    {
      break;
    }
  }
  const Pose2D belief{start.x + error_x, start.y + error_y, wrapAngle(start.theta + error_theta)};
  const Eigen::Matrix3d p0 = Eigen::Vector3d(sp * sp, sp * sp, sh * sh).asDiagonal();
  const long warmup_steps = static_cast<long>(params_.warmup_s / dt_s + 0.5);
  const double t0 = -warmup_steps * dt_s;
  filter_.initialize(belief, p0, t0);  // valid by construction: finite pose, P0 > 0
  sensors_.restart(t0);
  // Warm-up: hovering at s (the true pose held), readings of zero motion plus their noise, frames as in flight.
  for (long step = 1; step <= warmup_steps; ++step)
  {
    const double time_s = t0 + step * dt_s;
    if (sensors_.readingDue(time_s))
    {
      filter_.addVelocityReading(time_s, reading(0.0, 0.0, odometry_period_s_, rng));
    }
    if (sensors_.frameDue(time_s))
    {
      observe(time_s, start, rng, result);
    }
  }
  if (warmup_steps > 0)
  {
    filter_.predictTo(0.0);
  }
  return start;
}

EkfRolloutResult EkfRollout::fly(const Pose2D& start, const Pose2D& target, const ControllerParams& controller_params,
                                 double dt_s, double max_time_s, const NoisyUnicycle& motion, RandomSource& rng,
                                 const StepVisitor& visit)
{
  EkfRolloutResult result;
  const Pose2D truth = startBelief(start, dt_s, rng, &result);
  clock_s_ = 0.0;
  flown_distance_m_ = flown_turn_rad_ = flown_time_s_ = 0.0;
  run(truth, target, controller_params, dt_s, max_time_s, motion, rng, visit, Steering::ToTarget, &result);
  return result;
}

EkfRolloutResult EkfRollout::flyOn(const Pose2D& truth, const Pose2D& target, const ControllerParams& controller_params,
                                   double dt_s, double max_time_s, const NoisyUnicycle& motion, RandomSource& rng,
                                   const StepVisitor& visit)
{
  EkfRolloutResult result;
  run(truth, target, controller_params, dt_s, max_time_s, motion, rng, visit, Steering::ToTarget, &result);
  return result;
}

EkfRolloutResult EkfRollout::holdOn(const Pose2D& truth, const Pose2D& target,
                                    const ControllerParams& controller_params, double dt_s, double max_time_s,
                                    const NoisyUnicycle& motion, RandomSource& rng, const StepVisitor& visit)
{
  EkfRolloutResult result;
  run(truth, target, controller_params, dt_s, max_time_s, motion, rng, visit, Steering::Hold, &result);
  return result;
}

EkfRolloutResult EkfRollout::hover(const Pose2D& truth, double dt_s, double max_time_s, const NoisyUnicycle& motion,
                                   RandomSource& rng, const StepVisitor& visit)
{
  EkfRolloutResult result;
  ControllerParams unused;
  run(truth, truth, unused, dt_s, max_time_s, motion, rng, visit, Steering::Hover, &result);
  return result;
}

double EkfRollout::positionStd() const
{
  return beliefPositionStd(filter_.filter().covariance());
}

void EkfRollout::run(Pose2D truth, const Pose2D& target, const ControllerParams& controller_params, double dt_s,
                     double max_time_s, const NoisyUnicycle& motion, RandomSource& rng, const StepVisitor& visit,
                     Steering steering, EkfRolloutResult* result)
{
  SwitchingController controller(controller_params);
  controller.setTarget(target, filter_.extrapolatedPoseTo(clock_s_));  // it starts from what it believes

  ClosedLoopResult& flight = result->flight;
  const double t0 = clock_s_;
  const long max_steps = static_cast<long>(max_time_s / dt_s + 0.5);
  for (long step = 0; step < max_steps; ++step)
  {
    // The node publishes the filter's estimate extrapolated to now; the controller acts on that.
    const Pose2D belief = filter_.extrapolatedPoseTo(clock_s_);
    const ControlOutput out = steering == Steering::Hover ? ControlOutput{} : controller.update(belief, dt_s);
    const double error_x = belief.x - truth.x;
    const double error_y = belief.y - truth.y;
    const double error_theta = wrapAngle(belief.theta - truth.theta);
    result->sum_sq_position_error_m2 += error_x * error_x + error_y * error_y;
    result->sum_sq_heading_error_rad2 += error_theta * error_theta;
    ++result->control_steps;
    if (out.mode == ControlMode::Arrived)
    {
      flight.arrived = true;
      if (steering == Steering::ToTarget)
      {
        break;
      }
    }
    else if (steering == Steering::Hold)
    {
      flight.arrived = false;
    }
    const Velocity2D actual = motion.actualVelocity(out.command, dt_s, rng);  // eq. 3-4
    truth = unicycle::propagate(truth, actual, dt_s);
    flown_distance_m_ += actual.linear * dt_s;
    flown_turn_rad_ += actual.angular * dt_s;
    flown_time_s_ += dt_s;
    flight.steps = step + 1;
    clock_s_ = t0 + flight.steps * dt_s;
    const double time_s = clock_s_;
    if (sensors_.readingDue(time_s))
    {
      filter_.addVelocityReading(time_s, reading(flown_distance_m_, flown_turn_rad_, flown_time_s_, rng));
      flown_distance_m_ = flown_turn_rad_ = flown_time_s_ = 0.0;
    }
    if (sensors_.frameDue(time_s))
    {
      observe(time_s, truth, rng, result);
    }
    if (!visit(flight.steps * dt_s, truth, out))
    {
      flight.stopped_by_visitor = true;
      break;
    }
  }
  flight.final_pose = truth;
  flight.time_s = flight.steps * dt_s;
  flight.final_error = targetError(truth, target);  // the truth, not the belief
  const Pose2D belief = filter_.extrapolatedPoseTo(clock_s_);
  result->final_belief_error = {belief.x - truth.x, belief.y - truth.y, wrapAngle(belief.theta - truth.theta)};
  result->final_covariance = filter_.filter().covariance();
}

}  // namespace core
}  // namespace uav_mdp_nav
