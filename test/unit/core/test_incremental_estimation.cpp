// Incremental and sharded estimation (hop_reach.h): every pose a hop's rollouts test lies in the hop's flight box;
// an edit of the map re-estimates exactly the hops whose map box it reaches, and the result is the full estimate of
// the edited map, number for number; the shards of an estimate together are the one-process estimate.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "uav_mdp_nav/core/estimation/hop_reach.h"
#include "uav_mdp_nav/core/estimation/roadmap_estimation.h"
#include "uav_mdp_nav/core/map/line_of_sight.h"
#include "uav_mdp_nav/core/planning/planner.h"
#include "paper_room.h"
#include "temp_dir.h"

namespace
{
using namespace uav_mdp_nav::core;
using uav_mdp_nav::test::paperRoom;
using uav_mdp_nav::test::TempDir;

/// The footprint checker that also tells how far each tested centre lies outside the current hop's flight box.
struct BoxWatchingChecker
{
  const DistanceFieldChecker& field;
  ReachBox ends;          ///< the box of the hop's two ends
  double spread_m = 0.0;  ///< hopSpreadBoundM
  mutable long queries = 0;
  mutable long outside = 0;      ///< outside hopFlightBox
  mutable double worst_m = 0.0;  ///< the farthest any centre strayed from `ends`

  bool isFree(double x, double y) const
  {
    ++queries;
    const double stray = std::max({ends.min_x - x, x - ends.max_x, ends.min_y - y, y - ends.max_y, 0.0});
    worst_m = std::max(worst_m, stray);
    outside += stray > spread_m ? 1 : 0;
    return field.isFree(x, y);
  }
};

TransitionEstimatorParams ekfParams(int samples)
{
  TransitionEstimatorParams params;
  params.samples = samples;
  params.threads = 2;
  params.belief_model = BeliefModel::Ekf;
  params.ekf_rollout.markers = paperRoom().markers;
  params.ekf_rollout.observations.max_range_m = 2.0;  // a smaller sight box than the default's 4 m, in a 6 x 8 m room
  return params;
}

TransitionEstimatorParams gaussMarkovParams(int samples)
{
  TransitionEstimatorParams params;
  params.samples = samples;
  params.threads = 2;
  params.supervision.estimate_phases = false;
  return params;
}

/// The noise preset "very_high" of plan --noise (eta 0.3, sigma 0.1).
TransitionEstimatorParams veryHighNoise(TransitionEstimatorParams params)
{
  params.noise.eta_v = params.noise.eta_w = 0.3;
  params.noise.sigma_v = params.noise.sigma_w = 0.1;
  return params;
}

/// The flight boxes are where the rollouts fly: every tested centre of every hop (the hop, the turn in place and the
/// final alignment flown on at s') within hopSpreadBoundM of the hop's ends, for both belief models, at the default
/// and at the very high noise.
TEST(HopReach, RolloutsStayInTheFlightBox)
{
  const auto& room = paperRoom();
  const std::vector<Hop> hops = directedHops(room.roadmap);
  for (TransitionEstimatorParams params :
       {ekfParams(40), gaussMarkovParams(40), veryHighNoise(ekfParams(40)), veryHighNoise(gaussMarkovParams(40))})
  {
    params.ekf_rollout.line_of_sight = mapLineOfSight(room.map);
    params.supervision.attach = attachRule(hopStates(hops), params.supervision.supervisor);
    if (phasesFlownOn(params))
    {
      params.supervision.continue_with =
          std::make_shared<const std::map<int, std::vector<double>>>(outgoingHeadings(hops));
    }
    long queries = 0, outside = 0;
    double worst_m = 0.0;
    for (const Hop& hop : hops)
    {
      BoxWatchingChecker checker{room.field, hopEndsBox(hop), hopSpreadBoundM(params)};
      estimateHop(checker, hop, params);
      queries += checker.queries;
      outside += checker.outside;
      worst_m = std::max(worst_m, checker.worst_m);
    }
    std::printf(
        "%s, eta_v %.1f: %ld tested centres, %ld outside the flight boxes, the farthest %.3f m from the hop's ends\n",
        toString(params.belief_model), params.noise.eta_v, queries, outside, worst_m);
    EXPECT_GT(queries, 1000L * static_cast<long>(hops.size()) / 100);
    EXPECT_EQ(outside, 0);
    EXPECT_GT(worst_m, 0.0);
  }
}

/// A map with the cells of [ix0, ix1] x [iy0, iy1] blocked (all free before, asserted).
OccupancyMap withBlock(const OccupancyMap& map, int ix0, int iy0, int ix1, int iy1, ReachBox* block)
{
  OccupancyMap edited = map;
  for (int iy = iy0; iy <= iy1; ++iy)
  {
    for (int ix = ix0; ix <= ix1; ++ix)
    {
      EXPECT_FALSE(map.isBlocked({ix, iy}));
      edited.setValue({ix, iy}, kCellOccupied);
    }
  }
  const double r = map.resolution();
  *block = {map.originX() + ix0 * r, map.originY() + iy0 * r, map.originX() + (ix1 + 1) * r,
            map.originY() + (iy1 + 1) * r};
  return edited;
}

void expectSameEstimates(const RoadmapEstimate& a, const RoadmapEstimate& b)
{
  ASSERT_EQ(a.estimates.size(), b.estimates.size());
  for (std::size_t i = 0; i < a.estimates.size(); ++i)
  {
    EXPECT_EQ(hopEstimateToJson(a.estimates[i]).dump(), hopEstimateToJson(b.estimates[i]).dump()) << "hop " << i;
  }
  EXPECT_EQ(phaseRisksToJson(a.phase_risks).dump(), phaseRisksToJson(b.phase_risks).dump());
}

/// Estimate, block a corner, estimate again through the same cache: exactly the hops whose map box meets the block
/// are flown again, and the estimate and the plan are the edited map's full estimate and plan.
void expectEditReestimatesTheTouchedHops(const TransitionEstimatorParams& params)
{
  const auto& room = paperRoom();
  const TempDir dir("incremental_estimation");
  const TransitionCache cache(dir.path().string());
  const RoadmapEstimate first = estimateRoadmap(room.field, room.yaml, room.map, room.roadmap, params, &cache);
  EXPECT_EQ(first.reused_hops, 0u);

  ReachBox block;  // the north-east corner of the room, 0.5 x 0.4 m
  const OccupancyMap edited = withBlock(room.map, 100, 150, 109, 157, &block);
  const DistanceFieldChecker edited_field(edited, room.field.footprintRadius());
  std::size_t touched = 0;
  for (const Hop& hop : directedHops(room.roadmap))
  {
    touched += hopMapBox(hop, params, room.field.footprintRadius(), room.map.resolution()).intersects(block) ? 1 : 0;
  }
  const std::size_t hops = first.estimates.size();
  std::printf("%s: the block reaches %zu of %zu hops\n", toString(params.belief_model), touched, hops);
  ASSERT_GT(touched, 0u);
  ASSERT_LT(touched, hops);

  const RoadmapEstimate incremental = estimateRoadmap(edited_field, room.yaml, edited, room.roadmap, params, &cache);
  EXPECT_FALSE(incremental.from_cache);
  EXPECT_EQ(incremental.reused_hops, hops - touched);
  long touched_samples = 0;
  for (const HopEstimate& e : incremental.estimates)
  {
    const Hop& hop = directedHops(room.roadmap)[&e - incremental.estimates.data()];
    touched_samples +=
        hopMapBox(hop, params, room.field.footprintRadius(), room.map.resolution()).intersects(block) ? e.samples : 0;
  }
  EXPECT_EQ(incremental.rollouts, touched_samples);  // only the touched hops were flown

  const RoadmapEstimate full = estimateRoadmap(edited_field, room.yaml, edited, room.roadmap, params, nullptr);
  expectSameEstimates(incremental, full);
  const Planner incremental_planner(room.roadmap, incremental.estimates, PlannerParams{}, incremental.phase_risks);
  const Planner full_planner(room.roadmap, full.estimates, PlannerParams{}, full.phase_risks);
  const PlanResult a = incremental_planner.plan(0, 15, PlanningAlgorithm::MdpR2);
  const PlanResult b = full_planner.plan(0, 15, PlanningAlgorithm::MdpR2);
  EXPECT_EQ(a.path, b.path);
  EXPECT_EQ(a.predicted_success_probability, b.predicted_success_probability);

  // The unedited map again: its whole entry is still there.
  const RoadmapEstimate back = estimateRoadmap(room.field, room.yaml, room.map, room.roadmap, params, &cache);
  EXPECT_TRUE(back.from_cache);
  EXPECT_EQ(back.reused_hops, hops);
}

TEST(IncrementalEstimation, AnEditReestimatesExactlyTheTouchedHopsGaussMarkov)
{
  expectEditReestimatesTheTouchedHops(gaussMarkovParams(30));
}

TEST(IncrementalEstimation, AnEditReestimatesExactlyTheTouchedHopsEkfWithPhasesFlownOn)
{
  expectEditReestimatesTheTouchedHops(ekfParams(20));
}

/// The shards of an estimate hold each hop once, and their estimates are the one-process estimate's.
TEST(ShardedEstimation, ShardsTogetherAreTheWholeEstimate)
{
  const auto& room = paperRoom();
  const TransitionEstimatorParams params = ekfParams(10);
  const RoadmapEstimate whole = estimateRoadmap(room.field, room.yaml, room.map, room.roadmap, params, nullptr);
  std::vector<std::string> merged(whole.estimates.size());
  const std::vector<Hop> hops = directedHops(room.roadmap);
  std::set<int> sizes;
  for (int index = 0; index < 3; ++index)
  {
    const RoadmapEstimate part =
        estimateRoadmap(room.field, room.yaml, room.map, room.roadmap, params, nullptr, {}, HopShard{index, 3});
    sizes.insert(static_cast<int>(part.estimates.size()));
    for (const HopEstimate& e : part.estimates)
    {
      const auto at =
          std::find_if(hops.begin(), hops.end(), [&e](const Hop& h) { return h.from == e.from && h.to == e.to; });
      ASSERT_NE(at, hops.end());
      EXPECT_EQ(hopShard(e.from, e.to, 3), index);
      EXPECT_TRUE(merged[at - hops.begin()].empty());
      merged[at - hops.begin()] = hopEstimateToJson(e).dump();
    }
  }
  EXPECT_GT(*sizes.begin(), 0);
  for (std::size_t i = 0; i < hops.size(); ++i)
  {
    EXPECT_EQ(merged[i], hopEstimateToJson(whole.estimates[i]).dump()) << "hop " << i;
  }
  TransitionEstimatorParams drawn = params;
  drawn.belief_model = BeliefModel::GaussMarkov;  // phases from drawn starts: not sharded
  EXPECT_THROW(estimateRoadmap(room.field, room.yaml, room.map, room.roadmap, drawn, nullptr, {}, HopShard{0, 2}),
               std::invalid_argument);
  EXPECT_THROW(estimateRoadmap(room.field, room.yaml, room.map, room.roadmap, params, nullptr, {}, HopShard{2, 2}),
               std::invalid_argument);
}

}  // namespace
