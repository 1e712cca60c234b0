#pragma once

// The executive's view of one node it depends on (the switching controller's status, ...): when it was last heard,
// and whether that is too long ago. ROS-free; time is an argument (docs/style.md 2).
#include <limits>
#include <string>

namespace uav_mdp_nav
{
namespace core
{
class NodeLiveness
{
public:
  /// node: the node's name as the reason shows it ("switching_controller"); heard_as: what arrives from it
  /// ("status").
  NodeLiveness(std::string node, std::string heard_as);

  /// Something arrived from the node at time_s.
  void heard(double time_s);
  /// Forgets every arrival: a node never heard is not judged (the driver checks it before the flight).
  void reset();

  bool everHeard() const { return heard_time_s_ > -std::numeric_limits<double>::infinity(); }
  /// Heard once, and not within timeout_s of now_s.
  bool lost(double now_s, double timeout_s) const { return everHeard() && now_s - heard_time_s_ > timeout_s; }
  /// Why the node counts as lost at now_s: "switching_controller: no status for 1.2 s".
  std::string lossReason(double now_s) const;
  const std::string& node() const { return node_; }

private:
  std::string node_;
  std::string heard_as_;
  double heard_time_s_ = -std::numeric_limits<double>::infinity();
};

}  // namespace core
}  // namespace uav_mdp_nav
