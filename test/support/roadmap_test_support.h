#pragma once

// A small hand-made roadmap shared by the tests that turn plans into arrows, paths and messages; the PRM tests'
// fixture and roadmap comparison.
#include <cstring>

#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include "uav_mdp_nav/core/roadmap/prm_builder.h"
#include "uav_mdp_nav/core/roadmap/roadmap.h"

namespace uav_mdp_nav
{
namespace test
{
/// States 4 at (0, 0), 7 at (2, 0) and 9 at (2, 2), edges 4-7 and 7-9: an L with a right-angle turn at 7.
inline core::Roadmap threeStateRoadmap()
{
  core::Roadmap roadmap;
  roadmap.addNode(4, 0.0, 0.0);
  roadmap.addNode(7, 2.0, 0.0);
  roadmap.addNode(9, 2.0, 2.0);
  roadmap.addEdge(4, 7);
  roadmap.addEdge(7, 9);
  return roadmap;
}

/// Tests that build PRMs: OMPL quiet but for warnings, its global RNG seeded once before any OMPL object exists.
class PrmTest : public ::testing::Test
{
protected:
  static void SetUpTestSuite()
  {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    core::seedOmplOnce(42);
  }
};

/// Same states (ids, bit-identical coordinates) and edges in the same order.
inline bool sameRoadmap(const core::Roadmap& a, const core::Roadmap& b)
{
  if (a.nodeCount() != b.nodeCount() || a.edgeCount() != b.edgeCount())
  {
    return false;
  }
  for (std::size_t i = 0; i < a.nodeCount(); ++i)
  {
    if (a.nodes()[i].id != b.nodes()[i].id || std::memcmp(&a.nodes()[i].x, &b.nodes()[i].x, sizeof(double)) != 0 ||
        std::memcmp(&a.nodes()[i].y, &b.nodes()[i].y, sizeof(double)) != 0)
    {
      return false;
    }
  }
  for (std::size_t i = 0; i < a.edgeCount(); ++i)
  {
    if (a.edges()[i].from != b.edges()[i].from || a.edges()[i].to != b.edges()[i].to)
    {
      return false;
    }
  }
  return true;
}

}  // namespace test
}  // namespace uav_mdp_nav
