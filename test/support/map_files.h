#pragma once

// Maps drawn by the tests and written as map_server files (PGM + YAML) into a test's own directory: the "own map" a
// user brings, outside the package.
#include <fstream>
#include <string>
#include <vector>

#include "uav_mdp_nav/core/map/occupancy_map.h"

namespace uav_mdp_nav
{
namespace test
{
/// Writes dir/name.pgm (free 254, occupied 0, unknown 205; the top image row is the map's top) and dir/name.yaml
/// (trinary, the map's resolution and origin); returns the YAML's path.
inline std::string writeMapFiles(const core::OccupancyMap& map, const std::string& dir, const std::string& name)
{
  std::vector<unsigned char> pixels(static_cast<std::size_t>(map.width()) * map.height());
  for (int iy = 0; iy < map.height(); ++iy)
  {
    for (int ix = 0; ix < map.width(); ++ix)
    {
      const std::int8_t v = map.value({ix, iy});
      pixels[static_cast<std::size_t>(map.height() - 1 - iy) * map.width() + ix] =
          v == core::kCellFree ? 254 : (v == core::kCellUnknown ? 205 : 0);
    }
  }
  std::ofstream pgm(dir + "/" + name + ".pgm", std::ios::binary);
  pgm << "P5\n" << map.width() << " " << map.height() << "\n255\n";
  pgm.write(reinterpret_cast<const char*>(pixels.data()), static_cast<std::streamsize>(pixels.size()));
  pgm.close();
  const std::string yaml = dir + "/" + name + ".yaml";
  std::ofstream(yaml) << "image: " << name << ".pgm\nresolution: " << map.resolution() << "\norigin: [" << map.originX()
                      << ", " << map.originY() << ", 0.0]\nnegate: 0\noccupied_thresh: 0.65\n"
                      << "free_thresh: 0.196\nmode: trinary\n";
  return yaml;
}

/// A 6 m x 4 m room (0.05 m cells, origin 0, 0) with 0.1 m outer walls, split at x = 3 by a 0.1 m wall; with a door
/// the wall has a 1 m gap at y in [1.5, 2.5], without one the two halves are separate free-space regions.
inline core::OccupancyMap twoRoomMap(bool door)
{
  core::OccupancyMap map(120, 80, 0.05, 0.0, 0.0);
  for (int iy = 0; iy < map.height(); ++iy)
  {
    for (int ix = 0; ix < map.width(); ++ix)
    {
      const bool outer = ix < 2 || ix >= map.width() - 2 || iy < 2 || iy >= map.height() - 2;
      const bool inner = (ix == 59 || ix == 60) && !(door && iy >= 30 && iy < 50);
      if (outer || inner)
      {
        map.setValue({ix, iy}, core::kCellOccupied);
      }
    }
  }
  return map;
}

}  // namespace test
}  // namespace uav_mdp_nav
