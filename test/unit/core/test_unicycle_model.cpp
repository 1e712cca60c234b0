#include <cmath>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "uav_mdp_nav/core/motion/unicycle_model.h"
#include "uav_mdp_nav/core/motion/unicycle_simulator.h"

namespace
{
using namespace uav_mdp_nav::core;

Eigen::Vector3d toVector(const Pose2D& p)
{
  return {p.x, p.y, p.theta};
}
Pose2D toPose(const Eigen::Vector3d& v)
{
  return {v.x(), v.y(), v.z()};
}

// eq. 3 written out with explicit noise, to differentiate numerically.
Eigen::Vector3d eq3(const Eigen::Vector3d& x, const Eigen::Vector2d& u, const Eigen::Vector2d& n, double dt)
{
  return {x(0) + (u(0) * dt + n(0) * std::sqrt(dt)) * std::cos(x(2)),
          x(1) + (u(0) * dt + n(0) * std::sqrt(dt)) * std::sin(x(2)), x(2) + u(1) * dt + n(1) * std::sqrt(dt)};
}
}  // namespace

TEST(UnicycleModel, NoiseFreeStepIsEq3)
{
  const Pose2D p{1.0, -2.0, 0.7};
  const Pose2D q = unicycle::propagate(p, {0.3, -0.2}, 0.1);
  EXPECT_DOUBLE_EQ(q.x, 1.0 + 0.03 * std::cos(0.7));
  EXPECT_DOUBLE_EQ(q.y, -2.0 + 0.03 * std::sin(0.7));
  EXPECT_DOUBLE_EQ(q.theta, 0.7 - 0.02);
}

TEST(UnicycleModel, HeadingIsWrapped)
{
  const Pose2D q = unicycle::propagate({0, 0, 3.1}, {0.0, 0.5}, 0.2);
  EXPECT_NEAR(q.theta, 3.2 - 2 * M_PI, 1e-12);
}

TEST(UnicycleModel, JacobiansMatchFiniteDifferences)
{
  const double dt = 0.05, h = 1e-6;
  for (double theta : {-2.5, -0.3, 0.0, 0.9, 2.8})
  {
    const Eigen::Vector3d x(0.4, -1.2, theta);
    const Eigen::Vector2d u(0.35, -0.4), zero(0.0, 0.0);
    const Pose2D pose = toPose(x);
    const Eigen::Matrix3d a = unicycle::stateJacobian(pose, {u(0), u(1)}, dt);
    const Eigen::Matrix<double, 3, 2> b = unicycle::inputJacobian(pose, dt);
    const Eigen::Matrix<double, 3, 2> g = unicycle::noiseJacobian(pose, dt);
    for (int j = 0; j < 3; ++j)
    {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e(j) = h;
      const Eigen::Vector3d column = (eq3(x + e, u, zero, dt) - eq3(x - e, u, zero, dt)) / (2 * h);
      EXPECT_TRUE(a.col(j).isApprox(column, 1e-6) || (a.col(j) - column).norm() < 1e-8) << "A column " << j;
    }
    for (int j = 0; j < 2; ++j)
    {
      Eigen::Vector2d e = Eigen::Vector2d::Zero();
      e(j) = h;
      const Eigen::Vector3d b_column = (eq3(x, u + e, zero, dt) - eq3(x, u - e, zero, dt)) / (2 * h);
      const Eigen::Vector3d g_column = (eq3(x, u, zero + e, dt) - eq3(x, u, zero - e, dt)) / (2 * h);
      EXPECT_LT((b.col(j) - b_column).norm(), 1e-8) << "B column " << j;
      EXPECT_LT((g.col(j) - g_column).norm(), 1e-8) << "G column " << j;
    }
    // And the model itself is eq. 3.
    EXPECT_LT((toVector(unicycle::propagate(pose, {u(0), u(1)}, dt)) - eq3(x, u, zero, dt)).norm(), 1e-12);
  }
}

TEST(UnicycleModel, StateJacobianHasTheCorrectedSign)
{
  // errata E1: dx'/dtheta = -V dt sin(theta); the paper prints +.
  const Eigen::Matrix3d a = unicycle::stateJacobian({0, 0, M_PI / 2}, {0.4, 0.0}, 0.1);
  EXPECT_NEAR(a(0, 2), -0.04, 1e-12);
  EXPECT_NEAR(a(1, 2), 0.0, 1e-12);
}

TEST(UnicycleModel, NoiseStdIsEq4WithAbsoluteValues)
{
  MotionNoiseParams params;
  params.eta_v = 0.2;
  params.eta_w = 0.1;
  params.sigma_v = 0.01;
  params.sigma_w = 0.02;
  const Velocity2D std_dev = unicycle::noiseStd(params, {-0.3, -0.5});
  EXPECT_DOUBLE_EQ(std_dev.linear, 0.2 * 0.3 + 0.01);
  EXPECT_DOUBLE_EQ(std_dev.angular, 0.1 * 0.5 + 0.02);
  const Eigen::Matrix2d q = unicycle::noiseCovariance(params, {-0.3, -0.5});
  EXPECT_DOUBLE_EQ(q(0, 0), std::pow(0.07, 2));
  EXPECT_DOUBLE_EQ(q(1, 1), std::pow(0.07, 2));
  EXPECT_DOUBLE_EQ(q(0, 1), 0.0);
}

// The one-step increments of the simulated motion have the mean and covariance of eq. 3-4: with pose
// (0,0,0), dx = V dt + n_v sqrt(dt), dtheta = w dt + n_w sqrt(dt), so Cov(dx, dtheta) = dt Q.
TEST(UnicycleModel, PerStepNoiseMatchesEq4Statistically)
{
  MotionNoiseParams params;
  params.eta_v = 0.15;
  params.eta_w = 0.05;
  params.sigma_v = 0.02;
  params.sigma_w = 0.03;
  const NoisyUnicycle model(params);
  RandomSource rng(11);
  const double dt = 0.04;
  const Velocity2D u{0.3, -0.4};
  const int n = 200000;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  Eigen::Matrix2d sum_outer = Eigen::Matrix2d::Zero();
  for (int i = 0; i < n; ++i)
  {
    const Pose2D q = model.step({0, 0, 0}, u, dt, rng);
    const Eigen::Vector2d d(q.x, q.theta);
    sum += d;
    sum_outer += d * d.transpose();
  }
  const Eigen::Vector2d mean = sum / n;
  const Eigen::Matrix2d cov = sum_outer / n - mean * mean.transpose();
  const Eigen::Matrix2d expected = dt * unicycle::noiseCovariance(params, u);
  EXPECT_NEAR(mean(0), u.linear * dt, 5 * std::sqrt(expected(0, 0) / n));
  EXPECT_NEAR(mean(1), u.angular * dt, 5 * std::sqrt(expected(1, 1) / n));
  EXPECT_NEAR(cov(0, 0), expected(0, 0), 5 * expected(0, 0) * std::sqrt(2.0 / n));
  EXPECT_NEAR(cov(1, 1), expected(1, 1), 5 * expected(1, 1) * std::sqrt(2.0 / n));
  EXPECT_NEAR(cov(0, 1), 0.0, 5 * std::sqrt(expected(0, 0) * expected(1, 1) / n));
}

TEST(UnicycleModel, PerRolloutNoiseIsConstantWithinARolloutAndEq4AcrossRollouts)
{
  MotionNoiseParams params;
  params.mode = NoiseMode::PerRollout;
  params.eta_v = 0.1;
  params.sigma_v = 0.02;
  NoisyUnicycle model(params);
  RandomSource rng(5);
  const Velocity2D u{0.4, 0.0};
  const int rollouts = 50000;
  double sum = 0.0, sum_sq = 0.0;
  for (int r = 0; r < rollouts; ++r)
  {
    model.startRollout(rng);
    const Velocity2D first = model.actualVelocity(u, 0.05, rng);
    const Velocity2D second = model.actualVelocity(u, 0.01, rng);
    ASSERT_DOUBLE_EQ(first.linear, second.linear);  // one draw per rollout, independent of dt
    sum += first.linear;
    sum_sq += first.linear * first.linear;
  }
  const double mean = sum / rollouts;
  const double std_dev = std::sqrt(sum_sq / rollouts - mean * mean);
  const double expected_std = 0.1 * 0.4 + 0.02;
  EXPECT_NEAR(mean, 0.4, 5 * expected_std / std::sqrt(rollouts));
  EXPECT_NEAR(std_dev, expected_std, 5 * expected_std / std::sqrt(2.0 * rollouts));
}

TEST(UnicycleModel, NoiseParamsValidationNamesTheField)
{
  MotionNoiseParams params;
  params.sigma_w = -0.1;
  EXPECT_NE(params.validate().find("sigma_w"), std::string::npos);
  params.sigma_w = 0.1;
  params.eta_v = std::nan("");
  EXPECT_NE(params.validate().find("eta_v"), std::string::npos);
  params.eta_v = 0.1;
  EXPECT_TRUE(params.validate().empty());
  NoiseMode mode;
  EXPECT_TRUE(parseNoiseMode("per_rollout", &mode));
  EXPECT_EQ(mode, NoiseMode::PerRollout);
  EXPECT_FALSE(parseNoiseMode("sometimes", &mode));
}

TEST(UnicycleSimulator, StaleCommandStopsTheDrone)
{
  SimulatorParams params;
  params.noise.eta_v = params.noise.eta_w = params.noise.sigma_v = params.noise.sigma_w = 0.0;
  params.command_timeout_s = 0.5;
  UnicycleSimulator sim(params);
  sim.setCommand({0.4, 0.0}, 0.0);
  double t = 0.0;
  for (; t < 1.0; t += 0.01)
  {
    sim.step(t, 0.01);
  }
  // Moves for 0.5 s at 0.4 m/s, then holds still.
  EXPECT_NEAR(sim.pose().x, 0.2, 0.01);
  EXPECT_TRUE(sim.commandTimedOut(t));
  EXPECT_EQ(sim.commandInEffect(t).linear, 0.0);
}

TEST(UnicycleSimulator, VelocityReadingsAverageTheFlownVelocity)
{
  SimulatorParams params;
  params.reading_noise_linear_mps = 0.0;
  params.reading_noise_angular_radps = 0.0;
  params.seed = 9;
  UnicycleSimulator sim(params);
  double t = 0.0, sum_error = 0.0;
  const int readings = 400;
  for (int r = 0; r < readings; ++r)
  {
    const Pose2D before = sim.pose();
    for (int k = 0; k < 25; ++k, t += 0.01)
    {
      sim.setCommand({0.3, 0.0}, t);
      sim.step(t, 0.01);
    }
    const VelocityReading reading = sim.takeVelocityReading();
    EXPECT_NEAR(reading.period_s, 0.25, 1e-9);
    // The reading is the true mean speed: distance flown / period (straight-line chord for small turns).
    const double chord = std::hypot(sim.pose().x - before.x, sim.pose().y - before.y);
    EXPECT_NEAR(reading.velocity.linear * 0.25, chord, 0.01);
    sum_error += reading.velocity.linear - 0.3;
  }
  // Zero-mean noise: the average reading is the command (std of one reading ~ (0.03+0.01)/sqrt(0.25)).
  EXPECT_NEAR(sum_error / readings, 0.0, 5 * 0.12 / std::sqrt(readings));
}

TEST(UnicycleSimulator, SameSeedSameFlight)
{
  SimulatorParams params;
  params.seed = 77;
  UnicycleSimulator a(params), b(params);
  for (int k = 0; k < 1000; ++k)
  {
    a.setCommand({0.2, 0.1}, k * 0.01);
    b.setCommand({0.2, 0.1}, k * 0.01);
    a.step(k * 0.01, 0.01);
    b.step(k * 0.01, 0.01);
  }
  EXPECT_EQ(a.pose().x, b.pose().x);
  EXPECT_EQ(a.pose().theta, b.pose().theta);
}

TEST(UnicycleSimulator, ValidationNamesTheField)
{
  SimulatorParams params;
  params.command_timeout_s = 0.0;
  EXPECT_NE(params.validate().find("'cmd_vel_timeout_s'"), std::string::npos) << params.validate();  // the ROS key
  params.command_timeout_s = 0.5;
  params.initial_pose.theta = INFINITY;
  EXPECT_NE(params.validate().find("initial_pose"), std::string::npos);
}
