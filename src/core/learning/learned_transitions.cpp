#include "uav_mdp_nav/core/learning/learned_transitions.h"

#include <fstream>
#include <map>
#include <utility>

#include "uav_mdp_nav/core/estimation/roadmap_transitions_file.h"
#include "uav_mdp_nav/core/learning/hop_attempts.h"

namespace uav_mdp_nav
{
namespace core
{
namespace
{
const char kUpdatedBy[] = " flights, updated by ";
const char kHopAttempts[] = " hop attempts flown in:";

std::string hopText(int from, int to)
{
  return std::to_string(from) + " -> " + std::to_string(to);
}

}  // namespace

LoadedTransitions loadTransitionsForRoadmap(const std::string& path, const Roadmap& roadmap)
{
  const Roadmap recorded = Roadmap::load(path);
  const std::string mismatch = roadmapMismatch(roadmap, recorded);
  if (!mismatch.empty())
  {
    throw RoadmapError("transitions file '" + path + "' is for another roadmap: it has " + mismatch);
  }
  LoadedTransitions loaded;
  std::map<std::pair<int, int>, HopEstimate> by_hop;
  for (HopEstimate& e : loadRoadmapTransitions(path, &loaded.phase_risks))
  {
    if (!roadmap.hasEdge(e.from, e.to))
    {
      throw RoadmapError("transitions file '" + path + "': hop " + hopText(e.from, e.to) + " is not on the roadmap");
    }
    const std::pair<int, int> key{e.from, e.to};
    if (!by_hop.emplace(key, std::move(e)).second)
    {
      throw RoadmapError("transitions file '" + path + "': hop " + hopText(key.first, key.second) + " twice");
    }
  }
  for (const Hop& hop : directedHops(roadmap))  // in the estimator's order (RoadmapEstimate::estimates)
  {
    const auto found = by_hop.find({hop.from, hop.to});
    if (found == by_hop.end())
    {
      throw RoadmapError("transitions file '" + path + "' has no estimate of hop " + hopText(hop.from, hop.to) +
                         " of the roadmap");
    }
    loaded.estimates.push_back(found->second);
  }
  loaded.learned_attempts = learnedAttempts(path);
  return loaded;
}

std::string describeLoadedTransitions(const std::string& path, const LoadedTransitions& loaded)
{
  std::string text = "transitions from " + path + " (" + std::to_string(loaded.estimates.size()) + " hops";
  if (loaded.learned_attempts)
  {
    text += ", learned from " + std::to_string(*loaded.learned_attempts) + " attempts";
  }
  return text + ")";
}

std::string posteriorProvenanceLine(const std::string& prior_path, int prior_sample_size, std::size_t attempts)
{
  return "Posterior: a Beta prior of the Monte Carlo estimates of '" + prior_path + "' weighted as " +
         std::to_string(prior_sample_size) + kUpdatedBy + std::to_string(attempts) + kHopAttempts;
}

std::optional<int> learnedAttempts(const std::string& path)
{
  std::ifstream file(path);
  if (!file)
  {
    throw RoadmapError("transitions file '" + path + "': cannot be read");
  }
  std::string line;
  while (std::getline(file, line))
  {
    if (line.rfind("# Posterior:", 0) != 0)
    {
      continue;
    }
    const std::size_t updated = line.rfind(kUpdatedBy);
    const std::size_t end = line.rfind(kHopAttempts);
    if (updated == std::string::npos || end == std::string::npos || end < updated)
    {
      continue;
    }
    const std::size_t begin = updated + sizeof(kUpdatedBy) - 1;
    try
    {
      return std::stoi(line.substr(begin, end - begin));
    }
    catch (const std::exception&)
    {
      continue;
    }
  }
  return std::nullopt;
}

}  // namespace core
}  // namespace uav_mdp_nav
