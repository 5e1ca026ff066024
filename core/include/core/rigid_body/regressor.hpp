#pragma once
/// \file regressor.hpp
/// The dynamics of a serial chain (chain_model.hpp) linear in its parameters
/// (Slotine and Li; Atkeson, An and Hollerbach 1986 for the Newton-Euler form):
///   M(q) a + C(q, qd) v + g(q) + B v = Y(q, qd, v, a) theta,
/// with C the Christoffel-consistent matrix of coriolis_matrix.hpp, v a
/// reference velocity (rad/s), a a reference acceleration (rad/s^2); v = qd,
/// a = qdd give inverse_dynamics. Y is N x 12N.
///
/// theta (dynamic_parameters), 12N entries:
///   [10(k-1) .. 10k-1], link k = 1..N, Pinocchio's order, in frame {k}:
///       m, m r_x, m r_y, m r_z, Ixx, Ixy, Iyy, Ixz, Iyz, Izz
///     (kg, kg m, kg m^2), I about frame {k}'s ORIGIN:
///       I_O = I_C + m (r.r 1 - r r^T)   (parallel axes; r the COM, I_C about it)
///   [10N + k-1]  G_k^2 Jm_k, kg m^2 (0 where model.motor_inertia is false)
///   [11N + k-1]  B_k, N m s/rad
///
/// How Y is built: the pass of coriolis_matrix.hpp gives each link's spatial
/// force F_k = I_k A'_k + 1/2 [V_k x* (I_k Vr_k) + Vr_k x* (I_k V_k)], A'_k = A_k + 1/2 V_k x Vr_k,
/// linear in link k's 10 parameters pi_k: F_k = Y_k pi_k with
///   I x = Phi(x) pi:  f = m x_v + x_w x h,  n = h x x_v + I_O x_w,
///   Y_k = Phi(A'_k) + 1/2 [V_k x* Phi(Vr_k) + Vr_k x* Phi(V_k)]
/// (6 x 10; its force rows vanish on the 6 inertia columns).
/// Row j of Y's link-k block is S_j^T (^jX_k^* Y_k) = (^kX_j S_j)^T Y_k, j = 1..k:
/// joint j's axis S_j = (0; Z) carried outward into {k} (column j of link k's
/// body Jacobian), X (v; w) = (R^T (v + w x P); R^T w), then dotted with Y_k's
/// 3 x 4 force rows and 3 x 10 moment rows. O(N^2) in all, each step a
/// 6-vector transform and a 1 x 10 row, instead of carrying 3 x 10 blocks
/// inward. Joint j's motor and friction columns are a_j and v_j.

#include <array>

#include "core/rigid_body/coriolis_matrix.hpp"

namespace rrr {

/// Number of entries of theta for N joints.
template <int N>
inline constexpr int kChainParameters = 12 * N;

template <int N>
using ChainParameterVector = Eigen::Matrix<double, 12 * N, 1>;
template <int N>
using ChainRegressor = Eigen::Matrix<double, N, 12 * N>;

/// One link's 10 entries (m kg, h = m r kg m, I_O kg m^2) into `t`, in the
/// layout above.
inline void write_link_parameters(double m, const Vector3& h, const Matrix3& IO, double* t) noexcept {
  t[0] = m;
  t[1] = h.x();
  t[2] = h.y();
  t[3] = h.z();
  t[4] = IO(0, 0);
  t[5] = IO(0, 1);
  t[6] = IO(1, 1);
  t[7] = IO(0, 2);
  t[8] = IO(1, 2);
  t[9] = IO(2, 2);
}

/// theta of `model` (layout above).
template <int N>
ChainParameterVector<N> dynamic_parameters(const ChainModel<N>& model) noexcept {
  ChainParameterVector<N> theta;
  for (int k = 0; k < N; ++k) {
    const DhLinkInertia& b = model.bodies[k];
    const Matrix3 IO = b.I + b.m * (b.r.squaredNorm() * Matrix3::Identity() - b.r * b.r.transpose());
    write_link_parameters(b.m, b.m * b.r, IO, theta.data() + 10 * k);
  }
  theta.template segment<N>(10 * N) = model.reflected_motor_inertia();
  theta.template segment<N>(11 * N) = model.viscous_friction();
  return theta;
}

namespace detail {

using ForceBlock = Eigen::Matrix<double, 3, 4>;    // f rows: columns m, hx, hy, hz
using MomentBlock = Eigen::Matrix<double, 3, 10>;  // n rows: all 10 columns

/// Phi(x) pi = I x (file comment), split into its force and moment rows.
inline void inertia_regressor(const Vector3& xv, const Vector3& xw, ForceBlock& f, MomentBlock& n) noexcept {
  // f = m x_v + x_w x h: column 1 + c is x_w x e_c.
  f.col(0) = xv;
  f.col(1) << 0.0, xw.z(), -xw.y();
  f.col(2) << -xw.z(), 0.0, xw.x();
  f.col(3) << xw.y(), -xw.x(), 0.0;
  // n = h x x_v + I_O x_w: column 1 + c is e_c x x_v; then Ixx, Ixy, Iyy, Ixz, Iyz, Izz.
  n.col(0).setZero();
  n.col(1) << 0.0, -xv.z(), xv.y();
  n.col(2) << xv.z(), 0.0, -xv.x();
  n.col(3) << -xv.y(), xv.x(), 0.0;
  n.col(4) << xw.x(), 0.0, 0.0;
  n.col(5) << xw.y(), xw.x(), 0.0;
  n.col(6) << 0.0, xw.y(), 0.0;
  n.col(7) << xw.z(), 0.0, xw.x();
  n.col(8) << 0.0, xw.z(), xw.y();
  n.col(9) << 0.0, 0.0, xw.z();
}

inline Matrix3 cross_matrix(const Vector3& v) noexcept {
  Matrix3 S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

}  // namespace detail

/// Y(q, qd, v, a) into `Y`, which must already be N x 12N (ChainRegressor<N>, or a
/// larger fixed-capacity matrix resized to it). q rad, qd and v rad/s, a rad/s^2;
/// Y theta in N m.
template <int N, typename Out>
void regressor(const ChainModel<N>& model, ChainData<N>& data, const typename ChainModel<N>::JointVector& q,
               const typename ChainModel<N>::JointVector& qd, const typename ChainModel<N>::JointVector& v,
               const typename ChainModel<N>::JointVector& a, Out& Y) noexcept {
  using detail::SpatialMotion;
  joint_transforms(model, data, q);
  Y.setZero();
  SpatialMotion V, Vr, A;
  A.v = -model.gravity;
  detail::ForceBlock f, fr, fv;
  detail::MomentBlock n, nr, nv;
  std::array<SpatialMotion, N> axes;
  for (int k = 1; k <= N; ++k) {
    // Outward: V_k, Vr_k, A_k and A'_k (coriolis_matrix.hpp).
    const Matrix3& R = data.R[k];
    const Vector3& P = data.P[k];
    V = detail::motion_to_child(R, P, V);
    V.w.z() += qd[k - 1];
    // Joint j's axis re-expressed in {k} (^kX_j S_j); without it row j < k reads
    // link k's force in the wrong frame (tests/test_chain_regressor.cpp fails).
    for (int j = 0; j < k - 1; ++j) axes[j] = detail::motion_to_child(R, P, axes[j]);
    Vr = detail::motion_to_child(R, P, Vr);
    Vr.w.z() += v[k - 1];
    A = detail::motion_to_child(R, P, A);
    A.w.z() += a[k - 1];
    const SpatialMotion AVr = detail::motion_cross_joint(Vr, qd[k - 1]);
    A.v += AVr.v;
    A.w += AVr.w;
    const SpatialMotion half = detail::motion_cross(V, Vr);
    // Y_k = Phi(A'_k) + 1/2 [V_k x* Phi(Vr_k) + Vr_k x* Phi(V_k)], with
    // (v; w) x* (f; n) = (w x f; w x n + v x f).
    detail::inertia_regressor(A.v + 0.5 * half.v, A.w + 0.5 * half.w, f, n);
    detail::inertia_regressor(0.5 * Vr.v, 0.5 * Vr.w, fr, nr);
    detail::inertia_regressor(0.5 * V.v, 0.5 * V.w, fv, nv);
    const Matrix3 Wx = detail::cross_matrix(V.w), Wrx = detail::cross_matrix(Vr.w);
    f.noalias() += Wx * fr;
    f.noalias() += Wrx * fv;
    n.noalias() += Wx * nr;
    n.noalias() += Wrx * nv;
    n.template leftCols<4>().noalias() += detail::cross_matrix(V.v) * fr;
    n.template leftCols<4>().noalias() += detail::cross_matrix(Vr.v) * fv;
    // Rows 1..k of the link-k block: tau_j = S_j^T (^jX_k^* F_k) = (^kX_j S_j)^T F_k, with
    // ^kX_j S_j (joint j's axis as a motion in {k}, column j of the body Jacobian J_k)
    // carried outward with the velocities.
    axes[k - 1] = detail::SpatialMotion{Vector3::Zero(), Vector3(0, 0, 1)};
    const int c0 = 10 * (k - 1);
    for (int j = 0; j < k; ++j) {
      Y.template block<1, 10>(j, c0).noalias() = axes[j].w.transpose() * n;
      Y.template block<1, 4>(j, c0).noalias() += axes[j].v.transpose() * f;
    }
  }
  for (int j = 0; j < N; ++j) {
    Y(j, 10 * N + j) = a[j];
    Y(j, 11 * N + j) = v[j];
  }
}

}  // namespace rrr
