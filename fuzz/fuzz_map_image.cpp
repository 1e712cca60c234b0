// Fuzz target: the image of an occupancy map (any format OpenCV decodes), named by a valid map_server YAML.
#include <cstdint>

#include "fuzz_input_file.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  static const std::string yaml =
      uav_mdp_nav::fuzz::writeInput("map.yaml",
                                    "image: map.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                                    "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const std::string image = uav_mdp_nav::fuzz::writeInput("map.pgm", data, size);
  // The error may name either file: the image's, or the YAML's when it says the image is unreadable.
  try
  {
    (void)uav_mdp_nav::core::OccupancyMap::loadFromYaml(yaml);
  }
  catch (const std::exception& e)
  {
    const std::string message = e.what();
    if (message.find("map.pgm") == std::string::npos && message.find("map.yaml") == std::string::npos)
    {
      std::fprintf(stderr, "fuzz: the error names neither map.yaml nor map.pgm: %s\n", message.c_str());
      std::abort();
    }
  }
  return 0;
}
