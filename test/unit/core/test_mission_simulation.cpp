// One closed-loop mission (simulator, observations, EKF, controller on the belief, PolicyFollower): determinism,
// success on a free straight mission, a collision counted with its reason, lost localization without markers,
// faults and bad input turned into outcomes, hop records, the camera chain, a paper_room plan end to end.
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "uav_mdp_nav/core/evaluation/mission_simulation.h"
#include "uav_mdp_nav/core/evaluation/mission_statistics.h"
#include "uav_mdp_nav/core/estimation/roadmap_estimation.h"

namespace
{
using namespace uav_mdp_nav::core;

/// A 5 x 4 m room (x in [-1, 4], y in [-2, 2]) with markers on the east, north and west walls, and optionally a
/// wall across it (x in [1.2, 1.4]).
struct StraightWorld
{
  explicit StraightWorld(bool wall, bool with_markers = true) : map(100, 80, 0.05, -1.0, -2.0)
  {
    for (int ix = 0; ix < map.width(); ++ix)  // outer walls
    {
      map.setValue({ix, 0}, kCellOccupied);
      map.setValue({ix, map.height() - 1}, kCellOccupied);
    }
    for (int iy = 0; iy < map.height(); ++iy)
    {
      map.setValue({0, iy}, kCellOccupied);
      map.setValue({map.width() - 1, iy}, kCellOccupied);
      for (int ix = 44; wall && ix < 48; ++ix)
      {
        map.setValue({ix, iy}, kCellOccupied);
      }
    }
    std::vector<MarkerPose> poses;
    for (int i = 0; with_markers && i < 4; ++i)
    {
      poses.push_back({i, 3.9, -1.2 + 0.8 * i, M_PI, 0.2, {}});           // east, facing west
      poses.push_back({10 + i, 0.0 + 0.9 * i, 1.9, -M_PI / 2, 0.2, {}});  // north, facing south
      poses.push_back({20 + i, -0.9, -1.2 + 0.8 * i, 0.0, 0.2, {}});      // west, facing east
    }
    markers = MarkerMap("DICT_4X4_50", poses);
    checker = std::make_unique<DistanceFieldChecker>(map);
  }

  MissionWorld world() const { return {&map, checker.get(), &markers, nullptr}; }

  /// 0 = (0, 0) -> 1 = (2.5, 0): one hop, then face north.
  MissionPlan plan() const
  {
    MissionPlan plan;
    plan.states = {{0, {0.0, 0.0}}, {1, {2.5, 0.0}}};
    plan.next_state = {{0, 1}, {1, -1}};
    plan.nominal_time_s[hopKey(0, 1)] = 8.0;
    plan.start_state = 0;
    plan.goal_state = 1;
    plan.goal_heading_rad = M_PI / 2;
    plan.start_pose = {0.0, 0.0, 0.3};
    plan.planned_path = {0, 1};
    return plan;
  }

  OccupancyMap map;
  MarkerMap markers;
  std::unique_ptr<DistanceFieldChecker> checker;
};

void expectSameResult(const MissionResult& a, const MissionResult& b)
{
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_EQ(a.time_s, b.time_s);
  EXPECT_EQ(a.final_pose.x, b.final_pose.x);
  EXPECT_EQ(a.final_pose.y, b.final_pose.y);
  EXPECT_EQ(a.final_pose.theta, b.final_pose.theta);
  EXPECT_EQ(a.visited_states, b.visited_states);
  EXPECT_EQ(a.hops.size(), b.hops.size());
  EXPECT_EQ(a.corrections_accepted, b.corrections_accepted);
  EXPECT_EQ(a.reattachments, b.reattachments);
}
}  // namespace

TEST(MissionSimulation, AFreeStraightMissionSucceedsByGroundTruth)
{
  const StraightWorld w(false);
  const MissionPlan plan = w.plan();
  int succeeded = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed)
  {
    const MissionResult r = runMission(MissionConfig{}, plan, w.world(), seed);
    ASSERT_EQ(r.outcome, MissionOutcome::Succeeded) << "seed " << seed << ": " << r.reason;
    ++succeeded;
    EXPECT_TRUE(r.reason.empty());
    EXPECT_LT(r.final_position_error_m, 0.15) << "seed " << seed;
    EXPECT_LT(r.final_heading_error_rad, 0.1) << "seed " << seed;
    ASSERT_EQ(r.hops.size(), 1u);
    EXPECT_EQ(r.hops[0].from, 0);
    EXPECT_EQ(r.hops[0].to, 1);
    EXPECT_TRUE(r.hops[0].arrived);
    EXPECT_TRUE(r.hops[0].within_margin);
    EXPECT_LT(r.hops[0].end_error_m, 0.2);
    EXPECT_GT(r.hops[0].time_s, 2.5 / 0.4);  // 2.5 m at <= 0.4 m/s
    EXPECT_EQ(r.visited_states, (std::vector<int>{0, 1}));
    EXPECT_TRUE(r.strictSuccess(plan.planned_path)) << "seed " << seed << " reattachments " << r.reattachments;
    EXPECT_FALSE(r.strictSuccess({0, 2, 1}));
    EXPECT_GT(r.corrections_accepted, 50);
    EXPECT_GT(r.time_s, r.hops[0].time_s);  // the turns before and after
  }
  EXPECT_EQ(succeeded, 10);
}

TEST(MissionSimulation, TheSameSeedGivesTheSameMissionAndAnotherSeedAnother)
{
  const StraightWorld w(false);
  MissionConfig config;
  config.record_trajectory = true;
  const MissionResult a = runMission(config, w.plan(), w.world(), 42);
  const MissionResult b = runMission(config, w.plan(), w.world(), 42);
  expectSameResult(a, b);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i)
  {
    EXPECT_EQ(a.trajectory[i].belief.x, b.trajectory[i].belief.x);
    EXPECT_EQ(a.trajectory[i].truth.y, b.trajectory[i].truth.y);
  }
  const MissionResult c = runMission(config, w.plan(), w.world(), 43);
  EXPECT_NE(a.final_pose.x, c.final_pose.x);
  // The trajectory: every 0.1 s, true and believed poses apart by centimetres, not metres.
  ASSERT_GT(a.trajectory.size(), 100u);
  EXPECT_NEAR(a.trajectory[1].time_s - a.trajectory[0].time_s, 0.1, 1e-9);
  for (const MissionSample& s : a.trajectory)
  {
    EXPECT_LT(std::hypot(s.truth.x - s.belief.x, s.truth.y - s.belief.y), 0.3);
    EXPECT_GT(s.position_std_m, 0.0);
  }
}

TEST(MissionSimulation, APolicyIntoAWallCollidesAndSaysWhere)
{
  const StraightWorld w(true);
  const MissionResult r = runMission(MissionConfig{}, w.plan(), w.world(), 1);
  ASSERT_EQ(r.outcome, MissionOutcome::Collision) << r.reason;
  EXPECT_NE(r.reason.find("hit an obstacle"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("HOPPING 0 -> 1"), std::string::npos) << r.reason;
  EXPECT_NEAR(r.final_pose.x, 1.2 - kDefaultFootprintRadiusM, 0.1);  // stopped at the wall's face
  ASSERT_EQ(r.hops.size(), 1u);
  EXPECT_TRUE(r.hops[0].collided);
  EXPECT_FALSE(r.hops[0].within_margin);
  EXPECT_FALSE(r.strictSuccess(w.plan().planned_path));
  EXPECT_EQ(r.last_flight_phase, FollowerPhase::Hopping);
  EXPECT_EQ(failurePhase(r), "hop");
  const MissionSummary summary = summarizeMissions({r}, w.plan().planned_path);
  EXPECT_EQ(summary.failures_by_phase.at("hop"), 1);
  EXPECT_EQ(summary.failures_by_phase.at("turn"), 0);
  EXPECT_EQ(summary.failures_by_phase.size(), failurePhases().size());
}

TEST(MissionSimulation, NoMarkersLoseTheLocalization)
{
  const StraightWorld w(false, false);
  // The covariance only grows without corrections: the supervisor holds once the std passes its limit (0.3 m:
  // this short flight stays below the default, config/mission_executive.yaml's 0.5 m), and the drone held still
  // with no marker in view cannot recover: LostLocalization after localization_recovery_timeout_s.
  MissionConfig tight;
  tight.supervisor.max_position_std_m = 0.3;
  tight.supervisor.localization_recovery_timeout_s = 5.0;
  const MissionResult r = runMission(tight, w.plan(), w.world(), 1);
  ASSERT_EQ(r.outcome, MissionOutcome::LostLocalization) << r.reason;
  EXPECT_NE(r.reason.find("max_position_std_m 0.3"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("localization_recovery_timeout_s (5 s)"), std::string::npos) << r.reason;
  EXPECT_EQ(r.corrections_accepted, 0);
  EXPECT_GT(r.max_position_std_m, 0.3);
  EXPECT_EQ(failurePhase(r), "lost_localization");

  // With the default 30 s hold the same mission ends at least 25 s later (no hysteresis: the hovering filter's std
  // may dip under the limit once, the flight resumes and holds again).
  MissionConfig held = tight;
  held.supervisor.localization_recovery_timeout_s = 30.0;
  const MissionResult s = runMission(held, w.plan(), w.world(), 1);
  ASSERT_EQ(s.outcome, MissionOutcome::LostLocalization) << s.reason;
  EXPECT_NE(s.reason.find("localization_recovery_timeout_s (30 s)"), std::string::npos) << s.reason;
  EXPECT_GE(s.time_s, r.time_s + 25.0 - 0.06);
  EXPECT_LT(s.time_s, MissionConfig{}.max_mission_time_s);
}

TEST(MissionSimulation, TheMissionTimeoutEndsAMissionNotDone)
{
  const StraightWorld w(false);
  MissionConfig config;
  config.max_mission_time_s = 6.0;
  const MissionResult r = runMission(config, w.plan(), w.world(), 1);
  ASSERT_EQ(r.outcome, MissionOutcome::Timeout) << r.reason;
  EXPECT_NE(r.reason.find("max_mission_time_s"), std::string::npos) << r.reason;
  EXPECT_NEAR(r.time_s, 6.0, 1e-6);
  EXPECT_EQ(failurePhase(r), "timeout");
}

TEST(MissionSimulation, AFaultInsideARunIsAnOutcomeAndBadInputIsNamed)
{
  const StraightWorld w(false);
  const MissionResult fault = runMission(MissionConfig{}, w.plan(), w.world(), 1,
                                         [](double t)
                                         {
                                           if (t > 2.0)
                                           {
                                             throw std::runtime_error("injected");
                                           }
                                         });
  EXPECT_EQ(fault.outcome, MissionOutcome::Fault);
  EXPECT_NE(fault.reason.find("injected"), std::string::npos) << fault.reason;
  EXPECT_NEAR(fault.time_s, 2.0, 0.06);  // what was flown is kept

  MissionConfig bad;
  bad.dt_s = -1.0;
  MissionResult r = runMission(bad, w.plan(), w.world(), 1);
  EXPECT_EQ(r.outcome, MissionOutcome::InvalidInput);
  EXPECT_NE(r.reason.find("dt_s"), std::string::npos) << r.reason;
  bad = MissionConfig{};
  bad.initial_covariance(0, 0) = -1.0;
  r = runMission(bad, w.plan(), w.world(), 1);
  EXPECT_EQ(r.outcome, MissionOutcome::InvalidInput);
  EXPECT_NE(r.reason.find("initial_covariance"), std::string::npos) << r.reason;

  MissionPlan plan = w.plan();
  plan.goal_state = 7;
  r = runMission(MissionConfig{}, plan, w.world(), 1);
  EXPECT_EQ(r.outcome, MissionOutcome::InvalidInput);
  EXPECT_NE(r.reason.find("goal state 7"), std::string::npos) << r.reason;
  plan = w.plan();
  plan.start_pose.x = std::nan("");
  r = runMission(MissionConfig{}, plan, w.world(), 1);
  EXPECT_EQ(r.outcome, MissionOutcome::InvalidInput);
  EXPECT_NE(r.reason.find("start_pose"), std::string::npos) << r.reason;
  MissionWorld no_markers = w.world();
  no_markers.markers = nullptr;
  r = runMission(MissionConfig{}, w.plan(), no_markers, 1);
  EXPECT_EQ(r.outcome, MissionOutcome::InvalidInput);

  // A policy with no action at the start: the follower's reason.
  plan = w.plan();
  plan.next_state[0] = -1;
  r = runMission(MissionConfig{}, plan, w.world(), 1);
  EXPECT_EQ(r.outcome, MissionOutcome::Aborted);
  EXPECT_NE(r.reason.find("no action at state 0"), std::string::npos) << r.reason;
}

TEST(MissionSimulation, TheRenderedCameraAndTheDetectorCloseTheLoopToo)
{
  const StraightWorld w(false);
  MissionConfig config;
  config.observations = ObservationSource::Camera;
  const MissionResult r = runMission(config, w.plan(), w.world(), 3);
  ASSERT_EQ(r.outcome, MissionOutcome::Succeeded) << r.reason;
  EXPECT_LT(r.final_position_error_m, 0.15);
  EXPECT_LT(r.final_heading_error_rad, 0.1);
  EXPECT_GT(r.corrections_accepted, 50);
  const MissionResult again = runMission(config, w.plan(), w.world(), 3);
  expectSameResult(r, again);
}

TEST(MissionSimulation, APaperRoomPlanIsFlownHopByHop)
{
  const std::string maps = std::string(UAV_SOURCE_DIR) + "/maps/";
  const OccupancyMap map = OccupancyMap::loadFromYaml(maps + "paper_room.yaml");
  const Roadmap roadmap = Roadmap::load(maps + "paper_room_roadmap.yaml");
  const MarkerMap markers = MarkerMap::loadYaml(maps + "paper_room_markers.yaml");
  const DistanceFieldChecker checker(map);
  TransitionEstimatorParams params;
  params.samples = 60;
  params.threads = 1;
  const RoadmapEstimate estimate =
      estimateRoadmap(checker, readFileBytes(maps + "paper_room.yaml"), map, roadmap, params, nullptr);
  const Planner planner(roadmap, estimate.estimates);
  const PlanResult r1 = planner.plan(10, 14, PlanningAlgorithm::MdpR1);
  const MissionPlan plan = missionPlanFor(roadmap, r1, estimate.estimates);
  EXPECT_EQ(plan.start_state, 10);
  EXPECT_EQ(plan.goal_state, 14);
  EXPECT_EQ(plan.states.size(), 28u);
  EXPECT_EQ(plan.next_state.size(), 28u);
  EXPECT_EQ(plan.nominal_time_s.size(), 84u);
  const MissionWorld world{&map, &checker, &markers, nullptr};
  int succeeded = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed)
  {
    const MissionResult m = runMission(MissionConfig{}, plan, world, seed);
    if (m.outcome != MissionOutcome::Succeeded)
    {
      continue;
    }
    ++succeeded;
    EXPECT_EQ(m.visited_states.front(), 10);
    EXPECT_EQ(m.visited_states.back(), 14);
    EXPECT_GE(m.hops.size(), r1.path.size() - 1);
    EXPECT_LT(m.final_position_error_m, 0.15);
    if (m.reattachments == 0)
    {
      EXPECT_EQ(m.visited_states, r1.path);
    }
  }
  EXPECT_GE(succeeded, 7);

  // Not worth flying: said, not flown.
  PlanResult nothing = r1;
  nothing.worth_flying = false;
  nothing.path.clear();
  EXPECT_THROW(missionPlanFor(roadmap, nothing, estimate.estimates), std::invalid_argument);
}

TEST(MissionStatistics, WilsonNewcombeAndWelchIntervals)
{
  // Newcombe (1998), Table II, example (a): 56/70 against 48/80, method 10: 0.0524 to 0.3339.
  const Difference d = newcombeDifference(proportion(56, 70), proportion(48, 80));
  EXPECT_NEAR(d.value, 0.2, 1e-12);
  EXPECT_NEAR(d.ci95_low, 0.0524, 5e-5);
  EXPECT_NEAR(d.ci95_high, 0.3339, 5e-5);
  const Proportion all = proportion(500, 500);
  EXPECT_EQ(all.rate, 1.0);
  EXPECT_TRUE(all.contains(1.0));
  EXPECT_NEAR(all.ci95_low, 0.9924, 1e-4);
  const Difference tie = newcombeDifference(all, all);
  EXPECT_EQ(tie.value, 0.0);
  EXPECT_LT(tie.ci95_low, 0.0);
  EXPECT_GT(tie.ci95_high, 0.0);
  EXPECT_FALSE(proportion(0, 0).contains(1.5));

  const SampleStats a = sampleStats({1.0, 2.0, 3.0, 4.0});
  EXPECT_EQ(a.n, 4);
  EXPECT_DOUBLE_EQ(a.mean, 2.5);
  EXPECT_NEAR(a.std, std::sqrt(5.0 / 3.0), 1e-12);
  EXPECT_DOUBLE_EQ(a.median, 2.5);
  EXPECT_DOUBLE_EQ(a.p95, 3.85);
  EXPECT_DOUBLE_EQ(a.max, 4.0);
  const SampleStats b = sampleStats({2.0, 2.0});
  const Difference t = meanDifference(a, b);
  EXPECT_DOUBLE_EQ(t.value, 0.5);
  EXPECT_NEAR(t.ci95_high - t.value, 1.96 * std::sqrt(5.0 / 3.0 / 4.0), 1e-12);
  const Difference none = meanDifference(a, sampleStats({}));
  EXPECT_EQ(none.ci95_low, none.ci95_high);
}

TEST(MissionStatistics, SummaryAndCalibrationCountEveryOutcomeAndHop)
{
  std::vector<MissionResult> results(4);
  results[0].outcome = MissionOutcome::Succeeded;
  results[0].time_s = 10.0;
  results[0].hops = {{0, 1, true, true, false, 0.05, 5.0}, {1, 2, true, true, false, 0.05, 5.0}};
  results[1].outcome = MissionOutcome::Succeeded;  // a missed hop, re-attached: success, not strict
  results[1].time_s = 20.0;
  results[1].reattachments = 1;
  results[1].hops = {{0, 1, false, false, false, 0.4, 15.0}, {1, 2, true, true, false, 0.05, 5.0}};
  results[2].outcome = MissionOutcome::Collision;
  results[2].reason = "the footprint hit an obstacle at (1, 2) during HOPPING 0 -> 1";
  results[2].where = "HOPPING 0 -> 1";
  results[2].hops = {{0, 1, false, false, true, 0.3, 2.0}};
  results[3].outcome = MissionOutcome::Fault;
  results[3].reason = "fault inside the run: boom";
  const MissionSummary s = summarizeMissions(results, {0, 1, 2});
  EXPECT_EQ(s.runs, 4);
  EXPECT_EQ(s.success.successes, 2);
  EXPECT_EQ(s.strict_success.successes, 1);
  EXPECT_EQ(s.outcomes.size(), 7u);
  EXPECT_EQ(s.outcomes.at(MissionOutcome::Timeout), 0);
  EXPECT_DOUBLE_EQ(s.rate(MissionOutcome::Collision), 0.25);
  EXPECT_DOUBLE_EQ(s.rate(MissionOutcome::Fault), 0.25);
  EXPECT_EQ(s.failures_by_reason.at("collision during HOPPING 0 -> 1"), 1);
  EXPECT_EQ(s.failures_by_reason.at("fault: fault inside the run: boom"), 1);
  EXPECT_DOUBLE_EQ(s.time_s.mean, 15.0);
  EXPECT_DOUBLE_EQ(s.mean_reattachments, 0.25);
  EXPECT_EQ(s.hop_attempts, 5);
  EXPECT_EQ(s.hops_within_margin, 3);

  HopEstimate e01;
  e01.from = 0;
  e01.to = 1;
  e01.probability = 0.3;
  std::vector<const MissionResult*> all;
  for (const MissionResult& r : results)
  {
    all.push_back(&r);
  }
  const std::vector<HopCalibration> hops = calibrateHops(all, {e01});
  ASSERT_EQ(hops.size(), 2u);
  EXPECT_EQ(hops[0].from, 0);
  EXPECT_EQ(hops[0].measured.n, 3);
  EXPECT_EQ(hops[0].measured.successes, 1);
  EXPECT_TRUE(hops[0].prediction_inside);  // 0.3 inside 1/3's interval
  EXPECT_EQ(hops[1].measured.n, 2);
  EXPECT_TRUE(std::isnan(hops[1].predicted));  // no estimate for 1 -> 2
  EXPECT_FALSE(hops[1].prediction_inside);
}
