#include "uav_mdp_nav/ros/frame_transforms.h"

#include <cmath>
#include <cstdio>

#include <ros/console.h>
#include <ros/duration.h>
#include <tf2/LinearMath/Matrix3x3.h>
#include <tf2/LinearMath/Quaternion.h>

#include <tf2/exceptions.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include "uav_mdp_nav/ros/conversions.h"
#include "uav_mdp_nav/ros/param_loading.h"

namespace uav_mdp_nav
{
geometry_msgs::TransformStamped toTransformMsg(const core::Pose2D& pose, const ros::Time& stamp,
                                               const std::string& parent, const std::string& child)
{
  geometry_msgs::TransformStamped tf;
  tf.header.stamp = stamp;
  tf.header.frame_id = parent;
  tf.child_frame_id = child;
  tf.transform.translation.x = pose.x;
  tf.transform.translation.y = pose.y;
  tf.transform.rotation = quaternionFromYaw(pose.theta);
  return tf;
}

geometry_msgs::TransformStamped odometryTransform(const nav_msgs::Odometry& odom)
{
  geometry_msgs::TransformStamped tf;
  tf.header = odom.header;
  tf.child_frame_id = odom.child_frame_id;
  tf.transform.translation.x = odom.pose.pose.position.x;
  tf.transform.translation.y = odom.pose.pose.position.y;
  tf.transform.translation.z = odom.pose.pose.position.z;
  tf.transform.rotation = odom.pose.pose.orientation;
  return tf;
}

namespace
{
template <typename StampedPose>
std::string transformStamped(const tf2_ros::Buffer& buffer, const std::string& target_frame, double timeout_s,
                             StampedPose* msg)
{
  const std::string& source_frame = msg->header.frame_id;
  if (source_frame.empty() || source_frame == target_frame)
  {
    msg->header.frame_id = target_frame;
    return "";
  }
  // A zero stamp asks for the latest transform (ros::Time(0) in tf2).
  const ros::Time stamp = msg->header.stamp;
  geometry_msgs::TransformStamped transform;
  try
  {
    transform = buffer.lookupTransform(target_frame, source_frame, stamp, ros::Duration(timeout_s));
  }
  catch (const tf2::TransformException& e)
  {
    char when[96];
    if (stamp.isZero())
    {
      std::snprintf(when, sizeof(when), "the latest time (waited %.2f s)", timeout_s);
    }
    else
    {
      std::snprintf(when, sizeof(when), "t = %.3f s (waited %.2f s)", stamp.toSec(), timeout_s);
    }
    return "no transform from frame '" + source_frame + "' to '" + target_frame + "' at " + when + ": " + e.what();
  }
  StampedPose out;
  tf2::doTransform(*msg, out, transform);
  out.header.stamp = stamp;
  out.header.frame_id = target_frame;
  *msg = out;
  return "";
}
}  // namespace

std::string transformToFrame(const tf2_ros::Buffer& buffer, const std::string& target_frame, double timeout_s,
                             geometry_msgs::PoseStamped* msg)
{
  return transformStamped(buffer, target_frame, timeout_s, msg);
}

std::string transformToFrame(const tf2_ros::Buffer& buffer, const std::string& target_frame, double timeout_s,
                             geometry_msgs::PoseWithCovarianceStamped* msg)
{
  return transformStamped(buffer, target_frame, timeout_s, msg);
}

core::Pose2D waitForCameraMount(const tf2_ros::Buffer& buffer, const std::string& base_frame,
                                const CameraMountParams& params, const std::string& node)
{
  const std::string& camera_frame = params.camera_mount_frame;
  if (camera_frame.empty())
  {
    return {};
  }
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(params.camera_mount_timeout_s);
  ros::WallTime next_warning = ros::WallTime::now() + ros::WallDuration(2.0);
  std::string why;
  while (!buffer.canTransform(base_frame, camera_frame, ros::Time(0), &why))
  {
    if (ros::WallTime::now() > deadline || !ros::ok())
    {
      throw ParamError(node + ": parameter 'camera_mount_frame': no tf from '" + base_frame + "' to '" + camera_frame +
                       "' within camera_mount_timeout_s " + std::to_string(params.camera_mount_timeout_s) +
                       " s (publish the camera's static transform, or leave camera_mount_frame empty for a camera "
                       "at " +
                       base_frame + "): " + why);
    }
    if (ros::WallTime::now() > next_warning)
    {
      ROS_WARN("%s: waiting for tf %s -> %s (the camera's mount)", node.c_str(), base_frame.c_str(),
               camera_frame.c_str());
      next_warning += ros::WallDuration(2.0);
    }
    ros::WallDuration(0.05).sleep();
  }
  const geometry_msgs::TransformStamped tf = buffer.lookupTransform(base_frame, camera_frame, ros::Time(0));
  const geometry_msgs::Quaternion& q = tf.transform.rotation;
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
  tf2::Matrix3x3(tf2::Quaternion(q.x, q.y, q.z, q.w)).getRPY(roll, pitch, yaw);
  constexpr double kMaxTiltRad = 0.05;  // observations are horizontal range and bearing: a level camera
  if (std::abs(roll) > kMaxTiltRad || std::abs(pitch) > kMaxTiltRad)
  {
    char text[160];
    std::snprintf(text, sizeof(text), "roll %.3f rad, pitch %.3f rad (at most %.2f)", roll, pitch, kMaxTiltRad);
    throw ParamError(node + ": parameter 'camera_mount_frame': the tf from '" + base_frame + "' to '" + camera_frame +
                     "' is tilted, " + text +
                     ": give a level camera_link (x along the optical axis), not an "
                     "optical frame");
  }
  const core::Pose2D mount{tf.transform.translation.x, tf.transform.translation.y, yaw};
  ROS_INFO("%s: camera mount %s in %s: (%.3f m, %.3f m, %.3f rad)", node.c_str(), camera_frame.c_str(),
           base_frame.c_str(), mount.x, mount.y, mount.theta);
  return mount;
}

}  // namespace uav_mdp_nav
