// The hop rollouts in SIMD lanes (rollout_lanes.h). Compiled for one Highway target (HWY_STATIC_TARGET, set by this
// file's -march flags in CMakeLists.txt); it includes no other core header, so no inline function of the scalar
// path is compiled here for that target. Each step is closed_loop.h's flyClosedLoop with the switching controller,
// lane by lane: the modes are masks, and a lane whose rollout ends is refilled with the hop's next rollout.
#include "uav_mdp_nav/core/estimation/rollout_lanes.h"

#include <cmath>
#include <cstddef>

#include <hwy/highway.h>
#include <hwy/contrib/math/math-inl.h>

HWY_BEFORE_NAMESPACE();
namespace uav_mdp_nav
{
namespace core
{
namespace HWY_NAMESPACE
{
namespace hn = hwy::HWY_NAMESPACE;
using D = hn::ScalableTag<double>;
using DU = hn::RebindToUnsigned<D>;
using DI = hn::RebindToSigned<D>;
using V = hn::Vec<D>;
using VU = hn::Vec<DU>;
using M = hn::Mask<D>;

constexpr std::size_t kMaxLanes = 16;  // a 1024-bit vector of doubles; Lanes(d) is at most this
constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;

// ControlMode's values (switching_controller.h) as lane numbers.
constexpr double kIdle = 0.0;
constexpr double kDfl = 1.0;
constexpr double kArrived = 3.0;
constexpr double kHeading = 2.0;

/// xoshiro256+ (common/random.h's Xoshiro256Plus), one stream per lane.
struct LaneRandom
{
  VU s0, s1, s2, s3;

  VU next()
  {
    const VU result = hn::Add(s0, s3);
    const VU t = hn::ShiftLeft<17>(s1);
    s2 = hn::Xor(s2, s0);
    s3 = hn::Xor(s3, s1);
    s1 = hn::Xor(s1, s2);
    s0 = hn::Xor(s0, s3);
    s2 = hn::Xor(s2, t);
    s3 = hn::RotateRight<19>(s3);  // rotl 45
    return result;
  }

  /// Uniform in [0, 1) from the top 53 bits, as Xoshiro256Plus::uniform01.
  V uniform01(D d)
  {
    const DI di;
    const V top = hn::ConvertTo(d, hn::BitCast(di, hn::ShiftRight<11>(next())));
    return hn::Mul(top, hn::Set(d, 0x1.0p-53));
  }

  /// Two independent standard normals per lane (Box-Muller): r = sqrt(-2 ln u1), z = r (cos 2 pi u2, sin 2 pi u2).
  void normals(D d, V* z0, V* z1)
  {
    const V u1 = hn::Sub(hn::Set(d, 1.0), uniform01(d));  // (0, 1]: the log stays finite
    const V angle = hn::Mul(hn::Set(d, kTwoPi), uniform01(d));
    const V r = hn::Sqrt(hn::Mul(hn::Set(d, -2.0), hn::Log(d, u1)));
    *z0 = hn::Mul(r, hn::Cos(d, angle));
    *z1 = hn::Mul(r, hn::Sin(d, angle));
  }
};

/// An angle to [-pi, pi) (common/angles.h's wrapAngle; every angle here lies within a few turns of the range).
V wrap(D d, V angle)
{
  const V turns = hn::Floor(hn::Mul(hn::Add(angle, hn::Set(d, kPi)), hn::Set(d, 1.0 / kTwoPi)));
  return hn::Sub(angle, hn::Mul(turns, hn::Set(d, kTwoPi)));
}

V clampAbs(D d, V value, double limit)
{
  return hn::Min(hn::Max(value, hn::Set(d, -limit)), hn::Set(d, limit));
}

/// DistanceFieldChecker::isFree per lane: the clearance sub-cell gathered, outside the map (and NaN) not free.
M isFree(D d, const LaneClearanceGrid& grid, V x, V y)
{
  const V fx = hn::Mul(hn::Sub(x, hn::Set(d, grid.origin_x_m)), hn::Set(d, grid.cells_per_m));
  const V fy = hn::Mul(hn::Sub(y, hn::Set(d, grid.origin_y_m)), hn::Set(d, grid.cells_per_m));
  const V zero = hn::Zero(d);
  const M inside = hn::And(hn::And(hn::Ge(fx, zero), hn::Ge(fy, zero)),
                           hn::And(hn::Lt(fx, hn::Set(d, grid.cols)), hn::Lt(fy, hn::Set(d, grid.rows))));
  // Cell index in doubles (exact below 2^53), cell 0 for lanes outside; then one gather of the float field.
  const V cell = hn::IfThenElseZero(inside, hn::MulAdd(hn::Floor(fy), hn::Set(d, grid.cols), hn::Floor(fx)));
  const hn::Rebind<std::int32_t, D> di32;
  const hn::Rebind<float, D> df32;
  const auto clearance = hn::GatherIndex(df32, grid.clearance, hn::DemoteTo(di32, cell));
  return hn::And(inside, hn::Gt(hn::PromoteTo(d, clearance), hn::Set(d, static_cast<double>(grid.radius_m))));
}

/// The lanes' state: one rollout per lane, structure of arrays.
struct Lanes
{
  V x, y, theta;                    // true pose
  V error_x, error_y, error_theta;  // the Gauss-Markov belief error
  V xi;                             // the DFL compensator's speed
  V mode;                           // ControlMode
  V steps;
  V bias_v, bias_w;  // NoiseMode::PerRollout's standard normals
  V active;          // 1: the lane flies a rollout
  LaneRandom rng;
};

/// Flies one LaneHopFlight: every lane steps together; a lane whose rollout ended is recorded and refilled.
class HopLanes
{
public:
  HopLanes(const LaneHopFlight& flight, LaneRolloutEnd* ends) : f_(flight), ends_(ends), n_(hn::Lanes(d_))
  {
    decay_ = std::exp(-f_.dt_s / f_.belief_correlation_time_s);
    const double innovation = std::sqrt(1.0 - decay_ * decay_);
    position_innovation_ = innovation * f_.belief_position_std_m;
    heading_innovation_ = innovation * f_.belief_heading_std_rad;
    belief_error_ = f_.belief_position_std_m > 0.0 || f_.belief_heading_std_rad > 0.0;
    target_cos_ = std::cos(f_.target_theta);
    target_sin_ = std::sin(f_.target_theta);
  }

  void fly()
  {
    if (f_.max_steps <= 0)
    {
      for (int i = f_.first_rollout; i < f_.end_rollout; ++i)
      {
        LaneRolloutEnd& end = ends_[i - f_.first_rollout];
        end = LaneRolloutEnd{};
        end.x = f_.start_x;
        end.y = f_.start_y;
        end.theta = f_.start_theta;
      }
      return;
    }
    next_rollout_ = f_.first_rollout;
    for (std::size_t lane = 0; lane < n_; ++lane)
    {
      rollout_[lane] = -1;
    }
    Lanes lanes;
    const V zero = hn::Zero(d_);
    lanes.x = lanes.y = lanes.theta = lanes.error_x = lanes.error_y = lanes.error_theta = zero;
    lanes.xi = hn::Set(d_, f_.min_compensator_speed_mps);
    lanes.mode = lanes.steps = lanes.bias_v = lanes.bias_w = lanes.active = zero;
    const VU zero_u = hn::Zero(du_);
    lanes.rng = {zero_u, zero_u, zero_u, zero_u};
    HWY_ALIGN double every_lane[kMaxLanes];
    for (std::size_t lane = 0; lane < n_; ++lane)
    {
      every_lane[lane] = 1.0;
    }
    refill(hn::Gt(hn::Load(d_, every_lane), zero), &lanes);
    while (!hn::AllFalse(d_, hn::Gt(lanes.active, zero)))
    {
      const M done = step(&lanes);
      if (!hn::AllFalse(d_, done))
      {
        refill(done, &lanes);
      }
    }
  }

private:
  /// One control step of every lane (flyClosedLoop's loop body); returns the active lanes whose rollout ended.
  M step(Lanes* l)
  {
    const D d = d_;
    V z_v, z_w, z_x, z_y, z_theta, unused;
    l->rng.normals(d, &z_v, &z_w);
    V seen_x = l->x, seen_y = l->y, seen_theta = l->theta;
    if (belief_error_)
    {
      l->rng.normals(d, &z_x, &z_y);
      l->rng.normals(d, &z_theta, &unused);
      seen_x = hn::Add(l->x, l->error_x);
      seen_y = hn::Add(l->y, l->error_y);
      seen_theta = wrap(d, hn::Add(l->theta, l->error_theta));
    }
    // targetError, eq. 8, of what the controller sees.
    const V dx = hn::Sub(seen_x, hn::Set(d, f_.target_x));
    const V dy = hn::Sub(seen_y, hn::Set(d, f_.target_y));
    const V c = hn::Set(d, target_cos_), s = hn::Set(d, target_sin_);
    const V error_x = hn::Add(hn::Mul(c, dx), hn::Mul(s, dy));
    const V error_y = hn::Sub(hn::Mul(c, dy), hn::Mul(s, dx));
    const V error_theta = wrap(d, hn::Sub(seen_theta, hn::Set(d, f_.target_theta)));
    const V position = hn::Sqrt(hn::Add(hn::Mul(dx, dx), hn::Mul(dy, dy)));

    // eq. 7 with SwitchingController's hysteresis.
    const M approaching = hn::Lt(l->mode, hn::Set(d, 1.5));  // Idle or Dfl
    const V handover = hn::IfThenElse(approaching, hn::Set(d, f_.approach_radius_m), hn::Set(d, f_.switch_radius_m));
    const M dfl = hn::Ge(position, handover);
    const M restart = hn::AndNot(hn::Eq(l->mode, hn::Set(d, kDfl)), dfl);
    if (!hn::AllFalse(d, restart))
    {
      l->xi = restartCompensator(restart, seen_x, seen_y, seen_theta, l->xi);
    }
    // DflController::compute, eqs. 18-19.
    const V ce = hn::Cos(d, error_theta), se = hn::Sin(d, error_theta);
    const V u1 = hn::Sub(hn::Mul(hn::Set(d, -f_.kp1), error_x), hn::Mul(hn::Mul(hn::Set(d, f_.kd1), l->xi), ce));
    const V u2 = hn::Sub(hn::Mul(hn::Set(d, -f_.kp2), error_y), hn::Mul(hn::Mul(hn::Set(d, f_.kd2), l->xi), se));
    const V dfl_angular = hn::Div(hn::Sub(hn::Mul(u2, ce), hn::Mul(u1, se)), l->xi);
    const V acceleration = hn::Add(hn::Mul(u1, ce), hn::Mul(u2, se));
    V xi_next = hn::Add(l->xi, hn::Mul(acceleration, hn::Set(d, f_.dt_s)));
    const V min_speed = hn::Set(d, f_.min_compensator_speed_mps);
    xi_next = hn::IfThenElse(hn::Lt(hn::Abs(xi_next), min_speed), hn::CopySign(min_speed, l->xi), xi_next);
    xi_next = clampAbs(d, xi_next, f_.max_linear_speed_mps);
    l->xi = hn::IfThenElse(dfl, xi_next, l->xi);
    // Inside epsilon: Arrived within the heading band, else the heading controller of eq. 9.
    const M was_arrived = hn::Eq(l->mode, hn::Set(d, kArrived));
    const V band =
        hn::IfThenElse(was_arrived, hn::Set(d, 2.0 * f_.heading_tolerance_rad), hn::Set(d, f_.heading_tolerance_rad));
    const M arrived = hn::AndNot(dfl, hn::Lt(hn::Abs(error_theta), band));
    const M heading = hn::Not(hn::Or(dfl, arrived));
    V angular = hn::IfThenElseZero(dfl, clampAbs(d, dfl_angular, f_.max_angular_speed_radps));
    if (!hn::AllFalse(d, heading))
    {
      const V heading_angular =
          hn::Mul(hn::Set(d, -f_.heading_gain_radps), hn::Tanh(d, hn::Mul(hn::Set(d, f_.heading_shape), error_theta)));
      angular = hn::IfThenElse(heading, clampAbs(d, heading_angular, f_.max_angular_speed_radps), angular);
    }
    const V linear = hn::IfThenElseZero(dfl, xi_next);
    l->mode =
        hn::IfThenElse(dfl, hn::Set(d, kDfl), hn::IfThenElse(arrived, hn::Set(d, kArrived), hn::Set(d, kHeading)));

    // NoisyUnicycle::step, eqs. 3-4: std = eta |u| + sigma, folded into the velocity.
    const V std_v = hn::Add(hn::Mul(hn::Set(d, f_.eta_v), hn::Abs(linear)), hn::Set(d, f_.sigma_v));
    const V std_w = hn::Add(hn::Mul(hn::Set(d, f_.eta_w), hn::Abs(angular)), hn::Set(d, f_.sigma_w));
    V noise_v, noise_w;
    if (f_.noise_per_rollout)
    {
      noise_v = l->bias_v;
      noise_w = l->bias_w;
    }
    else
    {
      const V scale = hn::Set(d, 1.0 / std::sqrt(f_.dt_s));
      noise_v = hn::Mul(z_v, scale);
      noise_w = hn::Mul(z_w, scale);
    }
    const V velocity_v = hn::Add(linear, hn::Mul(noise_v, std_v));
    const V velocity_w = hn::Add(angular, hn::Mul(noise_w, std_w));
    const V distance = hn::Mul(velocity_v, hn::Set(d, f_.dt_s));
    const V moved_x = hn::Add(l->x, hn::Mul(distance, hn::Cos(d, l->theta)));
    const V moved_y = hn::Add(l->y, hn::Mul(distance, hn::Sin(d, l->theta)));
    const V moved_theta = wrap(d, hn::Add(l->theta, hn::Mul(velocity_w, hn::Set(d, f_.dt_s))));
    l->x = hn::IfThenElse(arrived, l->x, moved_x);
    l->y = hn::IfThenElse(arrived, l->y, moved_y);
    l->theta = hn::IfThenElse(arrived, l->theta, moved_theta);
    if (belief_error_)
    {
      // GaussMarkovPoseError::advance.
      const V decay = hn::Set(d, decay_);
      l->error_x = hn::Add(hn::Mul(decay, l->error_x), hn::Mul(hn::Set(d, position_innovation_), z_x));
      l->error_y = hn::Add(hn::Mul(decay, l->error_y), hn::Mul(hn::Set(d, position_innovation_), z_y));
      l->error_theta = hn::Add(hn::Mul(decay, l->error_theta), hn::Mul(hn::Set(d, heading_innovation_), z_theta));
    }
    l->steps = hn::Add(l->steps, hn::IfThenZeroElse(arrived, hn::Set(d, 1.0)));
    const M collided = hn::AndNot(arrived, hn::Not(isFree(d, f_.grid, l->x, l->y)));
    const M timed_out = hn::Ge(l->steps, hn::Set(d, static_cast<double>(f_.max_steps)));
    arrived_ = arrived;
    collided_ = collided;
    return hn::And(hn::Gt(l->active, hn::Zero(d)), hn::Or(hn::Or(arrived, collided), timed_out));
  }

  /// Records the rollouts of the `ended` lanes and starts the hop's next rollouts in them (the lanes go idle once
  /// every rollout has started). Only the fresh lanes draw their initial values, so each rollout's stream is its own.
  void refill(M ended, Lanes* l)
  {
    const D d = d_;
    HWY_ALIGN double x[kMaxLanes], y[kMaxLanes], theta[kMaxLanes], steps[kMaxLanes], arrived[kMaxLanes],
        collided[kMaxLanes], fresh[kMaxLanes], active[kMaxLanes];
    HWY_ALIGN std::uint64_t s[4][kMaxLanes];
    const V one = hn::Set(d, 1.0);
    hn::Store(l->x, d, x);
    hn::Store(l->y, d, y);
    hn::Store(l->theta, d, theta);
    hn::Store(l->steps, d, steps);
    hn::Store(hn::IfThenElseZero(arrived_, one), d, arrived);
    hn::Store(hn::IfThenElseZero(collided_, one), d, collided);
    hn::Store(hn::IfThenElseZero(ended, one), d, fresh);
    hn::Store(l->active, d, active);
    VU* words[4] = {&l->rng.s0, &l->rng.s1, &l->rng.s2, &l->rng.s3};
    for (int k = 0; k < 4; ++k)
    {
      hn::Store(*words[k], du_, s[k]);
    }
    for (std::size_t lane = 0; lane < n_; ++lane)
    {
      if (fresh[lane] == 0.0)
      {
        continue;
      }
      if (rollout_[lane] >= 0)
      {
        LaneRolloutEnd& end = ends_[rollout_[lane] - f_.first_rollout];
        end.x = x[lane];
        end.y = y[lane];
        end.theta = theta[lane];
        end.steps = static_cast<long>(steps[lane]);
        end.arrived = arrived[lane] != 0.0;
        end.collided = collided[lane] != 0.0;
      }
      if (next_rollout_ < f_.end_rollout)
      {
        rollout_[lane] = next_rollout_;
        const std::uint64_t* state = f_.rollout_states + 4 * static_cast<std::size_t>(next_rollout_ - f_.first_rollout);
        for (int k = 0; k < 4; ++k)
        {
          s[k][lane] = state[k];
        }
        active[lane] = 1.0;
        ++next_rollout_;
      }
      else
      {
        rollout_[lane] = -1;
        active[lane] = 0.0;
        fresh[lane] = 0.0;
      }
    }
    l->active = hn::Load(d, active);
    for (int k = 0; k < 4; ++k)
    {
      *words[k] = hn::Load(du_, s[k]);
    }
    const M start = hn::Gt(hn::Load(d, fresh), hn::Zero(d));
    if (hn::AllFalse(d, start))
    {
      return;
    }
    // NoisyUnicycle::startRollout's biases, then GaussMarkovPoseError::start (e_0 stationary), on the fresh lanes'
    // streams alone: the others' states are kept.
    const LaneRandom kept = l->rng;
    V bias_v, bias_w, e_x, e_y, e_theta, unused;
    l->rng.normals(d, &bias_v, &bias_w);
    l->bias_v = hn::IfThenElse(start, bias_v, l->bias_v);
    l->bias_w = hn::IfThenElse(start, bias_w, l->bias_w);
    V error_x = hn::Zero(d), error_y = hn::Zero(d), error_theta = hn::Zero(d);
    if (belief_error_)
    {
      l->rng.normals(d, &e_x, &e_y);
      l->rng.normals(d, &e_theta, &unused);
      error_x = hn::Mul(hn::Set(d, f_.belief_position_std_m), e_x);
      error_y = hn::Mul(hn::Set(d, f_.belief_position_std_m), e_y);
      error_theta = hn::Mul(hn::Set(d, f_.belief_heading_std_rad), e_theta);
    }
    const hn::Mask<DU> start_u = hn::RebindMask(du_, start);
    l->rng.s0 = hn::IfThenElse(start_u, l->rng.s0, kept.s0);
    l->rng.s1 = hn::IfThenElse(start_u, l->rng.s1, kept.s1);
    l->rng.s2 = hn::IfThenElse(start_u, l->rng.s2, kept.s2);
    l->rng.s3 = hn::IfThenElse(start_u, l->rng.s3, kept.s3);
    l->error_x = hn::IfThenElse(start, error_x, l->error_x);
    l->error_y = hn::IfThenElse(start, error_y, l->error_y);
    l->error_theta = hn::IfThenElse(start, error_theta, l->error_theta);
    l->x = hn::IfThenElse(start, hn::Set(d, f_.start_x), l->x);
    l->y = hn::IfThenElse(start, hn::Set(d, f_.start_y), l->y);
    l->theta = hn::IfThenElse(start, hn::Set(d, f_.start_theta), l->theta);
    l->steps = hn::IfThenElseZero(hn::Not(start), l->steps);
    l->mode = hn::IfThenElse(start, hn::Set(d, kIdle), l->mode);
    // SwitchingController::setTarget from the seen start: the compensator forward if s' lies ahead of it.
    const V seen_x = hn::Add(hn::Set(d, f_.start_x), error_x);
    const V seen_y = hn::Add(hn::Set(d, f_.start_y), error_y);
    const V seen_theta = wrap(d, hn::Add(hn::Set(d, f_.start_theta), error_theta));
    l->xi = restartCompensator(start, seen_x, seen_y, seen_theta, l->xi);
  }

  /// DflController::reset on the `restart` lanes: xi = +-min speed, forward if the target lies ahead of the seen pose.
  V restartCompensator(M restart, V seen_x, V seen_y, V seen_theta, V xi) const
  {
    const D d = d_;
    const V ahead = hn::Add(hn::Mul(hn::Sub(hn::Set(d, f_.target_x), seen_x), hn::Cos(d, seen_theta)),
                            hn::Mul(hn::Sub(hn::Set(d, f_.target_y), seen_y), hn::Sin(d, seen_theta)));
    const V min_speed = hn::Set(d, f_.min_compensator_speed_mps);
    return hn::IfThenElse(restart, hn::IfThenElse(hn::Ge(ahead, hn::Zero(d)), min_speed, hn::Neg(min_speed)), xi);
  }

  const D d_{};
  const DU du_{};
  const LaneHopFlight& f_;
  LaneRolloutEnd* ends_;
  const std::size_t n_;
  double decay_ = 0.0;
  double position_innovation_ = 0.0;
  double heading_innovation_ = 0.0;
  bool belief_error_ = false;
  double target_cos_ = 1.0;
  double target_sin_ = 0.0;
  int next_rollout_ = 0;
  int rollout_[kMaxLanes];
  M arrived_ = hn::FirstN(D(), 0);
  M collided_ = hn::FirstN(D(), 0);
};

void flyRolloutLanesStatic(const LaneHopFlight& flight, LaneRolloutEnd* ends)
{
  HopLanes(flight, ends).fly();
}

}  // namespace HWY_NAMESPACE

void flyRolloutLanes(const LaneHopFlight& flight, LaneRolloutEnd* ends)
{
  HWY_STATIC_DISPATCH(flyRolloutLanesStatic)(flight, ends);
}

const char* laneSimdTarget()
{
  return hwy::TargetName(HWY_STATIC_TARGET);
}

int laneCount()
{
  return static_cast<int>(hwy::HWY_NAMESPACE::Lanes(HWY_NAMESPACE::D()));
}

}  // namespace core
}  // namespace uav_mdp_nav
HWY_AFTER_NAMESPACE();
