#include "uav_mdp_nav/core/bebop/estop_latch.h"

namespace uav_mdp_nav
{
namespace core
{
bool EstopLatch::engage(double time_s)
{
  if (engaged_at_s_)
  {
    return false;
  }
  engaged_at_s_ = time_s;
  return true;
}

bool EstopLatch::reset(std::optional<BebopFlyingState> state)
{
  if (!engaged_at_s_ || state != BebopFlyingState::Landed)
  {
    return false;
  }
  engaged_at_s_.reset();
  return true;
}

}  // namespace core
}  // namespace uav_mdp_nav
