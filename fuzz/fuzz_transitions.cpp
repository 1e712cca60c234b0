// Fuzz target: a roadmap-with-transitions file, as `plan` writes and the planner loads (loadRoadmapTransitions with
// the phase tables, and the roadmap part through Roadmap::load).
#include <cstdint>

#include "fuzz_input_file.h"
#include "uav_mdp_nav/core/estimation/roadmap_transitions_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  const std::string path = uav_mdp_nav::fuzz::writeInput("transitions.yaml", data, size);
  uav_mdp_nav::fuzz::expectReturnsOrNamesTheFile(path,
                                                 [&]
                                                 {
                                                   uav_mdp_nav::core::PhaseRisks risks;
                                                   (void)uav_mdp_nav::core::loadRoadmapTransitions(path, &risks);
                                                 });
  uav_mdp_nav::fuzz::expectReturnsOrNamesTheFile(path, [&] { (void)uav_mdp_nav::core::Roadmap::load(path); });
  return 0;
}
