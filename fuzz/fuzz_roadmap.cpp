// Fuzz target: a roadmap file (Roadmap::load).
#include <cstdint>

#include "fuzz_input_file.h"
#include "uav_mdp_nav/core/roadmap/roadmap.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  const std::string path = uav_mdp_nav::fuzz::writeInput("roadmap.yaml", data, size);
  uav_mdp_nav::fuzz::expectReturnsOrNamesTheFile(path, [&] { (void)uav_mdp_nav::core::Roadmap::load(path); });
  return 0;
}
