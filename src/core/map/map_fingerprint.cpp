#include "uav_mdp_nav/core/map/map_fingerprint.h"

namespace uav_mdp_nav
{
namespace core
{
void addMapFrame(const OccupancyMap& map, StableHash* hash)
{
  hash->addInt(map.width());
  hash->addInt(map.height());
  hash->addDouble(map.resolution());
  hash->addDouble(map.originX());
  hash->addDouble(map.originY());
}

void addMapCells(const OccupancyMap& map, StableHash* hash)
{
  addMapFrame(map, hash);
  hash->addBytes(map.data().data(), map.data().size());
}

std::uint64_t mapCellsHash(const OccupancyMap& map)
{
  StableHash hash;
  addMapCells(map, &hash);
  return hash.value();
}

}  // namespace core
}  // namespace uav_mdp_nav
