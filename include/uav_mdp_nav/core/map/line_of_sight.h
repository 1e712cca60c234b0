#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "uav_mdp_nav/core/map/occupancy_map.h"

namespace uav_mdp_nav
{
namespace core
{
/// True if the straight segment (x0, y0) -> (x1, y1) passes through no blocked cell of the map (occupied, unknown,
/// or outside the grid). An exact grid traversal (Amanatides and Woo 1987, "A fast voxel traversal algorithm"): every
/// cell the segment touches is visited once, so a thin wall cannot be skipped as it can by sampling. Where the
/// segment passes exactly through a cell corner, one of the two side cells is visited. Non-finite input is not
/// free. Both end cells are tested: end the segment in front of a marker hanging on a wall.
bool lineOfSightFree(const OccupancyMap& map, double x0, double y0, double x1, double y1);

/// True if the straight segment (x0, y0) -> (x1, y1) crosses no obstacle (the occupancy map's segment check).
using LineOfSightFn = std::function<bool(double x0, double y0, double x1, double y1)>;

/// lineOfSightFree with a shortcut through open space, same answer: each cell holds its free radius k (every cell
/// within Chebyshev distance k of it is inside the grid and free, from a chessboard distance transform), so from a
/// point of that cell the segment is free for an L-infinity length just under k cells: it is walked in such strides
/// from its start until they reach the part its end cell's radius covers. A segment covered that way is free for the
/// traversal too (it visits only cells the segment touches); one that comes next to a blocked cell (k = 0) is handed
/// to lineOfSightFree, which decides it.
class LineOfSightGrid
{
public:
  /// Builds the free radii of `map`, which must outlive this object.
  explicit LineOfSightGrid(const OccupancyMap& map);

  /// lineOfSightFree(map, x0, y0, x1, y1).
  bool free(double x0, double y0, double x1, double y1) const;

  /// The free radius of a cell of the grid, in cells (0 for a blocked cell and a free one next to a blocked cell or
  /// the grid's edge).
  int freeRadius(CellIndex c) const { return free_radius_[static_cast<std::size_t>(c.iy) * map_.width() + c.ix]; }

private:
  const OccupancyMap& map_;
  std::vector<std::uint16_t> free_radius_;
};

/// lineOfSightFree on `map` (through a LineOfSightGrid built here), which must outlive the function.
inline LineOfSightFn mapLineOfSight(const OccupancyMap& map)
{
  const auto grid = std::make_shared<const LineOfSightGrid>(map);
  return [grid](double x0, double y0, double x1, double y1) { return grid->free(x0, y0, x1, y1); };
}

}  // namespace core
}  // namespace uav_mdp_nav
