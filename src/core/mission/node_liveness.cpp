#include "uav_mdp_nav/core/mission/node_liveness.h"

#include <iomanip>
#include <sstream>

namespace uav_mdp_nav
{
namespace core
{
NodeLiveness::NodeLiveness(std::string node, std::string heard_as)
  : node_(std::move(node)), heard_as_(std::move(heard_as))
{
}

void NodeLiveness::heard(double time_s)
{
  heard_time_s_ = time_s;
}

void NodeLiveness::reset()
{
  heard_time_s_ = -std::numeric_limits<double>::infinity();
}

std::string NodeLiveness::lossReason(double now_s) const
{
  std::ostringstream why;
  why << node_ << ": no " << heard_as_ << " for " << std::fixed << std::setprecision(1) << now_s - heard_time_s_
      << " s";
  return why.str();
}

}  // namespace core
}  // namespace uav_mdp_nav
