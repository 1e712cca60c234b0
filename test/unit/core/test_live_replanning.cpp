// Live re-planning (docs/mission_supervisor.md, "Re-planning"): the Beta posterior of a hop's success, the
// supervisor's record of flown attempts and its re-plan requests, the planner's hop overrides, and a mission whose
// first hop is blocked (an obstacle the estimate never saw holds the drone back) abandoning it for the other route
// after its failures.
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "graph_test_support.h"
#include "supervisor_scenarios.h"

#include "uav_mdp_nav/core/common/angles.h"
#include "uav_mdp_nav/core/estimation/transition_estimator.h"
#include "uav_mdp_nav/core/evaluation/mission_simulation.h"
#include "uav_mdp_nav/core/evaluation/mission_statistics.h"
#include "uav_mdp_nav/core/mission/hop_evidence.h"
#include "uav_mdp_nav/core/mission/mission_supervisor.h"
#include "uav_mdp_nav/core/planning/planner.h"

namespace
{
using namespace uav_mdp_nav::core;

/// The message of the std::invalid_argument that withHopOverrides throws for `hop` ("" when it throws none).
std::string overrideError(const Planner& planner, const HopOverride& hop)
{
  try
  {
    planner.withHopOverrides({hop});
  }
  catch (const std::invalid_argument& e)
  {
    return e.what();
  }
  return "";
}

/// Start 1 (0, 0), goal 3 (4, 0): the short route via 2 (2, 0) with p 0.97 per hop, the detour via 4 (2, 2) with
/// 0.85 per hop. R2 flies the short one; hop 1 -> 2 missing 10 of 100 rollouts re-attached to 1.
struct TwoRoutes
{
  Roadmap roadmap;
  std::vector<HopEstimate> estimates;

  TwoRoutes()
  {
    for (const auto& [id, x, y] :
         {std::tuple<int, double, double>{1, 0.0, 0.0}, {2, 2.0, 0.0}, {3, 4.0, 0.0}, {4, 2.0, 2.0}})
    {
      roadmap.addNode(id, x, y);
    }
    for (const auto& [a, b, p] : {std::tuple<int, int, double>{1, 2, 0.97}, {2, 3, 0.97}, {1, 4, 0.85}, {4, 3, 0.85}})
    {
      roadmap.addEdge(a, b);
      const RoadmapNode& na = roadmap.node(a);
      const RoadmapNode& nb = roadmap.node(b);
      const double time_s = std::hypot(nb.x - na.x, nb.y - na.y) / 0.4;
      estimates.push_back(uav_mdp_nav::test::hopEstimate(a, b, p, time_s, 100));
      estimates.push_back(uav_mdp_nav::test::hopEstimate(b, a, p, time_s, 100));
    }
    estimates[0].successes = 80;  // 1 -> 2: 80 arrived, 10 missed and re-attached to 1, 10 failed
    estimates[0].probability = 0.8;
    estimates[0].misses = 10;
    estimates[0].reattached = {{1, 10}};
  }
};

double hopP(const Planner& planner, int from, int to)
{
  return planner.graph().findEdge(planner.index().indexOf(from), planner.index().indexOf(to))->success_probability;
}

double missP(const Planner& planner, int from, int to)
{
  double total = 0.0;
  for (const MissOutcome& miss :
       planner.graph().findEdge(planner.index().indexOf(from), planner.index().indexOf(to))->misses)
  {
    total += miss.probability;
  }
  return total;
}

/// A drone that flies straight to its target at 0.5 m/s and turns at 1 rad/s, except that it cannot move
/// towards `blocked` (an obstacle holds it back without a collision): the hop there times out at its start.
class BlockedDrone
{
public:
  explicit BlockedDrone(StatePosition blocked) : blocked_(blocked) {}

  void apply(const SupervisorStep& step)
  {
    if (step.command == SupervisorCommand::SetTarget)
    {
      target_ = step.target;
      has_target_ = true;
    }
  }
  void advance(double dt)
  {
    const double dx = target_.x - pose_.x, dy = target_.y - pose_.y;
    const double distance = std::hypot(dx, dy);
    const double heading = distance > 1e-9 ? std::atan2(dy, dx) : target_.theta;
    const double error = wrapAngle(heading - pose_.theta);
    if (std::abs(error) > 1e-9)
    {
      pose_.theta = std::abs(error) <= dt ? heading : wrapAngle(pose_.theta + std::copysign(dt, error));
      return;
    }
    const bool held_back = std::hypot(target_.x - blocked_.x, target_.y - blocked_.y) < 1e-9;
    if (distance > 1e-9 && !held_back)
    {
      const double move = std::min(distance, 0.5 * dt);
      pose_.x += move * dx / distance;
      pose_.y += move * dy / distance;
    }
  }
  bool arrived() const
  {
    return has_target_ && std::hypot(target_.x - pose_.x, target_.y - pose_.y) < 1e-9 &&
           std::abs(wrapAngle(target_.theta - pose_.theta)) < 1e-9;
  }
  const Pose2D& pose() const { return pose_; }

private:
  StatePosition blocked_;
  Pose2D pose_{0.0, 0.0, 0.0};
  Pose2D target_;
  bool has_target_ = false;
};

FlightPlan flightPlanOf(const Planner& planner, const PlanResult& result)
{
  const MissionPlan mission = missionPlanFor(planner.roadmap(), result, planner.estimates());
  return FlightPlan{mission.states, mission.next_state, mission.nominal_time_s, mission.hop_turn_time_s,
                    mission.hop_success_probability};
}

struct BlockedMission
{
  MissionEnd end = MissionEnd::None;
  std::vector<int> visited;          ///< every state the follower was at
  std::vector<std::string> replans;  ///< the Replanned steps' reasons
  std::vector<ReplanRequest> requests;
  int reattachments = 0;
};

/// Flies R2's plan from 1 to 3 on TwoRoutes with the drone held back from state 2, re-planning on every request.
BlockedMission flyBlocked(const MissionSupervisorParams& params)
{
  const TwoRoutes world;
  const Planner planner(world.roadmap, world.estimates);
  const PlanResult first = planner.plan(1, 3, PlanningAlgorithm::MdpR2, 0.0);
  MissionSupervisor supervisor(params);
  supervisor.setPlan(flightPlanOf(planner, first));
  BlockedDrone drone(StatePosition{2.0, 0.0});
  BlockedMission mission;
  constexpr double kDt = 0.1;
  supervisor.onBelief(drone.pose(), 0.05, 0.0);
  drone.apply(supervisor.start(3, std::nan(""), 0.0));
  for (long k = 1; k <= 6000 && supervisor.flying(); ++k)
  {
    const double t = k * kDt;
    drone.advance(kDt);
    const SupervisorStep& step = superviseInProcess(supervisor, drone.pose(), 0.05, drone.arrived(), t);
    if (mission.visited.empty() || mission.visited.back() != supervisor.follower().current_state)
    {
      mission.visited.push_back(supervisor.follower().current_state);
    }
    if (step.replan)
    {
      const ReplanRequest& request = supervisor.replanRequest();
      mission.requests.push_back(request);
      const PlanResult result =
          planner.withHopOverrides(request.overrides)
              .plan(request.start_state, request.goal_state, PlanningAlgorithm::MdpR2, drone.pose().theta);
      supervisor.replan(flightPlanOf(planner, result), t);
      EXPECT_EQ(step.event, SupervisorEvent::Replanned);
      mission.replans.push_back(step.reason);
    }
    drone.apply(step);
    mission.end = step.end;
  }
  mission.reattachments = supervisor.reattachments();
  return mission;
}

MissionSupervisorParams quickTimeouts()
{
  MissionSupervisorParams params;
  params.follower.min_hop_timeout_s = 5.0;
  params.follower.hop_time_factor = 1.5;  // hop 1 -> 2: 1.5 x (5 s + its turn) before it misses
  return params;
}
}  // namespace

TEST(HopEvidence, TheBetaPosteriorMeanWeighsTheEstimateAsPriorStrengthAttempts)
{
  // (p n0 + successes) / (n0 + attempts)
  EXPECT_NEAR(betaPosteriorMean(0.93, 5.0, 0, 2), 4.65 / 7.0, 1e-12);
  EXPECT_NEAR(betaPosteriorMean(0.93, 20.0, 0, 2), 18.6 / 22.0, 1e-12);
  EXPECT_NEAR(betaPosteriorMean(0.5, 5.0, 3, 0), 5.5 / 8.0, 1e-12);
  EXPECT_NEAR(betaPosteriorMean(0.2, 5.0, 1, 1), 2.0 / 7.0, 1e-12);
  EXPECT_DOUBLE_EQ(betaPosteriorMean(0.93, 5.0, 0, 0), 0.93);  // no evidence: the estimate
  EXPECT_DOUBLE_EQ(betaPosteriorMean(1.7, 5.0, 0, 0), 1.0);    // clamped to a probability
  // Many failures drive it to 0 whatever the prior; a stronger prior moves less.
  EXPECT_LT(betaPosteriorMean(0.99, 5.0, 0, 1000), 0.005);
  EXPECT_GT(betaPosteriorMean(0.93, 50.0, 0, 2), betaPosteriorMean(0.93, 5.0, 0, 2));
}

TEST(HopEvidence, AttemptsAreCountedPerDirectedHopAndOnlyFailedHopsAreOverridden)
{
  HopEvidence evidence;
  evidence.record(12, 15, 0.93, false);
  evidence.record(12, 15, 0.41, false);  // a re-solved plan's probability is not the prior
  evidence.record(15, 12, 0.90, true);
  evidence.record(3, 4, 0.80, true);
  evidence.record(3, 4, 0.80, false);
  ASSERT_NE(evidence.attempts(12, 15), nullptr);
  EXPECT_EQ(evidence.attempts(12, 15)->failures, 2);
  EXPECT_EQ(evidence.attempts(12, 15)->successes, 0);
  EXPECT_DOUBLE_EQ(evidence.attempts(12, 15)->prior_p, 0.93);
  EXPECT_EQ(evidence.attempts(15, 12)->successes, 1);
  EXPECT_EQ(evidence.attempts(99, 12), nullptr);
  const std::vector<HopOverride> overrides = evidence.overrides(5.0);
  ASSERT_EQ(overrides.size(), 2u);  // 15 -> 12 never failed: it keeps its estimate
  EXPECT_EQ(overrides[0].from, 12);
  EXPECT_EQ(overrides[0].to, 15);
  EXPECT_NEAR(overrides[0].probability, 4.65 / 7.0, 1e-12);
  EXPECT_EQ(overrides[1].from, 3);
  EXPECT_NEAR(overrides[1].probability, (4.0 + 1.0) / 7.0, 1e-12);
  EXPECT_EQ(describeHopEvidence(*evidence.attempts(12, 15), 5.0), "hop 12->15 failed 2 of 2: p 0.93 -> 0.66");
  evidence.clear();
  EXPECT_TRUE(evidence.overrides(5.0).empty());
}

TEST(HopOverrides, TheArrivalTakesTheOverrideTheMissesKeepTheirShareAndTheRestFails)
{
  const TwoRoutes world;
  const Planner planner(world.roadmap, world.estimates);
  ASSERT_NEAR(hopP(planner, 1, 2), 0.8, 1e-12);
  ASSERT_NEAR(missP(planner, 1, 2), 0.1, 1e-12);
  const Planner lowered = planner.withHopOverrides({{1, 2, 0.4}});
  EXPECT_NEAR(hopP(lowered, 1, 2), 0.4, 1e-12);
  EXPECT_NEAR(missP(lowered, 1, 2), 0.05, 1e-12);                // miss : arrive stays 1 : 8; the failure grows to 0.55
  EXPECT_NEAR(hopP(lowered, 2, 1), hopP(planner, 2, 1), 1e-12);  // the other direction is another hop
  EXPECT_NEAR(hopP(planner, 1, 2), 0.8, 1e-12);                  // the original planner is unchanged
  // Raised so that arrive + misses would exceed 1: the misses take what is left.
  const Planner raised = planner.withHopOverrides({{1, 2, 0.95}});
  EXPECT_NEAR(hopP(raised, 1, 2), 0.95, 1e-12);
  EXPECT_NEAR(missP(raised, 1, 2), 0.05, 1e-12);
  // The plan reports the probabilities it was solved with.
  const PlanResult result = lowered.plan(1, 3, PlanningAlgorithm::MdpR1);
  for (std::size_t i = 0; i < result.policy_states.size(); ++i)
  {
    if (result.policy_states[i] == 1)
    {
      EXPECT_EQ(result.policy_next[i], 4);
      EXPECT_NEAR(result.policy_hop_probability[i], 0.85, 1e-12);
    }
  }
  for (const auto& [bad, named] :
       {std::pair<HopOverride, std::string>{{1, 3, 0.5}, "hop override 1->3: not an estimated hop"},
        {{1, 2, 1.5}, "hop override 1->2: probability must be in [0, 1], got 1.5"},
        {{1, 2, std::nan("")}, "hop override 1->2: probability must be in [0, 1], got nan"}})
  {
    EXPECT_EQ(overrideError(planner, bad).find(named), 0u) << overrideError(planner, bad);
  }
}

TEST(LiveReplanning, ABlockedHopIsAbandonedForTheOtherRouteAfterItsFailures)
{
  const BlockedMission mission = flyBlocked(quickTimeouts());
  EXPECT_EQ(mission.end, MissionEnd::Succeeded);
  // R2 flies 1 -> 2 -> 3 first. The first failure leaves 1 -> 2 at (0.8 x 5) / 6 = 0.67, still worth it against
  // the detour's 0.85 x 0.85; the second takes it to 4 / 7 = 0.57: the detour.
  ASSERT_EQ(mission.requests.size(), 2u);
  for (std::size_t k = 0; k < mission.requests.size(); ++k)
  {
    EXPECT_EQ(mission.requests[k].start_state, 1);
    EXPECT_EQ(mission.requests[k].failed.from, 1);
    EXPECT_EQ(mission.requests[k].failed.to, 2);
    EXPECT_EQ(mission.requests[k].failed.failures, static_cast<int>(k) + 1);
    ASSERT_EQ(mission.requests[k].overrides.size(), 1u);
  }
  EXPECT_NEAR(mission.requests[0].overrides[0].probability, 4.0 / 6.0, 1e-12);
  EXPECT_NEAR(mission.requests[1].overrides[0].probability, 4.0 / 7.0, 1e-12);
  ASSERT_EQ(mission.replans.size(), 2u);
  EXPECT_EQ(mission.replans[0], "hop 1->2 failed 1 of 1: p 0.80 -> 0.67; route now 1 -> 2 -> 3");
  EXPECT_EQ(mission.replans[1], "hop 1->2 failed 2 of 2: p 0.80 -> 0.57; route now 1 -> 4 -> 3");
  EXPECT_EQ(mission.visited, (std::vector<int>{1, 4, 3}));
  EXPECT_EQ(mission.reattachments, 2);
}

TEST(LiveReplanning, WithoutReplanningTheBlockedHopIsRetriedUntilTheMissedHopsAbort)
{
  MissionSupervisorParams params = quickTimeouts();
  params.replan_on_failure = false;
  const BlockedMission mission = flyBlocked(params);
  EXPECT_TRUE(mission.requests.empty());
  EXPECT_EQ(mission.end, MissionEnd::MissedHops);
  EXPECT_EQ(mission.visited, (std::vector<int>{1}));
}

TEST(LiveReplanning, APriorWorthManyFlightsNeedsMoreFailures)
{
  MissionSupervisorParams params = quickTimeouts();
  params.replan_prior_strength = 20.0;  // 1 -> 2 after k failures: 16 / (20 + k), below the detour's from k = 5
  BlockedMission mission = flyBlocked(params);
  EXPECT_EQ(mission.end, MissionEnd::Succeeded);
  ASSERT_EQ(mission.requests.size(), 5u);
  EXPECT_EQ(mission.replans[3], "hop 1->2 failed 4 of 4: p 0.80 -> 0.67; route now 1 -> 2 -> 3");
  EXPECT_EQ(mission.replans[4], "hop 1->2 failed 5 of 5: p 0.80 -> 0.64; route now 1 -> 4 -> 3");
  EXPECT_EQ(mission.visited, (std::vector<int>{1, 4, 3}));
  EXPECT_EQ(mission.reattachments, 5);
  // One re-attachment fewer allowed: the missed hops abort before the evidence is strong enough.
  params.follower.max_reattachments = 4;
  mission = flyBlocked(params);
  EXPECT_EQ(mission.end, MissionEnd::MissedHops);
  EXPECT_EQ(mission.requests.size(), 4u);
  EXPECT_EQ(mission.visited, (std::vector<int>{1}));
}

TEST(LiveReplanning, AHoldMidHopIsAFailureReplannedForAtTheResumption)
{
  using supervisor_scenarios::kDt;
  supervisor_scenarios::Script script;
  script.lost_from_s = 5.0;  // mid-hop 2 -> 3 (the line plan: 1 (0, 0) -> 2 (2, 0) -> 3 (4, 0); 1 -> 2 took 4.2 s)
  script.lost_until_s = 9.0;
  MissionSupervisor supervisor;
  FlightPlan plan = supervisor_scenarios::linePlan();
  plan.hop_success_probability[hopKey(2, 3)] = 0.9;
  supervisor.setPlan(plan);
  supervisor_scenarios::ScriptedDrone drone(script);
  supervisor.onBelief(drone.pose(), drone.positionStd(0.0), 0.0);
  drone.apply(supervisor.start(3, 0.0, 0.0));
  std::vector<double> replan_times;
  std::vector<SupervisorEvent> replan_events;
  for (long k = 1; k <= 1200 && supervisor.flying(); ++k)
  {
    const double t = k * kDt;
    drone.advance(t);
    const SupervisorStep& step = superviseInProcess(supervisor, drone.pose(), drone.positionStd(t), drone.arrived(), t);
    if (step.replan)
    {
      replan_times.push_back(t);
      replan_events.push_back(step.event);
    }
    drone.apply(step);
  }
  // One request, at the resumption (9 s), not at the hold's start; the flight went on with its policy.
  ASSERT_EQ(replan_times.size(), 1u);
  EXPECT_NEAR(replan_times[0], 9.0, 0.15);
  EXPECT_EQ(replan_events[0], SupervisorEvent::Resumed);
  const ReplanRequest& request = supervisor.replanRequest();
  EXPECT_EQ(request.start_state, 2);  // the nearer end of the interrupted hop
  EXPECT_EQ(request.failed.from, 2);
  EXPECT_EQ(request.failed.to, 3);
  EXPECT_EQ(request.failed.failures, 1);
  EXPECT_EQ(request.goal_state, 3);
  ASSERT_EQ(request.overrides.size(), 1u);
  EXPECT_NEAR(request.overrides[0].probability, 4.5 / 6.0, 1e-12);
  EXPECT_EQ(request.summary, "hop 2->3 failed 1 of 1: p 0.90 -> 0.75");
  // 1 -> 2 arrived (prior 1: not in the plan); 2 -> 3 flown again from 2 after the resumption arrived.
  const HopAttempts* first = supervisor.hopEvidence().attempts(1, 2);
  ASSERT_NE(first, nullptr);
  EXPECT_EQ(first->successes, 1);
  EXPECT_EQ(first->failures, 0);
  EXPECT_DOUBLE_EQ(first->prior_p, 1.0);
  const HopAttempts* second = supervisor.hopEvidence().attempts(2, 3);
  ASSERT_NE(second, nullptr);
  EXPECT_EQ(second->successes, 1);
  EXPECT_EQ(second->failures, 1);
  EXPECT_FALSE(supervisor.flying());
}

namespace
{
/// A 5 x 4 m room (x in [-1, 4], y in [-2, 2]) with markers on the east, north and west walls; the simulator's copy
/// has a block the planner's lacks (x in [0.5, 0.8], y in [-0.3, 0.3]) on the direct hop 0 (0, 0) -> 1 (2.5, 0).
/// The detour 0 -> 2 (0, 1.2) -> 1 clears it.
struct UnseenObstacleWorld
{
  OccupancyMap planner_map{100, 80, 0.05, -1.0, -2.0};
  OccupancyMap world_map{100, 80, 0.05, -1.0, -2.0};
  MarkerMap markers;
  Roadmap roadmap;
  std::vector<HopEstimate> estimates;
  std::unique_ptr<DistanceFieldChecker> world_checker;

  UnseenObstacleWorld()
  {
    for (OccupancyMap* map : {&planner_map, &world_map})
    {
      for (int ix = 0; ix < map->width(); ++ix)
      {
        map->setValue({ix, 0}, kCellOccupied);
        map->setValue({ix, map->height() - 1}, kCellOccupied);
      }
      for (int iy = 0; iy < map->height(); ++iy)
      {
        map->setValue({0, iy}, kCellOccupied);
        map->setValue({map->width() - 1, iy}, kCellOccupied);
      }
    }
    for (int ix = 30; ix < 36; ++ix)  // x in [0.5, 0.8)
    {
      for (int iy = 34; iy < 46; ++iy)  // y in [-0.3, 0.3)
      {
        world_map.setValue({ix, iy}, kCellOccupied);
      }
    }
    std::vector<MarkerPose> poses;
    for (int i = 0; i < 4; ++i)
    {
      poses.push_back({i, 3.9, -1.2 + 0.8 * i, M_PI, 0.2, {}});
      poses.push_back({10 + i, 0.0 + 0.9 * i, 1.9, -M_PI / 2, 0.2, {}});
      poses.push_back({20 + i, -0.9, -1.2 + 0.8 * i, 0.0, 0.2, {}});
    }
    markers = MarkerMap("DICT_4X4_50", poses);
    roadmap.addNode(0, 0.0, 0.0);
    roadmap.addNode(1, 2.5, 0.0);
    roadmap.addNode(2, 0.0, 1.2);
    roadmap.addEdge(0, 1);
    roadmap.addEdge(0, 2);
    roadmap.addEdge(2, 1);
    TransitionEstimatorParams params;  // Algorithm 1 on the planner's map: it never sees the block
    params.samples = 200;
    params.threads = 1;
    estimates = estimateTransitions(DistanceFieldChecker(planner_map), directedHops(roadmap), params);
    world_checker = std::make_unique<DistanceFieldChecker>(world_map);
  }
};
}  // namespace

TEST(LiveReplanning, AnObstacleOnlyInTheSimulatorsMapIsFlownAroundAfterItsHopFails)
{
  const UnseenObstacleWorld w;
  const Planner planner(w.roadmap, w.estimates);
  const PlanResult first = planner.plan(0, 1, PlanningAlgorithm::MdpR2, 0.0);
  ASSERT_EQ(first.path, (std::vector<int>{0, 1})) << "the planner must believe the direct hop clear";
  const MissionPlan plan = missionPlanFor(w.roadmap, first, w.estimates);
  MissionConfig config;
  config.obstacles_hold_back = true;  // held at the block, not crashed: the hop misses
  const MissionWorld world{&w.world_map, w.world_checker.get(), &w.markers, &planner};
  std::vector<MissionResult> results;
  for (std::uint64_t seed = 1; seed <= 3; ++seed)
  {
    const MissionResult& r = results.emplace_back(runMission(config, plan, world, seed));
    ASSERT_EQ(r.outcome, MissionOutcome::Succeeded) << "seed " << seed << ": " << r.reason;
    ASSERT_FALSE(r.replans.empty()) << "seed " << seed;
    EXPECT_EQ(r.replans.back().find("hop 0->1 failed"), 0u) << r.replans.back();
    EXPECT_NE(r.replans.back().find("route now 0 -> 2 -> 1"), std::string::npos) << r.replans.back();
    ASSERT_FALSE(r.hops.empty());
    EXPECT_EQ(r.hops.front().from, 0);
    EXPECT_EQ(r.hops.front().to, 1);
    EXPECT_FALSE(r.hops.front().arrived);
    EXPECT_EQ(r.visited_states, (std::vector<int>{0, 2, 1})) << "seed " << seed;
  }
  double replans = 0.0;
  for (const MissionResult& r : results)
  {
    replans += static_cast<double>(r.replans.size());
  }
  EXPECT_DOUBLE_EQ(summarizeMissions(results, plan.planned_path).mean_replans, replans / 3.0);
  // The same mission without re-planning keeps trying the blocked hop (each attempt 3 x its nominal + turn time,
  // 57.65 s) until the simulated horizon (300 s) ends it.
  const MissionWorld no_replanning{&w.world_map, w.world_checker.get(), &w.markers, nullptr};
  const MissionResult stuck = runMission(config, plan, no_replanning, 1);
  EXPECT_EQ(stuck.outcome, MissionOutcome::Timeout) << stuck.reason;
  EXPECT_TRUE(stuck.replans.empty());
  EXPECT_EQ(stuck.visited_states, (std::vector<int>{0}));
  ASSERT_GE(stuck.hops.size(), 4u);
  for (const MissionHopRecord& hop : stuck.hops)
  {
    EXPECT_EQ(hop.to, 1);
    EXPECT_FALSE(hop.arrived);
  }
}
