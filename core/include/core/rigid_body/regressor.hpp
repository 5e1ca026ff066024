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
/// (6 x 10; its force rows vanish on the 6 inertia columns). The bracket is
/// added in closed form, column by column (detail::add_cross_terms).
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

/// Adds 1/2 [V x* Phi(Vr) + Vr x* Phi(V)] to (f; n), column by column in
/// closed form, with (v; w) x* (f; n) = (w x f; w x n + v x f), Phi as in
/// inertia_regressor, w = V.w, wr = Vr.w, v = V.v, vr = Vr.v, E_i the
/// symmetric basis of the inertia entries (a x (b x c) = b (a.c) - c (a.b)
/// and a b^T - b a^T = [b x a]x reduce each column):
///   m:    f += 1/2 (w x vr + wr x v)             n += 1/2 (v x vr + vr x v) = 0
///   h:    f += 1/2 (wr w^T + w wr^T) - (w.wr) 1  n += 1/2 [vr x w + v x wr]x
///   I_i:  f += 0                                 n += 1/2 (w x E_i wr + wr x E_i w)
/// The same sum as the six 3 x 3 products of the dense form, at a third of
/// its cost (tests/test_chain_regressor.cpp holds Y theta to M a + C v + g).
inline void add_cross_terms(const SpatialMotion& V, const SpatialMotion& Vr, ForceBlock& f, MomentBlock& n) noexcept {
  // In scalars: Eigen's small temporaries here cost store-to-load stalls.
  const double wx = V.w.x(), wy = V.w.y(), wz = V.w.z(), rx = Vr.w.x(), ry = Vr.w.y(), rz = Vr.w.z();
  const double vx = V.v.x(), vy = V.v.y(), vz = V.v.z(), sx = Vr.v.x(), sy = Vr.v.y(), sz = Vr.v.z();
  // The symmetric products of w and wr: p_ij = (w_i wr_j + w_j wr_i) / 2.
  const double pxx = wx * rx, pyy = wy * ry, pzz = wz * rz, d = pxx + pyy + pzz;
  const double pxy = 0.5 * (wx * ry + wy * rx), pxz = 0.5 * (wx * rz + wz * rx), pyz = 0.5 * (wy * rz + wz * ry);
  // m: 1/2 (w x vr + wr x v).
  f(0, 0) += 0.5 * (wy * sz - wz * sy + ry * vz - rz * vy);
  f(1, 0) += 0.5 * (wz * sx - wx * sz + rz * vx - rx * vz);
  f(2, 0) += 0.5 * (wx * sy - wy * sx + rx * vy - ry * vx);
  // h: the symmetric P - (w . wr) 1 on f; [c]x on n, c = 1/2 (vr x w + v x wr).
  f(0, 1) += pxx - d;
  f(1, 1) += pxy;
  f(2, 1) += pxz;
  f(0, 2) += pxy;
  f(1, 2) += pyy - d;
  f(2, 2) += pyz;
  f(0, 3) += pxz;
  f(1, 3) += pyz;
  f(2, 3) += pzz - d;
  const double cx = 0.5 * (sy * wz - sz * wy + vy * rz - vz * ry);
  const double cy = 0.5 * (sz * wx - sx * wz + vz * rx - vx * rz);
  const double cz = 0.5 * (sx * wy - sy * wx + vx * ry - vy * rx);
  n(1, 1) += cz;
  n(2, 1) -= cy;
  n(0, 2) -= cz;
  n(2, 2) += cx;
  n(0, 3) += cy;
  n(1, 3) -= cx;
  // I_i: 1/2 (w x E_i wr + wr x E_i w), Ixx, Ixy, Iyy, Ixz, Iyz, Izz.
  n(1, 4) += pxz;
  n(2, 4) -= pxy;
  n(0, 5) -= pxz;
  n(1, 5) += pyz;
  n(2, 5) += pxx - pyy;
  n(0, 6) -= pyz;
  n(2, 6) += pxy;
  n(0, 7) += pxy;
  n(1, 7) += pzz - pxx;
  n(2, 7) -= pyz;
  n(0, 8) += pyy - pzz;
  n(1, 8) -= pxy;
  n(2, 8) += pxz;
  n(0, 9) += pyz;
  n(1, 9) -= pxz;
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
  detail::ForceBlock f;
  detail::MomentBlock n;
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
    detail::add_cross_terms(V, Vr, f, n);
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
