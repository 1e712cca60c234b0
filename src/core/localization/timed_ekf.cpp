#include "uav_mdp_nav/core/localization/timed_ekf.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace uav_mdp_nav
{
namespace core
{
namespace
{
/// Observations kept for re-fusing in one reading period: 4 Hz readings and 30 Hz frames of a few markers need
/// tens; more means the readings stopped, and the period is closed where it is.
constexpr std::size_t kMaxPeriodObservations = 512;

TimedInputResult invalid(std::string reason)
{
  return {TimedInputStatus::Invalid, std::move(reason)};
}

/// Invalid naming the non-finite field of a velocity input, else Used.
TimedInputResult checkVelocity(const Velocity2D& velocity, const char* what)
{
  if (!std::isfinite(velocity.linear))
  {
    return invalid(std::string(what) + " has non-finite 'linear'");
  }
  if (!std::isfinite(velocity.angular))
  {
    return invalid(std::string(what) + " has non-finite 'angular'");
  }
  return {};
}
}  // namespace

const char* toString(TimedInputStatus status)
{
  switch (status)
  {
    case TimedInputStatus::Used:
      return "used";
    case TimedInputStatus::Stale:
      return "stale";
    case TimedInputStatus::Invalid:
      return "invalid";
  }
  return "unknown";
}

std::string TimedEkfParams::validate() const
{
  return checkFields("timed ekf", *this).error();
}

TimedEkf::TimedEkf(const TimedEkfParams& params) : params_(params), ekf_(params.ekf)
{
  const std::string error = params_.validate();
  if (!error.empty())
  {
    throw std::invalid_argument(error);
  }
}

std::string TimedEkf::initialize(const Pose2D& pose, const Eigen::Matrix3d& covariance, std::optional<double> time_s)
{
  if (time_s && !std::isfinite(*time_s))
  {
    return "initialize: 'time_s' must be finite";
  }
  const std::string error = ekf_.initialize(pose, covariance);
  if (!error.empty())
  {
    return error;
  }
  time_s_ = time_s;
  last_correction_s_.reset();
  held_velocity_ = {};
  period_start_.reset();
  period_observations_.clear();
  if (time_s_)
  {
    startPeriod();  // the first reading covers the time since
  }
  return {};
}

void TimedEkf::startPeriod()
{
  period_start_ = PeriodStart{ekf_, *time_s_, last_correction_s_};
  period_observations_.clear();
}

void TimedEkf::addUnknownMotion(double duration_s, double span_s)
{
  // A velocity error of missed_reading_std_* held over the span leaves the position along the heading and the
  // heading off by std x span. Spread over the span as a random walk of the same end variance, so that the
  // observations inside it are fused against a covariance that grows as the unknown motion does.
  const double theta = ekf_.pose().theta;
  const double scale = std::sqrt(duration_s * span_s);
  Eigen::Matrix<double, 3, 2> g = Eigen::Matrix<double, 3, 2>::Zero();
  g(0, 0) = scale * std::cos(theta);
  g(1, 0) = scale * std::sin(theta);
  g(2, 1) = scale;
  const Eigen::Vector2d std_dev(params_.missed_reading_std_linear_mps, params_.missed_reading_std_angular_radps);
  const Eigen::Matrix3d covariance = ekf_.covariance() + g * std_dev.cwiseProduct(std_dev).asDiagonal() * g.transpose();
  ekf_.initialize(ekf_.pose(), covariance);  // still symmetric positive definite: only grown
}

void TimedEkf::replayPeriod(const Velocity2D& velocity, double uncovered_until_s)
{
  ekf_ = period_start_->ekf;
  time_s_ = period_start_->time_s;
  last_correction_s_ = period_start_->last_correction_s;
  held_velocity_ = velocity;
  const double uncovered_span_s = uncovered_until_s - *time_s_;
  const auto predictThrough = [&](double time_s)
  {
    const double from_s = *time_s_;
    predictTo(time_s);
    const double unknown_s = std::min(time_s, uncovered_until_s) - from_s;
    if (unknown_s > 0.0 && ekf_.initialized())
    {
      addUnknownMotion(unknown_s, uncovered_span_s);
    }
  };
  for (const FusedObservation& fused : period_observations_)
  {
    // Valid inputs, stamps in order and not before the period's start: they were fused so before.
    predictThrough(fused.time_s);
    if (ekf_.correct(fused.observation, fused.landmark).status == CorrectionStatus::Accepted)
    {
      last_correction_s_ = std::max(last_correction_s_.value_or(fused.time_s), fused.time_s);
    }
  }
  predictThrough(uncovered_until_s);
}

TimedInputResult TimedEkf::checkStamp(double time_s, const char* what) const
{
  if (!std::isfinite(time_s))
  {
    return invalid(std::string(what) + " has a non-finite stamp");
  }
  if (time_s_ && time_s < *time_s_ - params_.stale_tolerance_s)
  {
    std::ostringstream reason;
    reason << "stale " << what << ": stamped " << (*time_s_ - time_s) << " s before the filter's time (tolerance "
           << params_.stale_tolerance_s << " s)";
    return {TimedInputStatus::Stale, reason.str()};
  }
  return {};
}

std::string TimedEkf::predictFilter(EkfLocalizer& ekf, const Velocity2D& velocity, double dt, double max_step_s)
{
  const int steps = static_cast<int>(std::ceil(dt / max_step_s));
  for (int i = 0; i < steps; ++i)
  {
    const std::string error = ekf.predict(velocity, dt / steps);
    if (!error.empty())
    {
      return error;
    }
  }
  return {};
}

TimedInputResult TimedEkf::predictTo(double time_s)
{
  if (!std::isfinite(time_s))
  {
    return invalid("predict: non-finite time");
  }
  if (!time_s_)
  {
    time_s_ = time_s;  // the first stamp starts the clock: nothing to predict over yet
    return {};
  }
  if (time_s <= *time_s_)
  {
    return {};
  }
  const std::string error = predictFilter(ekf_, held_velocity_, time_s - *time_s_, params_.max_prediction_step_s);
  if (!error.empty())
  {
    return invalid(error);
  }
  time_s_ = time_s;
  return {};
}

TimedInputResult TimedEkf::checkVelocityInput(double time_s, const Velocity2D& velocity, const char* what) const
{
  const TimedInputResult value = checkVelocity(velocity, what);
  return value.used() ? checkStamp(time_s, what) : value;
}

TimedInputResult TimedEkf::addVelocityReading(double time_s, const Velocity2D& velocity)
{
  TimedInputResult result = checkVelocityInput(time_s, velocity, "velocity reading");
  if (!result.used())
  {
    return result;
  }
  // The reading is the mean over the period ending at time_s: it describes the motion since the previous reading
  // better than the velocity held so far, also where observations already moved the filter's clock on.
  // (A reading stamped at or before the previous one, within the stale tolerance, has no period of its own.)
  const bool new_period = !period_start_ || time_s > period_start_->time_s;
  if (period_start_ && new_period)
  {
    const double period_s = params_.reading_period_s;
    const bool readings_lost = period_s > 0.0 && time_s - period_start_->time_s > 1.5 * period_s;
    replayPeriod(velocity, readings_lost ? time_s - period_s : period_start_->time_s);
  }
  else
  {
    held_velocity_ = velocity;
  }
  result = predictTo(time_s);
  if (result.used() && new_period && time_s_)
  {
    startPeriod();
  }
  return result;
}

TimedInputResult TimedEkf::addVelocityCommand(double time_s, const Velocity2D& velocity)
{
  TimedInputResult result = checkVelocityInput(time_s, velocity, "velocity command");
  if (!result.used())
  {
    return result;
  }
  result = predictTo(time_s);  // the previous command was in effect until now
  if (result.used())
  {
    held_velocity_ = velocity;
    period_start_.reset();  // a command holds from its stamp: nothing to re-predict
    period_observations_.clear();
  }
  return result;
}

TimedCorrectionResult TimedEkf::correct(double time_s, const MarkerObservation& observation,
                                        const Eigen::Vector2d& landmark)
{
  TimedCorrectionResult result;
  TimedInputResult input = checkStamp(time_s, "observation");
  if (input.used())
  {
    input = predictTo(time_s);
  }
  if (!input.used())
  {
    result.input = input.status;
    result.correction.reason = std::move(input.reason);
    return result;
  }
  result.correction = ekf_.correct(observation, landmark);
  if (period_start_ && result.correction.status != CorrectionStatus::Rejected)
  {
    if (period_observations_.size() >= kMaxPeriodObservations)
    {
      startPeriod();  // no reading for long (odometry lost): keep the estimate as it is, bound the memory
    }
    else
    {
      period_observations_.push_back({*time_s_, observation, landmark});  // fused again with the period's reading
    }
  }
  if (result.correction.status == CorrectionStatus::Accepted)
  {
    last_correction_s_ = std::max(last_correction_s_.value_or(time_s), time_s);
  }
  return result;
}

EkfLocalizer TimedEkf::extrapolatedTo(double time_s) const
{
  EkfLocalizer copy = ekf_;
  if (time_s_ && std::isfinite(time_s) && time_s > *time_s_)
  {
    predictFilter(copy, held_velocity_, time_s - *time_s_, params_.max_prediction_step_s);
  }
  return copy;
}

Pose2D TimedEkf::extrapolatedPoseTo(double time_s) const
{
  Pose2D pose = ekf_.pose();
  if (ekf_.initialized() && time_s_ && std::isfinite(time_s) && time_s > *time_s_)
  {
    // The same steps as predictFilter: EkfLocalizer::predict moves the mean by unicycle::propagate.
    const double dt = time_s - *time_s_;
    const int steps = static_cast<int>(std::ceil(dt / params_.max_prediction_step_s));
    for (int i = 0; i < steps; ++i)
    {
      pose = unicycle::propagate(pose, held_velocity_, dt / steps);
    }
  }
  return pose;
}

}  // namespace core
}  // namespace uav_mdp_nav
