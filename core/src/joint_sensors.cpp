#include "core/joint_sensors.hpp"

#include <cmath>
#include <sstream>

namespace rrr {

double SensorSettings::resolution(int i) const noexcept {
  if (counts_per_rev <= 0) return 0.0;
  const double g = gear_ratio.size() > i ? gear_ratio[i] : 1.0;
  return 2.0 * M_PI / (static_cast<double>(counts_per_rev) * g);
}

std::optional<std::string> validate(const SensorSettings& s, int n) {
  std::ostringstream os;
  if (s.counts_per_rev < 0 || s.counts_per_rev > (1L << 31)) {
    os << "counts_per_rev: must be in [0, 2147483648] (got " << s.counts_per_rev << ")";
    return os.str();
  }
  if (s.gear_ratio.size() != 0 && s.gear_ratio.size() != n) {
    os << "gear_ratio: " << s.gear_ratio.size() << " entries for " << n << " joints";
    return os.str();
  }
  for (Eigen::Index i = 0; i < s.gear_ratio.size(); ++i) {
    if (!(std::isfinite(s.gear_ratio[i]) && s.gear_ratio[i] > 0)) {
      os << "gear_ratio[" << i << "]: must be finite and > 0 (got " << s.gear_ratio[i] << ")";
      return os.str();
    }
  }
  if (!(std::isfinite(s.noise_std) && s.noise_std >= 0 && s.noise_std <= 1.0)) {
    os << "noise_std_rad: must be in [0, 1] (got " << s.noise_std << ")";
    return os.str();
  }
  if (!(std::isfinite(s.velocity_cutoff_hz) && s.velocity_cutoff_hz >= 0 && s.velocity_cutoff_hz <= 1e6)) {
    os << "velocity_cutoff_hz: must be in [0, 1e6] (got " << s.velocity_cutoff_hz << ")";
    return os.str();
  }
  return std::nullopt;
}

JointSensors::JointSensors(const SensorSettings& settings, int n, double dt)
    : s_(settings),
      n_(n),
      dt_(dt),
      alpha_(settings.velocity_cutoff_hz > 0 ? 1.0 - std::exp(-2.0 * M_PI * settings.velocity_cutoff_hz * dt) : 1.0),
      rng_(settings.seed) {}

double JointSensors::gaussian() noexcept {
  // Box-Muller: two uniforms in (0, 1] give two independent standard normals.
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  constexpr double kScale = 1.0 / 18446744073709551616.0;  // 2^-64
  const double u1 = (static_cast<double>(rng_()) + 1.0) * kScale;
  const double u2 = static_cast<double>(rng_()) * kScale;
  const double r = std::sqrt(-2.0 * std::log(u1));
  spare_ = r * std::sin(2.0 * M_PI * u2);
  has_spare_ = true;
  return r * std::cos(2.0 * M_PI * u2);
}

double JointSensors::read_angle(int i, Edge& e, double angle) noexcept {
  double a = angle;
  if (s_.noise_std > 0) a += s_.noise_std * gaussian();
  const double delta = s_.resolution(i);
  if (!(delta > 0)) return a;
  // An incremental encoder reports the last edge it crossed, k Delta: moving
  // up it last crossed floor(a / Delta), moving down ceil(a / Delta); between
  // k - 1 and k + 1 edges nothing was crossed and the count stays. The first
  // reading (the count at power-up) is floor(a / Delta).
  const double x = a / delta;
  if (!e.primed) {
    e.count = std::floor(x);
    e.primed = true;
  } else if (x >= e.count + 1.0) {
    e.count = std::floor(x);
  } else if (x <= e.count - 1.0) {
    e.count = std::ceil(x);
  }
  return delta * e.count;
}

double JointSensors::estimate(Estimator& e, double reading, double true_rate) noexcept {
  if (s_.velocity == VelocitySource::kTrue) return true_rate;
  if (e.primed) {
    const double raw = (reading - e.last) / dt_;
    e.v += alpha_ * (raw - e.v);
  }
  e.primed = true;
  e.last = reading;
  return e.v;
}

PlantState JointSensors::measure(const PlantState& x) noexcept {
  if (s_.ideal()) return x;
  PlantState m = x;
  const bool flexible = x.theta.size() == n_;
  for (int i = 0; i < n_; ++i) {
    m.q[i] = read_angle(i, link_edge_[i], x.q[i]);
    m.qd[i] = estimate(link_[i], m.q[i], x.qd[i]);
    if (flexible) {
      m.theta[i] = read_angle(i, motor_edge_[i], x.theta[i]);
      m.thetad[i] = estimate(motor_[i], m.theta[i], x.thetad[i]);
    }
  }
  return m;
}

}  // namespace rrr
