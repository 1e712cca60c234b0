#pragma once

// A transitions file (plan --write-transitions, or learn_from_bags --out with its posteriors) read for planning
// instead of an estimate: refused, naming the file, unless its roadmap is the one in use (states within 1 mm, the
// same edges) and it has an estimate of every directed hop; with learn_from_bags's provenance line, the number of
// hop attempts it was learned from.
#include <optional>
#include <string>
#include <vector>

#include "uav_mdp_nav/core/roadmap/hop.h"
#include "uav_mdp_nav/core/roadmap/phase_risk.h"
#include "uav_mdp_nav/core/roadmap/roadmap.h"

namespace uav_mdp_nav
{
namespace core
{
/// What a transitions file gives the planner.
struct LoadedTransitions
{
  std::vector<HopEstimate> estimates;   ///< one per directed hop of the roadmap
  PhaseRisks phase_risks;               ///< empty tables when the file has none
  std::optional<int> learned_attempts;  ///< the hop attempts of a learn_from_bags posterior
};

/// Reads `path` for `roadmap`. Throws RoadmapError naming the file: unreadable or malformed, a roadmap other than
/// `roadmap` (roadmapMismatch's difference), a directed hop of the roadmap with no estimate, or a hop twice or off it.
LoadedTransitions loadTransitionsForRoadmap(const std::string& path, const Roadmap& roadmap);

/// "transitions from FILE (N hops[, learned from K attempts])": what the planner logs.
std::string describeLoadedTransitions(const std::string& path, const LoadedTransitions& loaded);

/// The first provenance line of a posterior file, learned from `attempts` hop attempts, the prior's Monte Carlo
/// estimates weighted as `prior_sample_size` flights; learnedAttempts reads the count back.
std::string posteriorProvenanceLine(const std::string& prior_path, int prior_sample_size, std::size_t attempts);

/// The attempts of the file's posteriorProvenanceLine comment; empty without one. Throws RoadmapError naming the
/// file when it cannot be read.
std::optional<int> learnedAttempts(const std::string& path);

}  // namespace core
}  // namespace uav_mdp_nav
