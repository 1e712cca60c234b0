// Rollouts that fly what the mission flies: every outcome of a hop rollout (success, collision, miss re-attached as
// the supervisor attaches, lost localization by the supervisor's hold, timeout), and the phase-risk tables (the turn
// in place at a state, the final alignment and settle at the goal).
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "uav_mdp_nav/core/estimation/phase_continuation.h"
#include "uav_mdp_nav/core/estimation/phase_risk_estimation.h"
#include "uav_mdp_nav/core/estimation/roadmap_estimation.h"
#include "uav_mdp_nav/core/estimation/roadmap_transitions_file.h"
#include "uav_mdp_nav/core/estimation/transition_cache.h"
#include "uav_mdp_nav/core/estimation/transition_estimator.h"
#include "uav_mdp_nav/core/map/line_of_sight.h"

#include "estimator_test_support.h"
#include "paper_room.h"
#include "temp_dir.h"

namespace
{
using namespace uav_mdp_nav::core;

std::shared_ptr<const MarkerMap> noMarkers()
{
  return std::make_shared<const MarkerMap>("DICT_4X4_50", std::vector<MarkerPose>{});
}

/// paper_room's EKF rollouts at high noise (eta 0.2, sigma 0.05) from the measured hop start's defaults.
TransitionEstimatorParams highNoiseEkf(std::shared_ptr<const MarkerMap> markers, int samples)
{
  TransitionEstimatorParams params;
  params.samples = samples;
  params.belief_model = BeliefModel::Ekf;
  params.ekf_rollout.markers = std::move(markers);
  params.ekf_rollout.heading_aimed_by_belief = true;
  params.noise.eta_v = params.noise.eta_w = 0.2;
  params.noise.sigma_v = params.noise.sigma_w = 0.05;
  return params;
}

int sumOf(const PhaseRiskCell& c)
{
  return c.successes + c.collisions + c.lost_localization + c.timeouts;
}

int reattachedOf(const HopEstimate& e)
{
  int total = 0;
  for (const ReattachCount& r : e.reattached)
  {
    total += r.count;
  }
  return total;
}

/// The hops of paper_room between the listed states (both directions).
std::vector<Hop> hopsAmong(const Roadmap& roadmap, const std::set<int>& states)
{
  std::vector<Hop> hops;
  for (const Hop& h : directedHops(roadmap))
  {
    if (states.count(h.from) != 0 && states.count(h.to) != 0)
    {
      hops.push_back(h);
    }
  }
  return hops;
}

const PhaseState& stateOf(const std::vector<PhaseState>& states, int id)
{
  for (const PhaseState& s : states)
  {
    if (s.id == id)
    {
      return s;
    }
  }
  throw std::runtime_error("no state " + std::to_string(id));
}

void expectSameCell(const PhaseRiskCell& a, const PhaseRiskCell& b)
{
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(a.successes, b.successes);
  EXPECT_EQ(a.collisions, b.collisions);
  EXPECT_EQ(a.lost_localization, b.lost_localization);
  EXPECT_EQ(a.timeouts, b.timeouts);
  EXPECT_TRUE(a.mean_time_s == b.mean_time_s || (std::isnan(a.mean_time_s) && std::isnan(b.mean_time_s)));
}

void expectSameTables(const PhaseRisks& a, const PhaseRisks& b)
{
  std::vector<std::pair<const PhaseRiskTable*, const PhaseRiskTable*>> tables = {{&a.turn, &b.turn},
                                                                                 {&a.final_align, &b.final_align}};
  for (const auto& [origins_a, origins_b] :
       {std::pair{&a.turn_by_origin, &b.turn_by_origin}, std::pair{&a.final_align_by_origin, &b.final_align_by_origin}})
  {
    ASSERT_EQ(origins_a->size(), origins_b->size());
    for (const auto& [from, table] : *origins_a)
    {
      ASSERT_EQ(origins_b->count(from), 1u) << "from " << from;
      tables.push_back({&table, &origins_b->at(from)});
    }
  }
  for (const auto& [table_a, table_b] : tables)
  {
    ASSERT_EQ(table_a->bins(), table_b->bins());
    ASSERT_EQ(table_a->cells().size(), table_b->cells().size());
    for (const auto& [state, row] : table_a->cells())
    {
      for (int bin = 0; bin < table_a->bins(); ++bin)
      {
        const PhaseRiskCell* other = table_b->find(state, bin);
        ASSERT_NE(other, nullptr) << "state " << state << " bin " << bin;
        expectSameCell(row[bin], *other);
      }
    }
  }
}

void expectSameHops(const std::vector<HopEstimate>& a, const std::vector<HopEstimate>& b)
{
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
  {
    EXPECT_EQ(a[i].successes, b[i].successes);
    EXPECT_EQ(a[i].collisions, b[i].collisions);
    EXPECT_EQ(a[i].misses, b[i].misses);
    EXPECT_EQ(a[i].lost_localization, b[i].lost_localization);
    EXPECT_EQ(a[i].timeouts, b[i].timeouts);
    ASSERT_EQ(a[i].reattached.size(), b[i].reattached.size());
    for (std::size_t k = 0; k < a[i].reattached.size(); ++k)
    {
      EXPECT_EQ(a[i].reattached[k].state, b[i].reattached[k].state);
      EXPECT_EQ(a[i].reattached[k].count, b[i].reattached[k].count);
    }
  }
}
}  // namespace

// Dead reckoning from a 6 cm / 0.03 rad start at high noise: misses are re-attached by the supervisor's rule (the
// state nearest to the belief within attach_radius_m: the hop's target or one of the roadmap's states near it), and
// every rollout is counted once.
TEST(PhaseRiskEstimation, HopOutcomesSumToSamplesAndMissesReattachToNeighbours)
{
  const uav_mdp_nav::test::PaperRoom& room = uav_mdp_nav::test::paperRoom();
  TransitionEstimatorParams params = highNoiseEkf(noMarkers(), 60);
  params.ekf_rollout.initial_position_std_m = 0.06;
  params.ekf_rollout.initial_heading_std_rad = 0.03;
  const std::vector<Hop> hops = hopsAmong(room.roadmap, {0, 1, 2, 3, 6, 9, 10, 27});
  ASSERT_GE(hops.size(), 8u);
  const std::vector<HopEstimate> estimates = estimateTransitions(room.field, hops, params);
  int misses = 0;
  int reattached = 0;
  for (const HopEstimate& e : estimates)
  {
    EXPECT_EQ(e.successes + e.collisions + e.misses + e.lost_localization + e.timeouts, e.samples)
        << e.from << " -> " << e.to;
    EXPECT_LE(reattachedOf(e), e.misses);
    misses += e.misses;
    reattached += reattachedOf(e);
    const RoadmapNode& target = room.roadmap.node(e.to);
    for (const ReattachCount& r : e.reattached)
    {
      EXPECT_GT(r.count, 0);
      ASSERT_TRUE(room.roadmap.hasNode(r.state)) << r.state;
      const RoadmapNode& at = room.roadmap.node(r.state);
      // The belief ended near s' (the controller arrived there by it): within attach_radius_m of it, and the state
      // nearest to it no farther from s' than twice that.
      EXPECT_LE(std::hypot(at.x - target.x, at.y - target.y),
                2.0 * params.supervision.supervisor.follower.attach_radius_m)
          << e.from << " -> " << e.to << " re-attached to " << r.state;
    }
  }
  EXPECT_GT(misses, 0);
  EXPECT_GT(reattached, 0);
  EXPECT_GE(reattached, misses * 9 / 10);  // a belief arrived at s' is almost always within reach of a state
}

// EKF rollouts under the supervisor with the phases estimated fly each successful hop rollout on at s' into a turn
// to face a hop out of s' and (from a copy) into the final alignment. The tables of s' are the sums over the hops
// into it, every bin filled.
TEST(PhaseRiskEstimation, EkfPhasesAreFlownOnFromEachArrival)
{
  const uav_mdp_nav::test::PaperRoom& room = uav_mdp_nav::test::paperRoom();
  TransitionEstimatorParams params = highNoiseEkf(room.markers, 40);
  ASSERT_TRUE(phasesFlownOn(params));
  const std::vector<Hop> hops = hopsAmong(room.roadmap, {11, 13, 17, 16, 21});
  ASSERT_GE(hops.size(), 8u);
  const std::vector<HopEstimate> estimates = estimateTransitions(room.field, hops, params);
  const int bins = params.supervision.phase_turn_bins;
  std::map<int, int> turns_into, aligns_into;
  for (const HopEstimate& e : estimates)
  {
    ASSERT_EQ(static_cast<int>(e.turn_after.size()), bins) << e.from << " -> " << e.to;
    ASSERT_EQ(static_cast<int>(e.final_align_after.size()), bins);
    int turns = 0, aligns = 0;
    for (int bin = 0; bin < bins; ++bin)
    {
      EXPECT_EQ(sumOf(e.turn_after[bin]), e.turn_after[bin].samples);
      EXPECT_EQ(sumOf(e.final_align_after[bin]), e.final_align_after[bin].samples);
      turns += e.turn_after[bin].samples;
      aligns += e.final_align_after[bin].samples;
    }
    // Every arrival turns (each of these states has hops out of it) and aligns, half of them in bin 0 (no goal
    // heading).
    EXPECT_EQ(turns, e.successes) << e.from << " -> " << e.to;
    EXPECT_EQ(aligns, e.successes);
    EXPECT_GE(e.final_align_after[0].samples, e.successes / 3);
    turns_into[e.to] += turns;
    aligns_into[e.to] += aligns;
  }
  const PhaseRisks risks = phaseRisksFromHops(estimates, bins);
  for (const auto& [state, turns] : turns_into)
  {
    int flown = 0;
    for (int bin = 0; bin < bins; ++bin)
    {
      const PhaseRiskCell* cell = risks.turn.find(state, bin);
      ASSERT_NE(cell, nullptr) << state << " bin " << bin;  // filled from a flown bin where nobody turned by it
      EXPECT_GT(cell->samples, 0);
    }
    for (const HopEstimate& e : estimates)
    {
      flown += e.to == state ? e.turn_after[0].samples : 0;
    }
    if (flown > 0)
    {
      EXPECT_EQ(risks.turn.find(state, 0)->samples, flown);
    }
    EXPECT_GT(turns, 0);
    EXPECT_GT(aligns_into[state], 0);
  }
  // The same tallies on one thread or two (each hop's rollouts, and the phases flown on from them, are seeded).
  TransitionEstimatorParams one_thread = params;
  one_thread.threads = 1;
  TransitionEstimatorParams two_threads = params;
  two_threads.threads = 2;
  const PhaseRisks one = phaseRisksFromHops(estimateTransitions(room.field, hops, one_thread), bins);
  const PhaseRisks two = phaseRisksFromHops(estimateTransitions(room.field, hops, two_threads), bins);
  expectSameTables(one, two);
  EXPECT_FALSE(one.turn_by_origin.empty());
  expectSameTables(one, phaseRisksFromJson(phaseRisksToJson(one)));  // the cache's and the transitions file's JSON
  // The Gauss-Markov model is not flown on: it has no filter to carry over.
  TransitionEstimatorParams markov = params;
  markov.belief_model = BeliefModel::GaussMarkov;
  EXPECT_FALSE(phasesFlownOn(markov));
}

// The tables from the hops: per arrival state the sum of the hops into it; a bin nobody flew copies the nearest
// flown bin, the larger turn on a tie.
TEST(PhaseRiskEstimation, TablesFromHopsSumPerArrivalAndFillTheBinsNobodyFlew)
{
  const auto cell = [](int samples, int successes, double time_s)
  {
    PhaseRiskCell c;
    c.samples = samples;
    c.successes = successes;
    c.collisions = samples - successes;
    c.mean_time_s = time_s;
    return c;
  };
  HopEstimate a, b, elsewhere;
  a.to = b.to = 7;
  elsewhere.to = 8;
  for (HopEstimate* e : {&a, &b, &elsewhere})
  {
    e->turn_after.resize(4);
    e->final_align_after.resize(4);
  }
  a.turn_after[1] = cell(10, 8, 2.0);
  b.turn_after[1] = cell(30, 30, 4.0);
  b.turn_after[3] = cell(5, 1, 6.0);
  elsewhere.turn_after[0] = cell(3, 0, 0.0);
  const PhaseRisks risks = phaseRisksFromHops({a, b, elsewhere}, 4);
  const PhaseRiskCell* one = risks.turn.find(7, 1);
  ASSERT_NE(one, nullptr);
  EXPECT_EQ(one->samples, 40);
  EXPECT_EQ(one->successes, 38);
  EXPECT_DOUBLE_EQ(one->mean_time_s, (8 * 2.0 + 30 * 4.0) / 38);
  EXPECT_EQ(risks.turn.find(7, 0)->samples, 40);  // nearest flown: bin 1
  EXPECT_EQ(risks.turn.find(7, 2)->samples, 5);   // bins 1 and 3 equally near: the larger turn
  EXPECT_EQ(risks.turn.find(7, 3)->samples, 5);
  EXPECT_EQ(risks.turn.find(8, 2)->successes, 0);
  EXPECT_EQ(risks.final_align.find(7, 0), nullptr);  // nothing flown: no cell, no risk priced
  EXPECT_DOUBLE_EQ(risks.final_align.successProbability(7, 0.0), 1.0);

  // A drone that arrived by a hop with enough rollouts in the bin is priced by that hop's own cell; with fewer, or
  // from an unknown origin, or with the heading unknown, by the state's.
  a.from = 1;
  b.from = 2;
  const PhaseRisks by_origin = phaseRisksFromHops({a, b, elsewhere}, 4);
  const double turn_30 = M_PI / 4 * 1.5;                              // bin 1
  EXPECT_DOUBLE_EQ(by_origin.turnSuccess(2, 7, turn_30), 1.0);        // b's 30 of 30
  EXPECT_DOUBLE_EQ(by_origin.turnSuccess(1, 7, turn_30), 38.0 / 40);  // a's 10 < kMinOriginSamples: pooled
  EXPECT_DOUBLE_EQ(by_origin.turnSuccess(-1, 7, turn_30), 38.0 / 40);
  EXPECT_DOUBLE_EQ(by_origin.turnSuccess(2, 7, std::nan("")), 1.0 / 5);  // the worst pooled bin
}

// The supervisor's timeout rule counts a rollout that does not arrive in time as a timeout; Algorithm 1's rule
// (time_limit_factor, the paper preset's) has neither timeouts nor holds.
TEST(PhaseRiskEstimation, TimeoutRuleIsDeclaredAndAlgorithmOnesRuleHasNoTimeoutsOrHolds)
{
  TransitionEstimatorParams params = highNoiseEkf(noMarkers(), 60);
  params.supervision.supervisor.max_position_std_m = 0.05;
  params.supervision.supervisor.localization_recovery_timeout_s = 1.0;
  const Hop h{0, 1, 0.0, 0.0, 3.0, 0.0};
  const HopEstimate supervised = estimateHop(FreeSpace{}, h, params);
  EXPECT_GT(supervised.lost_localization, 0);
  params.supervision.hop_timeout_rule = HopTimeoutRule::TimeLimitFactor;
  const HopEstimate paper = estimateHop(FreeSpace{}, h, params);
  EXPECT_EQ(paper.lost_localization, 0);
  EXPECT_EQ(paper.timeouts, 0);
  EXPECT_EQ(paper.successes + paper.collisions + paper.misses, paper.samples);
  EXPECT_DOUBLE_EQ(hopTimeLimit(params, 4.0), params.time_limit_factor * 4.0);
  params.supervision.hop_timeout_rule = HopTimeoutRule::Supervisor;
  EXPECT_DOUBLE_EQ(hopTimeLimit(params, 4.0), params.supervision.supervisor.follower.min_hop_timeout_s);
  EXPECT_DOUBLE_EQ(hopTimeLimit(params, 40.0), params.supervision.supervisor.follower.hop_time_factor * 40.0);
}

// No marker in view: the filter dead-reckons, its covariance grows past max_position_std_m, the supervisor holds
// (the drone hovers) and, with nothing to see, gives up after localization_recovery_timeout_s. With markers ahead
// (out of range for the first metre) the same hop rarely loses localization.
TEST(PhaseRiskEstimation, LostLocalizationIsCountedOnARouteWithNoMarkerInView)
{
  TransitionEstimatorParams params = highNoiseEkf(noMarkers(), 80);
  params.supervision.supervisor.max_position_std_m = 0.06;
  params.supervision.supervisor.localization_recovery_timeout_s = 2.0;
  const Hop h{0, 1, 0.0, 0.0, 3.0, 0.0};
  const HopEstimate blind = estimateHop(FreeSpace{}, h, params);
  EXPECT_GE(blind.lost_localization, blind.samples / 2) << blind.successes << " successes";
  EXPECT_EQ(blind.successes + blind.collisions + blind.misses + blind.lost_localization + blind.timeouts,
            blind.samples);
  params.ekf_rollout.markers = wallAhead();
  const HopEstimate seen = estimateHop(FreeSpace{}, h, params);
  EXPECT_LE(seen.lost_localization, blind.lost_localization / 10) << blind.lost_localization << " blind";
  EXPECT_GT(seen.successes, blind.successes);
}

// At high noise the turn in place moves the drone (the controller acts on a belief that is off by a few cm, and the
// noise of eq. 3-4 moves it while it turns): next to paper_room's west wall (state 1, 0.39 m clearance) a half turn
// collides far more often than in the open (state 0, 0.89 m).
TEST(PhaseRiskEstimation, TurnRiskNextToAWallExceedsTheOpenAtHighNoise)
{
  const uav_mdp_nav::test::PaperRoom& room = uav_mdp_nav::test::paperRoom();
  TransitionEstimatorParams params = highNoiseEkf(room.markers, 150);
  params.ekf_rollout.line_of_sight = mapLineOfSight(room.map);
  const std::vector<PhaseState> states = phaseStates(directedHops(room.roadmap));
  const PhaseRiskTable bins(params.supervision.phase_turn_bins);
  const int last = bins.bins() - 1;
  const PhaseRiskCell wall =
      estimatePhaseCell(room.field, stateOf(states, 1), MissionPhase::Turn, bins.binCentre(last), last, params);
  const PhaseRiskCell open =
      estimatePhaseCell(room.field, stateOf(states, 0), MissionPhase::Turn, bins.binCentre(last), last, params);
  EXPECT_EQ(sumOf(wall), wall.samples);
  EXPECT_EQ(sumOf(open), open.samples);
  double wall_low, wall_high, open_low, open_high;
  wilsonInterval(wall.successes, wall.samples, 1.96, &wall_low, &wall_high);
  wilsonInterval(open.successes, open.samples, 1.96, &open_low, &open_high);
  EXPECT_LT(wall_high, open_low) << "wall " << wall.probability() << ", open " << open.probability();
  EXPECT_GT(wall.collisions, 0);
  EXPECT_GT(wall.mean_time_s, 0.0);

  // A small turn is safer than a half turn at the wall.
  const PhaseRiskCell small =
      estimatePhaseCell(room.field, stateOf(states, 1), MissionPhase::Turn, bins.binCentre(0), 0, params);
  EXPECT_GT(small.probability(), wall.probability());
}

// The tables do not depend on the thread count; the progress counts every cell; the final alignment adds the
// settle window to the turn (it never takes less time than the turn).
TEST(PhaseRiskEstimation, TablesAreTheSameForOneOrTwoThreads)
{
  const uav_mdp_nav::test::PaperRoom& room = uav_mdp_nav::test::paperRoom();
  TransitionEstimatorParams params = highNoiseEkf(room.markers, 40);
  params.ekf_rollout.line_of_sight = mapLineOfSight(room.map);
  params.supervision.phase_turn_bins = 3;
  const std::vector<Hop> hops = hopsAmong(room.roadmap, {0, 1, 2, 5});
  params.threads = 1;
  std::size_t last_done = 0, last_total = 0;
  const PhaseRisks one = estimatePhaseRisks(room.field, hops, params,
                                            [&](std::size_t done, std::size_t total)
                                            {
                                              last_done = std::max(last_done, done);
                                              last_total = total;
                                            });
  EXPECT_EQ(last_total, 2 * phaseStates(hops).size() * 3);
  EXPECT_EQ(last_done, last_total);
  params.threads = 2;
  const PhaseRisks two = estimatePhaseRisks(room.field, hops, params);
  expectSameTables(one, two);
  for (const auto& [state, row] : one.turn.cells())
  {
    for (int bin = 0; bin < 3; ++bin)
    {
      EXPECT_EQ(sumOf(row[bin]), row[bin].samples);
      const PhaseRiskCell* align = one.final_align.find(state, bin);
      ASSERT_NE(align, nullptr);
      EXPECT_EQ(sumOf(*align), align->samples);
      if (align->successes > 0 && row[bin].successes > 0)
      {
        EXPECT_GT(align->mean_time_s, row[bin].mean_time_s + 0.9 * params.supervision.supervisor.final_settle_s);
      }
    }
  }
  // The hops' re-attachments do not depend on the threads either.
  TransitionEstimatorParams blind = highNoiseEkf(noMarkers(), 30);
  blind.ekf_rollout.initial_position_std_m = 0.06;
  blind.threads = 1;
  const std::vector<HopEstimate> a = estimateTransitions(room.field, hops, blind);
  blind.threads = 2;
  const std::vector<HopEstimate> b = estimateTransitions(room.field, hops, blind);
  expectSameHops(a, b);
}

// estimateRoadmap stores the new counts, the re-attachments and both tables with the cache entry and reads them back
// unchanged; an entry without the tables is recomputed. The roadmap file with transitions carries them too.
TEST(PhaseRiskEstimation, CacheAndTransitionsFileRoundTripEveryNewField)
{
  const uav_mdp_nav::test::PaperRoom& room = uav_mdp_nav::test::paperRoom();
  TransitionEstimatorParams params;
  params.samples = 12;
  params.supervision.phase_samples = 6;
  params.noise.eta_v = params.noise.eta_w = 0.3;
  params.noise.sigma_v = params.noise.sigma_w = 0.1;
  params.threads = 2;
  const TransitionCache cache(uav_mdp_nav::test::freshTestDirectory("phase_cache"));
  const RoadmapEstimate fresh = estimateRoadmap(room.field, room.yaml, room.map, room.roadmap, params, &cache);
  ASSERT_FALSE(fresh.from_cache);
  ASSERT_FALSE(fresh.phase_risks.turn.empty());
  int failures = 0;
  for (const HopEstimate& e : fresh.estimates)
  {
    failures += e.collisions + e.misses + e.timeouts;
  }
  EXPECT_GT(failures, 0);  // something to round-trip
  const RoadmapEstimate again = estimateRoadmap(room.field, room.yaml, room.map, room.roadmap, params, &cache);
  ASSERT_TRUE(again.from_cache);
  expectSameHops(fresh.estimates, again.estimates);
  expectSameTables(fresh.phase_risks, again.phase_risks);

  // An entry stored without the tables (phases off) is a different key; with the tables asked for, a stored entry
  // that lacks them is recomputed.
  cache.store(fresh.cache_key, fresh.estimates);
  const RoadmapEstimate recomputed = estimateRoadmap(room.field, room.yaml, room.map, room.roadmap, params, &cache);
  EXPECT_FALSE(recomputed.from_cache);
  ASSERT_EQ(recomputed.warnings.size(), 1u);
  EXPECT_NE(recomputed.warnings[0].find("no phase risks"), std::string::npos) << recomputed.warnings[0];
  TransitionEstimatorParams off = params;
  off.supervision.estimate_phases = false;
  EXPECT_NE(transitionCacheKey(room.yaml, room.map, room.roadmap, off, room.field.footprintRadius()), fresh.cache_key);

  const std::string path = uav_mdp_nav::test::freshTestDirectory("phase_file") + ".yaml";
  saveRoadmapWithTransitions(path, room.roadmap, fresh.estimates, fresh.phase_risks);
  PhaseRisks read_risks;
  const std::vector<HopEstimate> read = loadRoadmapTransitions(path, &read_risks);
  expectSameHops(fresh.estimates, read);
  expectSameTables(fresh.phase_risks, read_risks);
  EXPECT_EQ(Roadmap::load(path).nodeCount(), room.roadmap.nodeCount());
}

TEST(PhaseRiskEstimation, DeclaredParametersAreValidated)
{
  TransitionEstimatorParams params;
  EXPECT_TRUE(params.validate().empty()) << params.validate();
  EXPECT_TRUE(params.supervision.estimate_phases);
  EXPECT_EQ(params.supervision.phase_turn_bins, 6);
  EXPECT_EQ(params.supervision.hop_timeout_rule, HopTimeoutRule::Supervisor);
  params.supervision.phase_turn_bins = 0;
  EXPECT_NE(params.validate().find("phase_turn_bins"), std::string::npos) << params.validate();
  params.supervision.phase_turn_bins = 6;
  params.supervision.phase_samples = -1;
  EXPECT_NE(params.validate().find("phase_samples"), std::string::npos) << params.validate();
  params.supervision.phase_samples = 0;
  params.supervision.supervisor.max_position_std_m = 0.0;
  EXPECT_NE(params.validate().find("max_position_std_m"), std::string::npos) << params.validate();
}
