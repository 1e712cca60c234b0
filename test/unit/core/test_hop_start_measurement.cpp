// The EKF rollouts' hop start: the true pose's offset from s (start_offset_*: off by default, and then the rollouts
// are today's bit for bit), and HopStartMode::Measured, where a pilot pass of rollouts measures the offset and the
// belief error at the hops' own arrivals (measureHopStart) and estimateRoadmap flies the estimate from them.
#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "estimator_test_support.h"
#include "paper_room.h"
#include "temp_dir.h"

#include "uav_mdp_nav/core/estimation/hop_start_measurement.h"
#include "uav_mdp_nav/core/estimation/roadmap_estimation.h"
#include "uav_mdp_nav/core/planning/roadmap_graph.h"

namespace
{
using namespace uav_mdp_nav::core;

TransitionEstimatorParams ekfParams()
{
  TransitionEstimatorParams params;
  params.samples = 200;
  params.belief_model = BeliefModel::Ekf;
  params.ekf_rollout.markers = wallAhead();
  return params;
}

/// Hops along the corridor towards the markers, of several lengths.
std::vector<Hop> corridorHops()
{
  std::vector<Hop> hops;
  for (int i = 0; i < 6; ++i)
  {
    hops.push_back({i, i + 1, 0.3 * i, 0.0, 1.8 + 0.2 * i, 0.0});
  }
  return hops;
}

/// Per-axis RMS arrival errors of `rollouts` rollouts per hop, flown here by hand from seeds the pilot never uses.
HopStartMeasurement arrivalsByHand(const std::vector<Hop>& hops, const TransitionEstimatorParams& params, int rollouts)
{
  EkfRollout ekf(params.ekf_rollout);
  NoisyUnicycle motion(params.noise);
  double offset_m2 = 0, offset_rad2 = 0, belief_m2 = 0, belief_rad2 = 0;
  long n = 0;
  for (const Hop& hop : hops)
  {
    const Pose2D target = hopTargetPose(hop);
    for (int i = 0; i < rollouts; ++i)
    {
      RandomSource rng(1000003 * (hop.from + 1) + i);
      motion.startRollout(rng);
      const EkfRolloutResult r = ekf.fly(hopStartPose(hop), target, params.controller, params.dt_s,
                                         params.time_limit_factor * nominalTraverseTime(hop, params), motion, rng,
                                         [](double, const Pose2D&, const ControlOutput&) { return true; });
      const Pose2D& p = r.flight.final_pose;
      if (std::hypot(p.x - target.x, p.y - target.y) >= params.margin_m)
      {
        continue;
      }
      ++n;
      offset_m2 += std::pow(p.x - target.x, 2) + std::pow(p.y - target.y, 2);
      offset_rad2 += std::pow(wrapAngle(p.theta - target.theta), 2);
      belief_m2 += std::pow(r.final_belief_error.x, 2) + std::pow(r.final_belief_error.y, 2);
      belief_rad2 += std::pow(r.final_belief_error.theta, 2);
    }
  }
  HopStartMeasurement m;
  m.arrivals = n;
  m.offset_position_std_m = std::sqrt(offset_m2 / (2.0 * n));
  m.offset_heading_std_rad = std::sqrt(offset_rad2 / n);
  m.belief_position_std_m = std::sqrt(belief_m2 / (2.0 * n));
  m.belief_heading_std_rad = std::sqrt(belief_rad2 / n);
  return m;
}

void expectNear(const HopStartMeasurement& a, const HopStartMeasurement& b, double relative)
{
  EXPECT_NEAR(a.offset_position_std_m, b.offset_position_std_m, relative * b.offset_position_std_m);
  EXPECT_NEAR(a.offset_heading_std_rad, b.offset_heading_std_rad, relative * b.offset_heading_std_rad);
  EXPECT_NEAR(a.belief_position_std_m, b.belief_position_std_m, relative * b.belief_position_std_m);
  EXPECT_NEAR(a.belief_heading_std_rad, b.belief_heading_std_rad, relative * b.belief_heading_std_rad);
}
}  // namespace

TEST(HopStart, ModeNamesRoundTripAndTheDefaultIsTodaysStart)
{
  for (HopStartMode mode : {HopStartMode::Fixed, HopStartMode::Measured})
  {
    HopStartMode parsed = HopStartMode::Fixed;
    ASSERT_TRUE(parseHopStartMode(toString(mode), &parsed));
    EXPECT_EQ(parsed, mode);
  }
  HopStartMode untouched = HopStartMode::Measured;
  EXPECT_FALSE(parseHopStartMode("calibrated", &untouched));
  EXPECT_EQ(untouched, HopStartMode::Measured);
  const EkfRolloutParams defaults;
  EXPECT_EQ(defaults.hop_start, HopStartMode::Fixed);
  EXPECT_EQ(defaults.start_offset_position_std_m, 0.0);
  EXPECT_EQ(defaults.start_offset_heading_std_rad, 0.0);
}

// Zero offsets draw nothing: the rollouts are those of the estimator before the offsets existed (checked when they
// came: paper_room's belief-aware estimate, 84 hops x 5000 rollouts, was the cached one of the estimator before,
// entry for entry). The counts here are pinned so that any change to the draws, the filter or the observation
// noise shows (and is re-pinned on purpose).
TEST(HopStart, ZeroOffsetsAreTodaysRolloutsBitForBit)
{
  TransitionEstimatorParams params = ekfParams();
  const Hop h{0, 1, 0, 0, 3, 0};
  const HopEstimate today = estimateHop(Corridor{0.01}, h, params);
  EXPECT_EQ(today.samples, 200);
  EXPECT_EQ(today.successes, 174);
  EXPECT_EQ(today.collisions, 26);
  params.ekf_rollout.start_offset_position_std_m = 0.0;
  params.ekf_rollout.start_offset_heading_std_rad = -0.0;
  const HopEstimate zero = estimateHop(Corridor{0.01}, h, params);
  EXPECT_EQ(zero.successes, today.successes);
  EXPECT_EQ(zero.collisions, today.collisions);
  EXPECT_EQ(zero.mean_time_s, today.mean_time_s);  // bit for bit
}

// The truth starts off s: a narrow corridor gets riskier, and the start is spread as asked (seen at the first step,
// 0.05 s in: the lateral position hardly moves in that time; the heading does, the controller turning at once).
TEST(HopStart, AStartOffsetLowersSuccessInANarrowCorridorAndSpreadsTheStart)
{
  TransitionEstimatorParams params = ekfParams();
  params.samples = 300;
  const Hop h{0, 1, 0, 0, 3, 0};
  const HopEstimate at_s = estimateHop(Corridor{0.04}, h, params);
  TransitionEstimatorParams offset = params;
  offset.ekf_rollout.start_offset_position_std_m = 0.03;
  offset.ekf_rollout.start_offset_heading_std_rad = 0.03;
  const HopEstimate off_s = estimateHop(Corridor{0.04}, h, offset);
  EXPECT_LT(off_s.ci95_high, at_s.ci95_low) << "at s " << at_s.probability << ", offset " << off_s.probability;
  EXPECT_GT(off_s.collisions, at_s.collisions);

  auto firstStepSpread = [&h](const TransitionEstimatorParams& p, double* y_std)
  {
    EkfRollout ekf(p.ekf_rollout);
    NoisyUnicycle motion(p.noise);
    double y2 = 0;
    const int n = 400;
    for (int i = 0; i < n; ++i)
    {
      RandomSource rng(i);
      motion.startRollout(rng);
      Pose2D first{0, 0, 0};
      bool seen = false;
      ekf.fly(hopStartPose(h), hopTargetPose(h), p.controller, p.dt_s, 1.0, motion, rng,
              [&](double, const Pose2D& pose, const ControlOutput&)
              {
                first = seen ? first : pose;
                seen = true;
                return false;  // one step is enough
              });
      y2 += first.y * first.y;
    }
    *y_std = std::sqrt(y2 / n);
  };
  double y0, y1;
  firstStepSpread(params, &y0);
  firstStepSpread(offset, &y1);
  EXPECT_LT(y0, 0.003);
  EXPECT_NEAR(y1, 0.03, 0.005);
}

TEST(HopStart, PilotHopsAreAnEvenlySpacedSubsetWhateverTheOrder)
{
  std::vector<Hop> hops;
  for (int i = 0; i < 10; ++i)
  {
    hops.push_back({9 - i, 10 - i, 0, 0, 1, 0});
  }
  const std::vector<Hop> all = hopStartPilotHops(hops, 100);
  ASSERT_EQ(all.size(), 10u);
  EXPECT_EQ(all.front().from, 0);
  const std::vector<Hop> some = hopStartPilotHops(hops, 4);
  ASSERT_EQ(some.size(), 4u);
  EXPECT_EQ(some[0].from, 0);
  EXPECT_EQ(some[1].from, 3);
  EXPECT_EQ(some[2].from, 6);
  EXPECT_EQ(some[3].from, 9);
  const std::vector<Hop> reversed(hops.rbegin(), hops.rend());
  EXPECT_EQ(hopStartPilotHops(reversed, 4)[1].from, 3);
}

// The pilot of a simple map (a corridor in view of markers): the same numbers for 1 and 2 threads, and what rollouts
// flown by hand from other seeds measure at their arrivals: one round started from the fixed start, and the fixed
// point (flown from what it measured, the rollouts arrive with what it measured).
TEST(HopStart, MeasuredHopStartIsDeterministicAndMatchesTheRolloutsArrivals)
{
  TransitionEstimatorParams params = ekfParams();
  params.ekf_rollout.hop_start = HopStartMode::Measured;
  params.ekf_rollout.hop_start_pilot.rollouts_per_hop = 60;
  const std::vector<Hop> hops = corridorHops();
  params.threads = 1;
  const HopStartMeasurement one = measureHopStart(FreeSpace{}, hops, params);
  params.threads = 2;
  const HopStartMeasurement two = measureHopStart(FreeSpace{}, std::vector<Hop>(hops.rbegin(), hops.rend()), params);
  EXPECT_EQ(one.offset_position_std_m, two.offset_position_std_m);
  EXPECT_EQ(one.offset_heading_std_rad, two.offset_heading_std_rad);
  EXPECT_EQ(one.belief_position_std_m, two.belief_position_std_m);
  EXPECT_EQ(one.belief_heading_std_rad, two.belief_heading_std_rad);
  EXPECT_EQ(one.rounds, two.rounds);
  EXPECT_GE(one.rounds, 2);  // the first round starts from zero offsets: it cannot be a fixed point
  EXPECT_EQ(one.hops, 6);
  EXPECT_EQ(one.rollouts, 6L * 60 * one.rounds);
  EXPECT_GT(one.arrivals, 6 * 60 * 9 / 10);
  EXPECT_GT(one.offset_position_std_m, 0.005);
  EXPECT_GT(one.belief_position_std_m, 0.002);

  TransitionEstimatorParams first_round = params;
  first_round.ekf_rollout.hop_start_pilot.max_rounds = 1;
  const HopStartMeasurement from_fixed = measureHopStart(FreeSpace{}, hops, first_round);
  EXPECT_EQ(from_fixed.rounds, 1);
  EXPECT_FALSE(from_fixed.converged);
  expectNear(from_fixed, arrivalsByHand(hops, params, 200), 0.2);

  TransitionEstimatorParams fixed_point = params;
  fixed_point.ekf_rollout = withHopStart(params.ekf_rollout, one);
  fixed_point.ekf_rollout.hop_start = HopStartMode::Fixed;
  expectNear(one, arrivalsByHand(hops, fixed_point, 200), 0.2);
}

// Aimed by the belief (the turn in place ends when the belief faces s'): the first step's true heading is off the
// hop's by about the belief's heading error, whatever start_offset_heading_std_rad says; not aimed, by that offset.
TEST(HopStart, AimedByTheBeliefTheTruthIsOffByMinusTheBeliefError)
{
  TransitionEstimatorParams params = ekfParams();
  params.noise.eta_v = params.noise.eta_w = params.noise.sigma_v = params.noise.sigma_w = 0.0;
  params.ekf_rollout.start_offset_heading_std_rad = 0.3;
  params.ekf_rollout.initial_heading_std_rad = 0.02;
  const Hop hop{0, 1, 0.0, 0.0, 2.0, 0.0};
  const auto first_step_heading_rms = [&](bool aimed)
  {
    TransitionEstimatorParams p = params;
    p.ekf_rollout.heading_aimed_by_belief = aimed;
    EkfRollout ekf(p.ekf_rollout);
    NoisyUnicycle motion(p.noise);
    double sum_sq = 0.0;
    for (int i = 0; i < 200; ++i)
    {
      RandomSource rng(77 + i);
      motion.startRollout(rng);
      double first = 0.0;
      ekf.fly(hopStartPose(hop), hopTargetPose(hop), p.controller, p.dt_s, 0.05, motion, rng,
              [&first](double, const Pose2D& pose, const ControlOutput&)
              {
                first = pose.theta;
                return false;
              });
      sum_sq += first * first;
    }
    return std::sqrt(sum_sq / 200);
  };
  EXPECT_LT(first_step_heading_rms(true), 0.03);   // ~0.02 plus one step's turn
  EXPECT_GT(first_step_heading_rms(false), 0.25);  // the 0.3 rad offset
}

// Anchored on the belief (a phase ends at the controller's ARRIVED, judged on the belief): the belief starts s_o
// from s and the truth the filter's error from the belief; anchored on the truth, the belief is off s by both.
TEST(HopStart, AnchoredOnTheBeliefTheBeliefStartsWithinTheOffset)
{
  TransitionEstimatorParams params = ekfParams();
  params.noise.eta_v = params.noise.eta_w = params.noise.sigma_v = params.noise.sigma_w = 0.0;
  params.ekf_rollout.start_offset_position_std_m = 0.03;
  params.ekf_rollout.initial_position_std_m = 0.06;
  const Pose2D s{1.0, 1.0, 0.0};
  struct Rms
  {
    double belief_offset_m, truth_from_belief_m;
  };
  const auto first_step = [&](bool anchored)
  {
    TransitionEstimatorParams p = params;
    p.ekf_rollout.belief_anchored_start = anchored;
    EkfRollout ekf(p.ekf_rollout);
    NoisyUnicycle motion(p.noise);
    double offset_sq = 0.0, error_sq = 0.0;
    const int n = 400;
    for (int i = 0; i < n; ++i)
    {
      RandomSource rng(91 + i);
      motion.startRollout(rng);
      // No step flown: the start itself.
      const EkfRolloutResult start = ekf.fly(s, s, p.controller, p.dt_s, 0.0, motion, rng,
                                             [](double, const Pose2D&, const ControlOutput&) { return true; });
      const Pose2D& truth = start.flight.final_pose;
      const Pose2D belief = ekf.belief();
      offset_sq += std::pow(belief.x - s.x, 2) + std::pow(belief.y - s.y, 2);
      error_sq += std::pow(truth.x - belief.x, 2) + std::pow(truth.y - belief.y, 2);
    }
    return Rms{std::sqrt(offset_sq / (2.0 * n)), std::sqrt(error_sq / (2.0 * n))};
  };
  const Rms anchored = first_step(true);
  EXPECT_NEAR(anchored.belief_offset_m, 0.03, 0.006);
  EXPECT_NEAR(anchored.truth_from_belief_m, 0.06, 0.01);
  const Rms on_truth = first_step(false);
  EXPECT_NEAR(on_truth.belief_offset_m, std::hypot(0.03, 0.06), 0.01);
}

// A start drawn where the true footprint is not free is drawn again (the previous phase ended in free space): a
// state 0.01 m from its wall starts half its rollouts in the wall without the check, none with it.
TEST(HopStart, AStartInCollisionIsDrawnAgain)
{
  TransitionEstimatorParams params = ekfParams();
  params.ekf_rollout.start_offset_position_std_m = 0.03;
  const Pose2D s{1.0, 1.0, 0.0};
  const auto starts_in_wall = [&](bool checked)
  {
    EkfRolloutParams p = params.ekf_rollout;
    const auto free = [](double x, double) { return x < 1.01; };  // the wall's footprint boundary
    if (checked)
    {
      p.start_free = free;
    }
    EkfRollout ekf(p);
    NoisyUnicycle motion(params.noise);
    int in_wall = 0;
    for (int i = 0; i < 400; ++i)
    {
      RandomSource rng(501 + i);
      motion.startRollout(rng);
      const EkfRolloutResult start = ekf.fly(s, s, params.controller, params.dt_s, 0.0, motion, rng,
                                             [](double, const Pose2D&, const ControlOutput&) { return true; });
      in_wall += free(start.flight.final_pose.x, start.flight.final_pose.y) ? 0 : 1;
    }
    return in_wall;
  };
  EXPECT_GT(starts_in_wall(false), 100);  // ~37 %: P(N(0, 0.03) > 0.01)
  EXPECT_EQ(starts_in_wall(true), 0);
}

TEST(HopStart, WithHopStartFloorsTheBeliefStds)
{
  EkfRolloutParams ekf;
  HopStartMeasurement m;
  m.offset_position_std_m = 0.03;
  m.belief_offset_position_std_m = 0.025;
  m.offset_heading_std_rad = 0.02;
  m.belief_position_std_m = 0.0;
  m.belief_heading_std_rad = 0.01;
  const EkfRolloutParams used = withHopStart(ekf, m);
  // Anchored on the belief: the offset flown is the belief's.
  EXPECT_TRUE(used.belief_anchored_start);
  EXPECT_EQ(used.start_offset_position_std_m, 0.025);
  // The turn in place re-aims on the belief: the arrival's heading offset is not flown.
  EXPECT_EQ(used.start_offset_heading_std_rad, 0.0);
  EXPECT_TRUE(used.heading_aimed_by_belief);
  EXPECT_EQ(used.initial_position_std_m, ekf.hop_start_pilot.min_position_std_m);
  EXPECT_EQ(used.initial_heading_std_rad, 0.01);
  const HopStartMeasurement back = hopStartFromJson(hopStartToJson(m));
  EXPECT_EQ(back.offset_heading_std_rad, 0.02);
  EXPECT_EQ(back.belief_offset_position_std_m, 0.025);
  EXPECT_THROW(hopStartFromJson(nlohmann::json::object()), std::runtime_error);
}

// estimateRoadmap measures the hop start first, flies the estimate from it and stores it with the cache entry: a
// second call reads both back. The measured start changes the estimate.
TEST(HopStart, EstimateRoadmapMeasuresTheStartAndCachesIt)
{
  const uav_mdp_nav::test::PaperRoom& room = uav_mdp_nav::test::paperRoom();
  const OccupancyMap& map = room.map;
  const std::string& yaml = room.yaml;
  const Roadmap& roadmap = room.roadmap;
  const DistanceFieldChecker& checker = room.field;
  TransitionEstimatorParams params;
  params.samples = 30;
  params.belief_model = BeliefModel::Ekf;
  params.ekf_rollout.markers = room.markers;
  params.ekf_rollout.hop_start_pilot.max_hops = 20;
  params.ekf_rollout.hop_start_pilot.rollouts_per_hop = 20;
  const RoadmapEstimate fixed = estimateRoadmap(checker, yaml, map, roadmap, params, nullptr);
  EXPECT_FALSE(fixed.hop_start.has_value());

  params.ekf_rollout.hop_start = HopStartMode::Measured;
  const std::string dir = uav_mdp_nav::test::freshTestDirectory("hop_start_cache");
  const TransitionCache cache(dir);
  const RoadmapEstimate measured = estimateRoadmap(checker, yaml, map, roadmap, params, &cache);
  ASSERT_TRUE(measured.hop_start.has_value());
  EXPECT_FALSE(measured.from_cache);
  EXPECT_EQ(measured.hop_start->hops, 20);
  EXPECT_GT(measured.hop_start->offset_position_std_m, 0.01);
  EXPECT_NE(measured.cache_key, fixed.cache_key);
  int differences = 0;
  for (std::size_t i = 0; i < fixed.estimates.size(); ++i)
  {
    differences += measured.estimates[i].successes != fixed.estimates[i].successes ? 1 : 0;
  }
  EXPECT_GT(differences, 0);

  const RoadmapEstimate again = estimateRoadmap(checker, yaml, map, roadmap, params, &cache);
  EXPECT_TRUE(again.from_cache);
  ASSERT_TRUE(again.hop_start.has_value());
  EXPECT_EQ(again.hop_start->offset_position_std_m, measured.hop_start->offset_position_std_m);
  EXPECT_EQ(again.hop_start->belief_heading_std_rad, measured.hop_start->belief_heading_std_rad);
  std::filesystem::remove_all(dir);
}

TEST(HopStart, ValidationNamesTheField)
{
  TransitionEstimatorParams params = ekfParams();
  ASSERT_TRUE(params.validate().empty()) << params.validate();
  auto expectNamed = [&params](const std::string& field, const std::function<void(EkfRolloutParams&)>& change)
  {
    TransitionEstimatorParams bad = params;
    change(bad.ekf_rollout);
    const std::string error = bad.validate();
    EXPECT_NE(error.find(field), std::string::npos) << field << ": " << error;
    EXPECT_THROW(EkfRollout{bad.ekf_rollout}, std::invalid_argument) << field;
  };
  expectNamed("start_offset_position_std_m", [](auto& p) { p.start_offset_position_std_m = -0.01; });
  expectNamed("start_offset_position_std_m", [](auto& p) { p.start_offset_position_std_m = std::nan(""); });
  expectNamed("start_offset_heading_std_rad", [](auto& p) { p.start_offset_heading_std_rad = -0.01; });
  expectNamed("start_offset_heading_std_rad",
              [](auto& p) { p.start_offset_heading_std_rad = std::numeric_limits<double>::infinity(); });
  auto measured = [](auto& p) { p.hop_start = HopStartMode::Measured; };
  expectNamed("ekf_hop_start_pilot_hops",  // the key the planner reads
              [&](auto& p)
              {
                measured(p);
                p.hop_start_pilot.max_hops = 0;
              });
  expectNamed("ekf_hop_start_pilot_rollouts",
              [&](auto& p)
              {
                measured(p);
                p.hop_start_pilot.rollouts_per_hop = -1;
              });
  expectNamed("ekf_hop_start_pilot_relative_tolerance",
              [&](auto& p)
              {
                measured(p);
                p.hop_start_pilot.relative_tolerance = std::nan("");
              });
  expectNamed("ekf_hop_start_pilot_min_position_std_m",
              [&](auto& p)
              {
                measured(p);
                p.hop_start_pilot.min_position_std_m = 0.0;
              });
  // The pilot's settings are not checked in mode fixed.
  TransitionEstimatorParams fixed = params;
  fixed.ekf_rollout.hop_start_pilot.max_hops = 0;
  EXPECT_TRUE(fixed.validate().empty());
  // measureHopStart needs the EKF model.
  TransitionEstimatorParams gauss_markov;
  EXPECT_THROW(measureHopStart(FreeSpace{}, corridorHops(), gauss_markov), std::invalid_argument);
}
