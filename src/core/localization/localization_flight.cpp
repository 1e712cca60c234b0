#include "uav_mdp_nav/core/localization/simulated_localization.h"
#include "uav_mdp_nav/core/localization/localization_flight.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <Eigen/Dense>

#include "uav_mdp_nav/core/common/angles.h"
#include "uav_mdp_nav/core/localization/ideal_observations.h"
#include "uav_mdp_nav/core/localization/observation_model.h"

namespace uav_mdp_nav
{
namespace core
{
void LocalizationFlightStats::merge(const LocalizationFlightStats& other)
{
  samples += other.samples;
  sum_sq_position_m2 += other.sum_sq_position_m2;
  sum_sq_heading_rad2 += other.sum_sq_heading_rad2;
  sum_nees += other.sum_nees;
  frames += other.frames;
  markers_visible += other.markers_visible;
  markers_detected += other.markers_detected;
  corrections_accepted += other.corrections_accepted;
  corrections_gated += other.corrections_gated;
  corrections_rejected += other.corrections_rejected;
  relocalizations += other.relocalizations;
  position_within_3_sigma += other.position_within_3_sigma;
  waypoints_reached += other.waypoints_reached;
  detect_ms.insert(detect_ms.end(), other.detect_ms.begin(), other.detect_ms.end());
  unknown_ids.insert(other.unknown_ids.begin(), other.unknown_ids.end());
}

double LocalizationFlightStats::rmsePosition() const
{
  return samples > 0 ? std::sqrt(sum_sq_position_m2 / samples) : 0.0;
}
double LocalizationFlightStats::rmseHeading() const
{
  return samples > 0 ? std::sqrt(sum_sq_heading_rad2 / samples) : 0.0;
}
double LocalizationFlightStats::neesMean() const
{
  return samples > 0 ? sum_nees / samples : 0.0;
}
double LocalizationFlightStats::positionWithin3SigmaShare() const
{
  return samples > 0 ? static_cast<double>(position_within_3_sigma) / samples : 0.0;
}
double LocalizationFlightStats::detectionRate() const
{
  return markers_visible > 0 ? static_cast<double>(markers_detected) / markers_visible : 0.0;
}

std::vector<std::string> scriptedFlightNames()
{
  return {"paper_room", "office", "corridor"};
}

ScriptedFlight scriptedFlight(const std::string& name)
{
  const double north = M_PI / 2;
  const double south = -M_PI / 2;
  if (name == "paper_room")
  {
    // The loop of config/localization_waypoints.yaml.
    return {
        {0.0, 0.0, 0.0},
        {{1.5, 0.0, 1.57}, {1.75, 4.2, 0.0}, {3.9, 4.2, -1.57}, {3.9, 1.8, 3.14}, {0.0, 1.8, -1.57}, {0.0, 0.0, 0.0}}};
  }
  if (name == "office")
  {
    // Doorways of the south row at x = 2.5 and 12.5 (1 m wide), the corridor between y = 6 and 8.
    return {{2.5, 4.0, north},
            {{2.5, 7.0, 0.0},
             {12.5, 7.0, south},
             {12.5, 4.5, north},
             {12.5, 7.0, M_PI},
             {2.5, 7.0, south},
             {2.5, 4.0, north}}};
  }
  if (name == "corridor")
  {
    // The pillar row at y = 2.0-2.2 every 3 m (a gap at x = 13), stubs on the walls at y < 0.4 and y > 3.6.
    return {{1.0, 1.2, 0.0}, {{13.0, 1.2, north}, {13.0, 3.0, M_PI}, {1.0, 3.0, south}, {1.0, 1.2, 0.0}}};
  }
  std::string known;
  for (const std::string& n : scriptedFlightNames())
  {
    known += (known.empty() ? "" : ", ") + n;
  }
  throw std::invalid_argument("localization flight: unknown flight '" + name + "' (known: " + known + ")");
}

LocalizationFlightStats runLocalizationFlight(const LocalizationFlightConfig& config, const MarkerMap& markers,
                                              std::uint64_t seed, const LineOfSightFn& line_of_sight)
{
  for (const std::string& error : {config.simulator.validate(), config.controller.validate(), config.ekf.validate()})
  {
    if (!error.empty())
    {
      throw std::invalid_argument(error);
    }
  }
  if (!(config.dt_s > 0.0 && config.camera_period_s > 0.0 && config.odometry_period_s > 0.0))
  {
    throw std::invalid_argument("localization flight: 'dt_s', 'camera_period_s', 'odometry_period_s' must be > 0");
  }
  SimulatorParams sim_params = config.simulator;
  sim_params.seed = seed;
  UnicycleSimulator simulator(sim_params);
  CameraRendererParams renderer_params = config.renderer;
  renderer_params.seed = RandomSource::streamSeed(seed, 1);
  CameraRenderer renderer(renderer_params, markers, line_of_sight);
  const ArucoDetector detector(config.detector, markers);
  RandomSource observation_rng(RandomSource::streamSeed(seed, 2));
  EkfLocalizer ekf(config.ekf);
  const std::string init_error = ekf.initialize(sim_params.initial_pose, config.initial_covariance);
  if (!init_error.empty())
  {
    throw std::invalid_argument(init_error);
  }
  SwitchingController controller(config.controller);

  LocalizationFlightStats stats;
  double time_s = 0.0;
  SensorSchedule sensors(config.odometry_period_s, config.camera_period_s);
  CorrectionCounts corrections;
  Velocity2D latest_reading;
  for (const Pose2D& waypoint : config.waypoints)
  {
    controller.setTarget(waypoint, simulator.pose());
    const double deadline_s = time_s + config.waypoint_timeout_s;
    while (time_s < deadline_s)
    {
      const ControlOutput out = controller.update(simulator.pose(), config.dt_s);  // ground truth closes the loop
      if (out.mode == ControlMode::Arrived)
      {
        ++stats.waypoints_reached;
        break;
      }
      simulator.setCommand(out.command, time_s);
      simulator.step(time_s, config.dt_s);
      time_s += config.dt_s;
      if (sensors.readingDue(time_s))
      {
        latest_reading = simulator.takeVelocityReading().velocity;
      }
      ekf.predict(config.prediction == PredictionInput::Command ? out.command : latest_reading, config.dt_s);

      if (sensors.frameDue(time_s))
      {
        std::vector<MarkerObservation> observations;
        // The frame is taken from the camera's mount, as the EKF observes it (config.ekf.camera_in_base).
        const Pose2D camera = observation::cameraPose(simulator.pose(), config.ekf.camera_in_base);
        if (config.ideal_observations)
        {
          observations = sampleIdealObservations(camera, markers, config.detector, config.renderer, observation_rng,
                                                 line_of_sight);
        }
        else
        {
          std::vector<int> visible;
          const cv::Mat frame = renderer.render(camera, &visible);
          const auto start = std::chrono::steady_clock::now();
          MarkerDetections detections = detector.detect(frame);
          stats.detect_ms.push_back(
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
          ++stats.frames;
          // Only markers within the detector's range (from the camera) count as missed (farther ones are dropped on
          // purpose).
          visible.erase(std::remove_if(visible.begin(), visible.end(),
                                       [&](int id)
                                       {
                                         const MarkerPose* m = markers.find(id);
                                         return std::hypot(m->x - camera.x, m->y - camera.y) >
                                                config.detector.max_range_m;
                                       }),
                        visible.end());
          stats.markers_visible += static_cast<long>(visible.size());
          for (const MarkerObservation& o : detections.observations)
          {
            stats.markers_detected += std::count(visible.begin(), visible.end(), o.id);
          }
          stats.unknown_ids.insert(detections.unknown_ids.begin(), detections.unknown_ids.end());
          observations = std::move(detections.observations);
        }
        correctWithFrame(ekf, observations, markers, &corrections);
        stats.corrections_accepted = corrections.accepted;
        stats.corrections_gated = corrections.gated;
        stats.corrections_rejected = corrections.rejected;
        stats.relocalizations = ekf.relocalizations();
      }
      const Pose2D truth = simulator.pose();
      const Eigen::Vector3d error(ekf.mean()(0) - truth.x, ekf.mean()(1) - truth.y,
                                  wrapAngle(ekf.mean()(2) - truth.theta));
      ++stats.samples;
      stats.sum_sq_position_m2 += error.head<2>().squaredNorm();
      stats.sum_sq_heading_rad2 += error(2) * error(2);
      stats.sum_nees += error.dot(ekf.covariance().ldlt().solve(error));
      const Eigen::Vector2d position_error = error.head<2>();
      const Eigen::Matrix2d position_covariance = ekf.covariance().topLeftCorner<2, 2>();
      stats.position_within_3_sigma += position_error.dot(position_covariance.ldlt().solve(position_error)) <= 9.0;
    }
  }
  return stats;
}

}  // namespace core
}  // namespace uav_mdp_nav
