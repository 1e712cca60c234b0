// Parameter declarations (core/common/param_fields.h): validation, JSON, enum names and docs derived from one
// field list; the planner's estimate key covers the flown nodes' settings (the controller under controller/, the
// EKF under ekf/, the detector under detector/) and nothing else; the shipped config files hold the declared keys.
#include <cmath>
#include <map>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "uav_mdp_nav/core/bebop/bebop_command_scaling.h"
#include "uav_mdp_nav/core/bebop/bebop_odometry.h"
#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/core/estimation/transition_cache.h"
#include "uav_mdp_nav/core/estimation/transition_estimator.h"
#include "uav_mdp_nav/core/localization/aruco_detector.h"
#include "uav_mdp_nav/core/localization/camera_renderer.h"
#include "uav_mdp_nav/core/localization/timed_ekf.h"
#include "uav_mdp_nav/core/mission/mission_supervisor.h"
#include "uav_mdp_nav/core/motion/switching_controller.h"
#include "uav_mdp_nav/core/motion/unicycle_simulator.h"
#include "uav_mdp_nav/core/planning/planner.h"
#include "uav_mdp_nav/core/roadmap/prm_builder.h"
#include "uav_mdp_nav/core/visualization/trajectory_decimator.h"

namespace
{
using namespace uav_mdp_nav::core;

const std::string kSource = UAV_SOURCE_DIR;

/// The declared keys of params (prefixed as declared) and their defaults.
template <typename Params>
std::map<std::string, nlohmann::json> declaredDefaults(const Params& params)
{
  std::map<std::string, nlohmann::json> defaults;
  for (const nlohmann::json& doc : fieldDocs(params))
  {
    defaults[doc["key"].get<std::string>()] = doc["default"];
  }
  return defaults;
}

TEST(ParamFields, ValidationNamesTheDeclaredKeyAndTheValue)
{
  ControllerParams controller;
  EXPECT_EQ(controller.validate(), "");
  controller.kd2 = -1.0;
  EXPECT_EQ(controller.validate(), "controller parameter 'kd2' must be finite and > 0, got -1");
  controller.kd2 = std::nan("");
  EXPECT_NE(controller.validate().find("'kd2'"), std::string::npos) << controller.validate();

  TransitionEstimatorParams estimator;
  estimator.time_limit_factor = 0.5;
  EXPECT_EQ(estimator.validate(), "transition estimator 'time_limit_factor' must be >= 1, got 0.5");
  estimator = TransitionEstimatorParams{};
  estimator.estimation_error.correlation_time_s = 0.0;
  EXPECT_EQ(estimator.validate(), "estimation error 'correlation_time_s' must be finite and > 0, got 0");
  estimator.belief_model = BeliefModel::Exact;  // the belief-error model is not used: not checked
  EXPECT_EQ(estimator.validate(), "");
}

TEST(ParamFields, JsonHoldsEveryDeclaredFieldUnderItsPrefixedKeyWithEnumsByName)
{
  TransitionEstimatorParams params;
  params.noise.mode = NoiseMode::PerRollout;
  params.controller.kp1 = 0.7;
  const nlohmann::json json = fieldsJson(params);
  EXPECT_EQ(json.at("controller/kp1").get<double>(), 0.7);
  EXPECT_EQ(json.at("noise_mode"), "per_rollout");
  EXPECT_EQ(json.at("belief_model"), "gauss_markov");
  EXPECT_EQ(json.at("belief_position_std_m").get<double>(), 0.05);
  EXPECT_EQ(json.at("ekf/sigma_v").get<double>(), 0.0141);  // the rollouts' filter default
  EXPECT_EQ(json.at("detector/sigma_range_m").get<double>(), 0.002);
  EXPECT_EQ(json.at("ekf_hop_start_pilot_rounds").get<int>(), 3);
  EXPECT_EQ(json.at("threads").get<int>(), 0);
  // threads does not enter the estimate; everything else of the estimator does.
  const nlohmann::json estimate = estimateFieldsJson(params);
  EXPECT_FALSE(estimate.contains("threads"));
  EXPECT_EQ(estimate.size() + 1, json.size());
}

TEST(ParamFields, EnumNamesParseInTheirDeclaredOrderAndNothingElse)
{
  FieldSpec spec = param("belief_model", "", "").oneOf("gauss_markov|exact|ekf");
  BeliefModel model = BeliefModel::GaussMarkov;
  EXPECT_TRUE(parseEnumField(spec, "ekf", &model));
  EXPECT_EQ(model, BeliefModel::Ekf);
  EXPECT_TRUE(parseEnumField(spec, "exact", &model));
  EXPECT_EQ(model, BeliefModel::Exact);
  EXPECT_FALSE(parseEnumField(spec, "kalman", &model));
  EXPECT_EQ(model, BeliefModel::Exact);
  // A declaration whose order disagrees with the enum's names does not parse.
  FieldSpec wrong = param("belief_model", "", "").oneOf("exact|gauss_markov|ekf");
  EXPECT_FALSE(parseEnumField(wrong, "exact", &model));
}

TEST(ParamFields, DocsGiveTypeDefaultUnitRuleAndEstimateOfEachField)
{
  const nlohmann::json docs = fieldDocs(TransitionEstimatorParams{});
  std::map<std::string, nlohmann::json> by_key;
  for (const nlohmann::json& doc : docs)
  {
    EXPECT_TRUE(by_key.emplace(doc["key"].get<std::string>(), doc).second) << "declared twice: " << doc["key"];
    EXPECT_FALSE(doc["description"].get<std::string>().empty()) << doc["key"];
  }
  EXPECT_EQ(by_key.at("controller/kp1")["type"], "double");
  EXPECT_EQ(by_key.at("controller/kp1")["unit"], "1/s^2");
  EXPECT_EQ(by_key.at("controller/kp1")["rule"], "finite and > 0");
  EXPECT_TRUE(by_key.at("controller/kp1")["estimate"].get<bool>());
  EXPECT_EQ(by_key.at("samples")["type"], "int");
  EXPECT_EQ(by_key.at("samples")["default"].get<int>(), 200);
  EXPECT_EQ(by_key.at("samples")["flag"], "--samples");
  EXPECT_EQ(by_key.at("belief_model")["rule"], "one of gauss_markov|exact|ekf");
  EXPECT_EQ(by_key.at("adaptive")["type"], "bool");
  EXPECT_FALSE(by_key.at("threads")["estimate"].get<bool>());
}

// The planner's rollouts fly the flown nodes' settings, so the key must change with them: a controller gain, the
// EKF's motion noise, the detector's observation noise; and not with a setting that leaves the estimate alone.
TEST(ParamFields, EstimateKeyCoversTheFlownNodesSettingsAndNothingUnrelated)
{
  const std::string maps = kSource + "/maps/";
  const std::string yaml = readFileBytes(maps + "paper_room.yaml");
  const OccupancyMap map = OccupancyMap::loadFromYaml(maps + "paper_room.yaml");
  const Roadmap roadmap = Roadmap::load(maps + "paper_room_roadmap.yaml");
  auto key = [&](const TransitionEstimatorParams& params)
  { return transitionCacheKey(yaml, map, roadmap, params, 0.25); };

  TransitionEstimatorParams gauss_markov;
  TransitionEstimatorParams ekf;
  ekf.belief_model = BeliefModel::Ekf;
  ekf.ekf_rollout.markers = std::make_shared<const MarkerMap>(MarkerMap::loadYaml(maps + "paper_room_markers.yaml"));
  for (const TransitionEstimatorParams& base : {gauss_markov, ekf})
  {
    TransitionEstimatorParams gain = base;
    gain.controller.kp1 = 0.6;  // controller/kp1, from config/switching_controller.yaml
    EXPECT_NE(key(gain), key(base)) << toString(base.belief_model);
    TransitionEstimatorParams limit = base;
    limit.controller.max_angular_speed_radps = 0.4;
    EXPECT_NE(key(limit), key(base)) << toString(base.belief_model);
    TransitionEstimatorParams threads = base;
    threads.threads = 7;  // the estimate does not depend on it
    EXPECT_EQ(key(threads), key(base)) << toString(base.belief_model);
  }
  TransitionEstimatorParams ekf_noise = ekf;
  ekf_noise.ekf_rollout.filter.ekf.motion_noise.sigma_v = 0.02;  // ekf/sigma_v, config/ekf_localization.yaml
  EXPECT_NE(key(ekf_noise), key(ekf));
  TransitionEstimatorParams reading_period = ekf;
  reading_period.ekf_rollout.filter.reading_period_s = 0.25;  // ekf/reading_period_s
  EXPECT_NE(key(reading_period), key(ekf));
  TransitionEstimatorParams detector_noise = ekf;
  detector_noise.ekf_rollout.observations.noise.sigma_bearing_rad = 0.008;  // detector/sigma_bearing_rad
  EXPECT_NE(key(detector_noise), key(ekf));
  // Without the EKF in the rollouts, its settings do not split the cache.
  TransitionEstimatorParams unused = gauss_markov;
  unused.ekf_rollout.filter.ekf.motion_noise.sigma_v = 0.02;
  unused.ekf_rollout.observations.noise.sigma_bearing_rad = 0.008;
  EXPECT_EQ(key(unused), key(gauss_markov));
  // The key JSON names them by the keys the planner loads.
  const nlohmann::json json = estimateKeyJson(ekf);
  for (const char* loaded : {"controller/kp1", "ekf/sigma_v", "ekf/gate_chi2", "detector/sigma_range_m", "samples"})
  {
    EXPECT_TRUE(json.contains(loaded)) << loaded << " in " << json.dump();
  }
  EXPECT_FALSE(json.contains("threads"));
}

/// The keys and values of a shipped YAML file.
std::map<std::string, YAML::Node> yamlKeys(const std::string& file)
{
  std::map<std::string, YAML::Node> keys;
  for (const auto& entry : YAML::LoadFile(kSource + "/config/" + file))
  {
    keys[entry.first.as<std::string>()] = entry.second;
  }
  return keys;
}

/// Every key of `declared` (those starting with prefix, prefix removed) is in the file, with the declared default
/// when check_values.
void expectFileHoldsTheDeclaredDefaults(const std::map<std::string, nlohmann::json>& declared,
                                        const std::string& prefix, const std::string& file, bool check_values = true)
{
  const std::map<std::string, YAML::Node> keys = yamlKeys(file);
  int checked = 0;
  for (const auto& [declared_key, value] : declared)
  {
    if (declared_key.rfind(prefix, 0) != 0)
    {
      continue;
    }
    const std::string key = declared_key.substr(prefix.size());
    ++checked;
    if (keys.count(key) == 0)
    {
      ADD_FAILURE() << file << " lacks '" << key << "'";
      continue;
    }
    if (!check_values)
    {
      continue;
    }
    if (value.is_number_float())
    {
      EXPECT_DOUBLE_EQ(keys.at(key).as<double>(), value.get<double>()) << file << ": " << key;
    }
    else if (value.is_number_integer())
    {
      EXPECT_EQ(keys.at(key).as<long long>(), value.get<long long>()) << file << ": " << key;
    }
    else if (value.is_boolean())
    {
      EXPECT_EQ(keys.at(key).as<bool>(), value.get<bool>()) << file << ": " << key;
    }
    else if (value.is_string())
    {
      EXPECT_EQ(keys.at(key).as<std::string>(), value.get<std::string>()) << file << ": " << key;
    }
  }
  EXPECT_GE(checked, 2) << prefix << " " << file;
}

// What the planner loads under controller/, ekf/ and detector/ is the flown nodes' own files; those hold every such
// key with the flown node's default, and the planner's own file repeats none of them.
TEST(ParamFields, ThePlannersBorrowedKeysAreTheFlownNodesFiles)
{
  TransitionEstimatorParams planner;
  planner.ekf_rollout.filter = localizationNodeFilterDefaults();  // the EKF node's defaults, as its file has them
  const std::map<std::string, nlohmann::json> declared = declaredDefaults(planner);
  expectFileHoldsTheDeclaredDefaults(declared, "controller/", "switching_controller.yaml");
  expectFileHoldsTheDeclaredDefaults(declared, "ekf/", "ekf_localization.yaml");
  expectFileHoldsTheDeclaredDefaults(declared, "detector/", "aruco_detector.yaml");
  for (const auto& [key, value] : yamlKeys("mdp_planner.yaml"))
  {
    EXPECT_EQ(declaredDefaults(ControllerParams{}).count(key), 0u) << "mdp_planner.yaml repeats controller key " << key;
    EXPECT_EQ(key.find('/'), std::string::npos) << key;
  }
}

// Each node's shipped file documents every declared key of its own (no '/': those are borrowed; a file may set a
// value other than the built-in default, e.g. roadmap_builder's 300 states).
TEST(ParamFields, EveryShippedConfigDocumentsItsDeclaredKeys)
{
  auto own = [](std::map<std::string, nlohmann::json> declared)
  {
    for (auto it = declared.begin(); it != declared.end();)
    {
      it = it->first.find('/') != std::string::npos ? declared.erase(it) : std::next(it);
    }
    return declared;
  };
  auto merged = [](std::map<std::string, nlohmann::json> a, const std::map<std::string, nlohmann::json>& b)
  {
    a.insert(b.begin(), b.end());
    return a;
  };
  expectFileHoldsTheDeclaredDefaults(declaredDefaults(ControllerParams{}), "", "switching_controller.yaml", false);
  expectFileHoldsTheDeclaredDefaults(declaredDefaults(localizationNodeFilterDefaults()), "", "ekf_localization.yaml",
                                     false);
  expectFileHoldsTheDeclaredDefaults(declaredDefaults(ArucoDetectorParams{}), "", "aruco_detector.yaml", false);
  expectFileHoldsTheDeclaredDefaults(
      merged(declaredDefaults(SimulatorParams{}), declaredDefaults(CameraRendererParams{})), "", "unicycle_sim.yaml",
      false);
  expectFileHoldsTheDeclaredDefaults(
      own(merged(declaredDefaults(TransitionEstimatorParams{}), declaredDefaults(PlannerParams{}))), "",
      "mdp_planner.yaml", false);
  expectFileHoldsTheDeclaredDefaults(declaredDefaults(PrmParams{}), "", "roadmap_builder.yaml", false);
  expectFileHoldsTheDeclaredDefaults(declaredDefaults(TrajectoryDecimatorParams{}), "", "mission_visualizer.yaml",
                                     false);
  expectFileHoldsTheDeclaredDefaults(
      merged(declaredDefaults(BebopCommandScalingParams{}), declaredDefaults(BebopOdometryParams{})), "",
      "bebop_adapter.yaml", false);
  // The executive's file repeats the supervisor's defaults (test_mission_supervisor checks it lists nothing else).
  expectFileHoldsTheDeclaredDefaults(declaredDefaults(MissionSupervisorParams{}), "", "mission_executive.yaml");
}

// The belief-error model has one default, the declaration's: the planner's file repeats it.
TEST(ParamFields, TheBeliefErrorModelHasOneDefault)
{
  const TransitionEstimatorParams defaults;
  const std::map<std::string, YAML::Node> planner = yamlKeys("mdp_planner.yaml");
  EXPECT_DOUBLE_EQ(planner.at("belief_position_std_m").as<double>(), defaults.estimation_error.position_std_m);
  EXPECT_DOUBLE_EQ(planner.at("belief_heading_std_rad").as<double>(), defaults.estimation_error.heading_std_rad);
  EXPECT_DOUBLE_EQ(planner.at("belief_correlation_time_s").as<double>(), defaults.estimation_error.correlation_time_s);
}
}  // namespace
