#pragma once

// A two-input priority mux for the Bebop's command (Debian has no twist_mux): an operator's teleop command beats
// the autonomy's while it is fresher than teleop_timeout_s; once teleop falls silent the autonomy's command, if
// fresher than its own timeout, is sent again; with neither, the zero command (the Bebop hovers).
#include "uav_mdp_nav/core/bebop/bebop_command_scaling.h"

namespace uav_mdp_nav
{
namespace core
{
/// Which input the sent command comes from.
enum class CommandSource
{
  None,      ///< neither is fresh: the zero command
  Autonomy,  ///< cmd_vel (the navigation stack's)
  Teleop,    ///< teleop/cmd_vel (an operator's)
};

const char* toString(CommandSource source);  ///< "none", "autonomy", "teleop"

/// The mux's choice.
struct MuxSelection
{
  CommandSource source = CommandSource::None;
  BebopCommand command;  ///< zero for CommandSource::None
};

/// Keeps the latest command of each input with its arrival time. Time is an argument (docs/style.md 2).
class CommandMux
{
public:
  /// Both timeouts > 0 (s); throws std::invalid_argument otherwise.
  CommandMux(double autonomy_timeout_s, double teleop_timeout_s);

  void setAutonomy(const BebopCommand& command, double time_s);
  void setTeleop(const BebopCommand& command, double time_s);

  /// An autonomy command arrived within autonomy_timeout_s of time_s.
  bool autonomyFresh(double time_s) const;
  /// A teleop command arrived within teleop_timeout_s of time_s.
  bool teleopFresh(double time_s) const;
  /// An autonomy command has ever arrived.
  bool hasAutonomy() const { return autonomy_.has_command; }
  /// A teleop command has ever arrived.
  bool hasTeleop() const { return teleop_.has_command; }

  MuxSelection select(double time_s) const;

private:
  struct Input
  {
    BebopCommand command;
    double time_s = 0.0;
    bool has_command = false;

    bool freshAt(double now_s, double timeout_s) const { return has_command && now_s - time_s <= timeout_s; }
  };

  double autonomy_timeout_s_, teleop_timeout_s_;
  Input autonomy_, teleop_;
};

}  // namespace core
}  // namespace uav_mdp_nav
