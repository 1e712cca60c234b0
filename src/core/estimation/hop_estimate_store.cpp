#include "uav_mdp_nav/core/estimation/hop_estimate_store.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "uav_mdp_nav/core/estimation/cache_files.h"
#include "uav_mdp_nav/core/estimation/transition_cache.h"

namespace uav_mdp_nav
{
namespace core
{
namespace
{
constexpr const char* kStoreSchema = "uav_mdp_nav/hop_estimates";
constexpr int kStoreVersion = 1;
}  // namespace

std::uint64_t hopStoreKey(const TransitionEstimatorParams& params, double footprint_radius_m)
{
  StableHash hash;
  hash.addString(estimateModelVersion());
  hash.addString("hop_store");
  hash.addString(estimateKeyJson(params).dump());
  hash.addDouble(footprint_radius_m);
  return hash.value();
}

std::string HopEstimateStore::path() const
{
  return directory_ + "/hops_" + hexKey(store_key_) + ".json";
}

std::unordered_map<std::uint64_t, HopEstimate> HopEstimateStore::load(std::string* warning) const
{
  std::unordered_map<std::uint64_t, HopEstimate> estimates;
  const std::string file_path = path();
  std::ifstream file(file_path);
  if (!file)
  {
    return estimates;
  }
  try
  {
    const nlohmann::json root = nlohmann::json::parse(file);
    if (!root.is_object() || root.value("schema", "") != kStoreSchema || !root.contains("version") ||
        jsonInt(root.at("version"), "field 'version'") != kStoreVersion || root.value("key", "") != hexKey(store_key_))
    {
      throw std::runtime_error("unknown schema, version or key");
    }
    for (const auto& [key, entry] : root.at("hops").items())
    {
      try
      {
        estimates[std::stoull(key, nullptr, 16)] = hopEstimateFromJson(entry);
      }
      catch (const std::exception& e)
      {
        throw std::runtime_error("hops['" + key + "']: " + e.what());
      }
    }
  }
  catch (const std::exception& e)  // parse errors, bad entries: start afresh
  {
    estimates.clear();
    if (warning != nullptr)
    {
      *warning = "hop estimate store '" + file_path + "' is unusable (" + e.what() + "): ignored, recomputing";
    }
  }
  return estimates;
}

void HopEstimateStore::add(const std::unordered_map<std::uint64_t, HopEstimate>& estimates) const
{
  std::unordered_map<std::uint64_t, HopEstimate> all = load(nullptr);
  for (const auto& [key, estimate] : estimates)
  {
    all[key] = estimate;
  }
  std::map<std::string, const HopEstimate*> sorted;  // a stable file for a stable content
  for (const auto& [key, estimate] : all)
  {
    sorted[hexKey(key)] = &estimate;
  }
  nlohmann::json hops = nlohmann::json::object();
  for (const auto& [key, estimate] : sorted)
  {
    hops[key] = hopEstimateToJson(*estimate);
  }
  const nlohmann::json root = {
      {"schema", kStoreSchema}, {"version", kStoreVersion}, {"key", hexKey(store_key_)}, {"hops", hops}};
  std::error_code error;
  std::filesystem::create_directories(directory_, error);
  if (error)
  {
    throw std::runtime_error("cannot create the transition cache directory '" + directory_ + "': " + error.message());
  }
  writeFileAtomically(path(), root.dump() + "\n", "hop estimate store");
}

}  // namespace core
}  // namespace uav_mdp_nav
