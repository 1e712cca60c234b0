// dynamic_reconfigure from the declarations (no master): which fields are served, an accepted change, a rejected
// one keeping every old value with a message naming the field, unknown names and wrong types, and a field that
// enters the estimate refused.
#include <algorithm>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "uav_mdp_nav/core/localization/aruco_detector.h"
#include "uav_mdp_nav/ros/cmd_vel_watchdog_params.h"
#include "uav_mdp_nav/ros/mission_executive_params.h"
#include "uav_mdp_nav/ros/reconfigurable_params.h"

namespace
{
using namespace uav_mdp_nav;

dynamic_reconfigure::Config doubleChange(const std::string& name, double value)
{
  dynamic_reconfigure::Config config;
  detail::addToConfig(config, name, value);
  return config;
}

std::vector<std::string> servedNames(const dynamic_reconfigure::Config& config)
{
  std::vector<std::string> names;
  for (const auto& entry : config.bools)
  {
    names.push_back(entry.name);
  }
  for (const auto& entry : config.ints)
  {
    names.push_back(entry.name);
  }
  for (const auto& entry : config.doubles)
  {
    names.push_back(entry.name);
  }
  for (const auto& entry : config.strs)
  {
    names.push_back(entry.name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

/// A struct that wrongly declares an estimate field reconfigurable.
struct GainParams
{
  double gain = 1.0;
  std::string validate() const { return core::checkFields("gain parameter", *this).error(); }
};
template <typename Visitor>
void visitFields(GainParams& p, Visitor& v)
{
  v.field(core::param("gain", "1/s", "a controller gain").positive().estimate().reconfigurable(), p.gain);
}
}  // namespace

TEST(ReconfigurableParams, ServesOnlyTheFieldsDeclaredReconfigurable)
{
  const std::vector<std::string> watchdog = servedNames(reconfigureConfig(CmdVelWatchdogParams{}, "watchdog"));
  EXPECT_EQ(watchdog, (std::vector<std::string>{"heartbeat_timeout_s", "stop_rate_hz"}));

  const std::vector<std::string> detector = servedNames(reconfigureConfig(core::ArucoDetectorParams{}, "detector"));
  EXPECT_EQ(detector,
            (std::vector<std::string>{"corner_refinement_window_px", "subpixel_corners", "threshold_window_max_px",
                                      "threshold_window_min_px", "threshold_window_step_px"}));
  // max_range_m and the noise of eq. 6 enter the estimate: never served.
  EXPECT_EQ(std::count(detector.begin(), detector.end(), "max_range_m"), 0);

  const dynamic_reconfigure::Config executive = reconfigureConfig(ExecutiveParams{}, "executive");
  const std::vector<std::string> names = servedNames(executive);
  EXPECT_EQ(names.size(), 10u);
  EXPECT_EQ(std::count(names.begin(), names.end(), "xy_goal_tolerance_m"), 1);
  EXPECT_EQ(std::count(names.begin(), names.end(), "map_frame"), 0);  // fixed at start
  ASSERT_EQ(executive.groups.size(), 1u);
  EXPECT_EQ(executive.groups[0].id, 0);
}

TEST(ReconfigurableParams, AnAcceptedChangeTakesEffect)
{
  ExecutiveParams params;
  const ReconfigureOutcome outcome = applyReconfigure(doubleChange("xy_goal_tolerance_m", 0.45), &params);
  EXPECT_TRUE(outcome.accepted) << outcome.error;
  EXPECT_EQ(params.xy_goal_tolerance_m, 0.45);
  // The reply carries the value in force.
  const dynamic_reconfigure::Config config = reconfigureConfig(params, "executive");
  const auto entry = std::find_if(config.doubles.begin(), config.doubles.end(),
                                  [](const auto& e) { return e.name == "xy_goal_tolerance_m"; });
  ASSERT_NE(entry, config.doubles.end());
  EXPECT_EQ(entry->value, 0.45);
}

TEST(ReconfigurableParams, AnIntegerIsTakenForADouble)
{
  CmdVelWatchdogParams params;
  dynamic_reconfigure::Config change;
  detail::addToConfig(change, "heartbeat_timeout_s", 3);
  EXPECT_TRUE(applyReconfigure(change, &params).accepted);
  EXPECT_EQ(params.heartbeat_timeout_s, 3.0);
}

TEST(ReconfigurableParams, ARejectedChangeKeepsEveryOldValueAndNamesTheField)
{
  ExecutiveParams params;
  dynamic_reconfigure::Config change = doubleChange("startup_timeout_s", 7.0);
  detail::addToConfig(change, "xy_goal_tolerance_m", -0.1);
  const ReconfigureOutcome outcome = applyReconfigure(change, &params);
  EXPECT_FALSE(outcome.accepted);
  EXPECT_NE(outcome.error.find("xy_goal_tolerance_m"), std::string::npos) << outcome.error;
  EXPECT_EQ(params.xy_goal_tolerance_m, ExecutiveParams{}.xy_goal_tolerance_m);
  EXPECT_EQ(params.startup_timeout_s, ExecutiveParams{}.startup_timeout_s);

  // A cross-field rule of validate() counts too: the largest threshold window below the smallest.
  core::ArucoDetectorParams detector;
  dynamic_reconfigure::Config windows;
  detail::addToConfig(windows, "threshold_window_max_px", 3);
  const ReconfigureOutcome window_outcome = applyReconfigure(windows, &detector);
  EXPECT_FALSE(window_outcome.accepted);
  EXPECT_NE(window_outcome.error.find("threshold_window"), std::string::npos) << window_outcome.error;
  EXPECT_EQ(detector.threshold_window_max_px, core::ArucoDetectorParams{}.threshold_window_max_px);

  // An unknown enum-like string is the struct's validate() too.
  dynamic_reconfigure::Config algorithm;
  detail::addToConfig(algorithm, "default_algorithm", std::string("dijkstra"));
  const ReconfigureOutcome algorithm_outcome = applyReconfigure(algorithm, &params);
  EXPECT_FALSE(algorithm_outcome.accepted);
  EXPECT_NE(algorithm_outcome.error.find("default_algorithm"), std::string::npos) << algorithm_outcome.error;
  EXPECT_EQ(params.default_algorithm, "mdp_r1");
}

TEST(ReconfigurableParams, UnknownNamesAndWrongTypesAreRejected)
{
  ExecutiveParams params;
  dynamic_reconfigure::Config fixed;
  detail::addToConfig(fixed, "map_frame", std::string("odom"));  // declared, but not reconfigurable
  const ReconfigureOutcome fixed_outcome = applyReconfigure(fixed, &params);
  EXPECT_FALSE(fixed_outcome.accepted);
  EXPECT_NE(fixed_outcome.error.find("'map_frame'"), std::string::npos) << fixed_outcome.error;
  EXPECT_EQ(params.map_frame, "map");

  dynamic_reconfigure::Config wrong;
  detail::addToConfig(wrong, "plan_timeout_s", true);
  const ReconfigureOutcome wrong_outcome = applyReconfigure(wrong, &params);
  EXPECT_FALSE(wrong_outcome.accepted);
  EXPECT_NE(wrong_outcome.error.find("'plan_timeout_s' given with the wrong type"), std::string::npos)
      << wrong_outcome.error;
}

TEST(ReconfigurableParams, AFieldThatEntersTheEstimateIsNeverServed)
{
  try
  {
    reconfigureConfig(GainParams{}, "gain parameter");
    FAIL() << "a reconfigurable estimate field was served";
  }
  catch (const std::logic_error& e)
  {
    EXPECT_NE(std::string(e.what()).find("'gain'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("estimate"), std::string::npos) << e.what();
  }
  GainParams params;
  EXPECT_FALSE(applyReconfigure(doubleChange("gain", 2.0), &params).accepted);
  EXPECT_EQ(params.gain, 1.0);
}
