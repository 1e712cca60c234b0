#include "uav_mdp_nav/core/mission/localization_hold.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace uav_mdp_nav
{
namespace core
{
double beliefPositionStd(const Eigen::Matrix3d& p)
{
  const double mean = 0.5 * (p(0, 0) + p(1, 1));
  const double half_diff = 0.5 * (p(0, 0) - p(1, 1));
  return std::sqrt(std::max(0.0, mean + std::sqrt(half_diff * half_diff + p(0, 1) * p(0, 1))));
}

std::string LocalizationHoldParams::validate() const
{
  return checkFields("localization hold", *this).error();
}

const char* toString(HoldAction action)
{
  switch (action)
  {
    case HoldAction::Fly:
      return "fly";
    case HoldAction::StartHold:
      return "start hold";
    case HoldAction::Wait:
      return "wait";
    case HoldAction::SendReset:
      return "send reset";
    case HoldAction::Resume:
      return "resume";
    case HoldAction::Abort:
      return "abort";
  }
  return "unknown";
}

LocalizationHold::LocalizationHold(const LocalizationHoldParams& params) : params_(params)
{
  const std::string error = params_.validate();
  if (!error.empty())
  {
    throw std::invalid_argument(error);
  }
}

HoldAction LocalizationHold::update(const LocalizationSample& sample, double now_s)
{
  if (!holding_)
  {
    if (sample.problem.empty())
    {
      return HoldAction::Fly;
    }
    holding_ = true;
    needs_reset_ = sample.needs_reset;
    reset_sent_ = false;
    hold_start_s_ = now_s;
    hold_reason_ = reason_ = sample.problem;
    return HoldAction::StartHold;
  }
  if (now_s - hold_start_s_ > params_.recovery_timeout_s)
  {
    std::ostringstream why;
    why << hold_reason_ << "; not recovered within localization_recovery_timeout_s (" << params_.recovery_timeout_s
        << " s): " << (sample.problem.empty() ? "the localizer's reset was not confirmed" : sample.problem);
    reason_ = why.str();
    holding_ = false;
    return HoldAction::Abort;
  }
  if (!sample.problem.empty())
  {
    if (sample.needs_reset)  // another gap or jump: whatever reset went out before is void
    {
      needs_reset_ = true;
      reset_sent_ = false;
    }
    return HoldAction::Wait;
  }
  if (needs_reset_ && params_.reinitialize)
  {
    if (reset_sent_ && !resetConfirmed(sample) && now_s - reset_time_s_ > params_.reset_retry_s)
    {
      reset_sent_ = false;  // lost, or the localizer rejected it: send it again
    }
    if (!reset_sent_)
    {
      // A respawned localizer that has not connected yet would lose the reset.
      return sample.reset_listener ? HoldAction::SendReset : HoldAction::Wait;
    }
    if (!resetConfirmed(sample))
    {
      return HoldAction::Wait;
    }
  }
  holding_ = false;
  needs_reset_ = false;
  reset_sent_ = false;
  reason_.clear();
  return HoldAction::Resume;
}

void LocalizationHold::resetSent(const Pose2D& pose, double now_s)
{
  reset_sent_ = true;
  reset_pose_ = pose;
  reset_time_s_ = now_s;
}

bool LocalizationHold::resetConfirmed(const LocalizationSample& sample) const
{
  return sample.belief_time_s > reset_time_s_ + params_.reset_settle_s &&
         std::hypot(sample.belief.x - reset_pose_.x, sample.belief.y - reset_pose_.y) < params_.reset_confirm_radius_m;
}

}  // namespace core
}  // namespace uav_mdp_nav
