#include "uav_mdp_nav/core/localization/marker_sheet.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

namespace uav_mdp_nav
{
namespace core
{
int printedPixels(double length_m, double dpi)
{
  return static_cast<int>(std::lround(length_m / 0.0254 * dpi));
}

std::vector<std::string> markerSheetLines(const MarkerPose& marker, const MarkerMap& markers)
{
  char first[128];
  char second[128];
  std::snprintf(first, sizeof(first), "id %d  %s  %.3f m", marker.id, markers.dictionaryName().c_str(), marker.size_m);
  std::snprintf(second, sizeof(second), "x %.2f  y %.2f  yaw %.3f", marker.x, marker.y, marker.yaw);
  return {first, second};
}

cv::Mat markerSheet(const MarkerPose& marker, const MarkerMap& markers, double dpi)
{
  const cv::Ptr<cv::aruco::Dictionary> dictionary = cv::aruco::getPredefinedDictionary(markers.dictionaryId());
  const int square_px = printedPixels(marker.size_m, dpi);
  const int cell_px = square_px / (dictionary->markerSize + 2);  // data bits plus the one-cell black border
  cv::Mat square;
  cv::aruco::drawMarker(dictionary, marker.id, square_px, square, 1);

  // Text about 5 mm high whatever the resolution (Hershey simplex at scale 1 is about 22 px high).
  const double font_scale = 3.0 * dpi / 300.0;
  const int thickness = std::max(1, static_cast<int>(std::lround(2.0 * font_scale)));
  const std::vector<std::string> lines = markerSheetLines(marker, markers);
  const std::string& first = lines[0];
  const std::string& second = lines[1];
  int baseline = 0;
  const cv::Size first_size = cv::getTextSize(first, cv::FONT_HERSHEY_SIMPLEX, font_scale, thickness, &baseline);
  const cv::Size second_size = cv::getTextSize(second, cv::FONT_HERSHEY_SIMPLEX, font_scale, thickness, &baseline);
  const int line_px = first_size.height + baseline + static_cast<int>(std::lround(10.0 * font_scale));

  const int width =
      std::max({square_px + 2 * cell_px, first_size.width + 2 * cell_px, second_size.width + 2 * cell_px});
  const int height = square_px + 2 * cell_px + 2 * line_px + cell_px;
  cv::Mat sheet(height, width, CV_8UC1, cv::Scalar(255));
  const int left = (width - square_px) / 2;
  square.copyTo(sheet(cv::Rect(left, cell_px, square_px, square_px)));
  const int text_top = square_px + 2 * cell_px;
  cv::putText(sheet, first, cv::Point((width - first_size.width) / 2, text_top + first_size.height),
              cv::FONT_HERSHEY_SIMPLEX, font_scale, cv::Scalar(0), thickness, cv::LINE_AA);
  cv::putText(sheet, second, cv::Point((width - second_size.width) / 2, text_top + line_px + second_size.height),
              cv::FONT_HERSHEY_SIMPLEX, font_scale, cv::Scalar(0), thickness, cv::LINE_AA);
  return sheet;
}

}  // namespace core
}  // namespace uav_mdp_nav
