#include "uav_mdp_nav/ros/mission_reporter.h"

#include <limits>

#include "uav_mdp_nav/ros/mission_conversions.h"

namespace uav_mdp_nav
{
namespace
{
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double valueAt(const std::unordered_map<int, double>& values, int state)
{
  const auto found = values.find(state);
  return found != values.end() ? found->second : kNaN;
}
}  // namespace

MissionReporter::MissionReporter(ros::NodeHandle nh, const std::string& map_frame, double status_rate_hz)
  : map_frame_(map_frame)
{
  status_pub_ = nh.advertise<uav_mdp_nav::MissionStatus>("mission/status", 10);
  status_.phase = uav_mdp_nav::MissionStatus::IDLE;
  status_.goal_state = status_.current_state = status_.next_state = -1;
  status_.predicted_success_probability = status_.estimated_time_left_s = kNaN;
  timer_ =
      nh.createWallTimer(ros::WallDuration(1.0 / status_rate_hz), [this](const ros::WallTimerEvent&) { publish(); });
}

void MissionReporter::publish()
{
  uav_mdp_nav::MissionStatus status;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    status = status_;
  }
  status.header.stamp = ros::Time::now();
  status.header.frame_id = map_frame_;
  status.phase_name = missionPhaseName(status.phase);
  status_pub_.publish(status);
}

void MissionReporter::begin(const std::string& algorithm, const std::string& message)
{
  {
    std::lock_guard<std::mutex> lock(mutex_);
    mission_start_ = ros::Time::now();
    status_ = uav_mdp_nav::MissionStatus();
    status_.algorithm = algorithm;
    status_.goal_state = status_.current_state = status_.next_state = -1;
    status_.goal.theta = kNaN;
    status_.predicted_success_probability = status_.estimated_time_left_s = kNaN;
  }
  setPhase(uav_mdp_nav::MissionStatus::PLANNING, message);
}

void MissionReporter::setPhase(std::uint8_t phase, const std::string& message)
{
  std::lock_guard<std::mutex> lock(mutex_);
  status_.phase = phase;
  status_.message = message;
  status_.elapsed_s = (ros::Time::now() - mission_start_).toSec();
}

void MissionReporter::setGoal(int goal_state, double x, double y, double heading_rad)
{
  std::lock_guard<std::mutex> lock(mutex_);
  status_.goal_state = goal_state;
  status_.goal.x = x;
  status_.goal.y = y;
  status_.goal.theta = heading_rad;
}

NavigateToStateFeedback MissionReporter::progress(const core::FollowerOutput& out, const core::PlanReply& plan,
                                                  std::uint32_t reattachments, const std::string& message)
{
  const double success_probability = valueAt(plan.success_probability, out.current_state);
  const double time_left_s =
      out.phase == core::FollowerPhase::FinalAlign ? 0.0 : valueAt(plan.time_to_goal_s, out.current_state);
  const std::uint8_t phase = statusPhase(out.phase);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    status_.current_state = out.current_state;
    status_.next_state = out.next_state;
    status_.predicted_success_probability = success_probability;
    status_.estimated_time_left_s = time_left_s;
    status_.reattachments = reattachments;
  }
  setPhase(phase, message);
  NavigateToStateFeedback feedback;
  feedback.current_state = out.current_state;
  feedback.next_state = out.next_state;
  feedback.predicted_success_probability = success_probability;
  feedback.estimated_time_left_s = time_left_s;
  feedback.phase = missionPhaseName(phase);
  feedback.reattachments = reattachments;
  return feedback;
}

void MissionReporter::logStep(const core::SupervisorStep& step, const core::FollowerOutput& out,
                              const core::PlanReply& plan, std::uint32_t reattachments,
                              const core::MissionSupervisorParams& params)
{
  using core::SupervisorEvent;
  if (step.event == SupervisorEvent::Holding)
  {
    ROS_WARN("mission_executive: HOLDING: %s (localization waited for up to %.0f s, a node up to %.0f s)",
             step.reason.c_str(), params.localization_recovery_timeout_s, params.node_loss_abort_s);
    setPhase(uav_mdp_nav::MissionStatus::HOLDING, "holding: " + step.reason);
  }
  else if (step.command == core::SupervisorCommand::SendReset)
  {
    ROS_WARN(
        "mission_executive: re-initialising localization on initialpose at the last good belief (%.2f, %.2f, "
        "%.2f), position std +%.2f m",
        step.reset_pose.x, step.reset_pose.y, step.reset_pose.theta, params.reinit_position_std_m);
  }
  else if (step.event == SupervisorEvent::Reattached)
  {
    ROS_WARN("mission_executive: %s (re-attachment %u)", step.reason.c_str(), reattachments);
  }
  else if (step.event == SupervisorEvent::Resumed)
  {
    ROS_INFO("mission_executive: back after HOLDING: re-attached to state %d", out.current_state);
  }
  else if (step.event == SupervisorEvent::Hopping)
  {
    const double p_here = valueAt(plan.success_probability, out.current_state);
    const double p_next = valueAt(plan.success_probability, out.next_state);
    ROS_INFO("mission_executive: hop %d -> %d (p %.3f; success from here %.3f), re-attachments %u", out.current_state,
             out.next_state, p_next > 0.0 ? p_here / p_next : kNaN, p_here, reattachments);
  }
  else if (step.event == SupervisorEvent::Approach)
  {
    ROS_INFO("mission_executive: final approach from state %d (p %.3f), re-attachments %u", out.current_state,
             plan.approach_success_probability, reattachments);
  }
}

std::string MissionReporter::finished(const MissionEnding& ending, const NavigateToStateResult& result)
{
  const std::uint32_t reattachments = result.reattachments;
  using Outcome = uav_mdp_nav::NavigateToStateResult;
  const std::uint8_t phase = ending.outcome == Outcome::SUCCESS ? uav_mdp_nav::MissionStatus::SUCCEEDED
                             : ending.outcome == Outcome::CANCELED || ending.outcome == Outcome::PREEMPTED
                                 ? uav_mdp_nav::MissionStatus::CANCELED
                                 : uav_mdp_nav::MissionStatus::ABORTED;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    status_.outcome = ending.outcome;
    status_.next_state = -1;
    status_.reattachments = reattachments;
  }
  setPhase(phase, ending.message);
  const std::string text = std::string(outcomeName(ending.outcome)) + " (" + std::to_string(ending.outcome) + ")" +
                           (ending.message.empty() ? "" : ": " + ending.message);
  ROS_INFO("mission_executive: %s (final state %d, flight %.1f s, %u re-attachments)", text.c_str(), result.final_state,
           result.flight_time_s, reattachments);
  return text;
}

uav_mdp_nav::MissionStatus MissionReporter::current()
{
  std::lock_guard<std::mutex> lock(mutex_);
  return status_;
}

}  // namespace uav_mdp_nav
