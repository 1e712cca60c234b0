#include "uav_mdp_nav/core/roadmap/sparse_roadmap.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace uav_mdp_nav
{
namespace core
{
namespace
{
/// Union-find over sparse states, by id.
class Components
{
public:
  void add(int id) { parent_.emplace(id, id); }
  int find(int id)
  {
    int root = id;
    while (parent_.at(root) != root)
    {
      root = parent_.at(root);
    }
    while (parent_.at(id) != root)  // path compression
    {
      const int next = parent_.at(id);
      parent_[id] = root;
      id = next;
    }
    return root;
  }
  void join(int a, int b) { parent_[find(a)] = find(b); }

private:
  std::unordered_map<int, int> parent_;
};

double distance(const RoadmapNode& a, const RoadmapNode& b)
{
  return std::hypot(b.x - a.x, b.y - a.y);
}
}  // namespace

void SparseRoadmapParams::validate() const
{
  if (!(visibility_radius_m > 0.0) || !std::isfinite(visibility_radius_m))
  {
    throw std::invalid_argument("visibility_radius_m must be positive and finite, got " +
                                std::to_string(visibility_radius_m));
  }
}

SparseRoadmapResult sparsifyRoadmap(const Roadmap& dense, const FootprintChecker& field,
                                    const FootprintChecker& verifier, const SparseRoadmapParams& params)
{
  params.validate();
  const auto sees = [&field, &verifier](const RoadmapNode& a, const RoadmapNode& b)
  { return field.isSegmentFree(a.x, a.y, b.x, b.y) && verifier.isSegmentFree(a.x, a.y, b.x, b.y); };

  // 1. Guards.
  std::vector<const RoadmapNode*> guards;
  std::unordered_map<int, int> guard_of;  // dense id -> its guard's id
  for (const RoadmapNode& node : dense.nodes())
  {
    std::vector<std::pair<double, const RoadmapNode*>> near;
    for (const RoadmapNode* guard : guards)
    {
      const double d = distance(*guard, node);
      if (d <= params.visibility_radius_m)
      {
        near.emplace_back(d, guard);
      }
    }
    std::sort(near.begin(), near.end(),
              [](const auto& a, const auto& b)
              { return a.first < b.first || (a.first == b.first && a.second->id < b.second->id); });
    const RoadmapNode* seen_by = nullptr;
    for (const auto& candidate : near)
    {
      if (sees(*candidate.second, node))
      {
        seen_by = candidate.second;
        break;
      }
    }
    if (seen_by == nullptr)
    {
      guards.push_back(&node);
      seen_by = &node;
    }
    guard_of[node.id] = seen_by->id;
  }

  SparseRoadmapResult result;
  result.roadmap.setFrameId(dense.frameId());
  Components components;
  for (const RoadmapNode* guard : guards)
  {
    result.roadmap.addNode(guard->id, guard->x, guard->y);
    components.add(guard->id);
  }
  result.guards = guards.size();

  // 2. Direct guard-to-guard edges where the dense roadmap joins their states.
  std::unordered_set<std::uint64_t> checked;  // guard pairs whose segment was checked
  const auto key = [](int a, int b)
  {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(std::min(a, b))) << 32) |
           static_cast<std::uint32_t>(std::max(a, b));
  };
  for (const RoadmapEdge& edge : dense.edges())
  {
    const int gu = guard_of.at(edge.from);
    const int gv = guard_of.at(edge.to);
    if (gu == gv || result.roadmap.hasEdge(gu, gv) || checked.count(key(gu, gv)) != 0)
    {
      continue;
    }
    const bool free = sees(dense.node(gu), dense.node(gv));
    checked.insert(key(gu, gv));
    if (free)
    {
      result.roadmap.addEdge(gu, gv);
      components.join(gu, gv);
      ++result.guard_edges;
    }
  }

  // 3. Connectors where the guards are not joined yet: guard(u) sees u, u-v is a dense edge, v is seen by guard(v).
  const auto keep = [&](int id)
  {
    if (!result.roadmap.hasNode(id))
    {
      const RoadmapNode& node = dense.node(id);
      result.roadmap.addNode(id, node.x, node.y);
      components.add(id);
      ++result.connectors;
    }
  };
  const auto join = [&](int a, int b)
  {
    if (a != b && !result.roadmap.hasEdge(a, b))
    {
      result.roadmap.addEdge(a, b);
    }
    components.join(a, b);
  };
  for (const RoadmapEdge& edge : dense.edges())
  {
    const int gu = guard_of.at(edge.from);
    const int gv = guard_of.at(edge.to);
    if (components.find(gu) == components.find(gv))
    {
      continue;
    }
    keep(edge.from);
    keep(edge.to);
    join(gu, edge.from);
    join(edge.from, edge.to);
    join(edge.to, gv);
  }
  return result;
}

}  // namespace core
}  // namespace uav_mdp_nav
