#pragma once

// A growing trajectory for display (rviz Path, plots): keeps a pose only when the drone moved or turned enough, or
// enough time passed, so a long mission stays a few thousand poses. Restarts when time jumps back (a bag that
// loops, a simulator restarted), so a replayed mission does not draw a line from its end back to its start.
#include <cstddef>
#include <deque>
#include <string>

#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/core/common/pose2d.h"

namespace uav_mdp_nav
{
namespace core
{
struct TrajectoryDecimatorParams
{
  double min_distance_m = 0.02;         ///< keep a pose once the drone moved this far from the last kept one
  double min_heading_change_rad = 0.1;  ///< ... or turned this much (turns in place show too)
  double max_interval_s = 1.0;          ///< ... or this much time passed (0: never by time alone)
  double time_jump_back_s = 0.5;        ///< a stamp this much older than the newest seen restarts the trajectory
  std::size_t max_poses = 20000;        ///< the oldest poses are dropped beyond this

  /// Empty when valid, else a message naming the field.
  std::string validate() const;
};

/// The declaration of TrajectoryDecimatorParams' fields (common/param_fields.h): the keys of
/// config/mission_visualizer.yaml.
template <typename Visitor>
void visitFields(TrajectoryDecimatorParams& p, Visitor& v)
{
  v.field(
      param("min_distance_m", "m", "keep a pose once the drone moved this far from the last kept one").nonNegative(),
      p.min_distance_m);
  v.field(param("min_heading_change_rad", "rad", "... or turned this much").nonNegative(), p.min_heading_change_rad);
  v.field(param("max_interval_s", "s", "... or this much time passed (0: never by time alone)").nonNegative(),
          p.max_interval_s);
  v.field(param("time_jump_back_s", "s", "a stamp this much older than the newest restarts the trajectory").positive(),
          p.time_jump_back_s);
  v.field(param("max_poses", "", "the oldest poses are dropped beyond this").atLeast(2), p.max_poses);
}

/// A kept pose and its time (s, any epoch: the caller's clock).
struct StampedPose2D
{
  double t = 0.0;
  Pose2D pose;
};

class TrajectoryDecimator
{
public:
  enum class Result
  {
    Kept,        ///< the pose was appended
    Skipped,     ///< too close in space and time to the last kept pose
    Restarted,   ///< time jumped back: the trajectory was cleared and restarted with this pose
    Rejected,    ///< a non-finite time or pose field: ignored
    OutOfOrder,  ///< slightly older than the newest pose (within time_jump_back_s): ignored
  };

  /// @throws std::invalid_argument naming the field when params are invalid.
  explicit TrajectoryDecimator(const TrajectoryDecimatorParams& params = TrajectoryDecimatorParams());

  Result add(double t, const Pose2D& pose);
  void clear();

  const std::deque<StampedPose2D>& poses() const { return poses_; }
  std::size_t restarts() const { return restarts_; }

private:
  TrajectoryDecimatorParams params_;
  std::deque<StampedPose2D> poses_;
  double newest_t_ = 0.0;
  bool has_newest_ = false;
  std::size_t restarts_ = 0;
};

}  // namespace core
}  // namespace uav_mdp_nav
