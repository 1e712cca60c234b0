#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "uav_mdp_nav/core/map/footprint_collision.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"
#include "uav_mdp_nav/core/roadmap/roadmap.h"
#include "temp_dir.h"

namespace
{
using uav_mdp_nav::core::CellIndex;
using uav_mdp_nav::core::DistanceFieldChecker;
using uav_mdp_nav::core::FclCollisionChecker;
using uav_mdp_nav::core::OccupancyMap;
using uav_mdp_nav::core::Roadmap;
using uav_mdp_nav::core::RoadmapError;
using uav_mdp_nav::core::RoadmapProblem;

std::string sourcePath(const std::string& relative)
{
  return std::string(UAV_SOURCE_DIR) + "/" + relative;
}

/// A fresh temporary directory per test, removed afterwards.
class RoadmapFileTest : public ::testing::Test
{
protected:
  std::string write(const std::string& body)
  {
    const std::string path = (dir_ / "roadmap.yaml").string();
    std::ofstream(path) << body;
    return path;
  }

  /// Expects RoadmapError naming the file and every given fragment (field names, entry index).
  void expectError(const std::string& body, const std::vector<std::string>& fragments)
  {
    const std::string path = write(body);
    try
    {
      Roadmap::load(path);
      FAIL() << "expected RoadmapError for:\n" << body;
    }
    catch (const RoadmapError& e)
    {
      const std::string message = e.what();
      EXPECT_NE(message.find(path), std::string::npos) << message;
      for (const auto& fragment : fragments)
      {
        EXPECT_NE(message.find(fragment), std::string::npos) << "'" << fragment << "' not in: " << message;
      }
    }
  }

  const uav_mdp_nav::test::TempDir temp_{"uav_roadmap_test"};
  const std::filesystem::path dir_ = temp_.path();
};

bool bitEqual(double a, double b)
{
  return std::memcmp(&a, &b, sizeof(double)) == 0;
}

TEST_F(RoadmapFileTest, RoundTripIsBitExact)
{
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> coord(-1e3, 1e3);
  Roadmap original("odom_test");
  for (int i = 0; i < 200; ++i)
  {
    original.addNode(3 * i + 7, coord(rng), coord(rng) * 1e-7);  // non-contiguous ids, awkward magnitudes
  }
  original.addNode(-5, 0.1, 1.0 / 3.0);
  for (int i = 0; i + 1 < 200; ++i)
  {
    original.addEdge(3 * i + 7, 3 * (i + 1) + 7);
  }
  original.addEdge(-5, 7, 0.30000000000000004);
  const std::string path = (dir_ / "round.yaml").string();
  original.save(path);
  const Roadmap loaded = Roadmap::load(path);
  EXPECT_EQ(loaded.frameId(), "odom_test");
  ASSERT_EQ(loaded.nodeCount(), original.nodeCount());
  ASSERT_EQ(loaded.edgeCount(), original.edgeCount());
  for (std::size_t i = 0; i < original.nodeCount(); ++i)
  {
    EXPECT_EQ(loaded.nodes()[i].id, original.nodes()[i].id);
    EXPECT_TRUE(bitEqual(loaded.nodes()[i].x, original.nodes()[i].x));
    EXPECT_TRUE(bitEqual(loaded.nodes()[i].y, original.nodes()[i].y));
  }
  for (std::size_t i = 0; i < original.edgeCount(); ++i)
  {
    EXPECT_EQ(loaded.edges()[i].from, original.edges()[i].from);
    EXPECT_EQ(loaded.edges()[i].to, original.edges()[i].to);
    EXPECT_TRUE(bitEqual(loaded.edges()[i].length_m, original.edges()[i].length_m));
  }
}

TEST(Roadmap, AdjacencyAndComponents)
{
  Roadmap roadmap;
  EXPECT_EQ(roadmap.componentCount(), 0u);
  for (int id : {10, 20, 30, 40, 50})
  {
    roadmap.addNode(id, id * 0.1, 0.0);
  }
  EXPECT_EQ(roadmap.componentCount(), 5u);
  roadmap.addEdge(10, 20);
  roadmap.addEdge(30, 20, 2.5);
  EXPECT_EQ(roadmap.componentCount(), 3u);
  roadmap.addEdge(40, 50);
  EXPECT_EQ(roadmap.componentCount(), 2u);
  EXPECT_NEAR(roadmap.edges()[0].length_m, 1.0, 1e-12);
  EXPECT_TRUE(roadmap.hasEdge(20, 10));
  EXPECT_FALSE(roadmap.hasEdge(10, 30));
  EXPECT_EQ(roadmap.neighbours(20), (std::vector<int>{10, 30}));
  EXPECT_EQ(roadmap.incidentEdges(20).size(), 2u);
  EXPECT_THROW(roadmap.addEdge(10, 20), RoadmapError);  // duplicate, either direction
  EXPECT_THROW(roadmap.addEdge(20, 10), RoadmapError);
  EXPECT_THROW(roadmap.addEdge(10, 10), RoadmapError);
  EXPECT_THROW(roadmap.addEdge(10, 99), RoadmapError);
  EXPECT_THROW(roadmap.addEdge(10, 40, -1.0), RoadmapError);
  EXPECT_THROW(roadmap.addEdge(10, 40, std::nan("")), RoadmapError);
  EXPECT_THROW(roadmap.addNode(10, 0.0, 0.0), RoadmapError);
  EXPECT_THROW(roadmap.node(99), RoadmapError);
}

const char* kHeader = "frame_id: map\n";

TEST_F(RoadmapFileTest, LoadRejectsBadInput)
{
  const std::string nodes = "nodes:\n  - {id: 0, x: 0, y: 0}\n  - {id: 1, x: 1, y: 0}\n";
  expectError("nodes: []\nedges: []\n", {"frame_id", "missing"});
  expectError(std::string(kHeader) + "edges: []\n", {"nodes", "missing"});
  expectError(std::string(kHeader) + nodes, {"edges", "missing"});
  expectError(std::string(kHeader) + "nodes: 3\nedges: []\n", {"nodes", "list"});
  expectError(std::string(kHeader) + nodes + "  - {id: 0, x: 2, y: 0}\nedges: []\n", {"nodes[2]", "'id'", "duplicate"});
  expectError(std::string(kHeader) + "nodes:\n  - {id: 0, y: 0}\nedges: []\n", {"nodes[0]", "'x'"});
  expectError(std::string(kHeader) + "nodes:\n  - {id: 0.5, x: 0, y: 0}\nedges: []\n", {"nodes[0]", "'id'"});
  // Found by fuzz_roadmap: an entry that is not a mapping escaped as yaml-cpp's own error, without the file.
  expectError(std::string(kHeader) + "nodes:\n  - 7\nedges: []\n", {"nodes[0]", "mapping"});
  expectError(std::string(kHeader) + nodes + "edges:\n  - [0, 1]\n", {"edges[0]", "mapping"});
  expectError(std::string(kHeader) + "nodes:\n  - {id: 0, x: .nan, y: 0}\nedges: []\n", {"nodes[0]", "'x'", "finite"});
  expectError(std::string(kHeader) + nodes +
                  "edges:\n  - {from: 0, to: 1, length_m: 1}\n  - {from: 0, to: 7, "
                  "length_m: 1}\n",
              {"edges[1]", "'to'", "unknown", "7"});
  expectError(std::string(kHeader) + nodes + "edges:\n  - {from: 1, to: 1, length_m: 0}\n",
              {"edges[0]", "'from'", "self"});
  expectError(std::string(kHeader) + nodes + "edges:\n  - {from: 0, to: 1, length_m: -2}\n",
              {"edges[0]", "'length_m'"});
  expectError(std::string(kHeader) + nodes + "edges:\n  - {from: 0, to: 1, length_m: .nan}\n",
              {"edges[0]", "'length_m'"});
  expectError(std::string(kHeader) + nodes + "edges:\n  - {from: 9, to: 1, length_m: 1}\n",
              {"edges[0]", "'from'", "unknown", "9"});
  expectError(std::string(kHeader) + nodes + "edges:\n  - {from: 0, to: 1}\n", {"edges[0]", "'length_m'"});
  expectError(std::string(kHeader) + nodes + "edges:\n  - {to: 1, length_m: 1}\n", {"edges[0]", "'from'"});
  expectError(std::string(kHeader) + nodes +
                  "edges:\n  - {from: 0, to: 1, length_m: 1}\n  - {from: 1, to: 0, "
                  "length_m: 1}\n",
              {"edges[1]", "duplicate", "1-0"});
  expectError("[1, 2]\n", {"mapping"});
  expectError("nodes: [\n", {"YAML"});
  try
  {
    Roadmap::load((dir_ / "absent.yaml").string());
    FAIL();
  }
  catch (const RoadmapError& e)
  {
    EXPECT_NE(std::string(e.what()).find("cannot be opened"), std::string::npos);
  }
}

TEST(Roadmap, ValidateAgainstMapNamesOffenders)
{
  OccupancyMap map(60, 60, 0.05, 0.0, 0.0);  // 3 x 3 m
  for (int iy = 20; iy < 40; ++iy)
  {
    for (int ix = 20; ix < 40; ++ix)
    {
      map.setValue(CellIndex{ix, iy}, uav_mdp_nav::core::kCellOccupied);  // block [1, 2] x [1, 2]
    }
  }
  Roadmap roadmap;
  roadmap.addNode(1, 0.5, 0.5);
  roadmap.addNode(2, 2.5, 0.5);
  roadmap.addNode(3, 1.5, 1.5);  // inside the block
  roadmap.addNode(4, 0.5, 2.5);
  roadmap.addEdge(1, 2);  // free: 0.5 m below the block
  roadmap.addEdge(2, 4);  // crosses the block
  roadmap.addEdge(1, 4);  // free
  const FclCollisionChecker fcl_checker(map, 0.25);
  const DistanceFieldChecker field(map, 0.25);
  for (const uav_mdp_nav::core::FootprintChecker* checker :
       {static_cast<const uav_mdp_nav::core::FootprintChecker*>(&fcl_checker),
        static_cast<const uav_mdp_nav::core::FootprintChecker*>(&field)})
  {
    const auto problems = uav_mdp_nav::core::validateAgainstMap(roadmap, *checker);
    ASSERT_EQ(problems.size(), 2u);
    EXPECT_EQ(problems[0].kind, RoadmapProblem::Kind::NodeInCollision);
    EXPECT_EQ(problems[0].node_id, 3);
    EXPECT_NE(problems[0].message.find("node 3"), std::string::npos);
    EXPECT_EQ(problems[1].kind, RoadmapProblem::Kind::EdgeInCollision);
    EXPECT_EQ(problems[1].node_id, 2);
    EXPECT_EQ(problems[1].to_id, 4);
    EXPECT_NE(problems[1].message.find("edge 2-4"), std::string::npos);
  }
}

/// Every shipped roadmap: loads, lengths Euclidean, connected, every node and edge free for the 0.25 m disc.
void checkShippedRoadmap(const std::string& name, std::size_t min_nodes)
{
  const OccupancyMap map = OccupancyMap::loadFromYaml(sourcePath("maps/" + name + ".yaml"));
  const Roadmap roadmap = Roadmap::load(sourcePath("maps/" + name + "_roadmap.yaml"));
  const FclCollisionChecker fcl_checker(map, 0.25);
  EXPECT_GE(roadmap.nodeCount(), min_nodes) << name;
  EXPECT_EQ(roadmap.componentCount(), 1u) << name;
  const auto problems = uav_mdp_nav::core::validateAgainstMap(roadmap, fcl_checker);
  for (const auto& p : problems)
  {
    ADD_FAILURE() << name << ": " << p.message;
  }
  for (const auto& e : roadmap.edges())
  {
    const auto& a = roadmap.node(e.from);
    const auto& b = roadmap.node(e.to);
    EXPECT_NEAR(e.length_m, std::hypot(b.x - a.x, b.y - a.y), 1e-3) << name << " edge " << e.from << "-" << e.to;
  }
}

TEST(ShippedRoadmaps, PaperRoomIsValid)
{
  checkShippedRoadmap("paper_room", 28);
}

TEST(ShippedRoadmaps, OfficeIsValid)
{
  checkShippedRoadmap("office", 100);
}

TEST(ShippedRoadmaps, CorridorIsValid)
{
  checkShippedRoadmap("corridor", 100);
}

/// Breadth-first reachability avoiding a set of nodes.
bool reachable(const Roadmap& roadmap, int from, int to, const std::set<int>& banned)
{
  std::set<int> seen{from};
  std::vector<int> frontier{from};
  while (!frontier.empty())
  {
    const int n = frontier.back();
    frontier.pop_back();
    if (n == to)
    {
      return true;
    }
    for (const int m : roadmap.neighbours(n))
    {
      if (banned.count(m) == 0 && seen.insert(m).second)
      {
        frontier.push_back(m);
      }
    }
  }
  return false;
}

TEST(ShippedRoadmaps, PaperRoomHasNarrowGapAndDetour)
{
  const OccupancyMap map = OccupancyMap::loadFromYaml(sourcePath("maps/paper_room.yaml"));
  const Roadmap roadmap = Roadmap::load(sourcePath("maps/paper_room_roadmap.yaml"));
  // States numbered 0..27 as in the paper's Table I.
  ASSERT_EQ(roadmap.nodeCount(), 28u);
  for (int id = 0; id < 28; ++id)
  {
    EXPECT_TRUE(roadmap.hasNode(id)) << id;
  }
  // State 12 sits in the west gap: a 0.25 m disc fits with less than 0.2 m to spare, the larger disc of 0.42 m not.
  const FclCollisionChecker loose(map, 0.25);
  const FclCollisionChecker tight(map, 0.42);
  const auto& gap = roadmap.node(12);
  EXPECT_TRUE(loose.isFree(gap.x, gap.y));
  EXPECT_FALSE(tight.isFree(gap.x, gap.y));
  EXPECT_TRUE(roadmap.hasEdge(8, 12));
  EXPECT_TRUE(roadmap.hasEdge(12, 14));
  // The middle gap (state 27) leaves 0.30 m to spare: a 0.5 m disc fits, a 0.6 m one does not.
  const auto& middle = roadmap.node(27);
  EXPECT_TRUE(FclCollisionChecker(map, 0.5).isFree(middle.x, middle.y));
  EXPECT_FALSE(FclCollisionChecker(map, 0.6).isFree(middle.x, middle.y));
  EXPECT_TRUE(roadmap.hasEdge(9, 27));
  EXPECT_TRUE(roadmap.hasEdge(27, 16));
  // The detour state 13 has ample room: a 0.8 m disc fits.
  const FclCollisionChecker wide(map, 0.8);
  EXPECT_TRUE(wide.isFree(roadmap.node(13).x, roadmap.node(13).y));
  // Start 0 -> goal 15 is reachable through each of the three ways across the central wall alone.
  EXPECT_TRUE(reachable(roadmap, 0, 15, {27, 13}));
  EXPECT_TRUE(reachable(roadmap, 0, 15, {12, 13}));
  EXPECT_TRUE(reachable(roadmap, 0, 15, {12, 27}));
  EXPECT_FALSE(reachable(roadmap, 0, 15, {12, 13, 27}));  // nothing else crosses the wall's row
}

}  // namespace
