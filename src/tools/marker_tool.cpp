// marker_tool: places ArUco markers on a map_server map for a roadmap (--map --roadmap --out), or checks a
// hand-written marker map (--map --validate [--roadmap]); either can write printable sheets (--sheets DIR).
// Prints one JSON object on stdout and a coverage line on stderr; errors go to stderr with a non-zero exit code
// (1: bad input, 2: the marker map has problems).
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "uav_mdp_nav/core/localization/marker_coverage.h"
#include "uav_mdp_nav/core/localization/marker_map_check.h"
#include "uav_mdp_nav/core/localization/marker_placement.h"
#include "uav_mdp_nav/core/localization/marker_sheet.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"
#include "uav_mdp_nav/core/roadmap/roadmap.h"

#include "marker_sheet_pdf.h"

namespace
{
using namespace uav_mdp_nav::core;

std::vector<ViewPoint> statesOf(const std::string& roadmap_path)
{
  std::vector<ViewPoint> places;
  const Roadmap roadmap = Roadmap::load(roadmap_path);
  for (const RoadmapNode& node : roadmap.nodes())
  {
    places.push_back(ViewPoint{node.id, node.x, node.y});
  }
  return places;
}

nlohmann::json coverageReport(const MarkerCoverage& coverage)
{
  std::cerr << "marker_tool: " << coverage.covered << " of " << coverage.markers_seen.size()
            << " states see two markers in one field of view (" << 100.0 * coverage.fraction()
            << " %); markers seen per state: min " << coverage.min_seen << ", mean " << coverage.mean_seen << "\n";
  return {{"states", coverage.markers_seen.size()},  {"covered", coverage.covered},
          {"fraction", coverage.fraction()},         {"min_markers_seen", coverage.min_seen},
          {"mean_markers_seen", coverage.mean_seen}, {"uncovered", coverage.uncovered}};
}

nlohmann::json problemsReport(const std::vector<MarkerProblem>& problems, const std::string& path)
{
  nlohmann::json report = nlohmann::json::array();
  for (const MarkerProblem& p : problems)
  {
    std::cerr << "marker_tool: " << path << ": " << p.message << "\n";
    report.push_back({{"index", p.index}, {"id", p.id}, {"message", p.message}});
  }
  return report;
}

/// One PNG per marker, DIR/marker_<id>.png, and all of them in DIR/marker_sheets.pdf (a page each, at true size):
/// the report's "sheets" (how many) and "sheets_pdf" (the PDF's path).
void writeSheets(const MarkerMap& markers, const std::string& dir, double dpi, nlohmann::json& report)
{
  std::filesystem::create_directories(dir);
  for (const MarkerPose& m : markers.markers())
  {
    const std::string path = (std::filesystem::path(dir) / ("marker_" + std::to_string(m.id) + ".png")).string();
    if (!cv::imwrite(path, markerSheet(m, markers, dpi)))
    {
      throw std::runtime_error("--sheets: cannot write " + path);
    }
  }
  const std::string pdf = (std::filesystem::path(dir) / "marker_sheets.pdf").string();
  report["sheets"] = markers.markers().size();
  report["sheets_pdf_pages"] = uav_mdp_nav::tools::writeMarkerSheetsPdf(markers, pdf);
  report["sheets_pdf"] = pdf;
}
}  // namespace

int main(int argc, char** argv)
{
  CLI::App app{
      "Place ArUco markers on a map for a roadmap (--map --roadmap --out), or check a marker map "
      "(--map --validate [--roadmap]); --sheets writes printable PNGs and a PDF."};
  std::string map_path;
  std::string roadmap_path;
  std::string out_path;
  std::string validate_path;
  std::string sheets_dir;
  std::uint64_t seed = 1;
  double dpi = 300.0;
  MarkerPlacementOptions options;
  app.add_option("--map", map_path, "map_server YAML of the map")->required();
  app.add_option("--roadmap", roadmap_path, "roadmap YAML whose states need two markers in view");
  app.add_option("--out", out_path, "where to write the placed marker map YAML (placement mode)");
  app.add_option("--validate", validate_path, "marker map YAML to check against the map (validation mode)");
  app.add_option("--sheets", sheets_dir,
                 "write one printable PNG per marker into this directory, and marker_sheets.pdf with a page each");
  app.add_option("--dpi", dpi, "print resolution of the sheets, dots per inch")->capture_default_str();
  app.add_option("--seed", seed, "random seed breaking ties between equally good positions")->capture_default_str();
  app.add_option("--size", options.size_m, "side of each marker's black square, m")->capture_default_str();
  app.add_option("--spacing", options.spacing_m, "markers about this far apart along every wall face, m")
      ->capture_default_str();
  app.add_option("--min-face", options.min_face_m, "wall faces shorter than this get no spaced marker, m")
      ->capture_default_str();
  app.add_option("--dictionary", options.dictionary, "ArUco dictionary (default: the smallest DICT_4X4_* that fits)");
  CLI11_PARSE(app, argc, argv);

  try
  {
    const bool validating = !validate_path.empty();
    if (validating == !out_path.empty())
    {
      throw std::invalid_argument("give exactly one of --out (place markers) or --validate FILE (check them)");
    }
    if (!validating && roadmap_path.empty())
    {
      throw std::invalid_argument("--out needs --roadmap: the states the markers must cover");
    }
    if (!(dpi > 0.0))
    {
      throw std::invalid_argument("--dpi must be positive");
    }
    const OccupancyMap map = OccupancyMap::loadFromYaml(map_path);
    const std::vector<ViewPoint> states = roadmap_path.empty() ? std::vector<ViewPoint>{} : statesOf(roadmap_path);
    nlohmann::json report;
    report["map"] = map_path;
    if (validating)
    {
      const MarkerMapFile file = MarkerMap::readYaml(validate_path);
      const std::vector<MarkerProblem> problems = validateMarkerMap(map, file);
      report["validate"] = validate_path;
      report["markers"] = file.markers.size();
      report["dictionary"] = file.dictionary;
      report["problems"] = problemsReport(problems, validate_path);
      report["problem_count"] = problems.size();
      if (problems.empty())
      {
        const MarkerMap markers = MarkerMap::loadYaml(validate_path);
        if (!states.empty())
        {
          report["coverage"] = coverageReport(markerCoverage(markers.markers(), states, mapLineOfSight(map)));
        }
        if (!sheets_dir.empty())
        {
          writeSheets(markers, sheets_dir, dpi, report);
        }
      }
      std::cout << report.dump(2) << std::endl;
      return problems.empty() ? 0 : 2;
    }

    RandomSource rng(seed);
    const MarkerPlacement placement = placeMarkers(map, states, options, rng);
    const MarkerMap& markers = placement.markers;
    std::ostringstream comment;
    comment << "ArUco markers of " << map_path << ", placed by marker_tool (seed " << seed
            << "): " << placement.on_faces << " on the wall faces facing free space (faces from " << options.min_face_m
            << " m), about every " << options.spacing_m << " m, and " << placement.filled_in << " more where states of "
            << roadmap_path << " lacked two in view.\nFields: see maps/paper_room_markers.yaml (its header comments).";
    markers.saveYaml(out_path, comment.str());
    report["roadmap"] = roadmap_path;
    report["out"] = out_path;
    report["seed"] = seed;
    report["dictionary"] = markers.dictionaryName();
    report["markers"] = markers.markers().size();
    report["on_faces"] = placement.on_faces;
    report["filled_in"] = placement.filled_in;
    report["uncoverable"] = placement.uncoverable;
    report["coverage"] = coverageReport(placement.coverage);
    if (!placement.uncoverable.empty())
    {
      std::cerr << "marker_tool: warning: " << placement.uncoverable.size()
                << " states no position on a wall face can cover (open ground; listed in 'uncoverable')\n";
    }
    if (!sheets_dir.empty())
    {
      writeSheets(markers, sheets_dir, dpi, report);
    }
    std::cout << report.dump(2) << std::endl;
    return 0;
  }
  catch (const std::exception& e)
  {
    std::cerr << "marker_tool: error: " << e.what() << std::endl;
    return 1;
  }
}
