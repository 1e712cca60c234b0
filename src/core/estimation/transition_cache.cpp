#include "uav_mdp_nav/core/estimation/transition_cache.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <unistd.h>

#include "uav_mdp_nav/core/estimation/cache_files.h"
#include "uav_mdp_nav/core/estimation/rollout_lanes.h"
#include "uav_mdp_nav/core/map/map_fingerprint.h"

namespace uav_mdp_nav
{
namespace core
{
namespace
{
// Bump when the meaning of an estimate changes (the manoeuvre, the rollout, the success test), so that old
// entries miss instead of being reused.
constexpr const char* kEstimateModelVersion =
    "uav_mdp_nav/transition_estimate/8 (turn-then-switching, OU belief, nominal time >= dt; declared fields as JSON; "
    "supervised outcomes and phase risks; range-squared detector noise; belief-anchored hop start; phases flown on "
    "from the hops' arrivals; per-hop keys)";
constexpr const char* kCacheSchema = "uav_mdp_nav/transition_cache";
constexpr int kCacheVersion = 1;

nlohmann::json finiteOrNull(double value)
{
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

template <typename T>
T requireField(const nlohmann::json& json, const char* field)
{
  if (!json.is_object() || !json.contains(field))
  {
    throw std::runtime_error(std::string("missing field '") + field + "'");
  }
  try
  {
    return json.at(field).get<T>();
  }
  catch (const nlohmann::json::exception&)
  {
    throw std::runtime_error(std::string("field '") + field + "' has the wrong type");
  }
}

template <>
int requireField<int>(const nlohmann::json& json, const char* field)
{
  if (!json.is_object() || !json.contains(field))
  {
    throw std::runtime_error(std::string("missing field '") + field + "'");
  }
  return jsonInt(json.at(field), std::string("field '") + field + "'");
}

double numberOr(const nlohmann::json& json, const char* field, double when_null)
{
  if (json.contains(field) && json.at(field).is_null())
  {
    return when_null;
  }
  return requireField<double>(json, field);
}
/// The marker map's content, in file order (the order observations are drawn in).
nlohmann::json markersJson(const MarkerMap* markers)
{
  if (markers == nullptr)
  {
    return nullptr;  // invalid anyway: estimateRoadmap refuses it before hashing
  }
  nlohmann::json list = nlohmann::json::array();
  for (const MarkerPose& m : markers->markers())
  {
    list.push_back({m.id, m.x, m.y, m.yaw, m.size_m, m.z ? nlohmann::json(*m.z) : nlohmann::json(nullptr)});
  }
  return {{"dictionary", markers->dictionaryName()}, {"markers", list}};
}

/// Erases the keys of `json` that start with `prefix`.
void eraseKeysStartingWith(nlohmann::json* json, const std::string& prefix)
{
  for (auto it = json->begin(); it != json->end();)
  {
    it = it.key().rfind(prefix, 0) == 0 ? json->erase(it) : std::next(it);
  }
}
}  // namespace

std::string readFileBytes(const std::string& path)
{
  std::ifstream file(path, std::ios::binary);
  if (!file)
  {
    throw std::runtime_error("cannot read '" + path + "'");
  }
  std::ostringstream bytes;
  bytes << file.rdbuf();
  return bytes.str();
}

std::string hexKey(std::uint64_t key)
{
  std::ostringstream text;
  text << std::hex << std::setw(16) << std::setfill('0') << key;
  return text.str();
}

int jsonInt(const nlohmann::json& value, const std::string& what)
{
  const bool in_range = value.is_number_unsigned()
                            ? value.get<std::uint64_t>() <= static_cast<std::uint64_t>(std::numeric_limits<int>::max())
                            : value.is_number_integer() &&
                                  value.get<std::int64_t>() >= std::numeric_limits<int>::min() &&
                                  value.get<std::int64_t>() <= std::numeric_limits<int>::max();
  if (!in_range)
  {
    throw std::runtime_error(what + " must be an integer within int, got " + value.dump());
  }
  return static_cast<int>(value.get<std::int64_t>());
}

void writeFileAtomically(const std::string& path, const std::string& text, const std::string& what)
{
  // Unique per process and call: two writers of the same path must not share a temporary file.
  std::ostringstream temporary;
  temporary << path << ".tmp." << std::hex << reinterpret_cast<std::uintptr_t>(&text) << "." << ::getpid();
  {
    std::ofstream file(temporary.str());
    file << text;
    if (!file)
    {
      throw std::runtime_error("cannot write the " + what + " '" + temporary.str() + "'");
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary.str(), path, error);
  if (error)
  {
    std::filesystem::remove(temporary.str(), error);
    throw std::runtime_error("cannot write the " + what + " '" + path + "'");
  }
}

nlohmann::json estimateKeyJson(const TransitionEstimatorParams& params)
{
  nlohmann::json json = estimateFieldsJson(params);
  // Fields that a setting makes unused do not split the cache.
  if (!params.adaptive)
  {
    json.erase("adaptive_ci_width");
    json.erase("adaptive_batch");
  }
  // Only gauss_markov reads the belief-error model; exact flies as gauss_markov with the error off.
  const EstimationErrorParams error =
      params.belief_model == BeliefModel::GaussMarkov ? params.estimation_error : EstimationErrorParams{};
  json["belief_position_std_m"] = error.position_std_m;
  json["belief_heading_std_rad"] = error.heading_std_rad;
  json["belief_correlation_time_s"] = error.enabled() ? error.correlation_time_s : 0.0;
  if (params.belief_model == BeliefModel::Exact)
  {
    json["belief_model"] = toString(BeliefModel::GaussMarkov);
  }
  // The lanes fly the gauss_markov and exact rollouts: their SIMD target is part of what the estimate depends on.
  if (params.belief_model == BeliefModel::Ekf)
  {
    json.erase("simd_lanes");
  }
  else if (params.simd_lanes)
  {
    json["simd_target"] = laneSimdTarget();
  }
  if (params.belief_model != BeliefModel::Ekf)
  {
    for (const char* prefix : {"ekf_", "ekf/", "detector/"})
    {
      eraseKeysStartingWith(&json, prefix);
    }
  }
  else
  {
    if (params.ekf_rollout.hop_start != HopStartMode::Measured)
    {
      eraseKeysStartingWith(&json, "ekf_hop_start_pilot_");
    }
    json["ekf_markers"] = markersJson(params.ekf_rollout.markers.get());
    // The camera's mount moves every observation; at base_link (the default) it leaves the key as it was.
    const Pose2D& camera = params.ekf_rollout.filter.ekf.camera_in_base;
    if (!observation::cameraAtBase(camera))
    {
      json["ekf_camera_in_base"] = {camera.x, camera.y, camera.theta};
    }
  }
  if (!params.supervision.estimate_phases)
  {
    eraseKeysStartingWith(&json, "phase_");
  }
  // The supervisor's settings the rollouts fly by (RolloutSupervisionParams::supervisor, not declared there).
  const MissionSupervisorParams& supervisor = params.supervision.supervisor;
  json["supervisor"] = {{"max_position_std_m", supervisor.max_position_std_m},
                        {"localization_recovery_timeout_s", supervisor.localization_recovery_timeout_s},
                        {"final_settle_s", supervisor.final_settle_s},
                        {"attach_radius_m", supervisor.follower.attach_radius_m},
                        {"hop_time_factor", supervisor.follower.hop_time_factor},
                        {"min_hop_timeout_s", supervisor.follower.min_hop_timeout_s}};
  return json;
}

const char* estimateModelVersion()
{
  return kEstimateModelVersion;
}

std::uint64_t mapContentKey(const std::string& map_yaml_bytes, const OccupancyMap& map)
{
  StableHash hash;
  hash.addString("map");
  hash.addString(map_yaml_bytes);
  addMapCells(map, &hash);
  return hash.value();
}

std::uint64_t roadmapKey(const Roadmap& roadmap)
{
  StableHash hash;
  hash.addString("roadmap");
  std::vector<RoadmapNode> nodes = roadmap.nodes();
  std::sort(nodes.begin(), nodes.end(), [](const RoadmapNode& a, const RoadmapNode& b) { return a.id < b.id; });
  hash.addInt(static_cast<std::int64_t>(nodes.size()));
  for (const RoadmapNode& node : nodes)
  {
    hash.addInt(node.id);
    hash.addDouble(node.x);
    hash.addDouble(node.y);
  }
  std::vector<std::pair<int, int>> edges;
  for (const RoadmapEdge& edge : roadmap.edges())
  {
    edges.emplace_back(std::min(edge.from, edge.to), std::max(edge.from, edge.to));
  }
  std::sort(edges.begin(), edges.end());
  hash.addInt(static_cast<std::int64_t>(edges.size()));
  for (const auto& [a, b] : edges)
  {
    hash.addInt(a);
    hash.addInt(b);
  }
  return hash.value();
}

std::uint64_t transitionCacheKey(const std::string& map_yaml_bytes, const OccupancyMap& map, const Roadmap& roadmap,
                                 const TransitionEstimatorParams& params, double footprint_radius_m)
{
  StableHash hash;
  hash.addString(kEstimateModelVersion);
  hash.addInt(static_cast<std::int64_t>(mapContentKey(map_yaml_bytes, map)));
  hash.addInt(static_cast<std::int64_t>(roadmapKey(roadmap)));
  hash.addString("estimator");
  hash.addString(estimateKeyJson(params).dump());
  hash.addDouble(footprint_radius_m);
  return hash.value();
}

std::string defaultTransitionCacheDir()
{
  if (const char* ros_home = std::getenv("ROS_HOME"); ros_home != nullptr && *ros_home != '\0')
  {
    return std::string(ros_home) + "/uav_mdp_nav/transition_cache";
  }
  const char* home = std::getenv("HOME");
  return std::string(home != nullptr && *home != '\0' ? home : ".") + "/.cache/uav_mdp_nav/transition_cache";
}

namespace
{
nlohmann::json phaseCellToJson(const PhaseRiskCell& c)
{
  return {{"samples", c.samples},       {"successes", c.successes},
          {"collisions", c.collisions}, {"lost_localization", c.lost_localization},
          {"timeouts", c.timeouts},     {"mean_time_s", finiteOrNull(c.mean_time_s)}};
}

/// Throws std::runtime_error (prefixed by `where`) on a missing field or counts that do not add up.
PhaseRiskCell phaseCellFromJson(const nlohmann::json& c, const std::string& where)
{
  PhaseRiskCell cell;
  cell.samples = requireField<int>(c, "samples");
  cell.successes = requireField<int>(c, "successes");
  cell.collisions = requireField<int>(c, "collisions");
  cell.lost_localization = requireField<int>(c, "lost_localization");
  cell.timeouts = requireField<int>(c, "timeouts");
  cell.mean_time_s = numberOr(c, "mean_time_s", std::nan(""));
  // Summed in 64 bits: four counts within int may overflow it.
  if (cell.samples < 0 ||
      std::int64_t{cell.successes} + cell.collisions + cell.lost_localization + cell.timeouts != cell.samples)
  {
    throw std::runtime_error(where + ": inconsistent counts");
  }
  return cell;
}

nlohmann::json phaseCellsToJson(const std::vector<PhaseRiskCell>& cells)
{
  nlohmann::json list = nlohmann::json::array();
  for (const PhaseRiskCell& c : cells)
  {
    list.push_back(phaseCellToJson(c));
  }
  return list;
}

std::vector<PhaseRiskCell> phaseCellsFromJson(const nlohmann::json& json, const char* field)
{
  std::vector<PhaseRiskCell> cells;
  if (!json.contains(field))
  {
    return cells;
  }
  const nlohmann::json& list = json.at(field);
  if (!list.is_array())
  {
    throw std::runtime_error(std::string("field '") + field + "' must be a list of cells");
  }
  for (std::size_t bin = 0; bin < list.size(); ++bin)
  {
    cells.push_back(phaseCellFromJson(list.at(bin), std::string(field) + "[" + std::to_string(bin) + "]"));
  }
  return cells;
}
}  // namespace

nlohmann::json hopEstimateToJson(const HopEstimate& estimate)
{
  nlohmann::json reattached = nlohmann::json::array();
  for (const ReattachCount& r : estimate.reattached)
  {
    reattached.push_back({r.state, r.count});
  }
  nlohmann::json json = {{"from", estimate.from},
                         {"to", estimate.to},
                         {"probability", estimate.probability},
                         {"samples", estimate.samples},
                         {"successes", estimate.successes},
                         {"collisions", estimate.collisions},
                         {"misses", estimate.misses},
                         {"lost_localization", estimate.lost_localization},
                         {"timeouts", estimate.timeouts},
                         {"reattached", reattached},
                         {"ci95", {estimate.ci95_low, estimate.ci95_high}},
                         {"mean_time_s", finiteOrNull(estimate.mean_time_s)},
                         {"nominal_time_s", finiteOrNull(estimate.nominal_time_s)}};
  // The phases flown on from the hop's arrivals, when flown: what phaseRisksFromHops sums.
  if (!estimate.turn_after.empty())
  {
    json["turn_after"] = phaseCellsToJson(estimate.turn_after);
  }
  if (!estimate.final_align_after.empty())
  {
    json["final_align_after"] = phaseCellsToJson(estimate.final_align_after);
  }
  return json;
}

namespace
{
/// An optional count (0 when absent: estimates written without it).
int countOr0(const nlohmann::json& json, const char* field)
{
  return json.contains(field) ? requireField<int>(json, field) : 0;
}

nlohmann::json phaseTableToJson(const PhaseRiskTable& table)
{
  nlohmann::json states = nlohmann::json::array();
  for (const auto& [state, row] : table.cells())
  {
    states.push_back({{"state", state}, {"cells", phaseCellsToJson(row)}});
  }
  return {{"bins", table.bins()}, {"states", states}};
}

PhaseRiskTable phaseTableFromJson(const nlohmann::json& json)
{
  const int bins = requireField<int>(json, "bins");
  if (bins < 1)
  {
    throw std::runtime_error("field 'bins' must be >= 1");
  }
  PhaseRiskTable table(bins);
  for (const nlohmann::json& entry : json.at("states"))
  {
    const int state = requireField<int>(entry, "state");
    const nlohmann::json& cells = entry.at("cells");
    if (!cells.is_array() || static_cast<int>(cells.size()) != bins)
    {
      throw std::runtime_error("state " + std::to_string(state) + ": 'cells' must hold " + std::to_string(bins) +
                               " cells");
    }
    for (int bin = 0; bin < bins; ++bin)
    {
      table.set(state, bin,
                phaseCellFromJson(cells.at(bin), "state " + std::to_string(state) + " bin " + std::to_string(bin)));
    }
  }
  return table;
}
}  // namespace

nlohmann::json phaseRisksToJson(const PhaseRisks& risks)
{
  nlohmann::json json = {{"turn", phaseTableToJson(risks.turn)}, {"final_align", phaseTableToJson(risks.final_align)}};
  for (const auto& [name, by_origin] : {std::pair{"turn_by_origin", &risks.turn_by_origin},
                                        std::pair{"final_align_by_origin", &risks.final_align_by_origin}})
  {
    if (!by_origin->empty())
    {
      nlohmann::json origins = nlohmann::json::array();
      for (const auto& [from, table] : *by_origin)
      {
        origins.push_back({{"from", from}, {"table", phaseTableToJson(table)}});
      }
      json[name] = origins;
    }
  }
  return json;
}

PhaseRisks phaseRisksFromJson(const nlohmann::json& json)
{
  PhaseRisks risks;
  for (const auto& [name, table] : {std::pair<const char*, PhaseRiskTable*>{"turn", &risks.turn},
                                    std::pair<const char*, PhaseRiskTable*>{"final_align", &risks.final_align}})
  {
    if (!json.is_object() || !json.contains(name))
    {
      throw std::runtime_error(std::string("missing field '") + name + "'");
    }
    try
    {
      *table = phaseTableFromJson(json.at(name));
    }
    catch (const nlohmann::json::exception& e)
    {
      throw std::runtime_error(std::string(name) + ": " + e.what());
    }
    catch (const std::runtime_error& e)
    {
      throw std::runtime_error(std::string(name) + ": " + e.what());
    }
  }
  // Optional: only estimates that flew the phases on from the hops' arrivals have them.
  for (const auto& [name, by_origin] : {std::pair{"turn_by_origin", &risks.turn_by_origin},
                                        std::pair{"final_align_by_origin", &risks.final_align_by_origin}})
  {
    if (!json.contains(name))
    {
      continue;
    }
    try
    {
      for (const nlohmann::json& origin : json.at(name))
      {
        by_origin->emplace(requireField<int>(origin, "from"), phaseTableFromJson(origin.at("table")));
      }
    }
    catch (const nlohmann::json::exception& e)
    {
      throw std::runtime_error(std::string(name) + ": " + e.what());
    }
    catch (const std::runtime_error& e)
    {
      throw std::runtime_error(std::string(name) + ": " + e.what());
    }
  }
  return risks;
}

HopEstimate hopEstimateFromJson(const nlohmann::json& json)
{
  HopEstimate estimate;
  estimate.from = requireField<int>(json, "from");
  estimate.to = requireField<int>(json, "to");
  estimate.probability = requireField<double>(json, "probability");
  estimate.samples = requireField<int>(json, "samples");
  estimate.successes = requireField<int>(json, "successes");
  estimate.collisions = requireField<int>(json, "collisions");
  estimate.misses = requireField<int>(json, "misses");
  estimate.lost_localization = countOr0(json, "lost_localization");
  estimate.timeouts = countOr0(json, "timeouts");
  std::int64_t reattached = 0;  // 64 bits: the counts of many pairs may overflow int
  if (json.contains("reattached"))
  {
    for (const nlohmann::json& pair : json.at("reattached"))
    {
      if (!pair.is_array() || pair.size() != 2)
      {
        throw std::runtime_error("field 'reattached' must hold [state, count] pairs");
      }
      estimate.reattached.push_back(
          {jsonInt(pair[0], "field 'reattached': a state"), jsonInt(pair[1], "field 'reattached': a count")});
      reattached += estimate.reattached.back().count;
    }
  }
  const auto ci = requireField<std::vector<double>>(json, "ci95");
  if (ci.size() != 2)
  {
    throw std::runtime_error("field 'ci95' must be [low, high]");
  }
  estimate.ci95_low = ci[0];
  estimate.ci95_high = ci[1];
  estimate.mean_time_s = numberOr(json, "mean_time_s", std::nan(""));
  estimate.nominal_time_s = numberOr(json, "nominal_time_s", std::numeric_limits<double>::infinity());
  estimate.turn_after = phaseCellsFromJson(json, "turn_after");
  estimate.final_align_after = phaseCellsFromJson(json, "final_align_after");
  if (estimate.samples < 1 ||
      std::int64_t{estimate.successes} + estimate.collisions + estimate.misses + estimate.lost_localization +
              estimate.timeouts !=
          estimate.samples ||
      reattached > estimate.misses || !(estimate.probability >= 0.0 && estimate.probability <= 1.0) ||
      std::abs(estimate.probability - static_cast<double>(estimate.successes) / estimate.samples) > 1e-12)
  {
    throw std::runtime_error("inconsistent counts or probability");
  }
  return estimate;
}

std::string TransitionCache::pathFor(std::uint64_t key) const
{
  return directory_ + "/transitions_" + hexKey(key) + ".json";
}

bool TransitionCache::load(std::uint64_t key, const std::vector<Hop>& hops, std::vector<HopEstimate>* estimates,
                           std::string* warning, nlohmann::json* extra) const
{
  const std::string path = pathFor(key);
  std::ifstream file(path);
  if (!file)
  {
    return false;
  }
  try
  {
    const nlohmann::json root = nlohmann::json::parse(file);
    if (requireField<std::string>(root, "schema") != kCacheSchema ||
        requireField<int>(root, "version") != kCacheVersion)
    {
      throw std::runtime_error("unknown schema or version");
    }
    if (requireField<std::string>(root, "key") != hexKey(key))
    {
      throw std::runtime_error("the key inside does not match the file name");
    }
    std::map<std::pair<int, int>, HopEstimate> by_hop;
    const nlohmann::json& list = root.at("hops");
    for (std::size_t i = 0; i < list.size(); ++i)
    {
      try
      {
        const HopEstimate estimate = hopEstimateFromJson(list.at(i));
        by_hop[{estimate.from, estimate.to}] = estimate;
      }
      catch (const std::exception& e)
      {
        throw std::runtime_error("hops[" + std::to_string(i) + "]: " + e.what());
      }
    }
    if (by_hop.size() != hops.size())
    {
      throw std::runtime_error("holds " + std::to_string(by_hop.size()) + " hops, expected " +
                               std::to_string(hops.size()));
    }
    std::vector<HopEstimate> matched;
    matched.reserve(hops.size());
    for (const Hop& hop : hops)
    {
      const auto it = by_hop.find({hop.from, hop.to});
      if (it == by_hop.end())
      {
        throw std::runtime_error("has no entry for hop (" + std::to_string(hop.from) + " -> " + std::to_string(hop.to) +
                                 ")");
      }
      matched.push_back(it->second);
    }
    *estimates = std::move(matched);
    if (extra != nullptr)
    {
      *extra = root.contains("extra") ? root.at("extra") : nlohmann::json(nullptr);
    }
    return true;
  }
  catch (const std::exception& e)  // parse errors, missing fields, wrong types: ignore the entry
  {
    if (warning != nullptr)
    {
      *warning = "transition cache file '" + path + "' is unusable (" + e.what() + "): ignored, recomputing";
    }
    return false;
  }
}

void TransitionCache::store(std::uint64_t key, const std::vector<HopEstimate>& estimates,
                            const nlohmann::json& extra) const
{
  std::error_code error;
  std::filesystem::create_directories(directory_, error);
  if (error)
  {
    throw std::runtime_error("cannot create the transition cache directory '" + directory_ + "': " + error.message());
  }
  nlohmann::json hops = nlohmann::json::array();
  for (const HopEstimate& estimate : estimates)
  {
    hops.push_back(hopEstimateToJson(estimate));
  }
  nlohmann::json root = {{"schema", kCacheSchema}, {"version", kCacheVersion}, {"key", hexKey(key)}, {"hops", hops}};
  if (!extra.is_null())
  {
    root["extra"] = extra;
  }
  writeFileAtomically(pathFor(key), root.dump(1) + "\n", "transition cache file");
}

}  // namespace core
}  // namespace uav_mdp_nav
