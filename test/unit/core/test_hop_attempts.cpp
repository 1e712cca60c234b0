// Hop attempts from the executive's status sequence, their tallies, the Beta posterior and the posterior file
// (learning/hop_attempts.h).
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "temp_dir.h"
#include "uav_mdp_nav/core/estimation/roadmap_transitions_file.h"
#include "uav_mdp_nav/core/learning/hop_attempts.h"

namespace uav_mdp_nav
{
namespace core
{
namespace
{
StatusRecord status(double t, StatusPhase phase, int current, int next, int reattachments = 0)
{
  return {t, phase, current, next, reattachments};
}

TEST(HopAttempts, ArrivalReattachmentAbortAndCancel)
{
  using P = StatusPhase;
  const std::vector<StatusRecord> records = {
      status(0.0, P::Planning, -1, -1), status(1.0, P::Turning, 0, 1),
      status(2.0, P::Hopping, 0, 1),    status(3.0, P::Holding, 0, 1),      // a localization hold within the hop
      status(4.0, P::Hopping, 0, 1),    status(5.0, P::Turning, 1, 2),      // arrived at 1: success
      status(6.0, P::Hopping, 1, 2),    status(7.0, P::Turning, 3, 2, 1),   // missed, re-attached at 3: failure
      status(8.0, P::Hopping, 3, 2, 1), status(9.0, P::Aborted, 3, -1, 1),  // collision: failure
      status(10.0, P::Hopping, 0, 1),   status(11.0, P::Canceled, 0, -1),   // not counted
      status(12.0, P::Hopping, 1, 2),                                       // still hopping at the end: not counted
  };
  HopAttemptCounts counts;
  const std::vector<HopAttempt> attempts = extractHopAttempts(records, &counts);
  ASSERT_EQ(attempts.size(), 3u);
  EXPECT_EQ(counts.completed, 3);
  EXPECT_EQ(counts.canceled, 1);
  EXPECT_EQ(counts.unfinished, 1);
  EXPECT_TRUE(attempts[0].succeeded);
  EXPECT_EQ(attempts[0].from, 0);
  EXPECT_EQ(attempts[0].to, 1);
  EXPECT_DOUBLE_EQ(attempts[0].start_s, 2.0);
  EXPECT_DOUBLE_EQ(attempts[0].end_s, 5.0);
  EXPECT_FALSE(attempts[1].succeeded);
  EXPECT_EQ(attempts[1].ended_at_state, 3);
  EXPECT_FALSE(attempts[2].succeeded);
  EXPECT_EQ(attempts[2].from, 3);

  const std::vector<HopTally> tallies = tallyHopAttempts(attempts);
  ASSERT_EQ(tallies.size(), 3u);
  EXPECT_EQ(tallies[0].from, 0);
  EXPECT_EQ(tallies[0].successes, 1);
  EXPECT_EQ(tallies[1].from, 1);
  EXPECT_EQ(tallies[1].failures, 1);
}

TEST(HopAttempts, ArrivingAtTheGoalSucceeds)
{
  using P = StatusPhase;
  const std::vector<HopAttempt> attempts =
      extractHopAttempts({status(0.0, P::Hopping, 4, 5), status(1.0, P::FinalAlign, 5, -1)});
  ASSERT_EQ(attempts.size(), 1u);
  EXPECT_TRUE(attempts[0].succeeded);
}

TEST(HopAttempts, HopsOffTheRoadmapAreNamed)
{
  Roadmap roadmap;
  roadmap.addNode(0, 0.0, 0.0);
  roadmap.addNode(1, 1.0, 0.0);
  roadmap.addNode(2, 2.0, 0.0);
  roadmap.addEdge(0, 1);
  EXPECT_EQ(checkAttemptsOnRoadmap({{0, 1, 0.0, 1.0, true, 1}, {1, 0, 1.0, 2.0, true, 0}}, roadmap), "");
  EXPECT_NE(checkAttemptsOnRoadmap({{1, 2, 3.0, 4.0, true, 2}}, roadmap).find("hop 1 -> 2"), std::string::npos);
  EXPECT_NE(checkAttemptsOnRoadmap({{0, 7, 3.0, 4.0, true, 2}}, roadmap).find("hop 0 -> 7"), std::string::npos);
}

TEST(BetaPosterior, ConjugateUpdate)
{
  // Beta(20 * 0.9, 20 * 0.1) + 3 of 10: Beta(21, 9).
  const BetaPosterior p = betaPosterior(0.9, 20.0, 3, 10);
  EXPECT_DOUBLE_EQ(p.alpha, 21.0);
  EXPECT_DOUBLE_EQ(p.beta, 9.0);
  EXPECT_DOUBLE_EQ(p.mean, 0.7);
  // Beta(21, 9)'s 2.5 % and 97.5 % quantiles (numerical integration of its density).
  EXPECT_NEAR(p.ci95_low, 0.52762, 2e-5);
  EXPECT_NEAR(p.ci95_high, 0.84715, 2e-5);
  EXPECT_LT(p.ci95_low, p.mean);
  EXPECT_GT(p.ci95_high, p.mean);
  // A certain prior still moves: p0 is clamped to 1 - 0.5 / n0, Beta(19.5, 0.5) + 0 of 10.
  const BetaPosterior certain = betaPosterior(1.0, 20.0, 0, 10);
  EXPECT_DOUBLE_EQ(certain.mean, 19.5 / 30.0);
  EXPECT_GT(certain.ci95_high, 0.0);
}

TEST(BetaPosterior, PosteriorFileRoundTrips)
{
  Roadmap roadmap;
  roadmap.addNode(0, 0.0, 0.0);
  roadmap.addNode(1, 1.0, 0.0);
  roadmap.addEdge(0, 1);
  HopEstimate forward;
  forward.from = 0;
  forward.to = 1;
  forward.samples = 100;
  forward.successes = 90;
  forward.collisions = 6;
  forward.misses = 4;
  forward.probability = 0.9;
  forward.reattached = {{0, 4}};
  HopEstimate backward = forward;
  backward.from = 1;
  backward.to = 0;
  const std::vector<HopEstimate> posterior = posteriorEstimates({forward, backward}, {{0, 1, 3, 7}}, 20);
  ASSERT_EQ(posterior.size(), 2u);
  EXPECT_DOUBLE_EQ(posterior[0].probability, 0.7);
  EXPECT_EQ(posterior[0].samples, 30);
  EXPECT_EQ(posterior[0].successes, 18 + 3);
  EXPECT_EQ(posterior[0].collisions + posterior[0].misses + posterior[0].successes, 30);
  EXPECT_EQ(posterior[1].probability, 0.9);  // never flown: the prior
  EXPECT_EQ(posterior[1].samples, 100);

  test::TempDir dir;
  const std::string path = (dir.path() / "posterior.yaml").string();
  savePosteriorTransitions(path, roadmap, posterior, {}, {"learnt from flight.bag"});
  const std::vector<HopEstimate> loaded = loadRoadmapTransitions(path);
  ASSERT_EQ(loaded.size(), 2u);
  EXPECT_DOUBLE_EQ(loaded[0].probability, 0.7);
  EXPECT_DOUBLE_EQ(loaded[0].ci95_low, posterior[0].ci95_low);
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  EXPECT_NE(text.str().find("# learnt from flight.bag"), std::string::npos);

  EXPECT_THROW(posteriorEstimates({forward}, {{1, 0, 1, 0}}, 20), std::invalid_argument);
}

}  // namespace
}  // namespace core
}  // namespace uav_mdp_nav
