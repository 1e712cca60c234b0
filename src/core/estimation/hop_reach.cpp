#include "uav_mdp_nav/core/estimation/hop_reach.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "uav_mdp_nav/core/estimation/phase_continuation.h"
#include "uav_mdp_nav/core/estimation/cache_files.h"
#include "uav_mdp_nav/core/estimation/transition_cache.h"
#include "uav_mdp_nav/core/map/map_fingerprint.h"

namespace uav_mdp_nav
{
namespace core
{
namespace
{
/// The occupancy values of the cells whose centres lie in `box` (clipped to the grid), row by row.
void addCells(const OccupancyMap& map, const ReachBox& box, StableHash* hash)
{
  const CellIndex low = map.worldToCell(box.min_x, box.min_y);
  const CellIndex high = map.worldToCell(box.max_x, box.max_y);
  const int x0 = std::max(low.ix, 0), y0 = std::max(low.iy, 0);
  const int x1 = std::min(high.ix, map.width() - 1), y1 = std::min(high.iy, map.height() - 1);
  hash->addString("cells");
  hash->addInt(x0);
  hash->addInt(y0);
  hash->addInt(x1);
  hash->addInt(y1);
  for (int iy = y0; iy <= y1; ++iy)
  {
    for (int ix = x0; ix <= x1; ++ix)
    {
      const std::int8_t value = map.value({ix, iy});
      hash->addBytes(&value, 1);
    }
  }
}

/// The states within `box`, by id (nearestState breaks ties by id).
void addStates(const std::vector<std::pair<int, StatePosition>>& states, const ReachBox& box, StableHash* hash)
{
  hash->addString("states");
  for (const auto& [id, position] : states)
  {
    if (box.contains(position.x, position.y))
    {
      hash->addInt(id);
      hash->addDouble(position.x);
      hash->addDouble(position.y);
    }
  }
}

void addHopStart(const EkfRolloutParams& ekf, StableHash* hash)
{
  hash->addString("hop_start");
  hash->addDouble(ekf.start_offset_position_std_m);
  hash->addDouble(ekf.start_offset_heading_std_rad);
  hash->addDouble(ekf.initial_position_std_m);
  hash->addDouble(ekf.initial_heading_std_rad);
  hash->addInt(ekf.belief_anchored_start ? 1 : 0);
  hash->addInt(ekf.heading_aimed_by_belief ? 1 : 0);
}
}  // namespace

double hopSpreadBoundM(const TransitionEstimatorParams& params)
{
  const MotionNoiseParams& noise = params.noise;
  return 1.0 + 2.0 * std::max(noise.eta_v, noise.eta_w) + 2.0 * std::max(noise.sigma_v, noise.sigma_w);
}

ReachBox hopEndsBox(const Hop& hop)
{
  return {std::min(hop.from_x, hop.to_x), std::min(hop.from_y, hop.to_y), std::max(hop.from_x, hop.to_x),
          std::max(hop.from_y, hop.to_y)};
}

ReachBox hopFlightBox(const Hop& hop, const TransitionEstimatorParams& params)
{
  return hopEndsBox(hop).inflated(hopSpreadBoundM(params));
}

ReachBox hopMapBox(const Hop& hop, const TransitionEstimatorParams& params, double footprint_radius_m,
                   double resolution_m)
{
  const double sight_m = params.belief_model == BeliefModel::Ekf ? params.ekf_rollout.observations.max_range_m : 0.0;
  return hopFlightBox(hop, params).inflated(footprint_radius_m + 2.0 * resolution_m + sight_m);
}

std::vector<std::uint64_t> hopEstimateKeys(const OccupancyMap& map, const std::vector<Hop>& all_hops,
                                           const std::vector<Hop>& hops, const TransitionEstimatorParams& params,
                                           const TransitionEstimatorParams& run_params, double footprint_radius_m)
{
  StableHash common;
  common.addString(estimateModelVersion());
  common.addString("hop");
  common.addString(estimateKeyJson(params).dump());
  common.addDouble(footprint_radius_m);
  addMapFrame(map, &common);

  const std::unordered_map<int, StatePosition> state_map = hopStates(all_hops);
  std::vector<std::pair<int, StatePosition>> states(state_map.begin(), state_map.end());
  std::sort(states.begin(), states.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  const bool flown_on = phasesFlownOn(params);
  const std::map<int, std::vector<double>> outgoing =
      flown_on ? outgoingHeadings(all_hops) : std::map<int, std::vector<double>>{};
  const double attach_m = params.supervision.supervisor.follower.attach_radius_m;

  std::vector<std::uint64_t> keys;
  keys.reserve(hops.size());
  for (const Hop& hop : hops)
  {
    StableHash hash = common;
    hash.addInt(hop.from);
    hash.addInt(hop.to);
    for (double coordinate : {hop.from_x, hop.from_y, hop.to_x, hop.to_y})
    {
      hash.addDouble(coordinate);
    }
    addCells(map, hopMapBox(hop, params, footprint_radius_m, map.resolution()), &hash);
    addStates(states, hopFlightBox(hop, params).inflated(attach_m), &hash);
    hash.addString("next_headings");
    const auto next = outgoing.find(hop.to);
    if (next != outgoing.end())
    {
      hash.addInt(static_cast<std::int64_t>(next->second.size()));
      for (double heading : next->second)
      {
        hash.addDouble(heading);
      }
    }
    if (params.belief_model == BeliefModel::Ekf)
    {
      addHopStart(run_params.ekf_rollout.atState(hop.from), &hash);
    }
    keys.push_back(hash.value());
  }
  return keys;
}

int hopShard(int from, int to, int count)
{
  StableHash hash;
  hash.addString("shard");
  hash.addInt(from);
  hash.addInt(to);
  return static_cast<int>(hash.value() % static_cast<std::uint64_t>(std::max(count, 1)));
}

}  // namespace core
}  // namespace uav_mdp_nav
