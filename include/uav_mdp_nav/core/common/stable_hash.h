#pragma once

// A hash that is the same in every run and on every machine: the keys of the transition cache and of the
// generated map bundles.
#include <cstddef>
#include <cstdint>
#include <string>

namespace uav_mdp_nav
{
namespace core
{
/// FNV-1a, 64 bit: byte-order-explicit, so the same input gives the same key in every run and on every machine
/// (std::hash promises neither).
class StableHash
{
public:
  void addBytes(const void* data, std::size_t size);
  void addString(const std::string& text);  ///< length first, so ("ab","c") != ("a","bc")
  void addInt(std::int64_t value);
  void addDouble(double value);  ///< the IEEE bits, -0.0 folded into 0.0
  std::uint64_t value() const { return hash_; }

private:
  std::uint64_t hash_ = 0xcbf29ce484222325ULL;
};

}  // namespace core
}  // namespace uav_mdp_nav
