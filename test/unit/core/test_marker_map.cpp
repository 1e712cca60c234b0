#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "uav_mdp_nav/core/localization/marker_map.h"
#include "paper_room.h"
#include "temp_dir.h"

namespace
{
using namespace uav_mdp_nav::core;

/// Writes text to a temporary YAML file and returns its path.
std::string writeYaml(const std::string& name, const std::string& text)
{
  static const uav_mdp_nav::test::TempDir dir("uav_marker_map_test");
  const std::string path = dir.file(name + ".yaml");
  std::ofstream(path) << text;
  return path;
}

/// Loads text and expects an error message containing every fragment (the file name is always one).
void expectLoadError(const std::string& name, const std::string& text, const std::vector<std::string>& fragments)
{
  const std::string path = writeYaml(name, text);
  try
  {
    MarkerMap::loadYaml(path);
    ADD_FAILURE() << name << ": loaded without error";
  }
  catch (const std::runtime_error& e)
  {
    const std::string message = e.what();
    EXPECT_NE(message.find(path), std::string::npos) << name << ": " << message;
    for (const std::string& fragment : fragments)
    {
      EXPECT_NE(message.find(fragment), std::string::npos) << name << ": '" << fragment << "' not in: " << message;
    }
  }
}
}  // namespace

TEST(MarkerMap, LoadsTheShippedPaperRoomLayout)
{
  const MarkerMap& map = *uav_mdp_nav::test::paperRoom().markers;
  EXPECT_EQ(map.dictionaryName(), "DICT_4X4_50");
  ASSERT_GE(map.markers().size(), 16u);
  for (const MarkerPose& m : map.markers())
  {
    // On an inner wall face of the 6 m x 8 m room (x in [-0.9, 4.9], y in [-0.9, 6.9]), facing inward. That the
    // faces agree with the occupancy map is test_shipped_files' job.
    const bool on_wall = m.x == -0.9 || m.x == 4.9 || m.y == -0.9 || m.y == 6.9;
    EXPECT_TRUE(on_wall) << "marker " << m.id;
    const double inward_x = m.x == -0.9 ? 1.0 : (m.x == 4.9 ? -1.0 : 0.0);
    const double inward_y = m.y == -0.9 ? 1.0 : (m.y == 6.9 ? -1.0 : 0.0);
    EXPECT_GT(std::cos(m.yaw) * inward_x + std::sin(m.yaw) * inward_y, 0.99) << "marker " << m.id;
    EXPECT_GE(m.size_m, 0.15);
    EXPECT_LE(m.size_m, 0.2);
  }
}

TEST(MarkerMap, LookupByIdAndOptionalHeight)
{
  const std::string path = writeYaml("ok", R"(dictionary: DICT_4X4_50
markers:
  - {id: 3, x: 1.0, y: 0.0, yaw: 1.57, size_m: 0.2}
  - {id: 7, x: 0.0, y: 2.0, yaw: 0.0, size_m: 0.15, z: 1.4}
)");
  const MarkerMap map = MarkerMap::loadYaml(path);
  ASSERT_NE(map.find(3), nullptr);
  EXPECT_DOUBLE_EQ(map.find(3)->x, 1.0);
  EXPECT_DOUBLE_EQ(map.find(3)->heightOr(0.9), 0.9);
  ASSERT_NE(map.find(7), nullptr);
  EXPECT_DOUBLE_EQ(map.find(7)->heightOr(0.9), 1.4);
  EXPECT_DOUBLE_EQ(map.find(7)->size_m, 0.15);
  EXPECT_EQ(map.find(4), nullptr);
  EXPECT_EQ(map.find(-1), nullptr);
}

TEST(MarkerMap, MalformedFilesNameTheFileAndField)
{
  expectLoadError("empty_file", "", {"top level"});
  try
  {
    MarkerMap::loadYaml("/nonexistent/markers.yaml");
    ADD_FAILURE() << "missing file loaded";
  }
  catch (const std::runtime_error& e)
  {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/markers.yaml"), std::string::npos);
  }
  expectLoadError("syntax", "dictionary: [DICT_4X4_50\nmarkers: {", {"parse"});
  expectLoadError("no_dictionary", "markers: []\n", {"dictionary"});
  expectLoadError("unknown_dictionary", "dictionary: DICT_9X9_7\nmarkers: []\n", {"dictionary", "DICT_9X9_7"});
  expectLoadError("no_markers", "dictionary: DICT_4X4_50\n", {"markers"});
  expectLoadError("markers_not_list", "dictionary: DICT_4X4_50\nmarkers: 3\n", {"markers"});
  expectLoadError("entry_not_map", "dictionary: DICT_4X4_50\nmarkers: [5]\n", {"markers[0]"});
  expectLoadError("missing_x", "dictionary: DICT_4X4_50\nmarkers:\n  - {id: 1, y: 0, yaw: 0, size_m: 0.2}\n",
                  {"markers[0]", "'x'"});
  expectLoadError("missing_size",
                  "dictionary: DICT_4X4_50\nmarkers:\n  - {id: 1, x: 0, y: 0, yaw: 0, size_m: 0.2}\n"
                  "  - {id: 2, x: 0, y: 1, yaw: 0}\n",
                  {"markers[1]", "'size_m'"});
  expectLoadError("not_a_number",
                  "dictionary: DICT_4X4_50\nmarkers:\n  - {id: 1, x: left, y: 0, yaw: 0, size_m: 0.2}\n",
                  {"markers[0]", "'x'", "not a number"});
  expectLoadError("nan_yaw", "dictionary: DICT_4X4_50\nmarkers:\n  - {id: 1, x: 0, y: 0, yaw: .nan, size_m: 0.2}\n",
                  {"markers[0]", "'yaw'", "finite"});
  expectLoadError("inf_z", "dictionary: DICT_4X4_50\nmarkers:\n  - {id: 1, x: 0, y: 0, yaw: 0, size_m: 0.2, z: .inf}\n",
                  {"markers[0]", "'z'", "finite"});
  expectLoadError("zero_size", "dictionary: DICT_4X4_50\nmarkers:\n  - {id: 1, x: 0, y: 0, yaw: 0, size_m: 0}\n",
                  {"markers[0]", "'size_m'", "> 0"});
  expectLoadError("negative_size", "dictionary: DICT_4X4_50\nmarkers:\n  - {id: 1, x: 0, y: 0, yaw: 0, size_m: -0.1}\n",
                  {"'size_m'"});
  expectLoadError("fractional_id",
                  "dictionary: DICT_4X4_50\nmarkers:\n  - {id: 1.5, x: 0, y: 0, yaw: 0, size_m: 0.2}\n",
                  {"markers[0]", "'id'", "integer"});
  // Found by fuzz_marker_map: an id beyond int's range was converted before it was checked.
  expectLoadError("huge_id",
                  "dictionary: DICT_4X4_50\nmarkers:\n  - {id: 666666666666666, x: 0, y: 0, yaw: 0, size_m: 0.2}\n",
                  {"markers[0]", "'id'", "non-negative integer"});
  expectLoadError("negative_id", "dictionary: DICT_4X4_50\nmarkers:\n  - {id: -3, x: 0, y: 0, yaw: 0, size_m: 0.2}\n",
                  {"markers[0]", "'id'", "non-negative integer"});
  expectLoadError("id_beyond_dictionary",
                  "dictionary: DICT_4X4_50\nmarkers:\n  - {id: 50, x: 0, y: 0, yaw: 0, size_m: 0.2}\n",
                  {"markers[0]", "'id'", "DICT_4X4_50"});
  expectLoadError("duplicate_id",
                  "dictionary: DICT_4X4_50\nmarkers:\n  - {id: 4, x: 0, y: 0, yaw: 0, size_m: 0.2}\n"
                  "  - {id: 5, x: 0, y: 1, yaw: 0, size_m: 0.2}\n  - {id: 4, x: 0, y: 2, yaw: 0, size_m: 0.2}\n",
                  {"markers[2]", "duplicate id 4", "markers[0]"});
  expectLoadError("top_level_list", "- 1\n- 2\n", {"top level"});
}

TEST(MarkerMap, ConstructorRejectsInvalidMarkers)
{
  EXPECT_THROW(MarkerMap("DICT_4X4_50", {{1, 0.0, 0.0, 0.0, 0.0, {}}}), std::invalid_argument);
  EXPECT_THROW(MarkerMap("NOPE", {}), std::invalid_argument);
  EXPECT_NO_THROW(MarkerMap("DICT_5X5_100", {{99, 0.0, 0.0, 0.0, 0.1, {}}}));
}
