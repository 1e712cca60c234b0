#include "uav_mdp_nav/core/estimation/roadmap_transitions_file.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <system_error>

#include <yaml-cpp/yaml.h>

#include "uav_mdp_nav/core/estimation/transition_cache.h"

namespace uav_mdp_nav
{
namespace core
{
namespace
{
/// Shortest round-trip text of a double, with YAML's spellings for the non-finite ones.
std::string yamlDouble(double value)
{
  if (std::isnan(value))
  {
    return ".nan";
  }
  if (std::isinf(value))
  {
    return value > 0 ? ".inf" : "-.inf";
  }
  char buffer[64];
  const auto end = std::to_chars(buffer, buffer + sizeof(buffer), value).ptr;
  return std::string(buffer, end);
}

template <typename T>
T field(const YAML::Node& entry, const char* name, const std::string& where)
{
  if (!entry[name])
  {
    throw RoadmapError(where + ": missing field '" + name + "'");
  }
  try
  {
    return entry[name].as<T>();
  }
  catch (const YAML::Exception&)
  {
    throw RoadmapError(where + ": field '" + name + "' has the wrong type");
  }
}
/// A YAML node as JSON (scalars as numbers where they parse as one), for the JSON readers of transition_cache.h.
nlohmann::json yamlToJson(const YAML::Node& node)
{
  if (node.IsSequence())
  {
    nlohmann::json list = nlohmann::json::array();
    for (const YAML::Node& item : node)
    {
      list.push_back(yamlToJson(item));
    }
    return list;
  }
  if (node.IsMap())
  {
    nlohmann::json object = nlohmann::json::object();
    for (auto it = node.begin(); it != node.end(); ++it)
    {
      object[it->first.as<std::string>()] = yamlToJson(it->second);
    }
    return object;
  }
  if (node.IsNull())
  {
    return nullptr;
  }
  const std::string text = node.as<std::string>();
  long integer = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), integer);
  if (error == std::errc() && end == text.data() + text.size())
  {
    return integer;
  }
  try
  {
    return node.as<double>();
  }
  catch (const YAML::Exception&)
  {
    return text;
  }
}
}  // namespace

void saveRoadmapWithTransitions(const std::string& path, const Roadmap& roadmap,
                                const std::vector<HopEstimate>& estimates, const PhaseRisks& phase_risks)
{
  roadmap.save(path);
  std::ofstream file(path, std::ios::app);
  file << "# Monte Carlo transition statistics (Algorithm 1), one entry per directed hop.\n";
  file << "transitions:\n";
  for (const HopEstimate& e : estimates)
  {
    file << "  - {from: " << e.from << ", to: " << e.to << ", probability: " << yamlDouble(e.probability)
         << ", samples: " << e.samples << ", ci95: [" << yamlDouble(e.ci95_low) << ", " << yamlDouble(e.ci95_high)
         << "], mean_time_s: " << yamlDouble(e.mean_time_s) << ", nominal_time_s: " << yamlDouble(e.nominal_time_s)
         << ", successes: " << e.successes << ", collisions: " << e.collisions << ", misses: " << e.misses
         << ", lost_localization: " << e.lost_localization << ", timeouts: " << e.timeouts << ", reattached: [";
    for (std::size_t k = 0; k < e.reattached.size(); ++k)
    {
      file << (k > 0 ? ", " : "") << "[" << e.reattached[k].state << ", " << e.reattached[k].count << "]";
    }
    file << "]}\n";
  }
  if (!phase_risks.turn.empty() || !phase_risks.final_align.empty())
  {
    // JSON is YAML: the cache's format of the tables (transition_cache.h), mean_time_s null when none succeeded.
    file << "# Phase risks (turn in place per state and |turn| bin; final alignment and settle at the goal).\n";
    file << "phase_risks: " << phaseRisksToJson(phase_risks).dump() << "\n";
  }
  if (!file)
  {
    throw RoadmapError("roadmap '" + path + "': cannot be written");
  }
}

std::vector<HopEstimate> loadRoadmapTransitions(const std::string& path, PhaseRisks* phase_risks)
{
  const std::string file = "roadmap '" + path + "'";
  YAML::Node root;
  try
  {
    root = YAML::LoadFile(path);
  }
  catch (const YAML::Exception& e)
  {
    throw RoadmapError(file + ": cannot be read: " + e.what());
  }
  if (!root.IsMap() || !root["transitions"] || !root["transitions"].IsSequence())
  {
    throw RoadmapError(file + ": missing list 'transitions'");
  }
  std::vector<HopEstimate> estimates;
  std::size_t i = 0;
  for (auto it = root["transitions"].begin(); it != root["transitions"].end(); ++it, ++i)
  {
    const std::string where = file + ": transitions[" + std::to_string(i) + "]";
    if (!it->IsMap())
    {
      throw RoadmapError(where + ": must be a mapping {from, to, probability, samples, ci95, ...}");
    }
    HopEstimate e;
    e.from = field<int>(*it, "from", where);
    e.to = field<int>(*it, "to", where);
    e.probability = field<double>(*it, "probability", where);
    e.samples = field<int>(*it, "samples", where);
    const auto ci = field<std::vector<double>>(*it, "ci95", where);
    if (ci.size() != 2)
    {
      throw RoadmapError(where + ": field 'ci95' must be [low, high]");
    }
    e.ci95_low = ci[0];
    e.ci95_high = ci[1];
    e.mean_time_s = field<double>(*it, "mean_time_s", where);
    e.nominal_time_s = field<double>(*it, "nominal_time_s", where);
    if ((*it)["successes"])
    {
      e.successes = field<int>(*it, "successes", where);
      e.collisions = field<int>(*it, "collisions", where);
      e.misses = field<int>(*it, "misses", where);
      e.lost_localization = field<int>(*it, "lost_localization", where);
      e.timeouts = field<int>(*it, "timeouts", where);
      for (const auto& pair : field<std::vector<std::vector<int>>>(*it, "reattached", where))
      {
        if (pair.size() != 2)
        {
          throw RoadmapError(where + ": field 'reattached' must hold [state, count] pairs");
        }
        e.reattached.push_back({pair[0], pair[1]});
      }
      if (e.successes + e.collisions + e.misses + e.lost_localization + e.timeouts != e.samples)
      {
        throw RoadmapError(where + ": the outcome counts do not sum to 'samples'");
      }
    }
    else
    {
      e.successes = static_cast<int>(std::lround(e.probability * e.samples));
    }
    estimates.push_back(e);
  }
  if (phase_risks != nullptr)
  {
    *phase_risks = PhaseRisks{};
    if (root["phase_risks"])
    {
      try
      {
        *phase_risks = phaseRisksFromJson(yamlToJson(root["phase_risks"]));
      }
      catch (const std::exception& e)
      {
        throw RoadmapError(file + ": phase_risks: " + e.what());
      }
    }
  }
  return estimates;
}

}  // namespace core
}  // namespace uav_mdp_nav
