#pragma once

// What identifies a map whatever file or topic it came from: its grid (size, resolution, origin, cells).
#include <cstdint>

#include "uav_mdp_nav/core/common/stable_hash.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"

namespace uav_mdp_nav
{
namespace core
{
/// Adds the grid's frame to the hash: width, height, resolution, origin x and y.
void addMapFrame(const OccupancyMap& map, StableHash* hash);

/// Adds the grid to the hash: its frame (addMapFrame), then the cells row by row.
void addMapCells(const OccupancyMap& map, StableHash* hash);

/// The hash of addMapCells alone: equal for the same grid loaded from a file or received on a topic.
std::uint64_t mapCellsHash(const OccupancyMap& map);

}  // namespace core
}  // namespace uav_mdp_nav
