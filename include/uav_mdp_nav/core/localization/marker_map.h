#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace uav_mdp_nav
{
namespace core
{
/// One ArUco marker on a wall, in the map frame.
struct MarkerPose
{
  int id = 0;
  double x = 0.0;           ///< centre, m
  double y = 0.0;           ///< centre, m
  double yaw = 0.0;         ///< direction the marker's face points (its outward normal), rad
  double size_m = 0.0;      ///< side length of the black square, m
  std::optional<double> z;  ///< centre height, m; unset means "at the camera height"

  /// The centre height, or camera_height_m when the map leaves it unset.
  double heightOr(double camera_height_m) const { return z ? *z : camera_height_m; }
};

/// A marker map file as written: its dictionary name and entries, each entry's fields read but the entries not yet
/// checked against the dictionary or each other (validateMarkerMap in marker_map_check.h reports every problem,
/// MarkerMap refuses the first).
struct MarkerMapFile
{
  std::string dictionary;
  std::vector<MarkerPose> markers;
};

/// The known markers of a map, loaded from a YAML file beside the occupancy map:
///   dictionary: DICT_4X4_50
///   markers: [{id: 0, x: 1.0, y: 0.0, yaw: 1.5708, size_m: 0.2, z: 1.0}, ...]   (z optional)
class MarkerMap
{
public:
  MarkerMap() = default;
  /// Builds a map from markers; throws std::invalid_argument naming the entry on invalid data (source names
  /// the origin in messages).
  MarkerMap(const std::string& dictionary_name, const std::vector<MarkerPose>& markers,
            const std::string& source = "<memory>");

  /// Loads and validates a YAML marker file; throws std::runtime_error naming the file and the bad field.
  static MarkerMap loadYaml(const std::string& path);
  /// Reads a YAML marker file's fields without checking ids against the dictionary or each other; throws
  /// std::runtime_error naming the file and the field on unreadable YAML, a missing field or a non-number.
  static MarkerMapFile readYaml(const std::string& path);
  /// Writes the map in the format loadYaml reads (positions to 1 cm), each line of comment as a '#' line above it;
  /// throws std::runtime_error naming the file when it cannot be written.
  void saveYaml(const std::string& path, const std::string& comment) const;

  /// The marker with this id, or nullptr when the map does not know it.
  const MarkerPose* find(int id) const;

  const std::vector<MarkerPose>& markers() const { return markers_; }
  const std::string& dictionaryName() const { return dictionary_name_; }
  /// OpenCV's cv::aruco::PREDEFINED_DICTIONARY_NAME value of the dictionary.
  int dictionaryId() const { return dictionary_id_; }

private:
  std::string dictionary_name_ = "DICT_4X4_50";
  int dictionary_id_ = 0;
  std::vector<MarkerPose> markers_;
  std::map<int, std::size_t> index_by_id_;
};

/// The OpenCV predefined dictionary id for a name such as "DICT_4X4_50", or -1 if unknown.
int arucoDictionaryId(const std::string& name);
/// Number of codes in a predefined dictionary (ids must be below it).
int arucoDictionarySize(int dictionary_id);

}  // namespace core
}  // namespace uav_mdp_nav
