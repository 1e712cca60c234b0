// roadmap_tool: builds a PRM roadmap on a map_server map, or validates a roadmap file against a map.
// Prints one JSON object on stdout; errors go to stderr with a non-zero exit code (1 bad input, 2 collisions,
// 3 with --require-connected: a free-space region does not hold exactly one roadmap component).
#include <chrono>
#include <iostream>
#include <string>
#include <utility>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <ompl/util/Console.h>

#include "uav_mdp_nav/core/map/footprint_collision.h"
#include "uav_mdp_nav/core/map/free_space_regions.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"
#include "uav_mdp_nav/core/roadmap/prm_builder.h"
#include "uav_mdp_nav/core/roadmap/region_coverage.h"
#include "uav_mdp_nav/core/roadmap/roadmap.h"
#include "uav_mdp_nav/core/roadmap/sparse_roadmap.h"

namespace
{
using uav_mdp_nav::core::DistanceFieldChecker;
using uav_mdp_nav::core::FclCollisionChecker;
using uav_mdp_nav::core::OccupancyMap;
using uav_mdp_nav::core::RegionCoverage;
using uav_mdp_nav::core::Roadmap;

constexpr int kExitNotConnected = 3;

double secondsSince(std::chrono::steady_clock::time_point start)
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

nlohmann::json validate(const Roadmap& roadmap, const OccupancyMap& map, double footprint_radius_m)
{
  const FclCollisionChecker fcl_checker(map, footprint_radius_m);
  nlohmann::json problems = nlohmann::json::array();
  for (const auto& p : uav_mdp_nav::core::validateAgainstMap(roadmap, fcl_checker))
  {
    const bool is_node = p.kind == uav_mdp_nav::core::RoadmapProblem::Kind::NodeInCollision;
    nlohmann::json entry = {{"kind", is_node ? "node_in_collision" : "edge_in_collision"}, {"message", p.message}};
    if (is_node)
    {
      entry["id"] = p.node_id;
    }
    else
    {
      entry["from"] = p.node_id;
      entry["to"] = p.to_id;
    }
    problems.push_back(entry);
  }
  return problems;
}

/// Adds components / free_space_components / disconnected_regions to the report and warns on stderr for each
/// region that does not hold exactly one component. Returns true when every region holds one.
bool reportCoverage(const RegionCoverage& coverage, std::size_t components, nlohmann::json& report)
{
  report["components"] = components;
  report["free_space_components"] = coverage.regions.size();
  report["small_free_space_regions_ignored"] = coverage.ignored_small_regions;
  nlohmann::json disconnected = nlohmann::json::array();
  for (const std::size_t r : coverage.disconnected)
  {
    const auto& region = coverage.regions[r];
    disconnected.push_back({{"bounding_box", {region.min_x, region.min_y, region.max_x, region.max_y}},
                            {"area_m2", region.area_m2},
                            {"components", coverage.components_per_region[r]}});
    std::cerr << "roadmap_tool: warning: the free-space region " << region.boundingBoxText() << " holds "
              << coverage.components_per_region[r]
              << " roadmap components (expected 1): some goals there are unreachable from some starts" << std::endl;
  }
  report["disconnected_regions"] = disconnected;
  report["connected"] = coverage.connected();
  return coverage.connected();
}

}  // namespace

int main(int argc, char** argv)
{
  CLI::App app{"Build a PRM roadmap on a map_server map (--map --out), or validate one (--roadmap --map)."};
  std::string map_path;
  std::string roadmap_path;
  std::string out_path;
  std::string planner_name = "prm";
  uav_mdp_nav::core::PrmParams params;
  double footprint_radius_m = uav_mdp_nav::core::kDefaultFootprintRadiusM;
  app.add_option("--map", map_path, "map_server YAML of the map")->required()->check(CLI::ExistingFile);
  app.add_option("--roadmap", roadmap_path, "roadmap YAML to validate (validation mode)")->check(CLI::ExistingFile);
  app.add_option("--out", out_path, "where to write the built roadmap YAML (build mode)");
  app.add_option("--nodes", params.node_count, "number of roadmap nodes to build")->capture_default_str();
  app.add_option("--time-budget", params.time_budget_s, "stop building after this many seconds (0: no limit)")
      ->capture_default_str();
  app.add_option("--seed", params.seed, "random seed; same seed gives the same roadmap")->capture_default_str();
  app.add_option("--planner", planner_name, "prm or prmstar")->capture_default_str();
  auto* radius_opt = app.add_option("--radius", params.connection_radius_m, "PRM: connect all nodes within R m");
  auto* k_opt = app.add_option("--k", params.k_nearest, "PRM: connect to the K nearest nodes")->capture_default_str();
  radius_opt->excludes(k_opt);
  app.add_option("--footprint-radius", footprint_radius_m, "radius of the disc footprint, m")->capture_default_str();
  app.add_option("--edge-step", params.edge_step_m, "edge check sampling step, m (<= 0.05)")->capture_default_str();
  app.add_option("--frame-id", params.frame_id, "frame_id written into the roadmap")->capture_default_str();
  bool require_connected = false;
  bool no_connect = false;
  app.add_flag("--require-connected", require_connected,
               "exit 3 unless each free-space region holds exactly one roadmap component");
  app.add_flag("--no-connect", no_connect, "stop at --nodes: no narrow-passage growth until connected");
  app.add_option("--connect-extra-nodes", params.connect_extra_nodes,
                 "connecting growth: at most this many states beyond --nodes")
      ->capture_default_str();
  app.add_option("--connect-time-budget", params.connect_time_budget_s,
                 "connecting growth: stop after this many seconds (0: no cap)")
      ->capture_default_str();
  bool sparse = false;
  uav_mdp_nav::core::SparseRoadmapParams sparse_params;
  app.add_flag("--sparse", sparse,
               "prune the built PRM by visibility to guards and connectors: fewer states, the same components");
  app.add_option("--sparse-radius", sparse_params.visibility_radius_m,
                 "--sparse: a guard stands for the states it sees within this distance, m")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  try
  {
    const bool validating = !roadmap_path.empty();
    if (validating == !out_path.empty())
    {
      throw std::invalid_argument("give exactly one of --out (build) or --roadmap (validate)");
    }
    if (!(footprint_radius_m > 0.0))
    {
      throw std::invalid_argument("--footprint-radius must be positive");
    }
    params.planner = uav_mdp_nav::core::parsePlanner(planner_name);
    params.connect_regions = !no_connect;
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    // Before any OMPL object exists (see seedOmplOnce).
    uav_mdp_nav::core::seedOmplOnce(params.seed);

    const OccupancyMap map = OccupancyMap::loadFromYaml(map_path);
    nlohmann::json report;
    if (validating)
    {
      const auto start = std::chrono::steady_clock::now();
      const Roadmap roadmap = Roadmap::load(roadmap_path);
      report["load_time_s"] = secondsSince(start);
      const auto validate_start = std::chrono::steady_clock::now();
      report["problems"] = validate(roadmap, map, footprint_radius_m);
      report["validate_time_s"] = secondsSince(validate_start);
      report["problem_count"] = report["problems"].size();
      report["nodes"] = roadmap.nodeCount();
      report["edges"] = roadmap.edgeCount();
      const DistanceFieldChecker field(map, footprint_radius_m);
      const bool connected =
          reportCoverage(uav_mdp_nav::core::regionCoverage(roadmap, uav_mdp_nav::core::FreeSpaceRegions(field),
                                                           params.min_region_area_m2),
                         roadmap.componentCount(), report);
      std::cout << report.dump(2) << std::endl;
      if (!report["problems"].empty())
      {
        return 2;
      }
      return require_connected && !connected ? kExitNotConnected : 0;
    }

    params.validate();
    sparse_params.validate();
    const auto start = std::chrono::steady_clock::now();
    const DistanceFieldChecker field(map, footprint_radius_m, params.edge_step_m);
    const FclCollisionChecker fcl_checker(map, footprint_radius_m);
    const double setup_time_s = secondsSince(start);
    const auto build_start = std::chrono::steady_clock::now();
    uav_mdp_nav::core::PrmResult result;
    try
    {
      result = uav_mdp_nav::core::buildPrmRoadmap(map, field, &fcl_checker, params);
    }
    catch (const uav_mdp_nav::core::RoadmapError& e)
    {
      throw uav_mdp_nav::core::RoadmapError(map_path + ": " + e.what());
    }
    const double build_time_s = secondsSince(build_start);
    if (sparse)
    {
      const auto sparse_start = std::chrono::steady_clock::now();
      uav_mdp_nav::core::SparseRoadmapResult pruned =
          uav_mdp_nav::core::sparsifyRoadmap(result.roadmap, field, fcl_checker, sparse_params);
      report["sparse_time_s"] = secondsSince(sparse_start);
      report["dense_nodes"] = result.roadmap.nodeCount();
      report["dense_edges"] = result.roadmap.edgeCount();
      report["guards"] = pruned.guards;
      report["connectors"] = pruned.connectors;
      report["sparse_radius_m"] = sparse_params.visibility_radius_m;
      result.roadmap = std::move(pruned.roadmap);
      result.coverage = uav_mdp_nav::core::regionCoverage(result.roadmap, uav_mdp_nav::core::FreeSpaceRegions(field),
                                                          params.min_region_area_m2);
    }
    result.roadmap.save(out_path);
    report["nodes"] = result.roadmap.nodeCount();
    report["edges"] = result.roadmap.edgeCount();
    const bool connected = reportCoverage(result.coverage, result.roadmap.componentCount(), report);
    report["connecting_nodes"] = result.connecting_nodes;
    report["sampling_exhausted"] = result.sampling_exhausted;
    report["build_time_s"] = build_time_s;
    report["checker_setup_time_s"] = setup_time_s;
    report["edges_rejected_by_fcl"] = result.edges_rejected_by_fcl;
    report["nodes_rejected_by_fcl"] = result.nodes_rejected_by_fcl;
    report["planner"] = planner_name;
    report["seed"] = params.seed;
    report["out"] = out_path;
    std::cout << report.dump(2) << std::endl;
    return require_connected && !connected ? kExitNotConnected : 0;
  }
  catch (const std::exception& e)
  {
    std::cerr << "roadmap_tool: error: " << e.what() << std::endl;
    return 1;
  }
}
