#include "uav_mdp_nav/core/localization/marker_placement.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "uav_mdp_nav/core/common/angles.h"
#include "uav_mdp_nav/core/common/field_check.h"

namespace uav_mdp_nav
{
namespace core
{
namespace
{
/// The dictionaries tried, smallest first, when the options name none (as the shipped marker maps).
const char* const kFourByFourDictionaries[] = {"DICT_4X4_50", "DICT_4X4_100", "DICT_4X4_250", "DICT_4X4_1000"};

bool isOccupied(const OccupancyMap& map, int ix, int iy)
{
  const CellIndex c{ix, iy};
  return map.contains(c) && map.value(c) == kCellOccupied;
}

bool isFree(const OccupancyMap& map, int ix, int iy)
{
  const CellIndex c{ix, iy};
  return map.contains(c) && !map.isBlocked(c);
}

/// To the centimetre exactly as MarkerMap::saveYaml writes it ("%.2f"), so the coverage computed here is the file's.
double roundToCentimetre(double v)
{
  char text[64];
  std::snprintf(text, sizeof(text), "%.2f", v);
  return std::strtod(text, nullptr);
}

/// Positions along every face, evenly min_count(length) or length / spacing_m apart (whichever gives more), that
/// hang on the face (isOnWallFace) once rounded to 1 cm.
template <typename MinCount>
std::vector<MarkerPose> spacedOnFaces(const OccupancyMap& map, const std::vector<WallFace>& faces, double spacing_m,
                                      MinCount min_count, double size_m)
{
  std::vector<MarkerPose> points;
  for (const WallFace& face : faces)
  {
    const double length = face.length();
    const int count = std::max(min_count(length), static_cast<int>(std::lround(length / spacing_m)));
    for (int k = 0; k < count; ++k)
    {
      const double t = (k + 0.5) / count;
      MarkerPose m;
      m.x = roundToCentimetre(face.x0 + t * (face.x1 - face.x0));
      m.y = roundToCentimetre(face.y0 + t * (face.y1 - face.y0));
      m.yaw = face.yaw;
      m.size_m = size_m;
      if (isOnWallFace(map, m.x, m.y, m.yaw))
      {
        points.push_back(m);
      }
    }
  }
  return points;
}

/// A marker visible from a place: its index in the pool and its map-frame bearing.
struct Sighting
{
  std::size_t marker;
  double bearing_rad;
};

bool withinFieldOfView(double a, double b, double fov_rad)
{
  return std::abs(wrapAngle(a - b)) <= fov_rad;
}

/// The greedy additions' state: every position (the spaced markers first, then the candidates) and what each
/// place sees of them.
class CoverageFill
{
public:
  CoverageFill(std::vector<MarkerPose> pool, std::size_t spaced, const std::vector<std::vector<Sighting>>& seen,
               double fov_rad, double min_gap_m)
    : pool_(std::move(pool)),
      seen_(seen),
      fov_rad_(fov_rad),
      min_gap_m_(min_gap_m),
      chosen_(pool_.size(), false),
      allowed_(pool_.size(), true),
      covered_(seen.size(), false)
  {
    for (std::size_t i = 0; i < spaced; ++i)
    {
      chosen_[i] = true;
    }
    for (std::size_t i = spaced; i < pool_.size(); ++i)
    {
      for (std::size_t j = 0; j < spaced && allowed_[i]; ++j)
      {
        allowed_[i] = !tooClose(i, j);
      }
    }
  }

  /// Per position, how much choosing it helps the uncovered places (1 per place it completes a pair for, a quarter
  /// per place where it could start one); marks places covered on the way.
  std::vector<double> gains()
  {
    std::vector<double> gain(pool_.size(), 0.0);
    for (std::size_t s = 0; s < seen_.size(); ++s)
    {
      if (covered_[s])
      {
        continue;
      }
      std::vector<double> chosen_bearings;
      std::vector<const Sighting*> open;
      for (const Sighting& sighting : seen_[s])
      {
        if (chosen_[sighting.marker])
        {
          chosen_bearings.push_back(sighting.bearing_rad);
        }
        else if (allowed_[sighting.marker])
        {
          open.push_back(&sighting);
        }
      }
      if (twoFitInTheFieldOfView(chosen_bearings, fov_rad_))
      {
        covered_[s] = true;
        continue;
      }
      for (const Sighting* candidate : open)
      {
        const auto pairs_with = [&](double bearing)
        { return withinFieldOfView(bearing, candidate->bearing_rad, fov_rad_); };
        if (std::any_of(chosen_bearings.begin(), chosen_bearings.end(), pairs_with))
        {
          gain[candidate->marker] += 1.0;
        }
        else if (std::any_of(open.begin(), open.end(),
                             [&](const Sighting* other)
                             { return other != candidate && pairs_with(other->bearing_rad); }))
        {
          gain[candidate->marker] += 0.25;
        }
      }
    }
    return gain;
  }

  void choose(std::size_t i)
  {
    chosen_[i] = true;
    for (std::size_t j = 0; j < pool_.size(); ++j)
    {
      if (allowed_[j] && !chosen_[j] && tooClose(i, j))
      {
        allowed_[j] = false;
      }
    }
  }

  std::vector<MarkerPose> chosen() const
  {
    std::vector<MarkerPose> markers;
    for (std::size_t i = 0; i < pool_.size(); ++i)
    {
      if (chosen_[i])
      {
        markers.push_back(pool_[i]);
      }
    }
    return markers;
  }

private:
  bool tooClose(std::size_t i, std::size_t j) const
  {
    return std::hypot(pool_[i].x - pool_[j].x, pool_[i].y - pool_[j].y) < min_gap_m_;
  }

  std::vector<MarkerPose> pool_;
  const std::vector<std::vector<Sighting>>& seen_;
  double fov_rad_;
  double min_gap_m_;
  std::vector<bool> chosen_;
  std::vector<bool> allowed_;
  std::vector<bool> covered_;
};

std::string idList(const std::vector<int>& ids)
{
  std::ostringstream text;
  for (std::size_t i = 0; i < ids.size() && i < 20; ++i)
  {
    text << (i ? ", " : "") << ids[i];
  }
  if (ids.size() > 20)
  {
    text << ", ... (" << ids.size() << " in all)";
  }
  return text.str();
}
}  // namespace

double WallFace::length() const
{
  return std::hypot(x1 - x0, y1 - y0);
}

std::vector<WallFace> wallFacesFacingFreeSpace(const OccupancyMap& map, double min_length_m)
{
  struct Direction
  {
    int dx;  // the free neighbour's cell offset
    int dy;
    double yaw;
  };
  const Direction directions[] = {{0, 1, M_PI / 2}, {0, -1, -M_PI / 2}, {1, 0, 0.0}, {-1, 0, M_PI}};
  const double res = map.resolution();
  std::vector<WallFace> faces;
  for (const Direction& d : directions)
  {
    const bool along_rows = d.dy != 0;  // a +-y face runs along x (a row), a +-x face along y (a column)
    const int lines = along_rows ? map.height() : map.width();
    const int cells = along_rows ? map.width() : map.height();
    for (int line = 0; line < lines; ++line)
    {
      const auto exposed = [&](int k)
      {
        const int ix = along_rows ? k : line;
        const int iy = along_rows ? line : k;
        return k < cells && isOccupied(map, ix, iy) && isFree(map, ix + d.dx, iy + d.dy);
      };
      for (int a = 0; a < cells; ++a)
      {
        if (!exposed(a))
        {
          continue;
        }
        int b = a;
        while (exposed(b))
        {
          ++b;
        }
        if ((b - a) * res >= min_length_m - 1e-9)
        {
          WallFace face;
          face.yaw = d.yaw;
          if (along_rows)
          {
            face.y0 = face.y1 = map.originY() + (line + (d.dy > 0 ? 1 : 0)) * res;
            face.x0 = map.originX() + a * res;
            face.x1 = map.originX() + b * res;
            if (d.dy < 0)
            {
              std::swap(face.x0, face.x1);
            }
          }
          else
          {
            face.x0 = face.x1 = map.originX() + (line + (d.dx > 0 ? 1 : 0)) * res;
            face.y0 = map.originY() + a * res;
            face.y1 = map.originY() + b * res;
            if (d.dx > 0)
            {
              std::swap(face.y0, face.y1);
            }
          }
          faces.push_back(face);
        }
        a = b;
      }
    }
  }
  return faces;
}

bool isBlockedAt(const OccupancyMap& map, double x, double y)
{
  const CellIndex cell = map.worldToCell(x, y);
  return !map.contains(cell) || map.isBlocked(cell);
}

bool isOnWallFace(const OccupancyMap& map, double x, double y, double yaw)
{
  return !isBlockedAt(map, x + kMarkerFreeInFrontM * std::cos(yaw), y + kMarkerFreeInFrontM * std::sin(yaw)) &&
         isBlockedAt(map, x - kMarkerWallBehindM * std::cos(yaw), y - kMarkerWallBehindM * std::sin(yaw));
}

std::string MarkerPlacementOptions::validate() const
{
  return FieldCheck("marker placement")
      .positive("size_m", size_m)
      .positive("spacing_m", spacing_m)
      .nonNegative("min_face_m", min_face_m)
      .positive("candidate_spacing_m", candidate_spacing_m)
      .require(dictionary.empty() || arucoDictionaryId(dictionary) >= 0,
               "'dictionary': unknown ArUco dictionary '" + dictionary + "'")
      .include(coverage.visibility.validate())
      .error();
}

MarkerPlacement placeMarkers(const OccupancyMap& map, const std::vector<ViewPoint>& places,
                             const MarkerPlacementOptions& options, RandomSource& rng)
{
  const std::string error = options.validate();
  if (!error.empty())
  {
    throw std::invalid_argument(error);
  }
  const std::string largest = options.dictionary.empty() ? kFourByFourDictionaries[3] : options.dictionary;
  const std::size_t budget = static_cast<std::size_t>(arucoDictionarySize(arucoDictionaryId(largest)));

  const std::vector<WallFace> faces = wallFacesFacingFreeSpace(map, options.min_face_m);
  const double min_face_m = options.min_face_m;
  std::vector<MarkerPose> pool = spacedOnFaces(
      map, faces, options.spacing_m, [min_face_m](double length) { return length < 2.0 * min_face_m ? 1 : 2; },
      options.size_m);
  const std::size_t spaced = pool.size();
  if (spaced > budget)
  {
    throw std::runtime_error("placeMarkers: the " + std::to_string(spaced) + " markers spaced " +
                             std::to_string(options.spacing_m) + " m apart along the wall faces exceed " + largest +
                             "'s " + std::to_string(budget) + " ids; raise the spacing or use a larger dictionary");
  }
  const std::vector<MarkerPose> candidates = spacedOnFaces(
      map, faces, options.candidate_spacing_m, [](double) { return 1; }, options.size_m);
  pool.insert(pool.end(), candidates.begin(), candidates.end());

  const LineOfSightFn line_of_sight = mapLineOfSight(map);
  std::vector<std::vector<Sighting>> seen(places.size());
  Eigen::Vector2d range_bearing;
  double incidence = 0.0;
  for (std::size_t s = 0; s < places.size(); ++s)
  {
    const MarkerVisibility visibility(Pose2D{places[s].x, places[s].y, 0.0}, options.coverage.visibility,
                                      line_of_sight);
    for (std::size_t i = 0; i < pool.size(); ++i)
    {
      if (visibility.observes(pool[i], &range_bearing, &incidence))
      {
        seen[s].push_back(Sighting{i, std::atan2(pool[i].y - places[s].y, pool[i].x - places[s].x)});
      }
    }
  }

  CoverageFill fill(pool, spaced, seen, options.coverage.camera_fov_rad, options.size_m + 0.1);
  std::size_t count = spaced;
  std::vector<double> gain = fill.gains();
  while (count < budget)
  {
    const double best = gain.empty() ? 0.0 : *std::max_element(gain.begin(), gain.end());
    if (best <= 0.0)
    {
      break;
    }
    std::vector<std::size_t> ties;
    for (std::size_t i = 0; i < gain.size(); ++i)
    {
      if (gain[i] == best)
      {
        ties.push_back(i);
      }
    }
    const auto pick = std::min(ties.size() - 1, static_cast<std::size_t>(rng.uniform01() * ties.size()));
    fill.choose(ties[pick]);
    ++count;
    gain = fill.gains();
  }

  std::vector<MarkerPose> markers = fill.chosen();
  for (std::size_t i = 0; i < markers.size(); ++i)
  {
    markers[i].id = static_cast<int>(i);
  }
  std::string dictionary = options.dictionary;
  for (const char* name : kFourByFourDictionaries)
  {
    if (dictionary.empty() && markers.size() <= static_cast<std::size_t>(arucoDictionarySize(arucoDictionaryId(name))))
    {
      dictionary = name;
    }
  }

  MarkerPlacement placement;
  placement.on_faces = spaced;
  placement.filled_in = markers.size() - spaced;
  placement.coverage = markerCoverage(markers, places, line_of_sight, options.coverage);
  const bool could_add_more = std::any_of(gain.begin(), gain.end(), [](double g) { return g > 0.0; });
  if (could_add_more)
  {
    throw std::runtime_error("placeMarkers: " + largest + "'s " + std::to_string(budget) + " ids ran out with places " +
                             idList(placement.coverage.uncovered) +
                             " still without two markers in view; raise the spacing or use a larger dictionary");
  }
  placement.uncoverable = placement.coverage.uncovered;
  placement.markers = MarkerMap(dictionary, markers, "placed markers");
  return placement;
}

}  // namespace core
}  // namespace uav_mdp_nav
