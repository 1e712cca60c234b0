// mdp_planner: estimates the roadmap's transition probabilities once per roadmap (Algorithm 1, through the
// transition cache, on a worker thread) and answers plan requests with A*, MDP-R1 or MDP-R2. Thin node around
// core::estimateRoadmap and core::Planner.
//
// Subscribes: roadmap (uav_mdp_nav/Roadmap, latched by roadmap_builder); without map_file, map_topic once
//             (nav_msgs/OccupancyGrid)
// Publishes (latched): policy (uav_mdp_nav/Policy), plan/path (nav_msgs/Path),
//                      plan/markers (visualization_msgs/MarkerArray: hops red -> green by p, the path)
// Service: plan (uav_mdp_nav/Plan); ESTIMATE_MISMATCH while a flown node (switching_controller, ekf_localization,
//          aruco_detector) publishes estimate parameters other than the estimate's (ros/estimate_fields.h)
// Diagnostics: /diagnostics (the estimate: WARN until it is ready; the last plan request and its answer)
// Parameters: config/mdp_planner.yaml. The map comes from the file `map_file` (the one roadmap_builder loads), or
// without it from the first message on `map_topic` (waited for); the cache key hashes the cells (and the file). With
// a topic map and belief_model ekf, a marker map whose markers are not on its walls stops the node naming the file.
// With `transitions_file` (learned posteriors, learn_from_bags) the planner uses that file's estimates instead of
// estimating, for a roadmap that is the file's (else the roadmap is refused, naming the file).
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <tuple>
#include <thread>

#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include "uav_mdp_nav/Plan.h"
#include "uav_mdp_nav/Policy.h"
#include "uav_mdp_nav/Roadmap.h"
#include "uav_mdp_nav/core/map/footprint_collision.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"
#include "uav_mdp_nav/core/planning/approach_pricing.h"
#include "uav_mdp_nav/core/planning/planner.h"
#include "uav_mdp_nav/core/estimation/roadmap_estimation.h"
#include "uav_mdp_nav/core/estimation/transition_cache.h"
#include "uav_mdp_nav/core/learning/learned_transitions.h"
#include "uav_mdp_nav/ros/estimate_fields.h"
#include "uav_mdp_nav/core/roadmap/map_bundle.h"
#include "uav_mdp_nav/ros/frame_transforms.h"
#include "uav_mdp_nav/ros/map_conversions.h"
#include "uav_mdp_nav/ros/map_source.h"
#include "uav_mdp_nav/ros/node_diagnostics.h"
#include "uav_mdp_nav/ros/node_main.h"
#include "uav_mdp_nav/ros/param_loading.h"
#include "uav_mdp_nav/ros/plan_conversions.h"
#include "uav_mdp_nav/ros/planner_params.h"

namespace uav_mdp_nav
{
using namespace core;  // this file glues the core to ROS

class MdpPlannerNode
{
public:
  /// The flown nodes' files, loaded whole (launch/include/navigation.launch): their other keys are not ours.
  static std::vector<std::string> borrowedParamNamespaces() { return {"controller", "ekf", "detector"}; }

  MdpPlannerNode(ros::NodeHandle nh, ros::NodeHandle pnh) : diagnostics_(nh, pnh)
  {
    diagnostics_.add("estimate", [this](DiagnosticStatus& status) { reportEstimate(status); });
    const PlannerNodeParams settings = loadPlannerNodeParams(pnh);
    footprint_radius_m_ = settings.footprint_radius_m;
    transitions_file_ = settings.transitions_file;
    estimator_params_ = loadTransitionEstimatorParams(pnh);
    if (estimator_params_.belief_model == BeliefModel::Ekf)
    {
      // The rollouts observe from where the flown EKF does: the camera's mount, in the estimate's key when not zero.
      tf2_ros::Buffer buffer;
      tf2_ros::TransformListener listener(buffer);
      estimator_params_.ekf_rollout.filter.ekf.camera_in_base =
          waitForCameraMount(buffer, settings.base_frame, settings.camera_mount, "mdp_planner");
    }
    planner_params_ = loadPlannerParams(pnh, estimator_params_);
    flown_nodes_nh_ = nh;
    estimate_key_ = estimateKeyJson(estimator_params_);
    MapSource source = loadMapSource(nh, settings.map_file, settings.map_topic, "mdp_planner");
    map_yaml_bytes_ = std::move(source.yaml_bytes);
    map_ = std::make_unique<OccupancyMap>(std::move(source.map));
    const std::string& map_name = source.description;
    if (source.from_topic && estimator_params_.belief_model == BeliefModel::Ekf)
    {
      // A marker file meets a map file in map_bundle, before the launch starts the nodes; a topic map only here.
      checkMarkerMapFits(*map_, pnh.param<std::string>("marker_map_file", ""), "the map on " + map_name);
    }
    if (settings.use_cache)
    {
      cache_ = std::make_unique<TransitionCache>(settings.cache_dir.empty() ? defaultTransitionCacheDir()
                                                                            : settings.cache_dir);
    }
    if (estimator_params_.belief_model == BeliefModel::Ekf)
    {
      ROS_INFO(
          "mdp_planner: map %s, %d samples per hop, belief model ekf (%zu markers, camera %.1f Hz, walls %s "
          "markers), cache %s",
          map_name.c_str(), estimator_params_.samples, estimator_params_.ekf_rollout.markers->markers().size(),
          estimator_params_.ekf_rollout.camera_rate_hz,
          estimator_params_.ekf_rollout.walls_hide_markers ? "hide" : "do not hide",
          cache_ ? cache_->directory().c_str() : "off");
    }
    else
    {
      ROS_INFO(
          "mdp_planner: map %s, %d samples per hop, belief model %s, belief error %.3f m / %.3f rad / %.1f s, "
          "cache %s",
          map_name.c_str(), estimator_params_.samples, toString(estimator_params_.belief_model),
          estimator_params_.estimation_error.position_std_m, estimator_params_.estimation_error.heading_std_rad,
          estimator_params_.estimation_error.correlation_time_s, cache_ ? cache_->directory().c_str() : "off");
    }

    policy_pub_ = nh.advertise<uav_mdp_nav::Policy>("policy", 1, true);
    path_pub_ = nh.advertise<nav_msgs::Path>("plan/path", 1, true);
    markers_pub_ = nh.advertise<visualization_msgs::MarkerArray>("plan/markers", 1, true);
    worker_ = std::thread([this] { estimateLoop(); });
    roadmap_sub_ = nh.subscribe("roadmap", 1, &MdpPlannerNode::onRoadmap, this);
    plan_server_ = nh.advertiseService("plan", &MdpPlannerNode::onPlan, this);
  }

  ~MdpPlannerNode()
  {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    worker_.join();  // an estimate in progress finishes first (Algorithm 1 has no cancel)
  }

private:
  struct Estimated
  {
    std::shared_ptr<const Planner> planner;
    std::string frame_id;
    std::shared_ptr<const DistanceFieldChecker> checker;  ///< what the hops were estimated on (the approach too)
    std::optional<HopStartMeasurement> hop_start;
  };

  void onRoadmap(const uav_mdp_nav::Roadmap::ConstPtr& msg)
  {
    try
    {
      core::Roadmap roadmap = fromMsg(*msg);
      roadmap.setFrameId(msg->header.frame_id);
      const double radius = footprint_radius_m_ > 0.0 ? footprint_radius_m_ : msg->footprint_radius_m;
      if (!(radius > 0.0))
      {
        throw RoadmapError("the roadmap message has no footprint_radius_m and the parameter is 0");
      }
      std::lock_guard<std::mutex> lock(mutex_);
      pending_ = std::make_pair(std::move(roadmap), radius);
      hops_done_ = 0;
      hops_total_ = 2 * msg->edges.size();
    }
    catch (const std::exception& e)
    {
      ROS_ERROR("mdp_planner: roadmap rejected: %s", e.what());
      return;
    }
    wake_.notify_all();
  }

  /// The worker: estimates the newest roadmap, then makes it the one plan requests use.
  void estimateLoop()
  {
    while (true)
    {
      std::pair<core::Roadmap, double> job;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [this] { return stopping_ || pending_.has_value(); });
        if (stopping_)
        {
          return;
        }
        job = std::move(*pending_);
        pending_.reset();
        estimating_ = true;
      }
      try
      {
        estimate(job.first, job.second);
      }
      catch (const std::exception& e)
      {
        ROS_ERROR("mdp_planner: transition estimate failed: %s", e.what());
      }
      std::lock_guard<std::mutex> lock(mutex_);
      estimating_ = false;
    }
  }

  void estimate(const core::Roadmap& roadmap, double radius)
  {
    if (!transitions_file_.empty())
    {
      const LoadedTransitions loaded = loadTransitionsForRoadmap(transitions_file_, roadmap);
      ROS_INFO("mdp_planner: %s", describeLoadedTransitions(transitions_file_, loaded).c_str());
      RoadmapEstimate from_file;
      from_file.estimates = loaded.estimates;
      from_file.phase_risks = loaded.phase_risks;
      usePlanner(roadmap, from_file, std::make_shared<const DistanceFieldChecker>(*map_, radius));
      return;
    }
    ROS_INFO("mdp_planner: estimating %zu directed hops of a roadmap with %zu states (%d samples each)",
             2 * roadmap.edgeCount(), roadmap.nodeCount(), estimator_params_.samples);
    const auto shared_checker = std::make_shared<const DistanceFieldChecker>(*map_, radius);
    const DistanceFieldChecker& checker = *shared_checker;
    std::atomic<int> last_decile{0};
    const RoadmapEstimate estimate = estimateRoadmap(
        checker, map_yaml_bytes_, *map_, roadmap, estimator_params_, cache_.get(),
        [this, &last_decile](std::size_t done, std::size_t total)
        {
          hops_done_ = done;
          hops_total_ = total;  // the hops, then the phase-risk cells
          const int decile = static_cast<int>(10 * done / std::max<std::size_t>(total, 1));
          int previous = last_decile.load();
          while (decile > previous && !last_decile.compare_exchange_weak(previous, decile))
          {
          }
          if (decile > previous && decile < 10)
          {
            ROS_INFO("mdp_planner: transition estimate %d%% (%zu/%zu hops and phase cells)", 10 * decile, done, total);
          }
        });
    for (const std::string& warning : estimate.warnings)
    {
      ROS_WARN("mdp_planner: %s", warning.c_str());
    }
    if (estimate.from_cache)
    {
      ROS_INFO("mdp_planner: transition estimate read from the cache %s", estimate.cache_file.c_str());
    }
    else
    {
      ROS_INFO("mdp_planner: transition estimate done: %ld rollouts in %.2f s, reused %zu of %zu hops%s",
               estimate.rollouts, estimate.estimation_time_s, estimate.reused_hops, estimate.estimates.size(),
               cache_ ? (", cached in " + estimate.cache_file).c_str() : "");
    }
    if (estimate.hop_start)
    {
      const HopStartMeasurement& m = *estimate.hop_start;
      ROS_INFO(
          "mdp_planner: measured hop start: truth offset %.4f m / %.4f rad, belief error %.4f m / %.4f rad per "
          "axis (%d rounds%s, %d hops, %ld rollouts, %.2f s)",
          m.offset_position_std_m, m.offset_heading_std_rad, m.belief_position_std_m, m.belief_heading_std_rad,
          m.rounds, m.converged ? "" : ", not converged", m.hops, m.rollouts, m.time_s);
    }
    usePlanner(roadmap, estimate, shared_checker);
  }

  /// Makes the planner of `estimate` the one plan requests use.
  void usePlanner(const core::Roadmap& roadmap, const RoadmapEstimate& estimate,
                  const std::shared_ptr<const DistanceFieldChecker>& shared_checker)
  {
    auto planner = std::make_shared<const Planner>(roadmap, estimate.estimates, planner_params_, estimate.phase_risks);
    if (!planner->unflyableHops().empty())
    {
      ROS_WARN("mdp_planner: %zu hops never arrive even without noise and are left out",
               planner->unflyableHops().size());
    }
    markers_pub_.publish(transitionMarkers(roadmap, estimate.estimates, {}, roadmap.frameId()));
    std::lock_guard<std::mutex> lock(mutex_);
    ready_ = Estimated{planner, roadmap.frameId(), shared_checker, estimate.hop_start};
  }

  /// The estimate's state (WARN until ready) and the last plan request's answer.
  void reportEstimate(DiagnosticStatus& status)
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (ready_.planner && !estimating_ && !pending_)
    {
      status.summary(DiagnosticStatus::OK, "transition estimate ready");
    }
    else
    {
      const std::size_t total = hops_total_.load();
      char text[96];
      std::snprintf(text, sizeof(text), "transition estimate not ready (%zu of %zu hops)", hops_done_.load(), total);
      status.summary(DiagnosticStatus::WARN, total > 0 ? text : "waiting for the roadmap");
    }
    status.add("last plan (s)", last_plan_s_);
    status.add("last plan answer", last_plan_answer_);
  }

  bool onPlan(uav_mdp_nav::Plan::Request& request, uav_mdp_nav::Plan::Response& response)
  {
    answerPlan(request, response);
    std::lock_guard<std::mutex> lock(mutex_);
    last_plan_s_ = ros::Time::now().toSec();
    last_plan_answer_ = std::to_string(request.start_state) + " -> " + std::to_string(request.goal_state) + ": " +
                        (response.success ? "ok" : response.message);
    return true;
  }

  /// False (the response an ESTIMATE_MISMATCH naming the node and the field) when a running flown node's estimate
  /// parameters differ from the estimate's; a node that has not published them is not compared (warned once).
  bool flownNodesAgree(uav_mdp_nav::Plan::Response* response)
  {
    const FlownNodesCheck check = checkFlownNodes(flown_nodes_nh_, estimate_key_, defaultFlownNodes());
    for (const std::string& node : check.unpublished)
    {
      if (unpublished_warned_.insert(node).second)
      {
        ROS_WARN("mdp_planner: %s has not published its estimate parameters (~%s): not compared with the estimate",
                 node.c_str(), estimateFieldsParam());
      }
    }
    if (check.mismatch.empty())
    {
      return true;
    }
    ROS_ERROR_THROTTLE(5.0, "mdp_planner: refusing to plan: %s", check.mismatch.c_str());
    setFailure(PlannerStatus::EstimateMismatch, check.mismatch, response);
    return false;
  }

  void answerPlan(const uav_mdp_nav::Plan::Request& request, uav_mdp_nav::Plan::Response& response)
  {
    setFailure(PlannerStatus::NotReady, "", &response);
    if (!flownNodesAgree(&response))
    {
      return;
    }
    Estimated ready;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!ready_.planner || estimating_ || pending_)
      {
        const std::size_t total = hops_total_.load();
        const double percent = total > 0 ? 100.0 * hops_done_.load() / total : 0.0;
        char text[96];
        std::snprintf(text, sizeof(text), "transition estimate not ready (%.0f%% done)", percent);
        setFailure(PlannerStatus::NotReady, text, &response);
        return;
      }
      ready = ready_;
    }
    PlanningAlgorithm algorithm;
    if (!parsePlanningAlgorithm(request.algorithm, &algorithm))
    {
      setFailure(PlannerStatus::BadAlgorithm,
                 "algorithm: unknown '" + request.algorithm + "' (astar, mdp_r1 or mdp_r2)", &response);
      return;
    }
    for (const auto& [id, field, status] :
         {std::tuple<int, const char*, PlannerStatus>{request.start_state, "start_state", PlannerStatus::BadStart},
          {request.goal_state, "goal_state", PlannerStatus::BadGoal}})
    {
      if (!ready.planner->index().contains(id))
      {
        setFailure(status, std::string(field) + ": " + std::to_string(id) + " is not a state of the roadmap",
                   &response);
        return;
      }
    }
    if (request.has_approach && !(std::isfinite(request.approach_x) && std::isfinite(request.approach_y)))
    {
      setFailure(PlannerStatus::BadGoal, "approach_x/approach_y must be finite with has_approach", &response);
      return;
    }
    if (request.use_start_heading && std::isinf(request.start_heading_rad))
    {
      setFailure(PlannerStatus::BadStart,
                 "start heading must be finite (or NaN: unknown), got " + std::to_string(request.start_heading_rad),
                 &response);
      return;
    }
    std::vector<HopOverride> overrides;
    std::string override_error;
    std::optional<Planner> overridden;  // live re-planning: the estimate with the executive's posteriors
    const Planner* planner = ready.planner.get();
    try
    {
      if (!hopOverridesFromMsg(request, &overrides, &override_error))
      {
        throw std::invalid_argument(override_error);
      }
      if (!overrides.empty())
      {
        planner = &overridden.emplace(ready.planner->withHopOverrides(overrides));
      }
    }
    catch (const std::invalid_argument& e)
    {
      setFailure(PlannerStatus::BadOverride, e.what(), &response);
      return;
    }
    try
    {
      const double start_heading =
          request.use_start_heading ? request.start_heading_rad : std::numeric_limits<double>::quiet_NaN();
      PlanResult result = planner->plan(request.start_state, request.goal_state, algorithm, start_heading);
      if (!result.worth_flying)
      {
        setFailure(PlannerStatus::NotWorthFlying, result.message, &response);
        response.value = result.value_at_start;
        return;
      }
      const std::optional<HopEstimate> approach =
          request.has_approach ? std::optional<HopEstimate>(priceApproach(request, ready, &result)) : std::nullopt;
      toResponse(result, &response);
      if (approach)
      {
        response.approach_success_probability = approach->probability;
        response.approach_nominal_time_s = approach->nominal_time_s;
      }
      if (!overrides.empty())
      {
        ROS_INFO("mdp_planner: re-solved %d -> %d with %zu hop override(s) in %.3f s: predicted success %.3f",
                 request.start_state, request.goal_state, overrides.size(), result.solve_time_s,
                 result.predicted_success_probability);
      }
      const ros::Time stamp = ros::Time::now();
      uav_mdp_nav::Policy policy = toPolicyMsg(result, ready.frame_id);
      policy.header.stamp = stamp;
      policy_pub_.publish(policy);
      nav_msgs::Path path = toPathMsg(result, planner->roadmap(), ready.frame_id);
      path.header.stamp = stamp;
      path_pub_.publish(path);
      markers_pub_.publish(transitionMarkers(planner->roadmap(), planner->estimates(), result.path, ready.frame_id));
    }
    catch (const PlanningError& e)  // unreachable goal
    {
      setFailure(PlannerStatus::Unreachable, e.what(), &response);
    }
  }

  /// A pose goal's final approach, estimated as a hop (core::estimateApproachHop, kept in the cache's hop store) and
  /// priced into the plan (core::addApproach).
  HopEstimate priceApproach(const uav_mdp_nav::Plan::Request& request, const Estimated& ready, PlanResult* result)
  {
    const core::Roadmap& roadmap = ready.planner->roadmap();
    const core::RoadmapNode& goal = roadmap.node(request.goal_state);
    GoalApproach approach;
    approach.fly = true;
    approach.from_state = request.goal_state;
    approach.from_x = goal.x;
    approach.from_y = goal.y;
    approach.x = request.approach_x;
    approach.y = request.approach_y;
    approach.distance_m = std::hypot(approach.x - goal.x, approach.y - goal.y);
    std::string warning;
    const HopEstimate estimate = estimateApproachHop(*ready.checker, *map_, roadmap, approach, estimator_params_,
                                                     ready.hop_start, cache_.get(), &warning);
    if (!warning.empty())
    {
      ROS_WARN("mdp_planner: %s", warning.c_str());
    }
    const double time_s = addApproach(estimate, result);
    ROS_INFO("mdp_planner: approach from state %d to (%.2f, %.2f): p %.3f in %.1f s (%d rollouts)", request.goal_state,
             approach.x, approach.y, estimate.probability, time_s, estimate.samples);
    return estimate;
  }

  double footprint_radius_m_ = 0.0;  // 0: the roadmap message's
  std::string transitions_file_;     // empty: estimate; else plan with its estimates
  TransitionEstimatorParams estimator_params_;
  nlohmann::json estimate_key_;     // estimateKeyJson(estimator_params_): what the flown nodes must agree with
  ros::NodeHandle flown_nodes_nh_;  // their names resolve here
  std::set<std::string> unpublished_warned_;  // the service runs on the one spinner thread
  PlannerParams planner_params_;
  std::string map_yaml_bytes_;
  std::unique_ptr<OccupancyMap> map_;
  std::unique_ptr<TransitionCache> cache_;

  std::mutex mutex_;  // guards pending_, ready_, estimating_, stopping_
  std::condition_variable wake_;
  std::optional<std::pair<core::Roadmap, double>> pending_;
  Estimated ready_;
  bool estimating_ = false;
  bool stopping_ = false;
  std::atomic<std::size_t> hops_done_{0}, hops_total_{0};
  std::thread worker_;

  double last_plan_s_ = -1.0;  // guarded by mutex_; -1: none yet
  std::string last_plan_answer_ = "none";

  ros::Publisher policy_pub_, path_pub_, markers_pub_;
  ros::Subscriber roadmap_sub_;
  ros::ServiceServer plan_server_;
  NodeDiagnostics diagnostics_;
};
}  // namespace uav_mdp_nav

int main(int argc, char** argv)
{
  return uav_mdp_nav::runNode<uav_mdp_nav::MdpPlannerNode>(argc, argv, "mdp_planner");
}
