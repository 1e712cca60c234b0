#include "uav_mdp_nav/core/localization/simulated_localization.h"

namespace uav_mdp_nav
{
namespace core
{
namespace
{
void count(CorrectionStatus status, CorrectionCounts* counts)
{
  ++counts->observations;
  counts->accepted += status == CorrectionStatus::Accepted;
  counts->gated += status == CorrectionStatus::Gated;
  counts->rejected += status == CorrectionStatus::Rejected;
}
}  // namespace

void correctWithFrame(TimedEkf& ekf, double time_s, const std::vector<MarkerObservation>& observations,
                      const MarkerMap& markers, CorrectionCounts* counts)
{
  for (const MarkerObservation& o : observations)
  {
    if (const MarkerPose* marker = markers.find(o.id))
    {
      count(ekf.correct(time_s, o, {marker->x, marker->y}).correction.status, counts);
    }
  }
}

void correctWithFrame(EkfLocalizer& ekf, const std::vector<MarkerObservation>& observations, const MarkerMap& markers,
                      CorrectionCounts* counts)
{
  for (const MarkerObservation& o : observations)
  {
    if (const MarkerPose* marker = markers.find(o.id))
    {
      count(ekf.correct(o, {marker->x, marker->y}).status, counts);
    }
  }
}

}  // namespace core
}  // namespace uav_mdp_nav
