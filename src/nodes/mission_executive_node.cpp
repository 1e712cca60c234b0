// mission_executive: flies the planner's policy through the switching controller; every flight decision is the core
// MissionSupervisor's (docs/mission_supervisor.md), called through ros/executive_supervision.h. ROS I/O only.
// Action servers: navigate (uav_mdp_nav/NavigateToState), move_base (move_base_msgs/MoveBase: a pose goal, taken
//                 to the nearest state, SUCCEEDED within xy/yaw_goal_tolerance; the outcome in the actionlib state
//                 and its text)
// Subscribes: move_base_simple/goal (geometry_msgs/PoseStamped, rviz "2D Nav Goal": relayed to move_base/goal),
//             roadmap (uav_mdp_nav/Roadmap), belief (geometry_msgs/PoseWithCovarianceStamped), controller/status
//             (uav_mdp_nav/ControllerStatus), collision_topic (std_msgs/Bool; ground_truth/collision in simulation,
//             nothing on a real drone), flight_phase_topic (std_msgs/String; bebop_adapter's bebop/flight_phase on
//             the Bebop: a mission waits for `airborne` before its first target)
// Publishes:  controller/target (geometry_msgs/PoseStamped), controller/stop (std_msgs/Empty),
//             move_base/goal (move_base_msgs/MoveBaseActionGoal: the relay of move_base_simple/goal),
//             mission/status (uav_mdp_nav/MissionStatus at status_rate_hz), initialpose (after a localization gap),
//             /diagnostics (the belief's rate, the mission phase), heartbeat (std_msgs/Header at heartbeat_rate_hz of
//             node time, stamped now: cmd_vel_watchdog holds the drone when it stops, docs/two_hosts.md)
// Calls:      plan (uav_mdp_nav/Plan)
// One mission at a time: a newer goal on any input preempts the running one (its result says PREEMPTED).
// A pose goal in another frame than map_frame is brought into it through tf at its stamp (INVALID_GOAL naming the
// frames when the transform is missing; docs/frames.md).
// Goal inputs: ros/mission_goal_inbox.h, ros/mission_goal_resolution.h; status: ros/mission_reporter.h.
// Parameters: config/mission_executive.yaml; the tolerances, timeouts and rates marked in
// docs/nodes/mission_executive.md also through dynamic_reconfigure (a mission reads them when it uses them).
#include <atomic>
#include <csignal>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include <geometry_msgs/PoseStamped.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Empty.h>
#include <std_msgs/Header.h>
#include <std_msgs/String.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "uav_mdp_nav/Roadmap.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"
#include "uav_mdp_nav/core/planning/planner.h"
#include "uav_mdp_nav/ros/conversions.h"
#include "uav_mdp_nav/ros/executive_supervision.h"
#include "uav_mdp_nav/ros/frame_transforms.h"
#include "uav_mdp_nav/ros/map_conversions.h"
#include "uav_mdp_nav/ros/mission_conversions.h"
#include "uav_mdp_nav/ros/mission_executive_params.h"
#include "uav_mdp_nav/ros/mission_goal_inbox.h"
#include "uav_mdp_nav/ros/mission_goal_resolution.h"
#include "uav_mdp_nav/ros/mission_reporter.h"
#include "uav_mdp_nav/ros/node_diagnostics.h"
#include "uav_mdp_nav/ros/param_loading.h"
#include "uav_mdp_nav/ros/plan_client.h"
#include "uav_mdp_nav/ros/reconfigurable_params.h"

namespace uav_mdp_nav
{
using namespace core;  // this file glues the core to ROS
using Outcome = uav_mdp_nav::NavigateToStateResult;

namespace
{
std::atomic<bool> g_sigint{false};
void onSigint(int /*signal*/)
{
  g_sigint = true;
}

}  // namespace

class MissionExecutiveNode
{
public:
  MissionExecutiveNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh),
      params_(loadExecutiveParams(pnh)),
      supervision_(params_.supervisor, params_.map_frame),
      goals_(nh, [this] { stopDrone("cancel / preempt request"); }),
      reporter_(nh, params_.map_frame, params_.status_rate_hz),
      map_(loadGoalCheckMap(pnh, params_.map_file)),
      diagnostics_(nh, pnh),
      belief_rate_(diagnostics_.addRate("belief", params_.min_belief_rate_hz))
  {
    diagnostics_.add("mission", [this](DiagnosticStatus& status) { reportMission(status); });
    target_pub_ = nh_.advertise<geometry_msgs::PoseStamped>("controller/target", 10);
    stop_pub_ = nh_.advertise<std_msgs::Empty>("controller/stop", 10);
    initial_pose_pub_ = nh_.advertise<geometry_msgs::PoseWithCovarianceStamped>("initialpose", 1);
    roadmap_sub_ = nh_.subscribe("roadmap", 1, &MissionExecutiveNode::onRoadmap, this);
    belief_sub_ = nh_.subscribe("belief", 10, &MissionExecutiveNode::onBelief, this);
    controller_sub_ = nh_.subscribe<uav_mdp_nav::ControllerStatus>(
        "controller/status", 10,
        [this](const auto& msg)
        {
          supervision_.onControllerStatus(*msg, ros::Time::now().toSec(),
                                          target_pub_.getNumSubscribers() > 0 && stop_pub_.getNumSubscribers() > 0);
        });
    if (!params_.collision_topic.empty())
    {
      collision_sub_ = nh_.subscribe(params_.collision_topic, 10, &MissionExecutiveNode::onCollision, this);
    }
    if (!params_.flight_phase_topic.empty())
    {
      flight_phase_sub_ = nh_.subscribe(params_.flight_phase_topic, 1, &MissionExecutiveNode::onFlightPhase, this);
    }
    plan_client_ = nh_.serviceClient<uav_mdp_nav::Plan>("plan");
    heartbeat_pub_ = nh_.advertise<std_msgs::Header>("heartbeat", 10);
    heartbeat_timer_ = nh_.createTimer(ros::Duration(1.0 / params_.heartbeat_rate_hz),
                                       [this](const ros::TimerEvent& /*event*/) { sendHeartbeat(); });
    reconfigure_.emplace(pnh, "mission_executive parameter", params_,
                         [this](const ExecutiveParams& accepted)
                         { heartbeat_timer_.setPeriod(ros::Duration(1.0 / accepted.heartbeat_rate_hz)); });
    worker_ = std::thread([this] { workerLoop(); });
    ROS_INFO("mission_executive: ready (default algorithm %s, %.0f Hz, collision topic '%s')",
             params_.default_algorithm.c_str(), params_.update_rate_hz, params_.collision_topic.c_str());
  }

  ~MissionExecutiveNode() { shutdown(); }

  /// Ends any mission (SHUTDOWN), stops the drone and joins the worker. Idempotent.
  void shutdown()
  {
    shutting_down_ = true;
    if (worker_.joinable())
    {
      worker_.join();
      stopDrone("mission_executive shutting down");
      ros::WallDuration(0.2).sleep();  // let the stop go out before the node goes away
    }
  }

private:
  using Mission = MissionRequest;
  using Ending = MissionEnding;

  // ------------------------------------------------------------------ inputs (spinner threads)
  void onRoadmap(const uav_mdp_nav::Roadmap::ConstPtr& msg)
  {
    try
    {
      core::Roadmap roadmap = fromMsg(*msg);
      std::lock_guard<std::mutex> lock(mutex_);
      roadmap_ = std::move(roadmap);
      const double radius = params_.footprint_radius_m > 0.0 ? params_.footprint_radius_m : msg->footprint_radius_m;
      if (map_ && radius > 0.0)
      {
        checker_ = std::make_shared<FclCollisionChecker>(*map_, radius);
      }
      ROS_INFO("mission_executive: roadmap with %zu states", roadmap_->nodeCount());
    }
    catch (const std::exception& e)
    {
      ROS_ERROR("mission_executive: roadmap rejected: %s", e.what());
    }
  }

  void onBelief(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg)
  {
    belief_rate_.tick();
    supervision_.onBelief(*msg, ros::Time::now().toSec());
  }

  void onCollision(const std_msgs::Bool::ConstPtr& msg)
  {
    // The latest value counts (latched in the simulator: a crashed drone stays crashed for later goals too).
    if (!msg->data)
    {
      collided_ = false;
    }
    else if (!collided_.exchange(true))
    {
      ROS_ERROR("mission_executive: collision reported on %s", params_.collision_topic.c_str());
      stopDrone("collision");
    }
  }

  // ------------------------------------------------------------------ outputs
  void sendHeartbeat()
  {
    std_msgs::Header heartbeat;
    heartbeat.stamp = ros::Time::now();
    heartbeat_pub_.publish(heartbeat);
  }

  void stopDrone(const std::string& why)
  {
    stop_pub_.publish(std_msgs::Empty());
    ROS_INFO("mission_executive: stopping the drone (%s)", why.c_str());
  }

  /// Carries out a supervisor command (the stamp of a target is the time its step was taken at).
  void execute(const SupervisorStep& step, const ros::Time& now)
  {
    if (step.command == SupervisorCommand::SetTarget)
    {
      geometry_msgs::PoseStamped msg;
      msg.header.stamp = now;
      msg.header.frame_id = params_.map_frame;
      msg.pose = toMsg(step.target);
      target_pub_.publish(msg);
    }
    else if (step.command == SupervisorCommand::Stop && step.event == SupervisorEvent::Holding)
    {
      stopDrone("HOLDING: " + step.reason);
    }
    else if (step.command == SupervisorCommand::SendReset)
    {
      initial_pose_pub_.publish(supervision_.resetMessage(now.toSec()));
    }
  }

  // ------------------------------------------------------------------ the worker: one mission at a time
  void workerLoop()
  {
    while (!shutting_down_ && ros::ok())
    {
      std::optional<Mission> mission = goals_.next();
      if (!mission)
      {
        ros::WallDuration(0.02).sleep();
        continue;
      }
      Ending ending;
      NavigateToStateResult result;
      try
      {
        ending = runMission(*mission, &result);
      }
      catch (const std::exception& e)
      {
        ending = {Outcome::INTERNAL_ERROR, std::string("internal error: ") + e.what()};
      }
      if (ending.outcome != Outcome::SUCCESS)
      {
        stopDrone(std::string(outcomeName(ending.outcome)));
      }
      finish(*mission, ending, &result);
    }
  }

  void finish(const Mission& m, const Ending& ending, NavigateToStateResult* result)
  {
    result->outcome = ending.outcome;
    result->message = ending.message;
    goals_.finish(m, ending, *result, reporter_.finished(ending, *result));
  }

  /// Sleeps one wall-clock poll; false when the mission must end (shutdown, cancel, a newer goal: *ending says).
  bool pollWait(const Mission& m, Ending* ending)
  {
    std::optional<Ending> stop = shutting_down_ || !ros::ok()
                                     ? std::optional<Ending>(Ending{Outcome::SHUTDOWN, "the executive shut down"})
                                     : goals_.interruption(m);
    if (stop)
    {
      *ending = *stop;
      return false;
    }
    ros::WallDuration(0.01).sleep();
    return true;
  }

  Ending runMission(const Mission& m, NavigateToStateResult* result)
  {
    result->final_state = -1;
    result->flight_time_s = 0.0;
    result->reattachments = 0;
    result->goal_distance_m = std::numeric_limits<double>::quiet_NaN();
    result->goal_yaw_error_rad = std::numeric_limits<double>::quiet_NaN();
    const std::string algorithm_text = m.algorithm.empty() ? live().default_algorithm : m.algorithm;
    reporter_.begin(algorithm_text, "waiting for the roadmap, the belief and the controller");
    PlanningAlgorithm algorithm;
    if (!parsePlanningAlgorithm(algorithm_text, &algorithm))
    {
      return {Outcome::INVALID_GOAL, "algorithm: unknown '" + algorithm_text + "' (astar, mdp_r1 or mdp_r2)"};
    }
    Ending ending;
    if (!waitUntilReady(m, &ending))
    {
      return ending;
    }
    if (collided_)
    {
      return {Outcome::COLLISION, "the drone has crashed (" + params_.collision_topic + " is true)"};
    }
    // A pose goal in any frame (odom, base_link, ...) is flown as its pose in map_frame at its stamp.
    Mission in_map = m;
    if (m.pose_goal)
    {
      const std::string error =
          transformToFrame(tf_buffer_, params_.map_frame, live().goal_transform_timeout_s, &in_map.pose);
      if (!error.empty())
      {
        return {Outcome::INVALID_GOAL, "goal pose: " + error};
      }
    }
    core::Roadmap roadmap;
    ResolvedGoal goal;
    GoalApproach approach;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      roadmap = *roadmap_;
      goal = resolveMissionGoal(in_map, roadmap, checker_.get(), params_.map_frame, live().goal_snap_radius_m);
      approach = goalApproach(in_map, goal, roadmap, checker_.get(), live().xy_goal_tolerance_m);
    }
    if (!goal.error.empty())
    {
      return {Outcome::INVALID_GOAL, goal.error};
    }
    std::string why;
    const int start_state = supervision_.startState(roadmap, &why);
    reporter_.setGoal(goal.goal_state, roadmap.node(goal.goal_state).x, roadmap.node(goal.goal_state).y,
                      goal.goal_heading_rad);
    if (start_state < 0)
    {
      return {Outcome::INVALID_START, why};
    }
    uav_mdp_nav::Plan srv = planRequest(start_state, goal.goal_state, algorithm_text, supervision_.belief().theta);
    srv.request.has_approach = approach.fly;  // the planner prices it as a hop
    srv.request.approach_x = approach.x;
    srv.request.approach_y = approach.y;
    reporter_.setPhase(uav_mdp_nav::MissionStatus::PLANNING, "planning " + std::to_string(start_state) + " -> " +
                                                                 std::to_string(goal.goal_state) + " (" +
                                                                 algorithm_text + ")");
    PlanCall call = callPlanner(
        plan_client_, &srv, live().plan_timeout_s, live().plan_retry_period_s,
        params_.supervisor.min_success_probability, [&] { return pollWait(m, &ending); },
        [&](const std::string& why) { reporter_.setPhase(uav_mdp_nav::MissionStatus::PLANNING, why); });
    if (call.interrupted || !call.fly)
    {
      return call.interrupted ? ending : Ending{outcomeOf(call.end), call.message};
    }
    supervision_.setPolicy(call.reply);
    return fly(in_map, call.reply, goal, approach, result);
  }

  void onFlightPhase(const std_msgs::String::ConstPtr& msg)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    flight_phase_ = msg->data;
  }

  /// With flight_phase_topic: " the drone airborne (TOPIC: PHASE)" until the drone's phase is airborne, else "".
  std::string missingFlightPhase()
  {
    if (params_.flight_phase_topic.empty())
    {
      return {};
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (flight_phase_ == "airborne")
    {
      return {};
    }
    return " the drone airborne (" + flight_phase_sub_.getTopic() + ": " +
           (flight_phase_.empty() ? "nothing yet" : flight_phase_) + ")";
  }

  bool waitUntilReady(const Mission& m, Ending* ending)
  {
    const ros::WallTime start = ros::WallTime::now();
    ros::WallTime next_log = start + ros::WallDuration(5.0);
    while (true)
    {
      bool has_roadmap = false;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        has_roadmap = roadmap_.has_value();
      }
      std::string missing =
          supervision_.missingInputs(ros::Time::now().toSec(), has_roadmap,
                                     target_pub_.getNumSubscribers() > 0 && stop_pub_.getNumSubscribers() > 0);
      missing += missingFlightPhase();
      if (missing.empty())
      {
        return true;
      }
      const double waited_s = (ros::WallTime::now() - start).toSec();
      const double startup_timeout_s = live().startup_timeout_s;
      if (waited_s > startup_timeout_s)
      {
        *ending = {Outcome::NOT_READY, "not ready after startup_timeout_s (" + std::to_string(startup_timeout_s) +
                                           " s): waiting for" + missing};
        return false;
      }
      if (ros::WallTime::now() > next_log)
      {
        ROS_INFO("mission_executive: waiting for%s (%.0f s)", missing.c_str(), waited_s);
        next_log += ros::WallDuration(5.0);
      }
      if (!pollWait(m, ending))
      {
        return false;
      }
    }
  }

  Ending fly(const Mission& m, const PlanReply& first_reply, const ResolvedGoal& goal, const GoalApproach& approach,
             NavigateToStateResult* result)
  {
    PlanReply reply = first_reply;  // a re-plan replaces it
    const ros::Time flight_start = ros::Time::now();
    SupervisorStep step = supervision_.start(goal.goal_state, goal.goal_heading_rad, flight_start.toSec(), &approach);
    const ros::Duration period(1.0 / live().update_rate_hz);
    ros::Time next_step = flight_start;
    Ending ending;
    while (true)
    {
      const ros::Time now = ros::Time::now();
      execute(step, now);
      const FollowerOutput out = supervision_.follower();
      result->final_state = step.end == MissionEnd::Succeeded ? goal.goal_state : out.current_state;
      result->flight_time_s = (now - flight_start).toSec();
      result->reattachments = static_cast<std::uint32_t>(supervision_.reattachments());
      if (m.pose_goal && step.end != MissionEnd::None)
      {
        const PoseGoalArrival arrival =
            poseGoalArrival(m, goal, supervision_.belief(), live().xy_goal_tolerance_m, live().yaw_goal_tolerance_rad,
                            supervision_.approachFlown(), approach.why_not);
        result->goal_distance_m = arrival.xy_error_m;
        result->goal_yaw_error_rad = arrival.yaw_error_rad;
        if (step.end == MissionEnd::Succeeded)
        {
          return {arrival.within_tolerance ? Outcome::SUCCESS : Outcome::OUTSIDE_GOAL_TOLERANCE, arrival.text};
        }
      }
      if (step.end != MissionEnd::None)
      {
        return {outcomeOf(step.end), step.end == MissionEnd::Succeeded ? "" : step.reason};
      }
      reporter_.logStep(step, out, reply, result->reattachments, params_.supervisor);
      if (!supervision_.holding())  // feedback, and the belief as move_base's base_position
      {
        geometry_msgs::PoseStamped base;
        base.header.stamp = ros::Time::now();
        base.header.frame_id = params_.map_frame;
        base.pose = toMsg(supervision_.belief());
        goals_.publishFeedback(m, reporter_.progress(out, reply, result->reattachments, step.reason), base);
      }
      do
      {
        if (!pollWait(m, &ending))
        {
          supervision_.cancel();
          return ending;
        }
      } while (ros::Time::now() < next_step);
      next_step = ros::Time::now() + period;
      if (collided_)
      {
        supervision_.onCollision();
      }
      step = supervision_.step(ros::Time::now().toSec(), initial_pose_pub_.getNumSubscribers() > 0);
      if (step.replan && !replanFlight(m, approach, &step, &reply, &ending))
      {
        supervision_.cancel();
        return ending;
      }
    }
  }

  /// A hop failed: asks the planner to re-solve from the state re-attached to with the supervisor's posteriors; an
  /// OK plan is flown from there (its step replaces *step, its reply *reply), otherwise the current policy flies
  /// on. False when the mission must end meanwhile (*ending says why).
  bool replanFlight(const Mission& m, const GoalApproach& approach, SupervisorStep* step, PlanReply* reply,
                    Ending* ending)
  {
    const ReplanRequest request = supervision_.replanRequest();
    const std::string algorithm = m.algorithm.empty() ? live().default_algorithm : m.algorithm;
    uav_mdp_nav::Plan srv =
        planRequest(request.start_state, request.goal_state, algorithm, supervision_.belief().theta);
    setHopOverrides(request.overrides, &srv);
    srv.request.has_approach = approach.fly;  // priced as in the first plan
    srv.request.approach_x = approach.x;
    srv.request.approach_y = approach.y;
    ROS_WARN("mission_executive: %s: re-planning from state %d", request.summary.c_str(), request.start_state);
    PlanCall call = callPlanner(
        plan_client_, &srv, live().plan_timeout_s, live().plan_retry_period_s,
        params_.supervisor.min_success_probability, [&] { return pollWait(m, ending); }, [](const std::string&) {});
    if (call.interrupted)
    {
      return false;
    }
    if (!call.fly)
    {
      ROS_WARN("mission_executive: re-plan not flown (%s): flying on with the current policy", call.message.c_str());
      return true;
    }
    const SupervisorStep replanned = supervision_.replan(call.reply, ros::Time::now().toSec());
    if (replanned.event == SupervisorEvent::Replanned)
    {
      ROS_WARN("mission_executive: re-planned after %s; predicted success %.3f", replanned.reason.c_str(),
               call.reply.predicted_success_probability);
      *reply = call.reply;
    }
    if (replanned.event == SupervisorEvent::Replanned || replanned.end != MissionEnd::None)
    {
      *step = replanned;  // otherwise the step's own command still stands
    }
    return true;
  }

  /// The mission's phase: OK but HOLDING (localization lost) and ABORTED (the last mission failed), WARN.
  void reportMission(DiagnosticStatus& status)
  {
    const uav_mdp_nav::MissionStatus mission = reporter_.current();
    const bool warn =
        mission.phase == uav_mdp_nav::MissionStatus::HOLDING || mission.phase == uav_mdp_nav::MissionStatus::ABORTED;
    status.summary(warn ? DiagnosticStatus::WARN : DiagnosticStatus::OK,
                   mission.phase_name + (mission.message.empty() ? "" : ": " + mission.message));
    status.add("goal state", mission.goal_state);
    status.add("current state", mission.current_state);
  }

  /// The parameters in force: those that dynamic_reconfigure may change are read through this, the rest from
  /// params_ (fixed at start).
  ExecutiveParams live() const { return reconfigure_->current(); }

  ros::NodeHandle nh_;
  ExecutiveParams params_;
  std::optional<ReconfigurableParams<ExecutiveParams>> reconfigure_;
  ExecutiveSupervision supervision_;
  MissionGoalInbox goals_;
  MissionReporter reporter_;
  std::unique_ptr<OccupancyMap> map_;
  NodeDiagnostics diagnostics_;
  StreamRate& belief_rate_;
  ros::Publisher target_pub_, stop_pub_, initial_pose_pub_, heartbeat_pub_;
  ros::Subscriber roadmap_sub_, belief_sub_, controller_sub_, collision_sub_;
  ros::Subscriber flight_phase_sub_;
  ros::ServiceClient plan_client_;
  ros::Timer heartbeat_timer_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_{tf_buffer_};

  std::mutex mutex_;  // guards the roadmap and its checker (spinner threads) against the worker
  std::optional<core::Roadmap> roadmap_;
  std::string flight_phase_;  // the latest on flight_phase_topic, guarded by mutex_
  std::shared_ptr<FclCollisionChecker> checker_;
  std::atomic<bool> collided_{false}, shutting_down_{false};
  std::thread worker_;
};
}  // namespace uav_mdp_nav

// Not runNode: Ctrl-C must stop the drone, which needs ROS still up, so the node installs its own SIGINT handler
// and shuts ROS down itself after the stop went out. Like runNode it warns on private parameters it did not read.
int main(int argc, char** argv)
{
  ros::init(argc, argv, "mission_executive", ros::init_options::NoSigintHandler);
  std::signal(SIGINT, uav_mdp_nav::onSigint);
  ros::NodeHandle nh, pnh("~");
  int code = 0;
  try
  {
    uav_mdp_nav::MissionExecutiveNode node(nh, pnh);
    uav_mdp_nav::warnUnknownParams(pnh);
    ros::AsyncSpinner spinner(2);
    spinner.start();
    while (!uav_mdp_nav::g_sigint && ros::ok())
    {
      ros::WallDuration(0.05).sleep();
    }
    node.shutdown();
  }
  catch (const std::exception& e)
  {
    ROS_FATAL("mission_executive: %s", e.what());
    code = 1;
  }
  ros::shutdown();
  return code;
}
