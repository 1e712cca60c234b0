#pragma once

// What the cache's files share: the spelling of a key, the atomic write.
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "uav_mdp_nav/core/estimation/transition_cache.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"

namespace uav_mdp_nav
{
namespace core
{

/// A key as the cache's files name it: 16 lower-case hex digits.
std::string hexKey(std::uint64_t key);

/// `value` as an int: it must be a JSON integer within int's range. A float or an integer beyond int would be
/// converted with undefined behaviour (docs/fuzzing.md). Throws std::runtime_error "<what> must be an integer
/// within int, got <value>".
int jsonInt(const nlohmann::json& value, const std::string& what);

/// Writes `text` to a temporary file beside `path` (unique per process and call) and renames it into place, so a
/// crash never leaves half a file. Throws std::runtime_error "cannot write the <what> '<path>'" on failure.
void writeFileAtomically(const std::string& path, const std::string& text, const std::string& what);

}  // namespace core
}  // namespace uav_mdp_nav
