// Fuzz target: the map_server YAML of an occupancy map (OccupancyMap::loadFromYaml), beside a valid image.
#include <cstdint>

#include "fuzz_input_file.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"

namespace
{
/// A 4 x 3 trinary P5 image the fuzzed YAML may name as `image: map.pgm`.
void writeImageOnce()
{
  static const bool written = []
  {
    const std::string pgm = std::string("P5\n4 3\n255\n") + std::string(12, '\xfe');
    uav_mdp_nav::fuzz::writeInput("map.pgm", pgm);
    return true;
  }();
  (void)written;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  writeImageOnce();
  const std::string path = uav_mdp_nav::fuzz::writeInput("map.yaml", data, size);
  uav_mdp_nav::fuzz::expectReturnsOrNamesTheFile(path,
                                                 [&] { (void)uav_mdp_nav::core::OccupancyMap::loadFromYaml(path); });
  return 0;
}
