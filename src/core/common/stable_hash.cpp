#include "uav_mdp_nav/core/common/stable_hash.h"

#include <cstring>

namespace uav_mdp_nav
{
namespace core
{
void StableHash::addBytes(const void* data, std::size_t size)
{
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < size; ++i)
  {
    hash_ ^= bytes[i];
    hash_ *= 0x100000001b3ULL;
  }
}

void StableHash::addString(const std::string& text)
{
  addInt(static_cast<std::int64_t>(text.size()));
  addBytes(text.data(), text.size());
}

void StableHash::addInt(std::int64_t value)
{
  // Little-endian byte by byte, whatever the machine's order.
  const auto bits = static_cast<std::uint64_t>(value);
  unsigned char bytes[8];
  for (int i = 0; i < 8; ++i)
  {
    bytes[i] = static_cast<unsigned char>(bits >> (8 * i));
  }
  addBytes(bytes, sizeof(bytes));
}

void StableHash::addDouble(double value)
{
  if (value == 0.0)
  {
    value = 0.0;  // -0.0 and 0.0 behave the same in every rollout
  }
  std::uint64_t bits;
  std::memcpy(&bits, &value, sizeof(bits));
  addInt(static_cast<std::int64_t>(bits));
}

}  // namespace core
}  // namespace uav_mdp_nav
