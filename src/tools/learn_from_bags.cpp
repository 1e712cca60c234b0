// learn_from_bags: learning from flown missions (docs/tools/learn_from_bags.md, docs/learning_from_flights.md).
// Reads mission bags, cuts the executive's status into hop attempts and writes the Beta posterior of each flown
// hop's success probability around the Monte Carlo prior (--transitions, --out); with --fit-noise, fits eq. 4's
// motion noise (eta, sigma for V and w) by maximum likelihood from the ground truth, the odometry's readings, or the
// belief smoothed over the whole bag (the EKF's inputs, an RTS smoother).
// JSON summary on stdout, one progress line per bag on stderr; bad input exits 1 naming the bag and the topic.
#include <iostream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "uav_mdp_nav/core/estimation/roadmap_transitions_file.h"
#include "uav_mdp_nav/core/learning/belief_smoother.h"
#include "uav_mdp_nav/core/learning/hop_attempts.h"
#include "uav_mdp_nav/core/learning/learned_transitions.h"
#include "uav_mdp_nav/core/learning/motion_noise_fit.h"
#include "uav_mdp_nav/core/localization/marker_map.h"
#include "uav_mdp_nav/core/motion/unicycle_simulator.h"
#include "uav_mdp_nav/ros/flight_bag.h"

using namespace uav_mdp_nav;
using namespace uav_mdp_nav::core;

namespace
{
nlohmann::json channelJson(const NoiseChannelFit& fit)
{
  return {{"eta", fit.eta},
          {"eta_ci95", {fit.eta_ci95_low, fit.eta_ci95_high}},
          {"sigma", fit.sigma},
          {"sigma_ci95", {fit.sigma_ci95_low, fit.sigma_ci95_high}},
          {"samples", fit.samples},
          {"log_likelihood", fit.log_likelihood},
          {"converged", fit.converged}};
}

void append(std::vector<NoiseResidual>* to, const std::vector<NoiseResidual>& from)
{
  to->insert(to->end(), from.begin(), from.end());
}
}  // namespace

int main(int argc, char** argv)
{
  CLI::App app{"Learn from flown missions: hop success posteriors and the motion noise of eq. 4, from bags."};
  std::vector<std::string> bag_paths;
  std::string roadmap_path, prior_path, out_path, markers_path, source = "auto";
  Pose2D camera_in_base;
  bool fit_noise = false;
  int prior_sample_size = 20;
  const SimulatorParams sim_defaults;
  ReadingNoise reading_noise{sim_defaults.reading_noise_linear_mps, sim_defaults.reading_noise_angular_radps};
  double command_timeout_s = sim_defaults.command_timeout_s;
  app.add_option("--bags", bag_paths, "mission bags (launch/mission.launch record:=true)")->required();
  app.add_option("--roadmap", roadmap_path, "the roadmap YAML the missions flew on")->required();
  app.add_option("--transitions", prior_path, "the prior: a transitions file (plan --write-transitions)");
  app.add_option("--out", out_path, "write the posterior transitions file here (needs --transitions)");
  app.add_option("--prior-sample-size", prior_sample_size,
                 "flights the Monte Carlo estimate counts as in the Beta prior, >= 1")
      ->capture_default_str();
  app.add_flag("--fit-noise", fit_noise, "fit eq. 4's eta and sigma for V and w");
  app.add_option("--source", source,
                 "the fit's data: truth (ground_truth/odom), odometry (odom readings and cmd_vel), belief (the EKF's "
                 "inputs smoothed: odom, markers/observations, cmd_vel; needs --markers), auto (truth when every bag "
                 "has it, else odometry)")
      ->check(CLI::IsMember({"auto", "truth", "odometry", "belief"}))
      ->capture_default_str();
  app.add_option("--reading-noise-linear", reading_noise.linear_mps,
                 "std of the odometry's V reading noise, m/s (the simulator's reading_noise_linear_mps)")
      ->capture_default_str();
  app.add_option("--reading-noise-angular", reading_noise.angular_radps,
                 "std of the odometry's w reading noise, rad/s (reading_noise_angular_radps)")
      ->capture_default_str();
  app.add_option("--markers", markers_path, "--source belief: the marker map YAML the missions flew with");
  app.add_option("--camera-x", camera_in_base.x, "--source belief: the camera's mount in base_link, m")
      ->capture_default_str();
  app.add_option("--camera-y", camera_in_base.y, "the camera's mount, m")->capture_default_str();
  app.add_option("--camera-yaw", camera_in_base.theta, "the camera's mount, rad")->capture_default_str();
  app.add_option("--cmd-vel-timeout", command_timeout_s,
                 "a command older than this flies as zero, s (the simulator's cmd_vel_timeout_s)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  try
  {
    if (out_path.empty() != prior_path.empty())
    {
      throw std::invalid_argument("--out and --transitions go together (the posterior needs its prior)");
    }
    if (out_path.empty() && !fit_noise)
    {
      throw std::invalid_argument("nothing to do: give --transitions and --out, or --fit-noise");
    }
    if (prior_sample_size < 1)
    {
      throw std::invalid_argument("--prior-sample-size must be >= 1, got " + std::to_string(prior_sample_size));
    }
    if (!(reading_noise.linear_mps >= 0.0) || !(reading_noise.angular_radps >= 0.0) || !(command_timeout_s > 0.0))
    {
      throw std::invalid_argument("--reading-noise-* must be >= 0 and --cmd-vel-timeout > 0");
    }
    const Roadmap roadmap = Roadmap::load(roadmap_path);
    std::vector<FlightBag> bags;
    for (const std::string& path : bag_paths)
    {
      FlightBag bag = readFlightBag(path);
      if (!out_path.empty())
      {
        requireTopic(bag, bag.status, "/mission/status", "for the hop attempts");
      }
      if (bag.roadmap)
      {
        const std::string mismatch = roadmapMismatch(roadmap, *bag.roadmap);
        if (!mismatch.empty())
        {
          throw std::runtime_error("bag '" + path + "' was flown on another roadmap than '" + roadmap_path +
                                   "': its /roadmap has " + mismatch);
        }
      }
      std::cerr << "learn_from_bags: " << path << ": " << bag.status.size() << " status, " << bag.truth.size()
                << " ground truth, " << bag.odometry.size() << " odometry, " << bag.commands.size() << " cmd_vel"
                << (bag.roadmap ? ", roadmap checked" : ", no /roadmap") << std::endl;
      bags.push_back(std::move(bag));
    }

    nlohmann::json summary;
    summary["bags"] = nlohmann::json::array();
    std::vector<HopAttempt> attempts;
    for (const FlightBag& bag : bags)
    {
      HopAttemptCounts counts;
      const std::vector<HopAttempt> flown = extractHopAttempts(bag.status, &counts);
      const std::string off_roadmap = checkAttemptsOnRoadmap(flown, roadmap);
      if (!off_roadmap.empty())
      {
        throw std::runtime_error("bag '" + bag.path + "' was flown on another roadmap than '" + roadmap_path +
                                 "': its " + off_roadmap);
      }
      attempts.insert(attempts.end(), flown.begin(), flown.end());
      summary["bags"].push_back({{"path", bag.path},
                                 {"hop_attempts", counts.completed},
                                 {"canceled", counts.canceled},
                                 {"unfinished", counts.unfinished},
                                 {"ground_truth", bag.truth.size()},
                                 {"odometry", bag.odometry.size()},
                                 {"cmd_vel", bag.commands.size()},
                                 {"roadmap_checked", bag.roadmap.has_value()}});
    }

    if (!out_path.empty())
    {
      PhaseRisks phase_risks;
      const std::vector<HopEstimate> prior = loadRoadmapTransitions(prior_path, &phase_risks);
      const std::vector<HopTally> tallies = tallyHopAttempts(attempts);
      const std::vector<HopEstimate> posterior = posteriorEstimates(prior, tallies, prior_sample_size);
      std::vector<std::string> provenance = {posteriorProvenanceLine(prior_path, prior_sample_size, attempts.size())};
      for (const std::string& path : bag_paths)
      {
        provenance.push_back("  " + path);
      }
      savePosteriorTransitions(out_path, roadmap, posterior, phase_risks, provenance);
      summary["hops"] = nlohmann::json::array();
      for (const HopTally& t : tallies)
      {
        for (std::size_t i = 0; i < prior.size(); ++i)
        {
          if (prior[i].from == t.from && prior[i].to == t.to)
          {
            summary["hops"].push_back({{"from", t.from},
                                       {"to", t.to},
                                       {"successes", t.successes},
                                       {"failures", t.failures},
                                       {"prior", prior[i].probability},
                                       {"posterior", posterior[i].probability},
                                       {"ci95", {posterior[i].ci95_low, posterior[i].ci95_high}}});
          }
        }
      }
      summary["transitions_file"] = out_path;
    }

    if (fit_noise)
    {
      bool all_truth = true;
      for (const FlightBag& bag : bags)
      {
        all_truth = all_truth && !bag.truth.empty();
      }
      const std::string used = source == "auto" ? (all_truth ? "truth" : "odometry") : source;
      if (used == "belief" && markers_path.empty())
      {
        throw std::invalid_argument("--source belief needs --markers (the marker map the missions flew with)");
      }
      ChannelResiduals residuals;
      for (const FlightBag& bag : bags)
      {
        ChannelResiduals part;
        if (used == "truth")
        {
          requireTopic(bag, bag.truth, "/ground_truth/odom", "for --source truth");
          part = truthResiduals(bag.truth, 0.5);
        }
        else
        {
          const std::string why = "for --source " + used;
          requireTopic(bag, bag.odometry, "/odom", why);
          requireTopic(bag, bag.commands, "/cmd_vel", why);
          part = odometryResiduals(bag.odometry, bag.commands, command_timeout_s, reading_noise, 2.0);
        }
        append(&residuals.linear, part.linear);
        append(&residuals.angular, part.angular);
      }
      MotionNoiseFit fit = fitMotionNoise(residuals);
      summary["noise"] = {{"source", used}};
      if (used == "belief")
      {
        // The odometry's fit starts the iteration: smooth with the noise believed, fit, smooth again.
        std::vector<BeliefSmootherInput> inputs;
        std::map<int, Eigen::Vector2d> landmarks;
        const MarkerMap marker_map = MarkerMap::loadYaml(markers_path);
        for (const MarkerPose& marker : marker_map.markers())
        {
          landmarks[marker.id] = Eigen::Vector2d(marker.x, marker.y);
        }
        for (const FlightBag& bag : bags)
        {
          requireTopic(bag, bag.observations, "/markers/observations", "for --source belief");
          requireTopic(bag, bag.beliefs, "/belief", "for --source belief (its start)");
          BeliefSmootherInput input;
          input.readings = bag.odometry;
          input.observations = bag.observations;
          input.landmarks = landmarks;
          input.reading_noise = reading_noise;
          input.camera_in_base = camera_in_base;
          const BeliefSample* start = &bag.beliefs.front();
          for (const BeliefSample& b : bag.beliefs)
          {
            if (b.time_s <= bag.odometry.front().time_s)
            {
              start = &b;
            }
          }
          input.initial_pose = start->pose;
          input.initial_covariance = start->covariance;
          inputs.push_back(input);
        }
        int corrections = 0, gated = 0, unknown = 0;
        for (int iteration = 0; iteration < 2; ++iteration)
        {
          ChannelResiduals smoothed_residuals;
          corrections = gated = unknown = 0;
          for (std::size_t i = 0; i < bags.size(); ++i)
          {
            inputs[i].bridge_noise = {fit.linear.eta, fit.angular.eta, fit.linear.sigma, fit.angular.sigma};
            const SmoothedFlight smoothed = smoothFlight(inputs[i], 2.0);
            corrections += smoothed.corrections;
            gated += smoothed.gated;
            unknown += smoothed.unknown_markers;
            const ChannelResiduals part = beliefResiduals(smoothed.increments, bags[i].commands, command_timeout_s);
            append(&smoothed_residuals.linear, part.linear);
            append(&smoothed_residuals.angular, part.angular);
          }
          fit = fitMotionNoise(smoothed_residuals);
        }
        summary["noise"]["corrections"] = corrections;
        summary["noise"]["gated"] = gated;
        summary["noise"]["unknown_markers"] = unknown;
      }
      summary["noise"]["linear"] = channelJson(fit.linear);
      summary["noise"]["angular"] = channelJson(fit.angular);
      if (used != "truth")
      {
        summary["noise"]["reading_noise"] = {{"linear_mps", reading_noise.linear_mps},
                                             {"angular_radps", reading_noise.angular_radps}};
      }
    }
    std::cout << summary.dump(2) << std::endl;
  }
  catch (const std::exception& e)
  {
    std::cerr << "learn_from_bags: error: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
