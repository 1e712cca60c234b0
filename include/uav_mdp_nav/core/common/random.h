#pragma once

#include <cstdint>
#include <limits>

#include <boost/random/normal_distribution.hpp>

namespace uav_mdp_nav
{
namespace core
{
/// xoshiro256+ (Blackman & Vigna 2018): a small, fast, seedable 64-bit generator. It satisfies the C++
/// UniformRandomBitGenerator concept, so std:: and boost:: distributions accept it.
class Xoshiro256Plus
{
public:
  using result_type = std::uint64_t;

  explicit Xoshiro256Plus(std::uint64_t seed = 1) { reseed(seed); }

  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<result_type>::max(); }

  result_type operator()()
  {
    const std::uint64_t result = s_[0] + s_[3];
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  /// The four state words (what a vectorised copy of the generator starts from, estimation/rollout_lanes.h).
  const std::uint64_t* state() const { return s_; }

  /// Uniform double in [0, 1) from the top 53 bits.
  double uniform01() { return static_cast<double>((*this)() >> 11) * 0x1.0p-53; }

private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

  // The state is filled by splitmix64, as the xoshiro authors recommend, so any seed (even 0) is good.
  void reseed(std::uint64_t seed)
  {
    for (auto& word : s_)
    {
      seed += 0x9e3779b97f4a7c15ULL;
      std::uint64_t z = seed;
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
      word = z ^ (z >> 31);
    }
  }

  std::uint64_t s_[4];
};

/// The project's random source: a seeded xoshiro256+ and Boost's ziggurat standard normal, which is several
/// times faster than std::normal_distribution (Marsaglia polar) on the Monte Carlo inner loop.
class RandomSource
{
public:
  explicit RandomSource(std::uint64_t seed = 1) : engine_(seed) {}

  /// A standard normal sample N(0, 1).
  double standardNormal() { return normal_(engine_); }
  /// A uniform sample in [0, 1).
  double uniform01() { return engine_.uniform01(); }

  /// Seed for the i-th independent stream derived from a base seed: rollouts seeded this way give the same
  /// result whatever thread runs them.
  static std::uint64_t streamSeed(std::uint64_t base_seed, std::uint64_t stream_index)
  {
    return base_seed * 0x9e3779b97f4a7c15ULL + stream_index * 0xd1b54a32d192ed03ULL + 0x632be59bd9b4e019ULL;
  }

private:
  Xoshiro256Plus engine_;
  boost::random::normal_distribution<double> normal_;
};

}  // namespace core
}  // namespace uav_mdp_nav
