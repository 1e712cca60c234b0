#include <cmath>

#include <gtest/gtest.h>

#include "uav_mdp_nav/core/estimation/transition_estimator.h"

#include "estimator_test_support.h"

namespace
{
using namespace uav_mdp_nav::core;

/// A wall x in [1.0, 1.1] across everything.
struct Wall
{
  bool isFree(double x, double) const { return x < 1.0 || x > 1.1; }
};

Hop hop(int from, int to, double x0, double y0, double x1, double y1)
{
  return {from, to, x0, y0, x1, y1};
}

TransitionEstimatorParams testParams()
{
  TransitionEstimatorParams params;
  params.samples = 200;
  params.noise.eta_v = 0.2;  // noisy enough that a tight corridor matters
  params.noise.eta_w = 0.2;
  params.noise.sigma_v = 0.05;
  params.noise.sigma_w = 0.05;
  // These tests isolate eq. 3-4's motion noise; the belief error the planner adds is tested in
  // test_estimation_error.
  params.estimation_error = EstimationErrorParams{};
  return params;
}
}  // namespace

TEST(TransitionEstimator, WilsonIntervalKnownValues)
{
  double low, high;
  wilsonInterval(8, 10, 1.96, &low, &high);
  EXPECT_NEAR(low, 0.4902, 1e-3);
  EXPECT_NEAR(high, 0.9433, 1e-3);
  wilsonInterval(0, 50, 1.96, &low, &high);
  EXPECT_EQ(low, 0.0);
  EXPECT_NEAR(high, 0.0714, 1e-3);
  wilsonInterval(0, 0, 1.96, &low, &high);
  EXPECT_EQ(low, 0.0);
  EXPECT_EQ(high, 1.0);
}

TEST(TransitionEstimator, ManoeuvreStartsFacingTheNextState)
{
  const Hop h = hop(0, 1, 1.0, 1.0, 1.0, 3.0);
  EXPECT_NEAR(hopStartPose(h).theta, M_PI / 2, 1e-12);
  EXPECT_NEAR(hopTargetPose(h).theta, M_PI / 2, 1e-12);
  EXPECT_EQ(hopTargetPose(h).y, 3.0);
  const double nominal = nominalTraverseTime(h, TransitionEstimatorParams{});
  EXPECT_GT(nominal, 2.0 / 0.4);  // cannot beat full speed
  EXPECT_LT(nominal, 30.0);
}

TEST(TransitionEstimator, AHopShorterThanTheApproachRadiusStillTakesAStep)
{
  // Two PRM states 2 cm apart: the closed loop has arrived before its first step.
  TransitionEstimatorParams params = testParams();
  const double nominal = nominalTraverseTime(hop(0, 1, 0, 0, 0.02, 0), params);
  EXPECT_EQ(nominal, params.dt_s);
  const HopEstimate e = estimateHop(FreeSpace{}, hop(0, 1, 0, 0, 0.02, 0), params);
  EXPECT_GT(e.nominal_time_s, 0.0);
  EXPECT_EQ(e.probability, 1.0);
}

TEST(TransitionEstimator, FreeSpaceHopsSucceedAndWallsBlock)
{
  const TransitionEstimatorParams params = testParams();
  const HopEstimate free_hop = estimateHop(FreeSpace{}, hop(0, 1, 0, 0, 2, 0), params);
  EXPECT_EQ(free_hop.successes, params.samples);
  EXPECT_EQ(free_hop.probability, 1.0);
  EXPECT_GT(free_hop.mean_time_s, free_hop.nominal_time_s * 0.5);
  EXPECT_LT(free_hop.ci95_low, 1.0);

  const HopEstimate blocked = estimateHop(Wall{}, hop(0, 1, 0, 0, 2, 0), params);
  EXPECT_EQ(blocked.successes, 0);
  EXPECT_EQ(blocked.collisions, params.samples);
  EXPECT_EQ(blocked.probability, 0.0);
  EXPECT_TRUE(std::isnan(blocked.mean_time_s));
}

TEST(TransitionEstimator, ProbabilityFallsAsTheCorridorNarrows)
{
  const TransitionEstimatorParams params = testParams();
  double previous = -1.0;
  for (double half_width : {0.01, 0.03, 0.06, 0.5})
  {
    const HopEstimate e = estimateHop(Corridor{half_width}, hop(0, 1, 0, 0, 3, 0), params);
    EXPECT_EQ(e.successes + e.collisions + e.misses, e.samples);
    EXPECT_GT(e.probability, previous) << "half width " << half_width;
    previous = e.probability;
  }
  EXPECT_EQ(previous, 1.0);
}

TEST(TransitionEstimator, MissesCountWhenTheFlightEndsBeyondTheMargin)
{
  TransitionEstimatorParams params = testParams();
  params.margin_m = 1e-4;  // nobody stops within 0.1 mm: every rollout is a miss, none a collision
  const HopEstimate e = estimateHop(FreeSpace{}, hop(0, 1, 0, 0, 2, 0), params);
  EXPECT_EQ(e.misses, params.samples);
  EXPECT_EQ(e.collisions, 0);
}

TEST(TransitionEstimator, SameSeedSameResultForAnyThreadCountAndOrder)
{
  TransitionEstimatorParams params = testParams();
  params.samples = 100;
  std::vector<Hop> hops;
  for (int i = 0; i < 8; ++i)
  {
    hops.push_back(hop(i, i + 1, 0, 0, 1.0 + 0.3 * i, 0.0));
  }
  expectReproducible(Corridor{0.04}, hops, params);
}

TEST(TransitionEstimator, AdaptiveModeStopsEarlyOnClearHopsAndAgreesOnUncertainOnes)
{
  TransitionEstimatorParams params = testParams();
  params.samples = 400;
  params.adaptive = true;
  params.adaptive_ci_width = 0.1;
  const HopEstimate safe = estimateHop(FreeSpace{}, hop(0, 1, 0, 0, 2, 0), params);
  const HopEstimate blocked = estimateHop(Wall{}, hop(0, 1, 0, 0, 2, 0), params);
  EXPECT_LT(safe.samples, 100);
  EXPECT_LT(safe.ci95_high - safe.ci95_low, 0.1);
  EXPECT_EQ(blocked.probability, 0.0);
  EXPECT_LT(blocked.samples, 100);

  const HopEstimate uncertain = estimateHop(Corridor{0.03}, hop(0, 1, 0, 0, 3, 0), params);
  params.adaptive = false;
  const HopEstimate full = estimateHop(Corridor{0.03}, hop(0, 1, 0, 0, 3, 0), params);
  EXPECT_GT(uncertain.samples, 100);  // an uncertain hop needs many samples for a 0.1-wide interval
  EXPECT_GE(full.probability, uncertain.ci95_low - 0.05);
  EXPECT_LE(full.probability, uncertain.ci95_high + 0.05);
}

TEST(TransitionEstimator, ProgressIsReportedForEveryHop)
{
  TransitionEstimatorParams params = testParams();
  params.samples = 10;
  std::vector<Hop> hops(5, hop(0, 1, 0, 0, 1, 0));
  std::atomic<std::size_t> calls{0}, last_total{0};
  estimateTransitions(FreeSpace{}, hops, params,
                      [&](std::size_t, std::size_t total)
                      {
                        ++calls;
                        last_total = total;
                      });
  EXPECT_EQ(calls.load(), 5u);
  EXPECT_EQ(last_total.load(), 5u);
}

TEST(TransitionEstimator, ValidationNamesTheField)
{
  TransitionEstimatorParams params;
  params.samples = 0;
  EXPECT_NE(params.validate().find("samples"), std::string::npos);
  params.samples = 10;
  params.margin_m = -1;
  EXPECT_NE(params.validate().find("margin_m"), std::string::npos);
  params.margin_m = 0.2;
  params.controller.kp1 = -1;
  EXPECT_NE(params.validate().find("kp1"), std::string::npos);
  params.controller.kp1 = 0.5;
  EXPECT_TRUE(params.validate().empty());
}
