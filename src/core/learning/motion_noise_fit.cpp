#include "uav_mdp_nav/core/learning/motion_noise_fit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Dense>

#include "uav_mdp_nav/core/common/angles.h"

namespace uav_mdp_nav
{
namespace core
{
namespace
{
constexpr double kZ95 = 1.959963984540054;
constexpr double kMinStd = 1e-9;

double varianceOf(const NoiseResidual& r, double eta, double sigma)
{
  return eta * eta * r.a2 + 2.0 * eta * sigma * r.a1 + sigma * sigma * r.a0 + r.extra_variance;
}

double logLikelihood(const std::vector<NoiseResidual>& residuals, double eta, double sigma)
{
  double sum = 0.0;
  for (const NoiseResidual& r : residuals)
  {
    const double v = varianceOf(r, eta, sigma);
    if (!(v > 0.0))
    {
      return -std::numeric_limits<double>::infinity();
    }
    sum -= 0.5 * (std::log(2.0 * M_PI * v) + r.residual * r.residual / v);
  }
  return sum;
}

/// Gradient, expected (Fisher) and observed information of the log-likelihood at (eta, sigma).
struct Derivatives
{
  Eigen::Vector2d gradient = Eigen::Vector2d::Zero();
  Eigen::Matrix2d expected = Eigen::Matrix2d::Zero();
  Eigen::Matrix2d observed = Eigen::Matrix2d::Zero();
};

Derivatives derivatives(const std::vector<NoiseResidual>& residuals, double eta, double sigma)
{
  Derivatives d;
  for (const NoiseResidual& r : residuals)
  {
    const double v = varianceOf(r, eta, sigma);
    const double r2 = r.residual * r.residual;
    const Eigen::Vector2d dv(2.0 * (eta * r.a2 + sigma * r.a1), 2.0 * (eta * r.a1 + sigma * r.a0));
    Eigen::Matrix2d d2v;
    d2v << 2.0 * r.a2, 2.0 * r.a1, 2.0 * r.a1, 2.0 * r.a0;
    const double dl_dv = (r2 - v) / (2.0 * v * v);
    const double d2l_dv2 = 1.0 / (2.0 * v * v) - r2 / (v * v * v);
    d.gradient += dl_dv * dv;
    d.expected += dv * dv.transpose() / (2.0 * v * v);
    d.observed -= d2l_dv2 * dv * dv.transpose() + dl_dv * d2v;
  }
  return d;
}

Eigen::Vector2d clampToBounds(const Eigen::Vector2d& theta)
{
  return {std::max(theta[0], 0.0), std::max(theta[1], kMinStd)};
}
}  // namespace

NoiseChannelFit fitNoiseChannel(const std::vector<NoiseResidual>& residuals)
{
  if (residuals.size() < 3)
  {
    throw std::invalid_argument("the noise fit needs at least 3 residuals, got " + std::to_string(residuals.size()));
  }
  // Start from eta = 0 and the sigma that explains the mean square residual.
  double excess = 0.0, weight = 0.0;
  for (const NoiseResidual& r : residuals)
  {
    excess += r.residual * r.residual - r.extra_variance;
    weight += r.a0;
  }
  if (!(weight > 0.0))
  {
    throw std::invalid_argument("the noise fit's residuals span no time: the variance is not identified");
  }
  Eigen::Vector2d theta(0.0, std::sqrt(std::max(excess / weight, 1e-12)));
  double current = logLikelihood(residuals, theta[0], theta[1]);
  NoiseChannelFit fit;
  fit.samples = static_cast<int>(residuals.size());
  for (fit.iterations = 0; fit.iterations < 200 && !fit.converged; ++fit.iterations)
  {
    const Derivatives d = derivatives(residuals, theta[0], theta[1]);
    // A parameter the data cannot identify (eta of a channel never commanded) has no information: a small ridge.
    const Eigen::Matrix2d information = d.expected + 1e-12 * d.expected.trace() * Eigen::Matrix2d::Identity();
    const Eigen::Vector2d step = information.ldlt().solve(d.gradient);
    double scale = 1.0;
    bool improved = false;
    for (int halving = 0; halving < 40 && !improved; ++halving, scale *= 0.5)
    {
      const Eigen::Vector2d candidate = clampToBounds(theta + scale * step);
      const double value = logLikelihood(residuals, candidate[0], candidate[1]);
      if (value >= current)
      {
        const double change = (candidate - theta).norm();
        theta = candidate;
        fit.converged = change <= 1e-10 * std::max(1.0, theta.norm()) || value - current < 1e-10;
        current = value;
        improved = true;
      }
    }
    fit.converged = fit.converged || !improved;
  }
  fit.eta = theta[0];
  fit.sigma = theta[1];
  fit.log_likelihood = current;
  const Derivatives d = derivatives(residuals, fit.eta, fit.sigma);
  const auto positive = [](const Eigen::Matrix2d& m)
  { return m(0, 0) > 0.0 && m.determinant() > 1e-12 * m(0, 0) * m(1, 1); };
  if (positive(d.observed) || positive(d.expected))
  {
    const Eigen::Matrix2d covariance = (positive(d.observed) ? d.observed : d.expected).inverse();
    fit.eta_std_error = std::sqrt(std::max(covariance(0, 0), 0.0));
    fit.sigma_std_error = std::sqrt(std::max(covariance(1, 1), 0.0));
  }
  else
  {
    // One parameter unidentified: each from its own information (infinite when it has none).
    const double infinity = std::numeric_limits<double>::infinity();
    fit.eta_std_error = d.expected(0, 0) > 0.0 ? 1.0 / std::sqrt(d.expected(0, 0)) : infinity;
    fit.sigma_std_error = d.expected(1, 1) > 0.0 ? 1.0 / std::sqrt(d.expected(1, 1)) : infinity;
  }
  fit.eta_ci95_low = std::max(fit.eta - kZ95 * fit.eta_std_error, 0.0);
  fit.eta_ci95_high = fit.eta + kZ95 * fit.eta_std_error;
  fit.sigma_ci95_low = std::max(fit.sigma - kZ95 * fit.sigma_std_error, 0.0);
  fit.sigma_ci95_high = fit.sigma + kZ95 * fit.sigma_std_error;
  return fit;
}

MotionNoiseFit fitMotionNoise(const ChannelResiduals& residuals)
{
  return {fitNoiseChannel(residuals.linear), fitNoiseChannel(residuals.angular)};
}

ChannelResiduals truthResiduals(const std::vector<TruthSample>& samples, double max_gap_s)
{
  ChannelResiduals out;
  for (std::size_t k = 1; k < samples.size(); ++k)
  {
    const TruthSample& a = samples[k - 1];
    const TruthSample& b = samples[k];
    const double dt = b.time_s - a.time_s;
    if (!(dt > 0.0) || dt > max_gap_s)
    {
      continue;
    }
    // eq. 3: the pose moves V*dt + n_v*sqrt(dt) along its heading and turns w*dt + n_w*sqrt(dt).
    const double turn = wrapAngle(b.pose.theta - a.pose.theta);
    const double mean_heading = a.pose.theta + 0.5 * turn;
    const double distance =
        (b.pose.x - a.pose.x) * std::cos(mean_heading) + (b.pose.y - a.pose.y) * std::sin(mean_heading);
    // A sample shows the command in effect at its time; one that changed within the interval flew for an unknown
    // part of it: the mean of the two, off by at most half the change times dt, taken as that much extra std.
    const double linear = 0.5 * (a.command.linear + b.command.linear);
    const double angular = 0.5 * (a.command.angular + b.command.angular);
    const double linear_switch = 0.5 * (b.command.linear - a.command.linear) * dt;
    const double angular_switch = 0.5 * (b.command.angular - a.command.angular) * dt;
    const double v = std::abs(linear), w = std::abs(angular);
    out.linear.push_back({distance - linear * dt, v * v * dt, v * dt, dt, linear_switch * linear_switch});
    out.angular.push_back({turn - angular * dt, w * w * dt, w * dt, dt, angular_switch * angular_switch});
  }
  return out;
}

CommandIntegrals integrateCommands(const std::vector<CommandRecord>& commands, double start_s, double end_s,
                                   double command_timeout_s, std::size_t* next_command)
{
  CommandIntegrals out;
  std::size_t next = *next_command;  // first command after t
  double t = start_s;
  while (next < commands.size() && commands[next].time_s <= t)
  {
    ++next;
  }
  while (t < end_s)
  {
    const CommandRecord* latest = next > 0 ? &commands[next - 1] : nullptr;
    const bool active = latest != nullptr && t < latest->time_s + command_timeout_s;
    double segment_end = end_s;
    if (next < commands.size())
    {
      segment_end = std::min(segment_end, commands[next].time_s);
    }
    if (active)
    {
      segment_end = std::min(segment_end, latest->time_s + command_timeout_s);
    }
    const Velocity2D u = active ? latest->command : Velocity2D{};
    const double length = segment_end - t;
    out.integral.linear += u.linear * length;
    out.integral.angular += u.angular * length;
    out.linear_squared += u.linear * u.linear * length;
    out.linear_abs += std::abs(u.linear) * length;
    out.angular_squared += u.angular * u.angular * length;
    out.angular_abs += std::abs(u.angular) * length;
    t = segment_end;
    while (next < commands.size() && commands[next].time_s <= t)
    {
      ++next;
    }
  }
  *next_command = next;
  return out;
}

void appendPeriodResiduals(const Velocity2D& flown, double period_s, const CommandIntegrals& commanded,
                           const Velocity2D& extra_variance, ChannelResiduals* out)
{
  const double p2 = period_s * period_s;
  out->linear.push_back({flown.linear - commanded.integral.linear / period_s, commanded.linear_squared / p2,
                         commanded.linear_abs / p2, period_s / p2, extra_variance.linear});
  out->angular.push_back({flown.angular - commanded.integral.angular / period_s, commanded.angular_squared / p2,
                          commanded.angular_abs / p2, period_s / p2, extra_variance.angular});
}

ChannelResiduals odometryResiduals(const std::vector<OdometryReading>& readings,
                                   const std::vector<CommandRecord>& commands, double command_timeout_s,
                                   const ReadingNoise& reading_noise, double max_gap_s)
{
  ChannelResiduals out;
  const Velocity2D extra{reading_noise.linear_mps * reading_noise.linear_mps,
                         reading_noise.angular_radps * reading_noise.angular_radps};
  std::size_t next_command = 0;
  for (std::size_t k = 1; k < readings.size(); ++k)
  {
    const double start = readings[k - 1].time_s, end = readings[k].time_s;
    if (!(end - start > 0.0) || end - start > max_gap_s)
    {
      continue;
    }
    const CommandIntegrals commanded = integrateCommands(commands, start, end, command_timeout_s, &next_command);
    appendPeriodResiduals(readings[k].velocity, end - start, commanded, extra, &out);
  }
  return out;
}

}  // namespace core
}  // namespace uav_mdp_nav
