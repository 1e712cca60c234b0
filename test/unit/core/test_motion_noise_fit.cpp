// The motion-noise fit (learning/motion_noise_fit.h) gives back the noise a core-simulator flight was flown at, from
// the true poses and from the odometry's readings, within its 95 % intervals, and excludes a clearly different one.
#include <cmath>

#include <gtest/gtest.h>

#include "noise_flight.h"
#include "uav_mdp_nav/core/learning/motion_noise_fit.h"

namespace uav_mdp_nav
{
namespace core
{
namespace
{
void expectRecovers(const NoiseChannelFit& fit, double eta, double sigma, const char* what)
{
  SCOPED_TRACE(what);
  EXPECT_TRUE(fit.converged);
  EXPECT_LE(fit.eta_ci95_low, eta);
  EXPECT_GE(fit.eta_ci95_high, eta);
  EXPECT_LE(fit.sigma_ci95_low, sigma);
  EXPECT_GE(fit.sigma_ci95_high, sigma);
  // The intervals are tight enough to tell a noise half or twice as large apart.
  EXPECT_TRUE(2.0 * eta > fit.eta_ci95_high && 0.5 * eta < fit.eta_ci95_low)
      << fit.eta_ci95_low << " " << fit.eta_ci95_high;
  EXPECT_TRUE(2.0 * sigma > fit.sigma_ci95_high && 0.5 * sigma < fit.sigma_ci95_low)
      << fit.sigma_ci95_low << " " << fit.sigma_ci95_high;
}

TEST(MotionNoiseFit, RecoversTheNoiseFromTruth)
{
  for (const MotionNoiseParams& noise : {MotionNoiseParams{}, test::highMotionNoise()})
  {
    test::NoiseFlightSettings settings;
    settings.noise = noise;
    const test::NoiseFlight flight = test::flyNoiseFlight(settings);
    const MotionNoiseFit fit = fitMotionNoise(truthResiduals(flight.truth, 0.1));
    expectRecovers(fit.linear, noise.eta_v, noise.sigma_v, "V from truth");
    expectRecovers(fit.angular, noise.eta_w, noise.sigma_w, "w from truth");
  }
}

TEST(MotionNoiseFit, RecoversTheNoiseFromOdometry)
{
  for (const MotionNoiseParams& noise : {MotionNoiseParams{}, test::highMotionNoise()})
  {
    test::NoiseFlightSettings settings;
    settings.noise = noise;
    settings.duration_s = 900.0;
    const test::NoiseFlight flight = test::flyNoiseFlight(settings);
    const SimulatorParams sim;
    const ReadingNoise reading{sim.reading_noise_linear_mps, sim.reading_noise_angular_radps};
    const MotionNoiseFit fit =
        fitMotionNoise(odometryResiduals(flight.odometry, flight.commands, sim.command_timeout_s, reading, 0.5));
    expectRecovers(fit.linear, noise.eta_v, noise.sigma_v, "V from odometry");
    expectRecovers(fit.angular, noise.eta_w, noise.sigma_w, "w from odometry");
  }
}

TEST(MotionNoiseFit, IgnoringTheReadingNoiseOverstatesSigma)
{
  test::NoiseFlightSettings settings;
  settings.duration_s = 900.0;
  const test::NoiseFlight flight = test::flyNoiseFlight(settings);
  const SimulatorParams sim;
  const MotionNoiseFit fit =
      fitMotionNoise(odometryResiduals(flight.odometry, flight.commands, sim.command_timeout_s, {}, 0.5));
  EXPECT_GT(fit.linear.sigma_ci95_low, settings.noise.sigma_v);
  EXPECT_GT(fit.angular.sigma_ci95_low, settings.noise.sigma_w);
}

TEST(MotionNoiseFit, ConstantStdHasAClosedForm)
{
  // With a0 = 1 and no |u| the MLE of sigma^2 is the mean square residual.
  std::vector<NoiseResidual> residuals;
  double sum = 0.0;
  for (int i = 0; i < 200; ++i)
  {
    const double r = std::sin(0.37 * i) * 0.05;
    residuals.push_back({r, 0.0, 0.0, 1.0, 0.0});
    sum += r * r;
  }
  const NoiseChannelFit fit = fitNoiseChannel(residuals);
  EXPECT_NEAR(fit.sigma, std::sqrt(sum / 200), 1e-7);
  EXPECT_NEAR(fit.sigma_std_error, fit.sigma / std::sqrt(2.0 * 200), 1e-6);  // 1 / sqrt(2n / sigma^2)
}

TEST(MotionNoiseFit, CommandsTimeOutInTheOdometryIntegrals)
{
  // A command of 1 m/s at t = 0 with a 0.5 s timeout: the reading over [0, 1) averages 0.5 m/s.
  const std::vector<OdometryReading> readings = {{0.0, {}}, {1.0, {0.5, 0.0}}};
  const std::vector<CommandRecord> commands = {{0.0, {1.0, 0.0}}};
  const ChannelResiduals r = odometryResiduals(readings, commands, 0.5, {0.01, 0.0}, 2.0);
  ASSERT_EQ(r.linear.size(), 1u);
  EXPECT_NEAR(r.linear[0].residual, 0.0, 1e-12);
  EXPECT_NEAR(r.linear[0].a2, 0.5, 1e-12);  // integral of V^2 over 0.5 s, over T^2 = 1
  EXPECT_NEAR(r.linear[0].a0, 1.0, 1e-12);
  EXPECT_NEAR(r.linear[0].extra_variance, 1e-4, 1e-15);
}

TEST(MotionNoiseFit, TooFewResidualsAreAnError)
{
  EXPECT_THROW(fitNoiseChannel({{0.1, 0.0, 0.0, 1.0, 0.0}}), std::invalid_argument);
}

}  // namespace
}  // namespace core
}  // namespace uav_mdp_nav
