#include "uav_mdp_nav/core/roadmap/prm_builder.h"

#include <atomic>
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
#include <ompl/base/ValidStateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/prm/PRMstar.h>
#include <ompl/util/RandomNumbers.h>

#include "uav_mdp_nav/core/common/parallel.h"
#include "uav_mdp_nav/core/map/footprint_collision.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"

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

/// Uniform valid-state sampler with its own RNG, so a build is reproducible whatever else used OMPL's global RNG.
class SeededUniformSampler : public ob::ValidStateSampler
{
public:
  SeededUniformSampler(const ob::SpaceInformation* si, std::uint32_t seed) : ob::ValidStateSampler(si), rng_(seed)
  {
    name_ = "seeded_uniform";
    const auto& bounds = si->getStateSpace()->as<ob::RealVectorStateSpace>()->getBounds();
    low_x_ = bounds.low[0];
    high_x_ = bounds.high[0];
    low_y_ = bounds.low[1];
    high_y_ = bounds.high[1];
  }

  bool sample(ob::State* state) override
  {
    for (unsigned int attempt = 0; attempt < attempts_; ++attempt)
    {
      setXY(state, rng_.uniformReal(low_x_, high_x_), rng_.uniformReal(low_y_, high_y_));
      if (si_->isValid(state))
      {
        return true;
      }
    }
    return false;
  }

  bool sampleNear(ob::State* state, const ob::State* near, double distance) override
  {
    for (unsigned int attempt = 0; attempt < attempts_; ++attempt)
    {
      setXY(state, stateX(near) + rng_.uniformReal(-distance, distance),
            stateY(near) + rng_.uniformReal(-distance, distance));
      if (si_->satisfiesBounds(state) && si_->isValid(state))
      {
        return true;
      }
    }
    return false;
  }

private:
  static void setXY(ob::State* state, double x, double y)
  {
    auto* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
    values[0] = x;
    values[1] = y;
  }

  ompl::RNG rng_;
  double low_x_, high_x_, low_y_, high_y_;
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

  auto space = std::make_shared<ob::RealVectorStateSpace>(2);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, map.originX());
  bounds.setHigh(0, map.originX() + map.sizeX());
  bounds.setLow(1, map.originY());
  bounds.setHigh(1, map.originY() + map.sizeY());
  space->setBounds(bounds);

  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([edge_field](const ob::State* s) { return edge_field->isFree(stateX(s), stateY(s)); });
  si->setMotionValidator(std::make_shared<SweptDiscMotionValidator>(si, *edge_field));
  const std::uint32_t seed = params.seed;
  si->setValidStateSamplerAllocator([seed](const ob::SpaceInformation* info)
                                    { return std::make_shared<SeededUniformSampler>(info, seed); });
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

  const std::size_t target = params.node_count;
  ob::PlannerTerminationCondition enough_nodes([&planner, target]
                                               { return target > 0 && planner->milestoneCount() >= target; });
  if (params.time_budget_s > 0.0)
  {
    planner->growRoadmap(
        ob::plannerOrTerminationCondition(enough_nodes, ob::timedPlannerTerminationCondition(params.time_budget_s)));
  }
  else
  {
    planner->growRoadmap(enough_nodes);
  }

  ob::PlannerData data(si);
  planner->getPlannerData(data);

  PrmResult result{Roadmap(params.frame_id)};
  const unsigned int vertex_count = data.numVertices();
  std::vector<int> node_id(vertex_count, -1);
  std::vector<char> node_ok(vertex_count, 1);
  if (params.verify_with_fcl)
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
      ++result.nodes_rejected_by_fcl;
      continue;
    }
    const ob::State* s = data.getVertex(v).getState();
    node_id[v] = static_cast<int>(result.roadmap.nodeCount());
    result.roadmap.addNode(node_id[v], stateX(s), stateY(s));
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
  if (params.verify_with_fcl)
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
      ++result.edges_rejected_by_fcl;
      continue;
    }
    result.roadmap.addEdge(node_id[candidates[i].first], node_id[candidates[i].second]);
  }
  return result;
}

}  // namespace core
}  // namespace uav_mdp_nav
