#pragma once

// A node's /diagnostics (diagnostic_updater, as ROS drivers report their health): the node's name as hardware id,
// a rate task per stream the node consumes or produces against its expected rate, and the node's own status tasks
// (the EKF's covariance, the planner's estimate, the mission phase), published once a second of the node's time.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <diagnostic_updater/diagnostic_updater.h>
#include <diagnostic_updater/update_functions.h>
#include <ros/ros.h>

namespace uav_mdp_nav
{
using DiagnosticStatus = diagnostic_updater::DiagnosticStatusWrapper;

/// The rate of one stream: tick() on each message. Over the last kWindowUpdates updater periods (1 s each): ERROR
/// with no message, WARN below min_hz, else OK (a faster stream is fine: drivers differ).
class StreamRate
{
public:
  static constexpr int kWindowUpdates = 5;

  StreamRate(const std::string& name, double min_hz);
  void tick() { frequency_.tick(); }
  diagnostic_updater::FrequencyStatus& task() { return frequency_; }

private:
  double min_hz_, max_hz_;  // before frequency_: it keeps pointers to them
  diagnostic_updater::FrequencyStatus frequency_;
};

class NodeDiagnostics
{
public:
  /// Publishes on /diagnostics; the hardware id is the node's name.
  NodeDiagnostics(ros::NodeHandle nh, ros::NodeHandle pnh);

  /// A rate task named "<stream> rate" with its lowest acceptable rate (> 0). The returned stream lives as long as
  /// this.
  StreamRate& addRate(const std::string& stream, double min_hz);

  /// A status task: `run` sets its level and message (DiagnosticStatusWrapper::summary) and values.
  void add(const std::string& name, std::function<void(DiagnosticStatus&)> run);

private:
  diagnostic_updater::Updater updater_;
  std::vector<std::unique_ptr<StreamRate>> rates_;
  ros::Timer timer_;  // node time (sim time in simulation): the updater publishes at its own period within it
};

}  // namespace uav_mdp_nav
