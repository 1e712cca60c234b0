#include "uav_mdp_nav/core/estimation/hop_start_measurement.h"

#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>
#include <utility>

namespace uav_mdp_nav
{
namespace core
{
std::vector<Hop> hopStartPilotHops(const std::vector<Hop>& hops, int max_hops)
{
  std::vector<Hop> sorted = hops;
  std::sort(sorted.begin(), sorted.end(),
            [](const Hop& a, const Hop& b) { return std::make_pair(a.from, a.to) < std::make_pair(b.from, b.to); });
  if (max_hops <= 0 || sorted.size() <= static_cast<std::size_t>(max_hops))
  {
    return sorted;
  }
  std::vector<Hop> subset;
  subset.reserve(max_hops);
  for (int i = 0; i < max_hops; ++i)
  {
    // Evenly spaced over the sorted list, first and last included.
    const std::size_t index = max_hops == 1 ? 0 : i * (sorted.size() - 1) / (max_hops - 1);
    subset.push_back(sorted[index]);
  }
  return subset;
}

std::uint64_t hopStartPilotSeed(std::uint64_t seed)
{
  return RandomSource::streamSeed(seed, 0x686f7073746172ULL);  // "hopstar": not a rollout index the estimate uses
}

namespace
{
HopArrivalSums add(HopArrivalSums total, const HopArrivalSums& s)
{
  total.rollouts += s.rollouts;
  total.arrivals += s.arrivals;
  total.offset_sq_m2 += s.offset_sq_m2;
  total.belief_offset_sq_m2 += s.belief_offset_sq_m2;
  total.offset_sq_rad2 += s.offset_sq_rad2;
  total.belief_sq_m2 += s.belief_sq_m2;
  total.belief_sq_rad2 += s.belief_sq_rad2;
  return total;
}

/// Per-axis RMS values of the sums (x and y pooled for the position); zeros without arrivals.
HopStartMeasurement::AtState rms(const HopArrivalSums& total)
{
  HopStartMeasurement::AtState m;
  m.arrivals = total.arrivals;
  if (total.arrivals > 0)
  {
    const double n = static_cast<double>(total.arrivals);
    m.offset_position_std_m = std::sqrt(total.offset_sq_m2 / (2.0 * n));
    m.belief_offset_position_std_m = std::sqrt(total.belief_offset_sq_m2 / (2.0 * n));
    m.offset_heading_std_rad = std::sqrt(total.offset_sq_rad2 / n);
    m.belief_position_std_m = std::sqrt(total.belief_sq_m2 / (2.0 * n));
    m.belief_heading_std_rad = std::sqrt(total.belief_sq_rad2 / n);
  }
  return m;
}
}  // namespace

HopStartMeasurement hopStartFromSums(const std::vector<Hop>& hops, const std::vector<HopArrivalSums>& sums,
                                     long min_state_arrivals)
{
  HopArrivalSums total;
  std::map<int, HopArrivalSums> into;
  for (std::size_t i = 0; i < sums.size(); ++i)
  {
    total = add(total, sums[i]);
    into[hops[i].to] = add(into[hops[i].to], sums[i]);
  }
  HopStartMeasurement measured;
  measured.hops = static_cast<int>(sums.size());
  measured.rollouts = total.rollouts;
  measured.arrivals = total.arrivals;
  const HopStartMeasurement::AtState pooled = rms(total);
  measured.offset_position_std_m = pooled.offset_position_std_m;
  measured.belief_offset_position_std_m = pooled.belief_offset_position_std_m;
  measured.offset_heading_std_rad = pooled.offset_heading_std_rad;
  measured.belief_position_std_m = pooled.belief_position_std_m;
  measured.belief_heading_std_rad = pooled.belief_heading_std_rad;
  for (const auto& [state, state_sums] : into)
  {
    if (state_sums.arrivals >= std::max(1L, min_state_arrivals))
    {
      measured.by_state[state] = rms(state_sums);
    }
  }
  return measured;
}

EkfRolloutParams withHopStart(const EkfRolloutParams& ekf, const HopStartMeasurement& measured)
{
  const HopStartPilotParams& pilot = ekf.hop_start_pilot;
  EkfRolloutParams result = ekf;
  // A phase ends when the controller reports ARRIVED on the belief: the next one starts from the belief's offset,
  // the truth off it by the filter's error.
  result.belief_anchored_start = true;
  result.start_offset_position_std_m = measured.belief_offset_position_std_m;
  result.initial_position_std_m = std::max(measured.belief_position_std_m, pilot.min_position_std_m);
  result.initial_heading_std_rad = std::max(measured.belief_heading_std_rad, pilot.min_heading_std_rad);
  // The turn in place re-aims the drone before the hop, on its belief: the arrival's heading offset is gone and the
  // truth's heading is off by minus the belief's error (EkfRolloutParams::heading_aimed_by_belief).
  result.start_offset_heading_std_rad = 0.0;
  result.heading_aimed_by_belief = true;
  auto by_state = std::make_shared<std::map<int, StateHopStart>>();
  for (const auto& [state, m] : measured.by_state)
  {
    (*by_state)[state] = {m.belief_offset_position_std_m, std::max(m.belief_position_std_m, pilot.min_position_std_m),
                          std::max(m.belief_heading_std_rad, pilot.min_heading_std_rad)};
  }
  result.hop_start_by_state = by_state->empty() ? nullptr : std::move(by_state);
  return result;
}

namespace
{
nlohmann::json byStateToJson(const HopStartMeasurement& m)
{
  nlohmann::json by_state = nlohmann::json::object();
  for (const auto& [state, at] : m.by_state)
  {
    by_state[std::to_string(state)] = {{"offset_position_std_m", at.offset_position_std_m},
                                       {"belief_offset_position_std_m", at.belief_offset_position_std_m},
                                       {"offset_heading_std_rad", at.offset_heading_std_rad},
                                       {"belief_position_std_m", at.belief_position_std_m},
                                       {"belief_heading_std_rad", at.belief_heading_std_rad},
                                       {"arrivals", at.arrivals}};
  }
  return by_state;
}
}  // namespace

nlohmann::json hopStartToJson(const HopStartMeasurement& m)
{
  return {{"offset_position_std_m", m.offset_position_std_m},
          {"belief_offset_position_std_m", m.belief_offset_position_std_m},
          {"offset_heading_std_rad", m.offset_heading_std_rad},
          {"belief_position_std_m", m.belief_position_std_m},
          {"belief_heading_std_rad", m.belief_heading_std_rad},
          {"rounds", m.rounds},
          {"converged", m.converged},
          {"hops", m.hops},
          {"rollouts", m.rollouts},
          {"arrivals", m.arrivals},
          {"time_s", m.time_s},
          {"by_state", byStateToJson(m)}};
}

HopStartMeasurement hopStartFromJson(const nlohmann::json& json)
{
  const auto field = [&json](const char* name) -> const nlohmann::json&
  {
    if (!json.is_object() || !json.contains(name))
    {
      throw std::runtime_error(std::string("hop start: missing field '") + name + "'");
    }
    return json.at(name);
  };
  HopStartMeasurement m;
  try
  {
    m.offset_position_std_m = field("offset_position_std_m").get<double>();
    m.belief_offset_position_std_m = field("belief_offset_position_std_m").get<double>();
    m.offset_heading_std_rad = field("offset_heading_std_rad").get<double>();
    m.belief_position_std_m = field("belief_position_std_m").get<double>();
    m.belief_heading_std_rad = field("belief_heading_std_rad").get<double>();
    m.rounds = field("rounds").get<int>();
    m.converged = field("converged").get<bool>();
    m.hops = field("hops").get<int>();
    m.rollouts = field("rollouts").get<long>();
    m.arrivals = field("arrivals").get<long>();
    m.time_s = field("time_s").get<double>();
    if (json.contains("by_state"))
    {
      for (const auto& [state, at] : json.at("by_state").items())
      {
        HopStartMeasurement::AtState& a = m.by_state[std::stoi(state)];
        a.offset_position_std_m = at.at("offset_position_std_m").get<double>();
        a.belief_offset_position_std_m = at.at("belief_offset_position_std_m").get<double>();
        a.offset_heading_std_rad = at.at("offset_heading_std_rad").get<double>();
        a.belief_position_std_m = at.at("belief_position_std_m").get<double>();
        a.belief_heading_std_rad = at.at("belief_heading_std_rad").get<double>();
        a.arrivals = at.at("arrivals").get<long>();
      }
    }
  }
  catch (const nlohmann::json::exception& e)
  {
    throw std::runtime_error(std::string("hop start: a field has the wrong type (") + e.what() + ")");
  }
  for (double value : {m.offset_position_std_m, m.belief_offset_position_std_m, m.offset_heading_std_rad,
                       m.belief_position_std_m, m.belief_heading_std_rad})
  {
    if (!std::isfinite(value) || value < 0.0)
    {
      throw std::runtime_error("hop start: a std is negative or not finite");
    }
  }
  return m;
}

void requireHopStartParams(const TransitionEstimatorParams& params)
{
  const std::string error = params.validate();
  if (!error.empty())
  {
    throw std::invalid_argument(error);
  }
  if (params.belief_model != BeliefModel::Ekf)
  {
    throw std::invalid_argument("the hop start is measured only with belief model ekf");
  }
  const std::string pilot_error = params.ekf_rollout.hop_start_pilot.validate();
  if (!pilot_error.empty())
  {
    throw std::invalid_argument(pilot_error);
  }
}

}  // namespace core
}  // namespace uav_mdp_nav
