#include "uav_mdp_nav/core/map/line_of_sight.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace uav_mdp_nav
{
namespace core
{
namespace
{
/// Per-axis state of the traversal: the direction of the steps, the segment parameter t in [0, 1] at the next cell
/// boundary, and the increase of t from one boundary to the next.
struct AxisWalk
{
  int step = 0;
  double t_next = std::numeric_limits<double>::infinity();
  double t_delta = std::numeric_limits<double>::infinity();
};

AxisWalk axisWalk(double start, double delta, int start_cell)
{
  AxisWalk walk;
  if (delta > 0.0)
  {
    walk.step = 1;
    walk.t_next = (start_cell + 1 - start) / delta;
    walk.t_delta = 1.0 / delta;
  }
  else if (delta < 0.0)
  {
    walk.step = -1;
    walk.t_next = (start - start_cell) / -delta;
    walk.t_delta = 1.0 / -delta;
  }
  return walk;
}
}  // namespace

bool lineOfSightFree(const OccupancyMap& map, double x0, double y0, double x1, double y1)
{
  if (!(std::isfinite(x0) && std::isfinite(y0) && std::isfinite(x1) && std::isfinite(y1)))
  {
    return false;
  }
  // Continuous cell coordinates: cell (i, j) covers [i, i + 1) x [j, j + 1).
  const double gx0 = (x0 - map.originX()) / map.resolution();
  const double gy0 = (y0 - map.originY()) / map.resolution();
  const double gx1 = (x1 - map.originX()) / map.resolution();
  const double gy1 = (y1 - map.originY()) / map.resolution();
  CellIndex cell{static_cast<int>(std::floor(gx0)), static_cast<int>(std::floor(gy0))};
  const CellIndex end{static_cast<int>(std::floor(gx1)), static_cast<int>(std::floor(gy1))};
  AxisWalk walk_x = axisWalk(gx0, gx1 - gx0, cell.ix);
  AxisWalk walk_y = axisWalk(gy0, gy1 - gy0, cell.iy);

  // Each step changes one index by one, so the end cell is exactly this many steps away; counting steps (rather
  // than comparing t with 1) keeps rounding from overshooting or stopping short of it.
  const int steps = std::abs(end.ix - cell.ix) + std::abs(end.iy - cell.iy);
  for (int i = 0;; ++i)
  {
    if (!map.contains(cell) || map.isBlocked(cell))
    {
      return false;
    }
    if (i == steps)
    {
      return true;
    }
    const bool x_done = cell.ix == end.ix;
    const bool y_done = cell.iy == end.iy;
    if (y_done || (!x_done && walk_x.t_next < walk_y.t_next))
    {
      cell.ix += walk_x.step;
      walk_x.t_next += walk_x.t_delta;
    }
    else
    {
      cell.iy += walk_y.step;
      walk_y.t_next += walk_y.t_delta;
    }
  }
}

LineOfSightGrid::LineOfSightGrid(const OccupancyMap& map) : map_(map)
{
  // Chessboard distance to the nearest blocked cell or cell outside the grid, by the two raster passes of
  // Rosenfeld and Pfaltz 1966 (exact for the 8-neighbourhood); the free radius is that distance minus one.
  const int width = map.width();
  const int height = map.height();
  std::vector<int> distance(static_cast<std::size_t>(width) * height);
  const auto at = [width](int ix, int iy) { return static_cast<std::size_t>(iy) * width + ix; };
  for (int iy = 0; iy < height; ++iy)
  {
    for (int ix = 0; ix < width; ++ix)
    {
      distance[at(ix, iy)] =
          map.isBlocked({ix, iy}) ? 0 : std::min(std::min(ix + 1, width - ix), std::min(iy + 1, height - iy));
    }
  }
  const auto relax = [&](int ix, int iy, int nx, int ny)
  {
    if (nx >= 0 && ny >= 0 && nx < width && ny < height)
    {
      distance[at(ix, iy)] = std::min(distance[at(ix, iy)], distance[at(nx, ny)] + 1);
    }
  };
  for (int iy = 0; iy < height; ++iy)
  {
    for (int ix = 0; ix < width; ++ix)
    {
      relax(ix, iy, ix - 1, iy);
      relax(ix, iy, ix - 1, iy - 1);
      relax(ix, iy, ix, iy - 1);
      relax(ix, iy, ix + 1, iy - 1);
    }
  }
  for (int iy = height - 1; iy >= 0; --iy)
  {
    for (int ix = width - 1; ix >= 0; --ix)
    {
      relax(ix, iy, ix + 1, iy);
      relax(ix, iy, ix + 1, iy + 1);
      relax(ix, iy, ix, iy + 1);
      relax(ix, iy, ix - 1, iy + 1);
    }
  }
  free_radius_.resize(distance.size());
  for (std::size_t i = 0; i < distance.size(); ++i)
  {
    free_radius_[i] = static_cast<std::uint16_t>(std::min(std::max(distance[i] - 1, 0), 65535));
  }
}

bool LineOfSightGrid::free(double x0, double y0, double x1, double y1) const
{
  if (std::isfinite(x0) && std::isfinite(y0) && std::isfinite(x1) && std::isfinite(y1))
  {
    const double gx0 = (x0 - map_.originX()) / map_.resolution();
    const double gy0 = (y0 - map_.originY()) / map_.resolution();
    const double dx = (x1 - map_.originX()) / map_.resolution() - gx0;
    const double dy = (y1 - map_.originY()) / map_.resolution() - gy0;
    const double extent = std::max(std::abs(dx), std::abs(dy));  // the segment's L-infinity length, cells
    // Points of the segment within L-infinity distance k of a point of a cell of free radius k lie only in free
    // cells; the margin covers the rounding of the points and of the traversal (far below 1e-6 cells).
    constexpr double kMarginCells = 1e-6;
    // The free radius at the point of parameter t, 0 outside the grid.
    const auto radius_at = [&](double t)
    {
      const CellIndex cell{static_cast<int>(std::floor(gx0 + t * dx)), static_cast<int>(std::floor(gy0 + t * dy))};
      return map_.contains(cell) ? freeRadius(cell) : 0;
    };
    const int end_radius = extent > 0.0 ? radius_at(1.0) : 0;
    if (end_radius > 0)
    {
      const double t_per_cell = 1.0 / extent;
      const double covered_from_end = 1.0 - (end_radius - kMarginCells) * t_per_cell;  // [this, 1] is free
      double t = 0.0;
      for (int radius = radius_at(t); radius > 0; radius = radius_at(t))
      {
        t += (radius - kMarginCells) * t_per_cell;  // [t before, t] is free
        if (t >= covered_from_end)
        {
          return true;
        }
      }
    }
  }
  return lineOfSightFree(map_, x0, y0, x1, y1);
}

}  // namespace core
}  // namespace uav_mdp_nav
