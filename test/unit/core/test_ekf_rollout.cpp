// Algorithm 1 with the EKF in every rollout (BeliefModel::Ekf): the controller acts on the belief of the EKF fed by
// 4 Hz velocity readings and ideal marker observations; collisions and arrival are judged on the true pose.
#include <cmath>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "uav_mdp_nav/core/map/footprint_collision.h"
#include "uav_mdp_nav/core/localization/ideal_observation_sampler.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"
#include "uav_mdp_nav/core/planning/roadmap_graph.h"
#include "uav_mdp_nav/core/localization/timed_ekf.h"
#include "uav_mdp_nav/core/estimation/transition_estimator.h"

#include "estimator_test_support.h"
#include "paper_room.h"

namespace
{
using namespace uav_mdp_nav::core;

Hop hop(int from, int to, double x0, double y0, double x1, double y1)
{
  return {from, to, x0, y0, x1, y1};
}

std::shared_ptr<const MarkerMap> noMarkers()
{
  return std::make_shared<const MarkerMap>("DICT_4X4_50", std::vector<MarkerPose>{});
}

TransitionEstimatorParams ekfParams(std::shared_ptr<const MarkerMap> markers)
{
  TransitionEstimatorParams params;
  params.samples = 200;
  params.belief_model = BeliefModel::Ekf;
  params.ekf_rollout.markers = std::move(markers);
  return params;
}

}  // namespace

TEST(EkfRollout, BeliefModelNamesRoundTrip)
{
  for (BeliefModel model : {BeliefModel::GaussMarkov, BeliefModel::Exact, BeliefModel::Ekf})
  {
    BeliefModel parsed = BeliefModel::GaussMarkov;
    ASSERT_TRUE(parseBeliefModel(toString(model), &parsed));
    EXPECT_EQ(parsed, model);
  }
  BeliefModel untouched = BeliefModel::Exact;
  EXPECT_FALSE(parseBeliefModel("kalman", &untouched));
  EXPECT_EQ(untouched, BeliefModel::Exact);
  EXPECT_EQ(TransitionEstimatorParams{}.belief_model, BeliefModel::GaussMarkov);  // the shipped default
}

TEST(EkfRollout, ExactIsGaussMarkovWithTheErrorOffAndIgnoresIt)
{
  TransitionEstimatorParams exact;
  exact.samples = 50;
  exact.belief_model = BeliefModel::Exact;  // estimation_error keeps its planning default, unused
  TransitionEstimatorParams off = exact;
  off.belief_model = BeliefModel::GaussMarkov;
  off.estimation_error = EstimationErrorParams{};
  const Hop h = hop(0, 1, 0, 0, 3, 0);
  const HopEstimate a = estimateHop(Corridor{0.02}, h, exact);
  const HopEstimate b = estimateHop(Corridor{0.02}, h, off);
  EXPECT_EQ(a.successes, b.successes);
  EXPECT_EQ(a.collisions, b.collisions);
  EXPECT_EQ(a.mean_time_s, b.mean_time_s);
}

TEST(EkfRollout, ExtrapolatedPoseIsTheExtrapolatedFiltersMeanBitForBit)
{
  TimedEkf filter(rolloutFilterDefaults());
  filter.initialize({1.0, 2.0, 0.3}, Eigen::Matrix3d::Identity() * 0.01, 0.0);
  filter.addVelocityReading(0.25, {0.35, 0.2});
  for (double t : {0.25, 0.26, 0.3, 0.37, 0.5, 1.3})
  {
    const Pose2D full = filter.extrapolatedTo(t).pose();
    const Pose2D fast = filter.extrapolatedPoseTo(t);
    EXPECT_EQ(full.x, fast.x) << t;
    EXPECT_EQ(full.y, fast.y) << t;
    EXPECT_EQ(full.theta, fast.theta) << t;
  }
}

// The sampler's cheap pre-tests (range, field of view) never change what it returns: against the exact tests
// alone, on 3,000 random poses of paper_room (walls hiding markers), the same observations bit for bit.
TEST(EkfRollout, IdealObservationPreTestsChangeNothing)
{
  const uav_mdp_nav::test::PaperRoom& room = uav_mdp_nav::test::paperRoom();
  const OccupancyMap& map = room.map;
  const MarkerMap& markers = *room.markers;
  const LineOfSightFn line_of_sight = mapLineOfSight(map);
  const IdealObservationParams params;
  RandomSource poses(3);
  std::vector<MarkerObservation> fast;
  long observed = 0;
  for (int i = 0; i < 3000; ++i)
  {
    const Pose2D truth{-1.0 + 6.0 * poses.uniform01(), -1.0 + 8.0 * poses.uniform01(),
                       -M_PI + 2.0 * M_PI * poses.uniform01()};
    RandomSource a(i), b(i);
    sampleIdealObservations(truth, markers, params, a, line_of_sight, &fast);
    std::vector<MarkerObservation> exact;
    for (const MarkerPose& m : markers.markers())
    {
      const Eigen::Vector2d z = observation::predict(truth, {m.x, m.y});
      const double incidence = observation::incidenceAngle(m.x, m.y, m.yaw, truth.x, truth.y);
      if (std::abs(z(1)) > params.half_fov_rad || z(0) > params.max_range_m || incidence > params.max_incidence_rad ||
          !line_of_sight(truth.x, truth.y, m.x + params.occlusion_margin_m * std::cos(m.yaw),
                         m.y + params.occlusion_margin_m * std::sin(m.yaw)))
      {
        continue;
      }
      MarkerObservation o;
      o.id = m.id;
      o.covariance = observation::noiseCovariance(params.noise, z(0), incidence);
      o.range_m = z(0) + b.standardNormal() * std::sqrt(o.covariance(0, 0));
      o.bearing_rad = wrapAngle(z(1) + b.standardNormal() * std::sqrt(o.covariance(1, 1)));
      exact.push_back(o);
    }
    ASSERT_EQ(fast.size(), exact.size()) << i;
    for (std::size_t k = 0; k < exact.size(); ++k)
    {
      EXPECT_EQ(fast[k].id, exact[k].id);
      EXPECT_EQ(fast[k].range_m, exact[k].range_m);
      EXPECT_EQ(fast[k].bearing_rad, exact[k].bearing_rad);
    }
    observed += static_cast<long>(exact.size());
  }
  EXPECT_GT(observed, 2000);  // about one marker per pose: the comparison is not empty
}

TEST(EkfRollout, AFreeHopInViewOfMarkersSucceedsAndTheBeliefStaysClose)
{
  const TransitionEstimatorParams params = ekfParams(wallAhead());
  const HopEstimate e = estimateHop(FreeSpace{}, hop(0, 1, 0, 0, 3, 0), params);
  EXPECT_GE(e.probability, 0.98);
  EXPECT_GT(e.mean_time_s, 0.8 * e.nominal_time_s);

  // One rollout by hand: observations were fused and the belief ends within a few cm of the truth.
  EkfRollout rollout(params.ekf_rollout);
  NoisyUnicycle motion(params.noise);
  RandomSource rng(7);
  motion.startRollout(rng);
  const Hop h = hop(0, 1, 0, 0, 3, 0);
  const EkfRolloutResult r = rollout.fly(hopStartPose(h), hopTargetPose(h), params.controller, params.dt_s, 60.0,
                                         motion, rng, [](double, const Pose2D&, const ControlOutput&) { return true; });
  EXPECT_TRUE(r.flight.arrived);
  EXPECT_GT(r.corrections_accepted, 50);
  EXPECT_LT(std::hypot(r.final_belief_error.x, r.final_belief_error.y), 0.1);
  EXPECT_LT(r.final_covariance(1, 1), 0.03 * 0.03);  // lateral std below the initial 3 cm
  EXPECT_LT(r.flight.final_error.position, params.margin_m);
}

// The camera 0.3 m ahead of base_link: the rollout samples its observations from the camera and its filter
// corrects from there, so the belief of base_link ends as close as with the camera at base_link. Were either side
// to ignore the mount, the belief would end about 0.3 m off.
TEST(EkfRollout, ACameraMountedAheadObservesFromTheCamera)
{
  TransitionEstimatorParams params = ekfParams(wallAhead());
  const Hop h = hop(0, 1, 0, 0, 3, 0);
  auto finalError = [&](const Pose2D& mount)
  {
    params.ekf_rollout.filter.ekf.camera_in_base = mount;
    EkfRollout rollout(params.ekf_rollout);
    NoisyUnicycle motion(params.noise);
    RandomSource rng(7);
    motion.startRollout(rng);
    const EkfRolloutResult r =
        rollout.fly(hopStartPose(h), hopTargetPose(h), params.controller, params.dt_s, 60.0, motion, rng,
                    [](double, const Pose2D&, const ControlOutput&) { return true; });
    EXPECT_TRUE(r.flight.arrived);
    EXPECT_GT(r.corrections_accepted, 50);
    return std::hypot(r.final_belief_error.x, r.final_belief_error.y);
  };
  const double at_base = finalError({});
  const double mounted = finalError({0.3, 0.0, 0.0});
  EXPECT_LT(at_base, 0.05);
  EXPECT_LT(mounted, 0.05);
}

TEST(EkfRollout, DeadReckoningIsRiskierThanFlyingInViewOfMarkersInANarrowPassage)
{
  const Hop h = hop(0, 1, 0, 0, 3, 0);
  TransitionEstimatorParams with = ekfParams(wallAhead());
  with.samples = 300;
  TransitionEstimatorParams without = with;
  without.ekf_rollout.markers = noMarkers();
  const HopEstimate seen = estimateHop(Corridor{0.07}, h, with);
  const HopEstimate blind = estimateHop(Corridor{0.07}, h, without);
  EXPECT_LT(blind.ci95_high, seen.ci95_low) << "blind " << blind.probability << ", seen " << seen.probability;

  // A line of sight that a wall always blocks is the same as no markers: nothing is observed.
  TransitionEstimatorParams walled = with;
  walled.ekf_rollout.line_of_sight = [](double, double, double, double) { return false; };
  const HopEstimate hidden = estimateHop(Corridor{0.07}, h, walled);
  EXPECT_EQ(hidden.successes, blind.successes);
  EXPECT_EQ(hidden.collisions, blind.collisions);
}

// In view of markers the belief stays within about a centimetre across the corridor, so only corridors a few
// millimetres to a few centimetres wide are graded (0.33, 0.78, 0.92, 1.00 measured for +-5, 10, 15, 30 mm).
TEST(EkfRollout, ProbabilityFallsAsTheCorridorNarrows)
{
  TransitionEstimatorParams params = ekfParams(wallAhead());
  params.samples = 300;
  const Hop h = hop(0, 1, 0, 0, 3, 0);
  double previous_high = 0.0;
  double previous = 0.0;
  for (double half_width : {0.005, 0.01, 0.015, 0.03})
  {
    const HopEstimate e = estimateHop(Corridor{half_width}, h, params);
    EXPECT_EQ(e.successes + e.collisions + e.misses, e.samples);
    EXPECT_GT(e.probability, previous) << "half width " << half_width;
    if (half_width < 0.02)
    {
      EXPECT_GT(e.ci95_low, previous_high) << "half width " << half_width;  // beyond the intervals
    }
    previous_high = e.ci95_high;
    previous = e.probability;
  }
  EXPECT_GE(previous, 0.98);
}

TEST(EkfRollout, SameSeedSameResultForOneOrTwoThreadsAndAnyOrder)
{
  TransitionEstimatorParams params = ekfParams(wallAhead());
  params.samples = 60;
  std::vector<Hop> hops;
  for (int i = 0; i < 6; ++i)
  {
    hops.push_back(hop(i, i + 1, 0, 0, 1.5 + 0.3 * i, 0.0));
  }
  expectReproducible(Corridor{0.01}, hops, params);
}

// The EKF model has its own copy of the sampling loop: adaptive mode stops early there too, and a full run agrees.
TEST(EkfRollout, AdaptiveModeStopsEarlyOnAClearHop)
{
  TransitionEstimatorParams params = ekfParams(wallAhead());
  params.samples = 400;
  params.adaptive = true;
  params.adaptive_ci_width = 0.1;
  const HopEstimate clear = estimateHop(FreeSpace{}, hop(0, 1, 0, 0, 3, 0), params);
  EXPECT_LT(clear.samples, 100);
  EXPECT_EQ(clear.samples % params.adaptive_batch, 0);
  EXPECT_LT(clear.ci95_high - clear.ci95_low, 0.1);
  const HopEstimate uncertain = estimateHop(Corridor{0.01}, hop(0, 1, 0, 0, 3, 0), params);
  EXPECT_GT(uncertain.samples, 100);
  params.adaptive = false;
  const HopEstimate full = estimateHop(Corridor{0.01}, hop(0, 1, 0, 0, 3, 0), params);
  EXPECT_EQ(full.samples, 400);
  EXPECT_GE(full.probability, uncertain.ci95_low - 0.05);
  EXPECT_LE(full.probability, uncertain.ci95_high + 0.05);
}

TEST(EkfRollout, WarmUpHoversAtTheStartAndChangesTheRollouts)
{
  TransitionEstimatorParams params = ekfParams(wallAhead());
  params.samples = 100;
  params.ekf_rollout.warmup_s = 2.0;
  const Hop h = hop(0, 1, 0, 0, 3, 0);
  const HopEstimate warm = estimateHop(Corridor{0.01}, h, params);
  EXPECT_EQ(warm.successes + warm.collisions + warm.misses, warm.samples);
  params.ekf_rollout.warmup_s = 0.0;
  const HopEstimate cold = estimateHop(Corridor{0.01}, h, params);
  EXPECT_NE(warm.successes * 1000 + warm.collisions, cold.successes * 1000 + cold.collisions);
}

// paper_room (walls hide markers). With the shipped markers the EKF keeps the belief within ~2 cm and even the
// 0.8 m west gap is safe; flying blind (dead reckoning from a 6 cm / 0.03 rad initial error) the crossings are
// graded by their width: the west gap below the 1.1 m middle one, beyond the intervals.
TEST(EkfRollout, PaperRoomBlindTheWestGapIsBelowTheMiddleGapWithMarkersBothAreSafe)
{
  const uav_mdp_nav::test::PaperRoom& room = uav_mdp_nav::test::paperRoom();
  const OccupancyMap& map = room.map;
  const DistanceFieldChecker& field = room.field;
  const Roadmap& roadmap = room.roadmap;
  std::vector<Hop> hops;
  for (const Hop& h : directedHops(roadmap))
  {
    if ((h.from == 8 && h.to == 12) || (h.from == 12 && h.to == 14) || (h.from == 9 && h.to == 27) ||
        (h.from == 27 && h.to == 16))
    {
      hops.push_back(h);
    }
  }
  ASSERT_EQ(hops.size(), 4u);
  TransitionEstimatorParams blind = ekfParams(noMarkers());
  blind.samples = 1000;
  blind.ekf_rollout.initial_position_std_m = 0.06;
  blind.ekf_rollout.initial_heading_std_rad = 0.03;
  const std::vector<HopEstimate> estimates = estimateTransitions(field, hops, blind);
  // Both hops of a crossing count: successes of the pair out of 2 x samples.
  const int west = estimateOf(estimates, 8, 12).successes + estimateOf(estimates, 12, 14).successes;
  const int middle = estimateOf(estimates, 9, 27).successes + estimateOf(estimates, 27, 16).successes;
  double west_low, west_high, middle_low, middle_high;
  wilsonInterval(west, 2 * blind.samples, 1.96, &west_low, &west_high);
  wilsonInterval(middle, 2 * blind.samples, 1.96, &middle_low, &middle_high);
  EXPECT_LT(west_high, middle_low) << "west " << west << ", middle " << middle << " of " << 2 * blind.samples;

  TransitionEstimatorParams seeing = ekfParams(room.markers);
  seeing.samples = 300;
  seeing.ekf_rollout.line_of_sight = mapLineOfSight(map);
  const std::vector<HopEstimate> seen = estimateTransitions(field, hops, seeing);
  for (const HopEstimate& e : seen)
  {
    EXPECT_GE(e.probability, 0.98) << e.from << " -> " << e.to;
  }
  EXPECT_GT(estimateOf(seen, 8, 12).probability, estimateOf(estimates, 8, 12).probability);
}

TEST(EkfRollout, ValidationNamesTheField)
{
  TransitionEstimatorParams params;
  params.belief_model = BeliefModel::Ekf;
  EXPECT_NE(params.validate().find("'markers'"), std::string::npos) << params.validate();
  params.ekf_rollout.markers = wallAhead();
  EXPECT_TRUE(params.validate().empty()) << params.validate();
  auto expectNamed = [&params](const std::string& field, const std::function<void(EkfRolloutParams&)>& change)
  {
    TransitionEstimatorParams bad = params;
    change(bad.ekf_rollout);
    const std::string error = bad.validate();
    EXPECT_NE(error.find(field), std::string::npos) << field << ": " << error;
    EXPECT_NE(error.find("ekf"), std::string::npos) << error;
    EXPECT_THROW(EkfRollout{bad.ekf_rollout}, std::invalid_argument) << field;
  };
  expectNamed("camera_rate_hz", [](auto& p) { p.camera_rate_hz = 0.0; });
  expectNamed("odometry_rate_hz", [](auto& p) { p.odometry_rate_hz = -4.0; });
  expectNamed("reading_noise_linear_mps", [](auto& p) { p.reading_noise_linear_mps = std::nan(""); });
  expectNamed("initial_position_std_m", [](auto& p) { p.initial_position_std_m = 0.0; });
  expectNamed("initial_heading_std_rad", [](auto& p) { p.initial_heading_std_rad = -0.1; });
  expectNamed("warmup_s", [](auto& p) { p.warmup_s = -1.0; });
  expectNamed("max_range_m", [](auto& p) { p.observations.max_range_m = 0.0; });
  expectNamed("half_fov_rad", [](auto& p) { p.observations.half_fov_rad = 4.0; });
  expectNamed("sigma_range_m", [](auto& p) { p.observations.noise.sigma_range_m = -0.01; });
  expectNamed("gate_chi2", [](auto& p) { p.filter.ekf.gate_chi2 = 0.0; });
  expectNamed("sigma_v", [](auto& p) { p.filter.ekf.motion_noise.sigma_v = -1.0; });
  // The EKF settings are not checked unless the model is on.
  TransitionEstimatorParams gauss_markov;
  gauss_markov.ekf_rollout.camera_rate_hz = 0.0;
  EXPECT_TRUE(gauss_markov.validate().empty());
}

// The EKF rollouts' outcomes for fixed seeds, pinned: four paper_room hops (two across the central wall's gap)
// from a start offset that makes some collide. Speedups of the rollout (the line of sight's strides, the
// prediction's one sincos) keep every rollout as it was, so these counts and mean times do not move.
TEST(EkfRollout, PaperRoomOutcomesForFixedSeedsArePinned)
{
  struct Pinned
  {
    int from, to, successes, collisions;
    double mean_time_s;
  };
  const std::vector<Pinned> pinned = {
      {0, 1, 60, 0, 8.4483333333333324},
      {2, 0, 58, 2, 8.9836206896551722},
      {6, 10, 38, 22, 9.5986842105263133},
      {10, 6, 41, 19, 9.2585365853658548},
  };
  const uav_mdp_nav::test::PaperRoom& room = uav_mdp_nav::test::paperRoom();
  std::vector<Hop> hops;
  for (const Hop& h : directedHops(room.roadmap))
  {
    for (const Pinned& p : pinned)
    {
      if (h.from == p.from && h.to == p.to)
      {
        hops.push_back(h);
      }
    }
  }
  ASSERT_EQ(hops.size(), pinned.size());
  TransitionEstimatorParams params = ekfParams(room.markers);
  params.ekf_rollout.line_of_sight = mapLineOfSight(room.map);
  params.ekf_rollout.start_offset_position_std_m = 0.15;
  params.ekf_rollout.start_offset_heading_std_rad = 0.1;
  params.samples = 60;
  params.threads = 2;
  const std::vector<HopEstimate> estimates = estimateTransitions(room.field, hops, params);
  ASSERT_EQ(estimates.size(), pinned.size());
  for (std::size_t i = 0; i < pinned.size(); ++i)
  {
    const HopEstimate& e = estimates[i];
    ASSERT_EQ(e.from, pinned[i].from);
    ASSERT_EQ(e.to, pinned[i].to);
    EXPECT_EQ(e.successes, pinned[i].successes) << e.from << " -> " << e.to;
    EXPECT_EQ(e.collisions, pinned[i].collisions) << e.from << " -> " << e.to;
    EXPECT_EQ(e.misses + e.lost_localization + e.timeouts, 0) << e.from << " -> " << e.to;
    EXPECT_NEAR(e.mean_time_s, pinned[i].mean_time_s, 1e-12) << e.from << " -> " << e.to;
  }
}
