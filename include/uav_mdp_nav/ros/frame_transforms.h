#pragma once

// tf glue shared by the nodes (docs/frames.md): a planar pose as a transform, an odometry message as its
// odom_frame -> base_frame transform, and a stamped input brought into a node's frame through a tf2 Buffer with an
// error naming both frames when the transform is missing.
#include <string>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>
#include <tf2_ros/buffer.h>

#include "uav_mdp_nav/core/common/pose2d.h"
#include "uav_mdp_nav/ros/camera_mount_params.h"

namespace uav_mdp_nav
{
/// parent -> child at stamp, the child's pose in the parent being `pose`.
geometry_msgs::TransformStamped toTransformMsg(const core::Pose2D& pose, const ros::Time& stamp,
                                               const std::string& parent, const std::string& child);

/// The odometry's header.frame_id -> child_frame_id at its stamp (REP-105: the odometry source publishes it).
geometry_msgs::TransformStamped odometryTransform(const nav_msgs::Odometry& odom);

/// Brings *msg into target_frame: at its stamp, or at the latest common time when the stamp is zero (rviz sends
/// unstamped goals), waiting up to timeout_s for the transform. An empty frame_id is taken to be target_frame.
/// Empty when done (msg rewritten, frame_id target_frame), otherwise why, naming both frames (msg unchanged).
std::string transformToFrame(const tf2_ros::Buffer& buffer, const std::string& target_frame, double timeout_s,
                             geometry_msgs::PoseStamped* msg);
std::string transformToFrame(const tf2_ros::Buffer& buffer, const std::string& target_frame, double timeout_s,
                             geometry_msgs::PoseWithCovarianceStamped* msg);

/// The camera's planar pose in base_frame (x, y, yaw) from tf, for `node`: zero when params.camera_mount_frame is
/// empty; otherwise the latest base_frame -> camera_mount_frame transform, waiting up to camera_mount_timeout_s of
/// wall time (a WARN every 2 s says what it waits for). Throws ParamError naming the parameter and both frames when
/// the transform does not come, or when the camera frame is tilted (an optical frame, z along the axis).
core::Pose2D waitForCameraMount(const tf2_ros::Buffer& buffer, const std::string& base_frame,
                                const CameraMountParams& params, const std::string& node);

}  // namespace uav_mdp_nav
