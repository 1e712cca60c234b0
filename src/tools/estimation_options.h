#pragma once

// The command-line options that `plan` and `evaluate` share: the declared estimator fields' flags (Algorithm 1's
// sampling, the rollouts' belief-error model, the EKF rollouts' hop start), the planner's, the transition cache;
// and the start/goal check before a long estimate.
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <list>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/core/planning/planner.h"
#include "uav_mdp_nav/core/roadmap/map_bundle.h"
#include "uav_mdp_nav/core/roadmap/roadmap.h"
#include "uav_mdp_nav/core/estimation/roadmap_estimation.h"
#include "uav_mdp_nav/core/estimation/transition_estimator.h"

namespace uav_mdp_nav
{
namespace tools
{
/// The flags of declared fields (FieldSpec::flag, common/param_fields.h): an option per field with a flag, its help
/// the declaration's description, unit and rule; bools are flags; enums take a name, parsed by apply() (after
/// CLI11's parse) so that a bad one is an error naming the flag. Keys in `excluded` get no option.
class DeclaredOptions
{
public:
  DeclaredOptions(CLI::App& app, std::set<std::string> excluded = {}) : app_(app), excluded_(std::move(excluded)) {}
  DeclaredOptions(const DeclaredOptions&) = delete;
  DeclaredOptions& operator=(const DeclaredOptions&) = delete;

  /// Adds the options of params' declared fields; params must outlive the parse and apply().
  template <typename Params>
  void add(Params& params)
  {
    visitFields(params, *this);
  }

  template <typename T>
  void field(const core::FieldSpec& spec, T& value)
  {
    if (spec.flag.empty() || excluded_.count(spec.key) != 0)
    {
      return;
    }
    std::string help = spec.description;
    if (!spec.unit.empty())
    {
      help += ", " + spec.unit;
    }
    if (!spec.ruleText().empty())
    {
      help += " (" + spec.ruleText() + ")";
    }
    if constexpr (std::is_enum_v<T>)
    {
      names_.push_back(core::enumName(value));
      std::string& name = names_.back();
      app_.add_option(spec.flag, name, help)->type_name(spec.choices)->capture_default_str();
      parsers_.push_back(
          [spec, &name, &value]
          {
            if (!core::parseEnumField(spec, name, &value))
            {
              throw std::invalid_argument(spec.flag + " must be one of " + spec.choices + ", got '" + name + "'");
            }
          });
    }
    else if constexpr (std::is_same_v<T, bool>)
    {
      app_.add_flag(spec.flag, value, help);
    }
    else
    {
      app_.add_option(spec.flag, value, help)->capture_default_str();
    }
  }

  template <typename Params>
  void group(const std::string& prefix, Params& nested, bool in_estimate = true)
  {
    core::visitPrefixed(*this, prefix, nested, in_estimate);
  }

  /// Parses the enum flags given; throws std::invalid_argument naming the flag.
  void apply() const
  {
    for (const auto& parse : parsers_)
    {
      parse();
    }
  }

private:
  CLI::App& app_;
  std::set<std::string> excluded_;
  std::list<std::string> names_;  // stable addresses: CLI11 writes into them
  std::vector<std::function<void()>> parsers_;
};

/// The motion-noise levels of eq. 4 that plan and evaluate share (--noise): none, default (eta 0.1, sigma 0.01),
/// high (eta 0.2, sigma 0.05) and very_high (eta 0.3, sigma 0.1), for V and w alike.
inline constexpr const char* kNoiseLevels = "none, default, high or very_high";

/// Sets eta and sigma of eq. 4 (V and w alike) to the level's; throws std::invalid_argument naming --noise and the
/// levels on an unknown one. The noise mode is left as it is.
inline void applyNoiseLevel(const std::string& level, core::MotionNoiseParams* noise)
{
  const core::MotionNoiseParams shipped;  // the default level
  static const std::map<std::string, std::pair<double, double>> levels = {
      {"none", {0.0, 0.0}}, {"high", {0.2, 0.05}}, {"very_high", {0.3, 0.1}}};
  if (level == "default")
  {
    noise->eta_v = shipped.eta_v;
    noise->eta_w = shipped.eta_w;
    noise->sigma_v = shipped.sigma_v;
    noise->sigma_w = shipped.sigma_w;
    return;
  }
  const auto found = levels.find(level);
  if (found == levels.end())
  {
    throw std::invalid_argument(std::string("--noise must be ") + kNoiseLevels + ", got '" + level + "'");
  }
  noise->eta_v = noise->eta_w = found->second.first;
  noise->sigma_v = noise->sigma_w = found->second.second;
}

/// --hop-times-only: the planner's option that is not a declared field's (--time-weight is).
inline void addHopTimesOnlyOption(CLI::App& app, bool& hop_times_only)
{
  app.add_flag("--hop-times-only", hop_times_only,
               "the MDPs' time is the hops' alone (the paper's T): do not price the turns in place between them");
}

/// The tools' calibrated default, as config/mdp_planner.yaml's (docs/calibration.md): the EKF in every rollout
/// (belief_model ekf: the missions' readings, observations of the marker map, filter) with the hop start measured by
/// a pilot pass (ekf_hop_start measured). Set before the options are added, so --help shows it and a flag overrides it.
inline void useCalibratedBeliefModel(core::TransitionEstimatorParams* params)
{
  params->belief_model = core::BeliefModel::Ekf;
  params->ekf_rollout.hop_start = core::HopStartMode::Measured;
}

/// The roadmap and marker map plan and evaluate fly on (docs/own_map.md): each one given, which must exist; else
/// the map's own beside it (<map dir>/<map name>_roadmap.yaml, _markers.yaml) when there; else the map's bundle
/// (core/roadmap/map_bundle.h): generated into `bundle_dir` (empty: defaultMapBundleDir()), checked against the map,
/// reused by the next run. One line on stderr says what was generated unless `quiet`.
struct MissionFiles
{
  std::string roadmap;
  std::string markers;
};
inline MissionFiles missionFiles(const std::string& tool, const std::string& map_path, const std::string& roadmap,
                                 const std::string& markers, double footprint_radius_m, const std::string& bundle_dir,
                                 bool quiet)
{
  for (const auto& [flag, path] :
       {std::pair<const char*, const std::string&>{"--roadmap", roadmap}, {"--markers", markers}})
  {
    if (!path.empty() && !std::filesystem::is_regular_file(path))
    {
      throw std::invalid_argument(std::string(flag) + ": file '" + path + "' does not exist");
    }
  }
  const auto beside = [&map_path](const char* suffix)
  {
    const std::filesystem::path map(map_path);
    const std::string path = (map.parent_path() / (map.stem().string() + suffix)).string();
    return std::filesystem::is_regular_file(path) ? path : std::string();
  };
  MissionFiles files{roadmap.empty() ? beside("_roadmap.yaml") : roadmap,
                     markers.empty() ? beside("_markers.yaml") : markers};
  if (!files.roadmap.empty() && !files.markers.empty())
  {
    return files;
  }
  core::MapBundleOptions options;
  options.cache_dir = bundle_dir;
  options.footprint_radius_m = footprint_radius_m;
  const core::MapBundle bundle = core::prepareMapBundle(map_path, files.roadmap, files.markers, options);
  if (!quiet)
  {
    std::cerr << tool << ": the map has no " << (files.roadmap.empty() ? "roadmap" : "marker map")
              << (files.roadmap.empty() && files.markers.empty() ? " nor marker map" : "")
              << " beside it: " << (bundle.roadmap_generated || bundle.markers_generated ? "generated" : "reused")
              << " in " << bundle.generated_dir << " (" << bundle.roadmap_states << " states, " << bundle.markers
              << " markers)" << std::endl;
  }
  return MissionFiles{bundle.roadmap_file, bundle.marker_map_file};
}

/// --paper: the paper's method exactly (Sec. II-B, Algorithm 1): the controller on the true pose (belief_model
/// exact), Algorithm 1's per-rollout noise, the MDPs' time the hops' alone, rollouts flown for the nominal time
/// (time-limit factor 1) and no phase risks. A flag that sets one of these itself conflicts with the preset: an
/// error naming it, so that a run called "the paper's" is one.
inline void addPaperOption(CLI::App& app, bool& paper)
{
  app.add_flag(
      "--paper", paper,
      "the paper's method: belief model exact (true pose), per-rollout noise (Algorithm 1), hop times only, "
      "time-limit factor 1 (Algorithm 1's timeout rule), no phase risks; conflicts with the flags that set these");
}

/// The flags --paper sets; given together with --paper they are an error.
inline const std::set<std::string>& paperConflictingFlags()
{
  static const std::set<std::string> flags = {"--belief-model",      "--belief-aware",  "--noise-mode",
                                              "--time-limit-factor", "--ekf-hop-start", "--estimate-phases",
                                              "--hop-timeout-rule"};
  return flags;
}

/// Applies --paper after the other flags are parsed; throws std::invalid_argument naming a conflicting flag.
inline void applyPaperPreset(const CLI::App& app, core::TransitionEstimatorParams* params, bool* hop_times_only)
{
  for (const CLI::Option* option : app.get_options())
  {
    if (option->count() > 0 && paperConflictingFlags().count(option->get_name()) != 0)
    {
      throw std::invalid_argument("--paper sets " + option->get_name() +
                                  " itself (belief model exact, per-rollout noise, hop times only, time-limit factor "
                                  "1): drop one of the two");
    }
  }
  params->belief_model = core::BeliefModel::Exact;
  params->noise.mode = core::NoiseMode::PerRollout;
  params->time_limit_factor = 1.0;
  *hop_times_only = true;
  // The paper's rollouts fly the hop alone, judged by the distance to s' at the end of the nominal time.
  params->supervision.estimate_phases = false;
  params->supervision.hop_timeout_rule = core::HopTimeoutRule::TimeLimitFactor;
}

/// The planner flies the estimator's controller: its speed bounds A*'s heuristic, its heading law times the turns.
inline void matchPlannerToEstimator(const core::TransitionEstimatorParams& params, bool hop_times_only,
                                    core::PlannerParams* planner)
{
  planner->max_linear_speed_mps = params.controller.max_linear_speed_mps;
  planner->controller = params.controller;
  planner->control_dt_s = params.dt_s;
  planner->price_turns = !hop_times_only;
}

/// The EKF rollouts' hop start as the estimate flew it (the measured values in mode measured) for the tools'
/// JSON: hop_start (mode), initial_position_std_m, initial_heading_std_rad, start_offset_position_std_m,
/// start_offset_heading_std_rad, measured_hop_start (hopStartToJson, null in mode fixed).
inline nlohmann::json ekfHopStartJson(const core::EkfRolloutParams& ekf, const core::RoadmapEstimate& estimate)
{
  const core::EkfRolloutParams used = estimate.hop_start ? core::withHopStart(ekf, *estimate.hop_start) : ekf;
  return {
      {"hop_start", core::toString(ekf.hop_start)},
      {"initial_position_std_m", used.initial_position_std_m},
      {"initial_heading_std_rad", used.initial_heading_std_rad},
      {"start_offset_position_std_m", used.start_offset_position_std_m},
      {"start_offset_heading_std_rad", used.start_offset_heading_std_rad},
      {"heading_aimed_by_belief", used.heading_aimed_by_belief},
      {"belief_anchored_start", used.belief_anchored_start},
      {"measured_hop_start", estimate.hop_start ? core::hopStartToJson(*estimate.hop_start) : nlohmann::json(nullptr)}};
}

/// One line for the terminal: the measured hop start, or empty in mode fixed.
inline std::string measuredHopStartText(const core::RoadmapEstimate& estimate)
{
  if (!estimate.hop_start)
  {
    return "";
  }
  const core::HopStartMeasurement& m = *estimate.hop_start;
  char text[400];
  std::snprintf(text, sizeof(text),
                "measured hop start: belief offset %.4f m, truth offset %.4f m / %.4f rad, belief error %.4f m / %.4f "
                "rad per axis (%d round%s%s, %d hops, %ld rollouts, %.1f s)",
                m.belief_offset_position_std_m, m.offset_position_std_m, m.offset_heading_std_rad,
                m.belief_position_std_m, m.belief_heading_std_rad, m.rounds, m.rounds == 1 ? "" : "s",
                m.converged ? "" : ", not converged", m.hops, m.rollouts, m.time_s);
  return text;
}

/// --footprint-radius, --cache-dir, --no-cache.
inline void addCacheOptions(CLI::App& app, double& footprint_radius_m, std::string& cache_dir, bool& no_cache,
                            std::string& bundle_dir)
{
  app.add_option("--footprint-radius", footprint_radius_m, "radius of the disc footprint, m")->capture_default_str();
  app.add_option("--bundle-dir", bundle_dir,
                 "where a roadmap or marker map the map lacks is generated and reused (default: "
                 "$ROS_HOME/uav_mdp_nav/generated)");
  app.add_option("--cache-dir", cache_dir, "transition cache directory")->capture_default_str();
  app.add_flag("--no-cache", no_cache, "neither read nor write the transition cache");
}

/// Throws std::invalid_argument naming the flag when --start or --goal is not a state of the roadmap: checked
/// before the (possibly long) estimate.
inline void requireRoadmapStates(const core::Roadmap& roadmap, const std::string& roadmap_path, int start_id,
                                 int goal_id)
{
  for (const auto& [id, flag] : {std::pair<int, const char*>{start_id, "--start"}, {goal_id, "--goal"}})
  {
    if (!roadmap.hasNode(id))
    {
      throw std::invalid_argument(std::string(flag) + ": state " + std::to_string(id) + " is not in the roadmap '" +
                                  roadmap_path + "'");
    }
  }
}

}  // namespace tools
}  // namespace uav_mdp_nav
