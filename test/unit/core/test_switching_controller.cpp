#include <cmath>

#include <gtest/gtest.h>

#include "uav_mdp_nav/core/motion/closed_loop.h"

namespace
{
using namespace uav_mdp_nav::core;

// Starts on rings around the target, every heading, including facing away; the controller starts from rest.
std::vector<Pose2D> startPosesAround(const Pose2D& target)
{
  std::vector<Pose2D> starts;
  for (double radius : {0.15, 0.5, 1.5, 3.0, 5.0})
  {
    for (int i = 0; i < 8; ++i)
    {
      const double bearing = i * M_PI / 4 + 0.1;
      for (int j = 0; j < 4; ++j)
      {
        // j = 0 faces the target, j = 2 faces straight away from it.
        const double heading = bearing + M_PI + j * M_PI / 2;
        starts.push_back(
            {target.x + radius * std::cos(bearing), target.y + radius * std::sin(bearing), wrapAngle(heading)});
      }
    }
  }
  return starts;  // 160 poses
}
}  // namespace

TEST(SwitchingController, PaperFig3CaseRemovesTheHeadingErrorDflLeaves)
{
  const ControllerParams params;
  ClosedLoopConfig config;
  config.controller = ControllerKind::Switching;
  const auto switching = flyClosedLoop({0, 0, 1.5}, {1, 4, 0}, params, config);
  config.controller = ControllerKind::DflOnly;
  const auto dfl = flyClosedLoop({0, 0, 1.5}, {1, 4, 0}, params, config);
  ASSERT_TRUE(switching.arrived);
  EXPECT_LT(std::abs(switching.final_error.theta), 0.02);
  EXPECT_LT(switching.final_error.position, params.switch_radius_m);
  EXPECT_GT(std::abs(dfl.final_error.theta), 0.5);  // arrives along its approach direction, about atan2(4, 1)
  EXPECT_LT(dfl.final_error.position, params.switch_radius_m);
}

TEST(SwitchingController, ConvergesFromEveryStartWithinTheLimits)
{
  const ControllerParams params;
  ClosedLoopConfig config;
  config.max_time_s = 120.0;
  const Pose2D target{2.0, -1.0, 0.6};
  int flights = 0;
  for (const Pose2D& start : startPosesAround(target))
  {
    double max_v = 0.0, max_w = 0.0;
    bool finite = true;
    const auto result =
        flyClosedLoop(start, target, params, config, nullptr, nullptr,
                      [&](double, const Pose2D& pose, const ControlOutput& out)
                      {
                        max_v = std::max(max_v, std::abs(out.command.linear));
                        max_w = std::max(max_w, std::abs(out.command.angular));
                        finite = finite && std::isfinite(pose.x) && std::isfinite(pose.y) && std::isfinite(pose.theta);
                        return true;
                      });
    ASSERT_TRUE(finite) << "NaN from start " << start.x << "," << start.y << "," << start.theta;
    EXPECT_TRUE(result.arrived) << "from " << start.x << "," << start.y << "," << start.theta << " ended "
                                << result.final_error.position << " m, " << result.final_error.theta << " rad";
    EXPECT_LT(result.final_error.position, params.switch_radius_m);
    EXPECT_LT(std::abs(result.final_error.theta), 2 * params.heading_tolerance_rad);
    EXPECT_LE(max_v, params.max_linear_speed_mps + 1e-12);
    EXPECT_LE(max_w, params.max_angular_speed_radps + 1e-12);
    ++flights;
  }
  EXPECT_GE(flights, 100);
}

TEST(SwitchingController, ConvergesUnderMotionNoise)
{
  const ControllerParams params;
  ClosedLoopConfig config;
  config.max_time_s = 120.0;
  const NoisyUnicycle noise{MotionNoiseParams{}};
  RandomSource rng(2024);
  int arrived = 0, flights = 0;
  for (const Pose2D& start : startPosesAround({0, 0, 0}))
  {
    const auto result = flyClosedLoop(start, {0, 0, 0}, params, config, &noise, &rng);
    arrived += result.arrived ? 1 : 0;
    ++flights;
  }
  EXPECT_EQ(arrived, flights);
}

TEST(SwitchingController, SameSeedGivesIdenticalNoisyFlights)
{
  const ControllerParams params;
  const ClosedLoopConfig config;
  const NoisyUnicycle noise{MotionNoiseParams{}};
  RandomSource rng_a(99), rng_b(99), rng_c(100);
  const auto a = flyClosedLoop({0, 0, 1.5}, {1, 4, 0}, params, config, &noise, &rng_a);
  const auto b = flyClosedLoop({0, 0, 1.5}, {1, 4, 0}, params, config, &noise, &rng_b);
  const auto c = flyClosedLoop({0, 0, 1.5}, {1, 4, 0}, params, config, &noise, &rng_c);
  EXPECT_EQ(a.final_pose.x, b.final_pose.x);
  EXPECT_EQ(a.final_pose.y, b.final_pose.y);
  EXPECT_EQ(a.final_pose.theta, b.final_pose.theta);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_NE(a.final_pose.x, c.final_pose.x);
}

TEST(SwitchingController, ModeFollowsEq7WithHysteresis)
{
  const ControllerParams params;  // epsilon 0.1 m, approach 0.05 m
  SwitchingController controller(params);
  const Pose2D target{1.0, 0.0, 0.0};
  EXPECT_EQ(controller.update({0, 0, 0}, 0.05).mode, ControlMode::Idle);
  controller.setTarget(target, {0, 0, 0});
  EXPECT_EQ(controller.update({0, 0, 0}, 0.05).mode, ControlMode::Dfl);     // e_p = 1 >= epsilon
  EXPECT_EQ(controller.update({0.92, 0, 0}, 0.05).mode, ControlMode::Dfl);  // inside epsilon, not yet approached
  const ControlOutput heading = controller.update({0.97, 0, 0.5}, 0.05);    // e_p = 0.03 < approach radius
  EXPECT_EQ(heading.mode, ControlMode::Heading);
  EXPECT_EQ(heading.command.linear, 0.0);
  EXPECT_LT(heading.command.angular, 0.0);  // stable sign: heading error +0.5 turns clockwise
  EXPECT_EQ(controller.update({0.92, 0, 0.5}, 0.05).mode, ControlMode::Heading);  // drift inside epsilon: keeps it
  EXPECT_EQ(controller.update({0.92, 0, 0.005}, 0.05).mode, ControlMode::Arrived);
  EXPECT_EQ(controller.update({0.92, 0, 0.015}, 0.05).mode, ControlMode::Arrived);  // heading hysteresis band
  EXPECT_EQ(controller.update({0.92, 0, 0.05}, 0.05).mode, ControlMode::Heading);
  EXPECT_EQ(controller.update({0.85, 0, 0.0}, 0.05).mode, ControlMode::Dfl);  // drifted out of epsilon: DFL again

  ControllerParams exact = params;  // approach = epsilon is eq. 7 to the letter
  exact.approach_radius_m = exact.switch_radius_m;
  SwitchingController eq7(exact);
  eq7.setTarget(target, {0, 0, 0});
  EXPECT_EQ(eq7.update({0.899, 0, 0.5}, 0.05).mode, ControlMode::Dfl);
  EXPECT_EQ(eq7.update({0.901, 0, 0.5}, 0.05).mode, ControlMode::Heading);
}

TEST(SwitchingController, HeadingLawDecreasesTheLyapunovFunction)
{
  const ControllerParams params;
  for (double error = -3.0; error <= 3.0; error += 0.05)
  {
    TargetError e;
    e.theta = error;
    const Velocity2D u = headingControl(params, e);
    EXPECT_LE(error * u.angular, 0.0);  // dL/dt = theta_err * w <= 0 for L = theta_err^2 / 2
    EXPECT_LE(std::abs(u.angular), params.max_angular_speed_radps);
  }
}

TEST(SwitchingController, DflKeepsTheCompensatorOutOfTheSingularBand)
{
  ControllerParams params;
  DflController dfl(params);
  dfl.reset({0, 0, 0}, {1, 0, 0});
  EXPECT_DOUBLE_EQ(dfl.compensatorSpeed(), params.min_compensator_speed_mps);
  dfl.reset({0, 0, 0}, {-1, 0, 0});  // target behind: start backwards
  EXPECT_DOUBLE_EQ(dfl.compensatorSpeed(), -params.min_compensator_speed_mps);
  // Right at the target the PD asks for ~0 speed; the compensator must stay >= the floor and w finite.
  for (int k = 0; k < 100; ++k)
  {
    TargetError e;
    e.x = 1e-9 * k;
    const Velocity2D u = dfl.compute(e, 0.05);
    ASSERT_TRUE(std::isfinite(u.angular));
    ASSERT_GE(std::abs(dfl.compensatorSpeed()), params.min_compensator_speed_mps);
  }
}

TEST(SwitchingController, ValidationNamesTheBadGain)
{
  ControllerParams params;
  params.kd2 = -0.4;
  EXPECT_NE(params.validate().find("kd2"), std::string::npos);
  params.kd2 = 1.0;
  params.switch_radius_m = std::nan("");
  EXPECT_NE(params.validate().find("switch_radius_m"), std::string::npos);
  params.switch_radius_m = 0.1;
  params.approach_radius_m = 0.2;
  EXPECT_NE(params.validate().find("approach_radius_m"), std::string::npos);
  params.approach_radius_m = 0.05;
  params.min_compensator_speed_mps = 0.5;
  EXPECT_NE(params.validate().find("min_compensator_speed_mps"), std::string::npos);
  EXPECT_TRUE(ControllerParams{}.validate().empty());
  ClosedLoopConfig config;
  config.dt_s = 0.0;
  EXPECT_NE(config.validate().find("dt_s"), std::string::npos);
}
