// The EKF driven by stamped inputs: predict to each stamp, hold the velocity, drop stale inputs.
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "uav_mdp_nav/core/common/pose2d.h"
#include "uav_mdp_nav/core/localization/timed_ekf.h"
#include "uav_mdp_nav/core/motion/unicycle_model.h"

namespace
{
using namespace uav_mdp_nav::core;

const Eigen::Matrix3d kInitialCovariance = Eigen::Vector3d(0.01, 0.01, 0.01).asDiagonal();

/// The EKF run step by step over [0, t] under one velocity: the reference for the stamped filter.
EkfLocalizer reference(const Pose2D& start, const Velocity2D& u, double t, int steps)
{
  EkfLocalizer ekf{EkfParams{}};
  ekf.initialize(start, kInitialCovariance);
  for (int i = 0; i < steps; ++i)
  {
    ekf.predict(u, t / steps);
  }
  return ekf;
}

MarkerObservation observationOf(const Pose2D& truth, const Eigen::Vector2d& landmark)
{
  MarkerObservation o;
  const Eigen::Vector2d z = observation::predict(truth, landmark);
  o.range_m = z(0);
  o.bearing_rad = z(1);
  o.covariance = observation::noiseCovariance(ObservationNoiseParams{}, z(0), 0.0);
  return o;
}

/// Success when the filter used the input, else a failure with its status and reason.
::testing::AssertionResult used(const TimedInputResult& result)
{
  if (result.used())
  {
    return ::testing::AssertionSuccess();
  }
  return ::testing::AssertionFailure() << toString(result.status) << ": " << result.reason;
}
}  // namespace

TEST(TimedEkf, FirstStampStartsTheClockAndReadingsPredictOverTheirPeriod)
{
  TimedEkf filter{TimedEkfParams{}};
  const Pose2D start{1.0, 2.0, 0.3};
  ASSERT_EQ(filter.initialize(start, kInitialCovariance), "");
  EXPECT_FALSE(filter.time().has_value());
  const Velocity2D u{0.3, 0.2};
  ASSERT_TRUE(used(filter.addVelocityReading(10.0, u)));  // starts the clock, nothing to predict over
  EXPECT_DOUBLE_EQ(*filter.time(), 10.0);
  EXPECT_DOUBLE_EQ(filter.filter().pose().x, start.x);
  ASSERT_TRUE(used(filter.addVelocityReading(10.25, u)));
  ASSERT_TRUE(used(filter.addVelocityReading(10.5, u)));
  // Predictions are split into steps of at most max_prediction_step_s (0.05 s): 10 steps over 0.5 s.
  const EkfLocalizer expected = reference(start, u, 0.5, 10);
  EXPECT_NEAR(filter.filter().pose().x, expected.pose().x, 1e-12);
  EXPECT_NEAR(filter.filter().pose().y, expected.pose().y, 1e-12);
  EXPECT_NEAR(filter.filter().pose().theta, expected.pose().theta, 1e-12);
  EXPECT_LT((filter.filter().covariance() - expected.covariance()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(TimedEkf, ReadingDescribesItsOwnPeriodWhileCommandHoldsTheOldOneUntilItsStamp)
{
  const Pose2D start{0.0, 0.0, 0.0};
  TimedEkf by_reading{TimedEkfParams{}}, by_command{TimedEkfParams{}};
  by_reading.initialize(start, kInitialCovariance, 0.0);
  by_command.initialize(start, kInitialCovariance, 0.0);
  ASSERT_TRUE(used(by_reading.addVelocityReading(1.0, {0.4, 0.0})));
  ASSERT_TRUE(used(by_command.addVelocityCommand(1.0, {0.4, 0.0})));
  EXPECT_NEAR(by_reading.filter().pose().x, 0.4, 1e-12) << "the reading covers [0, 1]";
  EXPECT_NEAR(by_command.filter().pose().x, 0.0, 1e-12) << "before the command the drone was still";
  EXPECT_NEAR(by_command.extrapolatedTo(2.0).pose().x, 0.4, 1e-12) << "the command holds after its stamp";
  EXPECT_NEAR(by_command.filter().pose().x, 0.0, 1e-12) << "extrapolation leaves the filter unchanged";
  EXPECT_DOUBLE_EQ(*by_command.time(), 1.0);
}

TEST(TimedEkf, ObservationsPredictToTheirStampAndStaleOnesAreDropped)
{
  TimedEkfParams params;
  params.stale_tolerance_s = 0.1;
  TimedEkf filter(params);
  const Pose2D start{0.0, 0.0, 0.0};
  filter.initialize(start, kInitialCovariance, 0.0);
  ASSERT_TRUE(used(filter.addVelocityCommand(0.0, {0.2, 0.0})));
  const Eigen::Vector2d landmark(3.0, 0.5);

  // An observation at t = 1 s predicts to 1 s first (the drone moved 0.2 m).
  const TimedCorrectionResult fresh = filter.correct(1.0, observationOf({0.2, 0.0, 0.0}, landmark), landmark);
  EXPECT_EQ(fresh.input, TimedInputStatus::Used);
  EXPECT_EQ(fresh.correction.status, CorrectionStatus::Accepted) << fresh.correction.reason;
  EXPECT_DOUBLE_EQ(*filter.time(), 1.0);
  EXPECT_NEAR(filter.filter().pose().x, 0.2, 1e-3);
  EXPECT_DOUBLE_EQ(*filter.lastCorrectionTime(), 1.0);

  // Slightly older than the filter (within the tolerance): fused at the filter's time.
  const TimedCorrectionResult late = filter.correct(0.95, observationOf({0.19, 0.0, 0.0}, landmark), landmark);
  EXPECT_EQ(late.input, TimedInputStatus::Used);
  EXPECT_EQ(late.correction.status, CorrectionStatus::Accepted);
  EXPECT_DOUBLE_EQ(*filter.time(), 1.0);
  EXPECT_DOUBLE_EQ(*filter.lastCorrectionTime(), 1.0) << "the last correction time does not go back";

  // Older by more than the tolerance: stale, the estimate untouched.
  const Eigen::Vector3d before = filter.filter().mean();
  const TimedCorrectionResult stale = filter.correct(0.8, observationOf({5.0, 5.0, 0.0}, landmark), landmark);
  EXPECT_EQ(stale.input, TimedInputStatus::Stale);
  EXPECT_TRUE(stale.stale());
  EXPECT_EQ(stale.correction.status, CorrectionStatus::Rejected);
  EXPECT_NE(stale.correction.reason.find("stale"), std::string::npos);
  EXPECT_EQ(filter.filter().mean(), before);
  const TimedInputResult stale_reading = filter.addVelocityReading(0.5, {1.0, 1.0});
  EXPECT_EQ(stale_reading.status, TimedInputStatus::Stale);
  EXPECT_NE(stale_reading.reason.find("0.5 s before the filter's time"), std::string::npos) << stale_reading.reason;
  EXPECT_EQ(filter.addVelocityCommand(0.5, {1.0, 1.0}).status, TimedInputStatus::Stale);
  EXPECT_DOUBLE_EQ(filter.heldVelocity().linear, 0.2) << "a stale reading is not held";
}

TEST(TimedEkf, NonFiniteInputIsRejectedNamingTheFieldAndChangesNothing)
{
  TimedEkf filter{TimedEkfParams{}};
  filter.initialize({1.0, 1.0, 0.0}, kInitialCovariance, 0.0);
  ASSERT_TRUE(used(filter.addVelocityReading(0.25, {0.1, 0.0})));
  const Eigen::Vector3d mean = filter.filter().mean();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const TimedInputResult nan_reading = filter.addVelocityReading(0.5, {nan, 0.0});
  EXPECT_EQ(nan_reading.status, TimedInputStatus::Invalid);
  EXPECT_NE(nan_reading.reason.find("'linear'"), std::string::npos) << nan_reading.reason;
  const TimedInputResult infinite_command = filter.addVelocityCommand(0.5, {0.0, INFINITY});
  EXPECT_EQ(infinite_command.status, TimedInputStatus::Invalid);
  EXPECT_NE(infinite_command.reason.find("'angular'"), std::string::npos) << infinite_command.reason;
  const TimedInputResult unstamped = filter.addVelocityReading(nan, {0.1, 0.0});
  EXPECT_EQ(unstamped.status, TimedInputStatus::Invalid);
  EXPECT_NE(unstamped.reason.find("non-finite stamp"), std::string::npos) << unstamped.reason;
  EXPECT_EQ(filter.predictTo(nan).status, TimedInputStatus::Invalid);
  const TimedCorrectionResult unstamped_observation =
      filter.correct(nan, observationOf({1.0, 1.0, 0.0}, {3.0, 1.0}), {3.0, 1.0});
  EXPECT_EQ(unstamped_observation.input, TimedInputStatus::Invalid);
  EXPECT_FALSE(unstamped_observation.stale());
  EXPECT_EQ(unstamped_observation.correction.status, CorrectionStatus::Rejected);
  MarkerObservation bad = observationOf({1.0, 1.0, 0.0}, {3.0, 1.0});
  bad.range_m = nan;
  const TimedCorrectionResult result = filter.correct(0.5, bad, {3.0, 1.0});
  EXPECT_EQ(result.correction.status, CorrectionStatus::Rejected);
  EXPECT_EQ(result.input, TimedInputStatus::Used) << "the EKF refused it, not the time-keeping";
  EXPECT_TRUE(filter.filter().mean().allFinite());
  EXPECT_NEAR(filter.filter().mean()(1), mean(1), 1e-12);
  EXPECT_DOUBLE_EQ(filter.heldVelocity().linear, 0.1);
}

TEST(TimedEkf, ValidationNamesTheField)
{
  TimedEkfParams params;
  params.stale_tolerance_s = -1.0;
  EXPECT_NE(params.validate().find("stale_tolerance_s"), std::string::npos);
  params = TimedEkfParams{};
  params.max_prediction_step_s = 0.0;
  EXPECT_NE(params.validate().find("max_prediction_step_s"), std::string::npos);
  params = TimedEkfParams{};
  params.ekf.gate_chi2 = -2.0;
  EXPECT_NE(params.validate().find("gate_chi2"), std::string::npos);
  EXPECT_THROW(TimedEkf{params}, std::invalid_argument);
}

namespace
{
/// An observation that carries no information (huge R): it only advances the filter's clock.
MarkerObservation uninformativeObservation(const Pose2D& truth, const Eigen::Vector2d& landmark)
{
  MarkerObservation o = observationOf(truth, landmark);
  o.covariance = 1e8 * Eigen::Matrix2d::Identity();
  return o;
}
}  // namespace

TEST(TimedEkf, ReadingCoversItsWholePeriodEvenWhenObservationsAdvancedTheClockWithinIt)
{
  TimedEkf filter{TimedEkfParams{}};
  filter.initialize({0.0, 0.0, 0.0}, kInitialCovariance, 0.0);
  ASSERT_TRUE(used(filter.addVelocityReading(0.25, {0.0, 0.0})));  // hovering over (0, 0.25]
  const Eigen::Vector2d landmark(3.0, 0.0);
  for (double t : {0.3, 0.35, 0.45})
  {
    ASSERT_EQ(filter.correct(t, uninformativeObservation({0.0, 0.0, 0.0}, landmark), landmark).correction.status,
              CorrectionStatus::Accepted);
  }
  // Meanwhile the estimate is predicted with the velocity held from the last reading (hovering).
  EXPECT_NEAR(filter.filter().pose().theta, 0.0, 1e-6);
  EXPECT_DOUBLE_EQ(*filter.time(), 0.45);
  // The reading at 0.5 s says the drone turned at 0.4 rad/s over (0.25, 0.5]: all of it counts, not only the
  // 0.05 s after the last observation (which would leave the heading 0.08 rad short).
  ASSERT_TRUE(used(filter.addVelocityReading(0.5, {0.0, 0.4})));
  EXPECT_NEAR(filter.filter().pose().theta, 0.1, 1e-6);
  EXPECT_DOUBLE_EQ(*filter.time(), 0.5);
  EXPECT_DOUBLE_EQ(*filter.lastCorrectionTime(), 0.45) << "the re-fused observations keep their stamps";
  // The period's covariance is the one of predicting over all of it with the reading, observations re-fused.
  TimedEkf expected{TimedEkfParams{}};
  expected.initialize({0.0, 0.0, 0.0}, kInitialCovariance, 0.0);
  expected.addVelocityReading(0.25, {0.0, 0.0});
  expected.addVelocityCommand(0.25, {0.0, 0.4});
  for (double t : {0.3, 0.35, 0.45})
  {
    expected.correct(t, uninformativeObservation({0.0, 0.0, 0.0}, landmark), landmark);
  }
  expected.predictTo(0.5);
  EXPECT_LT((filter.filter().covariance() - expected.filter().covariance()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(filter.filter().pose().theta, expected.filter().pose().theta, 1e-12);
}

TEST(TimedEkf, TurnReversalBetweenReadingsLeavesNoHeadingErrorForTheGateToLockIn)
{
  // The mission_interfaces incident: at the end of a hop the drone turned right, then left, then stopped, while
  // 15 Hz observations of three markers advanced the filter's clock with the previous reading's turn between the
  // 4 Hz readings. The filter came out up to 0.18 rad off, with a covariance so small (heading std 0.01-0.03 rad)
  // that the observations that would have told it were gated out.
  TimedEkf filter{TimedEkfParams{}};
  Pose2D truth{1.2, 1.0, 0.0};
  filter.initialize(truth, kInitialCovariance, -2.0);
  const std::vector<Eigen::Vector2d> landmarks = {{4.9, -0.12}, {4.9, 1.05}, {4.9, 2.22}};
  const double dt = 0.01;
  double turned_rad = 0.0, turned_s = 0.0;
  double worst_error_at_readings = 0.0;
  for (int step = -199; step <= 200; ++step)
  {
    const double t = step * dt;
    const double w = t <= 0.0 ? 0.0 : (t <= 0.5 ? -0.37 : (t <= 0.75 ? 0.5 : 0.0));  // hover, right, left, stop
    truth = unicycle::propagate(truth, {0.0, w}, dt);
    turned_rad += w * dt;
    turned_s += dt;
    if (step % 25 == 0)  // a reading every 0.25 s: the mean turn rate over its period, exactly
    {
      ASSERT_TRUE(used(filter.addVelocityReading(t, {0.0, turned_rad / turned_s})));
      turned_rad = turned_s = 0.0;
      worst_error_at_readings =
          std::max(worst_error_at_readings, std::abs(wrapAngle(filter.filter().pose().theta - truth.theta)));
    }
    if ((step + 200) % 7 == 0)  // frames at about 15 Hz, not in step with the readings
    {
      for (const Eigen::Vector2d& landmark : landmarks)
      {
        filter.correct(t, observationOf(truth, landmark), landmark);
      }
    }
  }
  const double heading_error = wrapAngle(filter.filter().pose().theta - truth.theta);
  EXPECT_LT(std::abs(heading_error), 0.01) << "truth " << truth.theta << ", belief " << filter.filter().pose().theta;
  // Within a period the drone turned right, then left: its mean rate is not the rate at every instant, so the
  // re-fused observations still correct a little.
  EXPECT_LT(worst_error_at_readings, 0.03);
  EXPECT_GE(*filter.lastCorrectionTime(), 1.9);
}

namespace
{
/// Hovering at (1.2, 1.0) facing three markers 3.7-3.9 m away, then a quarter-second turn at 0.5 rad/s whose
/// reading is lost (the next one, of hovering again, averages over its own 0.25 s only), then hovering. Returns
/// the heading error 1 s after the turn and, right after the gap, the error and its std; *gated counts the
/// observations refused after the gap.
double headingErrorAfterLostReading(const TimedEkfParams& params, int* gated, double* error_after_gap,
                                    double* std_after_gap)
{
  TimedEkf filter(params);
  Pose2D truth{1.2, 1.0, 0.0};
  filter.initialize(truth, kInitialCovariance, -2.0);
  const std::vector<Eigen::Vector2d> landmarks = {{4.9, -0.12}, {4.9, 1.05}, {4.9, 2.22}};
  const double dt = 0.01;
  double turned_rad = 0.0, turned_s = 0.0;
  *gated = 0;
  for (int step = -199; step <= 150; ++step)
  {
    const double t = step * dt;
    const double w = (t > 0.0 && t <= 0.25) ? 0.5 : 0.0;
    truth = unicycle::propagate(truth, {0.0, w}, dt);
    turned_rad += w * dt;
    turned_s += dt;
    if (step % 25 == 0)
    {
      if (step != 25)  // the reading of the turn never arrives
      {
        EXPECT_TRUE(used(filter.addVelocityReading(t, {0.0, turned_rad / turned_s})));
        if (step == 50)
        {
          *error_after_gap = wrapAngle(filter.filter().pose().theta - truth.theta);
          *std_after_gap = std::sqrt(filter.filter().covariance()(2, 2));
        }
      }
      turned_rad = turned_s = 0.0;
    }
    if ((step + 200) % 7 == 0)
    {
      for (const Eigen::Vector2d& landmark : landmarks)
      {
        const CorrectionStatus status = filter.correct(t, observationOf(truth, landmark), landmark).correction.status;
        *gated += t > 0.5 && status == CorrectionStatus::Gated;
      }
    }
  }
  return wrapAngle(filter.filter().pose().theta - truth.theta);
}
}  // namespace

TEST(TimedEkf, LostReadingIsUnknownMotionNotTheNextReadingsVelocity)
{
  // Readings of 0.25 s: the gap before the reading at 0.5 s is a turn of 0.125 rad nobody measured. As unknown
  // motion, the observations made during it are fused again against a covariance that allows it.
  TimedEkfParams params;
  params.reading_period_s = 0.25;
  int gated = 0;
  double error_after_gap = 0.0, std_after_gap = 0.0;
  const double error = headingErrorAfterLostReading(params, &gated, &error_after_gap, &std_after_gap);
  EXPECT_LT(std::abs(error_after_gap), 0.02);
  EXPECT_LT(std::abs(error_after_gap), 3.0 * std_after_gap);
  EXPECT_LT(std::abs(error), 0.01);
  EXPECT_EQ(gated, 0);

  // Taken as hovering over the whole 0.5 s (reading_period_s 0), the filter stays as sure as before the gap and
  // comes out 0.125 rad off: every observation after it is gated out and the error stays.
  params.reading_period_s = 0.0;
  const double locked_error = headingErrorAfterLostReading(params, &gated, &error_after_gap, &std_after_gap);
  EXPECT_GT(std::abs(error_after_gap), 0.1);
  EXPECT_GT(std::abs(error_after_gap), 5.0 * std_after_gap);
  EXPECT_GT(std::abs(locked_error), 0.1);
  EXPECT_GT(gated, 20);
}

TEST(TimedEkf, LostReadingValidation)
{
  TimedEkfParams params;
  params.reading_period_s = -0.25;
  EXPECT_NE(params.validate().find("reading_period_s"), std::string::npos);
  params = TimedEkfParams{};
  params.missed_reading_std_angular_radps = std::numeric_limits<double>::infinity();
  EXPECT_NE(params.validate().find("missed_reading_std_angular_radps"), std::string::npos);
  params = TimedEkfParams{};
  params.missed_reading_std_linear_mps = -1.0;
  EXPECT_NE(params.validate().find("missed_reading_std_linear_mps"), std::string::npos);
}
