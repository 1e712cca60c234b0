#include "uav_mdp_nav/ros/conversions.h"

#include <cmath>
#include <sstream>

namespace uav_mdp_nav
{
using namespace core;  // this file glues the core to ROS

double yawFromQuaternion(const geometry_msgs::Quaternion& q)
{
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

Eigen::Matrix3d planarCovarianceFromMsg(const boost::array<double, 36>& covariance)
{
  Eigen::Matrix3d planar;
  for (int row = 0; row < 3; ++row)
  {
    for (int col = 0; col < 3; ++col)
    {
      planar(row, col) = covariance[poseCovarianceIndex(row, col)];
    }
  }
  return planar;
}

boost::array<double, 36> planarCovarianceToMsg(const Eigen::Matrix3d& covariance)
{
  boost::array<double, 36> msg{};
  for (int row = 0; row < 3; ++row)
  {
    for (int col = 0; col < 3; ++col)
    {
      msg[poseCovarianceIndex(row, col)] = covariance(row, col);
    }
  }
  return msg;
}

geometry_msgs::Quaternion quaternionFromYaw(double yaw_rad)
{
  geometry_msgs::Quaternion q;
  q.z = std::sin(0.5 * yaw_rad);
  q.w = std::cos(0.5 * yaw_rad);
  return q;
}

Pose2D fromMsg(const geometry_msgs::Pose& pose)
{
  return {pose.position.x, pose.position.y, yawFromQuaternion(pose.orientation)};
}

geometry_msgs::Pose toMsg(const Pose2D& pose)
{
  geometry_msgs::Pose msg;
  msg.position.x = pose.x;
  msg.position.y = pose.y;
  msg.orientation = quaternionFromYaw(pose.theta);
  return msg;
}

Velocity2D fromMsg(const geometry_msgs::Twist& twist)
{
  return {twist.linear.x, twist.angular.z};
}

geometry_msgs::Twist toMsg(const Velocity2D& velocity)
{
  geometry_msgs::Twist msg;
  msg.linear.x = velocity.linear;
  msg.angular.z = velocity.angular;
  return msg;
}

std::string firstNonFiniteField(const geometry_msgs::Pose& pose)
{
  const std::pair<const char*, double> fields[] = {
      {"position.x", pose.position.x},       {"position.y", pose.position.y},
      {"position.z", pose.position.z},       {"orientation.x", pose.orientation.x},
      {"orientation.y", pose.orientation.y}, {"orientation.z", pose.orientation.z},
      {"orientation.w", pose.orientation.w}};
  for (const auto& [name, value] : fields)
  {
    if (!std::isfinite(value))
    {
      return name;
    }
  }
  return {};
}

std::string firstNonFiniteField(const geometry_msgs::Twist& twist)
{
  const std::pair<const char*, double> fields[] = {{"linear.x", twist.linear.x},   {"linear.y", twist.linear.y},
                                                   {"linear.z", twist.linear.z},   {"angular.x", twist.angular.x},
                                                   {"angular.y", twist.angular.y}, {"angular.z", twist.angular.z}};
  for (const auto& [name, value] : fields)
  {
    if (!std::isfinite(value))
    {
      return name;
    }
  }
  return {};
}

std::string checkQuaternion(const geometry_msgs::Quaternion& q)
{
  const double norm = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  if (std::abs(norm - 1.0) > 1e-3)
  {
    std::ostringstream why;
    why << "orientation quaternion has norm " << norm << " (expected 1)";
    return why.str();
  }
  return {};
}

}  // namespace uav_mdp_nav
