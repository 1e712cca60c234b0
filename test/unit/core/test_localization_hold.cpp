// The executive's hold on bad localization: when it stops the drone, when it resets the localizer, when it
// resumes, when it gives up.
#include <gtest/gtest.h>

#include <stdexcept>

#include "uav_mdp_nav/core/mission/localization_hold.h"

namespace uav_mdp_nav
{
namespace core
{
namespace
{
LocalizationSample fine(double x, double y, double received_s)
{
  LocalizationSample s;
  s.belief = Pose2D{x, y, 0.0};
  s.belief_time_s = received_s;
  s.reset_listener = true;
  return s;
}

LocalizationSample gap(const char* why = "belief stale")
{
  LocalizationSample s;
  s.problem = why;
  s.needs_reset = true;
  s.reset_listener = false;  // the localizer is dead
  return s;
}

LocalizationSample uncertain()
{
  LocalizationSample s;
  s.problem = "belief too uncertain";
  s.needs_reset = false;
  s.reset_listener = true;
  return s;
}

TEST(LocalizationHold, FliesWhileLocalizationIsFine)
{
  LocalizationHold hold;
  for (int i = 0; i < 10; ++i)
  {
    EXPECT_EQ(hold.update(fine(1.0, 2.0, i * 0.1), i * 0.1), HoldAction::Fly);
  }
  EXPECT_FALSE(hold.holding());
  EXPECT_DOUBLE_EQ(hold.holdSeconds(1.0), 0.0);
}

TEST(LocalizationHold, UncertaintyHoldsAndResumesWithoutAReset)
{
  LocalizationHold hold;
  EXPECT_EQ(hold.update(uncertain(), 10.0), HoldAction::StartHold);
  EXPECT_TRUE(hold.holding());
  EXPECT_EQ(hold.reason(), "belief too uncertain");
  EXPECT_EQ(hold.update(uncertain(), 11.0), HoldAction::Wait);
  EXPECT_DOUBLE_EQ(hold.holdSeconds(11.0), 1.0);
  // Certain again: no reset needed (the localizer kept running), so straight back to flying.
  EXPECT_EQ(hold.update(fine(0.0, 0.0, 12.0), 12.0), HoldAction::Resume);
  EXPECT_FALSE(hold.holding());
  EXPECT_EQ(hold.update(fine(0.0, 0.0, 12.1), 12.1), HoldAction::Fly);
}

TEST(LocalizationHold, RespawnedLocalizerIsResetAndTheResetConfirmedBeforeResuming)
{
  LocalizationHold hold;  // confirm radius 0.6 m, settle 0.2 s, retry 2 s
  EXPECT_EQ(hold.update(gap(), 5.0), HoldAction::StartHold);
  EXPECT_EQ(hold.update(gap(), 6.0), HoldAction::Wait);
  // The respawned EKF publishes again from its initial pose, but has not subscribed the reset topic yet.
  LocalizationSample respawned = fine(0.0, 0.0, 7.0);
  respawned.reset_listener = false;
  EXPECT_EQ(hold.update(respawned, 7.0), HoldAction::Wait);
  respawned.reset_listener = true;
  EXPECT_EQ(hold.update(respawned, 7.1), HoldAction::SendReset);
  hold.resetSent(Pose2D{3.0, 4.0, 0.0}, 7.1);
  // A belief still at the initial pose does not confirm, nor does one at the reset pose received too soon.
  EXPECT_EQ(hold.update(fine(0.0, 0.0, 7.2), 7.2), HoldAction::Wait);
  EXPECT_EQ(hold.update(fine(3.0, 4.0, 7.25), 7.25), HoldAction::Wait);
  EXPECT_TRUE(hold.holding());
  EXPECT_EQ(hold.update(fine(3.1, 4.0, 7.4), 7.4), HoldAction::Resume);
  EXPECT_FALSE(hold.holding());
}

TEST(LocalizationHold, AnUnconfirmedResetIsSentAgain)
{
  LocalizationHold hold;
  EXPECT_EQ(hold.update(gap(), 0.0), HoldAction::StartHold);
  EXPECT_EQ(hold.update(fine(0.0, 0.0, 1.0), 1.0), HoldAction::SendReset);
  hold.resetSent(Pose2D{3.0, 4.0, 0.0}, 1.0);
  EXPECT_EQ(hold.update(fine(0.0, 0.0, 2.0), 2.0), HoldAction::Wait);
  EXPECT_EQ(hold.update(fine(0.0, 0.0, 3.5), 3.5), HoldAction::SendReset);  // > 2 s unconfirmed: resend
}

TEST(LocalizationHold, AResetThatCouldNotGoOutIsTriedAgain)
{
  LocalizationHold hold;
  EXPECT_EQ(hold.update(gap(), 0.0), HoldAction::StartHold);
  EXPECT_EQ(hold.update(fine(0.0, 0.0, 1.0), 1.0), HoldAction::SendReset);
  // resetSent() not called: nothing was published.
  EXPECT_EQ(hold.update(fine(0.0, 0.0, 1.1), 1.1), HoldAction::SendReset);
}

TEST(LocalizationHold, ASecondGapVoidsTheResetSentBefore)
{
  LocalizationHold hold;
  EXPECT_EQ(hold.update(gap(), 0.0), HoldAction::StartHold);
  EXPECT_EQ(hold.update(fine(0.0, 0.0, 1.0), 1.0), HoldAction::SendReset);
  hold.resetSent(Pose2D{3.0, 4.0, 0.0}, 1.0);
  EXPECT_EQ(hold.update(gap("belief jumped 5 m"), 1.5), HoldAction::Wait);
  // A belief near the old reset pose no longer confirms anything: the new localizer must be reset again.
  EXPECT_EQ(hold.update(fine(3.0, 4.0, 2.0), 2.0), HoldAction::SendReset);
}

TEST(LocalizationHold, WithoutReinitializationAFreshBeliefResumes)
{
  LocalizationHoldParams params;
  params.reinitialize = false;
  LocalizationHold hold(params);
  EXPECT_EQ(hold.update(gap(), 0.0), HoldAction::StartHold);
  EXPECT_EQ(hold.update(fine(0.0, 0.0, 1.0), 1.0), HoldAction::Resume);
}

TEST(LocalizationHold, GivesUpAfterTheRecoveryTimeoutNamingWhy)
{
  LocalizationHoldParams params;
  params.recovery_timeout_s = 10.0;
  LocalizationHold hold(params);
  EXPECT_EQ(hold.update(gap("belief stale (2 s old)"), 100.0), HoldAction::StartHold);
  EXPECT_EQ(hold.update(gap(), 109.9), HoldAction::Wait);
  EXPECT_EQ(hold.update(gap("no belief received"), 110.1), HoldAction::Abort);
  EXPECT_FALSE(hold.holding());
  EXPECT_NE(hold.reason().find("belief stale (2 s old)"), std::string::npos) << hold.reason();
  EXPECT_NE(hold.reason().find("localization_recovery_timeout_s (10 s)"), std::string::npos) << hold.reason();
  EXPECT_NE(hold.reason().find("no belief received"), std::string::npos) << hold.reason();
}

TEST(LocalizationHold, AResetNeverConfirmedAlsoTimesOut)
{
  LocalizationHoldParams params;
  params.recovery_timeout_s = 5.0;
  LocalizationHold hold(params);
  EXPECT_EQ(hold.update(gap(), 0.0), HoldAction::StartHold);
  EXPECT_EQ(hold.update(fine(0.0, 0.0, 1.0), 1.0), HoldAction::SendReset);
  hold.resetSent(Pose2D{3.0, 4.0, 0.0}, 1.0);
  EXPECT_EQ(hold.update(fine(0.0, 0.0, 4.0), 4.0), HoldAction::SendReset);
  hold.resetSent(Pose2D{3.0, 4.0, 0.0}, 4.0);
  EXPECT_EQ(hold.update(fine(0.0, 0.0, 5.5), 5.5), HoldAction::Abort);
  EXPECT_NE(hold.reason().find("reset was not confirmed"), std::string::npos) << hold.reason();
}

TEST(LocalizationHold, InvalidParamsAreNamed)
{
  LocalizationHoldParams params;
  params.recovery_timeout_s = 0.0;
  EXPECT_NE(params.validate().find("recovery_timeout_s"), std::string::npos);
  EXPECT_THROW(LocalizationHold{params}, std::invalid_argument);
  params = {};
  params.reset_confirm_radius_m = -1.0;
  EXPECT_NE(params.validate().find("reset_confirm_radius_m"), std::string::npos);
  params = {};
  params.reset_retry_s = 0.0;
  EXPECT_NE(params.validate().find("reset_retry_s"), std::string::npos);
  EXPECT_EQ(LocalizationHoldParams{}.validate(), "");
}

}  // namespace
}  // namespace core
}  // namespace uav_mdp_nav
