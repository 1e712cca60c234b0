#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/core/roadmap/region_coverage.h"
#include "uav_mdp_nav/core/roadmap/roadmap.h"

namespace uav_mdp_nav
{
namespace core
{
class OccupancyMap;
class DistanceFieldChecker;
class FclCollisionChecker;

/// Parameters of a probabilistic roadmap build (Kavraki et al. 1996, PRM; Karaman & Frazzoli 2011, PRM*).
struct PrmParams
{
  enum class Planner
  {
    Prm,     ///< ompl::geometric::PRM, k nearest or fixed radius
    PrmStar  ///< ompl::geometric::PRMstar, k grows with log(n)
  };
  Planner planner = Planner::Prm;
  std::size_t node_count = 1000;     ///< stop once the roadmap holds this many nodes (0: time budget only)
  double time_budget_s = 0.0;        ///< > 0: stop after this long even if node_count is not reached
  unsigned int k_nearest = 10;       ///< PRM: connect each new node to up to k nearest (if connection_radius_m <= 0)
  double connection_radius_m = 0.0;  ///< PRM: > 0 connects to every node within this radius instead of k nearest
  std::uint32_t seed = 1;            ///< same seed + same map + same parameters => same roadmap
  /// After node_count: keep growing, with narrow-passage samples, until each free-space region holds one component.
  bool connect_regions = true;
  std::size_t connect_extra_nodes = 4000;  ///< at most this many states beyond node_count while connecting
  double connect_time_budget_s = 10.0;     ///< > 0: safety cap on the connecting growth (0: the node budget only)
  double narrow_fraction = 0.5;            ///< share of connecting samples from the narrow-passage samplers
  double narrow_stddev_m = 0.3;            ///< Bridge-test and Gaussian samplers: spread of the second point
  double min_region_area_m2 = 0.01;        ///< free-space regions smaller than this need no state
  double edge_step_m = 0.025;              ///< sampling step of the swept edge check on the distance field, <= 0.05
  bool verify_with_fcl = true;             ///< re-check every node and edge with the exact FCL checker, drop failures
  std::string frame_id = "map";

  /// @throws std::invalid_argument naming the bad value.
  void validate() const;
};

const char* toString(PrmParams::Planner planner);  ///< "prm", "prmstar"

/// The declaration of PrmParams' fields (common/param_fields.h): the prm_* keys of config/roadmap_builder.yaml.
/// The edge step, the FCL check and the frame are not parameters of the node.
template <typename Visitor>
void visitFields(PrmParams& p, Visitor& v)
{
  v.field(param("prm_planner", "", "prm (k nearest or a fixed radius) or prmstar (k grows with log n)")
              .oneOf("prm|prmstar"),
          p.planner);
  v.field(param("prm_nodes", "", "stop once the roadmap holds this many states (0: the time budget only)"),
          p.node_count);
  v.field(param("prm_k_nearest", "", "prm: connect each new state to up to k nearest (>= 1 without a radius)"),
          p.k_nearest);
  v.field(param("prm_connection_radius_m", "m", "prm: > 0 connects to every state within this radius instead")
              .nonNegative(),
          p.connection_radius_m);
  v.field(param("prm_time_budget_s", "s", "> 0: stop after this long even if prm_nodes is not reached").nonNegative(),
          p.time_budget_s);
  v.field(param("prm_seed", "", "same seed, map and parameters give the same roadmap"), p.seed);
  v.field(param("prm_connect_regions", "",
                "after prm_nodes, keep growing with narrow-passage samples until each free-space region holds one "
                "roadmap component"),
          p.connect_regions);
  v.field(param("prm_connect_extra_nodes", "", "connecting growth: at most this many states beyond prm_nodes"),
          p.connect_extra_nodes);
  v.field(param("prm_connect_time_budget_s", "s", "connecting growth: > 0 stops it after this long (0: no cap)")
              .nonNegative(),
          p.connect_time_budget_s);
  v.field(param("prm_narrow_fraction", "",
                "connecting growth: share of samples from the narrow-passage samplers (Bridge test, Gaussian, "
                "obstacle-based, maximum clearance), the rest uniform")
              .inRange(0.0, 1.0),
          p.narrow_fraction);
  v.field(param("prm_narrow_stddev_m", "m", "Bridge-test and Gaussian samplers: spread of the second point").positive(),
          p.narrow_stddev_m);
  v.field(param("prm_min_region_area_m2", "m^2", "free-space regions smaller than this need no roadmap state")
              .nonNegative(),
          p.min_region_area_m2);
}

/// Outcome of a build.
struct PrmResult
{
  Roadmap roadmap;                        ///< nodes 0..N-1 in OMPL vertex order
  std::size_t edges_rejected_by_fcl = 0;  ///< edges the distance field accepted but FCL did not
  std::size_t nodes_rejected_by_fcl = 0;  ///< same for nodes (expected 0: the field is conservative)
  std::size_t connecting_nodes = 0;       ///< states the connecting growth added beyond node_count
  bool sampling_exhausted = false;        ///< the sampler found no valid state in many draws in a row and stopped
  RegionCoverage coverage;                ///< roadmap components per free-space region of the field
};

/// Parses "prm" / "prmstar". @throws std::invalid_argument otherwise.
PrmParams::Planner parsePlanner(const std::string& name);

/// Seeds OMPL's global RNG. OMPL derives every RNG's seed from the first one, so this must run once, before any
/// state space, sampler or planner exists (e.g. first thing in main); later calls are ignored and return false.
/// buildPrmRoadmap() does not rely on it: its sampler carries its own RNG seeded from PrmParams::seed.
bool seedOmplOnce(std::uint32_t seed);

/// Builds a roadmap with OMPL on a RealVectorStateSpace(2) bounded by the map. States are checked with the
/// distance field; edges with its swept check at params.edge_step_m (OMPL's default 1%-of-extent resolution is
/// replaced by our MotionValidator). Uniform samples grow it to params.node_count; then, with
/// params.connect_regions, uniform and narrow-passage samples grow it until every free-space region of the field
/// (FreeSpaceRegions) holds one component, or the extra-node or time budget runs out. With
/// params.verify_with_fcl, every node and edge is re-checked by `verifier`.
/// @throws std::invalid_argument on bad parameters or a missing verifier.
/// @throws RoadmapError when the footprint fits nowhere in the map (no free space), before any sampling.
PrmResult buildPrmRoadmap(const OccupancyMap& map, const DistanceFieldChecker& field,
                          const FclCollisionChecker* verifier, const PrmParams& params);

}  // namespace core
}  // namespace uav_mdp_nav
