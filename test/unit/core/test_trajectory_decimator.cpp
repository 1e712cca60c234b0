// TrajectoryDecimator: keeps a pose per distance, turn or time step, restarts when time jumps back (a bag that
// loops), ignores small steps back and non-finite input, caps the length.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "uav_mdp_nav/core/visualization/trajectory_decimator.h"

namespace
{
using namespace uav_mdp_nav::core;
using Result = TrajectoryDecimator::Result;

TrajectoryDecimatorParams params()
{
  TrajectoryDecimatorParams p;
  p.min_distance_m = 0.1;
  p.min_heading_change_rad = 0.2;
  p.max_interval_s = 1.0;
  p.time_jump_back_s = 0.5;
  p.max_poses = 100;
  return p;
}

TEST(TrajectoryDecimator, KeepsOnePosePerDistanceStep)
{
  TrajectoryDecimator d(params());
  // 50 Hz at 0.4 m/s for 2 s: 0.8 m, so one pose per 0.1 m (every 13th message: 12 x 8 mm < 0.1 m).
  int kept = 0;
  for (int i = 0; i <= 100; ++i)
  {
    kept += d.add(0.02 * i, {0.008 * i, 0.0, 0.0}) == Result::Kept;
  }
  EXPECT_EQ(kept, static_cast<int>(d.poses().size()));
  EXPECT_EQ(d.poses().size(), 8u);  // x = 0, 0.104, 0.208, ... 0.728: every 13th message
  for (std::size_t i = 1; i < d.poses().size(); ++i)
  {
    EXPECT_GE(d.poses()[i].pose.x - d.poses()[i - 1].pose.x, 0.1 - 1e-12);
    EXPECT_LT(d.poses()[i].pose.x - d.poses()[i - 1].pose.x, 0.1 + 0.008);
  }
}

TEST(TrajectoryDecimator, TurnInPlaceAndHoverAreKept)
{
  TrajectoryDecimator d(params());
  EXPECT_EQ(d.add(0.0, {1.0, 1.0, 0.0}), Result::Kept);
  EXPECT_EQ(d.add(0.1, {1.0, 1.0, 0.15}), Result::Skipped);
  EXPECT_EQ(d.add(0.2, {1.0, 1.0, 0.25}), Result::Kept);  // turned 0.25 rad
  EXPECT_EQ(d.add(0.3, {1.0, 1.0, 0.25}), Result::Skipped);
  EXPECT_EQ(d.add(1.2, {1.0, 1.0, 0.25}), Result::Kept);  // hovering: one pose per max_interval_s
  // The heading wraps: 3.1 to -3.1 is 0.08 rad, not 6.2.
  TrajectoryDecimator w(params());
  w.add(0.0, {0.0, 0.0, 3.1});
  EXPECT_EQ(w.add(0.1, {0.0, 0.0, -3.1}), Result::Skipped);
}

TEST(TrajectoryDecimator, ZeroIntervalNeverKeepsByTime)
{
  TrajectoryDecimatorParams p = params();
  p.max_interval_s = 0.0;
  TrajectoryDecimator d(p);
  d.add(0.0, {0.0, 0.0, 0.0});
  EXPECT_EQ(d.add(100.0, {0.0, 0.0, 0.0}), Result::Skipped);
}

TEST(TrajectoryDecimator, RestartsWhenTimeJumpsBack)
{
  TrajectoryDecimator d(params());
  for (int i = 0; i < 20; ++i)
  {
    d.add(10.0 + i, {0.2 * i, 0.0, 0.0});
  }
  ASSERT_EQ(d.poses().size(), 20u);
  EXPECT_EQ(d.add(28.8, {5.0, 5.0, 0.0}), Result::OutOfOrder);  // 0.2 s back: jitter, ignored
  EXPECT_EQ(d.poses().size(), 20u);
  EXPECT_EQ(d.add(10.0, {0.0, 0.0, 0.0}), Result::Restarted);  // the bag looped
  EXPECT_EQ(d.restarts(), 1u);
  ASSERT_EQ(d.poses().size(), 1u);
  EXPECT_EQ(d.poses().front().t, 10.0);
  EXPECT_EQ(d.add(10.5, {0.5, 0.0, 0.0}), Result::Kept);  // and grows again from there
}

TEST(TrajectoryDecimator, NonFiniteInputIsRejected)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  TrajectoryDecimator d(params());
  EXPECT_EQ(d.add(nan, {0.0, 0.0, 0.0}), Result::Rejected);
  EXPECT_EQ(d.add(0.0, {nan, 0.0, 0.0}), Result::Rejected);
  EXPECT_EQ(d.add(0.0, {0.0, inf, 0.0}), Result::Rejected);
  EXPECT_EQ(d.add(0.0, {0.0, 0.0, nan}), Result::Rejected);
  EXPECT_TRUE(d.poses().empty());
  EXPECT_EQ(d.add(0.0, {0.0, 0.0, 0.0}), Result::Kept);
  EXPECT_EQ(d.add(inf, {1.0, 0.0, 0.0}), Result::Rejected);  // an infinite stamp would block every later pose
  EXPECT_EQ(d.add(1.0, {1.0, 0.0, 0.0}), Result::Kept);
}

TEST(TrajectoryDecimator, DropsTheOldestBeyondMaxPoses)
{
  TrajectoryDecimatorParams p = params();
  p.max_poses = 5;
  TrajectoryDecimator d(p);
  for (int i = 0; i < 12; ++i)
  {
    d.add(i, {1.0 * i, 0.0, 0.0});
  }
  ASSERT_EQ(d.poses().size(), 5u);
  EXPECT_EQ(d.poses().front().pose.x, 7.0);
  EXPECT_EQ(d.poses().back().pose.x, 11.0);
}

TEST(TrajectoryDecimator, InvalidParamsNameTheField)
{
  TrajectoryDecimatorParams p = params();
  p.min_distance_m = -0.1;
  EXPECT_NE(p.validate().find("'min_distance_m'"), std::string::npos);
  p = params();
  p.time_jump_back_s = 0.0;
  EXPECT_NE(p.validate().find("'time_jump_back_s'"), std::string::npos);
  p = params();
  p.max_poses = 1;
  EXPECT_NE(p.validate().find("'max_poses'"), std::string::npos);
  p = params();
  p.max_interval_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(p.validate().find("'max_interval_s'"), std::string::npos);
  EXPECT_THROW(TrajectoryDecimator{p}, std::invalid_argument);
  EXPECT_EQ(params().validate(), "");
  EXPECT_EQ(TrajectoryDecimatorParams().validate(), "");
}

TEST(TrajectoryDecimator, ShippedConfigIsValid)
{
  const YAML::Node config = YAML::LoadFile(std::string(UAV_SOURCE_DIR) + "/config/mission_visualizer.yaml");
  TrajectoryDecimatorParams p;
  p.min_distance_m = config["min_distance_m"].as<double>();
  p.min_heading_change_rad = config["min_heading_change_rad"].as<double>();
  p.max_interval_s = config["max_interval_s"].as<double>();
  p.time_jump_back_s = config["time_jump_back_s"].as<double>();
  p.max_poses = config["max_poses"].as<std::size_t>();
  EXPECT_EQ(p.validate(), "");
  const TrajectoryDecimatorParams defaults;  // the file documents the struct's defaults
  EXPECT_EQ(p.min_distance_m, defaults.min_distance_m);
  EXPECT_EQ(p.min_heading_change_rad, defaults.min_heading_change_rad);
  EXPECT_EQ(p.max_interval_s, defaults.max_interval_s);
  EXPECT_EQ(p.time_jump_back_s, defaults.time_jump_back_s);
  EXPECT_EQ(p.max_poses, defaults.max_poses);
}

}  // namespace
