#pragma once

// Printable sheets of a marker map's markers, for sticking them on real walls.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "uav_mdp_nav/core/localization/marker_map.h"

namespace uav_mdp_nav
{
namespace core
{
/// Pixels a length takes printed at dpi (dots per inch).
int printedPixels(double length_m, double dpi);

/// The two lines printed under a marker: "id N  DICTIONARY  S m" (to match the sheet to its place on the map) and
/// "x X  y Y  yaw A" (where it goes).
std::vector<std::string> markerSheetLines(const MarkerPose& marker, const MarkerMap& markers);

/// One marker's sheet, a grayscale image to print at dpi without scaling: the black square exactly
/// marker.size_m wide (the ArUco code of marker.id in the dictionary, with its one-cell black border), a white
/// quiet zone of one cell around it, and under it "id N  DICTIONARY  S m" so the sheet can be matched to its place
/// on the map (the marker's x, y and yaw follow on a second line).
cv::Mat markerSheet(const MarkerPose& marker, const MarkerMap& markers, double dpi = 300.0);

}  // namespace core
}  // namespace uav_mdp_nav
