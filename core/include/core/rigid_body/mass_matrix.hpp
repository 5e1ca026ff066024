#pragma once
/// \file mass_matrix.hpp
/// The joint-space mass matrix of a serial chain (chain_model.hpp) by the composite rigid body
/// algorithm (Walker and Orin 1982; Featherstone, Rigid Body Dynamics
/// Algorithms, 2008, table 6.2). The spatial inertia of the composite body
/// i..N at frame i's origin is kept as its three parts, in frame {i} axes:
/// mass m, first moment h = m c (c its centre of mass) and rotational inertia
/// J about the origin. For link i alone, from its COM inertia I and COM r:
///   m = m_i,  h = m_i r,  J = I - m_i [r]x [r]x
/// Adding composite i to its parent p (E = ^p_i R, P = ^pP_i; the spatial
/// form is Ic_p += iX_p^T Ic_i iX_p):
///   m_p += m,  h_p += E h + m P,
///   J_p += E J E^T - m [P]x [P]x - [P]x [E h]x - [E h]x [P]x
/// Then for joint i (motion subspace S = [Z; 0], Z the z axis of frame i)
/// the spatial force F = Ic_i S has the parts n = J Z, f = Z x h, and
///   M_ii = Z . n;  up the chain  f <- E f, n <- E n + P x (E f),  M_ij = Z . n.
/// Then M_ii += G_i^2 Jm_i.

#include "core/rigid_body/chain_data.hpp"

namespace rrr {

namespace detail {
inline Matrix3 skew(const Vector3& v) noexcept {
  Matrix3 S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

/// CRBA on link transforms already in data (joint_transforms).
template <int N>
void crba_links(const ChainModel<N>& model, ChainData<N>& data) noexcept {
  std::array<double, N + 1> m;
  std::array<Vector3, N + 1> h;
  std::array<Matrix3, N + 1> J;
  for (int i = 1; i <= N; ++i) {
    const DhLinkInertia& b = model.bodies[i - 1];
    const Matrix3 rx = skew(b.r);
    m[i] = b.m;
    h[i] = b.m * b.r;
    J[i] = b.I - b.m * rx * rx;
  }
  for (int i = N; i >= 2; --i) {
    const Matrix3& E = data.R[i];
    const Vector3& P = data.P[i];
    const Vector3 Eh = E * h[i];
    m[i - 1] += m[i];
    h[i - 1] += Eh + m[i] * P;
    // -[a]x [b]x = (a . b) 1 - b a^T, so the shift terms are
    // -m [P]x [P]x = m (P.P 1 - P P^T),  -[P]x [Eh]x - [Eh]x [P]x = 2 (P.Eh) 1 - Eh P^T - P Eh^T.
    J[i - 1] += E * J[i] * E.transpose() + (m[i] * P.squaredNorm() + 2.0 * P.dot(Eh)) * Matrix3::Identity() -
                m[i] * P * P.transpose() - Eh * P.transpose() - P * Eh.transpose();
  }
  for (int i = N; i >= 1; --i) {
    // F = Ic_i S with S = [Z; 0]: n = J Z (third column), f = Z x h.
    Vector3 n = J[i].col(2);
    Vector3 f(-h[i].y(), h[i].x(), 0.0);
    data.M(i - 1, i - 1) = n.z();
    for (int j = i; j >= 2; --j) {
      const Matrix3& E = data.R[j];
      f = E * f;
      n = E * n + data.P[j].cross(f);
      data.M(i - 1, j - 2) = data.M(j - 2, i - 1) = n.z();
    }
  }
  data.M.diagonal() += model.reflected_motor_inertia();
}
}  // namespace detail

/// M(q), kg m^2 (symmetric positive definite). Leaves it in data.M.
template <int N>
const typename ChainModel<N>::JointMatrix& mass_matrix(const ChainModel<N>& model, ChainData<N>& data,
                                                          const typename ChainModel<N>::JointVector& q) noexcept {
  joint_transforms(model, data, q);
  detail::crba_links(model, data);
  return data.M;
}

}  // namespace rrr
