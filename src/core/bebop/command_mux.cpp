#include "uav_mdp_nav/core/bebop/command_mux.h"

#include <stdexcept>
#include <string>

namespace uav_mdp_nav
{
namespace core
{
const char* toString(CommandSource source)
{
  switch (source)
  {
    case CommandSource::Autonomy:
      return "autonomy";
    case CommandSource::Teleop:
      return "teleop";
    case CommandSource::None:
      break;
  }
  return "none";
}

CommandMux::CommandMux(double autonomy_timeout_s, double teleop_timeout_s)
  : autonomy_timeout_s_(autonomy_timeout_s), teleop_timeout_s_(teleop_timeout_s)
{
  if (!(autonomy_timeout_s > 0.0) || !(teleop_timeout_s > 0.0))
  {
    throw std::invalid_argument("command mux: the timeouts must be > 0 s, got cmd_vel_timeout_s " +
                                std::to_string(autonomy_timeout_s) + ", teleop_timeout_s " +
                                std::to_string(teleop_timeout_s));
  }
}

void CommandMux::setAutonomy(const BebopCommand& command, double time_s)
{
  autonomy_ = {command, time_s, true};
}

void CommandMux::setTeleop(const BebopCommand& command, double time_s)
{
  teleop_ = {command, time_s, true};
}

bool CommandMux::autonomyFresh(double time_s) const
{
  return autonomy_.freshAt(time_s, autonomy_timeout_s_);
}

bool CommandMux::teleopFresh(double time_s) const
{
  return teleop_.freshAt(time_s, teleop_timeout_s_);
}

MuxSelection CommandMux::select(double time_s) const
{
  if (teleopFresh(time_s))
  {
    return {CommandSource::Teleop, teleop_.command};
  }
  if (autonomyFresh(time_s))
  {
    return {CommandSource::Autonomy, autonomy_.command};
  }
  return {};
}

}  // namespace core
}  // namespace uav_mdp_nav
