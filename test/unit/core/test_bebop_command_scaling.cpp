// The Bebop adapter's core: unicycle command <-> the driver's normalized command, and the driver's odometry as the
// EKF's velocity readings.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "uav_mdp_nav/core/bebop/bebop_command_scaling.h"
#include "uav_mdp_nav/core/bebop/bebop_odometry.h"
#include "uav_mdp_nav/core/common/random.h"

namespace
{
using namespace uav_mdp_nav::core;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

BebopCommandScalingParams exampleParams()
{
  BebopCommandScalingParams p;
  p.max_tilt_deg = 10.0;
  p.speed_per_tilt_mps_per_deg = 0.05;  // full tilt: 0.5 m/s
  p.max_rotation_speed_deg_s = 90.0;    // angular.z = 1: pi/2 rad/s
  return p;
}
}  // namespace

TEST(BebopCommandScaling, ValuesFollowTheModel)
{
  const BebopCommandScaling scaling(exampleParams());
  EXPECT_DOUBLE_EQ(scaling.params().fullTiltSpeedMps(), 0.5);
  EXPECT_DOUBLE_EQ(scaling.params().maxYawRateRadps(), M_PI / 2.0);

  // Half the full-tilt speed is half the max tilt; a quarter of the max rotation speed is 0.25.
  BebopCommandResult r = scaling.toNormalized({0.25, M_PI / 8.0});
  EXPECT_TRUE(r.error.empty());
  EXPECT_NEAR(r.command.forward, 0.5, 1e-12);
  EXPECT_NEAR(r.command.yaw, 0.25, 1e-12);
  EXPECT_FALSE(r.saturated());

  // Signs: backward and clockwise stay negative (REP-103 on both sides; the driver flips yaw for the SDK).
  r = scaling.toNormalized({-0.1, -0.3});
  EXPECT_NEAR(r.command.forward, -0.2, 1e-12);
  EXPECT_NEAR(r.command.yaw, -0.3 / (M_PI / 2.0), 1e-12);

  // The controller's limits (0.4 m/s, 0.5 rad/s) under the shipped defaults: 10 % of the tilt, 29 % of the rate.
  const BebopCommandScaling defaults{BebopCommandScalingParams{}};
  r = defaults.toNormalized({0.4, 0.5});
  EXPECT_NEAR(r.command.forward, 0.4 / 4.0, 1e-12);
  EXPECT_NEAR(r.command.yaw, 0.5 * 180.0 / M_PI / 100.0, 1e-12);
  EXPECT_FALSE(r.saturated());

  // Zero in, zero out (hover).
  r = scaling.toNormalized({0.0, 0.0});
  EXPECT_EQ(r.command.forward, 0.0);
  EXPECT_EQ(r.command.yaw, 0.0);
}

TEST(BebopCommandScaling, ClampsAndReportsTheSaturatedAxis)
{
  const BebopCommandScaling scaling(exampleParams());
  BebopCommandResult r = scaling.toNormalized({2.0, 0.1});
  EXPECT_DOUBLE_EQ(r.command.forward, 1.0);
  EXPECT_NEAR(r.unclamped.forward, 4.0, 1e-12);
  EXPECT_TRUE(r.forward_saturated);
  EXPECT_FALSE(r.yaw_saturated);
  EXPECT_TRUE(r.saturated());

  r = scaling.toNormalized({-0.1, -10.0});
  EXPECT_DOUBLE_EQ(r.command.yaw, -1.0);
  EXPECT_TRUE(r.yaw_saturated);
  EXPECT_FALSE(r.forward_saturated);

  // Exactly full tilt is not saturation.
  r = scaling.toNormalized({0.5, M_PI / 2.0});
  EXPECT_DOUBLE_EQ(r.command.forward, 1.0);
  EXPECT_FALSE(r.saturated());
}

TEST(BebopCommandScaling, NonFiniteInputGivesHoverAndNamesTheField)
{
  const BebopCommandScaling scaling(exampleParams());
  for (const Velocity2D& bad :
       {Velocity2D{kNaN, 0.1}, Velocity2D{kInf, 0.0}, Velocity2D{0.1, kNaN}, Velocity2D{0.2, -kInf}})
  {
    const BebopCommandResult r = scaling.toNormalized(bad);
    EXPECT_EQ(r.command.forward, 0.0);
    EXPECT_EQ(r.command.yaw, 0.0);
    EXPECT_FALSE(r.saturated());
    const char* field = std::isfinite(bad.linear) ? "angular" : "linear";
    EXPECT_NE(r.error.find(field), std::string::npos) << r.error;
    EXPECT_NE(r.error.find("hover"), std::string::npos) << r.error;
  }
}

TEST(BebopCommandScaling, ValidationNamesTheField)
{
  struct Case
  {
    const char* field;
    void (*set)(BebopCommandScalingParams&);
  };
  const Case cases[] = {
      {"max_tilt_deg", [](BebopCommandScalingParams& p) { p.max_tilt_deg = 0.0; }},
      {"max_tilt_deg", [](BebopCommandScalingParams& p) { p.max_tilt_deg = -5.0; }},
      {"max_tilt_deg", [](BebopCommandScalingParams& p) { p.max_tilt_deg = 60.0; }},
      {"max_tilt_deg", [](BebopCommandScalingParams& p) { p.max_tilt_deg = kNaN; }},
      {"speed_per_tilt_mps_per_deg", [](BebopCommandScalingParams& p) { p.speed_per_tilt_mps_per_deg = 0.0; }},
      {"speed_per_tilt_mps_per_deg", [](BebopCommandScalingParams& p) { p.speed_per_tilt_mps_per_deg = kInf; }},
      {"max_rotation_speed_deg_s", [](BebopCommandScalingParams& p) { p.max_rotation_speed_deg_s = 0.0; }},
      {"max_rotation_speed_deg_s", [](BebopCommandScalingParams& p) { p.max_rotation_speed_deg_s = 1000.0; }},
  };
  EXPECT_EQ(BebopCommandScalingParams{}.validate(), "");
  for (const Case& c : cases)
  {
    BebopCommandScalingParams p;
    c.set(p);
    const std::string error = p.validate();
    EXPECT_NE(error.find(c.field), std::string::npos) << error;
    EXPECT_THROW(BebopCommandScaling{p}, std::invalid_argument);
  }
}

TEST(BebopCommandScaling, RoundTripInsideTheRange)
{
  const BebopCommandScaling scaling(exampleParams());
  Xoshiro256Plus rng(7);
  for (int i = 0; i < 1000; ++i)
  {
    const BebopCommand c{2.0 * rng.uniform01() - 1.0, 2.0 * rng.uniform01() - 1.0};
    const Velocity2D v = scaling.toPhysical(c);
    const BebopCommandResult back = scaling.toNormalized(v);
    ASSERT_NEAR(back.command.forward, c.forward, 1e-12);
    ASSERT_NEAR(back.command.yaw, c.yaw, 1e-12);
    ASSERT_FALSE(back.saturated());
    // And physical -> normalized -> physical.
    const Velocity2D again = scaling.toPhysical(back.command);
    ASSERT_NEAR(again.linear, v.linear, 1e-12);
    ASSERT_NEAR(again.angular, v.angular, 1e-12);
  }
}

namespace
{
BebopOdometryInput message(double t, double x, double y, double yaw, double vx, double vy = 0.0, double wz = 0.0)
{
  BebopOdometryInput m;
  m.time_s = t;
  m.pose = {x, y, yaw};
  m.linear_x_mps = vx;
  m.linear_y_mps = vy;
  m.angular_z_radps = wz;
  return m;
}
}  // namespace

TEST(BebopOdometry, YawRateFromThePoseAndMeanForwardSpeed)
{
  BebopOdometryAdapter adapter{BebopOdometryParams{}};
  // The driver at 5 Hz: 0.3 m/s forward, turning at 0.2 rad/s, angular.z left zero as bebop_autonomy does.
  BebopOdometryResult r = adapter.update(message(10.0, 0.0, 0.0, 0.5, 0.3));
  EXPECT_FALSE(r.reading);
  EXPECT_FALSE(r.rejected);
  EXPECT_NE(r.reason.find("first reading"), std::string::npos);

  for (int k = 1; k <= 10; ++k)
  {
    const double t = 10.0 + 0.2 * k;
    r = adapter.update(message(t, 0.06 * k, 0.01 * k, 0.5 + 0.04 * k, 0.3, 0.02));
    ASSERT_TRUE(r.reading) << r.reason;
    EXPECT_NEAR(r.reading->velocity.linear, 0.3, 1e-12);
    EXPECT_NEAR(r.reading->velocity.angular, 0.2, 1e-9);
    EXPECT_NEAR(r.reading->period_s, 0.2, 1e-9);
    EXPECT_NEAR(r.reading->lateral_speed_mps, 0.02, 1e-12);
    EXPECT_DOUBLE_EQ(r.reading->time_s, t);
    EXPECT_DOUBLE_EQ(r.reading->pose.x, 0.06 * k);
  }

  // A speed ramp: the mean of the two readings (the EKF integrates it over the period).
  r = adapter.update(message(12.2, 0.7, 0.1, 0.9, 0.5));
  ASSERT_TRUE(r.reading);
  EXPECT_NEAR(r.reading->velocity.linear, 0.4, 1e-12);
}

TEST(BebopOdometry, YawRateAcrossTheWrapAndTurningClockwise)
{
  BebopOdometryAdapter adapter{BebopOdometryParams{}};
  adapter.update(message(0.0, 0.0, 0.0, M_PI - 0.02, 0.0));
  BebopOdometryResult r = adapter.update(message(0.2, 0.0, 0.0, -M_PI + 0.02, 0.0));
  ASSERT_TRUE(r.reading);
  EXPECT_NEAR(r.reading->velocity.angular, 0.04 / 0.2, 1e-9);  // +0.2 rad/s through +-pi, not -31 rad/s
  r = adapter.update(message(0.4, 0.0, 0.0, M_PI - 0.02, 0.0));
  ASSERT_TRUE(r.reading);
  EXPECT_NEAR(r.reading->velocity.angular, -0.2, 1e-9);
  EXPECT_LT(r.reading->pose.theta, M_PI);
}

TEST(BebopOdometry, OdomFrameTwistIsRotatedIntoTheBody)
{
  BebopOdometryParams params;
  params.twist_frame = OdometryTwistFrame::Odom;
  BebopOdometryAdapter adapter(params);
  // Heading 60 degrees, flying along it at 0.4 m/s plus 0.1 m/s to its left, given in the odom frame.
  const double yaw = M_PI / 3.0, c = std::cos(yaw), s = std::sin(yaw);
  const double vx = 0.4 * c - 0.1 * s, vy = 0.4 * s + 0.1 * c;
  adapter.update(message(0.0, 0.0, 0.0, yaw, vx, vy));
  const BebopOdometryResult r = adapter.update(message(0.2, 0.08 * c, 0.08 * s, yaw, vx, vy));
  ASSERT_TRUE(r.reading);
  EXPECT_NEAR(r.reading->velocity.linear, 0.4, 1e-12);
  EXPECT_NEAR(r.reading->lateral_speed_mps, 0.1, 1e-12);
  EXPECT_NEAR(r.reading->velocity.angular, 0.0, 1e-12);
}

TEST(BebopOdometry, TwistYawRateSourceUsesAngularZFromTheFirstReading)
{
  BebopOdometryParams params;
  params.yaw_rate_source = YawRateSource::Twist;
  BebopOdometryAdapter adapter(params);
  BebopOdometryResult r = adapter.update(message(0.0, 0.0, 0.0, 0.0, 0.2, 0.0, -0.3));
  ASSERT_TRUE(r.reading);
  EXPECT_DOUBLE_EQ(r.reading->velocity.linear, 0.2);
  EXPECT_DOUBLE_EQ(r.reading->velocity.angular, -0.3);
  EXPECT_EQ(r.reading->period_s, 0.0);
}

TEST(BebopOdometry, GapsRestartTheDifferenceAndBadMessagesAreRejected)
{
  BebopOdometryAdapter adapter{BebopOdometryParams{}};
  adapter.update(message(0.0, 0.0, 0.0, 0.0, 0.1));
  ASSERT_TRUE(adapter.update(message(0.2, 0.02, 0.0, 0.1, 0.1)).reading);

  // 3 s without odometry (max_gap_s 1): no yaw rate from a difference over an unknown flight.
  BebopOdometryResult r = adapter.update(message(3.2, 0.5, 0.0, 2.0, 0.1));
  EXPECT_FALSE(r.reading);
  EXPECT_FALSE(r.rejected);
  EXPECT_NE(r.reason.find("max_gap_s"), std::string::npos);
  r = adapter.update(message(3.4, 0.52, 0.0, 2.02, 0.1));
  ASSERT_TRUE(r.reading);
  EXPECT_NEAR(r.reading->velocity.angular, 0.1, 1e-9);

  // A repeated or older stamp, and every non-finite field, are rejected naming the problem; state unchanged.
  r = adapter.update(message(3.4, 0.6, 0.0, 2.5, 0.1));
  EXPECT_TRUE(r.rejected);
  EXPECT_NE(r.reason.find("not after"), std::string::npos);
  const std::pair<const char*, BebopOdometryInput> bad[] = {
      {"header.stamp", message(kNaN, 0.0, 0.0, 0.0, 0.0)},
      {"position.x", message(3.6, kNaN, 0.0, 0.0, 0.0)},
      {"position.y", message(3.6, 0.0, kInf, 0.0, 0.0)},
      {"orientation", message(3.6, 0.0, 0.0, kNaN, 0.0)},
      {"linear.x", message(3.6, 0.0, 0.0, 0.0, kNaN)},
      {"linear.y", message(3.6, 0.0, 0.0, 0.0, 0.0, -kInf)},
      {"angular.z", message(3.6, 0.0, 0.0, 0.0, 0.0, 0.0, kNaN)},
  };
  for (const auto& [field, input] : bad)
  {
    r = adapter.update(input);
    EXPECT_TRUE(r.rejected);
    EXPECT_FALSE(r.reading);
    EXPECT_NE(r.reason.find(field), std::string::npos) << r.reason;
  }
  r = adapter.update(message(3.6, 0.54, 0.0, 2.04, 0.1));
  ASSERT_TRUE(r.reading);
  EXPECT_NEAR(r.reading->velocity.angular, 0.1, 1e-9);  // differenced against 3.4 s, the last good reading

  BebopOdometryParams params;
  params.max_gap_s = 0.0;
  EXPECT_NE(params.validate().find("'max_odom_gap_s'"), std::string::npos) << params.validate();  // the ROS key
  EXPECT_THROW(BebopOdometryAdapter{params}, std::invalid_argument);
}
