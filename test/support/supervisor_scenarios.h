#pragma once

// Scripted missions for the MissionSupervisor: three states on a line, a drone that flies straight to the last
// target at a fixed speed and turns at a fixed rate, and a script of what goes wrong (markers lost, the drone
// stuck, a correction right after arrival). Both drivers (the in-process simulation's calls and the executive's
// ROS glue) fly the same script; their event sequences must agree.
#include <cmath>
#include <limits>
#include <vector>

#include "uav_mdp_nav/core/common/angles.h"
#include "uav_mdp_nav/core/mission/mission_supervisor.h"
#include "uav_mdp_nav/core/roadmap/hop.h"

namespace supervisor_scenarios
{
using namespace uav_mdp_nav::core;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDt = 0.1;  ///< s per step

/// States 1 (0, 0), 2 (2, 0), 3 (4, 0); the policy 1 -> 2 -> 3; each hop 4 s nominal with a 1 s turn before it.
inline FlightPlan linePlan()
{
  FlightPlan plan;
  plan.states = {{1, {0.0, 0.0}}, {2, {2.0, 0.0}}, {3, {4.0, 0.0}}};
  plan.next_state = {{1, 2}, {2, 3}, {3, -1}};
  for (const auto& [from, to] : {std::pair<int, int>{1, 2}, {2, 3}})
  {
    plan.hop_nominal_time_s[hopKey(from, to)] = 4.0;
    plan.hop_turn_time_s[hopKey(from, to)] = 1.0;
  }
  return plan;
}

/// What goes wrong, by time (s).
struct Script
{
  double lost_from_s = kInf;   ///< from here the belief's position std is lost_std_m ...
  double lost_until_s = kInf;  ///< ... until here
  double lost_std_m = 0.8;
  double stuck_from_s = kInf;  ///< the drone does not move in [stuck_from_s, stuck_until_s)
  double stuck_until_s = kInf;
  double goal_correction_m = 0.0;  ///< the belief moves this far along y 0.5 s after the first arrival at (4, 0)
  double collision_at_s = kInf;
};

/// The drone as the localizer sees it (the belief is the pose: no estimation error).
class ScriptedDrone
{
public:
  explicit ScriptedDrone(const Script& script) : script_(script) {}

  void apply(const SupervisorStep& step)
  {
    if (step.command == SupervisorCommand::SetTarget)
    {
      target_ = step.target;
      has_target_ = true;
      stopped_ = false;
    }
    else if (step.command == SupervisorCommand::Stop)
    {
      stopped_ = true;
    }
  }

  void advance(double t)
  {
    if (!has_target_ || stopped_ || (t >= script_.stuck_from_s && t < script_.stuck_until_s))
    {
      return;
    }
    const double dx = target_.x - pose_.x, dy = target_.y - pose_.y;
    const double distance = std::hypot(dx, dy);
    if (distance > 1e-9)
    {
      const double heading = std::atan2(dy, dx);
      if (std::abs(wrapAngle(heading - pose_.theta)) > 1e-9 && distance > 0.05)
      {
        turnTowards(heading);
        return;
      }
      const double move = std::min(distance, kSpeedMps * kDt);
      pose_.x += move * dx / distance;
      pose_.y += move * dy / distance;
      return;
    }
    turnTowards(target_.theta);
    if (arrived() && std::hypot(pose_.x - 4.0, pose_.y) < 1e-9 && first_goal_arrival_s_ == kInf)
    {
      first_goal_arrival_s_ = t;
    }
    if (t >= first_goal_arrival_s_ + 0.5 && !corrected_)
    {
      pose_.y += script_.goal_correction_m;
      corrected_ = true;
    }
  }

  bool arrived() const
  {
    return has_target_ && !stopped_ && std::hypot(target_.x - pose_.x, target_.y - pose_.y) < 1e-9 &&
           std::abs(wrapAngle(target_.theta - pose_.theta)) < 1e-9;
  }
  double positionStd(double t) const
  {
    return t >= script_.lost_from_s && t < script_.lost_until_s ? script_.lost_std_m : 0.05;
  }
  bool collided(double t) const { return t >= script_.collision_at_s; }
  const Pose2D& pose() const { return pose_; }
  const Pose2D& target() const { return target_; }
  double firstGoalArrival() const { return first_goal_arrival_s_; }

private:
  static constexpr double kSpeedMps = 0.5;
  static constexpr double kTurnRadps = 1.0;

  void turnTowards(double heading)
  {
    const double error = wrapAngle(heading - pose_.theta);
    pose_.theta =
        std::abs(error) <= kTurnRadps * kDt ? heading : wrapAngle(pose_.theta + std::copysign(kTurnRadps * kDt, error));
  }

  Script script_;
  Pose2D pose_{0.0, 0.0, 0.0};
  Pose2D target_;
  bool has_target_ = false;
  bool stopped_ = false;
  bool corrected_ = false;
  double first_goal_arrival_s_ = kInf;
};

/// One event the supervisor reported.
struct EventRecord
{
  long step = 0;
  SupervisorEvent event = SupervisorEvent::None;
  MissionEnd end = MissionEnd::None;
  int current_state = -1;
  int next_state = -1;
  bool operator==(const EventRecord& o) const
  {
    return step == o.step && event == o.event && end == o.end && current_state == o.current_state &&
           next_state == o.next_state;
  }
};

inline void record(long step, const SupervisorStep& s, const FollowerOutput& follower, std::vector<EventRecord>* out)
{
  if (s.event != SupervisorEvent::None)
  {
    out->push_back({step, s.event, s.end, follower.current_state, follower.next_state});
  }
}

inline std::string describe(const std::vector<EventRecord>& events)
{
  std::string text;
  for (const EventRecord& e : events)
  {
    text += std::to_string(e.step) + ":" + toString(e.event) +
            (e.end != MissionEnd::None ? std::string("/") + toString(e.end) : "") + "(" +
            std::to_string(e.current_state) + "->" + std::to_string(e.next_state) + ") ";
  }
  return text;
}

/// Flies the script as mission_simulation does (the belief of each step, then the step); at most max_steps.
/// approach: a pose goal's final approach from state 3 (null: none); final_pose: where the drone ended (null: not
/// asked).
inline std::vector<EventRecord> flyInProcess(const MissionSupervisorParams& params, const Script& script,
                                             long max_steps = 1200, const GoalApproach* approach = nullptr,
                                             Pose2D* final_pose = nullptr)
{
  MissionSupervisor supervisor(params);
  supervisor.setPlan(linePlan());
  ScriptedDrone drone(script);
  std::vector<EventRecord> events;
  supervisor.onBelief(drone.pose(), drone.positionStd(0.0), 0.0);
  const SupervisorStep& first = supervisor.start(3, 0.0, 0.0, approach);
  record(0, first, supervisor.follower(), &events);
  drone.apply(first);
  for (long k = 1; k <= max_steps && supervisor.flying(); ++k)
  {
    const double t = k * kDt;
    drone.advance(t);
    if (drone.collided(t))
    {
      supervisor.onCollision();
    }
    const SupervisorStep& s = superviseInProcess(supervisor, drone.pose(), drone.positionStd(t), drone.arrived(), t);
    record(k, s, supervisor.follower(), &events);
    drone.apply(s);
  }
  if (final_pose != nullptr)
  {
    *final_pose = drone.pose();
  }
  return events;
}

}  // namespace supervisor_scenarios
