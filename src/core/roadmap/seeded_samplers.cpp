#include "uav_mdp_nav/core/roadmap/seeded_samplers.h"

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/samplers/BridgeTestValidStateSampler.h>
#include <ompl/base/samplers/GaussianValidStateSampler.h>
#include <ompl/base/samplers/MaximizeClearanceValidStateSampler.h>
#include <ompl/base/samplers/ObstacleBasedValidStateSampler.h>

namespace uav_mdp_nav
{
namespace core
{
namespace ob = ompl::base;

namespace
{
void setXY(ob::State* state, double x, double y)
{
  auto* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
  values[0] = x;
  values[1] = y;
}

const double* xyOf(const ob::State* state)
{
  return state->as<ob::RealVectorStateSpace::StateType>()->values;
}

/// Streams of derivedSeed(): 0 is the build's seed itself (the uniform sampler), the others follow.
enum Stream : std::uint32_t
{
  kMixStream = 1,
  kBridgeStream,
  kGaussianStream,
  kObstacleStream,
  kClearanceStream,
};

}  // namespace

std::uint32_t derivedSeed(std::uint32_t seed, std::uint32_t stream)
{
  std::uint32_t z = seed + 0x9E3779B9u * (stream + 1u);
  z = (z ^ (z >> 16)) * 0x85EBCA6Bu;
  z = (z ^ (z >> 13)) * 0xC2B2AE35u;
  return z ^ (z >> 16);
}

SeededPlaneSampler::SeededPlaneSampler(const ob::StateSpace* space, std::uint32_t seed)
  : ob::RealVectorStateSampler(space)
{
  rng_.setLocalSeed(seed);
}

SeededUniformSampler::SeededUniformSampler(const ob::SpaceInformation* si, std::uint32_t seed)
  : ob::ValidStateSampler(si), rng_(seed)
{
  name_ = "seeded_uniform";
  const auto& bounds = si->getStateSpace()->as<ob::RealVectorStateSpace>()->getBounds();
  low_x_ = bounds.low[0];
  high_x_ = bounds.high[0];
  low_y_ = bounds.low[1];
  high_y_ = bounds.high[1];
}

bool SeededUniformSampler::sample(ob::State* state)
{
  for (unsigned int attempt = 0; attempt < attempts_; ++attempt)
  {
    setXY(state, rng_.uniformReal(low_x_, high_x_), rng_.uniformReal(low_y_, high_y_));
    if (si_->isValid(state))
    {
      return true;
    }
  }
  return false;
}

bool SeededUniformSampler::sampleNear(ob::State* state, const ob::State* near, double distance)
{
  for (unsigned int attempt = 0; attempt < attempts_; ++attempt)
  {
    setXY(state, xyOf(near)[0] + rng_.uniformReal(-distance, distance),
          xyOf(near)[1] + rng_.uniformReal(-distance, distance));
    if (si_->satisfiesBounds(state) && si_->isValid(state))
    {
      return true;
    }
  }
  return false;
}

RoadmapSampler::RoadmapSampler(const ob::SpaceInformation* si, std::uint32_t seed, double narrow_stddev_m)
  : ob::ValidStateSampler(si), uniform_(si, seed), rng_(derivedSeed(seed, kMixStream))
{
  name_ = "roadmap_mix";
  auto bridge = std::make_unique<Seeded<ob::BridgeTestValidStateSampler>>(si, derivedSeed(seed, kBridgeStream));
  bridge->setStdDev(narrow_stddev_m);
  auto gaussian = std::make_unique<Seeded<ob::GaussianValidStateSampler>>(si, derivedSeed(seed, kGaussianStream));
  gaussian->setStdDev(narrow_stddev_m);
  narrow_.push_back(std::move(bridge));
  narrow_.push_back(std::move(gaussian));
  narrow_.push_back(
      std::make_unique<Seeded<ob::ObstacleBasedValidStateSampler>>(si, derivedSeed(seed, kObstacleStream)));
  narrow_.push_back(
      std::make_unique<Seeded<ob::MaximizeClearanceValidStateSampler>>(si, derivedSeed(seed, kClearanceStream)));
}

bool RoadmapSampler::count(bool found)
{
  consecutive_failures_ = found ? 0 : consecutive_failures_ + 1;
  return found;
}

bool RoadmapSampler::sample(ob::State* state)
{
  if (!(narrow_fraction_ > 0.0) || rng_.uniform01() >= narrow_fraction_)
  {
    return count(uniform_.sample(state));
  }
  const int choices = static_cast<int>(narrow_.size()) + (boxes_.empty() ? 0 : 1);
  const int pick = rng_.uniformInt(0, choices - 1);
  if (pick < static_cast<int>(narrow_.size()))
  {
    return count(narrow_[pick]->sample(state));
  }
  return count(sampleInBox(state));
}

bool RoadmapSampler::sampleNear(ob::State* state, const ob::State* near, double distance)
{
  return count(uniform_.sampleNear(state, near, distance));
}

bool RoadmapSampler::sampleInBox(ob::State* state)
{
  const SamplingBox& box = boxes_[rng_.uniformInt(0, static_cast<int>(boxes_.size()) - 1)];
  for (unsigned int attempt = 0; attempt < attempts_; ++attempt)
  {
    setXY(state, rng_.uniformReal(box.min_x, box.max_x), rng_.uniformReal(box.min_y, box.max_y));
    if (si_->satisfiesBounds(state) && si_->isValid(state))
    {
      return true;
    }
  }
  return false;
}

}  // namespace core
}  // namespace uav_mdp_nav
