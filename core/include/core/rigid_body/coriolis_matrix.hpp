#pragma once
/// \file coriolis_matrix.hpp
/// The Christoffel-consistent Coriolis matrix C(q, qd) of a serial chain
/// (chain_model.hpp): c(q, qd) = C qd and Mdot - 2C skew-symmetric, by a
/// Newton-Euler pass in which the velocity terms are split between qd and a
/// second velocity v (Niemeyer and Slotine, "Performance in adaptive
/// manipulator control", IJRR 10(2), 1991; the same B(V) as Pinocchio's
/// computeCoriolisMatrix, include/pinocchio/algorithm/rnea.hxx,
/// CoriolisMatrixForwardStep/BackwardStep, written there in the world frame).
///
/// Spatial vectors in link frame {k}, at its origin, as (linear; angular):
/// motion V = (v; w), force F = (f; n). Body k: J_k its body Jacobian
/// (V_k = J_k qd), I_k its spatial inertia at the origin (constant in {k}):
///   I x = (m x_v + x_w x h;  h x x_v + I_O x_w),  h = m r,  I_O = I_C + m (r.r 1 - r r^T).
/// Then M = sum_k J_k^T I_k J_k and, with
///   B_k(V) = 1/2 [ (V x*) I_k + I_k (V x) + (I_k V) xbar* ],   (I V) xbar* y := y x* (I V),
///   C      = sum_k J_k^T ( I_k Jdot_k + B_k(V_k) J_k ).
/// B_k is skew (the first two terms are A - A^T with A = (V x*) I, as
/// (V x*) = -(V x)^T; xbar* is skew), so Mdot - 2C = sum_k (Jdot^T I J - J^T I Jdot)
/// - 2 J^T B J is skew. B_k(V) V = V x* I V gives C qd = c. (In the world
/// frame I_k moves, dI/dt = (V x*) I - I (V x), and B takes Pinocchio's sign
/// on the second term; in {k} Jdot_k carries the difference I (V x).)
///
/// Applied to v (Vr_k = J_k v), B_k(V_k) Vr_k = 1/2 [V_k x* (I_k Vr_k) + Vr_k x* (I_k V_k) + I_k (V_k x Vr_k)], and
/// Jdot_k v follows from J_k = ^kX_{k-1} J_{k-1} + S e_k^T with d/dt ^kX_{k-1} = -(S qd_k) x ^kX_{k-1}
/// (S = (0; Z), Z = [0 0 1]^T): so, outward, with A_0 = (-gravity; 0):
///   V_k  = X V_{k-1}  + S qd_k
///   Vr_k = X Vr_{k-1} + S v_k
///   A_k  = X A_{k-1}  + S a_k + Vr_k x S qd_k                 (= J_k a + Jdot_k v)
///   F_k  = I_k (A_k + 1/2 V_k x Vr_k) + 1/2 [V_k x* (I_k Vr_k) + Vr_k x* (I_k V_k)]
/// with X (v; w) = (R^T (v + w x P); R^T w), R = ^{k-1}_k R, P = ^{k-1}P_k; inward
///   f_{k-1} = R f_k + F_{k-1, f},  n_{k-1} = R n_k + P x (R f_k) + F_{k-1, n},  tau_k = n_k . Z,
/// gives tau = M a + C(q, qd) v + g(q) (no motor inertia, no friction). v = qd
/// is plain Newton-Euler (V x V = 0). C's column j is that pass with v = e_j,
/// a = 0 and no gravity: O(N) each, O(N^2) in all.
/// Cross products: (v; w) x (u; s) = (w x u + v x s; w x s),
///                 (v; w) x* (f; n) = (w x f; w x n + v x f).

#include <array>

#include "core/rigid_body/chain_data.hpp"

namespace rrr {

namespace detail {

/// A spatial motion vector in a link frame: linear part v (m/s or m/s^2), angular w.
struct SpatialMotion {
  Vector3 v = Vector3::Zero();
  Vector3 w = Vector3::Zero();
};

/// ^kX_{k-1} m: a motion vector of frame {k-1} in frame {k} (R = ^{k-1}_k R, P = ^{k-1}P_k).
inline SpatialMotion motion_to_child(const Matrix3& R, const Vector3& P, const SpatialMotion& m) noexcept {
  return {R.transpose() * (m.v + m.w.cross(P)), R.transpose() * m.w};
}
/// a x b for motion vectors.
inline SpatialMotion motion_cross(const SpatialMotion& a, const SpatialMotion& b) noexcept {
  return {a.w.cross(b.v) + a.v.cross(b.w), a.w.cross(b.w)};
}
/// m x (S s), S = (0; Z): (v x Z s; w x Z s), with u x Z = (u_y, -u_x, 0).
inline SpatialMotion motion_cross_joint(const SpatialMotion& m, double s) noexcept {
  return {Vector3(s * m.v.y(), -s * m.v.x(), 0.0), Vector3(s * m.w.y(), -s * m.w.x(), 0.0)};
}

/// tau_i = n_i . Z of M a + C(q, qd) v + a_base-gravity term, by the pass in the file comment,
/// on link transforms already in data (joint_transforms). Uses data.f, data.n.
template <int N>
void slotine_li_links(const ChainModel<N>& model, ChainData<N>& data, const typename ChainModel<N>::JointVector& qd,
                      const typename ChainModel<N>::JointVector& v, const typename ChainModel<N>::JointVector& a,
                      const Vector3& base_acceleration, typename ChainModel<N>::JointVector& tau) noexcept {
  SpatialMotion V, Vr, A;
  A.v = base_acceleration;
  std::array<Vector3, N + 1> Ff, Fn;
  for (int k = 1; k <= N; ++k) {
    const Matrix3& R = data.R[k];
    const Vector3& P = data.P[k];
    V = motion_to_child(R, P, V);
    V.w.z() += qd[k - 1];
    Vr = motion_to_child(R, P, Vr);
    Vr.w.z() += v[k - 1];
    A = motion_to_child(R, P, A);
    A.w.z() += a[k - 1];
    const SpatialMotion AVr = motion_cross_joint(Vr, qd[k - 1]);
    A.v += AVr.v;
    A.w += AVr.w;
    const SpatialMotion half = motion_cross(V, Vr);
    const Vector3 Av = A.v + 0.5 * half.v, Aw = A.w + 0.5 * half.w;
    const DhLinkInertia& b = model.bodies[k - 1];
    const Vector3 h = b.m * b.r;
    const Matrix3 IO = b.I + b.m * (b.r.squaredNorm() * Matrix3::Identity() - b.r * b.r.transpose());
    // I x = (m x_v + x_w x h; h x x_v + I_O x_w)
    const Vector3 pf = b.m * Vr.v + Vr.w.cross(h), pn = h.cross(Vr.v) + IO * Vr.w;  // I Vr
    const Vector3 qf = b.m * V.v + V.w.cross(h), qn = h.cross(V.v) + IO * V.w;      // I V
    Ff[k] = b.m * Av + Aw.cross(h) + 0.5 * (V.w.cross(pf) + Vr.w.cross(qf));
    Fn[k] = h.cross(Av) + IO * Aw + 0.5 * (V.w.cross(pn) + V.v.cross(pf) + Vr.w.cross(qn) + Vr.v.cross(qf));
  }
  data.f[N] = Ff[N];
  data.n[N] = Fn[N];
  tau[N - 1] = data.n[N].z();
  for (int i = N - 1; i >= 1; --i) {
    const Matrix3& R = data.R[i + 1];
    const Vector3 f_next = R * data.f[i + 1];
    data.f[i] = f_next + Ff[i];
    data.n[i] = R * data.n[i + 1] + data.P[i + 1].cross(f_next) + Fn[i];
    tau[i - 1] = data.n[i].z();
  }
}

}  // namespace detail

/// C(q, qd), kg m^2/s: c(q, qd) = C qd, Mdot - 2C skew-symmetric. q rad, qd rad/s.
/// Column j is the Slotine-Li Newton-Euler pass with v = e_j, a = 0, no gravity.
/// Leaves C in data.C.
template <int N>
const typename ChainModel<N>::JointMatrix& coriolis_matrix(const ChainModel<N>& model, ChainData<N>& data,
                                                    const typename ChainModel<N>::JointVector& q,
                                                    const typename ChainModel<N>::JointVector& qd) noexcept {
  using V = typename ChainModel<N>::JointVector;
  joint_transforms(model, data, q);
  V col;
  for (int j = 0; j < N; ++j) {
    detail::slotine_li_links(model, data, qd, V::Unit(j), V::Zero(), Vector3::Zero(), col);
    data.C.col(j) = col;
  }
  return data.C;
}

}  // namespace rrr
