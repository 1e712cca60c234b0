#pragma once

// The simulated localization loop's shared pieces, one copy for every in-process flight (the mission simulation,
// the scripted localization flights, the EKF inside Algorithm 1's rollouts): when the simulated sensors fire (4 Hz
// velocity readings, camera frames), and a frame's observations into the filter.
#include <vector>

#include "uav_mdp_nav/core/localization/ekf.h"
#include "uav_mdp_nav/core/localization/marker_map.h"
#include "uav_mdp_nav/core/localization/observation_model.h"
#include "uav_mdp_nav/core/localization/timed_ekf.h"

namespace uav_mdp_nav
{
namespace core
{
/// When the readings and the frames of a simulated flight are due: one odometry (camera) period after the start,
/// then every period; a step at time t takes each one due by t (1e-9 s of slack for the sums of steps).
class SensorSchedule
{
public:
  SensorSchedule(double odometry_period_s, double camera_period_s, double start_s = 0.0)
    : odometry_period_s_(odometry_period_s), camera_period_s_(camera_period_s)
  {
    restart(start_s);
  }

  /// The first reading and frame one period after start_s.
  void restart(double start_s)
  {
    next_reading_s_ = start_s + odometry_period_s_;
    next_frame_s_ = start_s + camera_period_s_;
  }

  /// Whether a velocity reading is due at time_s; true once per reading.
  bool readingDue(double time_s) { return due(time_s, odometry_period_s_, &next_reading_s_); }
  /// Whether a camera frame is due at time_s; true once per frame.
  bool frameDue(double time_s) { return due(time_s, camera_period_s_, &next_frame_s_); }

  double odometryPeriod() const { return odometry_period_s_; }

private:
  static bool due(double time_s, double period_s, double* next_s)
  {
    if (time_s + 1e-9 < *next_s)
    {
      return false;
    }
    *next_s += period_s;
    return true;
  }

  double odometry_period_s_;
  double camera_period_s_;
  double next_reading_s_ = 0.0;
  double next_frame_s_ = 0.0;
};

/// What the corrections of a flight's frames did.
struct CorrectionCounts
{
  long observations = 0;  ///< observations of known markers offered to the filter
  long accepted = 0;
  long gated = 0;
  long rejected = 0;
};

/// Corrects the filter with one frame's observations, in order, at time_s; an id the marker map lacks is skipped
/// (a detector reports known ids only).
void correctWithFrame(TimedEkf& ekf, double time_s, const std::vector<MarkerObservation>& observations,
                      const MarkerMap& markers, CorrectionCounts* counts);
/// The same for the untimed filter (the scripted localization flights predict it every step themselves).
void correctWithFrame(EkfLocalizer& ekf, const std::vector<MarkerObservation>& observations, const MarkerMap& markers,
                      CorrectionCounts* counts);

}  // namespace core
}  // namespace uav_mdp_nav
