// The belief-error model of the rollouts (estimation_error.h): stationary std, exponential correlation, seeded
// determinism, the controller acting on the belief, and p falling as the error grows.
#include <cmath>
#include <iostream>
#include <vector>

#include <gtest/gtest.h>

#include "uav_mdp_nav/core/motion/closed_loop.h"
#include "uav_mdp_nav/core/motion/estimation_error.h"
#include "uav_mdp_nav/core/estimation/transition_estimator.h"

namespace
{
using namespace uav_mdp_nav::core;

EstimationErrorParams errorParams(double position_std_m, double heading_std_rad, double tau_s)
{
  EstimationErrorParams params;
  params.position_std_m = position_std_m;
  params.heading_std_rad = heading_std_rad;
  params.correlation_time_s = tau_s;
  return params;
}

/// A corridor |y| < half_width along x.
struct Corridor
{
  double half_width;
  bool isFree(double, double y) const { return std::abs(y) < half_width; }
};
}  // namespace

TEST(EstimationError, StationaryStdAtEveryStepAndExponentialCorrelation)
{
  const double dt = 0.05, tau = 1.0, sigma = 0.05, sigma_heading = 0.02;
  const int processes = 20000, lag = 20;  // lag 1 s: correlation exp(-1)
  double sum_x0 = 0, sum_x0_sq = 0, sum_end_sq = 0, sum_heading_sq = 0, sum_product = 0;
  RandomSource rng(7);
  for (int i = 0; i < processes; ++i)
  {
    GaussMarkovPoseError error(errorParams(sigma, sigma_heading, tau), dt);
    error.start(rng);
    const double x0 = error.error().x;
    for (int k = 0; k < lag; ++k)
    {
      error.advance(rng);
    }
    sum_x0 += x0;
    sum_x0_sq += x0 * x0;
    sum_end_sq += error.error().y * error.error().y;
    sum_heading_sq += error.error().theta * error.error().theta;
    sum_product += x0 * error.error().x;
  }
  // Var of a sample variance of n normals is 2 sigma^4 / n: 1 % relative std of the std here; 5 % is > 4 sigma.
  EXPECT_NEAR(std::sqrt(sum_x0_sq / processes), sigma, 0.05 * sigma);
  EXPECT_NEAR(std::sqrt(sum_end_sq / processes), sigma, 0.05 * sigma);
  EXPECT_NEAR(std::sqrt(sum_heading_sq / processes), sigma_heading, 0.05 * sigma_heading);
  EXPECT_NEAR(sum_x0 / processes, 0.0, 5.0 * sigma / std::sqrt(processes));
  const double correlation = sum_product / sum_x0_sq;
  EXPECT_NEAR(correlation, std::exp(-lag * dt / tau), 0.03);  // std of the estimate ~0.006
}

TEST(EstimationError, CorrelationTimeSetsHowFastTheErrorForgets)
{
  const double dt = 0.05;
  auto lagOneCorrelation = [dt](double tau)
  {
    RandomSource rng(3);
    GaussMarkovPoseError error(errorParams(0.05, 0.0, tau), dt);
    error.start(rng);
    double sum_product = 0, sum_sq = 0;
    for (int k = 0; k < 200000; ++k)
    {
      const double before = error.error().x;
      error.advance(rng);
      sum_product += before * error.error().x;
      sum_sq += before * before;
    }
    return sum_product / sum_sq;
  };
  EXPECT_NEAR(lagOneCorrelation(1.0), std::exp(-dt / 1.0), 0.01);
  EXPECT_NEAR(lagOneCorrelation(0.1), std::exp(-dt / 0.1), 0.01);
}

TEST(EstimationError, TheControllerActsOnTheBeliefAndCollisionsOnTheTruth)
{
  ClosedLoopConfig config;
  config.max_time_s = 30.0;
  const Pose2D start{0, 0, 0}, target{2, 0, 0};
  NoisyUnicycle motion(MotionNoiseParams{});
  auto maxGapBetweenSeenAndTrue = [&](const EstimationErrorParams& error_params)
  {
    config.estimation_error = error_params;
    RandomSource rng(11);
    motion.startRollout(rng);
    Pose2D previous = start;
    double max_gap = 0.0;
    flyClosedLoop(start, target, ControllerParams{}, config, &motion, &rng,
                  [&](double, const Pose2D& pose, const ControlOutput& out)
                  {
                    // out was computed from the pose before this step: compare with what the controller saw.
                    const double true_distance = std::hypot(previous.x - target.x, previous.y - target.y);
                    max_gap = std::max(max_gap, std::abs(out.error.position - true_distance));
                    previous = pose;
                    return true;
                  });
    return max_gap;
  };
  EXPECT_LT(maxGapBetweenSeenAndTrue(EstimationErrorParams{}), 1e-12);  // off: the true pose, as before
  EXPECT_GT(maxGapBetweenSeenAndTrue(errorParams(0.05, 0.02, 1.0)), 0.02);

  // The result reports the truth: the final error is that of the true pose, even though the controller stopped
  // on its belief.
  config.estimation_error = errorParams(0.05, 0.02, 1.0);
  RandomSource rng(5);
  motion.startRollout(rng);
  const ClosedLoopResult flight = flyClosedLoop(start, target, ControllerParams{}, config, &motion, &rng);
  ASSERT_TRUE(flight.arrived);
  EXPECT_NEAR(flight.final_error.position, std::hypot(flight.final_pose.x - target.x, flight.final_pose.y - target.y),
              1e-12);
}

TEST(EstimationError, SameSeedSameRolloutsAndZeroStdIsTheOldModel)
{
  TransitionEstimatorParams params;
  params.samples = 100;
  const Hop hop{0, 1, 0.0, 0.0, 3.0, 0.0};
  const Corridor corridor{0.08};
  const HopEstimate a = estimateHop(corridor, hop, params);
  const HopEstimate b = estimateHop(corridor, hop, params);
  EXPECT_EQ(a.successes, b.successes);
  EXPECT_EQ(a.mean_time_s, b.mean_time_s);
  EXPECT_GT(a.probability, 0.0);
  EXPECT_LT(a.probability, 1.0);

  // Off, the correlation time is irrelevant (no draws are made), and the loop tracks the line to millimetres:
  // that is why the error model is needed at all.
  params.estimation_error = errorParams(0.0, 0.0, 0.3);
  const HopEstimate off = estimateHop(corridor, hop, params);
  params.estimation_error = errorParams(0.0, 0.0, 5.0);
  EXPECT_EQ(estimateHop(corridor, hop, params).mean_time_s, off.mean_time_s);
  EXPECT_EQ(off.probability, 1.0);
  EXPECT_EQ(estimateHop(Corridor{0.01}, hop, params).probability, 1.0);  // a 1 cm corridor: still never touched
}

TEST(EstimationError, SuccessProbabilityFallsAsTheBeliefErrorGrows)
{
  TransitionEstimatorParams params;
  params.samples = 300;
  const Hop hop{0, 1, 0.0, 0.0, 3.0, 0.0};
  const Corridor corridor{0.06};
  double previous = 2.0;
  for (double sigma : {0.0, 0.03, 0.06, 0.12})
  {
    params.estimation_error = errorParams(sigma, 0.4 * sigma, 1.0);
    const HopEstimate e = estimateHop(corridor, hop, params);
    std::cout << "position std " << sigma << " m: p = " << e.probability << " [" << e.ci95_low << ", " << e.ci95_high
              << "]\n";
    EXPECT_LT(e.probability, previous) << "position std " << sigma;
    if (sigma > 0.0)  // strictly: the intervals of neighbours do not overlap
    {
      EXPECT_LT(e.ci95_high, previous) << "position std " << sigma;
    }
    previous = e.probability;
  }
  EXPECT_LT(previous, 0.5);
}

TEST(EstimationError, ValidationNamesTheField)
{
  EXPECT_NE(errorParams(-0.1, 0, 1).validate().find("position_std_m"), std::string::npos);
  EXPECT_NE(errorParams(0.1, std::nan(""), 1).validate().find("heading_std_rad"), std::string::npos);
  EXPECT_NE(errorParams(0.1, 0, 0).validate().find("correlation_time_s"), std::string::npos);
  EXPECT_TRUE(errorParams(0.1, 0.01, 1).validate().empty());
  TransitionEstimatorParams params;
  params.estimation_error.correlation_time_s = -1;
  EXPECT_NE(params.validate().find("correlation_time_s"), std::string::npos);
}
