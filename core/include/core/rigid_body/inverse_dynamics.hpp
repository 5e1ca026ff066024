#pragma once
/// \file inverse_dynamics.hpp
/// Recursive Newton-Euler inverse dynamics of a revolute serial chain (chain_model.hpp) (Craig,
/// Introduction to Robotics, 3rd ed., ch. 6, eqs. 6.45-6.53), in link frames:
///
/// outward, i = 0..N-1 (Z = [0 0 1]^T, R = ^{i+1}_i R = (^i_{i+1} R)^T):
///   w_{i+1}   = R w_i + qd_{i+1} Z                                     (6.45)
///   wd_{i+1}  = R wd_i + R w_i x qd_{i+1} Z + qdd_{i+1} Z              (6.46)
///   vd_{i+1}  = R (wd_i x P_{i+1} + w_i x (w_i x P_{i+1}) + vd_i)     (6.47)
///   vdC_{i+1} = wd_{i+1} x r_{i+1} + w_{i+1} x (w_{i+1} x r_{i+1}) + vd_{i+1}  (6.48)
///   F_{i+1}   = m_{i+1} vdC_{i+1},  N_{i+1} = I_{i+1} wd_{i+1} + w_{i+1} x I_{i+1} w_{i+1}  (6.49, 6.50)
/// inward, i = N..1 (R = ^i_{i+1} R):
///   f_i   = R f_{i+1} + F_i                                              (6.51)
///   n_i   = N_i + R n_{i+1} + r_i x F_i + P_{i+1} x R f_{i+1}            (6.52)
///   tau_i = n_i . Z                                                      (6.53)
/// with vd_0 = -gravity (gravity folded in as an upward acceleration of the
/// base), then tau_i += G_i^2 Jm_i qdd_i + B_i qd_i.
/// Gives tau = M(q) qdd + c(q, qd) + g(q) + B qd. Equivalent calls:
/// bias_terms (qdd = 0, no friction) and gravity_terms (qd = qdd = 0).

#include "core/rigid_body/chain_data.hpp"

namespace rrr {

namespace detail {
/// RNEA with an explicit base acceleration and no motor or friction terms.
template <int N>
void rnea_links(const ChainModel<N>& model, ChainData<N>& data, const typename ChainModel<N>::JointVector& qd,
                const typename ChainModel<N>::JointVector& qdd, const Vector3& base_acceleration,
                typename ChainModel<N>::JointVector& tau) noexcept {
  const Vector3 Z(0, 0, 1);
  data.w[0].setZero();
  data.wd[0].setZero();
  data.vd[0] = base_acceleration;
  std::array<Vector3, N + 1> F, Nm;
  for (int i = 0; i < N; ++i) {
    const auto Rt = data.R[i + 1].transpose();  // an expression: no copy
    const Vector3& P = data.P[i + 1];
    const Vector3& w = data.w[i];
    const Vector3 Rw = Rt * w;
    data.w[i + 1] = Rw;
    data.w[i + 1].z() += qd[i];
    // Rw x (qd Z) = qd (Rw_y, -Rw_x, 0)
    data.wd[i + 1] = Rt * data.wd[i] + Vector3(qd[i] * Rw.y(), -qd[i] * Rw.x(), qdd[i]);
    data.vd[i + 1] = Rt * (data.wd[i].cross(P) + w.cross(w.cross(P)) + data.vd[i]);
    const DhLinkInertia& b = model.bodies[i];
    const Vector3& w1 = data.w[i + 1];
    const Vector3& wd1 = data.wd[i + 1];
    const Vector3 vdC = wd1.cross(b.r) + w1.cross(w1.cross(b.r)) + data.vd[i + 1];
    F[i + 1] = b.m * vdC;
    Nm[i + 1] = b.I * wd1 + w1.cross(b.I * w1);
  }
  // The last link carries nothing beyond it (f_{N+1} = n_{N+1} = 0).
  data.f[N + 1].setZero();
  data.n[N + 1].setZero();
  data.f[N] = F[N];
  data.n[N] = Nm[N] + model.bodies[N - 1].r.cross(F[N]);
  tau[N - 1] = data.n[N].z();
  for (int i = N - 1; i >= 1; --i) {
    const Matrix3& R = data.R[i + 1];
    const Vector3 f_next = R * data.f[i + 1];
    data.f[i] = f_next + F[i];
    data.n[i] = Nm[i] + R * data.n[i + 1] + model.bodies[i - 1].r.cross(F[i]) + data.P[i + 1].cross(f_next);
    tau[i - 1] = data.n[i].z();
  }
}
}  // namespace detail

/// tau (N m) = M(q) qdd + c(q, qd) + g(q) + B qd, by recursive Newton-Euler.
/// q rad, qd rad/s, qdd rad/s^2. Leaves the result in data.tau too.
template <int N>
const typename ChainModel<N>::JointVector& inverse_dynamics(const ChainModel<N>& model, ChainData<N>& data,
                                                               const typename ChainModel<N>::JointVector& q,
                                                               const typename ChainModel<N>::JointVector& qd,
                                                               const typename ChainModel<N>::JointVector& qdd) noexcept {
  joint_transforms(model, data, q);
  detail::rnea_links(model, data, qd, qdd, -model.gravity, data.tau);
  data.tau += model.reflected_motor_inertia().cwiseProduct(qdd) + model.viscous_friction().cwiseProduct(qd);
  return data.tau;
}

}  // namespace rrr
