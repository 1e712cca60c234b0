#pragma once

// The per-hop part of the transition cache: every hop estimate stored under its own key (hopEstimateKeys), so that
// an estimate of an edited map reuses the hops the edit does not reach. One file per estimator setting
// (estimateKeyJson and footprint): <directory>/hops_<16 hex digits>.json, a map hop key -> estimate that grows with
// every map and roadmap estimated under that setting.
#include <cstdint>
#include <string>
#include <unordered_map>

#include "uav_mdp_nav/core/estimation/transition_estimator.h"

namespace uav_mdp_nav
{
namespace core
{
/// The file's key: the model version, estimateKeyJson(params) and the footprint radius.
std::uint64_t hopStoreKey(const TransitionEstimatorParams& params, double footprint_radius_m);

class HopEstimateStore
{
public:
  HopEstimateStore(std::string directory, std::uint64_t store_key)
    : directory_(std::move(directory)), store_key_(store_key)
  {
  }

  std::string path() const;  ///< <directory>/hops_<store key>.json

  /// Every stored estimate by hop key; empty when there is no file, and also, with `warning` set, when it is
  /// unusable (it is then rewritten by the next store).
  std::unordered_map<std::uint64_t, HopEstimate> load(std::string* warning) const;

  /// Adds `estimates` (by hop key) to the file, keeping the entries it holds (re-read first, so that processes
  /// that share the directory lose at most each other's newest entries). Writes a temporary file and renames it.
  /// Throws std::runtime_error naming the path on failure.
  void add(const std::unordered_map<std::uint64_t, HopEstimate>& estimates) const;

private:
  std::string directory_;
  std::uint64_t store_key_;
};

}  // namespace core
}  // namespace uav_mdp_nav
