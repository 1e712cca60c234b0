// Fuzz target: a marker map (MarkerMap::readYaml, then the checked load the nodes use).
#include <cstdint>

#include "fuzz_input_file.h"
#include "uav_mdp_nav/core/localization/marker_map.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  const std::string path = uav_mdp_nav::fuzz::writeInput("markers.yaml", data, size);
  uav_mdp_nav::fuzz::expectReturnsOrNamesTheFile(path, [&] { (void)uav_mdp_nav::core::MarkerMap::readYaml(path); });
  uav_mdp_nav::fuzz::expectReturnsOrNamesTheFile(path, [&] { (void)uav_mdp_nav::core::MarkerMap::loadYaml(path); });
  return 0;
}
