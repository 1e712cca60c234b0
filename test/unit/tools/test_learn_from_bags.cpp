// learn_from_bags run as a user would, on bags written here from the core simulator at a known motion noise through
// the unicycle_sim node's message conversions (toMsg of the pose, the command and the reading), with the topics a
// mission bag records: the fitted eta and sigma contain the flown values and exclude a clearly different noise, from
// the ground truth and from the odometry; hop attempts give the Beta posterior; bad bags are named errors.
#include <string>
#include <vector>

#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <nlohmann/json.hpp>
#include <rosbag/bag.h>
#include <std_msgs/Bool.h>

#include "noise_flight.h"
#include "tool_runner.h"
#include "uav_mdp_nav/MarkerObservationArray.h"
#include "uav_mdp_nav/MissionStatus.h"
#include "uav_mdp_nav/core/estimation/roadmap_transitions_file.h"
#include "uav_mdp_nav/core/learning/hop_attempts.h"
#include "uav_mdp_nav/ros/conversions.h"
#include "uav_mdp_nav/ros/map_conversions.h"
#include "uav_mdp_nav/ros/observation_conversions.h"
#include "uav_mdp_nav/core/localization/marker_map.h"

namespace uav_mdp_nav
{
namespace
{
constexpr double kBagStartS = 10.0;  // rosbag refuses time zero

core::Roadmap lineRoadmap(double last_x = 2.0)
{
  core::Roadmap roadmap;
  roadmap.addNode(0, 0.0, 0.0);
  roadmap.addNode(1, 1.0, 0.0);
  roadmap.addNode(2, last_x, 0.0);
  roadmap.addEdge(0, 1);
  roadmap.addEdge(1, 2);
  return roadmap;
}

struct BagContents
{
  bool truth = true;
  bool odometry = true;
  bool status = true;
  bool roadmap = true;
  double collision_s = -1.0;  ///< >= 0: ground_truth/collision turns true then
  /// Marker observations of a grid of markers (test::markerObservations) and the belief at the first reading.
  std::vector<core::TimedObservations> observations;
  bool belief = false;
};

/// A nav_msgs/Odometry as unicycle_sim fills it (ground truth: the true pose and the command; odom: the reading).
nav_msgs::Odometry odometryMsg(double time_s, const std::string& frame_id, const core::Pose2D& pose,
                               const core::Velocity2D& twist)
{
  nav_msgs::Odometry msg;
  msg.header.stamp = ros::Time(time_s);
  msg.header.frame_id = frame_id;
  msg.child_frame_id = "base_link";
  msg.pose.pose = toMsg(pose);
  msg.twist.twist = toMsg(twist);
  return msg;
}

/// The flight's topics as unicycle_sim publishes them, plus a status sequence of `hops` (from, to, succeeded) on
/// the roadmap.
void writeBag(const std::string& path, const test::NoiseFlight& flight, const core::Roadmap& roadmap,
              const std::vector<std::tuple<int, int, bool>>& hops, const BagContents& contents)
{
  rosbag::Bag bag(path, rosbag::bagmode::Write);
  if (contents.roadmap)
  {
    bag.write("/roadmap", ros::Time(kBagStartS), toMsg(roadmap, 0.2));
  }
  for (const core::CommandRecord& c : flight.commands)
  {
    if (contents.odometry)
    {
      bag.write("/cmd_vel", ros::Time(kBagStartS + c.time_s), toMsg(c.command));
    }
  }
  for (const core::TruthSample& s : flight.truth)
  {
    if (contents.truth)
    {
      bag.write("/ground_truth/odom", ros::Time(kBagStartS + s.time_s),
                odometryMsg(kBagStartS + s.time_s, "map", s.pose, s.command));
    }
  }
  for (const core::OdometryReading& r : flight.odometry)
  {
    if (contents.odometry)
    {
      bag.write("/odom", ros::Time(kBagStartS + r.time_s), odometryMsg(kBagStartS + r.time_s, "odom", {}, r.velocity));
    }
  }
  for (const core::TimedObservations& frame : contents.observations)
  {
    uav_mdp_nav::MarkerObservationArray msg;
    msg.header.stamp = ros::Time(kBagStartS + frame.time_s);
    msg.header.frame_id = "camera_link";
    for (const core::MarkerObservation& o : frame.observations)
    {
      msg.observations.push_back(toMsg(o));
    }
    bag.write("/markers/observations", msg.header.stamp, msg);
  }
  if (contents.belief && !flight.odometry.empty())
  {
    // The EKF's belief at the first reading: the true pose there, 5 cm and 0.05 rad uncertain.
    core::Pose2D start = flight.truth.front().pose;
    for (const core::TruthSample& sample : flight.truth)
    {
      if (sample.time_s <= flight.odometry.front().time_s + 1e-9)
      {
        start = sample.pose;
      }
    }
    geometry_msgs::PoseWithCovarianceStamped msg;
    msg.header.stamp = ros::Time(kBagStartS + flight.odometry.front().time_s);
    msg.header.frame_id = "map";
    msg.pose.pose = toMsg(start);
    msg.pose.covariance = planarCovarianceToMsg(Eigen::Vector3d(0.0025, 0.0025, 0.0025).asDiagonal());
    bag.write("/belief", msg.header.stamp, msg);
  }
  if (contents.collision_s >= 0.0)
  {
    std_msgs::Bool collided;
    collided.data = true;
    bag.write("/ground_truth/collision", ros::Time(kBagStartS + contents.collision_s), collided);
  }
  double t = kBagStartS;
  for (const auto& [from, to, succeeded] : hops)
  {
    if (!contents.status)
    {
      break;
    }
    uav_mdp_nav::MissionStatus msg;
    msg.header.stamp = ros::Time(t += 1.0);
    msg.phase = uav_mdp_nav::MissionStatus::HOPPING;
    msg.current_state = from;
    msg.next_state = to;
    bag.write("/mission/status", msg.header.stamp, msg);
    msg.header.stamp = ros::Time(t += 1.0);
    msg.phase = succeeded ? uav_mdp_nav::MissionStatus::TURNING : uav_mdp_nav::MissionStatus::ABORTED;
    msg.current_state = succeeded ? to : from;
    msg.next_state = -1;
    bag.write("/mission/status", msg.header.stamp, msg);
  }
  bag.close();
}

bool contains(const nlohmann::json& interval, double value)
{
  return interval[0].get<double>() <= value && value <= interval[1].get<double>();
}

class LearnFromBags : public ::testing::Test
{
protected:
  std::string file(const std::string& name) const { return (dir_.path() / name).string(); }

  nlohmann::json fitNoise(const core::MotionNoiseParams& noise, double duration_s, const std::string& source)
  {
    test::NoiseFlightSettings settings;
    settings.noise = noise;
    settings.duration_s = duration_s;
    const std::string bag = file("flight_" + source + ".bag");
    const test::NoiseFlight flight = test::flyNoiseFlight(settings);
    BagContents contents;
    contents.truth = source == "truth";
    std::string markers_option;
    if (source == "belief")
    {
      std::map<int, Eigen::Vector2d> landmarks;
      contents.observations = test::markerObservations(flight, 2.0, 3.0, 0.01, 0.005, &landmarks, 107);
      contents.belief = true;
      std::vector<core::MarkerPose> markers;
      for (const auto& [id, position] : landmarks)
      {
        markers.push_back({id, position.x(), position.y(), 0.0, 0.2, {}});
      }
      const std::string markers_file = file("markers.yaml");
      core::MarkerMap("DICT_4X4_1000", markers).saveYaml(markers_file, "a grid of markers around the flight");
      markers_option = " --markers " + markers_file;
    }
    writeBag(bag, flight, lineRoadmap(), {}, contents);
    const std::string roadmap = file("roadmap.yaml");
    lineRoadmap().save(roadmap);
    const test::ToolRun run = test::runTool("learn_from_bags", "--bags " + bag + " --roadmap " + roadmap +
                                                                   " --fit-noise --source " + source + markers_option);
    EXPECT_EQ(run.exit_code, 0) << run.err;
    EXPECT_NE(run.err.find(bag), std::string::npos);  // the progress line names the bag
    return nlohmann::json::parse(run.out)["noise"];
  }

  void expectRecovers(const nlohmann::json& noise, const core::MotionNoiseParams& flown,
                      const core::MotionNoiseParams& other)
  {
    EXPECT_TRUE(contains(noise["linear"]["eta_ci95"], flown.eta_v)) << noise.dump();
    EXPECT_TRUE(contains(noise["linear"]["sigma_ci95"], flown.sigma_v)) << noise.dump();
    EXPECT_TRUE(contains(noise["angular"]["eta_ci95"], flown.eta_w)) << noise.dump();
    EXPECT_TRUE(contains(noise["angular"]["sigma_ci95"], flown.sigma_w)) << noise.dump();
    EXPECT_FALSE(contains(noise["linear"]["eta_ci95"], other.eta_v)) << noise.dump();
    EXPECT_FALSE(contains(noise["linear"]["sigma_ci95"], other.sigma_v)) << noise.dump();
    EXPECT_FALSE(contains(noise["angular"]["eta_ci95"], other.eta_w)) << noise.dump();
    EXPECT_FALSE(contains(noise["angular"]["sigma_ci95"], other.sigma_w)) << noise.dump();
  }

  test::TempDir dir_{"learn_from_bags_test"};
};

TEST_F(LearnFromBags, GivesTheNoiseBackFromTruth)
{
  const nlohmann::json high = fitNoise(test::highMotionNoise(), 300.0, "truth");
  EXPECT_EQ(high["source"], "truth");
  expectRecovers(high, test::highMotionNoise(), core::MotionNoiseParams{});
  expectRecovers(fitNoise(core::MotionNoiseParams{}, 300.0, "truth"), core::MotionNoiseParams{},
                 test::highMotionNoise());
}

TEST_F(LearnFromBags, GivesTheNoiseBackFromOdometry)
{
  const nlohmann::json high = fitNoise(test::highMotionNoise(), 900.0, "odometry");
  EXPECT_EQ(high["source"], "odometry");
  expectRecovers(high, test::highMotionNoise(), core::MotionNoiseParams{});
  expectRecovers(fitNoise(core::MotionNoiseParams{}, 900.0, "odometry"), core::MotionNoiseParams{},
                 test::highMotionNoise());
}

TEST_F(LearnFromBags, GivesTheNoiseBackFromTheSmoothedBelief)
{
  const nlohmann::json high = fitNoise(test::highMotionNoise(), 900.0, "belief");
  EXPECT_EQ(high["source"], "belief");
  EXPECT_GT(high["corrections"].get<int>(), 50000);
  EXPECT_EQ(high["unknown_markers"], 0);
  expectRecovers(high, test::highMotionNoise(), core::MotionNoiseParams{});
  expectRecovers(fitNoise(core::MotionNoiseParams{}, 900.0, "belief"), core::MotionNoiseParams{},
                 test::highMotionNoise());
}

TEST_F(LearnFromBags, TheGroundTruthEndsAtTheCollision)
{
  // After a collision the simulated drone lies still under the commands that follow: those poses are not eq. 3's.
  test::NoiseFlightSettings settings;
  settings.noise = test::highMotionNoise();
  test::NoiseFlight flight = test::flyNoiseFlight(settings);
  const double collision_s = 200.0;
  core::Pose2D wreck;
  for (core::TruthSample& sample : flight.truth)
  {
    if (sample.time_s <= collision_s)
    {
      wreck = sample.pose;
    }
    else
    {
      sample.pose = wreck;
    }
  }
  const std::string roadmap = file("roadmap.yaml");
  lineRoadmap().save(roadmap);
  BagContents contents;
  contents.collision_s = collision_s;
  writeBag(file("crash.bag"), flight, lineRoadmap(), {}, contents);
  contents.collision_s = -1.0;
  writeBag(file("crash_unmarked.bag"), flight, lineRoadmap(), {}, contents);
  const auto fit = [&](const std::string& bag)
  {
    const test::ToolRun run =
        test::runTool("learn_from_bags", "--bags " + file(bag) + " --roadmap " + roadmap + " --fit-noise");
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return nlohmann::json::parse(run.out);
  };
  const nlohmann::json cut = fit("crash.bag");
  EXPECT_NEAR(cut["bags"][0]["ground_truth"].get<double>(), 10000, 1);  // 200 s at 50 Hz
  EXPECT_TRUE(contains(cut["noise"]["linear"]["eta_ci95"], test::highMotionNoise().eta_v)) << cut.dump();
  EXPECT_TRUE(contains(cut["noise"]["linear"]["sigma_ci95"], test::highMotionNoise().sigma_v)) << cut.dump();
  // Without the collision on record the still poses spoil the fit: the check can fail.
  const nlohmann::json spoilt = fit("crash_unmarked.bag");
  EXPECT_FALSE(contains(spoilt["noise"]["linear"]["sigma_ci95"], test::highMotionNoise().sigma_v)) << spoilt.dump();
}

TEST_F(LearnFromBags, WritesThePosteriorOfTheFlownHops)
{
  const core::Roadmap roadmap = lineRoadmap();
  const std::string roadmap_path = file("roadmap.yaml"), prior = file("prior.yaml"), out = file("posterior.yaml");
  roadmap.save(roadmap_path);
  std::vector<core::HopEstimate> estimates;
  for (const core::Hop& hop : core::directedHops(roadmap))
  {
    core::HopEstimate e;
    e.from = hop.from;
    e.to = hop.to;
    e.samples = 200;
    e.successes = 190;
    e.misses = 10;
    e.probability = 0.95;
    estimates.push_back(e);
  }
  core::saveRoadmapWithTransitions(prior, roadmap, estimates);
  // 0 -> 1 flown 6 times (2 failures) over two bags, 1 -> 2 once.
  const test::NoiseFlight empty;
  writeBag(file("a.bag"), empty, roadmap, {{0, 1, true}, {0, 1, false}, {0, 1, true}, {1, 2, true}}, {});
  writeBag(file("b.bag"), empty, roadmap, {{0, 1, true}, {0, 1, false}, {0, 1, true}}, {});
  const test::ToolRun run =
      test::runTool("learn_from_bags", "--bags " + file("a.bag") + " " + file("b.bag") + " --roadmap " + roadmap_path +
                                           " --transitions " + prior + " --out " + out + " --prior-sample-size 20");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json summary = nlohmann::json::parse(run.out);
  ASSERT_EQ(summary["hops"].size(), 2u);
  EXPECT_EQ(summary["hops"][0]["successes"], 4);
  EXPECT_EQ(summary["hops"][0]["failures"], 2);
  const std::vector<core::HopEstimate> posterior = core::loadRoadmapTransitions(out);
  ASSERT_EQ(posterior.size(), 4u);
  const core::BetaPosterior expected = core::betaPosterior(0.95, 20, 4, 6);
  EXPECT_DOUBLE_EQ(posterior[0].probability, expected.mean);  // (19 + 4) / 26
  EXPECT_NEAR(posterior[0].probability, 23.0 / 26.0, 1e-12);
  EXPECT_EQ(posterior[0].samples, 26);
  EXPECT_DOUBLE_EQ(posterior[1].probability, 0.95);  // 1 -> 0 never flown
  EXPECT_NEAR(posterior[2].probability, 20.0 / 21.0, 1e-12);
}

TEST_F(LearnFromBags, BadBagsAreNamedErrors)
{
  const core::Roadmap roadmap = lineRoadmap();
  const std::string roadmap_path = file("roadmap.yaml"), prior = file("prior.yaml");
  roadmap.save(roadmap_path);
  core::saveRoadmapWithTransitions(prior, roadmap, {});
  const test::NoiseFlight empty;

  const std::string no_status = file("no_status.bag");
  BagContents contents;
  contents.status = false;
  writeBag(no_status, empty, roadmap, {{0, 1, true}}, contents);
  test::ToolRun run = test::runTool("learn_from_bags", "--bags " + no_status + " --roadmap " + roadmap_path +
                                                           " --transitions " + prior + " --out " + file("o.yaml"));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("bag '" + no_status + "': no messages on /mission/status"), std::string::npos) << run.err;

  run = test::runTool("learn_from_bags",
                      "--bags " + no_status + " --roadmap " + roadmap_path + " --fit-noise --source truth");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("no messages on /ground_truth/odom"), std::string::npos) << run.err;

  const std::string other_roadmap = file("other_roadmap.bag");
  writeBag(other_roadmap, empty, lineRoadmap(2.5), {{0, 1, true}}, {});
  run = test::runTool("learn_from_bags", "--bags " + other_roadmap + " --roadmap " + roadmap_path + " --transitions " +
                                             prior + " --out " + file("o.yaml"));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("bag '" + other_roadmap + "' was flown on another roadmap"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("state 2"), std::string::npos) << run.err;

  const std::string off_edges = file("off_edges.bag");
  contents = BagContents{};
  contents.roadmap = false;
  writeBag(off_edges, empty, roadmap, {{0, 2, true}}, contents);
  run = test::runTool("learn_from_bags", "--bags " + off_edges + " --roadmap " + roadmap_path + " --transitions " +
                                             prior + " --out " + file("o.yaml"));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("hop 0 -> 2"), std::string::npos) << run.err;

  run = test::runTool("learn_from_bags",
                      "--bags " + no_status + " --roadmap " + roadmap_path + " --fit-noise --source belief");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("--source belief needs --markers"), std::string::npos) << run.err;

  run =
      test::runTool("learn_from_bags", "--bags " + file("missing.bag") + " --roadmap " + roadmap_path + " --fit-noise");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("missing.bag': cannot be opened"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace uav_mdp_nav
