#include <cmath>

#include <gtest/gtest.h>

#include "uav_mdp_nav/core/mission/policy_follower.h"
#include "uav_mdp_nav/core/motion/switching_controller.h"
#include "uav_mdp_nav/core/motion/unicycle_model.h"

namespace
{
using namespace uav_mdp_nav::core;

// An L of states: 0 (0,0) - 1 (2,0) - 2 (2,2), plus 3 (0,2) joined to 0 and 2.
std::unordered_map<int, StatePosition> lStates()
{
  return {{0, {0, 0}}, {1, {2, 0}}, {2, {2, 2}}, {3, {0, 2}}};
}
const std::unordered_map<int, int> kPolicyToGoal2 = {{0, 1}, {1, 2}, {3, 2}, {2, -1}};
}  // namespace

TEST(PolicyFollower, FliesTheManoeuvreStateByState)
{
  PolicyFollower follower(lStates(), PolicyFollowerParams{});
  FollowerOutput out = follower.start(kPolicyToGoal2, 2, M_PI, {0.05, 0.0, 1.0}, 0.0);
  ASSERT_EQ(out.phase, FollowerPhase::Turning);
  EXPECT_EQ(out.current_state, 0);
  EXPECT_EQ(out.next_state, 1);
  EXPECT_DOUBLE_EQ(out.target.x, 0.0);        // turn in place at state 0 ...
  EXPECT_NEAR(out.target.theta, 0.0, 1e-12);  // ... to face state 1

  out = follower.update({0, 0, 0}, true, 1.0);
  ASSERT_EQ(out.phase, FollowerPhase::Hopping);
  EXPECT_DOUBLE_EQ(out.target.x, 2.0);
  EXPECT_NEAR(out.target.theta, 0.0, 1e-12);  // arrive facing along the hop

  out = follower.update({2, 0, 0}, false, 2.0);  // not there yet: nothing changes
  EXPECT_EQ(out.phase, FollowerPhase::Hopping);
  out = follower.update({2, 0, 0}, true, 8.0);
  ASSERT_EQ(out.phase, FollowerPhase::Turning);
  EXPECT_EQ(out.current_state, 1);
  EXPECT_EQ(out.next_state, 2);
  EXPECT_NEAR(out.target.theta, M_PI / 2, 1e-12);

  out = follower.update({2, 0, M_PI / 2}, true, 9.0);
  ASSERT_EQ(out.phase, FollowerPhase::Hopping);
  out = follower.update({2, 2, M_PI / 2}, true, 15.0);
  ASSERT_EQ(out.phase, FollowerPhase::FinalAlign);
  EXPECT_EQ(out.current_state, 2);
  EXPECT_NEAR(out.target.theta, M_PI, 1e-12);  // the goal heading
  out = follower.update({2, 2, M_PI}, true, 18.0);
  EXPECT_EQ(out.phase, FollowerPhase::Succeeded);
  EXPECT_TRUE(out.has_target);  // the controller keeps holding the goal
}

TEST(PolicyFollower, ClosedLoopWithTheSwitchingControllerReachesTheGoalPose)
{
  PolicyFollower follower(lStates(), PolicyFollowerParams{});
  const ControllerParams params;
  SwitchingController controller(params);
  const NoisyUnicycle motion{MotionNoiseParams{}};
  RandomSource rng(7);
  Pose2D pose{0.02, -0.03, 2.0};
  FollowerOutput out = follower.start(kPolicyToGoal2, 2, -M_PI / 2, pose, 0.0);
  Pose2D active_target = out.target;
  controller.setTarget(active_target, pose);
  int hops = 0;
  const double dt = 0.05;
  for (double t = 0.0; t < 200.0 && out.phase != FollowerPhase::Succeeded; t += dt)
  {
    const ControlOutput control = controller.update(pose, dt);
    pose = motion.step(pose, control.command, dt, rng);
    out = follower.update(pose, control.mode == ControlMode::Arrived, t);
    ASSERT_NE(out.phase, FollowerPhase::Aborted) << out.reason;
    if (out.target.x != active_target.x || out.target.y != active_target.y || out.target.theta != active_target.theta)
    {
      active_target = out.target;
      controller.setTarget(active_target, pose);
      hops += out.phase == FollowerPhase::Hopping ? 1 : 0;
    }
  }
  ASSERT_EQ(out.phase, FollowerPhase::Succeeded);
  EXPECT_EQ(hops, 2);
  EXPECT_LT(std::hypot(pose.x - 2.0, pose.y - 2.0), params.switch_radius_m);
  EXPECT_LT(std::abs(std::remainder(pose.theta + M_PI / 2, 2 * M_PI)), 2 * params.heading_tolerance_rad + 0.01);
}

TEST(PolicyFollower, AMissedHopReattachesToTheNearestStateAndGoesOn)
{
  PolicyFollowerParams params;
  params.min_hop_timeout_s = 5.0;
  PolicyFollower follower(lStates(), params);
  follower.setNominalHopTime(0, 1, 4.0);  // timeout max(5, 3 x 4) = 12 s
  follower.start(kPolicyToGoal2, 2, 0.0, {0, 0, 0}, 0.0);
  FollowerOutput out = follower.update({0, 0, 0}, true, 1.0);
  ASSERT_EQ(out.phase, FollowerPhase::Hopping);
  out = follower.update({0.1, 1.9, 0.0}, false, 12.5);  // blown towards state 3, not yet timed out
  EXPECT_EQ(out.phase, FollowerPhase::Hopping);
  out = follower.update({0.1, 1.9, 0.0}, false, 13.5);
  ASSERT_EQ(out.phase, FollowerPhase::Turning);
  EXPECT_EQ(out.current_state, 3);
  EXPECT_EQ(out.next_state, 2);  // the policy from where the drone is now
  EXPECT_EQ(out.reattachments, 1);
  EXPECT_NE(out.reason.find("re-attaching"), std::string::npos) << out.reason;
}

// A localization gap mid-hop, on a long hop: the belief after the reset is farther than attach_radius_m from every
// state; restarting with the nearer end of the interrupted hop as the fallback attaches to it, without it aborts.
TEST(PolicyFollower, AfterAGapMidHopTheNearerEndOfTheHopIsTheFallback)
{
  PolicyFollowerParams params;
  params.attach_radius_m = 0.6;
  PolicyFollower follower(lStates(), params);
  follower.start(kPolicyToGoal2, 2, 0.0, {0, 0, 0}, 0.0);
  ASSERT_EQ(follower.update({0, 0, 0}, true, 1.0).phase, FollowerPhase::Hopping);  // 0 -> 1, 2 m long
  const Pose2D mid_hop{1.3, 0.05, 0.0};                                            // 0.7 m from 1, 1.3 m from 0
  EXPECT_EQ(follower.nearerEndOfCurrentHop(mid_hop), 1);
  EXPECT_EQ(follower.nearestState(mid_hop.x, mid_hop.y), -1);
  const int fallback = follower.nearerEndOfCurrentHop(mid_hop);
  const FollowerOutput resumed = follower.start(kPolicyToGoal2, 2, 0.0, mid_hop, 20.0, fallback);
  EXPECT_EQ(resumed.phase, FollowerPhase::Turning);
  EXPECT_EQ(resumed.current_state, 1);
  EXPECT_EQ(resumed.next_state, 2);
  EXPECT_EQ(follower.start(kPolicyToGoal2, 2, 0.0, mid_hop, 20.0).abort_kind, FollowerAbort::OffRoadmap);
  EXPECT_EQ(follower.nearerEndOfCurrentHop(mid_hop), -1);  // after an abort: no hop
}

TEST(PolicyFollower, GivesUpWithAReason)
{
  PolicyFollowerParams params;
  params.max_reattachments = 1;
  params.min_hop_timeout_s = 1.0;
  PolicyFollower follower(lStates(), params);

  FollowerOutput out = follower.start(kPolicyToGoal2, 2, 0.0, {5.0, 5.0, 0.0}, 0.0);
  EXPECT_EQ(out.phase, FollowerPhase::Aborted);
  EXPECT_NE(out.reason.find("attach_radius_m"), std::string::npos) << out.reason;
  EXPECT_EQ(out.abort_kind, FollowerAbort::OffRoadmap);
  EXPECT_FALSE(out.has_target);

  out = follower.start(kPolicyToGoal2, 9, 0.0, {0, 0, 0}, 0.0);
  EXPECT_EQ(out.phase, FollowerPhase::Aborted);
  EXPECT_NE(out.reason.find("goal state 9"), std::string::npos) << out.reason;
  EXPECT_EQ(out.abort_kind, FollowerAbort::GoalNotAState);

  out = follower.start({{0, -1}}, 2, 0.0, {0, 0, 0}, 0.0);
  EXPECT_EQ(out.phase, FollowerPhase::Aborted);
  EXPECT_NE(out.reason.find("no action at state 0"), std::string::npos) << out.reason;
  EXPECT_EQ(out.abort_kind, FollowerAbort::NoAction);

  follower.start(kPolicyToGoal2, 2, 0.0, {0, 0, 0}, 0.0);
  out = follower.update({0, 0, 0}, false, 2.0);  // turn timed out: re-attach (1 of 1)
  EXPECT_EQ(out.phase, FollowerPhase::Turning);
  out = follower.update({0, 0, 0}, false, 4.0);  // again: too many
  EXPECT_EQ(out.phase, FollowerPhase::Aborted);
  EXPECT_NE(out.reason.find("max_reattachments"), std::string::npos) << out.reason;
  EXPECT_EQ(out.abort_kind, FollowerAbort::MissedHops);
}

TEST(PolicyFollower, CancelHoldsNothing)
{
  PolicyFollower follower(lStates(), PolicyFollowerParams{});
  follower.start(kPolicyToGoal2, 2, 0.0, {0, 0, 0}, 0.0);
  follower.cancel();
  const FollowerOutput out = follower.update({0, 0, 0}, true, 1.0);
  EXPECT_EQ(out.phase, FollowerPhase::Idle);
  EXPECT_FALSE(out.has_target);
}

TEST(PolicyFollower, StartingAtTheGoalOnlyAligns)
{
  PolicyFollower follower(lStates(), PolicyFollowerParams{});
  FollowerOutput out = follower.start(kPolicyToGoal2, 2, NAN, {2.1, 2.0, 0.7}, 0.0);
  EXPECT_EQ(out.phase, FollowerPhase::FinalAlign);
  EXPECT_NEAR(out.target.theta, 0.7, 1e-12);  // NaN goal heading: keep the current one
}

TEST(PolicyFollower, ValidationNamesTheField)
{
  PolicyFollowerParams params;
  params.hop_time_factor = 0.5;
  EXPECT_NE(params.validate().find("hop_time_factor"), std::string::npos);
  EXPECT_THROW(PolicyFollower(lStates(), params), std::invalid_argument);
}
