#pragma once

// Seeded random maps with narrow passages, drawn by the tests (not shipped maps): a rectangle split into rooms by
// walls across it, each wall with a door (a gap inside the wall) or a baffle (a gap between the wall's end and the
// map's edge). Every gap is 0.7-0.9 m: at least 0.1 m to spare each side of the default 0.5 m disc. With
// sealed_room_probability > 0, a wall may have no gap, which splits the free space into separate regions.
#include <cstdint>
#include <random>
#include <vector>

#include "uav_mdp_nav/core/map/occupancy_map.h"

namespace uav_mdp_nav
{
namespace test
{
struct NarrowPassageMap
{
  core::OccupancyMap map;
  std::vector<double> gaps_m;  ///< width of every gap, metres
  int sealed_walls = 0;        ///< walls without a gap
};

/// Draws one map from `seed` (same seed, same map): 8-12 m x 6-10 m at 5 cm cells, 2-4 walls 0.1-0.2 m thick.
inline NarrowPassageMap randomNarrowPassageMap(std::uint32_t seed, double sealed_room_probability = 0.0)
{
  std::mt19937 rng(seed);
  const auto uniform_int = [&rng](int low, int high) { return low + static_cast<int>(rng() % (high - low + 1)); };
  const auto uniform01 = [&rng] { return rng() / 4294967296.0; };
  constexpr double kResolutionM = 0.05;
  const int width = uniform_int(160, 240);
  const int height = uniform_int(120, 200);
  NarrowPassageMap result{core::OccupancyMap(width, height, kResolutionM, 0.0, 0.0), {}, 0};
  const int walls = uniform_int(2, 4);
  const int room = width / (walls + 1);
  for (int w = 0; w < walls; ++w)
  {
    const int thickness = uniform_int(2, 4);
    const int x0 = (w + 1) * room + uniform_int(-room / 5, room / 5);
    const int gap = uniform_int(14, 18);  // 0.70-0.90 m
    int gap_low = 0;
    int gap_high = 0;  // blocked rows: all but [gap_low, gap_high)
    if (uniform01() < sealed_room_probability)
    {
      ++result.sealed_walls;
    }
    else
    {
      const int kind = uniform_int(0, 2);  // 0 door, 1 baffle open at the bottom, 2 baffle open at the top
      gap_low = kind == 0 ? uniform_int(10, height - 10 - gap) : (kind == 1 ? 0 : height - gap);
      gap_high = gap_low + gap;
      result.gaps_m.push_back(gap * kResolutionM);
    }
    for (int iy = 0; iy < height; ++iy)
    {
      if (iy >= gap_low && iy < gap_high)
      {
        continue;
      }
      for (int ix = x0; ix < x0 + thickness; ++ix)
      {
        result.map.setValue(core::CellIndex{ix, iy}, core::kCellOccupied);
      }
    }
  }
  return result;
}

}  // namespace test
}  // namespace uav_mdp_nav
