// The planner's ROS conversions (no master): service response, Policy message, path poses facing the next state,
// and hop markers coloured by success probability, shifted so both directions show.
#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "uav_mdp_nav/ros/plan_client.h"
#include "uav_mdp_nav/ros/plan_conversions.h"
#include "roadmap_test_support.h"

namespace
{
using namespace uav_mdp_nav;
using uav_mdp_nav::test::threeStateRoadmap;

core::PlanResult pathFourSevenNine()
{
  core::PlanResult result;
  result.algorithm = core::PlanningAlgorithm::MdpR1;
  result.start_id = 4;
  result.goal_id = 9;
  result.path = {4, 7, 9};
  result.hop_probabilities = {0.9, 0.5};
  result.path_success_probability = 0.45;
  result.predicted_success_probability = 0.42;  // every outcome: below the hops' product (a turn's risk)
  result.predicted_time_s = 13.0;
  result.path_nominal_time_s = 12.5;
  result.policy_states = {4, 7, 9};
  result.policy_next = {7, 9, -1};
  result.policy_values = {0.45, 0.5, 0.0};
  result.value_at_start = 0.45;
  result.policy_success_probability = {0.45, 0.5, 1.0};
  result.policy_time_to_goal_s = {12.5, 6.0, 0.0};
  result.policy_hop_time_s = {5.0, 6.0, std::nan("")};
  result.policy_turn_time_s = {4.5, 1.5, std::nan("")};
  result.policy_hop_probability = {0.9, 0.5, std::nan("")};
  return result;
}

core::HopEstimate hop(int from, int to, double p)
{
  core::HopEstimate e;
  e.from = from;
  e.to = to;
  e.probability = p;
  return e;
}

double yawOf(const geometry_msgs::Quaternion& q)
{
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}
}  // namespace

TEST(PlanConversions, ResponseAndPolicyCarryTheWholePlan)
{
  const core::PlanResult result = pathFourSevenNine();
  uav_mdp_nav::Plan::Response response;
  toResponse(result, &response);
  EXPECT_TRUE(response.success);
  EXPECT_EQ(response.path, (std::vector<int>{4, 7, 9}));
  EXPECT_EQ(response.hop_probabilities, (std::vector<double>{0.9, 0.5}));
  EXPECT_EQ(response.path_success_probability, 0.45);
  EXPECT_EQ(response.path_nominal_time_s, 12.5);
  EXPECT_EQ(response.policy_next, (std::vector<int>{7, 9, -1}));
  EXPECT_EQ(response.value, 0.45);
  EXPECT_EQ(response.policy_success_probability, (std::vector<double>{0.45, 0.5, 1.0}));
  EXPECT_EQ(response.policy_time_to_goal_s, (std::vector<double>{12.5, 6.0, 0.0}));
  EXPECT_EQ(response.status, uav_mdp_nav::Plan::Response::OK);
  ASSERT_EQ(response.policy_hop_time_s.size(), 3u);
  EXPECT_EQ(response.policy_hop_time_s[1], 6.0);
  EXPECT_EQ(response.policy_turn_time_s[0], 4.5);

  const uav_mdp_nav::Policy policy = toPolicyMsg(result, "map");
  EXPECT_EQ(policy.header.frame_id, "map");
  EXPECT_EQ(policy.algorithm, "mdp_r1");
  EXPECT_EQ(policy.start_state, 4);
  EXPECT_EQ(policy.goal_state, 9);
  EXPECT_EQ(policy.states, (std::vector<int>{4, 7, 9}));
  EXPECT_EQ(policy.next_states, (std::vector<int>{7, 9, -1}));
  EXPECT_EQ(policy.values.size(), 3u);
}

TEST(PlanConversions, PathPosesFaceTheNextState)
{
  const nav_msgs::Path path = toPathMsg(pathFourSevenNine(), threeStateRoadmap(), "map");
  ASSERT_EQ(path.poses.size(), 3u);
  EXPECT_EQ(path.header.frame_id, "map");
  EXPECT_DOUBLE_EQ(path.poses[1].pose.position.x, 2.0);
  EXPECT_NEAR(yawOf(path.poses[0].pose.orientation), 0.0, 1e-12);
  EXPECT_NEAR(yawOf(path.poses[1].pose.orientation), M_PI / 2, 1e-12);
  EXPECT_NEAR(yawOf(path.poses[2].pose.orientation), M_PI / 2, 1e-12);  // the last hop's heading
}

TEST(PlanConversions, HopsRedToGreenShiftedToTheirRightAndThePathHighlighted)
{
  const std::vector<core::HopEstimate> estimates = {hop(4, 7, 1.0), hop(7, 4, 0.0), hop(7, 9, 0.25), hop(9, 7, 0.75),
                                                    hop(4, 99, 1.0)};  // 99: unknown, skipped
  const visualization_msgs::MarkerArray markers =
      transitionMarkers(threeStateRoadmap(), estimates, {4, 7, 9}, "map", 0.04);
  ASSERT_EQ(markers.markers.size(), 2u);
  const visualization_msgs::Marker& hops = markers.markers[0];
  EXPECT_EQ(hops.ns, "hops");
  ASSERT_EQ(hops.points.size(), 8u);
  ASSERT_EQ(hops.colors.size(), 8u);
  EXPECT_FLOAT_EQ(hops.colors[0].g, 1.0f);  // p = 1: green
  EXPECT_FLOAT_EQ(hops.colors[0].r, 0.0f);
  EXPECT_FLOAT_EQ(hops.colors[2].r, 1.0f);  // p = 0: red
  EXPECT_FLOAT_EQ(hops.colors[4].r, 0.75f);
  EXPECT_FLOAT_EQ(hops.colors[4].g, 0.25f);
  // 4 -> 7 flies +x, so its right is -y; 7 -> 4 is shifted to +y: the two directions do not overlap.
  EXPECT_NEAR(hops.points[0].y, -0.04, 1e-12);
  EXPECT_NEAR(hops.points[2].y, 0.04, 1e-12);
  const visualization_msgs::Marker& path = markers.markers[1];
  EXPECT_EQ(path.ns, "path");
  EXPECT_EQ(path.action, visualization_msgs::Marker::ADD);
  EXPECT_EQ(path.points.size(), 3u);
  EXPECT_EQ(transitionMarkers(threeStateRoadmap(), estimates, {}, "map").markers[1].action,
            visualization_msgs::Marker::DELETE);
}

TEST(PlanConversions, AReplyBecomesTheSupervisorsPlanWithEachPolicyHopsTimes)
{
  uav_mdp_nav::Plan::Response response;
  toResponse(pathFourSevenNine(), &response);
  const core::PlanReply reply = fromMsg(response);
  EXPECT_EQ(reply.status, core::PlannerStatus::Ok);
  EXPECT_EQ(reply.path, (std::vector<int>{4, 7, 9}));
  EXPECT_EQ(reply.path_success_probability, 0.45);
  EXPECT_EQ(reply.predicted_success_probability, 0.42);  // what min_success_probability compares
  EXPECT_EQ(reply.predicted_time_s, 13.0);
  EXPECT_EQ(reply.plan.next_state.at(4), 7);
  EXPECT_EQ(reply.plan.next_state.at(9), -1);
  EXPECT_EQ(reply.plan.hop_nominal_time_s.at(core::hopKey(4, 7)), 5.0);
  EXPECT_EQ(reply.plan.hop_turn_time_s.at(core::hopKey(7, 9)), 1.5);
  EXPECT_EQ(reply.plan.hop_nominal_time_s.size(), 2u);  // the goal has no hop
  EXPECT_EQ(reply.success_probability.at(7), 0.5);
  EXPECT_EQ(reply.time_to_goal_s.at(4), 12.5);
  EXPECT_TRUE(reply.plan.states.empty());  // the caller's roadmap gives the positions
}

TEST(PlanConversions, AFailedReplyKeepsItsStatusAndABadReplyIsNamed)
{
  uav_mdp_nav::Plan::Response response;
  setFailure(core::PlannerStatus::BadGoal, "goal_state: 99 is not a state of the roadmap", &response);
  EXPECT_FALSE(response.success);
  EXPECT_EQ(response.status, uav_mdp_nav::Plan::Response::BAD_GOAL);
  const core::PlanReply reply = fromMsg(response);
  EXPECT_EQ(reply.status, core::PlannerStatus::BadGoal);
  EXPECT_EQ(reply.message, "goal_state: 99 is not a state of the roadmap");

  response.status = 42;
  try
  {
    fromMsg(response);
    FAIL() << "an unknown status was accepted";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("'status' 42"), std::string::npos) << e.what();
  }
  toResponse(pathFourSevenNine(), &response);
  response.policy_turn_time_s.pop_back();
  try
  {
    fromMsg(response);
    FAIL() << "unequal policy arrays were accepted";
  }
  catch (const std::invalid_argument& e)
  {
    EXPECT_NE(std::string(e.what()).find("'policy_turn_time_s'"), std::string::npos) << e.what();
  }
}

TEST(PlanConversions, EachPolicyHopsProbabilityIsTheReplanningPriorAndOverridesAreChecked)
{
  uav_mdp_nav::Plan::Response response;
  toResponse(pathFourSevenNine(), &response);
  EXPECT_EQ(response.policy_hop_probability[0], 0.9);
  const core::PlanReply reply = fromMsg(response);
  EXPECT_EQ(reply.plan.hop_success_probability.at(core::hopKey(4, 7)), 0.9);
  EXPECT_EQ(reply.plan.hop_success_probability.at(core::hopKey(7, 9)), 0.5);
  EXPECT_EQ(reply.plan.hop_success_probability.size(), 2u);  // the goal has no hop
  response.policy_hop_probability.clear();                   // an older planner: no priors, still a plan
  EXPECT_TRUE(fromMsg(response).plan.hop_success_probability.empty());

  uav_mdp_nav::Plan srv;
  setHopOverrides({{4, 7, 0.25}, {7, 9, 0.5}}, &srv);
  std::vector<core::HopOverride> overrides;
  std::string error;
  ASSERT_TRUE(hopOverridesFromMsg(srv.request, &overrides, &error)) << error;
  ASSERT_EQ(overrides.size(), 2u);
  EXPECT_EQ(overrides[1].from, 7);
  EXPECT_EQ(overrides[1].to, 9);
  EXPECT_EQ(overrides[0].probability, 0.25);
  srv.request.override_p.pop_back();
  EXPECT_FALSE(hopOverridesFromMsg(srv.request, &overrides, &error));
  EXPECT_EQ(error, "plan request: 'override_from', 'override_to' and 'override_p' have 2, 2 and 1 entries");
  srv.request.override_p = {0.25, -0.1};
  EXPECT_FALSE(hopOverridesFromMsg(srv.request, &overrides, &error));
  EXPECT_EQ(error.find("plan request: 'override_p[1]' must be in [0, 1], got -0.1"), 0u) << error;
}
