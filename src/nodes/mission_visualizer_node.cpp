// mission_visualizer: turns a mission's topics (live or played from a bag) into what rviz shows and the mission's
// own messages do not: the ground-truth and belief trajectories, the ArUco markers of the marker map and the
// policy as arrows. Thin node around core::TrajectoryDecimator and core::policyArrows.
//
// Subscribes: ground_truth/odom (nav_msgs/Odometry), belief (geometry_msgs/PoseWithCovarianceStamped),
//             roadmap (uav_mdp_nav/Roadmap), policy (uav_mdp_nav/Policy)
// Publishes:  visualization/trajectory/ground_truth, visualization/trajectory/belief (nav_msgs/Path, growing,
//             restarted when time jumps back), visualization/aruco_markers (MarkerArray, latched),
//             visualization/policy (MarkerArray, latched), /diagnostics (what it has drawn)
// Parameters: config/mission_visualizer.yaml.
#include <memory>
#include <set>
#include <string>

#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include "uav_mdp_nav/Policy.h"
#include "uav_mdp_nav/Roadmap.h"
#include "uav_mdp_nav/core/visualization/policy_arrows.h"
#include "uav_mdp_nav/core/visualization/trajectory_decimator.h"
#include "uav_mdp_nav/ros/conversions.h"
#include "uav_mdp_nav/ros/log_throttle.h"
#include "uav_mdp_nav/ros/map_conversions.h"
#include "uav_mdp_nav/ros/mission_visualizer_params.h"
#include "uav_mdp_nav/ros/node_diagnostics.h"
#include "uav_mdp_nav/ros/node_main.h"
#include "uav_mdp_nav/ros/param_fields_ros.h"
#include "uav_mdp_nav/ros/param_loading.h"
#include "uav_mdp_nav/ros/visualization_conversions.h"

namespace uav_mdp_nav
{
using namespace core;  // this file glues the core to ROS

/// One trajectory: decimator, publisher, and the frame of its first pose.
class TrajectoryChannel
{
public:
  TrajectoryChannel(ros::NodeHandle& nh, const std::string& topic, const std::string& label,
                    const TrajectoryDecimatorParams& params, double publish_period_s)
    : label_(label), decimator_(params), publish_period_s_(publish_period_s)
  {
    pub_ = nh.advertise<nav_msgs::Path>(topic, 1, true);
  }

  /// Adds a pose from a message; returns true when time jumped back (the trajectory restarted).
  bool add(const std_msgs::Header& header, const geometry_msgs::Pose& pose)
  {
    const std::string bad = firstNonFiniteField(pose);
    const std::string bad_q = bad.empty() ? checkQuaternion(pose.orientation) : "";
    if (!bad.empty() || !bad_q.empty())
    {
      UAV_WARN_THROTTLE(5.0, "mission_visualizer: %s pose skipped: %s", label_.c_str(),
                        bad.empty() ? bad_q.c_str() : ("non-finite " + bad).c_str());
      return false;
    }
    if (frame_id_.empty())
    {
      frame_id_ = header.frame_id;
    }
    else if (header.frame_id != frame_id_)
    {
      UAV_WARN_THROTTLE(5.0, "mission_visualizer: %s pose in frame '%s' skipped (the trajectory is in '%s')",
                        label_.c_str(), header.frame_id.c_str(), frame_id_.c_str());
      return false;
    }
    const double t = header.stamp.toSec();
    const TrajectoryDecimator::Result result = decimator_.add(t, fromMsg(pose));
    if (result == TrajectoryDecimator::Result::Restarted)
    {
      ROS_INFO("mission_visualizer: time jumped back to %.2f s: %s trajectory restarted", t, label_.c_str());
    }
    const bool kept = result == TrajectoryDecimator::Result::Kept || result == TrajectoryDecimator::Result::Restarted;
    if (kept && (result == TrajectoryDecimator::Result::Restarted || t - last_publish_t_ >= publish_period_s_ ||
                 t < last_publish_t_))
    {
      pub_.publish(trajectoryToPathMsg(decimator_.poses(), frame_id_));
      last_publish_t_ = t;
    }
    return result == TrajectoryDecimator::Result::Restarted;
  }

private:
  std::string label_;
  TrajectoryDecimator decimator_;
  double publish_period_s_;
  double last_publish_t_ = -1e300;
  std::string frame_id_;
  ros::Publisher pub_;
};

class MissionVisualizerNode
{
public:
  MissionVisualizerNode(ros::NodeHandle nh, ros::NodeHandle pnh) : diagnostics_(nh, pnh)
  {
    diagnostics_.add("drawing", [this](DiagnosticStatus& status) { reportDrawing(status); });
    const TrajectoryDecimatorParams params = loadValidFields<TrajectoryDecimatorParams>(pnh);
    settings_ = loadValidFields<MissionVisualizerParams>(pnh);
    const double publish_period_s = settings_.publish_period_s;
    const MarkerMap marker_map = loadMarkerMapParam(pnh, "marker_map_file", false);

    ground_truth_.reset(
        new TrajectoryChannel(nh, "visualization/trajectory/ground_truth", "ground-truth", params, publish_period_s));
    belief_.reset(new TrajectoryChannel(nh, "visualization/trajectory/belief", "belief", params, publish_period_s));
    aruco_pub_ = nh.advertise<visualization_msgs::MarkerArray>("visualization/aruco_markers", 1, true);
    policy_pub_ = nh.advertise<visualization_msgs::MarkerArray>("visualization/policy", 1, true);
    aruco_markers_ = arucoMarkersMsg(marker_map, settings_.frame_id, settings_.marker_default_height_m,
                                     settings_.marker_thickness_m);
    aruco_pub_.publish(aruco_markers_);

    ground_truth_sub_ = nh.subscribe("ground_truth/odom", 50, &MissionVisualizerNode::onGroundTruth, this);
    belief_sub_ = nh.subscribe("belief", 50, &MissionVisualizerNode::onBelief, this);
    roadmap_sub_ = nh.subscribe("roadmap", 1, &MissionVisualizerNode::onRoadmap, this);
    policy_sub_ = nh.subscribe("policy", 1, &MissionVisualizerNode::onPolicy, this);
    ROS_INFO("mission_visualizer: %zu ArUco markers, trajectories every %.3f m / %.2f rad / %.1f s, frame '%s'",
             marker_map.markers().size(), params.min_distance_m, params.min_heading_change_rad, params.max_interval_s,
             settings_.frame_id.c_str());
  }

private:
  void reportDrawing(DiagnosticStatus& status) const
  {
    status.summary(DiagnosticStatus::OK, std::string(roadmap_ ? "roadmap" : "no roadmap") + ", " +
                                             (policy_ ? "policy" : "no policy") + " received");
    status.add("ground-truth poses", ground_truth_count_);
    status.add("belief poses", belief_count_);
  }

  void onGroundTruth(const nav_msgs::Odometry::ConstPtr& msg)
  {
    ++ground_truth_count_;
    if (ground_truth_->add(msg->header, msg->pose.pose))
    {
      scheduleRepublish();
    }
  }

  void onBelief(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg)
  {
    ++belief_count_;
    if (belief_->add(msg->header, msg->pose.pose))
    {
      scheduleRepublish();
    }
  }

  void onRoadmap(const uav_mdp_nav::Roadmap::ConstPtr& msg)
  {
    try
    {
      roadmap_ = std::make_unique<core::Roadmap>(fromMsg(*msg));
      roadmap_->setFrameId(msg->header.frame_id.empty() ? settings_.frame_id : msg->header.frame_id);
    }
    catch (const std::exception& e)
    {
      ROS_ERROR("mission_visualizer: roadmap rejected: %s", e.what());
      return;
    }
    updatePolicy();
  }

  void onPolicy(const uav_mdp_nav::Policy::ConstPtr& msg)
  {
    policy_ = msg;
    updatePolicy();
  }

  void updatePolicy()
  {
    if (!roadmap_ || !policy_)
    {
      return;
    }
    const PolicyArrows arrows = policyArrows(*roadmap_, policy_->states, policy_->next_states, policy_->goal_state);
    if (!arrows.error.empty())
    {
      ROS_ERROR("mission_visualizer: policy not drawn: %s", arrows.error.c_str());
      return;
    }
    std::vector<int> new_unknown;
    for (int id : arrows.unknown_ids)
    {
      if (warned_unknown_ids_.insert(id).second)
      {
        new_unknown.push_back(id);
      }
    }
    if (!new_unknown.empty())
    {
      ROS_WARN("mission_visualizer: policy state ids not in the roadmap, skipped: %s",
               describeIds(new_unknown).c_str());
    }
    policy_markers_ = policyMarkersMsg(arrows, roadmap_->frameId(), settings_.policy_height_m);
    policy_pub_.publish(policy_markers_);
  }

  /// rviz clears its marker displays when time jumps back (a bag that loops); latched markers are not sent again
  /// by themselves, so send them again once rviz has reset.
  void scheduleRepublish()
  {
    republish_timer_ = ros::NodeHandle().createWallTimer(
        ros::WallDuration(settings_.republish_delay_s),
        [this](const ros::WallTimerEvent&)
        {
          aruco_pub_.publish(aruco_markers_);
          if (!policy_markers_.markers.empty())
          {
            policy_pub_.publish(policy_markers_);
          }
        },
        true);
  }

  MissionVisualizerParams settings_;
  std::unique_ptr<TrajectoryChannel> ground_truth_, belief_;
  std::unique_ptr<core::Roadmap> roadmap_;
  uav_mdp_nav::Policy::ConstPtr policy_;
  std::set<int> warned_unknown_ids_;
  visualization_msgs::MarkerArray aruco_markers_, policy_markers_;
  ros::Publisher aruco_pub_, policy_pub_;
  ros::Subscriber ground_truth_sub_, belief_sub_, roadmap_sub_, policy_sub_;
  ros::WallTimer republish_timer_;
  int ground_truth_count_ = 0, belief_count_ = 0;
  NodeDiagnostics diagnostics_;
};

}  // namespace uav_mdp_nav

int main(int argc, char** argv)
{
  return uav_mdp_nav::runNode<uav_mdp_nav::MissionVisualizerNode>(argc, argv, "mission_visualizer");
}
