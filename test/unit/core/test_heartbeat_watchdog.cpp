// The drone-side watchdog's rule: velocity passes only while the latest heartbeat is younger than the timeout.
#include <gtest/gtest.h>

#include "uav_mdp_nav/core/mission/heartbeat_watchdog.h"

namespace uav_mdp_nav
{
namespace core
{
namespace
{
TEST(HeartbeatWatchdog, HoldsUntilTheFirstHeartbeat)
{
  const HeartbeatVerdict v = judgeHeartbeat(std::nullopt, 12.0, 0.5);
  EXPECT_FALSE(v.pass);
  EXPECT_FALSE(v.ever);
  EXPECT_EQ(v.reason, "no heartbeat received yet");
}

TEST(HeartbeatWatchdog, PassesWithinTheTimeoutAndHoldsAfterIt)
{
  const HeartbeatVerdict fresh = judgeHeartbeat(10.0, 10.2, 0.5);
  EXPECT_TRUE(fresh.pass);
  EXPECT_TRUE(fresh.ever);
  EXPECT_NEAR(fresh.age_s, 0.2, 1e-12);
  EXPECT_TRUE(fresh.reason.empty());

  EXPECT_TRUE(judgeHeartbeat(10.0, 10.5, 0.5).pass);  // exactly the timeout still passes

  const HeartbeatVerdict stale = judgeHeartbeat(10.0, 10.75, 0.5);
  EXPECT_FALSE(stale.pass);
  EXPECT_TRUE(stale.ever);
  EXPECT_NEAR(stale.age_s, 0.75, 1e-12);
  EXPECT_EQ(stale.reason, "heartbeat lost: the last arrived 0.750 s ago (heartbeat_timeout_s 0.500)");
}

TEST(HeartbeatWatchdog, AReturningHeartbeatPassesAgain)
{
  EXPECT_FALSE(judgeHeartbeat(10.0, 13.0, 0.5).pass);  // the link is down for 3 s
  EXPECT_TRUE(judgeHeartbeat(13.05, 13.1, 0.5).pass);  // the next heartbeat arrives
}

TEST(HeartbeatWatchdog, HoldsWhenTheClockGoesBack)
{
  const HeartbeatVerdict v = judgeHeartbeat(50.0, 2.0, 0.5);
  EXPECT_FALSE(v.pass);
  EXPECT_NEAR(v.age_s, -48.0, 1e-12);
  EXPECT_EQ(v.reason, "the clock went back 48.000 s past the last heartbeat");
}

TEST(HeartbeatWatchdog, TheTimeoutIsTheParameter)
{
  EXPECT_TRUE(judgeHeartbeat(0.0, 1.5, 2.0).pass);
  EXPECT_FALSE(judgeHeartbeat(0.0, 1.5, 1.0).pass);
}

}  // namespace
}  // namespace core
}  // namespace uav_mdp_nav
