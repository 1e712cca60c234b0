#pragma once

// Sharded estimation (docs/sharded_estimation.md): `plan --shard I/N` estimates the hops of shard I (hopShard) and
// writes them to a part file; mergeTransitionsParts joins the N parts into what a one-process estimate gives, and
// refuses parts of different maps, roadmaps, estimator parameters (SIMD target included) or footprints.
// A part is JSON: {schema, version, identity: {map_key, roadmap_key, estimator, footprint_radius_m, hop_start},
// shard: {index, count}, hops: [hopEstimateToJson, ...]}.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "uav_mdp_nav/core/estimation/hop_start_measurement.h"
#include "uav_mdp_nav/core/estimation/roadmap_estimation.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"
#include "uav_mdp_nav/core/roadmap/phase_risk.h"
#include "uav_mdp_nav/core/roadmap/roadmap.h"

namespace uav_mdp_nav
{
namespace core
{
/// What every part of one estimate shares: the map's and the roadmap's keys (mapContentKey, roadmapKey),
/// estimateKeyJson(params), the footprint radius and the measured hop start (null when not measured).
nlohmann::json transitionsPartIdentity(const std::string& map_yaml_bytes, const OccupancyMap& map,
                                       const Roadmap& roadmap, const TransitionEstimatorParams& params,
                                       double footprint_radius_m, const std::optional<HopStartMeasurement>& hop_start);

/// Writes a part. Throws std::runtime_error naming the path when it cannot be written.
void saveTransitionsPart(const std::string& path, const nlohmann::json& identity, const HopShard& shard,
                         const std::vector<HopEstimate>& estimates);

struct MergedTransitions
{
  std::vector<HopEstimate> estimates;  ///< one per directedHops(roadmap), same order
  PhaseRisks phase_risks;              ///< from the hops' flown-on phases (empty when not estimated)
};

/// Joins parts 0 .. N-1 of one estimate of `roadmap`. Throws std::runtime_error naming the file and the field when
/// a part cannot be read, its identity differs from the first part's (the first differing estimator field named),
/// its roadmap is not `roadmap`, a shard is missing or given twice, or a part lacks one of its shard's hops.
MergedTransitions mergeTransitionsParts(const std::vector<std::string>& paths, const Roadmap& roadmap);

}  // namespace core
}  // namespace uav_mdp_nav
