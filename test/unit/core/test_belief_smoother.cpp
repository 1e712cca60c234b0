// The belief smoother (learning/belief_smoother.h): forward EKF over the odometry's readings and marker corrections,
// backward RTS pass. Without markers its increments are the readings' (the odometry fit exactly); with them the fit
// from the smoothed belief gives back the flown noise within its intervals, tighter than the odometry's.
#include <cmath>

#include <gtest/gtest.h>

#include "noise_flight.h"
#include "uav_mdp_nav/core/learning/belief_smoother.h"

namespace uav_mdp_nav
{
namespace core
{
namespace
{
MotionNoiseParams fittedNoise(const MotionNoiseFit& fit)
{
  MotionNoiseParams noise;
  noise.eta_v = fit.linear.eta;
  noise.sigma_v = fit.linear.sigma;
  noise.eta_w = fit.angular.eta;
  noise.sigma_w = fit.angular.sigma;
  return noise;
}

bool inside(double value, double low, double high)
{
  return low <= value && value <= high;
}

BeliefSmootherInput smootherInput(const test::NoiseFlight& flight)
{
  const SimulatorParams sim;
  BeliefSmootherInput input;
  input.readings = flight.odometry;
  input.initial_pose = flight.truth.front().pose;  // 10 ms before the first reading
  input.initial_covariance = Eigen::Vector3d(0.01, 0.01, 0.01).asDiagonal();
  input.reading_noise = {sim.reading_noise_linear_mps, sim.reading_noise_angular_radps};
  return input;
}

TEST(BeliefSmoother, WithoutMarkersTheIncrementsAreTheReadings)
{
  test::NoiseFlightSettings settings;
  settings.duration_s = 60.0;
  const test::NoiseFlight flight = test::flyNoiseFlight(settings);
  const BeliefSmootherInput input = smootherInput(flight);
  const SmoothedFlight smoothed = smoothFlight(input, 0.5);
  const SimulatorParams sim;
  const ChannelResiduals belief = beliefResiduals(smoothed.increments, flight.commands, sim.command_timeout_s);
  const ChannelResiduals odometry =
      odometryResiduals(flight.odometry, flight.commands, sim.command_timeout_s, input.reading_noise, 0.5);
  ASSERT_EQ(belief.linear.size(), odometry.linear.size());
  for (std::size_t i = 0; i < belief.linear.size(); ++i)
  {
    EXPECT_NEAR(belief.linear[i].residual, odometry.linear[i].residual, 1e-9);
    EXPECT_NEAR(belief.linear[i].extra_variance, odometry.linear[i].extra_variance, 1e-12);
    EXPECT_NEAR(belief.angular[i].residual, odometry.angular[i].residual, 1e-9);
    EXPECT_NEAR(belief.angular[i].extra_variance, odometry.angular[i].extra_variance, 1e-12);
    EXPECT_DOUBLE_EQ(belief.linear[i].a2, odometry.linear[i].a2);
  }
}

TEST(BeliefSmoother, GivesTheNoiseBackFromTheSmoothedBelief)
{
  for (const MotionNoiseParams& noise : {MotionNoiseParams{}, test::highMotionNoise()})
  {
    test::NoiseFlightSettings settings;
    settings.noise = noise;
    settings.duration_s = 900.0;
    const test::NoiseFlight flight = test::flyNoiseFlight(settings);
    BeliefSmootherInput input = smootherInput(flight);
    input.observations = test::markerObservations(flight, 2.0, 3.0, 0.01, 0.005, &input.landmarks, 107);
    const SimulatorParams sim;
    const MotionNoiseFit odometry = fitMotionNoise(
        odometryResiduals(flight.odometry, flight.commands, sim.command_timeout_s, input.reading_noise, 0.5));
    MotionNoiseFit fit = odometry;
    SmoothedFlight smoothed;
    for (int iteration = 0; iteration < 2; ++iteration)  // the second changes the fit by < 1e-4
    {
      input.bridge_noise = fittedNoise(fit);
      smoothed = smoothFlight(input, 0.5);
      fit = fitMotionNoise(beliefResiduals(smoothed.increments, flight.commands, sim.command_timeout_s));
    }
    EXPECT_GT(smoothed.corrections, 50000);
    EXPECT_LT(smoothed.gated, smoothed.corrections / 50);
    const MotionNoiseParams other =
        noise.eta_v == test::highMotionNoise().eta_v ? MotionNoiseParams{} : test::highMotionNoise();
    EXPECT_TRUE(inside(noise.eta_v, fit.linear.eta_ci95_low, fit.linear.eta_ci95_high)) << fit.linear.eta;
    EXPECT_TRUE(inside(noise.sigma_v, fit.linear.sigma_ci95_low, fit.linear.sigma_ci95_high)) << fit.linear.sigma;
    EXPECT_TRUE(inside(noise.eta_w, fit.angular.eta_ci95_low, fit.angular.eta_ci95_high)) << fit.angular.eta;
    EXPECT_TRUE(inside(noise.sigma_w, fit.angular.sigma_ci95_low, fit.angular.sigma_ci95_high)) << fit.angular.sigma;
    EXPECT_FALSE(inside(other.eta_v, fit.linear.eta_ci95_low, fit.linear.eta_ci95_high));
    EXPECT_FALSE(inside(other.sigma_v, fit.linear.sigma_ci95_low, fit.linear.sigma_ci95_high));
    EXPECT_FALSE(inside(other.eta_w, fit.angular.eta_ci95_low, fit.angular.eta_ci95_high));
    EXPECT_FALSE(inside(other.sigma_w, fit.angular.sigma_ci95_low, fit.angular.sigma_ci95_high));
    // The markers add what was flown between readings: sigma's interval is narrower than the odometry's alone.
    EXPECT_LT(fit.linear.sigma_std_error, odometry.linear.sigma_std_error);
    EXPECT_LT(fit.angular.sigma_std_error, odometry.angular.sigma_std_error);
  }
}

TEST(BeliefSmoother, TooFewReadingsAreAnError)
{
  BeliefSmootherInput input;
  input.readings = {{0.0, {}}};
  EXPECT_THROW(smoothFlight(input, 0.5), std::invalid_argument);
}

}  // namespace
}  // namespace core
}  // namespace uav_mdp_nav
