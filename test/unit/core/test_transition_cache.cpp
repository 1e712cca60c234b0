// The transition cache: a stable key (FNV-1a over map, roadmap and every estimator parameter), a different key
// for any change, reuse after a restart (a new cache object on the same directory), corrupt entries ignored, and
// the roadmap file with transitions written back.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "uav_mdp_nav/core/planning/roadmap_graph.h"
#include "uav_mdp_nav/core/estimation/roadmap_transitions_file.h"
#include "uav_mdp_nav/core/estimation/cache_files.h"
#include "uav_mdp_nav/core/estimation/transition_cache.h"
#include "uav_mdp_nav/core/estimation/transitions_parts.h"
#include "paper_room.h"
#include "temp_dir.h"

namespace
{
using namespace uav_mdp_nav::core;

using uav_mdp_nav::test::freshTestDirectory;
using uav_mdp_nav::test::PaperRoom;
using uav_mdp_nav::test::shippedMap;

std::vector<HopEstimate> someEstimates(const std::vector<Hop>& hops)
{
  std::vector<HopEstimate> estimates;
  for (std::size_t i = 0; i < hops.size(); ++i)
  {
    HopEstimate e;
    e.from = hops[i].from;
    e.to = hops[i].to;
    e.samples = 50;
    e.successes = static_cast<int>(i % 51);
    e.collisions = 50 - e.successes;
    e.probability = e.successes / 50.0;
    wilsonInterval(e.successes, e.samples, 1.96, &e.ci95_low, &e.ci95_high);
    e.mean_time_s = e.successes > 0 ? 3.0 + 0.1 * i : std::nan("");
    e.nominal_time_s = i == 3 ? std::numeric_limits<double>::infinity() : 2.5 + 0.1 * i;
    estimates.push_back(e);
  }
  return estimates;
}
}  // namespace

TEST(StableHash, IsFnv1a64)
{
  StableHash empty;
  EXPECT_EQ(empty.value(), 0xcbf29ce484222325ULL);  // the FNV offset basis
  StableHash a;
  a.addBytes("a", 1);
  EXPECT_EQ(a.value(), 0xaf63dc4c8601ec8cULL);  // published FNV-1a 64 test vector
  StableHash foobar;
  foobar.addBytes("foobar", 6);
  EXPECT_EQ(foobar.value(), 0x85944171f73967e8ULL);
  StableHash split1, split2;
  split1.addString("ab");
  split1.addString("c");
  split2.addString("a");
  split2.addString("bc");
  EXPECT_NE(split1.value(), split2.value());
  StableHash zero, negative_zero;
  zero.addDouble(0.0);
  negative_zero.addDouble(-0.0);
  EXPECT_EQ(zero.value(), negative_zero.value());
}

TEST(TransitionCacheKey, SameInputsSameKeyWhateverTheEdgeOrderOrThreads)
{
  const PaperRoom room;
  TransitionEstimatorParams params;
  const std::uint64_t key = transitionCacheKey(room.yaml, room.map, room.roadmap, params, 0.25);
  EXPECT_EQ(key, transitionCacheKey(room.yaml, room.map, room.roadmap, params, 0.25));
  params.threads = 1;  // results do not depend on it
  EXPECT_EQ(key, transitionCacheKey(room.yaml, room.map, room.roadmap, params, 0.25));
  Roadmap reordered(room.roadmap.frameId());
  for (auto it = room.roadmap.nodes().rbegin(); it != room.roadmap.nodes().rend(); ++it)
  {
    reordered.addNode(it->id, it->x, it->y);
  }
  for (auto it = room.roadmap.edges().rbegin(); it != room.roadmap.edges().rend(); ++it)
  {
    reordered.addEdge(it->to, it->from, it->length_m);
  }
  EXPECT_EQ(key, transitionCacheKey(room.yaml, room.map, reordered, params, 0.25));
}

TEST(TransitionCacheKey, AnyChangeGivesADifferentKey)
{
  const PaperRoom room;
  const TransitionEstimatorParams base;
  std::set<std::uint64_t> keys = {transitionCacheKey(room.yaml, room.map, room.roadmap, base, 0.25)};
  int variants = 1;
  auto expectNewKey = [&](const std::string& what, const std::function<void(TransitionEstimatorParams&)>& change)
  {
    TransitionEstimatorParams params = base;
    change(params);
    ++variants;
    EXPECT_TRUE(keys.insert(transitionCacheKey(room.yaml, room.map, room.roadmap, params, 0.25)).second) << what;
  };
  expectNewKey("samples", [](auto& p) { p.samples += 1; });
  expectNewKey("margin", [](auto& p) { p.margin_m *= 1.5; });
  expectNewKey("seed", [](auto& p) { p.seed += 1; });
  expectNewKey("time limit", [](auto& p) { p.time_limit_factor = 3.0; });
  expectNewKey("dt", [](auto& p) { p.dt_s = 0.02; });
  expectNewKey("adaptive", [](auto& p) { p.adaptive = true; });
  expectNewKey("adaptive width", [](auto& p) { p.adaptive = true, p.adaptive_ci_width = 0.1; });
  expectNewKey("adaptive batch", [](auto& p) { p.adaptive = true, p.adaptive_batch = 10; });
  expectNewKey("eta_v", [](auto& p) { p.noise.eta_v = 0.2; });
  expectNewKey("sigma_w", [](auto& p) { p.noise.sigma_w = 0.02; });
  expectNewKey("noise mode", [](auto& p) { p.noise.mode = NoiseMode::PerRollout; });
  expectNewKey("kp1", [](auto& p) { p.controller.kp1 = 0.6; });
  expectNewKey("kd2", [](auto& p) { p.controller.kd2 = 1.5; });
  expectNewKey("max speed", [](auto& p) { p.controller.max_linear_speed_mps = 0.3; });
  expectNewKey("switch radius", [](auto& p) { p.controller.switch_radius_m = 0.12; });
  expectNewKey("position std", [](auto& p) { p.estimation_error.position_std_m = 0.03; });
  expectNewKey("heading std", [](auto& p) { p.estimation_error.heading_std_rad = 0.01; });
  expectNewKey("correlation time", [](auto& p) { p.estimation_error.correlation_time_s = 2.0; });
  ++variants;
  EXPECT_TRUE(keys.insert(transitionCacheKey(room.yaml, room.map, room.roadmap, base, 0.2)).second) << "radius";
  Roadmap moved = room.roadmap;
  moved = Roadmap(room.roadmap.frameId());
  for (const RoadmapNode& node : room.roadmap.nodes())
  {
    moved.addNode(node.id, node.x + (node.id == 12 ? 0.01 : 0.0), node.y);
  }
  for (const RoadmapEdge& edge : room.roadmap.edges())
  {
    moved.addEdge(edge.from, edge.to, edge.length_m);
  }
  ++variants;
  EXPECT_TRUE(keys.insert(transitionCacheKey(room.yaml, room.map, moved, base, 0.25)).second) << "node moved";
  OccupancyMap changed = room.map;
  changed.setValue({30, 30}, 100);
  ++variants;
  EXPECT_TRUE(keys.insert(transitionCacheKey(room.yaml, changed, room.roadmap, base, 0.25)).second) << "map cell";
  ++variants;
  EXPECT_TRUE(keys.insert(transitionCacheKey(room.yaml + "# edited\n", room.map, room.roadmap, base, 0.25)).second)
      << "map yaml";
  EXPECT_EQ(static_cast<int>(keys.size()), variants);
}

TEST(TransitionCache, StoredEstimatesAreReusedByANewCacheOnTheSameDirectory)
{
  const PaperRoom room;
  const std::vector<Hop> hops = directedHops(room.roadmap);
  const std::vector<HopEstimate> estimates = someEstimates(hops);
  const std::string dir = freshTestDirectory("reuse");
  const std::uint64_t key = 0x0123456789abcdefULL;
  std::vector<HopEstimate> loaded;
  std::string warning;
  EXPECT_FALSE(TransitionCache(dir).load(key, hops, &loaded, &warning));
  EXPECT_TRUE(warning.empty());
  TransitionCache(dir).store(key, estimates);
  EXPECT_TRUE(std::filesystem::exists(dir + "/transitions_0123456789abcdef.json"));

  ASSERT_TRUE(TransitionCache(dir).load(key, hops, &loaded, &warning)) << warning;
  ASSERT_EQ(loaded.size(), estimates.size());
  for (std::size_t i = 0; i < estimates.size(); ++i)
  {
    EXPECT_EQ(loaded[i].from, estimates[i].from);
    EXPECT_EQ(loaded[i].to, estimates[i].to);
    EXPECT_EQ(loaded[i].successes, estimates[i].successes);
    EXPECT_EQ(loaded[i].probability, estimates[i].probability);  // doubles round-trip exactly through JSON
    EXPECT_EQ(loaded[i].ci95_high, estimates[i].ci95_high);
    EXPECT_TRUE(loaded[i].mean_time_s == estimates[i].mean_time_s ||
                (std::isnan(loaded[i].mean_time_s) && std::isnan(estimates[i].mean_time_s)));
    EXPECT_EQ(loaded[i].nominal_time_s, estimates[i].nominal_time_s);
  }
  // Matched by hop, not by position: another order of the same hops still loads.
  std::vector<Hop> reversed(hops.rbegin(), hops.rend());
  ASSERT_TRUE(TransitionCache(dir).load(key, reversed, &loaded, &warning));
  EXPECT_EQ(loaded.front().from, estimates.back().from);
  std::filesystem::remove_all(dir);
}

TEST(TransitionCache, CorruptOrMismatchedEntriesAreIgnoredWithAWarning)
{
  const PaperRoom room;
  const std::vector<Hop> hops = directedHops(room.roadmap);
  const std::string dir = freshTestDirectory("corrupt");
  const TransitionCache cache(dir);
  cache.store(1, someEstimates(hops));
  std::vector<HopEstimate> loaded;
  std::string warning;
  std::vector<Hop> fewer(hops.begin(), hops.end() - 1);
  EXPECT_FALSE(cache.load(1, fewer, &loaded, &warning));
  EXPECT_NE(warning.find("expected"), std::string::npos) << warning;

  for (const std::string& content : {std::string("{ not json"), std::string("{\"schema\": 3}"), std::string("")})
  {
    std::ofstream(cache.pathFor(1)) << content;
    warning.clear();
    EXPECT_FALSE(cache.load(1, hops, &loaded, &warning)) << content;
    EXPECT_NE(warning.find("ignored, recomputing"), std::string::npos) << warning;
    EXPECT_NE(warning.find(cache.pathFor(1)), std::string::npos) << warning;
  }
  // A truncated write of a valid file.
  cache.store(1, someEstimates(hops));
  std::string text = readFileBytes(cache.pathFor(1));
  std::ofstream(cache.pathFor(1)) << text.substr(0, text.size() / 2);
  warning.clear();
  EXPECT_FALSE(cache.load(1, hops, &loaded, &warning));
  EXPECT_FALSE(warning.empty());
  // An entry whose counts do not add up.
  std::vector<HopEstimate> inconsistent = someEstimates(hops);
  inconsistent[5].successes += 1;
  cache.store(1, inconsistent);
  EXPECT_FALSE(cache.load(1, hops, &loaded, &warning));
  EXPECT_NE(warning.find("hops[5]"), std::string::npos) << warning;
  std::filesystem::remove_all(dir);
}

TEST(TransitionCache, DefaultDirectoryFollowsRosHome)
{
  const char* saved = std::getenv("ROS_HOME");
  const std::string saved_value = saved != nullptr ? saved : "";
  setenv("ROS_HOME", "/nonexistent/ros_home", 1);  // only the path is computed: nothing is created
  EXPECT_EQ(defaultTransitionCacheDir(), "/nonexistent/ros_home/uav_mdp_nav/transition_cache");
  unsetenv("ROS_HOME");
  EXPECT_NE(defaultTransitionCacheDir().find("/.cache/uav_mdp_nav/transition_cache"), std::string::npos);
  if (saved != nullptr)
  {
    setenv("ROS_HOME", saved_value.c_str(), 1);
  }
}

TEST(RoadmapTransitionsFile, WrittenBackAndStillARoadmap)
{
  const PaperRoom room;
  const std::vector<HopEstimate> estimates = someEstimates(directedHops(room.roadmap));
  const std::string path = freshTestDirectory("file") + ".yaml";
  saveRoadmapWithTransitions(path, room.roadmap, estimates);
  const Roadmap again = Roadmap::load(path);
  EXPECT_EQ(again.nodeCount(), room.roadmap.nodeCount());
  EXPECT_EQ(again.edgeCount(), room.roadmap.edgeCount());
  const std::vector<HopEstimate> read = loadRoadmapTransitions(path);
  ASSERT_EQ(read.size(), estimates.size());
  for (std::size_t i = 0; i < read.size(); ++i)
  {
    EXPECT_EQ(read[i].from, estimates[i].from);
    EXPECT_EQ(read[i].to, estimates[i].to);
    EXPECT_EQ(read[i].probability, estimates[i].probability);
    EXPECT_EQ(read[i].samples, estimates[i].samples);
    EXPECT_EQ(read[i].ci95_low, estimates[i].ci95_low);
    EXPECT_EQ(read[i].nominal_time_s, estimates[i].nominal_time_s);
  }
  EXPECT_TRUE(std::isinf(read[3].nominal_time_s));
  EXPECT_TRUE(std::isnan(read[0].mean_time_s));
  std::filesystem::remove(path);
  EXPECT_THROW(loadRoadmapTransitions(shippedMap("paper_room_roadmap.yaml")), RoadmapError);
}

// Found by fuzz_transitions: an entry that is not a mapping escaped as yaml-cpp's own error, without the file.
TEST(RoadmapTransitionsFile, AnEntryThatIsNotAMappingIsRefusedNamingTheFileAndEntry)
{
  const std::string path = freshTestDirectory("scalar_entry") + ".yaml";
  {
    std::ofstream out(path);
    out << "transitions:\n  - 7\n";
  }
  try
  {
    loadRoadmapTransitions(path);
    ADD_FAILURE() << "a scalar entry was read";
  }
  catch (const RoadmapError& e)
  {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("transitions[0]"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(TransitionCacheKey, BeliefModelsAndEveryEkfRolloutSettingAndTheMarkerMapChangeTheKey)
{
  const PaperRoom room;
  auto key = [&room](const TransitionEstimatorParams& params)
  { return transitionCacheKey(room.yaml, room.map, room.roadmap, params, 0.25); };
  const std::shared_ptr<const MarkerMap> markers = room.markers;

  // Exact flies as GaussMarkov with the error off: one key, whatever estimation_error holds.
  TransitionEstimatorParams exact;
  exact.belief_model = BeliefModel::Exact;
  TransitionEstimatorParams off;
  off.estimation_error = EstimationErrorParams{};
  EXPECT_EQ(key(exact), key(off));
  exact.estimation_error.position_std_m = 0.2;
  EXPECT_EQ(key(exact), key(off));
  EXPECT_NE(key(TransitionEstimatorParams{}), key(off));

  TransitionEstimatorParams ekf;
  ekf.belief_model = BeliefModel::Ekf;
  ekf.ekf_rollout.markers = markers;
  std::set<std::uint64_t> keys = {key(TransitionEstimatorParams{}), key(off), key(ekf)};
  EXPECT_EQ(keys.size(), 3u);
  // The Gauss-Markov settings and the line-of-sight function itself do not enter an EKF estimate.
  TransitionEstimatorParams same = ekf;
  same.estimation_error.position_std_m = 0.08;
  same.ekf_rollout.line_of_sight = [](double, double, double, double) { return false; };
  EXPECT_EQ(key(same), key(ekf));

  int variants = static_cast<int>(keys.size());
  auto expectNewKey = [&](const std::string& what, const std::function<void(EkfRolloutParams&)>& change)
  {
    TransitionEstimatorParams params = ekf;
    change(params.ekf_rollout);
    ++variants;
    EXPECT_TRUE(keys.insert(key(params)).second) << what;
  };
  expectNewKey("Q sigma_v", [](auto& p) { p.filter.ekf.motion_noise.sigma_v = 0.02; });
  expectNewKey("Q eta_w", [](auto& p) { p.filter.ekf.motion_noise.eta_w = 0.2; });
  expectNewKey("gate", [](auto& p) { p.filter.ekf.gate_chi2 = 13.8; });
  expectNewKey("prediction step", [](auto& p) { p.filter.max_prediction_step_s = 0.02; });
  expectNewKey("odometry rate", [](auto& p) { p.odometry_rate_hz = 5.0; });
  expectNewKey("reading noise", [](auto& p) { p.reading_noise_linear_mps = 0.03; });
  expectNewKey("camera rate", [](auto& p) { p.camera_rate_hz = 30.0; });
  expectNewKey("range noise", [](auto& p) { p.observations.noise.sigma_range_m = 0.02; });
  expectNewKey("bearing noise", [](auto& p) { p.observations.noise.eta_bearing_per_rad = 0.004; });
  expectNewKey("max range", [](auto& p) { p.observations.max_range_m = 3.0; });
  expectNewKey("field of view", [](auto& p) { p.observations.half_fov_rad = 0.6; });
  expectNewKey("incidence", [](auto& p) { p.observations.max_incidence_rad = 1.2; });
  expectNewKey("initial position std", [](auto& p) { p.initial_position_std_m = 0.03; });
  expectNewKey("initial heading std", [](auto& p) { p.initial_heading_std_rad = 0.02; });
  expectNewKey("warm-up", [](auto& p) { p.warmup_s = 1.0; });
  expectNewKey("walls", [](auto& p) { p.walls_hide_markers = false; });
  expectNewKey("start offset position", [](auto& p) { p.start_offset_position_std_m = 0.03; });
  expectNewKey("start offset heading", [](auto& p) { p.start_offset_heading_std_rad = 0.02; });
  expectNewKey("hop start measured", [](auto& p) { p.hop_start = HopStartMode::Measured; });
  expectNewKey("camera mount forward", [](auto& p) { p.filter.ekf.camera_in_base = {0.1, 0.0, 0.0}; });
  expectNewKey("camera mount yaw", [](auto& p) { p.filter.ekf.camera_in_base = {0.0, 0.0, 0.2}; });
  expectNewKey("pilot rollouts",
               [](auto& p)
               {
                 p.hop_start = HopStartMode::Measured;
                 p.hop_start_pilot.rollouts_per_hop = 40;
               });
  {
    // Zero offsets and mode fixed: the key of the estimates cached before the hop start had settings.
    TransitionEstimatorParams zero = ekf;
    zero.ekf_rollout.start_offset_position_std_m = -0.0;
    zero.ekf_rollout.hop_start_pilot.rollouts_per_hop = 7;  // unused in mode fixed
    EXPECT_EQ(key(zero), key(ekf));
  }
  const std::vector<MarkerPose> shipped = markers->markers();
  auto withMarkers = [](const std::vector<MarkerPose>& list)
  { return std::make_shared<const MarkerMap>("DICT_4X4_50", list); };
  expectNewKey("marker moved",
               [&](auto& p)
               {
                 std::vector<MarkerPose> list = shipped;
                 list[3].x += 0.01;
                 p.markers = withMarkers(list);
               });
  expectNewKey("marker turned",
               [&](auto& p)
               {
                 std::vector<MarkerPose> list = shipped;
                 list[3].yaw += 0.01;
                 p.markers = withMarkers(list);
               });
  expectNewKey("marker removed",
               [&](auto& p) { p.markers = withMarkers(std::vector<MarkerPose>(shipped.begin() + 1, shipped.end())); });
  expectNewKey("no markers", [&](auto& p) { p.markers = withMarkers({}); });
  EXPECT_EQ(static_cast<int>(keys.size()), variants);
  // The same content loaded again is the same key.
  TransitionEstimatorParams reloaded = ekf;
  reloaded.ekf_rollout.markers = withMarkers(shipped);
  EXPECT_EQ(key(reloaded), key(ekf));
}

// Replays of the fuzz findings (docs/fuzzing.md): a count that is a float beyond int, and counts whose int sum
// wraps around to the samples, were converted and summed with undefined behaviour.
TEST(TransitionCache, ACountThatIsNotAnIntIsRefusedNamingTheField)
{
  nlohmann::json entry = hopEstimateToJson(someEstimates(directedHops(PaperRoom().roadmap)).front());
  entry["samples"] = 1e30;
  try
  {
    (void)hopEstimateFromJson(entry);
    FAIL() << "accepted samples 1e30";
  }
  catch (const std::runtime_error& e)
  {
    EXPECT_NE(std::string(e.what()).find("field 'samples' must be an integer within int"), std::string::npos)
        << e.what();
  }
  entry["samples"] = 4294967297ULL;  // 2^32 + 1: 1 once cut to 32 bits
  EXPECT_THROW((void)hopEstimateFromJson(entry), std::runtime_error);
  entry["samples"] = 2.5;
  EXPECT_THROW((void)hopEstimateFromJson(entry), std::runtime_error);
}

TEST(TransitionCache, CountsWhoseSumOverflowsIntAreInconsistent)
{
  nlohmann::json entry = {{"from", 0},
                          {"to", 1},
                          {"probability", 1.0},
                          {"samples", 1},
                          {"successes", 1},
                          {"collisions", std::numeric_limits<int>::max()},
                          {"misses", std::numeric_limits<int>::max()},
                          {"lost_localization", 2},
                          {"ci95", {0.5, 1.0}},
                          {"mean_time_s", 2.0},
                          {"nominal_time_s", 2.0}};
  try
  {
    (void)hopEstimateFromJson(entry);
    FAIL() << "accepted counts summing to 2^32 + 1 as 1 sample";
  }
  catch (const std::runtime_error& e)
  {
    EXPECT_NE(std::string(e.what()).find("inconsistent counts"), std::string::npos) << e.what();
  }
}

TEST(TransitionsParts, APartsBadIdentityOrShardCountIsRefusedNamingTheFile)
{
  const PaperRoom room;
  const std::string dir = freshTestDirectory("parts");
  const std::string path = dir + "/part0.json";
  const nlohmann::json identity = {{"roadmap_key", hexKey(roadmapKey(room.roadmap))},
                                   {"estimator", nlohmann::json::object()}};
  const auto refusal = [&](const nlohmann::json& part)
  {
    std::ofstream(path) << part.dump();
    try
    {
      (void)mergeTransitionsParts({path}, room.roadmap);
    }
    catch (const std::runtime_error& e)
    {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  nlohmann::json part = {{"schema", "uav_mdp_nav/transitions_part"},
                         {"version", 1},
                         {"identity", 5},
                         {"shard", {{"index", 0}, {"count", 1}}},
                         {"hops", nlohmann::json::array()}};
  std::string message = refusal(part);
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("'identity'"), std::string::npos) << message;

  part["identity"] = identity;
  part["shard"]["count"] = 2000000000;  // would allocate a slot per shard
  message = refusal(part);
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("shard 1/2000000000 is missing"), std::string::npos) << message;

  part["shard"]["count"] = 1;
  part["identity"]["estimator"] = {{"estimate_phases", true}, {"phase_turn_bins", 1000000000}};
  message = refusal(part);
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("phase_turn_bins"), std::string::npos) << message;

  part["version"] = 1e300;
  message = refusal(part);
  EXPECT_NE(message.find("field 'version' must be an integer"), std::string::npos) << message;
  std::filesystem::remove_all(dir);
}
