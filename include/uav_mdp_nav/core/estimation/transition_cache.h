#pragma once

// A disk cache of Monte Carlo transition estimates (Algorithm 1 is the slow part of planning): one JSON file per
// key, the key a stable hash of everything the estimates depend on, so a restart reuses them and any change of
// map, roadmap or estimator parameter misses.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "uav_mdp_nav/core/common/stable_hash.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"
#include "uav_mdp_nav/core/roadmap/phase_risk.h"
#include "uav_mdp_nav/core/roadmap/roadmap.h"
#include "uav_mdp_nav/core/estimation/transition_estimator.h"

namespace uav_mdp_nav
{
namespace core
{
/// The bytes of a file; throws std::runtime_error naming it if it cannot be read.
std::string readFileBytes(const std::string& path);

/// The estimator's parameters that change a rollout, as canonical JSON (keys sorted): every field declared
/// .estimate() in visitFields(TransitionEstimatorParams&) (the controller, the noise, the belief-error model, the
/// EKF's and the detector's settings), less those the settings leave unused (adaptive_* when not adaptive, the
/// belief_* error unless gauss_markov, the EKF's unless ekf, the pilot's unless measured), plus the marker map's
/// content with belief_model ekf. `threads` is not in it: results do not depend on it.
nlohmann::json estimateKeyJson(const TransitionEstimatorParams& params);

/// The estimate model's version string: part of every key, bumped when the meaning of an estimate changes.
const char* estimateModelVersion();

/// The map's content: its YAML bytes and the decoded grid (which covers the image).
std::uint64_t mapContentKey(const std::string& map_yaml_bytes, const OccupancyMap& map);
/// The roadmap: positions by id, edges as sorted id pairs (the same graph in another order is the same key).
std::uint64_t roadmapKey(const Roadmap& roadmap);

/// The cache key of a whole estimate: the model version, mapContentKey, roadmapKey, estimateKeyJson(params) and the
/// footprint radius. (Each hop also has a key of its own over what it reads: hop_reach.h.)
std::uint64_t transitionCacheKey(const std::string& map_yaml_bytes, const OccupancyMap& map, const Roadmap& roadmap,
                                 const TransitionEstimatorParams& params, double footprint_radius_m);

/// $ROS_HOME/uav_mdp_nav/transition_cache, or ~/.cache/uav_mdp_nav/transition_cache when ROS_HOME is not set
/// (the current directory's .cache if HOME is not set either).
std::string defaultTransitionCacheDir();

/// One estimate as JSON (the cache's and the plan tool's format): from, to, probability, samples, successes,
/// collisions, misses, lost_localization, timeouts, reattached [[state, count], ...], ci95 [low, high], mean_time_s
/// and nominal_time_s (null when NaN / inf).
nlohmann::json hopEstimateToJson(const HopEstimate& estimate);
/// Throws std::runtime_error naming the missing or mistyped field (lost_localization, timeouts and reattached may
/// be absent: 0, none); the five counts must sum to samples.
HopEstimate hopEstimateFromJson(const nlohmann::json& json);

/// Both phase-risk tables as JSON: {"turn": T, "final_align": T}, T = {"bins": n, "states": [{"state": id, "cells":
/// [n x {samples, successes, collisions, lost_localization, timeouts, mean_time_s}]}]}.
nlohmann::json phaseRisksToJson(const PhaseRisks& risks);
/// Throws std::runtime_error naming the missing or inconsistent field.
PhaseRisks phaseRisksFromJson(const nlohmann::json& json);

class TransitionCache
{
public:
  explicit TransitionCache(std::string directory) : directory_(std::move(directory)) {}

  const std::string& directory() const { return directory_; }
  /// <directory>/transitions_<16 hex digits>.json
  std::string pathFor(std::uint64_t key) const;

  /// The estimates stored under key, matched to `hops` (same order). False when there is no file, and also, with
  /// `warning` set, when the file is corrupt or does not hold exactly these hops (it is then to be recomputed).
  /// `extra` (optional): the entry's "extra" object (e.g. the measured hop start), null when it has none.
  bool load(std::uint64_t key, const std::vector<Hop>& hops, std::vector<HopEstimate>* estimates, std::string* warning,
            nlohmann::json* extra = nullptr) const;

  /// Writes the estimates under key (creates the directory; writes a temporary file and renames it, so a crash
  /// never leaves a half-written entry). Throws std::runtime_error naming the path on failure.
  /// `extra`, when not null, is stored with them (what else the estimate found, e.g. the measured hop start).
  void store(std::uint64_t key, const std::vector<HopEstimate>& estimates, const nlohmann::json& extra = nullptr) const;

private:
  std::string directory_;
};

}  // namespace core
}  // namespace uav_mdp_nav
