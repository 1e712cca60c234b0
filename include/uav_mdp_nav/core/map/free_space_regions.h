#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace uav_mdp_nav
{
namespace core
{
class DistanceFieldChecker;

/// One connected region of the conservative free space, with its axis-aligned bounding box in the map frame.
struct FreeSpaceRegion
{
  std::size_t cell_count = 0;  ///< field sub-cells in the region
  double area_m2 = 0.0;
  double min_x = 0.0, min_y = 0.0, max_x = 0.0, max_y = 0.0;

  /// "[x0, x1] x [y0, y1] m" with centimetre precision, for warnings.
  std::string boundingBoxText() const;
};

/// The connected regions of the free space of a DistanceFieldChecker: its sub-cells where isFree() holds,
/// joined across shared sides (4-connectivity, so a straight move between two joined cell centres stays free).
/// Two points in different regions cannot be joined by any path the field accepts; a roadmap built on the field
/// can at best hold one component per region.
class FreeSpaceRegions
{
public:
  explicit FreeSpaceRegions(const DistanceFieldChecker& field);

  /// Number of regions (0: the footprint fits nowhere).
  std::size_t count() const { return regions_.size(); }
  /// Regions, largest first.
  const std::vector<FreeSpaceRegion>& regions() const { return regions_; }
  /// Index into regions() of the region holding (x, y), or -1 where the field says not free.
  int regionAt(double x, double y) const;

private:
  double origin_x_m_;
  double origin_y_m_;
  double cell_m_;
  double inv_cell_m_;  // the field's own factor, so that regionAt() picks the cell isFree() reads
  int cols_;
  int rows_;
  std::vector<int> label_;  // per sub-cell (row-major): region index or -1
  std::vector<FreeSpaceRegion> regions_;
};

}  // namespace core
}  // namespace uav_mdp_nav
