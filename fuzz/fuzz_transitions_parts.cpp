// Fuzz target: the parts of a sharded estimate, as `plan --merge` joins them (mergeTransitionsParts on the mini
// roadmap). Each line of the input is one part file (a part is one line of JSON), so that a seed of two parts lets
// the fuzzer reach the checks between parts; an error must name one of the part files.
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_input_file.h"
#include "uav_mdp_nav/core/estimation/transitions_parts.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
  using namespace uav_mdp_nav;
  static const core::Roadmap roadmap = core::Roadmap::load(UAV_FUZZ_SEEDS_DIR "/mini_roadmap.yaml");
  constexpr std::size_t kMaxParts = 4;
  std::istringstream lines(std::string(reinterpret_cast<const char*>(data), size));
  std::vector<std::string> paths;
  for (std::string line; paths.size() < kMaxParts && std::getline(lines, line);)
  {
    paths.push_back(fuzz::writeInput("part_" + std::to_string(paths.size()) + ".json", line));
  }
  if (paths.empty())
  {
    return 0;
  }
  fuzz::expectReturnsOrNamesAFile(paths, [&] { (void)core::mergeTransitionsParts(paths, roadmap); });
  return 0;
}
