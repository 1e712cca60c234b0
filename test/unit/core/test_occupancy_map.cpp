#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "uav_mdp_nav/core/map/occupancy_map.h"
#include "temp_dir.h"

namespace
{
using uav_mdp_nav::core::CellIndex;
using uav_mdp_nav::core::MapLoadError;
using uav_mdp_nav::core::OccupancyMap;

/// A fresh temporary directory per test, removed afterwards.
class OccupancyMapTest : public ::testing::Test
{
protected:
  /// Writes a binary PGM; `rows` listed top row first, as in the file.
  void writePgm(const std::string& name, const std::vector<std::vector<std::uint8_t>>& rows)
  {
    std::ofstream f(dir_ / name, std::ios::binary);
    f << "P5\n" << rows[0].size() << " " << rows.size() << "\n255\n";
    for (const auto& row : rows)
    {
      f.write(reinterpret_cast<const char*>(row.data()), static_cast<std::streamsize>(row.size()));
    }
  }

  std::string writeYaml(const std::string& body, const std::string& name = "map.yaml")
  {
    std::ofstream(dir_ / name) << body;
    return (dir_ / name).string();
  }

  /// Expects MapLoadError whose message names both the file and the field.
  void expectError(const std::string& yaml_path, const std::string& field)
  {
    try
    {
      OccupancyMap::loadFromYaml(yaml_path);
      FAIL() << "expected MapLoadError for field " << field;
    }
    catch (const MapLoadError& e)
    {
      const std::string message = e.what();
      EXPECT_NE(message.find(yaml_path), std::string::npos) << message;
      EXPECT_NE(message.find("'" + field + "'"), std::string::npos) << message;
    }
  }

  const uav_mdp_nav::test::TempDir temp_{"uav_map_test"};
  const std::filesystem::path dir_ = temp_.path();
};

const char* kGoodYaml =
    "image: tiny.pgm\nresolution: 0.1\norigin: [-1.0, 2.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n"
    "free_thresh: 0.196\n";

TEST_F(OccupancyMapTest, TrinaryValuesAndRowFlip)
{
  // Top row: occupied, unknown (p = 0.5), free. Bottom row: free, free, occupied.
  writePgm("tiny.pgm", {{0, 128, 254}, {254, 254, 0}});
  const OccupancyMap map = OccupancyMap::loadFromYaml(writeYaml(kGoodYaml));
  ASSERT_EQ(map.width(), 3);
  ASSERT_EQ(map.height(), 2);
  EXPECT_DOUBLE_EQ(map.resolution(), 0.1);
  EXPECT_DOUBLE_EQ(map.originX(), -1.0);
  EXPECT_DOUBLE_EQ(map.originY(), 2.0);
  // Grid row 0 is the image's bottom row.
  EXPECT_EQ(map.value(CellIndex{0, 0}), 0);
  EXPECT_EQ(map.value(CellIndex{2, 0}), 100);
  EXPECT_EQ(map.value(CellIndex{0, 1}), 100);
  EXPECT_EQ(map.value(CellIndex{1, 1}), -1);
  EXPECT_EQ(map.value(CellIndex{2, 1}), 0);
  EXPECT_TRUE(map.isBlocked(CellIndex{1, 1}));  // unknown is unsafe
  EXPECT_FALSE(map.isBlocked(CellIndex{0, 0}));
}

TEST_F(OccupancyMapTest, NegateSwapsFreeAndOccupied)
{
  writePgm("tiny.pgm", {{0, 255}});
  const std::string body = std::string(kGoodYaml).replace(std::string(kGoodYaml).find("negate: 0"), 9, "negate: 1");
  const OccupancyMap map = OccupancyMap::loadFromYaml(writeYaml(body));
  EXPECT_EQ(map.value(CellIndex{0, 0}), 0);
  EXPECT_EQ(map.value(CellIndex{1, 0}), 100);
}

TEST_F(OccupancyMapTest, ScaleAndRawModes)
{
  // p = (255 - v) / 255: v = 128 -> p = 0.498, between the thresholds.
  writePgm("tiny.pgm", {{128, 0, 250, 40}});
  const OccupancyMap scaled = OccupancyMap::loadFromYaml(writeYaml(std::string(kGoodYaml) + "mode: scale\n"));
  const double ratio = ((255.0 - 128.0) / 255.0 - 0.196) / (0.65 - 0.196);
  EXPECT_EQ(scaled.value(CellIndex{0, 0}), static_cast<std::int8_t>(1 + std::lround(98.0 * ratio)));
  EXPECT_EQ(scaled.value(CellIndex{1, 0}), 100);
  EXPECT_EQ(scaled.value(CellIndex{2, 0}), 0);
  const OccupancyMap raw = OccupancyMap::loadFromYaml(writeYaml(std::string(kGoodYaml) + "mode: raw\n"));
  EXPECT_EQ(raw.value(CellIndex{1, 0}), 0);
  EXPECT_EQ(raw.value(CellIndex{3, 0}), 40);
  EXPECT_EQ(raw.value(CellIndex{0, 0}), -1);  // > 100 cannot be an occupancy
}

TEST_F(OccupancyMapTest, ThresholdsAreStrict)
{
  // v = 51 -> p = 0.8 exactly; with occupied_thresh 0.8 it is not occupied (map_server uses p > thresh).
  writePgm("tiny.pgm", {{51, 0}});
  const OccupancyMap map = OccupancyMap::loadFromYaml(writeYaml(
      "image: tiny.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.8\nfree_thresh: 0.1\n"));
  EXPECT_EQ(map.value(CellIndex{0, 0}), -1);
  EXPECT_EQ(map.value(CellIndex{1, 0}), 100);
}

TEST_F(OccupancyMapTest, WorldCellRoundTrip)
{
  writePgm("tiny.pgm", {{254, 254, 254}, {254, 254, 254}});
  const OccupancyMap map = OccupancyMap::loadFromYaml(writeYaml(kGoodYaml));
  const CellIndex c = map.worldToCell(-0.75, 2.15);
  EXPECT_EQ(c.ix, 2);
  EXPECT_EQ(c.iy, 1);
  double x = 0.0;
  double y = 0.0;
  map.cellCentre(c, x, y);
  EXPECT_NEAR(x, -0.75, 1e-12);
  EXPECT_NEAR(y, 2.15, 1e-12);
  EXPECT_FALSE(map.contains(map.worldToCell(-1.01, 2.05)));
  EXPECT_FALSE(map.contains(map.worldToCell(-0.95, 2.21)));
  EXPECT_TRUE(map.contains(map.worldToCell(-0.999, 2.001)));
}

TEST_F(OccupancyMapTest, ShippedPaperRoomLoads)
{
  const OccupancyMap map = OccupancyMap::loadFromYaml(std::string(UAV_SOURCE_DIR) + "/maps/paper_room.yaml");
  EXPECT_EQ(map.width(), 120);
  EXPECT_EQ(map.height(), 160);
  EXPECT_DOUBLE_EQ(map.resolution(), 0.05);
  // The central wall at y in [2.5, 3.5]: blocks x in [-0.1, 1.2] and [2.3, 3.0]; gaps west and in the middle.
  EXPECT_TRUE(map.isBlocked(map.worldToCell(1.0, 3.0)));
  EXPECT_TRUE(map.isBlocked(map.worldToCell(2.6, 3.0)));
  EXPECT_FALSE(map.isBlocked(map.worldToCell(-0.5, 3.0)));
  EXPECT_FALSE(map.isBlocked(map.worldToCell(1.75, 3.0)));
  EXPECT_FALSE(map.isBlocked(map.worldToCell(1.21, 3.0)));
  EXPECT_TRUE(map.isBlocked(map.worldToCell(1.19, 3.0)));
  EXPECT_TRUE(map.isBlocked(map.worldToCell(-0.95, 3.0)));  // west wall
  EXPECT_FALSE(map.isBlocked(map.worldToCell(0.0, 0.0)));
}

TEST_F(OccupancyMapTest, MissingYamlNamesFile)
{
  expectError((dir_ / "absent.yaml").string(), "<file>");
}

TEST_F(OccupancyMapTest, MissingOrUnreadableImage)
{
  expectError(writeYaml(kGoodYaml), "image");  // tiny.pgm not written
  std::ofstream(dir_ / "tiny.pgm") << "not an image";
  expectError(writeYaml(kGoodYaml), "image");
  expectError(writeYaml("resolution: 0.1\norigin: [0, 0, 0]\n"), "image");
}

TEST_F(OccupancyMapTest, BadResolution)
{
  writePgm("tiny.pgm", {{254}});
  for (const char* value : {"0", "-0.05", ".nan", "abc"})
  {
    expectError(writeYaml(std::string("image: tiny.pgm\nresolution: ") + value + "\norigin: [0, 0, 0]\n"),
                "resolution");
  }
  expectError(writeYaml("image: tiny.pgm\norigin: [0, 0, 0]\n"), "resolution");
}

TEST_F(OccupancyMapTest, BadThresholds)
{
  writePgm("tiny.pgm", {{254}});
  const std::string head = "image: tiny.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n";
  expectError(writeYaml(head + "occupied_thresh: 1.5\nfree_thresh: 0.1\n"), "occupied_thresh");
  expectError(writeYaml(head + "occupied_thresh: 0.6\nfree_thresh: -0.1\n"), "free_thresh");
  expectError(writeYaml(head + "occupied_thresh: 0.3\nfree_thresh: 0.3\n"), "free_thresh");
  expectError(writeYaml(head + "occupied_thresh: 0.2\nfree_thresh: 0.5\n"), "free_thresh");
}

TEST_F(OccupancyMapTest, BadOrigin)
{
  writePgm("tiny.pgm", {{254}});
  const std::string head = "image: tiny.pgm\nresolution: 0.1\n";
  expectError(writeYaml(head + "origin: [0, 0]\n"), "origin");
  expectError(writeYaml(head + "origin: [0, 0, 0, 0]\n"), "origin");
  expectError(writeYaml(head + "origin: [0, a, 0]\n"), "origin");
  expectError(writeYaml(head + "origin: 3\n"), "origin");
  expectError(writeYaml(head), "origin");
  expectError(writeYaml(head + "origin: [0, 0, 0.5]\n"), "origin");  // yaw not supported
}

TEST_F(OccupancyMapTest, UnknownModeAndBadNegate)
{
  writePgm("tiny.pgm", {{254}});
  expectError(writeYaml(std::string(kGoodYaml) + "mode: fuzzy\n"), "mode");
  const std::string head = "image: tiny.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n";
  expectError(writeYaml(head + "negate: maybe\n"), "negate");
}

TEST_F(OccupancyMapTest, ImagePathRelativeToYaml)
{
  std::filesystem::create_directories(dir_ / "sub");
  writePgm("sub/tiny.pgm", {{0}});
  const std::string yaml = writeYaml(kGoodYaml, "sub/map.yaml");
  EXPECT_EQ(OccupancyMap::loadFromYaml(yaml).value(CellIndex{0, 0}), 100);
}

}  // namespace
