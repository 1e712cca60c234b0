#pragma once

// Every problem of a (hand-written) marker map on its occupancy map, for marker_tool --validate.
#include <cstddef>
#include <string>
#include <vector>

#include "uav_mdp_nav/core/localization/marker_map.h"
#include "uav_mdp_nav/core/map/occupancy_map.h"

namespace uav_mdp_nav
{
namespace core
{
struct MarkerProblem
{
  enum class Kind
  {
    UnknownDictionary,  ///< the dictionary name is not an OpenCV predefined one (index and id unset)
    IdOutsideDictionary,
    DuplicateId,
    BadSize,     ///< size_m not finite and > 0
    OutsideMap,  ///< the centre is off the grid
    InsideWall,  ///< structure in front of the marker and behind it
    FacingWall,  ///< structure in front, free space behind: the marker faces into the wall
    NotOnWall,   ///< free space in front and behind: nothing to stick it on
    Overlap,     ///< facing the same way as another marker, closer than half their sizes together
  };
  Kind kind;
  std::size_t index = 0;  ///< markers[index] of the file
  int id = -1;            ///< the marker's id
  std::string message;    ///< names the entry, its id and the problem
};

/// Every problem of these markers on this map, in marker order: ids outside the dictionary or repeated, sizes that
/// are not positive, centres off the map, and markers not hanging on a wall face (isOnWallFace of
/// marker_placement.h: free space kMarkerFreeInFrontM in front, structure kMarkerWallBehindM behind), named as
/// inside a wall, facing a wall or not on a wall; and markers facing the same way that overlap. Empty when the map is
/// usable.
std::vector<MarkerProblem> validateMarkerMap(const OccupancyMap& map, const MarkerMapFile& file);

}  // namespace core
}  // namespace uav_mdp_nav
