#include "uav_mdp_nav/core/motion/closed_loop.h"

#include <cmath>
#include <sstream>
#include <vector>

namespace uav_mdp_nav
{
namespace core
{
std::string EstimationErrorParams::validate() const
{
  return checkFields("estimation error", *this).error();
}

std::string ClosedLoopConfig::validate() const
{
  std::ostringstream error;
  if (!(std::isfinite(dt_s) && dt_s > 0.0))
  {
    error << "closed loop 'dt_s' must be finite and > 0, got " << dt_s;
  }
  else if (!(std::isfinite(max_time_s) && max_time_s > 0.0))
  {
    error << "closed loop 'max_time_s' must be finite and > 0, got " << max_time_s;
  }
  return error.str().empty() ? estimation_error.validate() : error.str();
}

ClosedLoopResult flyClosedLoop(const Pose2D& start, const Pose2D& target, const ControllerParams& params,
                               const ClosedLoopConfig& config, const NoisyUnicycle* noise, RandomSource* rng,
                               std::vector<TrajectorySample>* trajectory)
{
  if (trajectory != nullptr)
  {
    trajectory->push_back({0.0, start, ControlOutput{}});
  }
  return flyClosedLoop(start, target, params, config, noise, rng,
                       [trajectory](double time_s, const Pose2D& pose, const ControlOutput& out)
                       {
                         if (trajectory != nullptr)
                         {
                           trajectory->push_back({time_s, pose, out});
                         }
                         return true;
                       });
}

}  // namespace core
}  // namespace uav_mdp_nav
