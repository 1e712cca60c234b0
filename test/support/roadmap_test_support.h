#pragma once

// A small hand-made roadmap shared by the tests that turn plans into arrows, paths and messages.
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

}  // namespace test
}  // namespace uav_mdp_nav
