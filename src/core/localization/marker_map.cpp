#include "uav_mdp_nav/core/localization/marker_map.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <opencv2/aruco/dictionary.hpp>
#include <yaml-cpp/yaml.h>

namespace uav_mdp_nav
{
namespace core
{
namespace
{
const std::pair<const char*, int> kDictionaries[] = {
    {"DICT_4X4_50", cv::aruco::DICT_4X4_50},
    {"DICT_4X4_100", cv::aruco::DICT_4X4_100},
    {"DICT_4X4_250", cv::aruco::DICT_4X4_250},
    {"DICT_4X4_1000", cv::aruco::DICT_4X4_1000},
    {"DICT_5X5_50", cv::aruco::DICT_5X5_50},
    {"DICT_5X5_100", cv::aruco::DICT_5X5_100},
    {"DICT_5X5_250", cv::aruco::DICT_5X5_250},
    {"DICT_5X5_1000", cv::aruco::DICT_5X5_1000},
    {"DICT_6X6_50", cv::aruco::DICT_6X6_50},
    {"DICT_6X6_100", cv::aruco::DICT_6X6_100},
    {"DICT_6X6_250", cv::aruco::DICT_6X6_250},
    {"DICT_6X6_1000", cv::aruco::DICT_6X6_1000},
    {"DICT_7X7_50", cv::aruco::DICT_7X7_50},
    {"DICT_7X7_100", cv::aruco::DICT_7X7_100},
    {"DICT_7X7_250", cv::aruco::DICT_7X7_250},
    {"DICT_7X7_1000", cv::aruco::DICT_7X7_1000},
    {"DICT_ARUCO_ORIGINAL", cv::aruco::DICT_ARUCO_ORIGINAL},
    {"DICT_APRILTAG_16h5", cv::aruco::DICT_APRILTAG_16h5},
    {"DICT_APRILTAG_25h9", cv::aruco::DICT_APRILTAG_25h9},
    {"DICT_APRILTAG_36h10", cv::aruco::DICT_APRILTAG_36h10},
    {"DICT_APRILTAG_36h11", cv::aruco::DICT_APRILTAG_36h11},
};

/// Reads a required finite number; throws naming the entry and the field.
double readNumber(const YAML::Node& entry, const char* field, const std::string& where)
{
  const YAML::Node node = entry[field];
  if (!node)
  {
    throw std::runtime_error(where + ": missing field '" + field + "'");
  }
  double value = 0.0;
  try
  {
    value = node.as<double>();
  }
  catch (const YAML::Exception&)
  {
    throw std::runtime_error(where + ": field '" + field + "' is not a number");
  }
  if (!std::isfinite(value))
  {
    throw std::runtime_error(where + ": field '" + field + "' must be finite, got " + node.Scalar());
  }
  return value;
}
}  // namespace

int arucoDictionaryId(const std::string& name)
{
  for (const auto& [known, id] : kDictionaries)
  {
    if (name == known)
    {
      return id;
    }
  }
  return -1;
}

int arucoDictionarySize(int dictionary_id)
{
  return cv::aruco::getPredefinedDictionary(dictionary_id)->bytesList.rows;
}

MarkerMap::MarkerMap(const std::string& dictionary_name, const std::vector<MarkerPose>& markers,
                     const std::string& source)
  : dictionary_name_(dictionary_name), dictionary_id_(arucoDictionaryId(dictionary_name)), markers_(markers)
{
  if (dictionary_id_ < 0)
  {
    throw std::invalid_argument(source + ": field 'dictionary': unknown ArUco dictionary '" + dictionary_name + "'");
  }
  const int dictionary_size = arucoDictionarySize(dictionary_id_);
  for (std::size_t i = 0; i < markers_.size(); ++i)
  {
    const MarkerPose& m = markers_[i];
    std::ostringstream where;
    where << source << ": markers[" << i << "] (id " << m.id << ")";
    if (m.id < 0 || m.id >= dictionary_size)
    {
      throw std::invalid_argument(where.str() + ": field 'id' must be in [0, " + std::to_string(dictionary_size) +
                                  ") for " + dictionary_name);
    }
    const std::pair<const char*, double> fields[] = {{"x", m.x}, {"y", m.y}, {"yaw", m.yaw}, {"size_m", m.size_m}};
    for (const auto& [name, value] : fields)
    {
      if (!std::isfinite(value))
      {
        throw std::invalid_argument(where.str() + ": field '" + name + "' must be finite");
      }
    }
    if (m.size_m <= 0.0)
    {
      throw std::invalid_argument(where.str() + ": field 'size_m' must be > 0, got " + std::to_string(m.size_m));
    }
    if (m.z && !std::isfinite(*m.z))
    {
      throw std::invalid_argument(where.str() + ": field 'z' must be finite");
    }
    if (!index_by_id_.emplace(m.id, i).second)
    {
      throw std::invalid_argument(where.str() + ": duplicate id " + std::to_string(m.id) + " (first at markers[" +
                                  std::to_string(index_by_id_[m.id]) + "])");
    }
  }
}

MarkerMap MarkerMap::loadYaml(const std::string& path)
{
  const MarkerMapFile file = readYaml(path);
  try
  {
    return MarkerMap(file.dictionary, file.markers, "marker map '" + path + "'");
  }
  catch (const std::invalid_argument& e)
  {
    throw std::runtime_error(e.what());
  }
}

MarkerMapFile MarkerMap::readYaml(const std::string& path)
{
  YAML::Node root;
  try
  {
    root = YAML::LoadFile(path);
  }
  catch (const YAML::Exception& e)
  {
    throw std::runtime_error("marker map '" + path + "': cannot read or parse YAML: " + e.what());
  }
  const std::string where = "marker map '" + path + "'";
  if (!root.IsMap())
  {
    throw std::runtime_error(where + ": top level must be a mapping with 'dictionary' and 'markers'");
  }
  if (!root["dictionary"] || !root["dictionary"].IsScalar())
  {
    throw std::runtime_error(where + ": missing field 'dictionary' (e.g. DICT_4X4_50)");
  }
  const YAML::Node list = root["markers"];
  if (!list || !list.IsSequence())
  {
    throw std::runtime_error(where + ": field 'markers' must be a list of {id, x, y, yaw, size_m[, z]}");
  }
  std::vector<MarkerPose> markers;
  for (std::size_t i = 0; i < list.size(); ++i)
  {
    const YAML::Node entry = list[i];
    const std::string entry_where = where + ": markers[" + std::to_string(i) + "]";
    if (!entry.IsMap())
    {
      throw std::runtime_error(entry_where + ": must be a mapping {id, x, y, yaw, size_m[, z]}");
    }
    MarkerPose marker;
    const double id = readNumber(entry, "id", entry_where);
    if (id != std::floor(id) || id < 0.0 || id > static_cast<double>(std::numeric_limits<int>::max()))
    {
      throw std::runtime_error(entry_where + ": field 'id' must be a non-negative integer");
    }
    marker.id = static_cast<int>(id);
    marker.x = readNumber(entry, "x", entry_where);
    marker.y = readNumber(entry, "y", entry_where);
    marker.yaw = readNumber(entry, "yaw", entry_where);
    marker.size_m = readNumber(entry, "size_m", entry_where);
    if (entry["z"])
    {
      marker.z = readNumber(entry, "z", entry_where);
    }
    markers.push_back(marker);
  }
  return MarkerMapFile{root["dictionary"].as<std::string>(), markers};
}

void MarkerMap::saveYaml(const std::string& path, const std::string& comment) const
{
  std::ofstream out(path);
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);)
  {
    out << "# " << line << "\n";
  }
  out << "dictionary: " << dictionary_name_ << "\nmarkers:\n";
  char entry[256];
  for (const MarkerPose& m : markers_)
  {
    std::snprintf(entry, sizeof(entry), "  - {id: %d, x: %.2f, y: %.2f, yaw: %.7f, size_m: %.2f", m.id, m.x, m.y, m.yaw,
                  m.size_m);
    out << entry;
    if (m.z)
    {
      std::snprintf(entry, sizeof(entry), ", z: %.2f", *m.z);
      out << entry;
    }
    out << "}\n";
  }
  out.flush();
  if (!out)
  {
    throw std::runtime_error("marker map '" + path + "': cannot write the file");
  }
}

const MarkerPose* MarkerMap::find(int id) const
{
  const auto it = index_by_id_.find(id);
  return it == index_by_id_.end() ? nullptr : &markers_[it->second];
}

}  // namespace core
}  // namespace uav_mdp_nav
