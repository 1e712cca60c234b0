#pragma once

// A recorded mission (rosbag) read into the core's records for learning from flights (core/learning/): the
// executive's status, the ground truth, the odometry, the commands and the roadmap it flew on.
#include <limits>
#include <stdexcept>
#include <optional>
#include <string>
#include <vector>

#include "uav_mdp_nav/core/learning/belief_smoother.h"
#include "uav_mdp_nav/core/learning/hop_attempts.h"
#include "uav_mdp_nav/core/learning/motion_noise_fit.h"
#include "uav_mdp_nav/core/roadmap/roadmap.h"

namespace uav_mdp_nav
{
/// The topics a mission bag records them on (launch/mission.launch's recorder).
struct FlightBagTopics
{
  std::string status = "/mission/status";
  std::string ground_truth = "/ground_truth/odom";
  std::string collision = "/ground_truth/collision";
  std::string odometry = "/odom";
  std::string command = "/cmd_vel";
  std::string roadmap = "/roadmap";
  std::string observations = "/markers/observations";
  std::string belief = "/belief";
};

/// An EKF belief as published (pose and its planar covariance).
struct BeliefSample
{
  double time_s = 0.0;
  core::Pose2D pose;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
};

/// What one bag holds (empty lists: the topic is absent or has no message).
struct FlightBag
{
  std::string path;
  std::vector<core::StatusRecord> status;
  std::vector<core::TruthSample> truth;  ///< up to the first collision (a crashed drone lies still)
  std::vector<core::OdometryReading> odometry;
  std::vector<core::CommandRecord> commands;  ///< at the time the bag received them
  std::optional<core::Roadmap> roadmap;       ///< the last one recorded
  std::vector<core::TimedObservations> observations;
  std::vector<BeliefSample> beliefs;
  double collision_time_s = std::numeric_limits<double>::infinity();
};

/// Reads the bag's messages on `topics`, times from the header stamps (commands: the bag's receive time). Throws
/// std::runtime_error naming the bag when it cannot be opened or a message is malformed (a non-finite field).
FlightBag readFlightBag(const std::string& path, const FlightBagTopics& topics = {});

/// Throws std::runtime_error naming the bag and the topic when `list` is empty.
template <typename List>
void requireTopic(const FlightBag& bag, const List& list, const std::string& topic, const std::string& why)
{
  if (list.empty())
  {
    throw std::runtime_error("bag '" + bag.path + "': no messages on " + topic + " (needed " + why + ")");
  }
}

}  // namespace uav_mdp_nav
