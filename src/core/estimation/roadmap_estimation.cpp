#include "uav_mdp_nav/core/estimation/roadmap_estimation.h"

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <unordered_map>

#include "uav_mdp_nav/core/estimation/hop_estimate_store.h"
#include "uav_mdp_nav/core/estimation/hop_reach.h"
#include "uav_mdp_nav/core/estimation/phase_risk_estimation.h"
#include "uav_mdp_nav/core/map/line_of_sight.h"
#include "uav_mdp_nav/core/roadmap/hop.h"

namespace uav_mdp_nav
{
namespace core
{
namespace
{
/// What a cache entry stores beside the hops: the measured hop start (when measured) and the phase risks (when
/// estimated). False (with a warning: recompute) when one of them is missing or bad.
bool readExtra(const nlohmann::json& extra, const std::string& path, bool measured, bool phases,
               RoadmapEstimate* result, std::string* warning)
{
  try
  {
    if (measured)
    {
      if (!extra.is_object() || !extra.contains("hop_start"))
      {
        throw std::runtime_error("no measured hop start");
      }
      result->hop_start = hopStartFromJson(extra.at("hop_start"));
    }
    if (phases)
    {
      if (!extra.is_object() || !extra.contains("phase_risks"))
      {
        throw std::runtime_error("no phase risks");
      }
      result->phase_risks = phaseRisksFromJson(extra.at("phase_risks"));
    }
    return true;
  }
  catch (const std::exception& e)
  {
    *warning = "transition cache file '" + path + "' is unusable (" + e.what() + "): ignored, recomputing";
    return false;
  }
}

/// The rollouts' parameters as the map sets them: its walls hide markers (walls_hide_markers) and its free space
/// holds the EKF rollouts' starts. `checker` must outlive the result.
TransitionEstimatorParams withMapRules(const TransitionEstimatorParams& params, const OccupancyMap& map,
                                       const DistanceFieldChecker& checker)
{
  // The EKF rollouts' walls are the map's own (hashed with it), never a function the key cannot see.
  TransitionEstimatorParams run_params = params;
  run_params.ekf_rollout.line_of_sight = params.ekf_rollout.walls_hide_markers ? mapLineOfSight(map) : LineOfSightFn{};
  run_params.ekf_rollout.start_free = [&checker](double x, double y) { return checker.isFree(x, y); };
  return run_params;
}
}  // namespace

RoadmapEstimate estimateRoadmap(const DistanceFieldChecker& checker, const std::string& map_yaml_bytes,
                                const OccupancyMap& map, const Roadmap& roadmap,
                                const TransitionEstimatorParams& params, const TransitionCache* cache,
                                const std::function<void(std::size_t, std::size_t)>& progress, const HopShard& shard)
{
  const std::string error = params.validate();
  if (!error.empty())
  {
    throw std::invalid_argument(error);
  }
  const bool phases = params.supervision.estimate_phases;
  const bool flown_on = phasesFlownOn(params);
  if (shard.count < 1 || shard.index < 0 || shard.index >= shard.count)
  {
    throw std::invalid_argument("shard " + std::to_string(shard.index) + "/" + std::to_string(shard.count) +
                                ": the index must be in 0 .. count - 1");
  }
  if (shard.count > 1 && phases && !flown_on)
  {
    throw std::invalid_argument(
        "a sharded estimate needs the phases flown on from the hops' arrivals (belief_model ekf, hop_timeout_rule "
        "supervisor) or not estimated (estimate_phases false): the phase cells from drawn starts are not sharded");
  }
  TransitionEstimatorParams run_params = withMapRules(params, map, checker);
  const std::vector<Hop> all_hops = directedHops(roadmap);
  std::vector<Hop> hops;
  for (const Hop& hop : all_hops)
  {
    if (shard.count == 1 || hopShard(hop.from, hop.to, shard.count) == shard.index)
    {
      hops.push_back(hop);
    }
  }
  const bool measured =
      params.belief_model == BeliefModel::Ekf && params.ekf_rollout.hop_start == HopStartMode::Measured;
  RoadmapEstimate result;
  result.cache_key = transitionCacheKey(map_yaml_bytes, map, roadmap, params, checker.footprintRadius());
  if (shard.count > 1)
  {
    StableHash sharded;
    sharded.addInt(static_cast<std::int64_t>(result.cache_key));
    sharded.addString("shard");
    sharded.addInt(shard.index);
    sharded.addInt(shard.count);
    result.cache_key = sharded.value();
  }
  if (cache != nullptr)
  {
    result.cache_file = cache->pathFor(result.cache_key);
    std::string warning;
    nlohmann::json extra;
    if (cache->load(result.cache_key, hops, &result.estimates, &warning, &extra) &&
        readExtra(extra, result.cache_file, measured, phases, &result, &warning))
    {
      result.from_cache = true;
      result.reused_hops = hops.size();
      if (progress)
      {
        progress(hops.size(), hops.size());
      }
      return result;
    }
    if (!warning.empty())
    {
      result.warnings.push_back(warning);
    }
  }
  const auto start = std::chrono::steady_clock::now();
  if (measured)
  {
    result.hop_start = measureHopStart(checker, all_hops, run_params);  // the whole roadmap's, in every shard
    run_params.ekf_rollout = withHopStart(run_params.ekf_rollout, *result.hop_start);
    run_params.ekf_rollout.hop_start = HopStartMode::Fixed;  // the estimate proper flies the measured start
  }
  run_params.supervision.attach = attachRule(hopStates(all_hops), params.supervision.supervisor);
  if (flown_on)
  {
    run_params.supervision.continue_with =
        std::make_shared<const std::map<int, std::vector<double>>>(outgoingHeadings(all_hops));
  }

  // The hops an earlier estimate left in the store under the same key: what they read has not changed.
  const std::vector<std::uint64_t> hop_keys =
      hopEstimateKeys(map, all_hops, hops, params, run_params, checker.footprintRadius());
  std::unordered_map<std::uint64_t, HopEstimate> stored;
  std::optional<HopEstimateStore> store;
  if (cache != nullptr)
  {
    store.emplace(cache->directory(), hopStoreKey(params, checker.footprintRadius()));
    std::string warning;
    stored = store->load(&warning);
    if (!warning.empty())
    {
      result.warnings.push_back(warning);
    }
  }
  result.estimates.resize(hops.size());
  std::vector<Hop> to_estimate;
  std::vector<std::size_t> to_estimate_index;
  for (std::size_t i = 0; i < hops.size(); ++i)
  {
    const auto found = stored.find(hop_keys[i]);
    if (found != stored.end())
    {
      result.estimates[i] = found->second;
      ++result.reused_hops;
    }
    else
    {
      to_estimate.push_back(hops[i]);
      to_estimate_index.push_back(i);
    }
  }

  // One progress over the hops (the reused ones done at once) and then the phase cells.
  // Flown on from the hops' arrivals, or from drawn starts per (state, bin) cell.
  const std::size_t cells = phases && !flown_on ? 2 * phaseStates(all_hops).size() *
                                                      static_cast<std::size_t>(params.supervision.phase_turn_bins)
                                                : 0;
  const std::size_t total = hops.size() + cells;
  const std::vector<HopEstimate> fresh = estimateTransitions(checker, to_estimate, run_params,
                                                             [&](std::size_t done, std::size_t)
                                                             {
                                                               if (progress)
                                                               {
                                                                 progress(result.reused_hops + done, total);
                                                               }
                                                             });
  std::unordered_map<std::uint64_t, HopEstimate> fresh_by_key;
  for (std::size_t k = 0; k < fresh.size(); ++k)
  {
    result.estimates[to_estimate_index[k]] = fresh[k];
    fresh_by_key[hop_keys[to_estimate_index[k]]] = fresh[k];
    result.rollouts += fresh[k].samples;
  }
  if (progress && to_estimate.empty())
  {
    progress(hops.size(), total);
  }
  if (flown_on)
  {
    result.phase_risks = phaseRisksFromHops(result.estimates, params.supervision.phase_turn_bins);
  }
  else if (phases)
  {
    result.phase_risks = estimatePhaseRisks(checker, all_hops, run_params,
                                            [&](std::size_t done, std::size_t)
                                            {
                                              if (progress)
                                              {
                                                progress(hops.size() + done, total);
                                              }
                                            });
    for (const PhaseRiskTable* table : {&result.phase_risks.turn, &result.phase_risks.final_align})
    {
      for (const auto& [state, row] : table->cells())
      {
        for (const PhaseRiskCell& cell : row)
        {
          result.rollouts += cell.samples;
        }
      }
    }
  }
  result.estimation_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (cache != nullptr)
  {
    try
    {
      nlohmann::json extra = nullptr;
      if (result.hop_start)
      {
        extra["hop_start"] = hopStartToJson(*result.hop_start);
      }
      if (phases)
      {
        extra["phase_risks"] = phaseRisksToJson(result.phase_risks);
      }
      cache->store(result.cache_key, result.estimates, extra);
      if (!fresh_by_key.empty())
      {
        store->add(fresh_by_key);
      }
    }
    catch (const std::exception& e)  // planning goes on; only the reuse is lost
    {
      result.warnings.push_back(std::string(e.what()) + " (the estimate is not cached)");
    }
  }
  return result;
}

HopEstimate estimateApproachHop(const DistanceFieldChecker& checker, const OccupancyMap& map, const Roadmap& roadmap,
                                const GoalApproach& approach, const TransitionEstimatorParams& params,
                                const std::optional<HopStartMeasurement>& hop_start, const TransitionCache* cache,
                                std::string* warning)
{
  const std::string error = params.validate();
  if (!error.empty())
  {
    throw std::invalid_argument(error);
  }
  TransitionEstimatorParams run_params = withMapRules(params, map, checker);
  if (hop_start && params.belief_model == BeliefModel::Ekf)
  {
    run_params.ekf_rollout = withHopStart(run_params.ekf_rollout, *hop_start);
    run_params.ekf_rollout.hop_start = HopStartMode::Fixed;  // as the roadmap's hops flew
  }
  const std::vector<Hop> all_hops = directedHops(roadmap);
  run_params.supervision.attach = attachRule(hopStates(all_hops), params.supervision.supervisor);
  run_params.supervision.continue_with = nullptr;  // its final alignment is priced as the goal state's
  const Hop hop = approachHop(approach);
  const std::uint64_t key = hopEstimateKeys(map, all_hops, {hop}, params, run_params, checker.footprintRadius()).at(0);
  std::optional<HopEstimateStore> store;
  if (cache != nullptr)
  {
    store.emplace(cache->directory(), hopStoreKey(params, checker.footprintRadius()));
    std::string load_warning;
    const std::unordered_map<std::uint64_t, HopEstimate> stored = store->load(&load_warning);
    if (warning != nullptr && !load_warning.empty())
    {
      *warning = load_warning;
    }
    const auto found = stored.find(key);
    if (found != stored.end())
    {
      return found->second;
    }
  }
  const HopEstimate estimate = estimateHop(checker, hop, run_params);
  if (store)
  {
    try
    {
      store->add({{key, estimate}});
    }
    catch (const std::exception& e)  // the estimate stands; only the reuse is lost
    {
      if (warning != nullptr)
      {
        *warning = std::string(e.what()) + " (the approach estimate is not cached)";
      }
    }
  }
  return estimate;
}

}  // namespace core
}  // namespace uav_mdp_nav
