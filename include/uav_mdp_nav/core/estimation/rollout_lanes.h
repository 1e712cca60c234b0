#pragma once

// The Monte Carlo rollouts of one hop flown in SIMD lanes: the true-pose and Gauss-Markov belief-error closed loop of
// closed_loop.h (switching controller, eqs. 7-9 and 18-19; noisy unicycle, eqs. 3-4; the distance field's footprint
// check), one rollout per lane, structure of arrays across rollouts. Google Highway, statically dispatched to the
// one target this build compiles for (laneSimdTarget(); part of the cache key). Rollout i draws from its own stream
// (xoshiro256+ seeded by rolloutSeed, Box-Muller normals), so its outcome depends neither on the lane it lands in nor
// on the thread count. The draws differ from RandomSource's (ziggurat), so the lanes agree with the scalar path in
// distribution, not rollout by rollout (test_rollout_lanes).
//
// This header is plain data: the Highway code lives in rollout_lanes.cpp alone, compiled for the lanes' target.
#include <cstdint>

namespace uav_mdp_nav
{
namespace core
{
/// The distance field's grid as DistanceFieldChecker::isFree reads it: free where the clearance exceeds the radius.
struct LaneClearanceGrid
{
  const float* clearance = nullptr;  ///< rows x cols, row-major
  int cols = 0;
  int rows = 0;
  double origin_x_m = 0.0;
  double origin_y_m = 0.0;
  double cells_per_m = 1.0;
  float radius_m = 0.0f;
};

/// One hop's rollouts [first_rollout, end_rollout) for the lanes; every number as the scalar closed loop takes it.
struct LaneHopFlight
{
  LaneClearanceGrid grid;
  double start_x = 0.0, start_y = 0.0, start_theta = 0.0;
  double target_x = 0.0, target_y = 0.0, target_theta = 0.0;
  double dt_s = 0.05;
  long max_steps = 0;

  // ControllerParams (switching_controller.h)
  double kp1 = 0.0, kp2 = 0.0, kd1 = 0.0, kd2 = 0.0;
  double min_compensator_speed_mps = 0.0;
  double heading_gain_radps = 0.0, heading_shape = 0.0;
  double switch_radius_m = 0.0, approach_radius_m = 0.0, heading_tolerance_rad = 0.0;
  double max_linear_speed_mps = 0.0, max_angular_speed_radps = 0.0;

  // MotionNoiseParams (unicycle_model.h)
  double eta_v = 0.0, eta_w = 0.0, sigma_v = 0.0, sigma_w = 0.0;
  bool noise_per_rollout = false;  ///< NoiseMode::PerRollout: one draw per rollout, a constant velocity bias

  // EstimationErrorParams (estimation_error.h); all stds 0: the controller sees the true pose
  double belief_position_std_m = 0.0;
  double belief_heading_std_rad = 0.0;
  double belief_correlation_time_s = 1.0;

  /// The xoshiro256+ state of rollout i's stream, 4 words at 4 * (i - first_rollout): Xoshiro256Plus(rolloutSeed(seed,
  /// from, to, i)).state() (common/random.h, transition_estimator.h), filled in by the caller.
  const std::uint64_t* rollout_states = nullptr;
  int first_rollout = 0;
  int end_rollout = 0;
};

/// How one lane's rollout ended: the fields of ClosedLoopResult that judgeHopFlight reads.
struct LaneRolloutEnd
{
  double x = 0.0, y = 0.0, theta = 0.0;  ///< the true final pose
  long steps = 0;
  bool arrived = false;
  bool collided = false;  ///< the footprint touched an obstacle (the flight's visitor stopped it)
};

/// Flies rollouts [first_rollout, end_rollout) of `flight`; ends[i - first_rollout] receives rollout i's end.
void flyRolloutLanes(const LaneHopFlight& flight, LaneRolloutEnd* ends);

/// The Highway target the lanes are compiled for ("AVX3", "AVX2", "SSE4", "EMU128", ...).
const char* laneSimdTarget();
/// Rollouts flown side by side (doubles per vector of that target).
int laneCount();

}  // namespace core
}  // namespace uav_mdp_nav
