#pragma once

// The operator's e-stop: the first trigger lands the drone at once and latches; while latched only the zero
// command is sent, whatever the mux holds. The latch opens on a reset once the drone reports landed, or with a
// restart of the adapter.
#include <optional>

#include "uav_mdp_nav/core/bebop/flight_state_gate.h"

namespace uav_mdp_nav
{
namespace core
{
class EstopLatch
{
public:
  /// Engages the latch; true the first time (send the landing now), false while already engaged.
  bool engage(double time_s);

  /// Opens the latch when `state` is landed; false (still engaged) otherwise or when not engaged.
  bool reset(std::optional<BebopFlyingState> state);

  bool engaged() const { return engaged_at_s_.has_value(); }
  /// When the latch engaged (none while open).
  std::optional<double> engagedAtS() const { return engaged_at_s_; }

private:
  std::optional<double> engaged_at_s_;
};

}  // namespace core
}  // namespace uav_mdp_nav
