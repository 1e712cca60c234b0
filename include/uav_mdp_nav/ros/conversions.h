#pragma once

// Free functions between ROS messages and core types (cartographer_ros's msg_conversion habit).
#include <string>

#include <Eigen/Core>
#include <boost/array.hpp>
#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Quaternion.h>
#include <geometry_msgs/Twist.h>

#include "uav_mdp_nav/core/common/pose2d.h"

namespace uav_mdp_nav
{
/// Yaw of a quaternion (rotation about z; roll and pitch are ignored for the planar drone).
double yawFromQuaternion(const geometry_msgs::Quaternion& q);
geometry_msgs::Quaternion quaternionFromYaw(double yaw_rad);

core::Pose2D fromMsg(const geometry_msgs::Pose& pose);
geometry_msgs::Pose toMsg(const core::Pose2D& pose);

core::Velocity2D fromMsg(const geometry_msgs::Twist& twist);
geometry_msgs::Twist toMsg(const core::Velocity2D& velocity);

/// Index in the row-major 6x6 (x, y, z, roll, pitch, yaw) covariance of geometry_msgs/PoseWithCovariance of the
/// planar covariance's entry (row, col), rows and columns 0, 1, 2 = x, y, yaw.
constexpr int poseCovarianceIndex(int row, int col)
{
  return 6 * (row == 2 ? 5 : row) + (col == 2 ? 5 : col);
}
/// The planar (x, y, yaw) covariance of a ROS pose covariance (the other entries ignored), and back (the other
/// entries zero).
Eigen::Matrix3d planarCovarianceFromMsg(const boost::array<double, 36>& covariance);
boost::array<double, 36> planarCovarianceToMsg(const Eigen::Matrix3d& covariance);

/// Name of the first non-finite field ("position.x", "orientation.w", ...), or empty when all are finite.
std::string firstNonFiniteField(const geometry_msgs::Pose& pose);
std::string firstNonFiniteField(const geometry_msgs::Twist& twist);

/// Empty when the quaternion can be a rotation (finite, norm near 1), otherwise why not.
std::string checkQuaternion(const geometry_msgs::Quaternion& q);

}  // namespace uav_mdp_nav
