#include "planner/symbolic_arm.hpp"

#include <stdexcept>

namespace rrr::planner {
namespace {

using casadi::SX;

SX constant(const Matrix3& m) {
  SX s = SX::zeros(3, 3);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) s(r, c) = m(r, c);
  return s;
}
SX constant(const Vector3& v) { return SX::vertcat({v.x(), v.y(), v.z()}); }

/// Rz(q) as a 3 x 3 expression.
SX rot_z(const SX& q) {
  const SX c = cos(q), s = sin(q);
  SX R = SX::zeros(3, 3);
  R(0, 0) = c;
  R(0, 1) = -s;
  R(1, 0) = s;
  R(1, 1) = c;
  R(2, 2) = 1;
  return R;
}

/// The seed's closed form (core/rrr_dynamics.hpp), q2 absolute:
///   M = [I1 + L2^2 m2/4 + L2^2 m3, c, 0; c, I2 + L3^2 m3/4, 0; 0, 0, I3], c = L2 L3 m3 cos(q1 - q2)/2
///   V = [s qd2^2; -s qd1^2; 0],  s = L2 L3 m3 sin(q1 - q2)/2
///   K = [(m2/2 + m3) g L2 cos q1; L3 g m3 cos q2 / 2; 0],  F = diag(b) qd
SX rrr_inverse_dynamics(const RrrParameters& p, const SX& q, const SX& qd, const SX& qdd) {
  const SX c = 0.5 * p.L2 * p.L3 * p.m3 * cos(q(0) - q(1));
  const SX s = 0.5 * p.L2 * p.L3 * p.m3 * sin(q(0) - q(1));
  const double M11 = p.I1 + 0.25 * p.L2 * p.L2 * p.m2 + p.L2 * p.L2 * p.m3;
  const double M22 = p.I2 + 0.25 * p.L3 * p.L3 * p.m3;
  const SX tau1 = M11 * qdd(0) + c * qdd(1) + s * qd(1) * qd(1) + (0.5 * p.m2 + p.m3) * p.g * p.L2 * cos(q(0)) +
                  p.b1 * qd(0);
  const SX tau2 = c * qdd(0) + M22 * qdd(1) - s * qd(0) * qd(0) + 0.5 * p.L3 * p.g * p.m3 * cos(q(1)) + p.b2 * qd(1);
  const SX tau3 = p.I3 * qdd(2) + p.b3 * qd(2);
  return SX::vertcat({tau1, tau2, tau3});
}

/// Recursive Newton-Euler (Craig 6.45-6.53), as core/rigid_body/inverse_dynamics.hpp:
/// outward w, wd, vd, vdC, F, N; inward f, n; tau_i = n_i . z; vd_0 = -gravity.
SX chain_inverse_dynamics(const RobotDescription& d, const SX& q, const SX& qd, const SX& qdd) {
  const int n = d.dof();
  const SX Z = SX::vertcat({0, 0, 1});
  std::vector<SX> R(n + 1), P(n + 1);  // R[i] = ^{i-1}_i R, P[i] = ^{i-1}p_i, i = 1..n
  for (int i = 1; i <= n; ++i) {
    R[i] = SX::mtimes(constant(d.joints[i - 1].placement.E), rot_z(q(i - 1)));
    P[i] = constant(d.joints[i - 1].placement.p);
  }
  std::vector<SX> w(n + 1), wd(n + 1), vd(n + 1), F(n + 1), Nm(n + 1);
  w[0] = SX::zeros(3, 1);
  wd[0] = SX::zeros(3, 1);
  vd[0] = -constant(d.gravity);
  for (int i = 0; i < n; ++i) {
    const SX Rt = R[i + 1].T();
    const SX Rw = SX::mtimes(Rt, w[i]);
    w[i + 1] = Rw + qd(i) * Z;                                                     // (6.45)
    wd[i + 1] = SX::mtimes(Rt, wd[i]) + SX::cross(Rw, qd(i) * Z) + qdd(i) * Z;     // (6.46)
    vd[i + 1] = SX::mtimes(Rt, SX::cross(wd[i], P[i + 1]) + SX::cross(w[i], SX::cross(w[i], P[i + 1])) + vd[i]);
    const DhLinkInertia& b = d.bodies[i];
    const SX r = constant(b.r), I = constant(b.I);
    const SX vdC = SX::cross(wd[i + 1], r) + SX::cross(w[i + 1], SX::cross(w[i + 1], r)) + vd[i + 1];  // (6.48)
    F[i + 1] = b.m * vdC;                                                                          // (6.49)
    Nm[i + 1] = SX::mtimes(I, wd[i + 1]) + SX::cross(w[i + 1], SX::mtimes(I, w[i + 1]));           // (6.50)
  }
  SX f_next = SX::zeros(3, 1), n_next = SX::zeros(3, 1);
  std::vector<SX> tau(n);
  for (int i = n; i >= 1; --i) {
    const SX Rn = i < n ? R[i + 1] : SX::eye(3);
    const SX Pn = i < n ? P[i + 1] : SX::zeros(3, 1);
    const SX f_out = SX::mtimes(Rn, f_next);
    const SX f_i = f_out + F[i];                                                                   // (6.51)
    const SX n_i = Nm[i] + SX::mtimes(Rn, n_next) + SX::cross(constant(d.bodies[i - 1].r), F[i]) +
                   SX::cross(Pn, f_out);                                                           // (6.52)
    const DhLinkInertia& b = d.bodies[i - 1];
    const double motor = d.motor_inertia ? b.G * b.G * b.Jm : 0.0;
    tau[i - 1] = n_i(2) + motor * qdd(i - 1) + b.B * qd(i - 1);                                   // (6.53)
    f_next = f_i;
    n_next = n_i;
  }
  return SX::vertcat(tau);
}

void check_sizes(const RobotDescription& d, const SX& q) {
  if (d.dof() < 1 || static_cast<int>(d.bodies.size()) != d.dof())
    throw std::invalid_argument("symbolic arm: the description has " + std::to_string(d.dof()) + " joints and " +
                                std::to_string(d.bodies.size()) + " bodies");
  if (q.size1() != d.dof() || q.size2() != 1)
    throw std::invalid_argument("symbolic arm: q must be " + std::to_string(d.dof()) + " x 1");
}

}  // namespace

SX symbolic_inverse_dynamics(const RobotDescription& arm, const SX& q, const SX& qd, const SX& qdd) {
  check_sizes(arm, q);
  if (arm.rrr_closed_form) return rrr_inverse_dynamics(*arm.rrr_closed_form, q, qd, qdd);
  return chain_inverse_dynamics(arm, q, qd, qdd);
}

std::vector<SX> symbolic_frame_origins(const RobotDescription& arm, const SX& q) {
  check_sizes(arm, q);
  if (arm.rrr_closed_form) {
    const RrrParameters& p = *arm.rrr_closed_form;
    // elbow = L2 (c1, s1, 0), tip = elbow + L3 (c2, s2, 0)   (core/rrr_dynamics.hpp)
    const SX elbow = SX::vertcat({p.L2 * cos(q(0)), p.L2 * sin(q(0)), 0});
    const SX tip = elbow + SX::vertcat({p.L3 * cos(q(1)), p.L3 * sin(q(1)), 0});
    return {SX::zeros(3, 1), elbow, tip};
  }
  // ^0_i T = ^0_{i-1} T X_i Rz(q_i); the tool at ^0_N T ^N T_tool.
  std::vector<SX> origins{SX::zeros(3, 1)};
  SX R = SX::eye(3), p = SX::zeros(3, 1);
  for (int i = 0; i < arm.dof(); ++i) {
    p = p + SX::mtimes(R, constant(arm.joints[i].placement.p));
    R = SX::mtimes(SX::mtimes(R, constant(arm.joints[i].placement.E)), rot_z(q(i)));
    origins.push_back(p);
  }
  const Vector3 tool_p = arm.tool.topRightCorner<3, 1>();
  origins.push_back(p + SX::mtimes(R, constant(tool_p)));
  return origins;
}

}  // namespace rrr::planner
