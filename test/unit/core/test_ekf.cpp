#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "uav_mdp_nav/core/common/angles.h"
#include "uav_mdp_nav/core/localization/ekf.h"
#include "uav_mdp_nav/core/localization/localization_flight.h"
#include "uav_mdp_nav/core/localization/marker_map.h"
#include "uav_mdp_nav/core/common/random.h"
#include "paper_room.h"

namespace
{
using namespace uav_mdp_nav::core;

const double kNan = std::numeric_limits<double>::quiet_NaN();

/// Chi-square quantile by the Wilson-Hilferty approximation (accurate to <1% for k >= 30).
double chiSquareQuantile(double dof, double standard_normal_quantile)
{
  const double a = 2.0 / (9.0 * dof);
  return dof * std::pow(1.0 - a + standard_normal_quantile * std::sqrt(a), 3);
}

/// eq. 3 with explicit noise, to differentiate numerically.
Eigen::Vector3d eq3(const Eigen::Vector3d& x, const Velocity2D& u, const Eigen::Vector2d& n, double dt)
{
  const double distance = u.linear * dt + n(0) * std::sqrt(dt);
  return {x(0) + distance * std::cos(x(2)), x(1) + distance * std::sin(x(2)),
          x(2) + u.angular * dt + n(1) * std::sqrt(dt)};
}

/// Observations of eq. 5-6 of every marker within 4 m in a 62-degree field of view.
std::vector<MarkerObservation> observe(const Pose2D& truth, const MarkerMap& map, const ObservationNoiseParams& noise,
                                       RandomSource& rng)
{
  std::vector<MarkerObservation> out;
  for (const MarkerPose& m : map.markers())
  {
    const Eigen::Vector2d z = observation::predict(truth, {m.x, m.y});
    const double incidence = observation::incidenceAngle(m.x, m.y, m.yaw, truth.x, truth.y);
    if (z(0) > 4.0 || std::abs(z(1)) > 0.54 || incidence > 1.39)
    {
      continue;
    }
    MarkerObservation o;
    o.id = m.id;
    o.incidence_rad = incidence;
    o.covariance = observation::noiseCovariance(noise, z(0), incidence);
    o.range_m = z(0) + rng.standardNormal() * std::sqrt(o.covariance(0, 0));
    o.bearing_rad = wrapAngle(z(1) + rng.standardNormal() * std::sqrt(o.covariance(1, 1)));
    out.push_back(o);
  }
  return out;
}

/// Marker id seen exactly from truth, with eq. 6's default R for a head-on view.
MarkerObservation noiselessObservation(int id, const Pose2D& truth, const Eigen::Vector2d& marker)
{
  const Eigen::Vector2d z = observation::predict(truth, marker);
  MarkerObservation o;
  o.id = id;
  o.range_m = z(0);
  o.bearing_rad = z(1);
  o.covariance = observation::noiseCovariance(ObservationNoiseParams{}, z(0), 0.0);
  return o;
}

double nees(const EkfLocalizer& ekf, const Pose2D& truth)
{
  const Eigen::Vector3d e(ekf.mean()(0) - truth.x, ekf.mean()(1) - truth.y, wrapAngle(ekf.mean()(2) - truth.theta));
  return e.dot(ekf.covariance().ldlt().solve(e));
}

/// A slow loop in the middle of the room: V = 0.3 m/s, w alternating.
Velocity2D loopCommand(double time_s)
{
  return {0.3, 0.3 * std::sin(0.2 * time_s)};
}
}  // namespace

TEST(Ekf, PredictionUsesNonlinearModelAndCorrectedJacobians)
{
  EkfParams params;
  EkfLocalizer ekf(params);
  Eigen::Matrix3d sigma;
  sigma << 0.04, 0.01, 0.002, 0.01, 0.09, -0.003, 0.002, -0.003, 0.02;
  const Pose2D start{1.0, 2.0, 2.5};
  ASSERT_EQ(ekf.initialize(start, sigma), "");
  const Velocity2D u{0.35, -0.4};
  const double dt = 0.1;
  ASSERT_EQ(ekf.predict(u, dt), "");

  // Numeric A and G of eq. 3 by central differences.
  const Eigen::Vector3d x0(start.x, start.y, start.theta);
  Eigen::Matrix3d a;
  Eigen::Matrix<double, 3, 2> g;
  constexpr double kStep = 1e-6;
  for (int j = 0; j < 3; ++j)
  {
    Eigen::Vector3d step = Eigen::Vector3d::Zero();
    step(j) = kStep;
    a.col(j) =
        (eq3(x0 + step, u, Eigen::Vector2d::Zero(), dt) - eq3(x0 - step, u, Eigen::Vector2d::Zero(), dt)) / (2 * kStep);
  }
  for (int j = 0; j < 2; ++j)
  {
    Eigen::Vector2d step = Eigen::Vector2d::Zero();
    step(j) = kStep;
    g.col(j) = (eq3(x0, u, step, dt) - eq3(x0, u, -step, dt)) / (2 * kStep);
  }
  EXPECT_LT((a - unicycle::stateJacobian(start, u, dt)).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((g - unicycle::noiseJacobian(start, dt)).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT(a(0, 2), 0.0) << "dx'/dtheta = -V dt sin(theta) < 0 at theta = 2.5 (the paper drops the sign)";

  const Eigen::Matrix3d expected =
      a * sigma * a.transpose() + g * unicycle::noiseCovariance(params.motion_noise, u) * g.transpose();  // eq. 14
  EXPECT_LT((ekf.covariance() - expected).cwiseAbs().maxCoeff(), 1e-10);
  const Pose2D mean = unicycle::propagate(start, u, dt);  // eq. 3, f(mu, u, 0)
  EXPECT_DOUBLE_EQ(ekf.pose().x, mean.x);
  EXPECT_DOUBLE_EQ(ekf.pose().y, mean.y);
  EXPECT_DOUBLE_EQ(ekf.pose().theta, mean.theta);
}

TEST(Ekf, CorrectionIsJosephFormAndSymmetric)
{
  EkfLocalizer ekf(EkfParams{});
  ASSERT_EQ(ekf.initialize({1.0, 1.0, 0.2}, Eigen::Vector3d(0.04, 0.04, 0.01).asDiagonal()), "");
  const Eigen::Vector2d landmark(3.0, 1.5);
  MarkerObservation o;
  o.id = 1;
  const Eigen::Vector2d z = observation::predict({1.05, 0.97, 0.18}, landmark);
  o.range_m = z(0);
  o.bearing_rad = z(1);
  o.covariance = Eigen::Vector2d(0.02 * 0.02, 0.01 * 0.01).asDiagonal();
  const Eigen::Matrix3d prior = ekf.covariance();
  const Eigen::Matrix<double, 2, 3> h = observation::jacobian(ekf.pose(), landmark);
  const CorrectionResult result = ekf.correct(o, landmark);
  ASSERT_EQ(result.status, CorrectionStatus::Accepted) << result.reason;
  const Eigen::Matrix2d s = h * prior * h.transpose() + o.covariance;
  const Eigen::Matrix<double, 3, 2> k = prior * h.transpose() * s.inverse();       // eq. 17
  const Eigen::Matrix3d expected = (Eigen::Matrix3d::Identity() - k * h) * prior;  // eq. 16 (equal in exact math)
  EXPECT_LT((ekf.covariance() - expected).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(ekf.covariance(), ekf.covariance().transpose());
  EXPECT_LT(ekf.covariance().trace(), prior.trace());
}

// With a camera off base_link the filter predicts z from the camera's pose and corrects through H times d camera /
// d pose: an observation taken from the mounted camera at the true pose pulls the estimate to the truth, and the
// same observation read as if the camera sat at base_link pulls it elsewhere.
TEST(Ekf, CorrectionObservesFromTheCameraMount)
{
  const Pose2D truth{1.0, 1.0, 0.3};
  const Pose2D mount{0.25, -0.1, 0.5};
  const std::vector<Eigen::Vector2d> landmarks = {{3.0, 2.5}, {2.5, 3.5}, {3.5, 1.0}};
  auto runFilter = [&](const Pose2D& camera_in_base)
  {
    EkfParams params;
    params.camera_in_base = camera_in_base;
    params.gate_chi2 = 1e9;  // this test is about where the corrections pull, not about the gate
    EkfLocalizer ekf(params);
    EXPECT_EQ(ekf.initialize({1.1, 0.9, 0.35}, Eigen::Vector3d(0.04, 0.04, 0.01).asDiagonal()), "");
    for (int round = 0; round < 20; ++round)
    {
      for (std::size_t i = 0; i < landmarks.size(); ++i)
      {
        MarkerObservation o;
        o.id = static_cast<int>(i);
        const Eigen::Vector2d z = observation::predict(observation::cameraPose(truth, mount), landmarks[i]);
        o.range_m = z(0);
        o.bearing_rad = z(1);
        o.covariance = Eigen::Vector2d(0.01 * 0.01, 0.005 * 0.005).asDiagonal();
        const CorrectionResult result = ekf.correct(o, landmarks[i]);
        EXPECT_EQ(result.status, CorrectionStatus::Accepted) << result.reason;
      }
    }
    return ekf.pose();
  };
  const Pose2D mounted = runFilter(mount);
  EXPECT_NEAR(mounted.x, truth.x, 1e-3);
  EXPECT_NEAR(mounted.y, truth.y, 1e-3);
  EXPECT_NEAR(mounted.theta, truth.theta, 1e-3);
  const Pose2D at_base = runFilter({});
  EXPECT_GT(std::hypot(at_base.x - truth.x, at_base.y - truth.y) + std::abs(wrapAngle(at_base.theta - truth.theta)),
            0.2);
  EkfParams bad;
  bad.camera_in_base.y = std::nan("");
  EXPECT_NE(bad.validate().find("camera_in_base"), std::string::npos) << bad.validate();
}

// correct() is written for speed (closed-form 2x2 inverse, Sigma H^T shared by S and K); it must give what the
// textbook formulation of eqs. 15-17 gives, on seeded random priors, markers and noisy observations.
TEST(Ekf, FastCorrectionMatchesTheTextbookFormulation)
{
  RandomSource rng(99);
  int accepted = 0, gated = 0;
  for (int trial = 0; trial < 500; ++trial)
  {
    const Pose2D prior_pose{4.0 * rng.uniform01(), 6.0 * rng.uniform01(), M_PI * (2.0 * rng.uniform01() - 1.0)};
    Eigen::Matrix3d spread;
    for (int i = 0; i < 9; ++i)
    {
      spread(i) = 0.1 * (2.0 * rng.uniform01() - 1.0);
    }
    const Eigen::Matrix3d prior_covariance = spread * spread.transpose() + Eigen::Matrix3d::Identity() * 1e-4;
    EkfLocalizer ekf(EkfParams{});
    ASSERT_EQ(ekf.initialize(prior_pose, prior_covariance), "");
    const double range = 0.5 + 3.5 * rng.uniform01();
    const double direction = M_PI * (2.0 * rng.uniform01() - 1.0);
    const Eigen::Vector2d landmark(prior_pose.x + range * std::cos(direction),
                                   prior_pose.y + range * std::sin(direction));
    MarkerObservation o;
    o.id = trial;
    o.covariance = observation::noiseCovariance(ObservationNoiseParams{}, range, rng.uniform01());
    o.covariance(0, 1) = o.covariance(1, 0) = 0.3 * std::sqrt(o.covariance(0, 0) * o.covariance(1, 1));
    const Eigen::Vector2d truth = observation::predict(prior_pose, landmark);
    o.range_m = std::max(0.05, truth(0) + 0.2 * rng.standardNormal());
    o.bearing_rad = wrapAngle(truth(1) + 0.1 * rng.standardNormal());

    // Textbook: dynamic sizes, explicit inverse, the standard covariance update (equal to Joseph's in exact math).
    const Eigen::MatrixXd h = observation::jacobian(prior_pose, landmark);
    const Eigen::MatrixXd sigma = prior_covariance;
    const Eigen::MatrixXd s = h * sigma * h.transpose() + Eigen::MatrixXd(o.covariance);
    const Eigen::VectorXd innovation =
        (Eigen::VectorXd(2) << o.range_m - truth(0), wrapAngle(o.bearing_rad - truth(1))).finished();
    const double mahalanobis_sq = innovation.dot(s.inverse() * innovation);
    const Eigen::MatrixXd k = sigma * h.transpose() * s.inverse();
    Eigen::VectorXd mean = Eigen::Vector3d(prior_pose.x, prior_pose.y, prior_pose.theta) + k * innovation;
    mean(2) = wrapAngle(mean(2));
    const Eigen::MatrixXd covariance = (Eigen::MatrixXd::Identity(3, 3) - k * h) * sigma;

    const CorrectionResult result = ekf.correct(o, landmark);
    EXPECT_NEAR(result.mahalanobis_sq, mahalanobis_sq, 1e-9 * std::max(1.0, mahalanobis_sq));
    if (mahalanobis_sq > EkfParams{}.gate_chi2 * (1.0 + 1e-9))
    {
      EXPECT_EQ(result.status, CorrectionStatus::Gated);
      EXPECT_EQ(ekf.covariance(), prior_covariance);
      ++gated;
      continue;
    }
    if (mahalanobis_sq < EkfParams{}.gate_chi2 * (1.0 - 1e-9))
    {
      ASSERT_EQ(result.status, CorrectionStatus::Accepted) << result.reason;
      EXPECT_TRUE(result.reason.empty());
      EXPECT_LT((ekf.mean() - mean).cwiseAbs().maxCoeff(), 1e-12) << "trial " << trial;
      EXPECT_LT((ekf.covariance() - covariance).cwiseAbs().maxCoeff(), 1e-12 * sigma.norm()) << "trial " << trial;
      EXPECT_EQ(ekf.covariance(), ekf.covariance().transpose());
      ++accepted;
    }
  }
  EXPECT_GT(accepted, 100);  // both paths are exercised
  EXPECT_GT(gated, 20);
}

TEST(Ekf, ObservationCovarianceMustBeSymmetricPositiveDefinite)
{
  EkfLocalizer ekf(EkfParams{});
  ASSERT_EQ(ekf.initialize({1.0, 1.0, 0.0}, Eigen::Matrix3d::Identity() * 0.01), "");
  MarkerObservation o;
  o.id = 3;
  o.range_m = 2.0;
  o.bearing_rad = 0.0;
  const Eigen::Vector2d landmark(3.0, 1.0);
  for (const Eigen::Matrix2d& bad : {(Eigen::Matrix2d() << 0.01, 0.002, 0.0, 0.01).finished(),  // asymmetric
                                     (Eigen::Matrix2d() << 0.01, 0.02, 0.02, 0.01).finished(),  // indefinite
                                     (Eigen::Matrix2d() << -0.01, 0.0, 0.0, 0.01).finished(),   // negative
                                     (Eigen::Matrix2d() << 0.0, 0.0, 0.0, 0.0).finished()})     // singular
  {
    o.covariance = bad;
    const CorrectionResult result = ekf.correct(o, landmark);
    EXPECT_EQ(result.status, CorrectionStatus::Rejected) << bad;
    EXPECT_NE(result.reason.find("'covariance'"), std::string::npos) << result.reason;
  }
  o.covariance = (Eigen::Matrix2d() << 0.01, 0.001, 0.001 * (1.0 + 1e-12), 0.01).finished();  // rounding only
  EXPECT_EQ(ekf.correct(o, landmark).status, CorrectionStatus::Accepted);
  EXPECT_TRUE(ekf.mean().allFinite());
}

TEST(Ekf, InnovationAngleIsWrapped)
{
  // Marker straight behind: predicted bearing near +pi, measured near -pi; the innovation is small, not 2 pi.
  EkfLocalizer ekf(EkfParams{});
  ASSERT_EQ(ekf.initialize({0.0, 0.0, 0.0}, Eigen::Vector3d(0.01, 0.01, 0.01).asDiagonal()), "");
  MarkerObservation o;
  o.range_m = 2.0;
  o.bearing_rad = -M_PI + 0.001;
  o.covariance = Eigen::Vector2d(0.01, 0.0004).asDiagonal();
  const CorrectionResult result = ekf.correct(o, {-2.0, 0.001});
  EXPECT_EQ(result.status, CorrectionStatus::Accepted) << result.reason;
  EXPECT_LT(result.mahalanobis_sq, 1.0);
}

TEST(Ekf, NeesInsideChiSquareBandOverSeededRunsWithEq5And6Observations)
{
  const MarkerMap& map = *uav_mdp_nav::test::paperRoom().markers;
  EkfParams params;
  ObservationNoiseParams observation_noise;
  const NoisyUnicycle truth_model(params.motion_noise);  // the truth flies the model the EKF assumes
  constexpr int kRuns = 60;
  constexpr double kDt = 0.05;
  const std::vector<double> checkpoints_s = {5.0, 10.0, 20.0, 30.0};
  std::vector<double> nees_sum(checkpoints_s.size(), 0.0);
  const Eigen::Matrix3d initial_cov = Eigen::Vector3d(0.05 * 0.05, 0.05 * 0.05, 0.03 * 0.03).asDiagonal();
  for (int run = 0; run < kRuns; ++run)
  {
    RandomSource rng(RandomSource::streamSeed(2024, run));
    // The initial estimate error is drawn from the initial covariance, so NEES is chi-square from the start.
    const Pose2D estimate{2.0, 1.0, 0.5};
    const Eigen::Vector3d offset =
        initial_cov.llt().matrixL() * Eigen::Vector3d(rng.standardNormal(), rng.standardNormal(), rng.standardNormal());
    Pose2D truth{estimate.x + offset(0), estimate.y + offset(1), estimate.theta + offset(2)};
    EkfLocalizer ekf(params);
    ASSERT_EQ(ekf.initialize(estimate, initial_cov), "");
    std::size_t next = 0;
    for (int step = 1; next < checkpoints_s.size(); ++step)
    {
      const double time_s = step * kDt;
      const Velocity2D command = loopCommand(time_s);
      truth = truth_model.step(truth, command, kDt, rng);
      ASSERT_EQ(ekf.predict(command, kDt), "");
      if (step % 2 == 0)
      {
        for (const MarkerObservation& o : observe(truth, map, observation_noise, rng))
        {
          const MarkerPose* m = map.find(o.id);
          ekf.correct(o, {m->x, m->y});
        }
      }
      if (std::abs(time_s - checkpoints_s[next]) < 1e-9)
      {
        nees_sum[next++] += nees(ekf, truth);
      }
    }
  }
  // Mean NEES of kRuns runs: kRuns * mean ~ chi-square(3 kRuns); 95% two-sided band.
  const double low = chiSquareQuantile(3.0 * kRuns, -1.959964) / kRuns;
  const double high = chiSquareQuantile(3.0 * kRuns, 1.959964) / kRuns;
  for (std::size_t i = 0; i < checkpoints_s.size(); ++i)
  {
    const double mean = nees_sum[i] / kRuns;
    EXPECT_GT(mean, low) << "t = " << checkpoints_s[i] << " s";
    EXPECT_LT(mean, high) << "t = " << checkpoints_s[i] << " s";
  }
}

TEST(Ekf, TenSecondsBlindThenMarkersReturn)
{
  const MarkerMap& map = *uav_mdp_nav::test::paperRoom().markers;
  EkfParams params;
  const ObservationNoiseParams observation_noise;
  const NoisyUnicycle truth_model(params.motion_noise);
  RandomSource rng(99);
  Pose2D truth{3.0, 4.0, 0.0};
  EkfLocalizer ekf(params);
  ASSERT_EQ(ekf.initialize(truth, Eigen::Vector3d(1e-4, 1e-4, 1e-4).asDiagonal()), "");
  constexpr double kDt = 0.05;
  int step = 0;
  double previous_trace = ekf.covariance().trace();
  double previous_det = ekf.covariance().determinant();
  for (; step < 200; ++step)  // 10 s without any marker
  {
    const Velocity2D command = loopCommand(step * kDt);
    truth = truth_model.step(truth, command, kDt, rng);
    ASSERT_EQ(ekf.predict(command, kDt), "");
    ASSERT_TRUE(ekf.covariance().allFinite());
    ASSERT_TRUE(ekf.mean().allFinite());
    EXPECT_GT(ekf.covariance().trace(), previous_trace) << "step " << step;
    EXPECT_GT(ekf.covariance().determinant(), previous_det) << "step " << step;
    previous_trace = ekf.covariance().trace();
    previous_det = ekf.covariance().determinant();
  }
  const double blind_trace = ekf.covariance().trace();
  EXPECT_GT(blind_trace, 100 * 3e-4);

  // Markers return: within 2 s the error is inside the 3-sigma bound and the covariance has shrunk.
  bool inside = false;
  for (int k = 0; k < 40; ++k, ++step)
  {
    const Velocity2D command = loopCommand(step * kDt);
    truth = truth_model.step(truth, command, kDt, rng);
    ekf.predict(command, kDt);
    for (const MarkerObservation& o : observe(truth, map, observation_noise, rng))
    {
      const MarkerPose* m = map.find(o.id);
      ekf.correct(o, {m->x, m->y});
    }
  }
  const Eigen::Matrix3d& sigma = ekf.covariance();
  inside = std::abs(ekf.mean()(0) - truth.x) < 3 * std::sqrt(sigma(0, 0)) &&
           std::abs(ekf.mean()(1) - truth.y) < 3 * std::sqrt(sigma(1, 1)) &&
           std::abs(wrapAngle(ekf.mean()(2) - truth.theta)) < 3 * std::sqrt(sigma(2, 2));
  EXPECT_TRUE(inside) << "error " << (ekf.mean() - Eigen::Vector3d(truth.x, truth.y, truth.theta)).transpose()
                      << " sigma " << sigma.diagonal().cwiseSqrt().transpose();
  EXPECT_LT(sigma.trace(), blind_trace / 10);
}

TEST(Ekf, MarkerReportedAtWrongPlaceIsGatedOut)
{
  EkfLocalizer ekf(EkfParams{});
  const Pose2D truth{2.0, 3.0, 0.0};
  ASSERT_EQ(ekf.initialize(truth, Eigen::Vector3d(0.05 * 0.05, 0.05 * 0.05, 0.02 * 0.02).asDiagonal()), "");
  const Eigen::Vector2d real_marker(5.0, 3.3);
  const MarkerObservation o = noiselessObservation(4, truth, real_marker);
  for (const Eigen::Vector2d& bias : {Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(0.0, 1.0), Eigen::Vector2d(-0.7, 0.7)})
  {
    const CorrectionResult result = ekf.correct(o, real_marker + bias);  // the map puts it 1 m away
    EXPECT_EQ(result.status, CorrectionStatus::Gated) << bias.transpose();
    EXPECT_GT(result.mahalanobis_sq, 9.21);
    EXPECT_NE(result.reason.find("marker 4"), std::string::npos);
  }
  EXPECT_DOUBLE_EQ(ekf.pose().x, truth.x);  // untouched
  EXPECT_EQ(ekf.correct(o, real_marker).status, CorrectionStatus::Accepted);
}

// Markers seen at the right place from a pose the filter is sure it is not at: every correction is gated. After
// relocalize_after_gated of them from two markers the covariance is inflated until the observations are accepted
// and the estimate returns towards the truth; with re-localization off it stays locked out.
TEST(Ekf, RelocalizesWhenEveryMarkerStaysGated)
{
  const MarkerMap map("DICT_4X4_50",
                      {{1, 4.0, 2.5, M_PI, 0.2, {}}, {2, 4.0, 3.5, M_PI, 0.2, {}}, {3, 4.5, 3.0, M_PI, 0.2, {}}});
  const Pose2D truth{2.0, 3.0, 0.0};
  const Eigen::Matrix3d tight = Eigen::Vector3d(0.02 * 0.02, 0.02 * 0.02, 0.01 * 0.01).asDiagonal();
  for (int after : {0, 10})
  {
    EkfParams params;
    params.relocalize_after_gated = after;
    EkfLocalizer ekf(params);
    ASSERT_EQ(ekf.initialize({2.0, 3.6, 0.0}, tight), "");  // 0.6 m off, 2 cm sure
    RandomSource rng(3);
    long accepted = 0;
    for (int frame = 0; frame < 100; ++frame)
    {
      for (const MarkerObservation& o : observe(truth, map, ObservationNoiseParams{}, rng))
      {
        const MarkerPose* m = map.find(o.id);
        accepted += ekf.correct(o, {m->x, m->y}).status == CorrectionStatus::Accepted;
      }
    }
    if (after == 0)
    {
      EXPECT_EQ(accepted, 0);
      EXPECT_EQ(ekf.relocalizations(), 0);
      EXPECT_NEAR(ekf.pose().y, 3.6, 1e-12);
    }
    else
    {
      EXPECT_GT(ekf.relocalizations(), 0);
      EXPECT_GT(accepted, 100);
      // Pulled back from 0.6 m to within a quarter of that (a static view of one wall: y and theta stay coupled).
      EXPECT_NEAR(ekf.pose().x, truth.x, 0.05);
      EXPECT_NEAR(ekf.pose().y, truth.y, 0.15);
    }
  }
}

// Without the gated corrections' messages (the rollouts' setting) the filter is the same bit for bit, through the
// gated streak and the re-localization it triggers; only the reasons are left empty.
TEST(Ekf, GatedReasonsOffChangesNothingButTheMessage)
{
  const MarkerMap map("DICT_4X4_50",
                      {{1, 4.0, 2.5, M_PI, 0.2, {}}, {2, 4.0, 3.5, M_PI, 0.2, {}}, {3, 4.5, 3.0, M_PI, 0.2, {}}});
  const Pose2D truth{2.0, 3.0, 0.0};
  const Eigen::Matrix3d tight = Eigen::Vector3d(0.02 * 0.02, 0.02 * 0.02, 0.01 * 0.01).asDiagonal();
  EkfParams params;
  params.relocalize_after_gated = 10;
  EkfLocalizer worded(params), silent(params);
  silent.setGatedReasons(false);
  ASSERT_EQ(worded.initialize({2.0, 3.6, 0.0}, tight), "");
  ASSERT_EQ(silent.initialize({2.0, 3.6, 0.0}, tight), "");
  RandomSource rng(3);
  long gated = 0;
  for (int frame = 0; frame < 100; ++frame)
  {
    for (const MarkerObservation& o : observe(truth, map, ObservationNoiseParams{}, rng))
    {
      const MarkerPose* m = map.find(o.id);
      const CorrectionResult a = worded.correct(o, {m->x, m->y});
      const CorrectionResult b = silent.correct(o, {m->x, m->y});
      ASSERT_EQ(a.status, b.status);
      EXPECT_EQ(a.mahalanobis_sq, b.mahalanobis_sq);
      if (a.status == CorrectionStatus::Gated)
      {
        ++gated;
        EXPECT_NE(a.reason.find("gated out"), std::string::npos);
        EXPECT_EQ(b.reason, "");
      }
    }
  }
  EXPECT_GT(gated, 10);
  EXPECT_GT(worded.relocalizations(), 0);
  EXPECT_EQ(worded.relocalizations(), silent.relocalizations());
  EXPECT_EQ(worded.mean(), silent.mean());
  EXPECT_EQ(worded.covariance(), silent.covariance());
}

// One marker reported at the wrong place, again and again, with nothing else in view: the gate keeps refusing it and
// re-localization (which needs two distinct markers) never opens the covariance to it.
TEST(Ekf, OneWrongMarkerCannotTriggerRelocalization)
{
  EkfLocalizer ekf(EkfParams{});
  const Pose2D truth{2.0, 3.0, 0.0};
  const Eigen::Matrix3d initial = Eigen::Vector3d(0.05 * 0.05, 0.05 * 0.05, 0.02 * 0.02).asDiagonal();
  ASSERT_EQ(ekf.initialize(truth, initial), "");
  const Eigen::Vector2d real_marker(5.0, 3.3);
  const MarkerObservation o = noiselessObservation(4, truth, real_marker);
  for (int frame = 0; frame < 200; ++frame)
  {
    EXPECT_EQ(ekf.correct(o, real_marker + Eigen::Vector2d(1.0, 0.0)).status, CorrectionStatus::Gated);
  }
  EXPECT_EQ(ekf.relocalizations(), 0);
  EXPECT_TRUE(ekf.covariance().isApprox(initial));
  EXPECT_DOUBLE_EQ(ekf.pose().x, truth.x);
}

TEST(Ekf, BadInputIsRejectedWithAReason)
{
  EkfLocalizer ekf(EkfParams{});
  MarkerObservation o;
  o.range_m = 1.0;
  EXPECT_EQ(ekf.correct(o, {1.0, 0.0}).status, CorrectionStatus::Rejected);  // not initialized
  EXPECT_NE(ekf.predict({0.1, 0.0}, 0.1).find("not initialized"), std::string::npos);
  EXPECT_NE(ekf.initialize({kNan, 0.0, 0.0}, Eigen::Matrix3d::Identity()).find("pose"), std::string::npos);
  Eigen::Matrix3d not_pd = Eigen::Matrix3d::Identity();
  not_pd(2, 2) = -1.0;
  EXPECT_NE(ekf.initialize({0.0, 0.0, 0.0}, not_pd).find("covariance"), std::string::npos);
  EXPECT_FALSE(ekf.initialized());
  ASSERT_EQ(ekf.initialize({0.0, 0.0, 0.0}, Eigen::Matrix3d::Identity() * 0.01), "");
  const Eigen::Vector3d mean = ekf.mean();
  const Eigen::Matrix3d cov = ekf.covariance();

  EXPECT_NE(ekf.predict({kNan, 0.0}, 0.1).find("velocity"), std::string::npos);
  EXPECT_NE(ekf.predict({0.1, std::numeric_limits<double>::infinity()}, 0.1).find("velocity"), std::string::npos);
  EXPECT_NE(ekf.predict({0.1, 0.0}, kNan).find("dt"), std::string::npos);
  EXPECT_NE(ekf.predict({0.1, 0.0}, -0.1).find("dt"), std::string::npos);

  o.id = 12;
  o.covariance = Eigen::Matrix2d::Identity() * 0.01;
  o.range_m = kNan;
  CorrectionResult r = ekf.correct(o, {1.0, 0.0});
  EXPECT_EQ(r.status, CorrectionStatus::Rejected);
  EXPECT_NE(r.reason.find("range_m"), std::string::npos);
  EXPECT_NE(r.reason.find("marker 12"), std::string::npos);
  o.range_m = 1.0;
  o.bearing_rad = kNan;
  EXPECT_NE(ekf.correct(o, {1.0, 0.0}).reason.find("bearing_rad"), std::string::npos);
  o.bearing_rad = 0.0;
  o.covariance(1, 1) = kNan;
  EXPECT_NE(ekf.correct(o, {1.0, 0.0}).reason.find("covariance"), std::string::npos);
  o.covariance = Eigen::Matrix2d::Identity() * 0.01;
  EXPECT_NE(ekf.correct(o, {kNan, 0.0}).reason.find("landmark"), std::string::npos);
  o.range_m = -1.0;
  EXPECT_NE(ekf.correct(o, {1.0, 0.0}).reason.find("range_m"), std::string::npos);
  EXPECT_EQ(ekf.mean(), mean);
  EXPECT_EQ(ekf.covariance(), cov);

  EkfParams bad;
  bad.gate_chi2 = -1.0;
  EXPECT_NE(bad.validate().find("gate_chi2"), std::string::npos);
}

TEST(LocalizationFlight, ScriptedFlightInPaperRoomWithRenderedDetector)
{
  const MarkerMap& map = *uav_mdp_nav::test::paperRoom().markers;
  LocalizationFlightConfig config;
  config.simulator.initial_pose = {0.0, 0.0, 0.0};
  config.waypoints = {{4.0, 0.0, 1.57}, {4.0, 6.0, 3.14}, {0.0, 6.0, -1.57}, {0.0, 0.0, 0.0}};
  config.renderer.blur_sigma_px = 0.5;
  config.renderer.pixel_noise_std = 2.0;
  const LocalizationFlightStats stats = runLocalizationFlight(config, map, 5);
  EXPECT_EQ(stats.waypoints_reached, 4);
  EXPECT_GT(stats.frames, 300);
  EXPECT_LT(stats.rmsePosition(), 0.10);
  EXPECT_LT(stats.rmseHeading(), 0.05);
  EXPECT_GT(stats.detectionRate(), 0.8);
  EXPECT_GT(stats.corrections_accepted, 500);
  EXPECT_TRUE(stats.unknown_ids.empty());
}

TEST(LocalizationFlight, ObservesFromTheCameraMount)
{
  // A camera 0.25 m ahead, 0.1 m left, its axis turned 0.3 rad: the flight observes from there and the EKF corrects
  // through the same mount, so the belief stays on the truth (observations taken at base_link would be 0.3 rad off
  // in bearing and gated or pull the belief away).
  const MarkerMap& map = *uav_mdp_nav::test::paperRoom().markers;
  LocalizationFlightConfig config;
  config.simulator.initial_pose = {0.0, 0.0, 0.0};
  config.waypoints = {{4.0, 0.0, 1.57}, {4.0, 6.0, 3.14}, {0.0, 6.0, -1.57}, {0.0, 0.0, 0.0}};
  config.ideal_observations = true;
  config.ekf.camera_in_base = {0.25, 0.1, 0.3};
  const LocalizationFlightStats stats = runLocalizationFlight(config, map, 5);
  EXPECT_EQ(stats.waypoints_reached, 4);
  EXPECT_LT(stats.rmsePosition(), 0.10);
  EXPECT_LT(stats.rmseHeading(), 0.05);
  EXPECT_GT(stats.positionWithin3SigmaShare(), 0.9);
  EXPECT_GT(stats.corrections_accepted, 500);
}
