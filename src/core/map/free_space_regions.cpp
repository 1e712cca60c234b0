#include "uav_mdp_nav/core/map/free_space_regions.h"

#include <algorithm>
#include <cstdio>
#include <numeric>

#include <opencv2/imgproc.hpp>

#include "uav_mdp_nav/core/map/footprint_collision.h"

namespace uav_mdp_nav
{
namespace core
{
std::string FreeSpaceRegion::boundingBoxText() const
{
  char text[128];
  std::snprintf(text, sizeof(text), "[%.2f, %.2f] x [%.2f, %.2f] m", min_x, max_x, min_y, max_y);
  return text;
}

FreeSpaceRegions::FreeSpaceRegions(const DistanceFieldChecker& field)
  : origin_x_m_(field.gridOriginX()),
    origin_y_m_(field.gridOriginY()),
    cell_m_(field.gridCellSize()),
    inv_cell_m_(field.gridCellsPerMetre()),
    cols_(field.gridCols()),
    rows_(field.gridRows())
{
  cv::Mat free_mask(rows_, cols_, CV_8U, cv::Scalar(0));
  for (int r = 0; r < rows_; ++r)
  {
    auto* row = free_mask.ptr<unsigned char>(r);
    for (int c = 0; c < cols_; ++c)
    {
      row[c] = field.isGridCellFree(c, r) ? 1 : 0;
    }
  }
  cv::Mat labels, stats, centroids;
  const int label_count = cv::connectedComponentsWithStats(free_mask, labels, stats, centroids, 4, CV_32S);

  // OpenCV's label 0 is the background; order the rest by size (largest first), ties by label.
  std::vector<int> order(static_cast<std::size_t>(std::max(0, label_count - 1)));
  std::iota(order.begin(), order.end(), 1);
  std::stable_sort(order.begin(), order.end(),
                   [&stats](int a, int b)
                   { return stats.at<int>(a, cv::CC_STAT_AREA) > stats.at<int>(b, cv::CC_STAT_AREA); });
  std::vector<int> index_of_label(static_cast<std::size_t>(std::max(1, label_count)), -1);
  for (std::size_t i = 0; i < order.size(); ++i)
  {
    const int l = order[i];
    index_of_label[l] = static_cast<int>(i);
    FreeSpaceRegion region;
    region.cell_count = static_cast<std::size_t>(stats.at<int>(l, cv::CC_STAT_AREA));
    region.area_m2 = region.cell_count * cell_m_ * cell_m_;
    region.min_x = origin_x_m_ + stats.at<int>(l, cv::CC_STAT_LEFT) * cell_m_;
    region.min_y = origin_y_m_ + stats.at<int>(l, cv::CC_STAT_TOP) * cell_m_;
    region.max_x = region.min_x + stats.at<int>(l, cv::CC_STAT_WIDTH) * cell_m_;
    region.max_y = region.min_y + stats.at<int>(l, cv::CC_STAT_HEIGHT) * cell_m_;
    regions_.push_back(region);
  }
  label_.resize(static_cast<std::size_t>(rows_) * cols_);
  for (int r = 0; r < rows_; ++r)
  {
    const int* row = labels.ptr<int>(r);
    for (int c = 0; c < cols_; ++c)
    {
      label_[static_cast<std::size_t>(r) * cols_ + c] = index_of_label[row[c]];
    }
  }
}

int FreeSpaceRegions::regionAt(double x, double y) const
{
  const double fx = (x - origin_x_m_) * inv_cell_m_;
  const double fy = (y - origin_y_m_) * inv_cell_m_;
  if (!(fx >= 0.0 && fy >= 0.0 && fx < cols_ && fy < rows_))
  {
    return -1;
  }
  return label_[static_cast<std::size_t>(static_cast<int>(fy)) * cols_ + static_cast<int>(fx)];
}

}  // namespace core
}  // namespace uav_mdp_nav
