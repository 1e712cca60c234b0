#include "uav_mdp_nav/core/localization/pinhole_camera.h"

#include <cmath>
#include <sstream>
#include <utility>

namespace uav_mdp_nav
{
namespace core
{
std::string PinholeCamera::validate() const
{
  return checkFields("camera", *this).error();
}

}  // namespace core
}  // namespace uav_mdp_nav
