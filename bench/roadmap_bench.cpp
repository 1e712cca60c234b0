// Benchmarks of the maps-and-roadmap core. Run: roadmap_bench [--benchmark_filter=...]
#include <chrono>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <ompl/util/Console.h>

#include "narrow_passage_maps.h"
#include "uav_mdp_nav/core/common/statistics.h"
#include "uav_mdp_nav/core/map/footprint_collision.h"
#include "uav_mdp_nav/core/map/free_space_regions.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"
#include "uav_mdp_nav/core/roadmap/prm_builder.h"
#include "uav_mdp_nav/core/roadmap/region_coverage.h"
#include "uav_mdp_nav/core/roadmap/sparse_roadmap.h"

namespace
{
using uav_mdp_nav::core::DistanceFieldChecker;
using uav_mdp_nav::core::FclCollisionChecker;
using uav_mdp_nav::core::OccupancyMap;

const OccupancyMap& mapNamed(const std::string& name)
{
  static const OccupancyMap warehouse =
      OccupancyMap::loadFromYaml(std::string(UAV_SOURCE_DIR) + "/maps/warehouse.yaml");
  static const OccupancyMap paper_room =
      OccupancyMap::loadFromYaml(std::string(UAV_SOURCE_DIR) + "/maps/paper_room.yaml");
  return name == "warehouse" ? warehouse : paper_room;
}

/// Fixed random query points over the map (precomputed so the RNG is not timed).
std::vector<double> randomPoints(const OccupancyMap& map, std::size_t count)
{
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> ux(map.originX(), map.originX() + map.sizeX());
  std::uniform_real_distribution<double> uy(map.originY(), map.originY() + map.sizeY());
  std::vector<double> xy(2 * count);
  for (std::size_t i = 0; i < count; ++i)
  {
    xy[2 * i] = ux(rng);
    xy[2 * i + 1] = uy(rng);
  }
  return xy;
}

void prmBuild(benchmark::State& state, bool verify_with_fcl, bool connect_regions = true)
{
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const OccupancyMap& map = mapNamed("warehouse");
  const DistanceFieldChecker field(map, 0.25, 0.025);
  const FclCollisionChecker fcl_checker(map, 0.25);
  uav_mdp_nav::core::PrmParams params;
  params.node_count = static_cast<std::size_t>(state.range(0));
  params.k_nearest = static_cast<unsigned int>(state.range(1));
  params.edge_step_m = 0.025;
  params.verify_with_fcl = verify_with_fcl;
  params.connect_regions = connect_regions;
  std::size_t edges = 0;
  std::size_t components = 0;
  for (auto _ : state)
  {
    const auto result = uav_mdp_nav::core::buildPrmRoadmap(map, field, &fcl_checker, params);
    edges = result.roadmap.edgeCount();
    components = result.roadmap.componentCount();
    ++params.seed;
  }
  state.counters["edges"] = static_cast<double>(edges);
  state.counters["components"] = static_cast<double>(components);
}

void BM_PrmBuildWarehouse(benchmark::State& state)
{
  prmBuild(state, false);
}
BENCHMARK(BM_PrmBuildWarehouse)->Args({1000, 10})->Args({10000, 10})->Args({10000, 6})->Unit(benchmark::kMillisecond);

/// The baseline beside BM_PrmBuildWarehouse: uniform states only, no free-space regions counted.
void BM_PrmBuildWarehouseUniformOnly(benchmark::State& state)
{
  prmBuild(state, false, false);
}
BENCHMARK(BM_PrmBuildWarehouseUniformOnly)->Args({1000, 10})->Args({10000, 10})->Unit(benchmark::kMillisecond);

/// Labelling the free-space regions of the warehouse's field (1,200 x 1,200 sub-cells): what every build adds.
void BM_FreeSpaceRegionsWarehouse(benchmark::State& state)
{
  const OccupancyMap& map = mapNamed("warehouse");
  const DistanceFieldChecker field(map, 0.25, 0.025);
  std::size_t regions = 0;
  for (auto _ : state)
  {
    regions = uav_mdp_nav::core::FreeSpaceRegions(field).count();
  }
  state.counters["regions"] = static_cast<double>(regions);
}
BENCHMARK(BM_FreeSpaceRegionsWarehouse)->Unit(benchmark::kMillisecond);

double processCpuSeconds()
{
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

/// Default PrmParams (FCL verification, connecting growth on the state budget only) on the 100 random
/// narrow-passage maps of test_narrow_passage_roadmaps; one iteration builds all 100 and reports the median and p95
/// build time per map, wall and process CPU (the FCL pass runs on every core).
void BM_PrmBuildNarrowPassageMaps(benchmark::State& state)
{
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  std::vector<double> wall_ms, cpu_ms;
  int connected = 0;
  double connecting_nodes = 0.0;
  for (auto _ : state)
  {
    wall_ms.clear();
    cpu_ms.clear();
    connected = 0;
    connecting_nodes = 0.0;
    for (int m = 0; m < 100; ++m)
    {
      state.PauseTiming();
      const auto drawn = uav_mdp_nav::test::randomNarrowPassageMap(1000 + m, 0.1);
      const DistanceFieldChecker field(drawn.map);
      const FclCollisionChecker fcl_checker(drawn.map);
      uav_mdp_nav::core::PrmParams params;
      params.connect_time_budget_s = 0.0;
      state.ResumeTiming();
      const auto wall_start = std::chrono::steady_clock::now();
      const double cpu_start = processCpuSeconds();
      const auto result = uav_mdp_nav::core::buildPrmRoadmap(drawn.map, field, &fcl_checker, params);
      cpu_ms.push_back(1e3 * (processCpuSeconds() - cpu_start));
      wall_ms.push_back(1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count());
      connected += result.coverage.connected() ? 1 : 0;
      connecting_nodes += static_cast<double>(result.connecting_nodes);
    }
  }
  using uav_mdp_nav::core::percentile;
  state.counters["wall_median_ms"] = percentile(wall_ms, 50.0);
  state.counters["wall_p95_ms"] = percentile(wall_ms, 95.0);
  state.counters["cpu_median_ms"] = percentile(cpu_ms, 50.0);
  state.counters["cpu_p95_ms"] = percentile(cpu_ms, 95.0);
  state.counters["connected_of_100"] = connected;
  state.counters["mean_connecting_states"] = connecting_nodes / 100.0;
}
BENCHMARK(BM_PrmBuildNarrowPassageMaps)->Iterations(1)->Unit(benchmark::kMillisecond);

/// The maps of the sparse roadmap's comparison (docs/tools/roadmap_tool.md), by index: three shipped maps and one
/// random narrow-passage map of test_narrow_passage_roadmaps.
const OccupancyMap& sparseComparisonMap(int index)
{
  static const std::vector<OccupancyMap> maps = {
      OccupancyMap::loadFromYaml(std::string(UAV_SOURCE_DIR) + "/maps/paper_room.yaml"),
      OccupancyMap::loadFromYaml(std::string(UAV_SOURCE_DIR) + "/maps/office.yaml"),
      OccupancyMap::loadFromYaml(std::string(UAV_SOURCE_DIR) + "/maps/warehouse.yaml"),
      uav_mdp_nav::test::randomNarrowPassageMap(1001).map};
  return maps.at(static_cast<std::size_t>(index));
}
const char* const kSparseComparisonNames[] = {"paper_room", "office", "warehouse", "narrow_passages_1001"};

/// The baseline of BM_SparseRoadmapPrune: the dense PRM roadmap_tool builds by default (1,000 states, seed 1).
void BM_PrmBuildDefault(benchmark::State& state)
{
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const OccupancyMap& map = sparseComparisonMap(static_cast<int>(state.range(0)));
  const DistanceFieldChecker field(map);
  const FclCollisionChecker fcl_checker(map);
  const uav_mdp_nav::core::PrmParams params;
  uav_mdp_nav::core::PrmResult result;
  for (auto _ : state)
  {
    result = uav_mdp_nav::core::buildPrmRoadmap(map, field, &fcl_checker, params);
  }
  state.SetLabel(kSparseComparisonNames[state.range(0)]);
  state.counters["states"] = static_cast<double>(result.roadmap.nodeCount());
  state.counters["edges"] = static_cast<double>(result.roadmap.edgeCount());
  state.counters["connected"] = result.coverage.connected() ? 1.0 : 0.0;
}
BENCHMARK(BM_PrmBuildDefault)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

/// roadmap_tool --sparse's pruning of that dense roadmap (visibility radius 1.5 m), beside its build.
void BM_SparseRoadmapPrune(benchmark::State& state)
{
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const OccupancyMap& map = sparseComparisonMap(static_cast<int>(state.range(0)));
  const DistanceFieldChecker field(map);
  const FclCollisionChecker fcl_checker(map);
  const uav_mdp_nav::core::PrmResult dense =
      uav_mdp_nav::core::buildPrmRoadmap(map, field, &fcl_checker, uav_mdp_nav::core::PrmParams{});
  uav_mdp_nav::core::SparseRoadmapResult sparse;
  for (auto _ : state)
  {
    sparse = uav_mdp_nav::core::sparsifyRoadmap(dense.roadmap, field, fcl_checker, {});
  }
  const auto coverage = uav_mdp_nav::core::regionCoverage(sparse.roadmap, uav_mdp_nav::core::FreeSpaceRegions(field),
                                                          uav_mdp_nav::core::PrmParams{}.min_region_area_m2);
  state.SetLabel(kSparseComparisonNames[state.range(0)]);
  state.counters["states"] = static_cast<double>(sparse.roadmap.nodeCount());
  state.counters["edges"] = static_cast<double>(sparse.roadmap.edgeCount());
  state.counters["connectors"] = static_cast<double>(sparse.connectors);
  state.counters["connected"] = coverage.connected() ? 1.0 : 0.0;
}
BENCHMARK(BM_SparseRoadmapPrune)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

void BM_PrmBuildWarehouseFclVerified(benchmark::State& state)
{
  prmBuild(state, true);
}
BENCHMARK(BM_PrmBuildWarehouseFclVerified)->Args({1000, 10})->Args({10000, 10})->Unit(benchmark::kMillisecond);

void distanceFieldIsFree(benchmark::State& state, const std::string& map_name)
{
  const OccupancyMap& map = mapNamed(map_name);
  const DistanceFieldChecker field(map, 0.25);
  const std::vector<double> xy = randomPoints(map, 1 << 16);
  const std::size_t n = xy.size() / 2;
  std::size_t free_count = 0;
  for (auto _ : state)
  {
    for (std::size_t i = 0; i < n; ++i)
    {
      free_count += field.isFree(xy[2 * i], xy[2 * i + 1]) ? 1 : 0;
    }
    benchmark::DoNotOptimize(free_count);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * n));
}

void BM_DistanceFieldIsFreePaperRoom(benchmark::State& state)
{
  distanceFieldIsFree(state, "paper_room");
}
BENCHMARK(BM_DistanceFieldIsFreePaperRoom);

void BM_DistanceFieldIsFreeWarehouse(benchmark::State& state)
{
  distanceFieldIsFree(state, "warehouse");
}
BENCHMARK(BM_DistanceFieldIsFreeWarehouse);

/// Latency-bound variant: each query point depends on the previous answer, so queries cannot overlap.
void BM_DistanceFieldIsFreeDependentWarehouse(benchmark::State& state)
{
  const OccupancyMap& map = mapNamed("warehouse");
  const DistanceFieldChecker field(map, 0.25);
  const std::vector<double> xy = randomPoints(map, 1 << 16);
  const std::size_t n = xy.size() / 2;
  std::size_t k = 0;
  for (auto _ : state)
  {
    for (std::size_t i = 0; i < n; ++i)
    {
      k = (k * 2654435761u + (field.isFree(xy[2 * k], xy[2 * k + 1]) ? 1 : 2)) & (n - 1);
    }
    benchmark::DoNotOptimize(k);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * n));
}
BENCHMARK(BM_DistanceFieldIsFreeDependentWarehouse);

/// Alternative FCL layout measured against the one we ship: one BVHModel of flat z = 0 triangles (two per
/// horizontal run of blocked cells). A sphere at z = 0 meets a flat triangle iff the disc meets it in the plane.
void BM_FclFlatMeshIsFreeWarehouse(benchmark::State& state)
{
  const OccupancyMap& map = mapNamed("warehouse");
  auto mesh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Vector3d> vertices;
  std::vector<fcl::Triangle> triangles;
  const double res = map.resolution();
  auto add_rect = [&](double x0, double y0, double x1, double y1)
  {
    const std::size_t base = vertices.size();
    vertices.emplace_back(x0, y0, 0.0);
    vertices.emplace_back(x1, y0, 0.0);
    vertices.emplace_back(x1, y1, 0.0);
    vertices.emplace_back(x0, y1, 0.0);
    triangles.emplace_back(base, base + 1, base + 2);
    triangles.emplace_back(base, base + 2, base + 3);
  };
  for (int iy = 0; iy < map.height(); ++iy)
  {
    for (int ix = 0; ix < map.width();)
    {
      if (!map.isBlocked(uav_mdp_nav::core::CellIndex{ix, iy}))
      {
        ++ix;
        continue;
      }
      const int start = ix;
      while (ix < map.width() && map.isBlocked(uav_mdp_nav::core::CellIndex{ix, iy}))
      {
        ++ix;
      }
      add_rect(map.originX() + start * res, map.originY() + iy * res, map.originX() + ix * res,
               map.originY() + (iy + 1) * res);
    }
  }
  mesh->beginModel();
  mesh->addSubModel(vertices, triangles);
  mesh->endModel();
  const fcl::CollisionObjectd mesh_object(mesh, fcl::Transform3d::Identity());
  auto sphere = std::make_shared<fcl::Sphered>(0.25);
  const std::vector<double> xy = randomPoints(map, 4096);
  std::size_t i = 0;
  std::size_t free_count = 0;
  const fcl::CollisionRequestd request;
  for (auto _ : state)
  {
    fcl::Transform3d pose = fcl::Transform3d::Identity();
    pose.translation() = fcl::Vector3d(xy[2 * i], xy[2 * i + 1], 0.0);
    fcl::CollisionResultd result;
    fcl::collide(sphere.get(), pose, mesh.get(), fcl::Transform3d::Identity(), request, result);
    free_count += result.isCollision() ? 0 : 1;
    i = (i + 1) % 4096;
  }
  benchmark::DoNotOptimize(free_count);
  state.counters["triangles"] = static_cast<double>(triangles.size());
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}
BENCHMARK(BM_FclFlatMeshIsFreeWarehouse);

/// One query per iteration over 4096 random warehouse points; `query(x, y)` returns whether it is free.
template <typename Query>
void queryLoop(benchmark::State& state, const OccupancyMap& map, Query&& query)
{
  const std::vector<double> xy = randomPoints(map, 4096);
  std::size_t i = 0;
  std::size_t free_count = 0;
  for (auto _ : state)
  {
    free_count += query(xy[2 * i], xy[2 * i + 1]) ? 1 : 0;
    i = (i + 1) % 4096;
  }
  benchmark::DoNotOptimize(free_count);
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}

void BM_FclIsFreeWarehouse(benchmark::State& state)
{
  const OccupancyMap& map = mapNamed("warehouse");
  const FclCollisionChecker fcl_checker(map, 0.25);
  queryLoop(state, map, [&](double x, double y) { return fcl_checker.isFree(x, y); });
  state.counters["boxes"] = static_cast<double>(fcl_checker.obstacleBoxCount());
}
BENCHMARK(BM_FclIsFreeWarehouse);

void BM_FclSegmentWarehouse(benchmark::State& state)
{
  const OccupancyMap& map = mapNamed("warehouse");
  const FclCollisionChecker fcl_checker(map, 0.25);
  queryLoop(state, map, [&](double x, double y) { return fcl_checker.isSegmentFree(x, y, x + 0.7, y + 0.7); });
}
BENCHMARK(BM_FclSegmentWarehouse);

void BM_DistanceFieldSegmentWarehouse(benchmark::State& state)
{
  const OccupancyMap& map = mapNamed("warehouse");
  const DistanceFieldChecker field(map, 0.25);
  queryLoop(state, map, [&](double x, double y) { return field.isSegmentFree(x, y, x + 0.7, y + 0.7); });
}
BENCHMARK(BM_DistanceFieldSegmentWarehouse);

}  // namespace

BENCHMARK_MAIN();
