#pragma once

// Shared checks of the transition estimator's tests (any belief model).
#include <cmath>
#include <cstddef>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "uav_mdp_nav/core/localization/marker_map.h"
#include "uav_mdp_nav/core/estimation/transition_estimator.h"

namespace uav_mdp_nav
{
namespace core
{
/// Footprint checkers of the estimator tests: nothing in the way, and a corridor |y| < half_width along x (the
/// footprint's centre must stay inside it).
struct FreeSpace
{
  bool isFree(double, double) const { return true; }
};
struct Corridor
{
  double half_width;
  bool isFree(double, double y) const { return std::abs(y) < half_width; }
};

/// The estimate of the hop from -> to; throws std::runtime_error naming the hop when there is none.
inline const HopEstimate& estimateOf(const std::vector<HopEstimate>& estimates, int from, int to)
{
  for (const HopEstimate& e : estimates)
  {
    if (e.from == from && e.to == to)
    {
      return e;
    }
  }
  throw std::runtime_error("no hop " + std::to_string(from) + " -> " + std::to_string(to));
}

/// Three markers on a wall across the end of a corridor along x (x = 3.8), facing back down it (-x): in view all
/// along a hop from (0, 0) to (3, 0).
inline std::shared_ptr<const MarkerMap> wallAhead()
{
  std::vector<MarkerPose> markers;
  for (int i = 0; i < 3; ++i)
  {
    MarkerPose m;
    m.id = i;
    m.x = 3.8;
    m.y = -0.6 + 0.6 * i;
    m.yaw = M_PI;
    m.size_m = 0.2;
    markers.push_back(m);
  }
  return std::make_shared<const MarkerMap>("DICT_4X4_50", markers);
}

/// Same seed: the same estimates for 1 and 2 threads and for the hops in reverse order; another seed: other ones.
/// Some hop must be uncertain, otherwise the comparison proves little.
template <typename Checker>
void expectReproducible(const Checker& checker, const std::vector<Hop>& hops, TransitionEstimatorParams params)
{
  params.threads = 1;
  const auto one = estimateTransitions(checker, hops, params);
  params.threads = 2;
  const auto two = estimateTransitions(checker, hops, params);
  const std::vector<Hop> reversed(hops.rbegin(), hops.rend());
  const auto backwards = estimateTransitions(checker, reversed, params);
  bool some_uncertain = false;
  for (std::size_t i = 0; i < hops.size(); ++i)
  {
    EXPECT_EQ(one[i].successes, two[i].successes);
    EXPECT_EQ(one[i].collisions, two[i].collisions);
    EXPECT_TRUE(one[i].mean_time_s == two[i].mean_time_s ||
                (std::isnan(one[i].mean_time_s) && std::isnan(two[i].mean_time_s)));
    EXPECT_EQ(one[i].successes, backwards[hops.size() - 1 - i].successes);
    some_uncertain = some_uncertain || (one[i].probability > 0.0 && one[i].probability < 1.0);
  }
  EXPECT_TRUE(some_uncertain);
  params.seed += 1;
  const auto other_seed = estimateTransitions(checker, hops, params);
  int differences = 0;
  for (std::size_t i = 0; i < hops.size(); ++i)
  {
    differences += other_seed[i].successes != one[i].successes ? 1 : 0;
  }
  EXPECT_GT(differences, 0);
}

}  // namespace core
}  // namespace uav_mdp_nav
