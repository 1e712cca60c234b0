// marker_tool run as a user runs it: markers for a shipped map and for a drawn one, checked with the coverage test
// the shipped marker maps pass (test_shipped_files); the validation of hand-written marker maps; its errors.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "uav_mdp_nav/core/localization/marker_coverage.h"
#include "uav_mdp_nav/core/localization/marker_map.h"
#include "uav_mdp_nav/core/map/line_of_sight.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"
#include "uav_mdp_nav/core/roadmap/roadmap.h"
#include "temp_dir.h"
#include "tool_runner.h"

namespace
{
using namespace uav_mdp_nav::core;
using uav_mdp_nav::test::runTool;
using uav_mdp_nav::test::TempDir;
using uav_mdp_nav::test::ToolRun;

std::string source(const std::string& relative)
{
  return std::string(UAV_SOURCE_DIR) + "/" + relative;
}

nlohmann::json jsonOf(const ToolRun& run)
{
  return nlohmann::json::parse(run.out);
}

/// The states of a roadmap file covered by a marker file, by the shipped maps' coverage test.
MarkerCoverage coverageOf(const std::string& map_yaml, const std::string& markers_yaml, const std::string& roadmap_yaml)
{
  const OccupancyMap map = OccupancyMap::loadFromYaml(map_yaml);
  std::vector<ViewPoint> states;
  const Roadmap roadmap = Roadmap::load(roadmap_yaml);
  for (const RoadmapNode& node : roadmap.nodes())
  {
    states.push_back(ViewPoint{node.id, node.x, node.y});
  }
  return markerCoverage(MarkerMap::loadYaml(markers_yaml).markers(), states, mapLineOfSight(map));
}

/// A drawn map in dir: an 8 m x 6 m room (0.05 m cells, origin 0, 0) with 0.1 m outer walls and an inner wall
/// from x = 0 to 5 at y = 3 (a 3 m passage east of it), and a roadmap on a 1 m grid in its free space.
void drawMapAndRoadmap(const TempDir& dir)
{
  const int width = 160;
  const int height = 120;
  std::vector<unsigned char> pixels(width * height, 254);
  for (int row = 0; row < height; ++row)  // row 0 is the top of the image (y = 6)
  {
    const int iy = height - 1 - row;
    for (int ix = 0; ix < width; ++ix)
    {
      const bool outer = ix < 2 || ix >= width - 2 || iy < 2 || iy >= height - 2;
      const bool inner = ix < 100 && (iy == 59 || iy == 60);
      if (outer || inner)
      {
        pixels[row * width + ix] = 0;
      }
    }
  }
  std::ofstream pgm(dir.file("drawn.pgm"), std::ios::binary);
  pgm << "P5\n" << width << " " << height << "\n255\n";
  pgm.write(reinterpret_cast<const char*>(pixels.data()), static_cast<std::streamsize>(pixels.size()));
  pgm.close();
  std::ofstream(dir.file("drawn.yaml")) << "image: drawn.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n"
                                           "occupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n";
  Roadmap roadmap;
  int id = 0;
  for (double y = 0.6; y < 6.0; y += 1.0)
  {
    for (double x = 0.6; x < 8.0; x += 1.0)
    {
      if (std::abs(y - 3.0) > 0.4 || x > 5.4)
      {
        roadmap.addNode(id, x, y);
        if (id > 0)
        {
          roadmap.addEdge(id - 1, id);
        }
        ++id;
      }
    }
  }
  roadmap.save(dir.file("drawn_roadmap.yaml"));
}

/// The marker lines ("  - {id: ...}") of a marker map file.
std::vector<std::string> markerLines(const std::string& path)
{
  std::vector<std::string> lines;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);)
  {
    if (line.rfind("  - {id:", 0) == 0)
    {
      lines.push_back(line);
    }
  }
  return lines;
}
}  // namespace

TEST(MarkerTool, MarkersForThePaperRoomCoverItsRoadmapAsTheShippedOnesDo)
{
  const TempDir dir("uav_marker_tool_test");
  const std::string out = dir.file("paper_room_markers.yaml");
  const ToolRun run = runTool("marker_tool", "--map " + source("maps/paper_room.yaml") + " --roadmap " +
                                                 source("maps/paper_room_roadmap.yaml") + " --out " + out +
                                                 " --sheets " + dir.file("sheets") + " --seed 3");
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const nlohmann::json result = jsonOf(run);
  const MarkerCoverage placed = coverageOf(source("maps/paper_room.yaml"), out, source("maps/paper_room_roadmap.yaml"));
  const MarkerCoverage shipped = coverageOf(source("maps/paper_room.yaml"), source("maps/paper_room_markers.yaml"),
                                            source("maps/paper_room_roadmap.yaml"));
  EXPECT_GE(placed.covered, shipped.covered);  // 27 of 28 (test_shipped_files' floor)
  EXPECT_EQ(result["coverage"]["covered"].get<std::size_t>(), placed.covered);
  EXPECT_EQ(result["coverage"]["states"].get<int>(), 28);
  EXPECT_GE(result["coverage"]["min_markers_seen"].get<int>(), 2);
  EXPECT_NE(run.err.find("states see two markers in one field of view"), std::string::npos) << run.err;
  const std::size_t markers = result["markers"].get<std::size_t>();
  EXPECT_EQ(markers, MarkerMap::loadYaml(out).markers().size());
  EXPECT_EQ(result["sheets"].get<std::size_t>(), markers);
  for (std::size_t id = 0; id < markers; ++id)
  {
    EXPECT_GT(std::filesystem::file_size(dir.file("sheets/marker_" + std::to_string(id) + ".png")), 1000u) << id;
  }
  // Its own output passes its validation.
  const ToolRun check = runTool("marker_tool", "--map " + source("maps/paper_room.yaml") + " --validate " + out +
                                                   " --roadmap " + source("maps/paper_room_roadmap.yaml"));
  ASSERT_EQ(check.exit_code, 0) << check.out << check.err;
  EXPECT_EQ(jsonOf(check)["problem_count"].get<int>(), 0);
  EXPECT_EQ(jsonOf(check)["coverage"]["covered"].get<std::size_t>(), placed.covered);
}

// The shipped office marker map came from scripts/generate_maps.py's rule with the default options.
TEST(MarkerTool, ReproducesTheShippedOfficeMarkerMap)
{
  const TempDir dir("uav_marker_tool_test");
  const std::string out = dir.file("office_markers.yaml");
  const ToolRun run = runTool("marker_tool", "--map " + source("maps/office.yaml") + " --roadmap " +
                                                 source("maps/office_roadmap.yaml") + " --out " + out);
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const std::vector<std::string> shipped = markerLines(source("maps/office_markers.yaml"));
  EXPECT_EQ(shipped.size(), 209u);
  EXPECT_EQ(markerLines(out), shipped);
  EXPECT_EQ(jsonOf(run)["dictionary"], "DICT_4X4_250");
  EXPECT_EQ(jsonOf(run)["coverage"]["covered"].get<int>(), 500);
}

TEST(MarkerTool, MarkersForADrawnMapCoverEveryState)
{
  const TempDir dir("uav_marker_tool_test");
  drawMapAndRoadmap(dir);
  const std::string out = dir.file("drawn_markers.yaml");
  const ToolRun run = runTool("marker_tool", "--map " + dir.file("drawn.yaml") + " --roadmap " +
                                                 dir.file("drawn_roadmap.yaml") + " --out " + out);
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const MarkerCoverage coverage = coverageOf(dir.file("drawn.yaml"), out, dir.file("drawn_roadmap.yaml"));
  EXPECT_EQ(coverage.covered, coverage.markers_seen.size()) << run.out;
  EXPECT_GE(coverage.markers_seen.size(), 30u);
  EXPECT_EQ(jsonOf(run)["dictionary"], "DICT_4X4_50");
}

TEST(MarkerTool, ValidationNamesEveryBadMarker)
{
  const TempDir dir("uav_marker_tool_test");
  const std::string markers = dir.file("hand_written.yaml");
  // paper_room's south wall's inner face is at y = -0.9 (facing +y), its central wall spans y in [2.5, 3.5].
  std::ofstream(markers) << "dictionary: DICT_4X4_50\nmarkers:\n"
                            "  - {id: 0, x: 2.0, y: -0.9, yaw: 1.5707963, size_m: 0.2}\n"
                            "  - {id: 1, x: 0.0, y: 3.0, yaw: 1.5707963, size_m: 0.2}\n"
                            "  - {id: 2, x: 3.0, y: -0.9, yaw: -1.5707963, size_m: 0.2}\n"
                            "  - {id: 0, x: 1.0, y: -0.9, yaw: 1.5707963, size_m: 0.2}\n"
                            "  - {id: 77, x: 4.0, y: -0.9, yaw: 1.5707963, size_m: 0.2}\n";
  const ToolRun run = runTool("marker_tool", "--map " + source("maps/paper_room.yaml") + " --validate " + markers);
  EXPECT_EQ(run.exit_code, 2) << run.out << run.err;
  const nlohmann::json result = jsonOf(run);
  EXPECT_EQ(result["problem_count"].get<int>(), 4) << run.out;
  for (const std::string fragment : {"(id 1): is inside a wall", "(id 2): faces a wall", "(id 0): duplicate id",
                                     "(id 77): id is outside DICT_4X4_50"})
  {
    EXPECT_NE(run.err.find(fragment), std::string::npos) << fragment << " not in " << run.err;
  }
}

TEST(MarkerTool, ThePdfSheetsHaveAPagePerMarkerAtTheMarkersPrintedSize)
{
  const TempDir dir("uav_marker_tool_test");
  const std::string markers = dir.file("two_sizes.yaml");
  std::ofstream(markers) << "dictionary: DICT_4X4_50\nmarkers:\n"
                            "  - {id: 0, x: 2.0, y: -0.9, yaw: 1.5707963, size_m: 0.2}\n"
                            "  - {id: 3, x: 3.0, y: -0.9, yaw: 1.5707963, size_m: 0.1}\n";
  const ToolRun run = runTool("marker_tool", "--map " + source("maps/paper_room.yaml") + " --validate " + markers +
                                                 " --sheets " + dir.file("sheets"));
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const nlohmann::json result = jsonOf(run);
  EXPECT_EQ(result["sheets_pdf"], dir.file("sheets/marker_sheets.pdf"));
  EXPECT_EQ(result["sheets_pdf_pages"].get<int>(), 2);

  std::ifstream in(dir.file("sheets/marker_sheets.pdf"), std::ios::binary);
  const std::string pdf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(pdf.size(), 500u);
  EXPECT_EQ(pdf.substr(0, 7), "%PDF-1.");
  EXPECT_NE(pdf.find("%%EOF", pdf.size() - 16), std::string::npos) << "no trailer";
  EXPECT_NE(pdf.find("startxref"), std::string::npos);
  const std::regex page(R"(/Type\s*/Page[^s])");
  EXPECT_EQ(std::distance(std::sregex_iterator(pdf.begin(), pdf.end(), page), std::sregex_iterator()), 2);

  // Each page is the black square (6 cells of DICT_4X4: 4 data bits and the border) and one cell of quiet zone on
  // either side, in points (72 per inch): 0.2 m * 8 / 6 = 755.9 pt, 0.1 m * 8 / 6 = 377.95 pt.
  const std::regex media_box(R"(/MediaBox\s*\[\s*0\s+0\s+([0-9.]+)\s+([0-9.]+)\s*\])");
  std::vector<double> widths;
  std::vector<double> heights;
  for (auto it = std::sregex_iterator(pdf.begin(), pdf.end(), media_box); it != std::sregex_iterator(); ++it)
  {
    widths.push_back(std::stod((*it)[1]));
    heights.push_back(std::stod((*it)[2]));
  }
  ASSERT_EQ(widths.size(), 2u) << "one /MediaBox per page";
  const double points_per_m = 72.0 / 0.0254;
  EXPECT_NEAR(widths[0], 0.2 * 8.0 / 6.0 * points_per_m, 0.01);
  EXPECT_NEAR(widths[1], 0.1 * 8.0 / 6.0 * points_per_m, 0.01);
  EXPECT_GT(heights[0], widths[0]);  // the text under the square
  EXPECT_GT(heights[1], widths[1]);
}

TEST(MarkerTool, BadInputIsAClearErrorNamingTheFile)
{
  const TempDir dir("uav_marker_tool_test");
  ToolRun run = runTool("marker_tool", "--map " + source("maps/paper_room.yaml") +
                                           " --roadmap /nonexistent/roadmap.yaml --out " + dir.file("never.yaml"));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("/nonexistent/roadmap.yaml"), std::string::npos) << run.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("never.yaml")));
  run = runTool("marker_tool", "--map /nonexistent/map.yaml --validate " + source("maps/paper_room_markers.yaml"));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("/nonexistent/map.yaml"), std::string::npos) << run.err;
  run = runTool("marker_tool", "--map " + source("maps/paper_room.yaml") + " --validate /nonexistent/markers.yaml");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("/nonexistent/markers.yaml"), std::string::npos) << run.err;
  run = runTool("marker_tool", "--map " + source("maps/paper_room.yaml") + " --out " + dir.file("never.yaml"));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("--roadmap"), std::string::npos) << run.err;
}
