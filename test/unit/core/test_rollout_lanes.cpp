// The rollouts in SIMD lanes (estimation/rollout_lanes.h) against the scalar closed loop: one aggregate test of the
// outcome distributions over a sample of hops of every shipped map, and the lanes' determinism.
#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "uav_mdp_nav/core/estimation/rollout_lanes.h"
#include "uav_mdp_nav/core/estimation/transition_estimator.h"
#include "uav_mdp_nav/core/map/footprint_collision.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"
#include "uav_mdp_nav/core/roadmap/roadmap.h"

#include "paper_room.h"

namespace
{
using namespace uav_mdp_nav::core;
using uav_mdp_nav::test::shippedMap;

struct ShippedMap
{
  explicit ShippedMap(const std::string& name)
    : map(OccupancyMap::loadFromYaml(shippedMap(name + ".yaml"))),
      field(map),
      hops(directedHops(Roadmap::load(shippedMap(name + "_roadmap.yaml"))))
  {
  }
  OccupancyMap map;
  DistanceFieldChecker field;
  std::vector<Hop> hops;
};

/// The outcome counts of an estimate: success, collision, miss, timeout (a lane rollout cannot lose localization).
std::array<int, 4> outcomes(const HopEstimate& estimate)
{
  EXPECT_EQ(estimate.lost_localization, 0);
  return {estimate.successes, estimate.collisions, estimate.misses, estimate.timeouts};
}

/// Pearson's chi-square of homogeneity of the 2 x 4 table (scalar, lanes) x outcome; `dof` gains the table's degrees
/// of freedom (outcomes seen in either, minus one).
double homogeneityChiSquare(const std::array<int, 4>& a, const std::array<int, 4>& b, int* dof)
{
  const double n_a = a[0] + a[1] + a[2] + a[3];
  const double n_b = b[0] + b[1] + b[2] + b[3];
  double chi_square = 0.0;
  int seen = 0;
  for (std::size_t k = 0; k < a.size(); ++k)
  {
    const double column = a[k] + b[k];
    if (column == 0.0)
    {
      continue;
    }
    ++seen;
    const double expected_a = column * n_a / (n_a + n_b);
    const double expected_b = column * n_b / (n_a + n_b);
    chi_square += (a[k] - expected_a) * (a[k] - expected_a) / expected_a;
    chi_square += (b[k] - expected_b) * (b[k] - expected_b) / expected_b;
  }
  *dof += std::max(seen - 1, 0);
  return chi_square;
}

/// Upper quantile of chi-square with `dof` degrees of freedom at the standard normal quantile z (Wilson-Hilferty).
double chiSquareQuantile(int dof, double z)
{
  const double k = dof;
  const double cube = 1.0 - 2.0 / (9.0 * k) + z * std::sqrt(2.0 / (9.0 * k));
  return k * cube * cube * cube;
}

struct Agreement
{
  double chi_square = 0.0;
  int dof = 0;
  int hops = 0;
  double critical = 0.0;  ///< the 0.1 % upper quantile
};

/// Every `stride`-th hop of every shipped map flown by the scalar path with `scalar` and by the lanes with `lanes`:
/// the summed chi-square of homogeneity of the outcome tables, against its 0.1 % quantile.
Agreement agreement(const TransitionEstimatorParams& scalar, const TransitionEstimatorParams& lanes)
{
  Agreement result;
  for (const char* name : {"paper_room", "office", "corridor", "warehouse"})
  {
    const ShippedMap shipped(name);
    const std::size_t stride = std::max<std::size_t>(1, shipped.hops.size() / 60);
    std::vector<Hop> sample;
    for (std::size_t i = 0; i < shipped.hops.size(); i += stride)
    {
      sample.push_back(shipped.hops[i]);
    }
    TransitionEstimatorParams scalar_params = scalar;
    scalar_params.simd_lanes = false;
    TransitionEstimatorParams lane_params = lanes;
    lane_params.simd_lanes = true;
    const std::vector<HopEstimate> by_scalar = estimateTransitions(shipped.field, sample, scalar_params);
    const std::vector<HopEstimate> by_lanes = estimateTransitions(shipped.field, sample, lane_params);
    for (std::size_t i = 0; i < sample.size(); ++i)
    {
      result.chi_square += homogeneityChiSquare(outcomes(by_scalar[i]), outcomes(by_lanes[i]), &result.dof);
    }
    result.hops += static_cast<int>(sample.size());
  }
  result.critical = chiSquareQuantile(std::max(result.dof, 1), 3.090);  // z of the 0.1 % upper tail
  return result;
}

TransitionEstimatorParams planningParams()
{
  TransitionEstimatorParams params;
  params.samples = 300;
  params.threads = 2;
  return params;
}
}  // namespace

TEST(RolloutLanes, NamesItsTarget)
{
  EXPECT_FALSE(std::string(laneSimdTarget()).empty());
  EXPECT_GE(laneCount(), 1);
}

// One aggregate test, not a 95 % check per hop: the hops' chi-squares of homogeneity summed (independent tables)
// are chi-square with the summed degrees of freedom when the lanes fly the scalar path's distribution. It can fail:
// the next test gives the lanes a belief error 40 % larger and the same statistic rejects it.
TEST(RolloutLanes, AgreeWithTheScalarPathOnEveryShippedMap)
{
  for (const bool belief_error : {true, false})
  {
    TransitionEstimatorParams params = planningParams();
    if (!belief_error)
    {
      // The controller on the true pose rarely fails at the default noise: triple it so that hops do.
      params.estimation_error = EstimationErrorParams{};
      params.noise.eta_v = params.noise.eta_w = 0.3;
      params.noise.sigma_v = params.noise.sigma_w = 0.03;
    }
    const Agreement result = agreement(params, params);
    SCOPED_TRACE(belief_error ? "gauss_markov" : "true pose");
    std::cout << (belief_error ? "gauss_markov" : "true pose") << ": " << result.hops << " hops, chi-square "
              << result.chi_square << " with " << result.dof << " dof, 0.1 % quantile " << result.critical << "\n";
    EXPECT_GT(result.hops, 200);
    // Enough hops where some rollouts fail for the test to have power (the true pose rarely fails).
    EXPECT_GT(result.dof, belief_error ? 40 : 8);
    EXPECT_LT(result.chi_square, result.critical);
  }
}

TEST(RolloutLanes, AggregateTestRejectsBiasedLanes)
{
  const TransitionEstimatorParams params = planningParams();
  TransitionEstimatorParams biased = params;
  biased.estimation_error.position_std_m *= 1.4;
  const Agreement result = agreement(params, biased);
  std::cout << "biased lanes: chi-square " << result.chi_square << " with " << result.dof << " dof, 0.1 % quantile "
            << result.critical << "\n";
  EXPECT_GT(result.chi_square, result.critical) << "dof " << result.dof;
}

TEST(RolloutLanes, PerRolloutNoiseAgrees)
{
  TransitionEstimatorParams params = planningParams();
  params.noise.mode = NoiseMode::PerRollout;
  const Agreement result = agreement(params, params);
  std::cout << "per-rollout noise: chi-square " << result.chi_square << " with " << result.dof
            << " dof, 0.1 % quantile " << result.critical << "\n";
  EXPECT_GT(result.dof, 10);
  EXPECT_LT(result.chi_square, result.critical) << "dof " << result.dof;
}

// Rollout i's outcome is its own stream's: the same whatever lane or batch it flies in and whatever the thread count.
TEST(RolloutLanes, EstimatesDoNotDependOnBatchesOrThreads)
{
  const uav_mdp_nav::test::PaperRoom& room = uav_mdp_nav::test::paperRoom();
  const std::vector<Hop> hops = directedHops(room.roadmap);
  TransitionEstimatorParams params;
  params.samples = 101;  // not a multiple of any lane count
  params.threads = 1;
  const std::vector<HopEstimate> one_thread = estimateTransitions(room.field, hops, params);
  params.threads = 2;
  const std::vector<HopEstimate> two_threads = estimateTransitions(room.field, hops, params);
  params.adaptive = true;  // batches of 7 rollouts, never narrow enough to stop early
  params.adaptive_batch = 7;
  params.adaptive_ci_width = 1e-6;
  const std::vector<HopEstimate> in_batches = estimateTransitions(room.field, hops, params);
  int failures = 0;
  for (std::size_t i = 0; i < hops.size(); ++i)
  {
    for (const std::vector<HopEstimate>* other : {&two_threads, &in_batches})
    {
      EXPECT_EQ(outcomes((*other)[i]), outcomes(one_thread[i])) << "hop " << i;
      if (one_thread[i].successes > 0)
      {
        EXPECT_EQ((*other)[i].mean_time_s, one_thread[i].mean_time_s) << "hop " << i;
      }
    }
    failures += one_thread[i].samples - one_thread[i].successes;
  }
  EXPECT_GT(failures, 0);  // some rollouts fail, so the comparison sees more than all-success counts
}
