#include "uav_mdp_nav/core/roadmap/roadmap.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <numeric>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "uav_mdp_nav/core/map/footprint_collision.h"

namespace uav_mdp_nav
{
namespace core
{
namespace
{
std::string shortestDouble(double value)
{
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

/// Reads entry[key] as T, or throws naming the file, the list and the entry index.
template <typename T>
T readEntryField(const YAML::Node& entry, const std::string& key, const std::string& where)
{
  if (!entry.IsMap())  // yaml-cpp's operator[] throws its own error, without the file, on anything else
  {
    throw RoadmapError(where + ": must be a mapping with field '" + key + "'");
  }
  const YAML::Node value = entry[key];
  if (!value)
  {
    throw RoadmapError(where + ": missing field '" + key + "'");
  }
  try
  {
    return value.as<T>();
  }
  catch (const YAML::Exception&)
  {
    throw RoadmapError(where + ": field '" + key + "' has the wrong type (value '" + YAML::Dump(value) + "')");
  }
}

std::size_t findRoot(std::vector<std::size_t>& parent, std::size_t i)
{
  while (parent[i] != i)
  {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

}  // namespace

Roadmap::Roadmap(std::string frame_id) : frame_id_(std::move(frame_id)) {}

std::size_t Roadmap::indexOf(int id) const
{
  const auto found = index_of_id_.find(id);
  if (found == index_of_id_.end())
  {
    throw RoadmapError("roadmap has no node with id " + std::to_string(id));
  }
  return found->second;
}

void Roadmap::addNode(int id, double x, double y)
{
  if (hasNode(id))
  {
    throw RoadmapError("duplicate node id " + std::to_string(id));
  }
  if (!std::isfinite(x) || !std::isfinite(y))
  {
    throw RoadmapError("node " + std::to_string(id) + " has non-finite coordinates");
  }
  index_of_id_[id] = nodes_.size();
  nodes_.push_back(RoadmapNode{id, x, y});
  incident_.emplace_back();
}

void Roadmap::addEdge(int from, int to, double length_m)
{
  const std::string name = "edge " + std::to_string(from) + "-" + std::to_string(to);
  if (!hasNode(from) || !hasNode(to))
  {
    throw RoadmapError(name + " names an unknown node id " + std::to_string(hasNode(from) ? to : from));
  }
  if (from == to)
  {
    throw RoadmapError(name + " is a self loop");
  }
  if (!std::isfinite(length_m) || length_m < 0.0)
  {
    throw RoadmapError(name + " has an invalid length " + std::to_string(length_m) + " (must be finite and >= 0)");
  }
  if (hasEdge(from, to))
  {
    throw RoadmapError(name + " is a duplicate");
  }
  incident_[indexOf(from)].push_back(edges_.size());
  incident_[indexOf(to)].push_back(edges_.size());
  edges_.push_back(RoadmapEdge{from, to, length_m});
}

void Roadmap::addEdge(int from, int to)
{
  if (!hasNode(from) || !hasNode(to))
  {
    throw RoadmapError("edge " + std::to_string(from) + "-" + std::to_string(to) + " names an unknown node id");
  }
  const RoadmapNode& a = node(from);
  const RoadmapNode& b = node(to);
  addEdge(from, to, std::hypot(b.x - a.x, b.y - a.y));
}

bool Roadmap::hasEdge(int a, int b) const
{
  if (!hasNode(a) || !hasNode(b))
  {
    return false;
  }
  for (const std::size_t e : incident_[indexOf(a)])
  {
    if ((edges_[e].from == a && edges_[e].to == b) || (edges_[e].from == b && edges_[e].to == a))
    {
      return true;
    }
  }
  return false;
}

std::vector<int> Roadmap::neighbours(int id) const
{
  std::vector<int> result;
  for (const std::size_t e : incident_[indexOf(id)])
  {
    result.push_back(edges_[e].from == id ? edges_[e].to : edges_[e].from);
  }
  return result;
}

std::vector<std::size_t> componentLabels(std::size_t node_count,
                                         const std::vector<std::pair<std::size_t, std::size_t>>& edges)
{
  std::vector<std::size_t> parent(node_count);
  std::iota(parent.begin(), parent.end(), 0);
  for (const auto& [from, to] : edges)
  {
    const std::size_t a = findRoot(parent, from);
    const std::size_t b = findRoot(parent, to);
    if (a != b)
    {
      parent[a] = b;
    }
  }
  std::vector<std::size_t> label(node_count);
  std::vector<std::size_t> label_of_root(node_count, node_count);
  std::size_t next = 0;
  for (std::size_t i = 0; i < node_count; ++i)
  {
    const std::size_t root = findRoot(parent, i);
    if (label_of_root[root] == node_count)
    {
      label_of_root[root] = next++;
    }
    label[i] = label_of_root[root];
  }
  return label;
}

std::vector<std::size_t> Roadmap::componentLabels() const
{
  std::vector<std::pair<std::size_t, std::size_t>> index_edges;
  index_edges.reserve(edges_.size());
  for (const RoadmapEdge& edge : edges_)
  {
    index_edges.emplace_back(indexOf(edge.from), indexOf(edge.to));
  }
  return core::componentLabels(nodes_.size(), index_edges);
}

std::size_t Roadmap::componentCount() const
{
  const std::vector<std::size_t> label = componentLabels();
  return label.empty() ? 0 : *std::max_element(label.begin(), label.end()) + 1;
}

void Roadmap::save(const std::string& path) const
{
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "frame_id" << YAML::Value << frame_id_;
  out << YAML::Key << "nodes" << YAML::Value << YAML::BeginSeq;
  for (const RoadmapNode& n : nodes_)
  {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "id" << YAML::Value << n.id << YAML::Key << "x" << YAML::Value
        << shortestDouble(n.x) << YAML::Key << "y" << YAML::Value << shortestDouble(n.y) << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "edges" << YAML::Value << YAML::BeginSeq;
  for (const RoadmapEdge& e : edges_)
  {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "from" << YAML::Value << e.from << YAML::Key << "to"
        << YAML::Value << e.to << YAML::Key << "length_m" << YAML::Value << shortestDouble(e.length_m) << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;

  std::ofstream file(path);
  file << out.c_str() << "\n";
  if (!file)
  {
    throw RoadmapError("roadmap '" + path + "': cannot be written");
  }
}

Roadmap Roadmap::load(const std::string& path)
{
  const std::string file = "roadmap '" + path + "'";
  YAML::Node root;
  try
  {
    root = YAML::LoadFile(path);
  }
  catch (const YAML::BadFile&)
  {
    throw RoadmapError(file + ": cannot be opened");
  }
  catch (const YAML::Exception& e)
  {
    throw RoadmapError(file + ": is not valid YAML: " + e.what());
  }
  if (!root.IsMap())
  {
    throw RoadmapError(file + ": top level must be a mapping");
  }
  Roadmap roadmap(readEntryField<std::string>(root, "frame_id", file));

  for (const char* list : {"nodes", "edges"})
  {
    if (!root[list])
    {
      throw RoadmapError(file + ": missing field '" + list + "'");
    }
    if (!root[list].IsSequence())
    {
      throw RoadmapError(file + ": field '" + list + "' must be a list");
    }
  }

  const YAML::Node nodes = root["nodes"];
  std::size_t i = 0;
  // Iterators, not operator[]: indexing a yaml-cpp sequence is linear, which made large files quadratic.
  for (auto it = nodes.begin(); it != nodes.end(); ++it, ++i)
  {
    const YAML::Node entry = *it;
    const std::string where = file + ": nodes[" + std::to_string(i) + "]";
    const int id = readEntryField<int>(entry, "id", where);
    const double x = readEntryField<double>(entry, "x", where);
    const double y = readEntryField<double>(entry, "y", where);
    if (roadmap.hasNode(id))
    {
      throw RoadmapError(where + ": field 'id': duplicate node id " + std::to_string(id));
    }
    if (!std::isfinite(x) || !std::isfinite(y))
    {
      throw RoadmapError(where + ": field '" + (std::isfinite(x) ? "y" : "x") + "' must be finite");
    }
    roadmap.addNode(id, x, y);
  }

  const YAML::Node edges = root["edges"];
  i = 0;
  for (auto it = edges.begin(); it != edges.end(); ++it, ++i)
  {
    const YAML::Node entry = *it;
    const std::string where = file + ": edges[" + std::to_string(i) + "]";
    const int from = readEntryField<int>(entry, "from", where);
    const int to = readEntryField<int>(entry, "to", where);
    const double length_m = readEntryField<double>(entry, "length_m", where);
    if (!roadmap.hasNode(from))
    {
      throw RoadmapError(where + ": field 'from': unknown node id " + std::to_string(from));
    }
    if (!roadmap.hasNode(to))
    {
      throw RoadmapError(where + ": field 'to': unknown node id " + std::to_string(to));
    }
    if (from == to)
    {
      throw RoadmapError(where + ": fields 'from' and 'to': self loop on node " + std::to_string(from));
    }
    if (!std::isfinite(length_m) || length_m < 0.0)
    {
      throw RoadmapError(where + ": field 'length_m': must be finite and >= 0 (value " + std::to_string(length_m) +
                         ")");
    }
    if (roadmap.hasEdge(from, to))
    {
      throw RoadmapError(where + ": fields 'from' and 'to': duplicate of an earlier edge " + std::to_string(from) +
                         "-" + std::to_string(to));
    }
    roadmap.addEdge(from, to, length_m);
  }
  return roadmap;
}

std::vector<RoadmapProblem> validateAgainstMap(const Roadmap& roadmap, const FootprintChecker& checker)
{
  std::vector<RoadmapProblem> problems;
  for (const RoadmapNode& n : roadmap.nodes())
  {
    if (!checker.isFree(n.x, n.y))
    {
      problems.push_back(RoadmapProblem{RoadmapProblem::Kind::NodeInCollision, n.id, -1,
                                        "node " + std::to_string(n.id) + " at (" + shortestDouble(n.x) + ", " +
                                            shortestDouble(n.y) + ") is in collision"});
    }
  }
  for (const RoadmapEdge& e : roadmap.edges())
  {
    const RoadmapNode& a = roadmap.node(e.from);
    const RoadmapNode& b = roadmap.node(e.to);
    if (!checker.isSegmentFree(a.x, a.y, b.x, b.y))
    {
      problems.push_back(
          RoadmapProblem{RoadmapProblem::Kind::EdgeInCollision, e.from, e.to,
                         "edge " + std::to_string(e.from) + "-" + std::to_string(e.to) + " is in collision"});
    }
  }
  return problems;
}

}  // namespace core
}  // namespace uav_mdp_nav
