// Fuzz target: the transition cache's files, as the planner reads them before estimating: a whole-estimate entry
// (TransitionCache::load, transitions_<key>.json, matched to the mini roadmap's hops) and the per-hop store
// (HopEstimateStore::load, hops_<key>.json). Both take an unusable file as a miss with a warning naming it; a throw
// must name the file too.
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_input_file.h"
#include "uav_mdp_nav/core/estimation/hop_estimate_store.h"
#include "uav_mdp_nav/core/estimation/transition_cache.h"
#include "uav_mdp_nav/core/roadmap/hop.h"

namespace
{
const std::vector<uav_mdp_nav::core::Hop>& miniRoadmapHops()
{
  static const std::vector<uav_mdp_nav::core::Hop> hops =
      uav_mdp_nav::core::directedHops(uav_mdp_nav::core::Roadmap::load(UAV_FUZZ_SEEDS_DIR "/mini_roadmap.yaml"));
  return hops;
}

void expectWarningNamesTheFile(const std::string& warning, const std::string& path)
{
  if (!warning.empty() && warning.find(path) == std::string::npos)
  {
    std::fprintf(stderr, "fuzz: the warning does not name the file %s: %s\n", path.c_str(), warning.c_str());
    std::abort();
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  using namespace uav_mdp_nav;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::uint64_t key = fuzz::claimedCacheKey(text);
  const std::string directory = fuzz::scratchDirectory().string();

  const core::TransitionCache cache(directory);
  const std::string entry = fuzz::writeInput(std::filesystem::path(cache.pathFor(key)).filename().string(), text);
  fuzz::expectReturnsOrNamesTheFile(entry,
                                    [&]
                                    {
                                      std::vector<core::HopEstimate> estimates;
                                      std::string warning;
                                      nlohmann::json extra;
                                      const bool hit = cache.load(key, miniRoadmapHops(), &estimates, &warning, &extra);
                                      expectWarningNamesTheFile(warning, entry);
                                      if (hit && estimates.size() != miniRoadmapHops().size())
                                      {
                                        std::fprintf(stderr, "fuzz: a cache hit with %zu of %zu hops\n",
                                                     estimates.size(), miniRoadmapHops().size());
                                        std::abort();
                                      }
                                    });
  std::filesystem::remove(entry);

  const core::HopEstimateStore store(directory, key);
  const std::string hops = fuzz::writeInput(std::filesystem::path(store.path()).filename().string(), text);
  fuzz::expectReturnsOrNamesTheFile(hops,
                                    [&]
                                    {
                                      std::string warning;
                                      (void)store.load(&warning);
                                      expectWarningNamesTheFile(warning, hops);
                                    });
  std::filesystem::remove(hops);
  return 0;
}
