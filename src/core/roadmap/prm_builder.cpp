#include "uav_mdp_nav/core/roadmap/prm_builder.h"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/util/RandomNumbers.h>

#include "uav_mdp_nav/core/common/parallel.h"
#include "uav_mdp_nav/core/map/footprint_collision.h"
#include "uav_mdp_nav/core/map/free_space_regions.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"
#include "uav_mdp_nav/core/roadmap/seeded_samplers.h"

namespace uav_mdp_nav
{
namespace core
{
namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace
{
double stateX(const ob::State* s)
{
  return s->as<ob::RealVectorStateSpace::StateType>()->values[0];
}

double stateY(const ob::State* s)
{
  return s->as<ob::RealVectorStateSpace::StateType>()->values[1];
}

/// State validity on the distance field, with its conservative clearance for the maximum-clearance sampler.
class FieldValidityChecker : public ob::StateValidityChecker
{
public:
  FieldValidityChecker(const ob::SpaceInformationPtr& si, const DistanceFieldChecker& field)
    : ob::StateValidityChecker(si), field_(field)
  {
    specs_.clearanceComputationType = ob::StateValidityCheckerSpecs::BOUNDED_APPROXIMATE;
  }

  bool isValid(const ob::State* s) const override { return field_.isFree(stateX(s), stateY(s)); }

  double clearance(const ob::State* s) const override
  {
    return field_.clearance(stateX(s), stateY(s)) - field_.footprintRadius();
  }

private:
  const DistanceFieldChecker& field_;
};

/// Swept-footprint edge check on the distance field (replaces OMPL's discrete motion validator).
class SweptDiscMotionValidator : public ob::MotionValidator
{
public:
  SweptDiscMotionValidator(const ob::SpaceInformationPtr& si, const DistanceFieldChecker& field)
    : ob::MotionValidator(si), field_(field)
  {
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override
  {
    const bool ok = field_.isSegmentFree(stateX(s1), stateY(s1), stateX(s2), stateY(s2));
    ok ? ++valid_ : ++invalid_;
    return ok;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override
  {
    if (checkMotion(s1, s2))
    {
      return true;
    }
    // Walk at the sampling step to report the last free point, as OMPL's contract asks.
    const double length = std::hypot(stateX(s2) - stateX(s1), stateY(s2) - stateY(s1));
    const int steps = std::max(1, static_cast<int>(std::ceil(length / field_.segmentStep())));
    double last_t = 0.0;
    for (int i = 1; i <= steps; ++i)
    {
      const double t = static_cast<double>(i) / steps;
      if (!field_.isFree(stateX(s1) + t * (stateX(s2) - stateX(s1)), stateY(s1) + t * (stateY(s2) - stateY(s1))))
      {
        break;
      }
      last_t = t;
    }
    if (last_valid.first != nullptr)
    {
      si_->getStateSpace()->interpolate(s1, s2, last_t, last_valid.first);
    }
    last_valid.second = last_t;
    return false;
  }

private:
  const DistanceFieldChecker& field_;
};

}  // namespace

const char* toString(PrmParams::Planner planner)
{
  return planner == PrmParams::Planner::Prm ? "prm" : "prmstar";
}

void PrmParams::validate() const
{
  const std::string error = checkFields("PrmParams", *this).error();
  if (!error.empty())
  {
    throw std::invalid_argument(error);
  }
  if (node_count == 0 && !(time_budget_s > 0.0))
  {
    throw std::invalid_argument("PrmParams: node_count is 0 and time_budget_s <= 0: the build would never stop");
  }
  if (planner == Planner::Prm && !(connection_radius_m > 0.0) && k_nearest == 0)
  {
    throw std::invalid_argument("PrmParams: k_nearest must be >= 1 when connection_radius_m is not set");
  }
  if (planner == Planner::PrmStar && connection_radius_m > 0.0)
  {
    throw std::invalid_argument("PrmParams: connection_radius_m is not used by prmstar (its radius is automatic)");
  }
  if (!(edge_step_m > 0.0 && edge_step_m <= 0.05))
  {
    throw std::invalid_argument("PrmParams: edge_step_m must lie in (0, 0.05] m");
  }
}

PrmParams::Planner parsePlanner(const std::string& name)
{
  if (name == "prm")
  {
    return PrmParams::Planner::Prm;
  }
  if (name == "prmstar")
  {
    return PrmParams::Planner::PrmStar;
  }
  throw std::invalid_argument("unknown planner '" + name + "' (expected prm or prmstar)");
}

bool seedOmplOnce(std::uint32_t seed)
{
  static std::atomic<bool> seeded{false};
  if (seeded.exchange(true))
  {
    return false;
  }
  ompl::RNG::setSeed(seed);
  return true;
}

namespace
{
/// sample() calls in a row without a valid state after which a build stops growing: with OMPL's 100 draws per
/// call, 2e5 uniform draws, so free space under 1e-5 of the map's area may end the build early, and nothing spins.
constexpr unsigned long kMaxFailedSampleCalls = 2000;
/// Connecting growth adds states in chunks of at least this many (or an eighth of the roadmap) between checks.
constexpr std::size_t kConnectChunkStates = 50;

/// The roadmap in a PlannerData; with a verifier, nodes and edges it finds in collision are left out and counted.
Roadmap roadmapOf(const ob::PlannerData& data, const std::string& frame_id, const FclCollisionChecker* verifier,
                  PrmResult* counts)
{
  Roadmap roadmap(frame_id);
  const unsigned int vertex_count = data.numVertices();
  std::vector<int> node_id(vertex_count, -1);
  std::vector<char> node_ok(vertex_count, 1);
  if (verifier != nullptr)
  {
    parallelFor(vertex_count, 0,
                [&](std::size_t v)
                {
                  const ob::State* s = data.getVertex(static_cast<unsigned int>(v)).getState();
                  node_ok[v] = verifier->isFree(stateX(s), stateY(s)) ? 1 : 0;
                });
  }
  for (unsigned int v = 0; v < vertex_count; ++v)
  {
    if (!node_ok[v])
    {
      ++counts->nodes_rejected_by_fcl;
      continue;
    }
    const ob::State* s = data.getVertex(v).getState();
    node_id[v] = static_cast<int>(roadmap.nodeCount());
    roadmap.addNode(node_id[v], stateX(s), stateY(s));
  }

  // PlannerData stores both directions of each undirected PRM edge; keep u < w once.
  std::vector<std::pair<unsigned int, unsigned int>> candidates;
  std::vector<unsigned int> out;
  for (unsigned int u = 0; u < vertex_count; ++u)
  {
    data.getEdges(u, out);
    for (const unsigned int w : out)
    {
      if (u < w && node_id[u] >= 0 && node_id[w] >= 0)
      {
        candidates.emplace_back(u, w);
      }
    }
  }
  std::vector<char> edge_ok(candidates.size(), 1);
  if (verifier != nullptr)
  {
    parallelFor(candidates.size(), 0,
                [&](std::size_t i)
                {
                  const ob::State* a = data.getVertex(candidates[i].first).getState();
                  const ob::State* b = data.getVertex(candidates[i].second).getState();
                  edge_ok[i] = verifier->isSegmentFree(stateX(a), stateY(a), stateX(b), stateY(b)) ? 1 : 0;
                });
  }
  for (std::size_t i = 0; i < candidates.size(); ++i)
  {
    if (!edge_ok[i])
    {
      ++counts->edges_rejected_by_fcl;
      continue;
    }
    roadmap.addEdge(node_id[candidates[i].first], node_id[candidates[i].second]);
  }
  return roadmap;
}

/// Coverage of the planner's roadmap as it grows, read from its graph (no copy into a PlannerData or Roadmap).
RegionCoverage coverageOf(const og::PRM& planner, const FreeSpaceRegions& free_space, double min_region_area_m2)
{
  const og::PRM::Graph& graph = planner.getRoadmap();
  const auto state_of = boost::get(og::PRM::vertex_state_t(), graph);
  std::vector<RoadmapNode> nodes;
  nodes.reserve(boost::num_vertices(graph));
  for (const auto v : boost::make_iterator_range(boost::vertices(graph)))
  {
    const ob::State* s = state_of[v];
    nodes.push_back(RoadmapNode{static_cast<int>(v), stateX(s), stateY(s)});
  }
  std::vector<std::pair<std::size_t, std::size_t>> edges;
  edges.reserve(boost::num_edges(graph));
  for (const auto e : boost::make_iterator_range(boost::edges(graph)))
  {
    edges.emplace_back(boost::source(e, graph), boost::target(e, graph));
  }
  return regionCoverage(nodes, componentLabels(nodes.size(), edges), free_space, min_region_area_m2);
}

std::vector<SamplingBox> boxesOf(const RegionCoverage& coverage)
{
  std::vector<SamplingBox> boxes;
  for (const std::size_t r : coverage.disconnected)
  {
    const FreeSpaceRegion& region = coverage.regions[r];
    boxes.push_back(SamplingBox{region.min_x, region.min_y, region.max_x, region.max_y});
  }
  return boxes;
}

}  // namespace

PrmResult buildPrmRoadmap(const OccupancyMap& map, const DistanceFieldChecker& field,
                          const FclCollisionChecker* verifier, const PrmParams& params)
{
  params.validate();
  if (params.verify_with_fcl && verifier == nullptr)
  {
    throw std::invalid_argument("buildPrmRoadmap: verify_with_fcl needs an FclCollisionChecker");
  }
  // The field's own step governs the swept check; a builder asking for a finer one gets its own field copy.
  const DistanceFieldChecker* edge_field = &field;
  std::unique_ptr<DistanceFieldChecker> finer_field;
  if (params.edge_step_m < field.segmentStep())
  {
    finer_field = std::make_unique<DistanceFieldChecker>(map, field.footprintRadius(), params.edge_step_m);
    edge_field = finer_field.get();
  }
  const FreeSpaceRegions free_space(*edge_field);
  if (free_space.count() == 0)
  {
    char radius[32];
    std::snprintf(radius, sizeof(radius), "%.3g", edge_field->footprintRadius());
    throw RoadmapError(std::string("no free space for the footprint: no point of the map is farther than the ") +
                       radius + " m footprint radius from an obstacle, an unknown cell or the map's edge");
  }

  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, map.originX());
  bounds.setHigh(0, map.originX() + map.sizeX());
  bounds.setLow(1, map.originY());
  bounds.setHigh(1, map.originY() + map.sizeY());
  space->setBounds(bounds);

  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<FieldValidityChecker>(si, *edge_field));
  si->setMotionValidator(std::make_shared<SweptDiscMotionValidator>(si, *edge_field));
  auto sampler_slot = std::make_shared<std::shared_ptr<RoadmapSampler>>();
  const std::uint32_t seed = params.seed;
  const double narrow_stddev_m = params.narrow_stddev_m;
  si->setValidStateSamplerAllocator(
      [seed, narrow_stddev_m, sampler_slot](const ob::SpaceInformation* info)
      {
        *sampler_slot = std::make_shared<RoadmapSampler>(info, seed, narrow_stddev_m);
        return *sampler_slot;
      });
  si->setup();

  std::shared_ptr<og::PRM> planner;
  if (params.planner == PrmParams::Planner::PrmStar)
  {
    planner = std::make_shared<og::PRMstar>(si);
  }
  else
  {
    planner = std::make_shared<og::PRM>(si);
    if (params.connection_radius_m > 0.0)
    {
      // Fixed-radius strategy: OMPL ships only k-nearest ones for PRM.
      og::PRM* prm = planner.get();
      const double radius = params.connection_radius_m;
      auto neighbours = std::make_shared<std::vector<og::PRM::Vertex>>();
      planner->setConnectionStrategy([ prm, radius, neighbours ](const og::PRM::Vertex v) -> const auto& {
        prm->getNearestNeighbors()->nearestR(v, radius, *neighbours);
        return *neighbours;
      });
    }
    else
    {
      planner->setMaxNearestNeighbors(params.k_nearest);
    }
  }
  // PRM weighs edges with the problem's objective and dereferences it even when only growing a roadmap.
  auto problem = std::make_shared<ob::ProblemDefinition>(si);
  problem->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  planner->setProblemDefinition(problem);
  planner->setup();

  // PRM allocates its sampler on the first growth; until then nothing has failed.
  const auto exhausted = [sampler_slot]
  { return *sampler_slot && (*sampler_slot)->consecutiveFailures() >= kMaxFailedSampleCalls; };
  const std::size_t target = params.node_count;
  ob::PlannerTerminationCondition enough_nodes(
      [&planner, target, exhausted] { return (target > 0 && planner->milestoneCount() >= target) || exhausted(); });
  if (params.time_budget_s > 0.0)
  {
    planner->growRoadmap(
        ob::plannerOrTerminationCondition(enough_nodes, ob::timedPlannerTerminationCondition(params.time_budget_s)));
  }
  else
  {
    planner->growRoadmap(enough_nodes);
  }

  PrmResult result;
  const std::size_t first_phase_nodes = planner->milestoneCount();
  if (params.connect_regions && *sampler_slot && !exhausted())
  {
    const std::size_t node_budget = first_phase_nodes + params.connect_extra_nodes;
    const ob::PlannerTerminationCondition out_of_time =
        params.connect_time_budget_s > 0.0 ? ob::timedPlannerTerminationCondition(params.connect_time_budget_s)
                                           : ob::PlannerTerminationCondition([] { return false; });
    RegionCoverage coverage = coverageOf(*planner, free_space, params.min_region_area_m2);
    while (!coverage.connected() && planner->milestoneCount() < node_budget && !exhausted() && !out_of_time())
    {
      (*sampler_slot)->setNarrowFraction(params.narrow_fraction);
      (*sampler_slot)->setFocusBoxes(boxesOf(coverage));
      const std::size_t chunk_end = std::min(
          node_budget, planner->milestoneCount() + std::max(kConnectChunkStates, planner->milestoneCount() / 8));
      planner->growRoadmap(ob::plannerOrTerminationCondition(
          out_of_time,
          ob::PlannerTerminationCondition([&planner, chunk_end, exhausted]
                                          { return planner->milestoneCount() >= chunk_end || exhausted(); })));
      coverage = coverageOf(*planner, free_space, params.min_region_area_m2);
    }
  }
  result.connecting_nodes = planner->milestoneCount() - first_phase_nodes;
  result.sampling_exhausted = exhausted();

  ob::PlannerData data(si);
  planner->getPlannerData(data);
  result.roadmap = roadmapOf(data, params.frame_id, params.verify_with_fcl ? verifier : nullptr, &result);
  result.coverage = regionCoverage(result.roadmap, free_space, params.min_region_area_m2);
  return result;
}

}  // namespace core
}  // namespace uav_mdp_nav
