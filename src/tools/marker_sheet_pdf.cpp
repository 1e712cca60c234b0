#include "marker_sheet_pdf.h"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <vector>

#include <cairo-pdf.h>
#include <cairo.h>
#include <opencv2/aruco.hpp>

#include "uav_mdp_nav/core/localization/marker_sheet.h"

namespace uav_mdp_nav
{
namespace tools
{
namespace
{
constexpr double kPointsPerMetre = 72.0 / 0.0254;
constexpr double kTextHeightM = 0.004;  // the text's size, 4 mm whatever the marker's

using Surface = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;
using Context = std::unique_ptr<cairo_t, decltype(&cairo_destroy)>;

/// The marker's cells, one pixel each (the data bits and the one-cell black border): 0 black, 255 white.
cv::Mat markerCells(const core::MarkerPose& marker, const core::MarkerMap& markers)
{
  const cv::Ptr<cv::aruco::Dictionary> dictionary = cv::aruco::getPredefinedDictionary(markers.dictionaryId());
  cv::Mat cells;
  cv::aruco::drawMarker(dictionary, marker.id, dictionary->markerSize + 2, cells, 1);
  return cells;
}

void throwOnError(cairo_status_t status, const std::string& path)
{
  if (status != CAIRO_STATUS_SUCCESS)
  {
    throw std::runtime_error("--sheets: cannot write " + path + ": " + cairo_status_to_string(status));
  }
}

/// One page: its size set to the sheet's, the black cells filled as one path (no seams between cells).
void drawPage(cairo_surface_t* surface, cairo_t* cr, const core::MarkerPose& marker, const core::MarkerMap& markers)
{
  const cv::Mat cells = markerCells(marker, markers);
  const double square = pointsOf(marker.size_m);
  const double cell = square / cells.cols;
  std::vector<std::string> lines = core::markerSheetLines(marker, markers);
  char measure[96];
  std::snprintf(measure, sizeof(measure), "print at 100 %%: the black square is %.1f mm", marker.size_m * 1000.0);
  lines.emplace_back(measure);

  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, pointsOf(kTextHeightM));
  double text_width = 0.0;
  for (const std::string& line : lines)
  {
    cairo_text_extents_t extents;
    cairo_text_extents(cr, line.c_str(), &extents);
    text_width = std::max(text_width, extents.x_advance);
  }
  const double line_height = 1.6 * pointsOf(kTextHeightM);
  const double width = std::max(square, text_width) + 2.0 * cell;
  const double height = square + 2.0 * cell + lines.size() * line_height + cell;
  cairo_pdf_surface_set_size(surface, width, height);

  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_paint(cr);
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  const double left = (width - square) / 2.0;
  for (int r = 0; r < cells.rows; ++r)
  {
    for (int c = 0; c < cells.cols; ++c)
    {
      if (cells.at<unsigned char>(r, c) < 128)
      {
        cairo_rectangle(cr, left + c * cell, cell + r * cell, cell, cell);
      }
    }
  }
  cairo_fill(cr);
  double baseline = square + 2.0 * cell;
  for (const std::string& line : lines)
  {
    cairo_text_extents_t extents;
    cairo_text_extents(cr, line.c_str(), &extents);
    baseline += line_height;
    cairo_move_to(cr, (width - extents.x_advance) / 2.0, baseline);
    cairo_show_text(cr, line.c_str());
  }
  cairo_show_page(cr);
}
}  // namespace

double pointsOf(double length_m)
{
  return length_m * kPointsPerMetre;
}

std::size_t writeMarkerSheetsPdf(const core::MarkerMap& markers, const std::string& path)
{
  // The first page's size is set again by drawPage, as every page's.
  Surface surface(cairo_pdf_surface_create(path.c_str(), pointsOf(0.21), pointsOf(0.297)), &cairo_surface_destroy);
  throwOnError(cairo_surface_status(surface.get()), path);
  cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_TITLE,
                                 ("ArUco markers, " + markers.dictionaryName()).c_str());
  cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_CREATOR, "uav_mdp_nav marker_tool");
  {
    const Context cr(cairo_create(surface.get()), &cairo_destroy);
    for (const core::MarkerPose& marker : markers.markers())
    {
      drawPage(surface.get(), cr.get(), marker, markers);
    }
    throwOnError(cairo_status(cr.get()), path);
  }
  cairo_surface_finish(surface.get());
  throwOnError(cairo_surface_status(surface.get()), path);
  return markers.markers().size();
}

}  // namespace tools
}  // namespace uav_mdp_nav
