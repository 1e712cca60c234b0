#include "uav_mdp_nav/ros/node_diagnostics.h"

#include <limits>
#include <utility>

namespace uav_mdp_nav
{
StreamRate::StreamRate(const std::string& name, double min_hz)
  : min_hz_(min_hz),
    max_hz_(std::numeric_limits<double>::infinity()),
    frequency_(diagnostic_updater::FrequencyStatusParam(&min_hz_, &max_hz_, 0.0, kWindowUpdates), name + " rate")
{
}

NodeDiagnostics::NodeDiagnostics(ros::NodeHandle nh, ros::NodeHandle pnh) : updater_(nh, pnh)
{
  updater_.setHardwareID(ros::this_node::getName());
  timer_ = nh.createTimer(ros::Duration(0.1), [this](const ros::TimerEvent&) { updater_.update(); });
}

StreamRate& NodeDiagnostics::addRate(const std::string& stream, double min_hz)
{
  rates_.push_back(std::make_unique<StreamRate>(stream, min_hz));
  updater_.add(rates_.back()->task());
  return *rates_.back();
}

void NodeDiagnostics::add(const std::string& name, std::function<void(DiagnosticStatus&)> run)
{
  updater_.add(name, std::move(run));
}

}  // namespace uav_mdp_nav
