#include "uav_mdp_nav/core/estimation/transitions_parts.h"

#include <fstream>
#include <map>
#include <set>
#include <stdexcept>

#include "uav_mdp_nav/core/estimation/phase_continuation.h"
#include "uav_mdp_nav/core/estimation/hop_reach.h"
#include "uav_mdp_nav/core/estimation/cache_files.h"
#include "uav_mdp_nav/core/estimation/transition_cache.h"
#include "uav_mdp_nav/core/roadmap/hop.h"

namespace uav_mdp_nav
{
namespace core
{
namespace
{
constexpr const char* kPartSchema = "uav_mdp_nav/transitions_part";
constexpr int kPartVersion = 1;
constexpr int kMaxPhaseTurnBins = 1000;  // a part's phase tables are allocated with this many bins per state

struct Part
{
  std::string path;
  nlohmann::json identity;
  HopShard shard;
  std::vector<HopEstimate> estimates;
  int phase_turn_bins = 0;  ///< the phase tables' bins; 0: the estimate has none (estimate_phases false)
};

/// The identity's checks that the merge relies on: an object, a string roadmap_key, an object estimator, and the
/// phase tables' bins when estimate_phases. Returns the bins (0: no phase tables).
int checkIdentity(const nlohmann::json& identity)
{
  if (!identity.is_object() || !identity.value("roadmap_key", nlohmann::json()).is_string() ||
      !identity.value("estimator", nlohmann::json()).is_object())
  {
    throw std::runtime_error(
        "field 'identity' must be an object with a string 'roadmap_key' and an object "
        "'estimator'");
  }
  const nlohmann::json& estimator = identity.at("estimator");
  const nlohmann::json estimate_phases = estimator.value("estimate_phases", nlohmann::json(false));
  if (!estimate_phases.is_boolean())
  {
    throw std::runtime_error("field 'identity/estimator/estimate_phases' must be true or false");
  }
  if (!estimate_phases.get<bool>())
  {
    return 0;
  }
  const int bins =
      jsonInt(estimator.value("phase_turn_bins", nlohmann::json()), "field 'identity/estimator/phase_turn_bins'");
  if (bins < 1 || bins > kMaxPhaseTurnBins)
  {
    throw std::runtime_error("field 'identity/estimator/phase_turn_bins' must be in [1, " +
                             std::to_string(kMaxPhaseTurnBins) + "], got " + std::to_string(bins));
  }
  return bins;
}

Part readPart(const std::string& path)
{
  Part part;
  part.path = path;
  std::ifstream file(path);
  if (!file)
  {
    throw std::runtime_error("transitions part '" + path + "': cannot be read");
  }
  try
  {
    const nlohmann::json root = nlohmann::json::parse(file);
    if (!root.is_object() || root.value("schema", "") != kPartSchema || !root.contains("version") ||
        jsonInt(root.at("version"), "field 'version'") != kPartVersion)
    {
      throw std::runtime_error(std::string("not a transitions part (schema ") + kPartSchema + ", version " +
                               std::to_string(kPartVersion) + ")");
    }
    part.identity = root.at("identity");
    part.phase_turn_bins = checkIdentity(part.identity);
    part.shard.index = jsonInt(root.at("shard").at("index"), "field 'shard/index'");
    part.shard.count = jsonInt(root.at("shard").at("count"), "field 'shard/count'");
    const nlohmann::json& hops = root.at("hops");
    for (std::size_t i = 0; i < hops.size(); ++i)
    {
      try
      {
        part.estimates.push_back(hopEstimateFromJson(hops.at(i)));
      }
      catch (const std::exception& e)
      {
        throw std::runtime_error("hops[" + std::to_string(i) + "]: " + e.what());
      }
    }
  }
  catch (const std::exception& e)
  {
    throw std::runtime_error("transitions part '" + path + "': " + e.what());
  }
  return part;
}

/// The first field where two identities differ, "estimator/<field>" for the estimator's (empty: none).
std::string firstDifference(const nlohmann::json& a, const nlohmann::json& b)
{
  for (const char* field : {"model", "map_key", "roadmap_key", "footprint_radius_m", "hop_start"})
  {
    if (a.value(field, nlohmann::json()) != b.value(field, nlohmann::json()))
    {
      return field;
    }
  }
  const nlohmann::json ea = a.value("estimator", nlohmann::json::object());
  const nlohmann::json eb = b.value("estimator", nlohmann::json::object());
  std::map<std::string, int> keys;
  for (const auto& [key, value] : ea.items())
  {
    keys[key] = 0;
  }
  for (const auto& [key, value] : eb.items())
  {
    keys[key] = 0;
  }
  for (const auto& [key, unused] : keys)
  {
    if (ea.value(key, nlohmann::json()) != eb.value(key, nlohmann::json()))
    {
      return "estimator/" + key;
    }
  }
  return a == b ? std::string() : std::string("identity");
}
}  // namespace

nlohmann::json transitionsPartIdentity(const std::string& map_yaml_bytes, const OccupancyMap& map,
                                       const Roadmap& roadmap, const TransitionEstimatorParams& params,
                                       double footprint_radius_m, const std::optional<HopStartMeasurement>& hop_start)
{
  return {{"model", estimateModelVersion()},
          {"map_key", hexKey(mapContentKey(map_yaml_bytes, map))},
          {"roadmap_key", hexKey(roadmapKey(roadmap))},
          {"estimator", estimateKeyJson(params)},
          {"footprint_radius_m", footprint_radius_m},
          {"hop_start", hop_start ? hopStartToJson(*hop_start) : nlohmann::json(nullptr)}};
}

void saveTransitionsPart(const std::string& path, const nlohmann::json& identity, const HopShard& shard,
                         const std::vector<HopEstimate>& estimates)
{
  nlohmann::json hops = nlohmann::json::array();
  for (const HopEstimate& estimate : estimates)
  {
    hops.push_back(hopEstimateToJson(estimate));
  }
  const nlohmann::json root = {{"schema", kPartSchema},
                               {"version", kPartVersion},
                               {"identity", identity},
                               {"shard", {{"index", shard.index}, {"count", shard.count}}},
                               {"hops", hops}};
  std::ofstream file(path);
  file << root.dump() << "\n";
  if (!file)
  {
    throw std::runtime_error("transitions part '" + path + "': cannot be written");
  }
}

MergedTransitions mergeTransitionsParts(const std::vector<std::string>& paths, const Roadmap& roadmap)
{
  if (paths.empty())
  {
    throw std::runtime_error("no transitions parts to merge");
  }
  std::vector<Part> parts;
  for (const std::string& path : paths)
  {
    parts.push_back(readPart(path));
  }
  const Part& first = parts.front();
  if (first.identity.value("roadmap_key", "") != hexKey(roadmapKey(roadmap)))
  {
    throw std::runtime_error("transitions part '" + first.path + "': estimated on another roadmap (roadmap_key " +
                             first.identity.value("roadmap_key", "?") + ", the roadmap given has " +
                             hexKey(roadmapKey(roadmap)) + ")");
  }
  const int count = first.shard.count;
  if (count < 1)
  {
    throw std::runtime_error("transitions part '" + first.path + "': shard count " + std::to_string(count) +
                             " must be at least 1");
  }
  if (static_cast<std::size_t>(count) > parts.size())
  {
    // Every shard 0 .. count-1 must be given; name the first one missing without allocating count slots (a part's
    // count is read from the file: it may be huge). It is at most parts.size().
    std::set<int> given;
    for (const Part& part : parts)
    {
      given.insert(part.shard.index);
    }
    int missing = 0;
    while (given.count(missing) != 0)
    {
      ++missing;
    }
    throw std::runtime_error("transitions part '" + first.path + "': shard " + std::to_string(missing) + "/" +
                             std::to_string(count) + " is missing from the parts to merge (" +
                             std::to_string(parts.size()) + " parts given)");
  }
  std::vector<const Part*> by_index(static_cast<std::size_t>(std::max(count, 0)), nullptr);
  for (const Part& part : parts)
  {
    const std::string difference = firstDifference(first.identity, part.identity);
    if (!difference.empty())
    {
      const nlohmann::json a = difference.rfind("estimator/", 0) == 0
                                   ? first.identity["estimator"].value(difference.substr(10), nlohmann::json())
                                   : first.identity.value(difference, nlohmann::json());
      const nlohmann::json b = difference.rfind("estimator/", 0) == 0
                                   ? part.identity["estimator"].value(difference.substr(10), nlohmann::json())
                                   : part.identity.value(difference, nlohmann::json());
      throw std::runtime_error("transitions part '" + part.path + "': field '" + difference + "' is " + b.dump() +
                               ", in '" + first.path + "' it is " + a.dump() + ": the parts are not of one estimate");
    }
    if (part.shard.count != count || part.shard.index < 0 || part.shard.index >= count)
    {
      throw std::runtime_error("transitions part '" + part.path + "': shard " + std::to_string(part.shard.index) + "/" +
                               std::to_string(part.shard.count) + " does not belong to the " + std::to_string(count) +
                               " shards of '" + first.path + "'");
    }
    if (by_index[part.shard.index] != nullptr)
    {
      throw std::runtime_error("transitions part '" + part.path + "': shard " + std::to_string(part.shard.index) +
                               " is also given as '" + by_index[part.shard.index]->path + "'");
    }
    by_index[part.shard.index] = &part;
  }
  for (int index = 0; index < count; ++index)
  {
    if (by_index[index] == nullptr)
    {
      throw std::runtime_error("transitions part '" + first.path + "': shard " + std::to_string(index) + "/" +
                               std::to_string(count) + " is missing from the parts to merge");
    }
  }
  std::map<std::pair<int, int>, const HopEstimate*> by_hop;
  std::map<std::pair<int, int>, const Part*> part_of_hop;
  for (const Part& part : parts)
  {
    for (const HopEstimate& estimate : part.estimates)
    {
      by_hop[{estimate.from, estimate.to}] = &estimate;
      part_of_hop[{estimate.from, estimate.to}] = &part;
    }
  }
  MergedTransitions merged;
  for (const Hop& hop : directedHops(roadmap))
  {
    const auto found = by_hop.find({hop.from, hop.to});
    if (found == by_hop.end())
    {
      throw std::runtime_error("transitions part '" + by_index[hopShard(hop.from, hop.to, count)]->path +
                               "': has no estimate of hop (" + std::to_string(hop.from) + " -> " +
                               std::to_string(hop.to) + ")");
    }
    merged.estimates.push_back(*found->second);
  }
  if (by_hop.size() != merged.estimates.size())
  {
    for (const Hop& hop : directedHops(roadmap))
    {
      part_of_hop.erase({hop.from, hop.to});
    }
    const auto& [extra_hop, part] = *part_of_hop.begin();
    throw std::runtime_error("transitions part '" + part->path + "': holds hop (" + std::to_string(extra_hop.first) +
                             " -> " + std::to_string(extra_hop.second) + "), which the roadmap does not have");
  }
  if (first.phase_turn_bins > 0)
  {
    // Only phases flown on from the hops' arrivals are sharded (estimateRoadmap refuses the others).
    merged.phase_risks = phaseRisksFromHops(merged.estimates, first.phase_turn_bins);
  }
  return merged;
}

}  // namespace core
}  // namespace uav_mdp_nav
