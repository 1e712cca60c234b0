#include <cmath>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "uav_mdp_nav/core/common/angles.h"
#include "uav_mdp_nav/core/localization/observation_model.h"
#include "uav_mdp_nav/core/common/random.h"

namespace
{
using namespace uav_mdp_nav::core;

Eigen::Matrix<double, 2, 3> numericJacobian(const Pose2D& pose, const Eigen::Vector2d& landmark)
{
  constexpr double kStep = 1e-6;
  Eigen::Matrix<double, 2, 3> jacobian;
  for (int j = 0; j < 3; ++j)
  {
    Pose2D plus = pose, minus = pose;
    double* plus_field = j == 0 ? &plus.x : (j == 1 ? &plus.y : &plus.theta);
    double* minus_field = j == 0 ? &minus.x : (j == 1 ? &minus.y : &minus.theta);
    *plus_field += kStep;
    *minus_field -= kStep;
    const Eigen::Vector2d hp = observation::predict(plus, landmark);
    const Eigen::Vector2d hm = observation::predict(minus, landmark);
    jacobian(0, j) = (hp(0) - hm(0)) / (2 * kStep);
    jacobian(1, j) = wrapAngle(hp(1) - hm(1)) / (2 * kStep);
  }
  return jacobian;
}
}  // namespace

TEST(ObservationModel, MarkerAheadHasZeroBearing)
{
  const Eigen::Vector2d z = observation::predict({1.0, 2.0, 0.0}, {4.0, 2.0});
  EXPECT_DOUBLE_EQ(z(0), 3.0);
  EXPECT_DOUBLE_EQ(z(1), 0.0);
}

TEST(ObservationModel, BearingIsCounterClockwiseFromHeading)
{
  // Facing +y, a marker at +x lies to the right (negative bearing); facing +x, one at +y lies to the left.
  const Eigen::Vector2d right = observation::predict({0.0, 0.0, M_PI / 2}, {2.0, 0.0});
  EXPECT_NEAR(right(1), -M_PI / 2, 1e-12);
  const Eigen::Vector2d left = observation::predict({0.0, 0.0, 0.0}, {0.0, 1.0});
  EXPECT_NEAR(left(1), M_PI / 2, 1e-12);
}

TEST(ObservationModel, CorrectedBearingDiffersFromPrintedEq5ByPi)
{
  // The printed eq. 5 uses d = p - L: the robot seen from the marker, pi away from the marker seen from the robot.
  const Pose2D pose{1.0, 1.0, 0.3};
  const Eigen::Vector2d landmark(3.0, 2.5);
  const double printed = std::atan2(pose.y - landmark.y(), pose.x - landmark.x()) - pose.theta;
  EXPECT_NEAR(std::abs(wrapAngle(observation::predict(pose, landmark)(1) - printed)), M_PI, 1e-12);
}

TEST(ObservationModel, BearingIsWrapped)
{
  const Eigen::Vector2d z = observation::predict({0.0, 0.0, 3.0}, {-1.0, -0.5});
  EXPECT_GE(z(1), -M_PI);
  EXPECT_LT(z(1), M_PI);
  EXPECT_NEAR(z(1), wrapAngle(std::atan2(-0.5, -1.0) - 3.0), 1e-12);
}

TEST(ObservationModel, JacobianMatchesFiniteDifferences)
{
  RandomSource rng(7);
  for (int trial = 0; trial < 200; ++trial)
  {
    const Pose2D pose{rng.uniform01() * 6.0, rng.uniform01() * 8.0, (rng.uniform01() * 2 - 1) * M_PI};
    const Eigen::Vector2d landmark(rng.uniform01() * 6.0, rng.uniform01() * 8.0);
    if ((landmark - Eigen::Vector2d(pose.x, pose.y)).norm() < 0.2)
    {
      continue;
    }
    const Eigen::Matrix<double, 2, 3> analytic = observation::jacobian(pose, landmark);
    const Eigen::Matrix<double, 2, 3> numeric = numericJacobian(pose, landmark);
    EXPECT_LT((analytic - numeric).cwiseAbs().maxCoeff(), 1e-6) << "trial " << trial << "\n"
                                                                << analytic << "\n"
                                                                << numeric;
  }
}

TEST(ObservationModel, JacobianIsPapersEq12H)
{
  // eq. 12: H = [cos g, sin g, 0; -sin g / r, cos g / r, -1] with g = atan2(d2, d1), d = p - L.
  const Pose2D pose{2.0, 1.0, 0.4};
  const Eigen::Vector2d landmark(5.0, 3.0);
  const double gamma = std::atan2(pose.y - landmark.y(), pose.x - landmark.x());
  const double r = (landmark - Eigen::Vector2d(pose.x, pose.y)).norm();
  Eigen::Matrix<double, 2, 3> paper;
  paper << std::cos(gamma), std::sin(gamma), 0.0, -std::sin(gamma) / r, std::cos(gamma) / r, -1.0;
  EXPECT_LT((observation::jacobian(pose, landmark) - paper).cwiseAbs().maxCoeff(), 1e-12);
}

// A camera 0.2 m ahead and 0.1 m left of base_link, turned 0.3 rad left: the drone at (1, 2) facing +y puts it at
// (0.9, 2.2) facing pi/2 + 0.3; a marker at (0.9, 4.2) is 2 m straight ahead of the drone's axis but seen -0.3 rad
// off the camera's.
TEST(ObservationModel, CameraMountMovesTheViewpointByTheGeometry)
{
  const Pose2D drone{1.0, 2.0, M_PI / 2};
  const Pose2D mount{0.2, 0.1, 0.3};
  const Pose2D camera = observation::cameraPose(drone, mount);
  EXPECT_NEAR(camera.x, 0.9, 1e-12);
  EXPECT_NEAR(camera.y, 2.2, 1e-12);
  EXPECT_NEAR(camera.theta, M_PI / 2 + 0.3, 1e-12);
  const Eigen::Vector2d z = observation::predict(camera, {0.9, 4.2});
  EXPECT_NEAR(z(0), 2.0, 1e-12);
  EXPECT_NEAR(z(1), -0.3, 1e-12);
  EXPECT_TRUE(observation::cameraAtBase({}));
  EXPECT_FALSE(observation::cameraAtBase(mount));
}

TEST(ObservationModel, CameraMountJacobianMatchesFiniteDifferences)
{
  const Pose2D mount{0.15, -0.05, -0.4};
  const Eigen::Vector2d landmark(3.0, -1.0);
  for (const Pose2D& drone : {Pose2D{0.0, 0.0, 0.0}, Pose2D{1.0, 2.0, 2.5}, Pose2D{-0.5, 0.3, -1.2}})
  {
    const Eigen::Matrix<double, 2, 3> analytic =
        observation::jacobian(observation::cameraPose(drone, mount), landmark) *
        observation::cameraPoseJacobian(drone, mount);
    constexpr double kStep = 1e-6;
    for (int j = 0; j < 3; ++j)
    {
      Pose2D plus = drone, minus = drone;
      (j == 0 ? plus.x : j == 1 ? plus.y : plus.theta) += kStep;
      (j == 0 ? minus.x : j == 1 ? minus.y : minus.theta) -= kStep;
      const Eigen::Vector2d hp = observation::predict(observation::cameraPose(plus, mount), landmark);
      const Eigen::Vector2d hm = observation::predict(observation::cameraPose(minus, mount), landmark);
      EXPECT_NEAR(analytic(0, j), (hp(0) - hm(0)) / (2 * kStep), 1e-6) << j;
      EXPECT_NEAR(analytic(1, j), wrapAngle(hp(1) - hm(1)) / (2 * kStep), 1e-6) << j;
    }
  }
}

TEST(ObservationModel, Eq6CovarianceGrowsWithRangeAndIncidence)
{
  ObservationNoiseParams p;
  p.eta_range_per_m2 = 0.004;
  p.eta_range_per_m = 0.01;
  p.eta_range_per_rad = 0.02;
  p.sigma_range_m = 0.005;
  p.eta_bearing_per_m = 0.002;
  p.eta_bearing_per_rad = 0.003;
  p.sigma_bearing_rad = 0.001;
  p.correlated_frames = 3.0;
  const Eigen::Matrix2d r = observation::noiseCovariance(p, 2.0, -0.5);  // |phi| is used
  // The stds of eq. 6 (range with its range^2 term), the variances multiplied by correlated_frames.
  EXPECT_NEAR(std::sqrt(r(0, 0) / 3.0), 0.004 * 4.0 + 0.01 * 2.0 + 0.02 * 0.5 + 0.005, 1e-12);
  EXPECT_NEAR(std::sqrt(r(1, 1) / 3.0), 0.002 * 2.0 + 0.003 * 0.5 + 0.001, 1e-12);
  EXPECT_EQ(r(0, 1), 0.0);
  EXPECT_EQ(r(1, 0), 0.0);
  EXPECT_GT(observation::noiseCovariance(p, 3.0, 0.5)(0, 0), r(0, 0));
  EXPECT_GT(observation::noiseCovariance(p, 2.0, 0.8)(1, 1), r(1, 1));
}

TEST(ObservationModel, IncidenceAngle)
{
  // Marker on the wall x = 0 facing +x.
  EXPECT_NEAR(observation::incidenceAngle(0.0, 2.0, 0.0, 3.0, 2.0), 0.0, 1e-12);
  EXPECT_NEAR(observation::incidenceAngle(0.0, 2.0, 0.0, 1.0, 3.0), M_PI / 4, 1e-12);
  EXPECT_NEAR(observation::incidenceAngle(0.0, 2.0, 0.0, 1.0, 1.0), M_PI / 4, 1e-12);
  EXPECT_NEAR(observation::incidenceAngle(0.0, 2.0, 0.0, -1.0, 2.0), M_PI, 1e-12);  // from behind
}

TEST(ObservationModel, NoiseParamsValidateNamesTheField)
{
  ObservationNoiseParams p;
  EXPECT_EQ(p.validate(), "");
  p.eta_bearing_per_rad = std::nan("");
  EXPECT_NE(p.validate().find("eta_bearing_per_rad"), std::string::npos);
  p = ObservationNoiseParams{};
  p.sigma_range_m = -1.0;
  EXPECT_NE(p.validate().find("sigma_range_m"), std::string::npos);
}
