#include <cmath>

#include <gtest/gtest.h>

#include "uav_mdp_nav/ros/conversions.h"
#include "uav_mdp_nav/ros/observation_conversions.h"

using namespace uav_mdp_nav;
using namespace uav_mdp_nav::core;

TEST(Conversions, PoseRoundTrip)
{
  for (double yaw = -3.1; yaw < 3.1; yaw += 0.3)
  {
    const Pose2D p{1.5, -2.0, yaw};
    const Pose2D q = fromMsg(toMsg(p));
    EXPECT_DOUBLE_EQ(q.x, p.x);
    EXPECT_DOUBLE_EQ(q.y, p.y);
    EXPECT_NEAR(q.theta, yaw, 1e-12);
  }
}

TEST(Conversions, TwistRoundTrip)
{
  const Velocity2D v = fromMsg(toMsg(Velocity2D{0.3, -0.2}));
  EXPECT_DOUBLE_EQ(v.linear, 0.3);
  EXPECT_DOUBLE_EQ(v.angular, -0.2);
}

TEST(Conversions, PlanarCovarianceSitsInTheXYYawEntriesOfTheRosCovariance)
{
  Eigen::Matrix3d planar;
  planar << 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0;  // not symmetric: a swapped row and column shows
  const boost::array<double, 36> msg = planarCovarianceToMsg(planar);
  EXPECT_EQ(msg[0], 1.0);   // (x, x)
  EXPECT_EQ(msg[1], 2.0);   // (x, y)
  EXPECT_EQ(msg[5], 3.0);   // (x, yaw)
  EXPECT_EQ(msg[6], 4.0);   // (y, x)
  EXPECT_EQ(msg[7], 5.0);   // (y, y)
  EXPECT_EQ(msg[11], 6.0);  // (y, yaw)
  EXPECT_EQ(msg[30], 7.0);  // (yaw, x)
  EXPECT_EQ(msg[31], 8.0);  // (yaw, y)
  EXPECT_EQ(msg[35], 9.0);  // (yaw, yaw)
  double others = 0.0;
  for (const double v : msg)
  {
    others += std::abs(v);
  }
  EXPECT_EQ(others, 45.0) << "z, roll and pitch entries stay zero";
  EXPECT_EQ(planarCovarianceFromMsg(msg), planar);

  boost::array<double, 36> full;
  for (int i = 0; i < 36; ++i)
  {
    full[i] = i;
  }
  Eigen::Matrix3d expected;
  expected << 0.0, 1.0, 5.0, 6.0, 7.0, 11.0, 30.0, 31.0, 35.0;
  EXPECT_EQ(planarCovarianceFromMsg(full), expected) << "z, roll and pitch are ignored";
}

TEST(Conversions, NamesTheNonFiniteField)
{
  geometry_msgs::Pose pose = toMsg(Pose2D{});
  EXPECT_EQ(firstNonFiniteField(pose), "");
  pose.orientation.z = NAN;
  EXPECT_EQ(firstNonFiniteField(pose), "orientation.z");
  pose.position.y = INFINITY;
  EXPECT_EQ(firstNonFiniteField(pose), "position.y");
  geometry_msgs::Twist twist;
  EXPECT_EQ(firstNonFiniteField(twist), "");
  twist.angular.z = -INFINITY;
  EXPECT_EQ(firstNonFiniteField(twist), "angular.z");
}

TEST(Conversions, RejectsNonUnitQuaternion)
{
  geometry_msgs::Quaternion q;  // all zeros: what an unset orientation looks like
  EXPECT_NE(checkQuaternion(q), "");
  EXPECT_EQ(checkQuaternion(quaternionFromYaw(0.4)), "");
}

TEST(Conversions, MarkerObservationRoundTripKeepsRowMajorCovariance)
{
  core::MarkerObservation o;
  o.id = 17;
  o.range_m = 2.5;
  o.bearing_rad = -0.3;
  o.incidence_rad = 0.7;
  o.covariance << 0.01, 0.002, 0.003, 0.0004;  // deliberately asymmetric, to see the order
  const uav_mdp_nav::MarkerObservation msg = toMsg(o);
  EXPECT_EQ(msg.id, 17u);
  EXPECT_DOUBLE_EQ(msg.covariance[1], 0.002);
  EXPECT_DOUBLE_EQ(msg.covariance[2], 0.003);
  const core::MarkerObservation back = fromMsg(msg);
  EXPECT_EQ(back.id, 17);
  EXPECT_DOUBLE_EQ(back.range_m, 2.5);
  EXPECT_DOUBLE_EQ(back.bearing_rad, -0.3);
  EXPECT_DOUBLE_EQ(back.incidence_rad, 0.7);
  EXPECT_EQ(back.covariance, o.covariance);
}

TEST(Conversions, NamesTheNonFiniteObservationField)
{
  uav_mdp_nav::MarkerObservation msg = toMsg(core::MarkerObservation{});
  EXPECT_EQ(firstNonFiniteField(msg), "");
  msg.covariance[3] = NAN;
  EXPECT_EQ(firstNonFiniteField(msg), "covariance[3]");
  msg.bearing_rad = INFINITY;
  EXPECT_EQ(firstNonFiniteField(msg), "bearing_rad");
}
