#include "uav_mdp_nav/core/evaluation/mission_simulation.h"

#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "uav_mdp_nav/core/common/angles.h"
#include "uav_mdp_nav/core/common/field_check.h"
#include "uav_mdp_nav/core/localization/ideal_observation_sampler.h"
#include "uav_mdp_nav/core/map/line_of_sight.h"
#include "uav_mdp_nav/core/localization/observation_model.h"
#include "uav_mdp_nav/core/localization/simulated_localization.h"

namespace uav_mdp_nav
{
namespace core
{
const char* toString(MissionOutcome outcome)
{
  switch (outcome)
  {
    case MissionOutcome::Succeeded:
      return "succeeded";
    case MissionOutcome::Collision:
      return "collision";
    case MissionOutcome::Timeout:
      return "timeout";
    case MissionOutcome::LostLocalization:
      return "lost_localization";
    case MissionOutcome::Aborted:
      return "aborted";
    case MissionOutcome::InvalidInput:
      return "invalid_input";
    case MissionOutcome::Fault:
      return "fault";
  }
  return "unknown";
}

TimedEkfParams MissionConfig::defaultEkf()
{
  // ekf_localization.yaml: the 4 Hz readings measure the motion noise but carry their own, 0.02 held over 0.25 s,
  // i.e. 0.02 sqrt(0.25) = 0.01 in eq. 3's sqrt(dt) units, added to sigma 0.01.
  TimedEkfParams params;
  params.ekf.motion_noise.sigma_v = std::hypot(0.01, 0.02 * std::sqrt(0.25));
  params.ekf.motion_noise.sigma_w = std::hypot(0.01, 0.02 * std::sqrt(0.25));
  return params;
}

CameraRendererParams MissionConfig::defaultRenderer()
{
  CameraRendererParams params;  // unicycle_sim.yaml
  params.blur_sigma_px = 0.5;
  params.pixel_noise_std = 2.0;
  return params;
}

std::string MissionConfig::validate() const
{
  const bool covariance_ok = initial_covariance.allFinite() &&
                             initial_covariance.isApprox(initial_covariance.transpose()) &&
                             Eigen::LLT<Eigen::Matrix3d>(initial_covariance).info() == Eigen::Success;
  return FieldCheck("mission")
      .include(simulator.validate())
      .include(controller.validate())
      .include(supervisor.validate())
      .include(ekf.validate())
      .include(renderer.validate())
      .include(detector.validate())
      .positive("dt_s", dt_s)
      .positive("camera_period_s", camera_period_s)
      .positive("odometry_period_s", odometry_period_s)
      .positive("max_mission_time_s", max_mission_time_s)
      .positive("margin_m", margin_m)
      .positive("record_period_s", record_period_s)
      .require(covariance_ok, "'initial_covariance' must be finite, symmetric and positive definite")
      .error();
}

MissionPlan missionPlanFor(const Roadmap& roadmap, const PlanResult& plan, const std::vector<HopEstimate>& estimates,
                           double start_heading_rad)
{
  if (!plan.worth_flying || plan.path.empty())
  {
    throw std::invalid_argument(std::string(toString(plan.algorithm)) + " has no path to fly" +
                                (plan.message.empty() ? "" : ": " + plan.message));
  }
  MissionPlan mission;
  for (const RoadmapNode& node : roadmap.nodes())
  {
    mission.states[node.id] = {node.x, node.y};
  }
  for (std::size_t i = 0; i < plan.policy_states.size() && i < plan.policy_next.size(); ++i)
  {
    mission.next_state[plan.policy_states[i]] = plan.policy_next[i];
    if (plan.policy_next[i] >= 0 && i < plan.policy_turn_time_s.size())
    {
      mission.hop_turn_time_s[hopKey(plan.policy_states[i], plan.policy_next[i])] = plan.policy_turn_time_s[i];
    }
  }
  mission.algorithm = plan.algorithm;
  for (const HopEstimate& e : estimates)
  {
    mission.hop_success_probability[hopKey(e.from, e.to)] = e.probability;
    if (std::isfinite(e.nominal_time_s))
    {
      mission.nominal_time_s[hopKey(e.from, e.to)] = e.nominal_time_s;
    }
  }
  for (int id : plan.path)
  {
    if (!roadmap.hasNode(id))
    {
      throw std::invalid_argument("the plan's path names state " + std::to_string(id) + ", not in the roadmap");
    }
  }
  mission.start_state = plan.path.front();
  mission.goal_state = plan.path.back();
  mission.planned_path = plan.path;
  const RoadmapNode& start = roadmap.node(mission.start_state);
  mission.start_pose = {start.x, start.y, start_heading_rad};
  mission.goal_heading_rad = std::nan("");
  if (plan.path.size() >= 2)
  {
    const RoadmapNode& before = roadmap.node(plan.path[plan.path.size() - 2]);
    const RoadmapNode& goal = roadmap.node(mission.goal_state);
    mission.goal_heading_rad = std::atan2(goal.y - before.y, goal.x - before.x);  // the last hop's arrival heading
  }
  return mission;
}

bool MissionResult::strictSuccess(const std::vector<int>& planned_path) const
{
  // A re-attachment after a turn that timed out at a state is no missed hop: only the hops are judged.
  if (outcome != MissionOutcome::Succeeded || planned_path.empty() || hops.size() + 1 != planned_path.size())
  {
    return false;
  }
  for (std::size_t k = 0; k < hops.size(); ++k)
  {
    if (hops[k].from != planned_path[k] || hops[k].to != planned_path[k + 1] || !hops[k].within_margin)
    {
      return false;
    }
  }
  return true;
}

namespace
{
std::string validateInputs(const MissionPlan& plan, const MissionWorld& world)
{
  if (world.collision == nullptr || world.markers == nullptr)
  {
    return "mission world: 'collision' and 'markers' are required";
  }
  if (plan.states.count(plan.start_state) == 0 || plan.states.count(plan.goal_state) == 0)
  {
    return "mission plan: start state " + std::to_string(plan.start_state) + " or goal state " +
           std::to_string(plan.goal_state) + " is not a roadmap state";
  }
  const Pose2D& s = plan.start_pose;
  if (!(std::isfinite(s.x) && std::isfinite(s.y) && std::isfinite(s.theta)))
  {
    return "mission plan: 'start_pose' must be finite";
  }
  return {};
}

std::string describeHop(const FollowerOutput& out)
{
  std::ostringstream text;
  text << toString(out.phase);
  if (out.phase == FollowerPhase::Hopping)
  {
    text << " " << out.current_state << " -> " << out.next_state;
  }
  else if (out.current_state >= 0)
  {
    text << " at state " << out.current_state;
  }
  return text.str();
}

/// Whether the camera could detect any marker from `truth`: one whose black square may lie whole in the image,
/// near enough for the detector and not hidden. A frame with none is neither rendered nor searched (it would
/// give no observation): most of the camera's cost on stretches without markers in view. Generous margins, so
/// no detectable marker is ever skipped.
bool anyMarkerDetectable(const Pose2D& truth, const MarkerMap& markers, const ArucoDetectorParams& detector,
                         const CameraRendererParams& renderer, const LineOfSightFn& line_of_sight)
{
  const double half_fov = std::atan2(0.5 * renderer.camera.width_px, renderer.camera.fx_px);
  const double max_range_m = detector.max_range_m + 0.3;  // the range estimate is biased by centimetres
  for (const MarkerPose& m : markers.markers())
  {
    const double dx = m.x - truth.x;
    const double dy = m.y - truth.y;
    const double range = std::hypot(dx, dy);
    if (range > max_range_m ||
        observation::incidenceAngle(m.x, m.y, m.yaw, truth.x, truth.y) > renderer.max_incidence_rad)
    {
      continue;
    }
    const double bearing = std::abs(wrapAngle(std::atan2(dy, dx) - truth.theta));
    if (bearing > half_fov + std::atan2(m.size_m, std::max(range, 1e-3)) + 0.05)
    {
      continue;
    }
    if (line_of_sight && !line_of_sight(truth.x, truth.y, m.x + renderer.occlusion_margin_m * std::cos(m.yaw),
                                        m.y + renderer.occlusion_margin_m * std::sin(m.yaw)))
    {
      continue;
    }
    return true;
  }
  return false;
}

/// The mission itself; fills `result` as it goes, so a fault keeps what was flown.
/// The re-solved plan for a supervisor's request, on the planner with its overrides; false with *why when the
/// planner cannot answer (the flight goes on with the policy it has).
bool replanInProcess(const Planner& planner, PlanningAlgorithm algorithm, const ReplanRequest& request,
                     double heading_rad, FlightPlan* plan, std::string* why)
{
  try
  {
    const PlanResult result = planner.withHopOverrides(request.overrides)
                                  .plan(request.start_state, request.goal_state, algorithm, heading_rad);
    MissionPlan mission = missionPlanFor(planner.roadmap(), result, planner.estimates());
    *plan = FlightPlan{{},
                       std::move(mission.next_state),
                       std::move(mission.nominal_time_s),
                       std::move(mission.hop_turn_time_s),
                       std::move(mission.hop_success_probability)};
    return true;
  }
  catch (const std::exception& e)  // PlanningError (unreachable), std::invalid_argument (no path, a bad override)
  {
    *why = request.summary + ": re-plan failed (" + e.what() + "), flying on with the current policy";
    return false;
  }
}

void flyMission(const MissionConfig& config, const MissionPlan& plan, const MissionWorld& world, std::uint64_t seed,
                const MissionStepHook& hook, MissionResult& result)
{
  // Independent streams: motion + readings, observations, renderer pixels, initial placement.
  SimulatorParams sim_params = config.simulator;
  sim_params.initial_pose = plan.start_pose;
  sim_params.seed = RandomSource::streamSeed(seed, 0);
  UnicycleSimulator simulator(sim_params);
  RandomSource observation_rng(RandomSource::streamSeed(seed, 1));
  RandomSource placement_rng(RandomSource::streamSeed(seed, 3));

  LineOfSightFn line_of_sight;
  if (world.map != nullptr)
  {
    const OccupancyMap* map = world.map;
    line_of_sight = [map](double x0, double y0, double x1, double y1) { return lineOfSightFree(*map, x0, y0, x1, y1); };
  }
  std::optional<CameraRenderer> renderer;
  std::optional<ArucoDetector> detector;
  if (config.observations == ObservationSource::Camera)
  {
    CameraRendererParams renderer_params = config.renderer;
    renderer_params.seed = RandomSource::streamSeed(seed, 2);
    renderer.emplace(renderer_params, *world.markers, line_of_sight);
    detector.emplace(config.detector, *world.markers);
  }

  TimedEkf ekf(config.ekf);
  Eigen::Vector3d placement = Eigen::Vector3d::Zero();
  if (config.initial_belief_error)
  {
    const Eigen::Matrix3d lower = Eigen::LLT<Eigen::Matrix3d>(config.initial_covariance).matrixL();
    placement = lower * Eigen::Vector3d(placement_rng.standardNormal(), placement_rng.standardNormal(),
                                        placement_rng.standardNormal());
  }
  const Pose2D initial_belief{plan.start_pose.x + placement(0), plan.start_pose.y + placement(1),
                              wrapAngle(plan.start_pose.theta + placement(2))};
  const std::string init_error = ekf.initialize(initial_belief, config.initial_covariance, 0.0);
  if (!init_error.empty())
  {
    result.outcome = MissionOutcome::InvalidInput;
    result.reason = "EKF: " + init_error;
    return;
  }

  SwitchingController controller(config.controller);
  MissionSupervisor supervisor(config.supervisor);
  supervisor.setPlan(FlightPlan{plan.states, plan.next_state, plan.nominal_time_s, plan.hop_turn_time_s,
                                plan.hop_success_probability});

  double time_s = 0.0;
  Pose2D belief = ekf.filter().pose();
  supervisor.onBelief(belief, beliefPositionStd(ekf.filter().covariance()), time_s);
  const SupervisorStep& first = supervisor.start(plan.goal_state, plan.goal_heading_rad, time_s);
  const FollowerOutput& out = supervisor.follower();
  result.visited_states.push_back(out.current_state);
  if (first.end != MissionEnd::None)
  {
    result.outcome = MissionOutcome::Aborted;
    result.reason = first.reason;
    return;
  }
  controller.setTarget(first.target, belief);
  bool stopped = false;  // the supervisor holds the drone (Stop) until its next target
  double hop_start_s = 0.0;
  Pose2D hop_start_offset{0.0, 0.0, 0.0};
  Pose2D hop_start_belief_error{0.0, 0.0, 0.0};

  const auto endHop = [&](const FollowerOutput& hop, bool arrived, bool collided)
  {
    MissionHopRecord record;
    record.from = hop.current_state;
    record.to = hop.next_state;
    record.arrived = arrived;
    record.collided = collided;
    const StatePosition& target = plan.states.at(hop.next_state);
    const Pose2D& truth = simulator.pose();
    record.end_error_m = std::hypot(truth.x - target.x, truth.y - target.y);
    record.within_margin = !collided && record.end_error_m < config.margin_m;
    record.time_s = time_s - hop_start_s;
    record.start_offset = hop_start_offset;
    record.start_belief_error = hop_start_belief_error;
    result.hops.push_back(record);
  };

  // Ideal observations: the detector's field of view, range and eq. 6 noise, the renderer's incidence limit.
  IdealObservationParams ideal;
  ideal.noise = config.detector.noise;
  ideal.max_range_m = config.detector.max_range_m;
  ideal.half_fov_rad = std::atan2(0.5 * config.detector.camera.width_px, config.detector.camera.fx_px);
  ideal.max_incidence_rad = config.renderer.max_incidence_rad;
  ideal.occlusion_margin_m = config.renderer.occlusion_margin_m;
  std::vector<MarkerObservation> observations;  // reused by every frame

  SensorSchedule sensors(config.odometry_period_s, config.camera_period_s);
  CorrectionCounts corrections;
  double next_record_s = 0.0;
  FollowerOutput before;
  const long max_steps = static_cast<long>(std::ceil(config.max_mission_time_s / config.dt_s - 1e-9));
  for (long step = 0; step < max_steps; ++step)
  {
    const EkfLocalizer filter = ekf.extrapolatedTo(time_s);
    belief = filter.pose();
    const double position_std = beliefPositionStd(filter.covariance());
    result.max_position_std_m = std::max(result.max_position_std_m, position_std);
    if (config.record_trajectory && time_s + 1e-9 >= next_record_s)
    {
      result.trajectory.push_back({time_s, simulator.pose(), belief, position_std, out.phase});
      next_record_s += config.record_period_s;
    }

    // Controller on the belief, then the supervisor with the controller's ARRIVED.
    ControlOutput control = controller.update(belief, config.dt_s);
    before = out;
    const bool arrived = control.mode == ControlMode::Arrived;
    const bool finite = std::isfinite(belief.x) && std::isfinite(belief.y) && std::isfinite(belief.theta) &&
                        std::isfinite(position_std);
    if (!finite)
    {
      supervisor.onBeliefRejected("the belief is not finite");
    }
    const SupervisorStep& decision = finite ? superviseInProcess(supervisor, belief, position_std, arrived, time_s)
                                            : supervisor.step(time_s, arrived, true);
    if (decision.replan && world.planner != nullptr)
    {
      FlightPlan replanned;
      std::string why;
      if (replanInProcess(*world.planner, plan.algorithm, supervisor.replanRequest(), belief.theta, &replanned, &why))
      {
        supervisor.replan(std::move(replanned), time_s);  // decision (the supervisor's step) says what follows
        why = decision.reason;
      }
      result.replans.push_back(why);
    }
    if (out.phase == FollowerPhase::Turning || out.phase == FollowerPhase::Hopping ||
        out.phase == FollowerPhase::FinalAlign)
    {
      result.last_flight_phase = out.phase;
    }
    if (before.phase == FollowerPhase::Hopping &&
        (out.phase != FollowerPhase::Hopping || out.current_state != before.current_state))
    {
      endHop(before, arrived, false);
    }
    if (out.phase == FollowerPhase::Hopping && before.phase != FollowerPhase::Hopping)
    {
      hop_start_s = time_s;
      const StatePosition& from = plan.states.at(out.current_state);
      const Pose2D& truth = simulator.pose();
      hop_start_offset = {truth.x - from.x, truth.y - from.y, wrapAngle(truth.theta - out.target.theta)};
      hop_start_belief_error = {belief.x - truth.x, belief.y - truth.y, wrapAngle(belief.theta - truth.theta)};
    }
    if (out.current_state >= 0 && out.current_state != result.visited_states.back())
    {
      result.visited_states.push_back(out.current_state);
    }
    result.reattachments = supervisor.reattachments();
    if (decision.end != MissionEnd::None)
    {
      result.outcome = decision.end == MissionEnd::Succeeded          ? MissionOutcome::Succeeded
                       : decision.end == MissionEnd::LostLocalization ? MissionOutcome::LostLocalization
                                                                      : MissionOutcome::Aborted;
      result.reason = decision.end == MissionEnd::Succeeded ? "" : decision.reason;
      break;
    }
    switch (decision.command)
    {
      case SupervisorCommand::SetTarget:
        controller.setTarget(decision.target, belief);
        control = controller.update(belief, config.dt_s);  // the new target's command flies this step
        stopped = false;
        break;
      case SupervisorCommand::Stop:
        stopped = true;
        break;
      case SupervisorCommand::SendReset:
      {
        // The in-process localizer takes the reset as ekf_localization takes initialpose.
        const double p = config.supervisor.reinit_position_std_m * config.supervisor.reinit_position_std_m;
        const double h = config.supervisor.reinit_heading_std_rad * config.supervisor.reinit_heading_std_rad;
        ekf.initialize(decision.reset_pose,
                       config.initial_covariance + Eigen::Vector3d(p, p, h).asDiagonal().toDenseMatrix(), time_s);
        break;
      }
      case SupervisorCommand::None:
        break;
    }
    if (stopped)
    {
      control.command = Velocity2D{};
    }

    simulator.setCommand(control.command, time_s);
    const Pose2D last_free = simulator.pose();
    simulator.step(time_s, config.dt_s);
    time_s += config.dt_s;
    if (config.obstacles_hold_back && !world.collision->isFree(simulator.pose().x, simulator.pose().y))
    {
      simulator.holdBack(last_free.x, last_free.y);
    }
    const Pose2D& truth = simulator.pose();
    result.time_s = time_s;
    result.final_pose = truth;
    if (!world.collision->isFree(truth.x, truth.y))
    {
      std::ostringstream why;
      why.precision(3);
      why << "the footprint hit an obstacle at (" << truth.x << ", " << truth.y << ") during " << describeHop(out);
      if (out.phase == FollowerPhase::Hopping)
      {
        endHop(out, false, true);
      }
      result.outcome = MissionOutcome::Collision;
      result.reason = why.str();
      break;
    }

    if (sensors.readingDue(time_s))
    {
      ekf.addVelocityReading(time_s, simulator.takeVelocityReading().velocity);
    }
    if (sensors.frameDue(time_s))
    {
      observations.clear();
      const Pose2D camera = observation::cameraPose(truth, config.ekf.ekf.camera_in_base);
      if (config.observations == ObservationSource::Ideal)
      {
        sampleIdealObservations(camera, *world.markers, ideal, observation_rng, line_of_sight, &observations);
      }
      else if (anyMarkerDetectable(camera, *world.markers, config.detector, config.renderer, line_of_sight))
      {
        observations = detector->detect(renderer->render(camera)).observations;
        ++result.frames;
      }
      correctWithFrame(ekf, time_s, observations, *world.markers, &corrections);
      result.corrections_accepted = corrections.accepted;
      result.corrections_gated = corrections.gated;
    }
    result.time_s = time_s;
    result.final_pose = truth;
    if (hook)
    {
      hook(time_s);
    }
  }
  if (result.outcome == MissionOutcome::InvalidInput)  // the loop ran out
  {
    std::ostringstream why;
    why << "not done after max_mission_time_s " << config.max_mission_time_s << " s, " << describeHop(out);
    result.outcome = MissionOutcome::Timeout;
    result.reason = why.str();
  }
  result.time_s = time_s;
  result.where = describeHop(out);
}
}  // namespace

MissionResult runMission(const MissionConfig& config, const MissionPlan& plan, const MissionWorld& world,
                         std::uint64_t seed, const MissionStepHook& hook)
{
  MissionResult result;
  result.outcome = MissionOutcome::InvalidInput;
  std::string error = config.validate();
  if (error.empty())
  {
    error = validateInputs(plan, world);
  }
  if (!error.empty())
  {
    result.reason = error;
    return result;
  }
  result.final_pose = plan.start_pose;
  try
  {
    flyMission(config, plan, world, seed, hook, result);
  }
  catch (const std::exception& e)
  {
    result.outcome = MissionOutcome::Fault;
    result.reason = std::string("fault inside the run: ") + e.what();
  }
  catch (...)
  {
    result.outcome = MissionOutcome::Fault;
    result.reason = "fault inside the run: unknown exception";
  }
  if (result.outcome != MissionOutcome::InvalidInput)
  {
    const StatePosition& goal = plan.states.at(plan.goal_state);
    result.final_position_error_m = std::hypot(result.final_pose.x - goal.x, result.final_pose.y - goal.y);
    result.final_heading_error_rad = std::isfinite(plan.goal_heading_rad)
                                         ? std::abs(wrapAngle(result.final_pose.theta - plan.goal_heading_rad))
                                         : 0.0;
  }
  return result;
}

}  // namespace core
}  // namespace uav_mdp_nav
