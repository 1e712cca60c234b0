#include "uav_mdp_nav/ros/frame_transforms.h"

#include <cstdio>

#include <tf2/exceptions.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include "uav_mdp_nav/ros/conversions.h"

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

}  // namespace uav_mdp_nav
