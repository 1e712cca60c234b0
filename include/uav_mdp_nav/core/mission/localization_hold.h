#pragma once

// The mission executive's answer to bad localization, ROS-free: hold the drone still while the belief is missing,
// stale or too uncertain; after a gap or a jump (the localizer died and respawned at its initial pose) reset it to
// the last good belief and wait until a belief confirms the reset; then resume, or give up after a timeout.
#include <limits>
#include <string>

#include <Eigen/Core>

#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/core/common/pose2d.h"

namespace uav_mdp_nav
{
namespace core
{
/// Settings of the hold (declared in visitFields below). Not parameters of a node: MissionSupervisorParams::
/// holdParams() derives them from the supervisor's.
/// sqrt of the largest eigenvalue of the covariance's x-y block: the belief's position std along its worst axis,
/// what the hold compares with max_position_std_m.
double beliefPositionStd(const Eigen::Matrix3d& covariance);

struct LocalizationHoldParams
{
  double recovery_timeout_s = 30.0;
  bool reinitialize = true;
  double reset_confirm_radius_m = 0.6;
  double reset_settle_s = 0.2;
  double reset_retry_s = 2.0;

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const;
};

/// The hold's declared fields: their rules validate it.
template <typename Visitor>
void visitFields(LocalizationHoldParams& p, Visitor& v)
{
  v.field(param("recovery_timeout_s", "s", "a hold longer than this gives up").positive(), p.recovery_timeout_s);
  v.field(param("reinitialize", "", "after a gap or a jump, reset the localizer to the last good belief"),
          p.reinitialize);
  v.field(
      param("reset_confirm_radius_m", "m", "a belief this close to the reset pose confirms the reset ...").positive(),
      p.reset_confirm_radius_m);
  v.field(param("reset_settle_s", "s", "... when received at least this long after it was sent").nonNegative(),
          p.reset_settle_s);
  v.field(param("reset_retry_s", "s", "an unconfirmed reset is sent again after this long").positive(),
          p.reset_retry_s);
}

/// What the executive must do at this step.
enum class HoldAction
{
  Fly,        ///< localization is fine: follow the policy
  StartHold,  ///< stop the drone now (reason() says why)
  Wait,       ///< keep holding
  SendReset,  ///< publish the reset (initialpose) and call resetSent() if it went out
  Resume,     ///< localization is back: re-attach to the nearest state and go on
  Abort,      ///< not recovered in time (reason() says why)
};
const char* toString(HoldAction action);

/// What the executive knows of localization at one step.
struct LocalizationSample
{
  std::string problem;          ///< why the belief cannot be trusted now; empty: it can
  bool needs_reset = false;     ///< the problem is a gap or a jump (restarted localizer), not mere uncertainty
  bool reset_listener = false;  ///< the localizer subscribes the reset topic (a respawned one has connected)
  Pose2D belief;                ///< the latest belief ...
  double belief_time_s = -std::numeric_limits<double>::infinity();  ///< ... and when it arrived
};

/// The hold's state machine. Time is an argument (docs/style.md 2).
class LocalizationHold
{
public:
  /// Throws std::invalid_argument on invalid params.
  explicit LocalizationHold(const LocalizationHoldParams& params = {});

  /// One step at now_s.
  HoldAction update(const LocalizationSample& sample, double now_s);

  /// The reset to `pose` went out at now_s (after SendReset).
  void resetSent(const Pose2D& pose, double now_s);

  bool holding() const { return holding_; }
  /// Seconds since the hold started (0 when not holding).
  double holdSeconds(double now_s) const { return holding_ ? now_s - hold_start_s_ : 0.0; }
  /// Why it holds (StartHold, Wait) or why it gave up (Abort).
  const std::string& reason() const { return reason_; }

private:
  bool resetConfirmed(const LocalizationSample& sample) const;

  LocalizationHoldParams params_;
  bool holding_ = false;
  bool needs_reset_ = false;
  bool reset_sent_ = false;
  double hold_start_s_ = 0.0;
  double reset_time_s_ = 0.0;
  Pose2D reset_pose_;
  std::string hold_reason_;
  std::string reason_;
};

}  // namespace core
}  // namespace uav_mdp_nav
