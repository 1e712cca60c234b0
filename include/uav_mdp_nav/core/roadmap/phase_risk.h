#pragma once

// What a mission risks outside the hops themselves: the turn in place at a state before each hop (the follower's
// Markov manoeuvre, docs/errata.md E14) and the final alignment and settle at the goal (the supervisor's window),
// per roadmap state and by the size of the turn. The Monte Carlo estimator (estimation/) measures them, the
// planners (planning/) price them: the currency between the two, like hop.h.
#include <cmath>
#include <map>
#include <vector>

namespace uav_mdp_nav
{
namespace core
{
/// The rollouts of one (state, turn bin): how many flew and how they ended.
struct PhaseRiskCell
{
  int samples = 0;
  int successes = 0;                  ///< ended facing the target (settled, for the final alignment), no failure
  int collisions = 0;                 ///< the true footprint touched an obstacle
  int lost_localization = 0;          ///< the supervisor's hold would have given up (its criteria)
  int timeouts = 0;                   ///< not done within the supervisor's limit for the phase
  double mean_time_s = std::nan("");  ///< mean duration of the successful rollouts

  /// successes / samples; 1 for a cell without rollouts (nothing measured: the paper's model, no risk).
  double probability() const { return samples > 0 ? static_cast<double>(successes) / samples : 1.0; }
};

/// Per roadmap state (id), per bin of |turn| in [0, pi]: bin k of `bins` covers [k, k + 1) * pi / bins (the last
/// includes pi). An empty table prices nothing: every phase succeeds.
class PhaseRiskTable
{
public:
  PhaseRiskTable() = default;
  explicit PhaseRiskTable(int bins) : bins_(bins > 0 ? bins : 1) {}

  int bins() const { return bins_; }
  bool empty() const { return cells_.empty(); }
  /// The bin of a turn by `turn_rad` (any sign, wrapped to [-pi, pi) first).
  int binOf(double turn_rad) const
  {
    const double magnitude = std::fabs(std::remainder(turn_rad, 2.0 * M_PI));
    const int bin = static_cast<int>(magnitude / (M_PI / bins_));
    return bin < bins_ ? bin : bins_ - 1;
  }
  /// The turn a bin's rollouts fly: its centre, rad.
  double binCentre(int bin) const { return (bin + 0.5) * M_PI / bins_; }

  void set(int state, int bin, const PhaseRiskCell& cell)
  {
    std::vector<PhaseRiskCell>& row = cells_[state];
    row.resize(bins_);
    row.at(bin) = cell;
  }
  /// The cell, or nullptr where the table has none.
  const PhaseRiskCell* find(int state, int bin) const
  {
    const auto it = cells_.find(state);
    return it == cells_.end() || bin < 0 || bin >= static_cast<int>(it->second.size()) ? nullptr : &it->second[bin];
  }
  /// P(the phase at `state` by `turn_rad` succeeds); 1 where the table has no cell. NaN turn (heading unknown):
  /// the worst bin of the state.
  double successProbability(int state, double turn_rad) const
  {
    if (std::isnan(turn_rad))
    {
      double worst = 1.0;
      for (int bin = 0; bin < bins_; ++bin)
      {
        const PhaseRiskCell* cell = find(state, bin);
        worst = cell != nullptr && cell->probability() < worst ? cell->probability() : worst;
      }
      return worst;
    }
    const PhaseRiskCell* cell = find(state, binOf(turn_rad));
    return cell == nullptr ? 1.0 : cell->probability();
  }
  const std::map<int, std::vector<PhaseRiskCell>>& cells() const { return cells_; }

private:
  int bins_ = 6;
  std::map<int, std::vector<PhaseRiskCell>> cells_;
};

/// Every phase outside the hops, as one roadmap's estimate carries them.
struct PhaseRisks
{
  PhaseRiskTable turn;         ///< the turn in place at a state to face the next one, before the hop
  PhaseRiskTable final_align;  ///< at the goal: the turn to the goal heading and the settle window
  /// The same per incoming hop, where the phases were flown on from the hops' arrivals: turn_by_origin.at(u) holds
  /// the cells of the drones that arrived at s by u -> s (keyed by s). Empty otherwise.
  std::map<int, PhaseRiskTable> turn_by_origin;
  std::map<int, PhaseRiskTable> final_align_by_origin;

  /// A cell of an incoming hop is used from this many rollouts on; fewer: the state's cell over every hop into it.
  static constexpr int kMinOriginSamples = 20;

  /// P(the turn in place at `state` by `turn_rad` succeeds) for a drone that arrived by from -> state (from < 0:
  /// unknown, the start or a re-attachment): the incoming hop's cell when it has kMinOriginSamples, else the state's.
  double turnSuccess(int from, int state, double turn_rad) const
  {
    return successAfter(turn_by_origin, turn, from, state, turn_rad);
  }
  /// The same for the final alignment at the goal `state` by `turn_rad`.
  double finalAlignSuccess(int from, int state, double turn_rad) const
  {
    return successAfter(final_align_by_origin, final_align, from, state, turn_rad);
  }

private:
  static double successAfter(const std::map<int, PhaseRiskTable>& by_origin, const PhaseRiskTable& pooled, int from,
                             int state, double turn_rad)
  {
    const auto origin = std::isnan(turn_rad) ? by_origin.end() : by_origin.find(from);
    if (origin != by_origin.end())
    {
      const PhaseRiskCell* cell = origin->second.find(state, origin->second.binOf(turn_rad));
      if (cell != nullptr && cell->samples >= kMinOriginSamples)
      {
        return cell->probability();
      }
    }
    return pooled.successProbability(state, turn_rad);
  }
};

}  // namespace core
}  // namespace uav_mdp_nav
