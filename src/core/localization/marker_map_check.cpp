#include "uav_mdp_nav/core/localization/marker_map_check.h"

#include <cmath>
#include <map>
#include <sstream>
#include <utility>

#include "uav_mdp_nav/core/localization/marker_placement.h"

namespace uav_mdp_nav
{
namespace core
{
namespace
{
MarkerProblem problemOf(MarkerProblem::Kind kind, std::size_t index, const MarkerPose& m, const std::string& what)
{
  std::ostringstream message;
  message << "markers[" << index << "] (id " << m.id << "): " << what;
  return MarkerProblem{kind, index, m.id, message.str()};
}

/// The wall-face problem of a marker, if any: where the blocked cells are around it.
std::vector<MarkerProblem> placementProblems(const OccupancyMap& map, std::size_t index, const MarkerPose& m)
{
  using Kind = MarkerProblem::Kind;
  if (!std::isfinite(m.x) || !std::isfinite(m.y) || !std::isfinite(m.yaw) || !map.contains(map.worldToCell(m.x, m.y)))
  {
    return {problemOf(Kind::OutsideMap, index, m, "centre is outside the map")};
  }
  const bool blocked_in_front =
      isBlockedAt(map, m.x + kMarkerFreeInFrontM * std::cos(m.yaw), m.y + kMarkerFreeInFrontM * std::sin(m.yaw));
  const bool blocked_behind =
      isBlockedAt(map, m.x - kMarkerWallBehindM * std::cos(m.yaw), m.y - kMarkerWallBehindM * std::sin(m.yaw));
  std::ostringstream where;
  where << " (in front: " << kMarkerFreeInFrontM << " m along yaw " << m.yaw << " rad; behind: " << kMarkerWallBehindM
        << " m)";
  if (blocked_in_front && blocked_behind)
  {
    return {problemOf(Kind::InsideWall, index, m, "is inside a wall: structure in front and behind" + where.str())};
  }
  if (blocked_in_front)
  {
    return {problemOf(Kind::FacingWall, index, m,
                      "faces a wall: structure in front, free space behind; turn yaw by pi" + where.str())};
  }
  if (!blocked_behind)
  {
    return {problemOf(Kind::NotOnWall, index, m, "is not on a wall: free space in front and behind" + where.str())};
  }
  return {};
}
}  // namespace

std::vector<MarkerProblem> validateMarkerMap(const OccupancyMap& map, const MarkerMapFile& file)
{
  using Kind = MarkerProblem::Kind;
  std::vector<MarkerProblem> problems;
  const int dictionary_id = arucoDictionaryId(file.dictionary);
  if (dictionary_id < 0)
  {
    problems.push_back(MarkerProblem{Kind::UnknownDictionary, 0, -1,
                                     "field 'dictionary': unknown ArUco dictionary '" + file.dictionary + "'"});
  }
  const int dictionary_size = dictionary_id < 0 ? 0 : arucoDictionarySize(dictionary_id);
  std::map<int, std::size_t> first_with_id;
  for (std::size_t i = 0; i < file.markers.size(); ++i)
  {
    const MarkerPose& m = file.markers[i];
    if (dictionary_id >= 0 && (m.id < 0 || m.id >= dictionary_size))
    {
      problems.push_back(
          problemOf(Kind::IdOutsideDictionary, i, m,
                    "id is outside " + file.dictionary + " (ids 0 to " + std::to_string(dictionary_size - 1) + ")"));
    }
    const auto [first, inserted] = first_with_id.emplace(m.id, i);
    if (!inserted)
    {
      problems.push_back(
          problemOf(Kind::DuplicateId, i, m, "duplicate id, first at markers[" + std::to_string(first->second) + "]"));
    }
    if (!(std::isfinite(m.size_m) && m.size_m > 0.0))
    {
      problems.push_back(problemOf(Kind::BadSize, i, m, "size_m must be finite and > 0"));
    }
    for (MarkerProblem& p : placementProblems(map, i, m))
    {
      problems.push_back(std::move(p));
    }
    for (std::size_t j = 0; j < i; ++j)
    {
      const MarkerPose& other = file.markers[j];
      // Back to back on the two sides of a thin wall is no overlap: only markers facing the same way collide.
      const bool same_side = std::cos(m.yaw - other.yaw) > 0.0;
      if (same_side && std::hypot(m.x - other.x, m.y - other.y) < 0.5 * (m.size_m + other.size_m))
      {
        problems.push_back(problemOf(Kind::Overlap, i, m,
                                     "overlaps markers[" + std::to_string(j) + "] (id " + std::to_string(other.id) +
                                         "): facing the same way, centres closer than half their sizes together"));
      }
    }
  }
  return problems;
}

}  // namespace core
}  // namespace uav_mdp_nav
