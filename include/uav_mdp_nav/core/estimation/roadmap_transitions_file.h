#pragma once

// The roadmap YAML with the transition statistics written back (plan --write-transitions): the usual frame_id,
// nodes and edges, plus a `transitions` list with one entry per directed hop:
//   {from, to, probability, samples, ci95: [low, high], mean_time_s, nominal_time_s, successes, collisions, misses,
//    lost_localization, timeouts, reattached: [[state, count], ...]}
// (mean_time_s is .nan when no rollout succeeded, nominal_time_s .inf when the noise-free flight never arrives),
// and, when estimated, `phase_risks`: both phase-risk tables in the transition cache's JSON (JSON is YAML).
// Roadmap::load ignores the extra list, so the file stays a valid roadmap.
#include <string>
#include <vector>

#include "uav_mdp_nav/core/roadmap/phase_risk.h"
#include "uav_mdp_nav/core/roadmap/roadmap.h"
#include "uav_mdp_nav/core/estimation/transition_estimator.h"

namespace uav_mdp_nav
{
namespace core
{
/// Writes the roadmap and its estimates. Throws RoadmapError naming the file when it cannot be written.
void saveRoadmapWithTransitions(const std::string& path, const Roadmap& roadmap,
                                const std::vector<HopEstimate>& estimates, const PhaseRisks& phase_risks = {});

/// Reads the `transitions` list back (samples, probability, ci95, times, the outcome counts; a file without counts:
/// successes = probability * samples) and, with phase_risks set, the tables (empty when the file has none).
/// Throws RoadmapError naming the file and entry when it is missing or malformed.
std::vector<HopEstimate> loadRoadmapTransitions(const std::string& path, PhaseRisks* phase_risks = nullptr);

}  // namespace core
}  // namespace uav_mdp_nav
