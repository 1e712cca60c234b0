#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace uav_mdp_nav
{
namespace core
{
class FootprintChecker;

/// Raised for an invalid roadmap; the message names the file (when loading) and the field or entry index.
class RoadmapError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/// A roadmap state: a position in the map frame with a stable integer id.
struct RoadmapNode
{
  int id;
  double x;
  double y;
};

/// An undirected edge between two node ids with its nominal length.
struct RoadmapEdge
{
  int from;
  int to;
  double length_m;
};

/// Undirected graph of positions. Node ids are stable (chosen by the caller, not necessarily contiguous); edges
/// keep insertion order. YAML format: frame_id, nodes: [{id, x, y}], edges: [{from, to, length_m}].
class Roadmap
{
public:
  /// An empty roadmap in the given frame.
  explicit Roadmap(std::string frame_id = "map");

  /// Frame of the node coordinates.
  const std::string& frameId() const { return frame_id_; }
  /// Sets the frame of the node coordinates.
  void setFrameId(const std::string& frame_id) { frame_id_ = frame_id; }

  /// Adds a node. @throws RoadmapError on a duplicate id or non-finite coordinates.
  void addNode(int id, double x, double y);
  /// Adds an undirected edge. @throws RoadmapError on unknown ids, self loops, duplicates, NaN/negative length.
  void addEdge(int from, int to, double length_m);
  /// Adds an undirected edge whose length is the Euclidean distance between its nodes.
  void addEdge(int from, int to);

  /// Number of nodes.
  std::size_t nodeCount() const { return nodes_.size(); }
  /// Number of undirected edges.
  std::size_t edgeCount() const { return edges_.size(); }
  /// Nodes in insertion order.
  const std::vector<RoadmapNode>& nodes() const { return nodes_; }
  /// Edges in insertion order.
  const std::vector<RoadmapEdge>& edges() const { return edges_; }

  /// True if a node with this id exists.
  bool hasNode(int id) const { return index_of_id_.count(id) != 0; }
  /// The node with this id. @throws RoadmapError if absent.
  const RoadmapNode& node(int id) const { return nodes_[indexOf(id)]; }
  /// True if an edge joins a and b (either direction).
  bool hasEdge(int a, int b) const;
  /// Ids of the nodes adjacent to id, in edge insertion order.
  std::vector<int> neighbours(int id) const;
  /// Indices into edges() of the edges incident to id.
  const std::vector<std::size_t>& incidentEdges(int id) const { return incident_[indexOf(id)]; }
  /// Number of connected components (isolated nodes count as one each; 0 for an empty roadmap).
  std::size_t componentCount() const;
  /// Per node (in nodes() order) its component, numbered 0.. in order of each component's first node.
  std::vector<std::size_t> componentLabels() const;

  /// Writes the YAML file; doubles use the shortest representation that reads back bit-exactly.
  /// @throws RoadmapError if the file cannot be written.
  void save(const std::string& path) const;
  /// Reads and validates a YAML roadmap. @throws RoadmapError naming the file and the field / entry index.
  static Roadmap load(const std::string& path);

private:
  std::size_t indexOf(int id) const;

  std::string frame_id_;
  std::vector<RoadmapNode> nodes_;
  std::vector<RoadmapEdge> edges_;
  std::unordered_map<int, std::size_t> index_of_id_;
  std::vector<std::vector<std::size_t>> incident_;  // per node index, indices into edges_
};

/// Per node 0..node_count-1 its connected component under the undirected edges (pairs of node indices), numbered
/// 0.. in order of each component's first node.
std::vector<std::size_t> componentLabels(std::size_t node_count,
                                         const std::vector<std::pair<std::size_t, std::size_t>>& edges);

/// One finding of validateAgainstMap().
struct RoadmapProblem
{
  enum class Kind
  {
    NodeInCollision,
    EdgeInCollision
  };
  Kind kind;
  int node_id;  // the node, or the edge's `from`
  int to_id;    // the edge's `to` (-1 for nodes)
  std::string message;
};

/// Reports every node whose footprint is not free and every edge whose swept footprint is not free.
std::vector<RoadmapProblem> validateAgainstMap(const Roadmap& roadmap, const FootprintChecker& checker);

}  // namespace core
}  // namespace uav_mdp_nav
