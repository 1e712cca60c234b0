#pragma once

// OMPL valid-state samplers that draw only from RNGs seeded by the caller, so that the same seed gives the same
// roadmap whatever else used OMPL's global RNG (docs/style.md 10). OMPL's samplers take their draws from a
// StateSampler (`sampler_`), whose RNG OMPL seeds from its global sequence; the wrappers here replace it with one
// of our seed.
#include <cstdint>
#include <memory>
#include <vector>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/ValidStateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/util/RandomNumbers.h>

namespace uav_mdp_nav
{
namespace core
{
/// Seed of the i-th independent stream derived from a build's seed (splitmix32-style mixing).
std::uint32_t derivedSeed(std::uint32_t seed, std::uint32_t stream);

/// The plane's default state sampler (uniform, uniform-near, Gaussian) with its RNG seeded by us.
class SeededPlaneSampler : public ompl::base::RealVectorStateSampler
{
public:
  SeededPlaneSampler(const ompl::base::StateSpace* space, std::uint32_t seed);
};

/// An OMPL valid-state sampler (Bridge test, Gaussian, obstacle-based, maximum clearance) drawing from a
/// SeededPlaneSampler.
template <class OmplSampler>
class Seeded : public OmplSampler
{
public:
  Seeded(const ompl::base::SpaceInformation* si, std::uint32_t seed) : OmplSampler(si)
  {
    this->sampler_ = std::make_shared<SeededPlaneSampler>(si->getStateSpace().get(), seed);
  }
};

/// Uniform valid-state sampler with its own RNG: up to attempts_ uniform draws in the bounds per sample().
class SeededUniformSampler : public ompl::base::ValidStateSampler
{
public:
  SeededUniformSampler(const ompl::base::SpaceInformation* si, std::uint32_t seed);
  bool sample(ompl::base::State* state) override;
  bool sampleNear(ompl::base::State* state, const ompl::base::State* near, double distance) override;

private:
  ompl::RNG rng_;
  double low_x_, high_x_, low_y_, high_y_;
};

/// An axis-aligned box, metres.
struct SamplingBox
{
  double min_x, min_y, max_x, max_y;
};

/// The roadmap's sampler: uniform only (narrow fraction 0, the builder's first phase) or uniform mixed with the
/// narrow-passage samplers (Bridge test, Gaussian, obstacle-based, maximum clearance; Hsu et al. 2003, Boor et al.
/// 1999, Amato et al. 1998) and uniform draws inside given boxes (regions that still need states). Every draw
/// comes from streams derived from one seed. Counts sample() calls that found nothing in a row, so that a build
/// can stop instead of spinning on a map where valid states are (almost) nowhere.
class RoadmapSampler : public ompl::base::ValidStateSampler
{
public:
  RoadmapSampler(const ompl::base::SpaceInformation* si, std::uint32_t seed, double narrow_stddev_m);

  /// Share of sample() calls that go to the narrow-passage samplers and the boxes, in [0, 1].
  void setNarrowFraction(double fraction) { narrow_fraction_ = fraction; }
  /// Boxes to sample in beside the narrow-passage samplers (empty: none).
  void setFocusBoxes(std::vector<SamplingBox> boxes) { boxes_ = std::move(boxes); }

  bool sample(ompl::base::State* state) override;
  bool sampleNear(ompl::base::State* state, const ompl::base::State* near, double distance) override;

  /// sample() calls in a row that found no valid state.
  unsigned long consecutiveFailures() const { return consecutive_failures_; }

private:
  bool sampleInBox(ompl::base::State* state);
  bool count(bool found);

  SeededUniformSampler uniform_;
  std::vector<std::unique_ptr<ompl::base::ValidStateSampler>> narrow_;
  ompl::RNG rng_;
  double narrow_fraction_ = 0.0;
  std::vector<SamplingBox> boxes_;
  unsigned long consecutive_failures_ = 0;
};

}  // namespace core
}  // namespace uav_mdp_nav
