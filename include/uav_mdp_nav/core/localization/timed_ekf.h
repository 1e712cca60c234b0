#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "uav_mdp_nav/core/common/param_fields.h"
#include "uav_mdp_nav/core/localization/ekf.h"

namespace uav_mdp_nav
{
namespace core
{
/// Settings of the time-keeping around the EKF.
struct TimedEkfParams
{
  EkfParams ekf;
  /// An input stamped earlier than the filter's time by more than this is stale and dropped (s, >= 0). Up to it, an
  /// observation is fused at the filter's time: the pose moves at most 0.4 m/s x tolerance meanwhile.
  double stale_tolerance_s = 0.1;
  /// Longer predictions are split into steps of at most this (s, > 0): eq. 13-14 linearize over one step.
  double max_prediction_step_s = 0.05;
  /// The period one velocity reading averages over (s, >= 0; 0 = since the previous reading, whatever the gap).
  /// With it, a reading more than 1.5 periods after the previous one means readings were lost: the time before its
  /// own period is unknown motion, predicted with this reading but with the missed_reading_std_* velocity error
  /// held over it added to the covariance, so that the observations after the gap are not gated out.
  double reading_period_s = 0.0;
  double missed_reading_std_linear_mps = 0.2;
  double missed_reading_std_angular_radps = 0.3;

  /// Empty when valid, otherwise a message naming the bad field.
  std::string validate() const;
};

/// The declaration of TimedEkfParams' fields (common/param_fields.h): the keys of config/ekf_localization.yaml.
template <typename Visitor>
void visitFields(TimedEkfParams& p, Visitor& v)
{
  v.group("", p.ekf);
  v.field(param("stale_tolerance_s", "s", "an input older than the filter by more than this is dropped")
              .nonNegative()
              .estimate(),
          p.stale_tolerance_s);
  v.field(param("max_prediction_step_s", "s", "longer predictions are split into steps of at most this")
              .positive()
              .estimate(),
          p.max_prediction_step_s);
  v.field(param("reading_period_s", "s", "the period one velocity reading averages over (0: since the previous one)")
              .nonNegative()
              .estimate(),
          p.reading_period_s);
  v.field(param("missed_reading_std_linear_mps", "m/s", "velocity error held over the motion of lost readings")
              .nonNegative()
              .estimate(),
          p.missed_reading_std_linear_mps);
  v.field(param("missed_reading_std_angular_radps", "rad/s", "the same for w").nonNegative().estimate(),
          p.missed_reading_std_angular_radps);
}

/// The ekf_localization node's defaults (config/ekf_localization.yaml shows them): Q of eq. 4 with the velocity
/// readings' own noise added (unicycle_sim's 0.02 held over 0.25 s is 0.01 in eq. 3's units: sigma = hypot(0.01,
/// 0.01) = 0.0141), each reading averaging over unicycle_sim's 4 Hz period.
inline TimedEkfParams localizationNodeFilterDefaults()
{
  TimedEkfParams params;
  params.ekf.motion_noise.sigma_v = 0.0141;
  params.ekf.motion_noise.sigma_w = 0.0141;
  params.reading_period_s = 0.25;
  return params;
}

/// What became of a stamped input.
enum class TimedInputStatus
{
  Used,     ///< predicted to its stamp and used
  Stale,    ///< stamped earlier than the filter's time by more than stale_tolerance_s: dropped
  Invalid,  ///< non-finite value or stamp, or a prediction the EKF refused: dropped
};
const char* toString(TimedInputStatus status);

/// Outcome of a stamped velocity input or prediction, with the reason when it was not used.
struct TimedInputResult
{
  TimedInputStatus status = TimedInputStatus::Used;
  std::string reason;  ///< empty when used
  bool used() const { return status == TimedInputStatus::Used; }
};

/// Outcome of a stamped correction.
struct TimedCorrectionResult
{
  TimedInputStatus input = TimedInputStatus::Used;  ///< Stale or Invalid: dropped before the EKF saw it
  CorrectionResult correction;  ///< the EKF's verdict (Rejected with the reason when the input was dropped)
  bool stale() const { return input == TimedInputStatus::Stale; }
};

/// The EKF of ekf.h driven by stamped inputs that arrive in any order: it keeps the filter's time and the
/// velocity in effect (zero-order hold), predicts to each input's stamp before using it, and drops inputs that are
/// older than the filter's time by more than a tolerance. Time is an argument (docs/style.md 2): stamps in seconds.
///
/// A velocity reading averages the motion over the period since the previous reading, so it is only known at the
/// period's end. Observations inside the period are fused on a prediction with the previous reading's velocity
/// (provisional: what extrapolatedTo and the controller see meanwhile); when the reading arrives the filter goes
/// back to the start of its period, predicts with the reading over all of it and fuses those observations again
/// at their times. Without that, the previous period's turn rate was integrated over most of each period (15 Hz
/// frames, 4 Hz readings): a turn reversal left the heading 0.2 rad off with a covariance small enough for the
/// gate to refuse every observation that would have told (docs/nodes/ekf_localization.md).
class TimedEkf
{
public:
  /// Throws std::invalid_argument when params are invalid.
  explicit TimedEkf(const TimedEkfParams& params);

  /// Sets the estimate (filter unchanged and reason returned on invalid input, as EkfLocalizer::initialize). With
  /// no time_s the filter's time is taken from the next stamped input; the held velocity is reset to zero.
  std::string initialize(const Pose2D& pose, const Eigen::Matrix3d& covariance, std::optional<double> time_s = {});

  /// A velocity reading that averages the motion over the period ending at time_s (the Bebop's optical flow),
  /// since the previous reading: re-predicts that period with it (observations in it fused again at their
  /// times), then holds it. Stale or Invalid, with the reason, when it was not used.
  TimedInputResult addVelocityReading(double time_s, const Velocity2D& velocity);

  /// A command in effect from time_s on: predicts to time_s with the held velocity, then holds the command.
  /// Stale or Invalid, with the reason, when it was not used.
  TimedInputResult addVelocityCommand(double time_s, const Velocity2D& velocity);

  /// Predicts to time_s under the held velocity (no-op for time_s at or before the filter's time). Invalid, with
  /// the reason, on a non-finite time or a prediction the EKF refused.
  TimedInputResult predictTo(double time_s);

  /// Predicts to the observation's stamp and corrects with it (at the filter's time when slightly older). Between
  /// readings the verdict is provisional: the next reading fuses the observation again on the right prediction.
  TimedCorrectionResult correct(double time_s, const MarkerObservation& observation, const Eigen::Vector2d& landmark);

  /// The estimate extrapolated to time_s under the held velocity; this filter is left unchanged.
  EkfLocalizer extrapolatedTo(double time_s) const;
  /// The mean of extrapolatedTo(time_s), bit for bit, without the covariance: what a controller acting on the
  /// published belief sees (the Monte Carlo rollouts call it every control step).
  Pose2D extrapolatedPoseTo(double time_s) const;

  bool initialized() const { return ekf_.initialized(); }
  const EkfLocalizer& filter() const { return ekf_; }
  /// EkfLocalizer::setGatedReasons of the filter (call it before the first input: the filter's saved states copy it).
  void setGatedReasons(bool on) { ekf_.setGatedReasons(on); }
  /// The filter's time, or none before the first stamped input.
  std::optional<double> time() const { return time_s_; }
  /// Stamp of the last accepted correction, or none.
  std::optional<double> lastCorrectionTime() const { return last_correction_s_; }
  const Velocity2D& heldVelocity() const { return held_velocity_; }
  const TimedEkfParams& params() const { return params_; }

private:
  /// Used when an input stamped time_s may be used, else Stale or Invalid and why.
  TimedInputResult checkStamp(double time_s, const char* what) const;
  /// Invalid naming a non-finite velocity field, else checkStamp.
  TimedInputResult checkVelocityInput(double time_s, const Velocity2D& velocity, const char* what) const;
  static std::string predictFilter(EkfLocalizer& ekf, const Velocity2D& velocity, double dt, double max_step_s);
  /// Back to the start of the reading period, then predicts over it with velocity, re-fusing its observations;
  /// the part of it before uncovered_until_s (readings lost) as unknown motion.
  void replayPeriod(const Velocity2D& velocity, double uncovered_until_s);
  /// Adds duration_s's share of the covariance of the missed_reading_std_* velocity error held over span_s.
  void addUnknownMotion(double duration_s, double span_s);
  /// The current estimate becomes the start of the next reading period.
  void startPeriod();

  TimedEkfParams params_;
  EkfLocalizer ekf_;
  std::optional<double> time_s_;
  std::optional<double> last_correction_s_;
  Velocity2D held_velocity_;

  /// The filter as it was at the last reading (or the stamped initialization), and the observations fused since,
  /// at the times they were fused: what a reading re-predicts. Empty with commands, which hold from their stamp.
  struct PeriodStart
  {
    EkfLocalizer ekf;
    double time_s;
    std::optional<double> last_correction_s;
  };
  struct FusedObservation
  {
    double time_s;
    MarkerObservation observation;
    Eigen::Vector2d landmark;
  };
  std::optional<PeriodStart> period_start_;
  std::vector<FusedObservation> period_observations_;  // cleared, not freed: no allocation once warm
};

}  // namespace core
}  // namespace uav_mdp_nav
