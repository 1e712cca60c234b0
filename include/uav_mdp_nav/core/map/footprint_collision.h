#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "uav_mdp_nav/core/map/occupancy_map.h"

namespace uav_mdp_nav
{
namespace core
{
/// Default radius of the drone's disc footprint (Bebop 2 with guards), metres.
constexpr double kDefaultFootprintRadiusM = 0.25;
/// Default sampling step of swept checks on the distance field, metres (the contract is <= 5 cm).
constexpr double kDefaultSegmentStepM = 0.025;

/// Collision test for the disc footprint against an occupancy map. Blocked = occupied, unknown or (in scale
/// mode) any non-free value, and everything outside the map. Touching counts as collision.
class FootprintChecker
{
public:
  virtual ~FootprintChecker() = default;
  /// True if the disc centred at (x, y) overlaps no blocked cell.
  virtual bool isFree(double x, double y) const = 0;
  /// True if the disc swept along the straight segment (x0, y0) -> (x1, y1) overlaps no blocked cell.
  virtual bool isSegmentFree(double x0, double y0, double x1, double y1) const = 0;
  /// Radius of the disc footprint, metres.
  virtual double footprintRadius() const = 0;
};

/// Reference checker built on FCL: blocked cells merged into axis-aligned rectangles (one fcl::Box each, plus
/// four walls around the map) in a DynamicAABBTreeCollisionManager; the disc is an fcl::Sphere in the z = 0 plane
/// (the boxes are 2 m tall, so sphere-box equals disc-rectangle exactly). The swept check is exact: the swept disc
/// is an fcl::Capsule along the segment. Thread-safe for concurrent queries.
class FclCollisionChecker final : public FootprintChecker
{
public:
  /// Builds the obstacle set from the map.
  explicit FclCollisionChecker(const OccupancyMap& map, double footprint_radius_m = kDefaultFootprintRadiusM);
  ~FclCollisionChecker() override;
  FclCollisionChecker(const FclCollisionChecker&) = delete;
  FclCollisionChecker& operator=(const FclCollisionChecker&) = delete;

  bool isFree(double x, double y) const override;
  /// Exact swept-disc check (capsule), not sampled.
  bool isSegmentFree(double x0, double y0, double x1, double y1) const override;
  double footprintRadius() const override { return radius_m_; }
  /// Number of fcl::Box obstacles after merging cells into rectangles (includes the four border walls).
  std::size_t obstacleBoxCount() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double radius_m_;
};

/// Fast checker for Monte Carlo inner loops: a precomputed field of conservative clearance (distance to the
/// nearest blocked cell boundary) sampled on a grid `supersampling` times finer than the map, built with
/// cv::distanceTransform (DIST_L2, DIST_MASK_PRECISE: the exact Euclidean transform of Felzenszwalb & Huttenlocher
/// 2012). isFree() is one lookup and one compare.
///
/// Consistency with FclCollisionChecker: the stored value is a lower bound of the true clearance at every point
/// of its sub-cell (sub-cell size h = resolution / supersampling), so isFree() == true implies the FCL checker says
/// free. The converse can fail only where the true clearance lies in (radius, radius + band] with
/// band = (1.5 sqrt(2) - 0.5) h = 1.62 h: 0.81 map cells for the default supersampling of 2 (within one cell), but
/// 1.62 cells without supersampling, which is why the field is built on a finer grid than the map.
class DistanceFieldChecker final : public FootprintChecker
{
public:
  /// Precomputes the clearance field. segment_step_m must lie in (0, 0.05].
  explicit DistanceFieldChecker(const OccupancyMap& map, double footprint_radius_m = kDefaultFootprintRadiusM,
                                double segment_step_m = kDefaultSegmentStepM, int supersampling = 2);

  /// Hot path: one lookup, one compare. Points outside the map (and NaN) are not free.
  bool isFree(double x, double y) const override
  {
    const double fx = (x - origin_x_m_) * inv_cell_m_;
    const double fy = (y - origin_y_m_) * inv_cell_m_;
    if (!(fx >= 0.0 && fy >= 0.0 && fx < cols_ && fy < rows_))
    {
      return false;
    }
    return clearance_[static_cast<std::size_t>(static_cast<int>(fy)) * cols_ + static_cast<int>(fx)] > radius_f_;
  }

  /// Conservative clearance at (x, y) in metres (negative or zero inside obstacles and outside the map).
  double clearance(double x, double y) const;

  /// Swept check: samples at most segment_step apart, but jumps farther where the field proves the disc free
  /// (a lower bound c > radius at a sample clears every point within c - radius of it).
  bool isSegmentFree(double x0, double y0, double x1, double y1) const override;
  double footprintRadius() const override { return radius_m_; }
  /// Width of the band above the radius where a disagreement with FCL is possible, metres.
  double disagreementBand() const { return band_m_; }
  /// Sampling step of the swept check, metres.
  double segmentStep() const { return segment_step_m_; }

  /// The field's grid: gridCols() x gridRows() sub-cells of gridCellSize() metres, cell (0, 0) at the map origin.
  int gridCols() const { return cols_; }
  int gridRows() const { return rows_; }
  double gridCellSize() const { return 1.0 / inv_cell_m_; }
  double gridCellsPerMetre() const { return inv_cell_m_; }
  double gridOriginX() const { return origin_x_m_; }
  double gridOriginY() const { return origin_y_m_; }
  /// The clearance of every sub-cell, row-major, and the value a free one exceeds (what isFree compares): the
  /// rollout lanes gather from it (estimation/rollout_lanes.h).
  const std::vector<float>& clearanceGrid() const { return clearance_; }
  float freeClearanceThreshold() const { return radius_f_; }
  /// True if isFree() holds everywhere in the sub-cell (col, row), which must lie in the grid.
  bool isGridCellFree(int col, int row) const
  {
    return clearance_[static_cast<std::size_t>(row) * cols_ + col] > radius_f_;
  }

private:
  double origin_x_m_;
  double origin_y_m_;
  double inv_cell_m_;  // 1 / field cell size
  int cols_;
  int rows_;
  double radius_m_;
  float radius_f_;
  double segment_step_m_;
  double band_m_;
  std::vector<float> clearance_;
};

}  // namespace core
}  // namespace uav_mdp_nav
