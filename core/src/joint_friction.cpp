#include "core/joint_friction.hpp"

#include <cmath>
#include <sstream>

#include "core/flexible_joints.hpp"
#include "core/puma560_dynamics.hpp"

namespace rrr {
namespace {

// "name[i]: must be ..." for the first entry of v outside its range, or none.
std::optional<std::string> check_entries(const char* name, const JointVector& v, int n, bool allow_empty,
                                         bool positive) {
  if (v.size() == 0 && allow_empty) return std::nullopt;
  std::ostringstream os;
  if (v.size() != n) {
    os << name << ": " << v.size() << " entries for " << n << " joints";
    return os.str();
  }
  for (int i = 0; i < n; ++i) {
    const double x = v[i];
    if (!std::isfinite(x) || (positive ? !(x > 0) : !(x >= 0))) {
      os << name << "[" << i << "]: must be finite and " << (positive ? "> 0" : ">= 0") << " (got " << x << ")";
      return os.str();
    }
  }
  return std::nullopt;
}

JointVector filled(const JointVector& v, int n) { return v.size() == 0 ? JointVector::Zero(n) : v; }

}  // namespace

std::optional<FrictionModel> parse_friction_model(const std::string& name) {
  if (name == "none") return FrictionModel::kNone;
  if (name == "smooth") return FrictionModel::kSmooth;
  if (name == "stick_slip") return FrictionModel::kStickSlip;
  return std::nullopt;
}

const char* friction_model_name(FrictionModel m) noexcept {
  switch (m) {
    case FrictionModel::kNone: return "none";
    case FrictionModel::kSmooth: return "smooth";
    case FrictionModel::kStickSlip: return "stick_slip";
  }
  return "?";
}

JointFriction JointFriction::resized(int n) const {
  JointFriction f = *this;
  f.viscous = filled(viscous, n);
  f.coulomb_positive = filled(coulomb_positive, n);
  f.coulomb_negative = filled(coulomb_negative, n);
  return f;
}

double JointFriction::smooth_torque(int i, double v) const noexcept {
  return viscous[i] * v + coulomb(i, v >= 0 ? 1 : -1) * std::tanh(v / smooth_velocity);
}

double JointFriction::smooth_slope(int i, double v) const noexcept {
  const double th = std::tanh(v / smooth_velocity);
  return viscous[i] + coulomb(i, v >= 0 ? 1 : -1) * (1.0 - th * th) / smooth_velocity;
}

std::optional<std::string> validate(const JointFriction& f, int n) {
  if (auto e = check_entries("viscous", f.viscous, n, true, false)) return e;
  if (auto e = check_entries("coulomb_positive", f.coulomb_positive, n, true, false)) return e;
  if (auto e = check_entries("coulomb_negative", f.coulomb_negative, n, true, false)) return e;
  std::ostringstream os;
  if (!(std::isfinite(f.static_ratio) && f.static_ratio >= 1.0 && f.static_ratio <= 100.0)) {
    os << "static_ratio: must be in [1, 100] (got " << f.static_ratio << ")";
    return os.str();
  }
  if (!(std::isfinite(f.smooth_velocity) && f.smooth_velocity > 0 && f.smooth_velocity <= 10.0)) {
    os << "smooth_velocity: must be in (0, 10] rad/s (got " << f.smooth_velocity << ")";
    return os.str();
  }
  return std::nullopt;
}

std::optional<std::string> validate(const FlexibleJoints& f, int n) {
  if (auto e = check_entries("stiffness", f.stiffness, n, false, true)) return e;
  if (auto e = check_entries("damping", f.damping, n, false, false)) return e;
  if (auto e = check_entries("motor_inertia", f.motor_inertia, n, false, true)) return e;
  return std::nullopt;
}

JointFriction puma560_friction(FrictionModel model) {
  // Robotics Toolbox, models/DH/Puma560.py (Corke and Armstrong-Helouvry
  // 1994), motor side: B (N m s/rad), Tc = [Tc+, Tc-] (N m). The gear
  // ratios G are the dynamic model's (the same in both tables).
  const double B[6] = {1.48e-3, 0.817e-3, 1.38e-3, 71.2e-6, 82.6e-6, 36.7e-6};
  const double Tc_pos[6] = {0.395, 0.126, 0.132, 11.2e-3, 9.26e-3, 3.96e-3};
  const double Tc_neg[6] = {-0.435, -0.071, -0.105, -16.9e-3, -14.5e-3, -10.5e-3};
  const Puma560Model puma = puma560_model(false);
  JointFriction f;
  f.model = model;
  f.viscous.resize(6);
  f.coulomb_positive.resize(6);
  f.coulomb_negative.resize(6);
  for (int i = 0; i < 6; ++i) {
    // Motor torque tau_m gives joint torque G tau_m; motor rate is G qd. So
    // viscous B (G qd) reflects to G^2 B, a Coulomb level Tc to |G| Tc.
    // The motor turns at G qd: where G < 0 (joints 1 and 3) the joint's
    // positive direction is the motor's negative one, so the joint's c+ is
    // the motor's |Tc-| and its c- the motor's Tc+.
    const double G = puma.bodies[i].G;
    const double motor_pos = std::abs(G) * Tc_pos[i], motor_neg = std::abs(G) * std::abs(Tc_neg[i]);
    f.viscous[i] = G * G * B[i];
    f.coulomb_positive[i] = G > 0 ? motor_pos : motor_neg;
    f.coulomb_negative[i] = G > 0 ? motor_neg : motor_pos;
  }
  return f;
}

JointVector puma560_reflected_motor_inertia() {
  const Puma560Model m = puma560_model(false);
  JointVector b(6);
  for (int i = 0; i < 6; ++i) b[i] = m.bodies[i].G * m.bodies[i].G * m.bodies[i].Jm;
  return b;
}

}  // namespace rrr
