#include "uav_mdp_nav/core/estimation/roadmap_estimation.h"

#include <chrono>
#include <stdexcept>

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
}  // namespace

RoadmapEstimate estimateRoadmap(const DistanceFieldChecker& checker, const std::string& map_yaml_bytes,
                                const OccupancyMap& map, const Roadmap& roadmap,
                                const TransitionEstimatorParams& params, const TransitionCache* cache,
                                const std::function<void(std::size_t, std::size_t)>& progress)
{
  const std::string error = params.validate();
  if (!error.empty())
  {
    throw std::invalid_argument(error);
  }
  // The EKF rollouts' walls are the map's own (hashed with it), never a function the key cannot see.
  TransitionEstimatorParams run_params = params;
  run_params.ekf_rollout.line_of_sight = params.ekf_rollout.walls_hide_markers ? mapLineOfSight(map) : LineOfSightFn{};
  run_params.ekf_rollout.start_free = [&checker](double x, double y) { return checker.isFree(x, y); };
  const std::vector<Hop> hops = directedHops(roadmap);
  const bool measured =
      params.belief_model == BeliefModel::Ekf && params.ekf_rollout.hop_start == HopStartMode::Measured;
  const bool phases = params.supervision.estimate_phases;
  RoadmapEstimate result;
  result.cache_key = transitionCacheKey(map_yaml_bytes, map, roadmap, params, checker.footprintRadius());
  if (cache != nullptr)
  {
    result.cache_file = cache->pathFor(result.cache_key);
    std::string warning;
    nlohmann::json extra;
    if (cache->load(result.cache_key, hops, &result.estimates, &warning, &extra) &&
        readExtra(extra, result.cache_file, measured, phases, &result, &warning))
    {
      result.from_cache = true;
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
    result.hop_start = measureHopStart(checker, hops, run_params);
    run_params.ekf_rollout = withHopStart(run_params.ekf_rollout, *result.hop_start);
    run_params.ekf_rollout.hop_start = HopStartMode::Fixed;  // the estimate proper flies the measured start
  }
  run_params.supervision.attach = attachRule(hopStates(hops), params.supervision.supervisor);
  // One progress over the hops and then the phase cells.
  // Flown on from the hops' arrivals, or from drawn starts per (state, bin) cell.
  const bool flown_on = phasesFlownOn(run_params);
  const std::size_t cells =
      phases && !flown_on ? 2 * phaseStates(hops).size() * static_cast<std::size_t>(params.supervision.phase_turn_bins)
                          : 0;
  const std::size_t total = hops.size() + cells;
  result.estimates = estimateTransitions(checker, hops, run_params,
                                         [&](std::size_t done, std::size_t)
                                         {
                                           if (progress)
                                           {
                                             progress(done, total);
                                           }
                                         });
  if (flown_on)
  {
    result.phase_risks = phaseRisksFromHops(result.estimates, params.supervision.phase_turn_bins);
  }
  else if (phases)
  {
    result.phase_risks = estimatePhaseRisks(checker, hops, run_params,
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
  for (const HopEstimate& estimate : result.estimates)
  {
    result.rollouts += estimate.samples;
  }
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
    }
    catch (const std::exception& e)  // planning goes on; only the reuse is lost
    {
      result.warnings.push_back(std::string(e.what()) + " (the estimate is not cached)");
    }
  }
  return result;
}

}  // namespace core
}  // namespace uav_mdp_nav
