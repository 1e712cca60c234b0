// ekf_localization: the EKF of the paper's eqs. 13-17 on the drone's pose, predicting from the 4 Hz velocity
// readings (or the commands) and correcting with ArUco range/bearing observations. Thin node around core TimedEkf.
//
// Subscribes: odom (nav_msgs/Odometry: twist = velocity reading, pose = odom_frame -> base_frame), or cmd_vel
//             (geometry_msgs/Twist) with prediction_source cmd_vel; markers/observations
//             (uav_mdp_nav/MarkerObservationArray); initialpose (geometry_msgs/PoseWithCovarianceStamped, rviz
//             "2D Pose Estimate")
// Publishes:  belief (geometry_msgs/PoseWithCovarianceStamped in map_frame at publish_rate_hz), tf map_frame ->
//             odom_frame (REP-105: belief o (odom -> base_link)^-1, stamped transform_tolerance_s ahead like amcl's;
//             odom_frame -> base_frame is the odometry source's), /diagnostics (the prediction input's and the
//             belief's rates, the belief's position std and marker corrections)
// An initialpose in another frame than map_frame is brought into it through tf; observations are range and bearing
// from the camera, mounted where tf's base_frame -> camera_mount_frame says (docs/frames.md).
// Inputs with NaN/inf are rejected (throttled error naming the field); the belief goes on predicting. Parameters:
// see config/ekf_localization.yaml.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <set>

#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include "uav_mdp_nav/MarkerObservationArray.h"
#include "uav_mdp_nav/core/common/pose2d.h"
#include "uav_mdp_nav/core/localization/timed_ekf.h"
#include "uav_mdp_nav/core/mission/localization_hold.h"
#include "uav_mdp_nav/core/motion/unicycle_model.h"
#include "uav_mdp_nav/ros/conversions.h"
#include "uav_mdp_nav/ros/ekf_localization_params.h"
#include "uav_mdp_nav/ros/estimate_fields.h"
#include "uav_mdp_nav/ros/frame_transforms.h"
#include "uav_mdp_nav/ros/node_diagnostics.h"
#include "uav_mdp_nav/ros/log_throttle.h"
#include "uav_mdp_nav/ros/observation_conversions.h"
#include "uav_mdp_nav/ros/node_main.h"
#include "uav_mdp_nav/ros/param_fields_ros.h"
#include "uav_mdp_nav/ros/param_loading.h"

namespace uav_mdp_nav
{
using namespace core;  // this file glues the core to ROS

namespace
{
/// The clock going back more than this means time restarted, not that an input is late.
constexpr double kClockJumpBackS = 1.0;

/// The filter's parameters, observations taken from the camera at camera_in_base (from tf).
TimedEkfParams loadTimedEkfParams(const ros::NodeHandle& pnh, const Pose2D& camera_in_base)
{
  TimedEkfParams params = loadValidFields(pnh, localizationNodeFilterDefaults());
  publishEstimateFields(pnh, params);  // the planner's rollouts must filter alike (ros/estimate_fields.h)
  params.ekf.camera_in_base = camera_in_base;
  return params;
}
}  // namespace

class EkfLocalizationNode
{
public:
  EkfLocalizationNode(ros::NodeHandle nh, ros::NodeHandle pnh)
    : nh_(nh),
      diagnostics_(nh, pnh),
      settings_(loadValidFields<EkfNodeParams>(pnh)),
      markers_(loadMarkerMapParam(pnh, "marker_map_file", true)),
      filter_(loadTimedEkfParams(
          pnh, waitForCameraMount(tf_buffer_, settings_.base_frame, settings_.camera_mount, "ekf_localization")))
  {
    prediction_rate_ = &diagnostics_.addRate(settings_.prediction_source, settings_.min_prediction_rate_hz);
    belief_rate_ = &diagnostics_.addRate("belief", 0.5 * settings_.publish_rate_hz);
    diagnostics_.add("belief", [this](DiagnosticStatus& status) { reportBelief(status); });
    Pose2D initial{settings_.initial_x, settings_.initial_y, settings_.initial_theta};
    loadStartStateParam(pnh, &initial);
    const Eigen::Vector3d sigma(settings_.initial_sigma_x_m, settings_.initial_sigma_y_m,
                                settings_.initial_sigma_theta_rad);
    const std::string error = filter_.initialize(initial, sigma.cwiseProduct(sigma).asDiagonal());
    if (!error.empty())
    {
      throw ParamError(pnh.getNamespace() + ": initial pose: " + error);
    }

    belief_pub_ = nh_.advertise<geometry_msgs::PoseWithCovarianceStamped>("belief", 10);
    odom_sub_ = nh_.subscribe("odom", 20, &EkfLocalizationNode::onOdometry, this);
    if (settings_.prediction_source == "cmd_vel")
    {
      cmd_sub_ = nh_.subscribe("cmd_vel", 20, &EkfLocalizationNode::onCommand, this);
    }
    observations_sub_ = nh_.subscribe("markers/observations", 20, &EkfLocalizationNode::onObservations, this);
    initial_pose_sub_ = nh_.subscribe("initialpose", 1, &EkfLocalizationNode::onInitialPose, this);
    timer_ = nh_.createTimer(ros::Duration(1.0 / settings_.publish_rate_hz), &EkfLocalizationNode::onTimer, this);
    ROS_INFO("ekf_localization: %zu markers, prediction from %s, start (%.2f, %.2f, %.2f), belief at %.0f Hz",
             markers_.markers().size(), settings_.prediction_source.c_str(), initial.x, initial.y, initial.theta,
             settings_.publish_rate_hz);
  }

private:
  void onOdometry(const nav_msgs::Odometry::ConstPtr& msg)
  {
    std::string bad = firstNonFiniteField(msg->twist.twist);
    const char* part = "twist.twist.";
    if (bad.empty())
    {
      bad = firstNonFiniteField(msg->pose.pose);
      part = "pose.pose.";
    }
    if (!bad.empty())
    {
      UAV_ERROR_THROTTLE(1.0, "ekf_localization: rejected odom with non-finite %s%s", part, bad.c_str());
      return;
    }
    const std::string quaternion_problem = checkQuaternion(msg->pose.pose.orientation);
    if (!quaternion_problem.empty())
    {
      UAV_ERROR_THROTTLE(1.0, "ekf_localization: rejected odom: pose.pose.orientation: %s", quaternion_problem.c_str());
      return;
    }
    if (settings_.prediction_source == "odom")
    {
      prediction_rate_->tick();
    }
    const double stamp_s = msg->header.stamp.toSec();
    odom_pose_ = fromMsg(msg->pose.pose);
    odom_velocity_ = fromMsg(msg->twist.twist);
    odom_stamp_s_ = stamp_s;
    has_odom_ = true;
    if (settings_.prediction_source == "odom")
    {
      reportInputProblem("odom", filter_.addVelocityReading(stamp_s, odom_velocity_));
    }
  }

  void onCommand(const geometry_msgs::Twist::ConstPtr& msg)
  {
    const std::string bad = firstNonFiniteField(*msg);
    if (!bad.empty())
    {
      UAV_ERROR_THROTTLE(1.0, "ekf_localization: rejected cmd_vel with non-finite %s", bad.c_str());
      return;
    }
    prediction_rate_->tick();
    // A Twist has no stamp: the command is in effect from its receipt on.
    reportInputProblem("cmd_vel", filter_.addVelocityCommand(ros::Time::now().toSec(), fromMsg(*msg)));
  }

  void reportInputProblem(const char* topic, const TimedInputResult& result) const
  {
    switch (result.status)
    {
      case TimedInputStatus::Used:
        break;
      case TimedInputStatus::Stale:
        UAV_WARN_THROTTLE(2.0, "ekf_localization: dropped %s: %s", topic, result.reason.c_str());
        break;
      case TimedInputStatus::Invalid:
        UAV_ERROR_THROTTLE(1.0, "ekf_localization: rejected %s: %s", topic, result.reason.c_str());
        break;
    }
  }

  void onObservations(const uav_mdp_nav::MarkerObservationArray::ConstPtr& msg)
  {
    const double stamp_s = msg->header.stamp.toSec();
    for (const uav_mdp_nav::MarkerObservation& o : msg->observations)
    {
      const std::string bad = firstNonFiniteField(o);
      if (!bad.empty())
      {
        UAV_ERROR_THROTTLE(1.0, "ekf_localization: rejected observation of marker %u with non-finite %s", o.id,
                           bad.c_str());
        continue;
      }
      const MarkerPose* marker = markers_.find(static_cast<int>(o.id));
      if (marker == nullptr)
      {
        if (reported_unknown_ids_.insert(o.id).second)
        {
          ROS_WARN("ekf_localization: observation of marker id %u, which the marker map does not have: ignored", o.id);
        }
        continue;
      }
      const TimedCorrectionResult result = filter_.correct(stamp_s, fromMsg(o), {marker->x, marker->y});
      if (result.stale())
      {
        UAV_WARN_THROTTLE(2.0, "ekf_localization: dropped observation of marker %u: %s", o.id,
                          result.correction.reason.c_str());
      }
      else if (result.correction.status == CorrectionStatus::Rejected)
      {
        UAV_ERROR_THROTTLE(1.0, "ekf_localization: rejected observation of marker %u: %s", o.id,
                           result.correction.reason.c_str());
      }
      else if (result.correction.status == CorrectionStatus::Gated)
      {
        ROS_DEBUG("ekf_localization: gated observation of marker %u (Mahalanobis^2 %.1f)", o.id,
                  result.correction.mahalanobis_sq);
      }
    }
  }

  void onInitialPose(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg)
  {
    geometry_msgs::PoseWithCovarianceStamped in_map = *msg;
    std::string problem = firstNonFiniteField(msg->pose.pose);
    if (!problem.empty())
    {
      problem = "non-finite pose.pose." + problem;
    }
    else if (!(problem = checkQuaternion(msg->pose.pose.orientation)).empty())
    {
      problem = "pose.pose.orientation: " + problem;
    }
    else
    {
      problem = transformToFrame(tf_buffer_, settings_.map_frame, settings_.transform_timeout_s, &in_map);
    }
    const Eigen::Matrix3d covariance = planarCovarianceFromMsg(in_map.pose.covariance);
    const Pose2D pose = fromMsg(in_map.pose.pose);
    // The filter's time restarts at the message's stamp (now, when unstamped as rviz may send it).
    const double stamp_s = msg->header.stamp.isZero() ? ros::Time::now().toSec() : msg->header.stamp.toSec();
    if (problem.empty())
    {
      problem = filter_.initialize(pose, covariance, stamp_s);
    }
    if (!problem.empty())
    {
      ROS_ERROR("ekf_localization: rejected initialpose: %s", problem.c_str());
      return;
    }
    prediction_only_since_s_ = stamp_s;
    ROS_INFO("ekf_localization: reset to (%.2f, %.2f, %.2f) from initialpose", pose.x, pose.y, pose.theta);
  }

  void onTimer(const ros::TimerEvent&)
  {
    const ros::Time now = ros::Time::now();
    if (now.isZero())
    {
      return;  // sim time before the first /clock
    }
    const double now_s = now.toSec();
    if (filter_.time() && now_s < *filter_.time() - kClockJumpBackS)
    {
      // Sim time restarted (a bag looped, the simulator restarted): every input would now look stale. Keep the
      // estimate, restart the filter's clock.
      ROS_WARN("ekf_localization: time jumped back %.1f s: restarting the filter's clock at %.2f s",
               *filter_.time() - now_s, now_s);
      filter_.initialize(filter_.filter().pose(), filter_.filter().covariance(), now_s);
      prediction_only_since_s_ = now_s;
    }
    const EkfLocalizer belief = filter_.extrapolatedTo(now_s);
    publishBelief(belief, now);
    if (settings_.publish_map_odom_tf && has_odom_)
    {
      // odom -> base_link at now: the last odom pose dead-reckoned on with its velocity (the odom is at 4 Hz).
      const Pose2D odom_to_base =
          unicycle::propagate(odom_pose_, odom_velocity_, std::max(0.0, std::min(now_s - odom_stamp_s_, 1.0)));
      // Future-dated like amcl's: a consumer looking up map -> base_link until the next publication finds it.
      tf_broadcaster_.sendTransform(toTransformMsg(compose(belief.pose(), inverse(odom_to_base)),
                                                   now + ros::Duration(settings_.transform_tolerance_s),
                                                   settings_.map_frame, settings_.odom_frame));
    }
    warnWithoutCorrections(now_s);
  }

  void publishBelief(const EkfLocalizer& belief, const ros::Time& stamp)
  {
    geometry_msgs::PoseWithCovarianceStamped msg;
    msg.header.stamp = stamp;
    msg.header.frame_id = settings_.map_frame;
    msg.pose.pose = toMsg(belief.pose());
    msg.pose.covariance = planarCovarianceToMsg(belief.covariance());
    belief_pub_.publish(msg);
    belief_rate_->tick();
    position_std_m_ = beliefPositionStd(belief.covariance());
  }

  void reportBelief(DiagnosticStatus& status) const
  {
    char text[160];
    std::snprintf(text, sizeof(text), "position std %.3f m", position_std_m_);
    if (!(position_std_m_ <= settings_.position_std_error_m))
    {
      status.summary(DiagnosticStatus::ERROR, std::string(text) + " above position_std_error_m");
    }
    else if (position_std_m_ > settings_.position_std_warn_m)
    {
      status.summary(DiagnosticStatus::WARN, std::string(text) + " above position_std_warn_m");
    }
    else if (warned_prediction_only_)  // OK: a drone may fly a while with no marker in view (the std says how bad)
    {
      status.summary(DiagnosticStatus::OK, std::string(text) + ", no marker correction for max_prediction_only_s");
    }
    else
    {
      status.summary(DiagnosticStatus::OK, text);
    }
    status.add("position std (m)", position_std_m_);
    status.add("last marker correction (s)", filter_.lastCorrectionTime().value_or(-1.0));
  }

  void warnWithoutCorrections(double now_s)
  {
    if (!prediction_only_since_s_)
    {
      prediction_only_since_s_ = now_s;
    }
    const double since_s = std::max(*prediction_only_since_s_, filter_.lastCorrectionTime().value_or(-1e300));
    const bool long_without = now_s - since_s > settings_.max_prediction_only_s;
    if (long_without && !warned_prediction_only_)
    {
      ROS_WARN(
          "ekf_localization: no marker correction for %.1f s (max_prediction_only_s %.1f): prediction only, the "
          "covariance grows",
          now_s - since_s, settings_.max_prediction_only_s);
    }
    else if (!long_without && warned_prediction_only_)
    {
      ROS_INFO("ekf_localization: marker corrections resumed");
    }
    warned_prediction_only_ = long_without;
  }

  ros::NodeHandle nh_;
  ros::Publisher belief_pub_;
  ros::Subscriber odom_sub_, cmd_sub_, observations_sub_, initial_pose_sub_;
  ros::Timer timer_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_{tf_buffer_};
  NodeDiagnostics diagnostics_;
  StreamRate *prediction_rate_ = nullptr, *belief_rate_ = nullptr;
  double position_std_m_ = 0.0;  // of the last belief published

  const EkfNodeParams settings_;
  const MarkerMap markers_;
  TimedEkf filter_;
  std::set<std::uint32_t> reported_unknown_ids_;
  Pose2D odom_pose_;
  Velocity2D odom_velocity_;
  double odom_stamp_s_ = 0.0;
  bool has_odom_ = false;
  std::optional<double> prediction_only_since_s_;
  bool warned_prediction_only_ = false;
};
}  // namespace uav_mdp_nav

int main(int argc, char** argv)
{
  return uav_mdp_nav::runNode<uav_mdp_nav::EkfLocalizationNode>(argc, argv, "ekf_localization");
}
