// localization_eval: simulator -> camera renderer -> ArUco detector -> EKF along a scripted closed-loop flight in a
// room with markers, without ROS. Prints error, consistency and detector-timing statistics as JSON.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "uav_mdp_nav/core/localization/detector_error.h"
#include "uav_mdp_nav/core/map/line_of_sight.h"
#include "uav_mdp_nav/core/localization/localization_flight.h"
#include "uav_mdp_nav/core/localization/marker_map.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"

namespace
{
/// --detector-error: the detector's error on rendered frames at known poses, and the fit of eq. 6's range model.
nlohmann::json detectorErrorSummary(const uav_mdp_nav::core::CameraRendererParams& renderer)
{
  uav_mdp_nav::core::DetectorErrorStudyParams params;
  params.renderer = renderer;
  const uav_mdp_nav::core::DetectorErrorStudy study = uav_mdp_nav::core::measureDetectorError(params);
  nlohmann::json cells = nlohmann::json::array();
  for (const uav_mdp_nav::core::DetectorErrorCell& c : study.cells)
  {
    cells.push_back({{"range_m", c.range_m},
                     {"viewing_angle_rad", c.viewing_angle_rad},
                     {"frames", c.frames},
                     {"detected", c.detected},
                     {"range_bias_m", c.range_bias_m},
                     {"range_std_m", c.range_std_m},
                     {"range_rms_m", c.range_rms_m},
                     {"bearing_bias_rad", c.bearing_bias_rad},
                     {"bearing_std_rad", c.bearing_std_rad},
                     {"bearing_rms_rad", c.bearing_rms_rad}});
  }
  const auto fit = [](const uav_mdp_nav::core::ErrorModelFit& f)
  {
    return nlohmann::json{
        {"base", f.base}, {"per_m2", f.per_m2}, {"per_rad", f.per_rad}, {"rms_residual", f.rms_residual}};
  };
  return {{"cells", cells},
          {"range_lag1_correlation", study.range_correlation},
          {"bearing_lag1_correlation", study.bearing_correlation},
          {"range_fit_m", fit(study.range_fit)},
          {"bearing_fit_rad", fit(study.bearing_fit)}};
}

/// An option --key-with-dashes for every declared field of a parameter struct (its own fields; groups are skipped:
/// the motion noise follows --prediction).
struct FieldOptions
{
  CLI::App& app;

  template <typename T>
  void field(const uav_mdp_nav::core::FieldSpec& spec, T& value)
  {
    std::string flag = spec.key;
    std::replace(flag.begin(), flag.end(), '_', '-');
    app.add_option("--" + flag, value, spec.description + (spec.unit.empty() ? "" : ", " + spec.unit))
        ->capture_default_str();
  }
  template <typename Params>
  void group(const std::string& /*prefix*/, Params& /*params*/, bool /*in_estimate*/ = true)
  {
  }
};
}  // namespace

int main(int argc, char** argv)
{
  CLI::App app{"Evaluate EKF localization on ArUco markers along a scripted closed-loop flight."};
  std::string markers_path;
  int runs = 5;
  std::uint64_t seed = 1;
  bool json_only = false;
  bool ideal = false;
  std::string prediction = "command";
  uav_mdp_nav::core::LocalizationFlightConfig config;
  std::string flight;
  std::string map_path;
  config.renderer.blur_sigma_px = 0.5;
  config.renderer.pixel_noise_std = 2.0;
  bool detector_error = false;
  app.add_option("--markers", markers_path, "marker map YAML (e.g. maps/paper_room_markers.yaml)");
  app.add_flag("--detector-error", detector_error,
               "measure the detector's range/bearing error on rendered frames at known poses (no flight)");
  app.add_option("--map", map_path, "occupancy map YAML whose walls hide markers (e.g. maps/paper_room.yaml)");
  app.add_option("--runs", runs, "number of seeded flights")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "base seed; run i uses a stream derived from it")->capture_default_str();
  app.add_option("--flight", flight,
                 "scripted flight: paper_room, office or corridor (default: the --markers file's map name)");
  FieldOptions field_options{app};
  visitFields(config.detector.noise, field_options);  // --eta-range-per-m2, --correlated-frames, ...
  visitFields(config.ekf, field_options);             // --gate-chi2, --relocalize-after-gated, ...
  app.add_flag("--json", json_only, "print only the JSON summary");
  app.add_flag("--ideal-observations", ideal, "sample observations from eq. 5-6 instead of rendering + detecting");
  app.add_option("--prediction", prediction, "EKF prediction input: command (eq. 4 Q) or odometry (4 Hz readings)")
      ->capture_default_str()
      ->check(CLI::IsMember({"command", "odometry"}));
  app.add_option("--camera-period", config.camera_period_s, "time between camera frames, s")->capture_default_str();
  // The camera's mount in base_link (navigation.launch's camera_x, camera_y, camera_yaw; docs/frames.md): the flight
  // renders and observes from there and the EKF corrects through it.
  app.add_option("--camera-x", config.ekf.camera_in_base.x, "camera mount: forward offset from base_link, m")
      ->capture_default_str();
  app.add_option("--camera-y", config.ekf.camera_in_base.y, "camera mount: left offset, m")->capture_default_str();
  app.add_option("--camera-yaw", config.ekf.camera_in_base.theta, "camera mount: yaw of the optical axis, rad")
      ->capture_default_str();
  app.add_option("--pixel-noise", config.renderer.pixel_noise_std, "grey-level noise std")->capture_default_str();
  app.add_option("--blur", config.renderer.blur_sigma_px, "Gaussian blur sigma, px")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  if (detector_error)
  {
    std::cout << detectorErrorSummary(config.renderer).dump(json_only ? -1 : 2) << '\n';
    return 0;
  }
  if (markers_path.empty())
  {
    std::cerr << "localization_eval: --markers is required (except with --detector-error)\n";
    return 2;
  }

  if (flight.empty())
  {
    // maps/office_markers.yaml -> office
    flight = markers_path.substr(markers_path.find_last_of('/') + 1);
    flight = flight.substr(0, flight.find("_markers"));
  }
  config.ideal_observations = ideal;
  if (prediction == "odometry")
  {
    // The readings average the flown velocity over their period, so the motion noise is measured; what is left is
    // the reading noise, held for a period: variance e^2 T^2 per period, i.e. e^2 T per second in eq. 3's sqrt(dt).
    config.prediction = uav_mdp_nav::core::PredictionInput::Odometry;
    const double period = config.odometry_period_s;
    config.ekf.motion_noise.sigma_v =
        std::hypot(config.ekf.motion_noise.sigma_v, config.simulator.reading_noise_linear_mps * std::sqrt(period));
    config.ekf.motion_noise.sigma_w =
        std::hypot(config.ekf.motion_noise.sigma_w, config.simulator.reading_noise_angular_radps * std::sqrt(period));
  }
  try
  {
    const uav_mdp_nav::core::ScriptedFlight scripted = uav_mdp_nav::core::scriptedFlight(flight);
    config.simulator.initial_pose = scripted.start;
    config.waypoints = scripted.waypoints;
    const uav_mdp_nav::core::MarkerMap markers = uav_mdp_nav::core::MarkerMap::loadYaml(markers_path);
    std::optional<uav_mdp_nav::core::OccupancyMap> map;
    uav_mdp_nav::core::LineOfSightFn line_of_sight;
    if (!map_path.empty())
    {
      map.emplace(uav_mdp_nav::core::OccupancyMap::loadFromYaml(map_path));
      line_of_sight = [&map](double x0, double y0, double x1, double y1)
      { return uav_mdp_nav::core::lineOfSightFree(*map, x0, y0, x1, y1); };
    }
    uav_mdp_nav::core::LocalizationFlightStats total;
    for (int run = 0; run < runs; ++run)
    {
      const uav_mdp_nav::core::LocalizationFlightStats stats = uav_mdp_nav::core::runLocalizationFlight(
          config, markers, uav_mdp_nav::core::RandomSource::streamSeed(seed, static_cast<std::uint64_t>(run)),
          line_of_sight);
      if (!json_only)
      {
        std::cerr << "run " << run << ": rmse_position_m " << stats.rmsePosition() << ", nees_mean " << stats.neesMean()
                  << ", within 3 sigma " << stats.positionWithin3SigmaShare() << ", waypoints "
                  << stats.waypoints_reached << "/" << config.waypoints.size() << '\n';
      }
      total.merge(stats);
    }
    for (int id : total.unknown_ids)
    {
      std::cerr << "localization_eval: detected marker id " << id << " is not in " << markers_path << '\n';
    }
    const nlohmann::json summary = {
        {"runs", runs},
        {"seed", seed},
        {"flight", flight},
        {"observations", ideal ? "eq5_eq6_model" : "rendered_detector"},
        {"prediction", prediction},
        {"camera_in_base", {config.ekf.camera_in_base.x, config.ekf.camera_in_base.y, config.ekf.camera_in_base.theta}},
        {"rmse_position_m", total.rmsePosition()},
        {"rmse_heading_rad", total.rmseHeading()},
        {"nees_mean", total.neesMean()},
        {"nees_expected", 3.0},
        {"position_within_3_sigma_share", total.positionWithin3SigmaShare()},
        {"relocalizations", total.relocalizations},
        {"detection_rate", total.detectionRate()},
        {"frames", total.frames},
        {"detect_ms_median", uav_mdp_nav::core::percentile(total.detect_ms, 50.0)},
        {"detect_ms_p99", uav_mdp_nav::core::percentile(total.detect_ms, 99.0)},
        {"corrections_accepted", total.corrections_accepted},
        {"corrections_gated", total.corrections_gated},
        {"corrections_rejected", total.corrections_rejected},
        {"waypoints_reached", total.waypoints_reached},
        {"waypoints_total", static_cast<long>(config.waypoints.size()) * runs},
        {"unknown_ids", std::vector<int>(total.unknown_ids.begin(), total.unknown_ids.end())}};
    std::cout << summary.dump(json_only ? -1 : 2) << '\n';
  }
  catch (const std::exception& e)
  {
    std::cerr << "localization_eval: " << e.what() << '\n';
    return 2;
  }
  return 0;
}
