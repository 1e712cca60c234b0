#include "uav_mdp_nav/core/visualization/trajectory_decimator.h"

#include <cmath>
#include <stdexcept>

#include "uav_mdp_nav/core/common/field_check.h"

namespace uav_mdp_nav
{
namespace core
{
std::string TrajectoryDecimatorParams::validate() const
{
  return checkFields("trajectory parameter", *this).error();
}

TrajectoryDecimator::TrajectoryDecimator(const TrajectoryDecimatorParams& params) : params_(params)
{
  const std::string error = params_.validate();
  if (!error.empty())
  {
    throw std::invalid_argument(error);
  }
}

TrajectoryDecimator::Result TrajectoryDecimator::add(double t, const Pose2D& pose)
{
  if (!std::isfinite(t) || !std::isfinite(pose.x) || !std::isfinite(pose.y) || !std::isfinite(pose.theta))
  {
    return Result::Rejected;
  }
  Result kept = Result::Kept;
  if (has_newest_ && t < newest_t_)
  {
    if (newest_t_ - t < params_.time_jump_back_s)
    {
      return Result::OutOfOrder;  // two publishers' jitter, not a new run
    }
    poses_.clear();
    ++restarts_;
    kept = Result::Restarted;
  }
  has_newest_ = true;
  newest_t_ = t;
  if (!poses_.empty())
  {
    const StampedPose2D& last = poses_.back();
    const bool moved = std::hypot(pose.x - last.pose.x, pose.y - last.pose.y) >= params_.min_distance_m;
    const bool turned = std::abs(wrapAngle(pose.theta - last.pose.theta)) >= params_.min_heading_change_rad;
    const bool waited = params_.max_interval_s > 0.0 && t - last.t >= params_.max_interval_s;
    if (!moved && !turned && !waited)
    {
      return Result::Skipped;
    }
  }
  poses_.push_back({t, pose});
  while (poses_.size() > params_.max_poses)
  {
    poses_.pop_front();
  }
  return kept;
}

void TrajectoryDecimator::clear()
{
  poses_.clear();
  has_newest_ = false;
}

}  // namespace core
}  // namespace uav_mdp_nav
