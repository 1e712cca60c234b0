#pragma once

// marker_tool's PDF of printable sheets: one page per marker, the page in points at the sheet's physical size and the
// marker drawn as vector cells exactly size_m wide, so that printing at 100 % (actual size) gives the marker the
// detector expects. Written with cairo's PDF surface.
#include <string>

#include "uav_mdp_nav/core/localization/marker_map.h"

namespace uav_mdp_nav
{
namespace tools
{
/// Points (1/72 inch) in a length in metres.
double pointsOf(double length_m);

/// Writes every marker of `markers` to the PDF `path`, one page each, in the marker map's order: the ArUco code
/// (with its one-cell black border) size_m wide, a white quiet zone of one cell around it, and under it the lines of
/// markerSheetLines and the square's size to measure after printing. Returns the page count.
/// @throws std::runtime_error naming the file when cairo cannot write it.
std::size_t writeMarkerSheetsPdf(const core::MarkerMap& markers, const std::string& path);

}  // namespace tools
}  // namespace uav_mdp_nav
