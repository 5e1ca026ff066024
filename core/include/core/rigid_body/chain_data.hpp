#pragma once
/// \file dh_chain_data.hpp
/// Workspaces of the rigid-body algorithms for a DhChainModel<N>, sized at
/// compile time (Pinocchio's Data): the algorithms write here and allocate
/// nothing. Index i = 1..N is link i; index 0 is the base.

#include <Eigen/Core>
#include <array>
#include <cmath>

#include "core/rigid_body/dh_chain_model.hpp"

namespace rrr {

template <int N>
struct DhChainData {
  using Matrix6 = Eigen::Matrix<double, 6, 6>;
  std::array<Matrix3, N + 1> R;      ///< R[i] = ^{i-1}_i R (rotation of frame i in frame i-1)
  std::array<Vector3, N + 1> P;      ///< P[i] = ^{i-1}P_i, origin of frame i in frame i-1, m
  std::array<Vector3, N + 1> w;      ///< angular velocity of link i in frame {i}, rad/s
  std::array<Vector3, N + 1> wd;     ///< angular acceleration of link i in frame {i}, rad/s^2
  std::array<Vector3, N + 1> vd;     ///< linear acceleration of frame i's origin in {i}, m/s^2
  std::array<Vector3, N + 2> f, n;   ///< force (N) and moment (N m) exerted on link i by link i-1, in {i}
  std::array<Matrix6, N + 1> Ic;     ///< composite spatial inertia of links i..N at frame i (CRBA)
  typename DhChainModel<N>::JointMatrix M;  ///< mass matrix (mass_matrix)
  typename DhChainModel<N>::JointVector tau, c, g;  ///< results of the algorithms
  // The twists' sines and cosines, which do not change with q: computed once
  // and recomputed only if a model with other alphas is used with this data.
  std::array<double, N> alpha{}, cos_alpha{}, sin_alpha{};
  bool alpha_ready = false;
};

/// The link transforms of `model` at q: fills data.R and data.P with
/// ^{i-1}_i T = Rx(alpha_{i-1}) Dx(a_{i-1}) Rz(theta_i) Dz(d_i) (Craig, eq. 3.6):
///   R = [ct, -st, 0; st ca, ct ca, -sa; st sa, ct sa, ca],  P = [a; -sa d; ca d].
template <int N>
void dh_link_transforms(const DhChainModel<N>& model, DhChainData<N>& data,
                        const typename DhChainModel<N>::JointVector& q) noexcept {
  bool same = data.alpha_ready;
  for (int i = 0; same && i < N; ++i) same = data.alpha[i] == model.links[i].alpha;
  if (!same) {
    for (int i = 0; i < N; ++i) {
      data.alpha[i] = model.links[i].alpha;
      data.cos_alpha[i] = std::cos(data.alpha[i]);
      data.sin_alpha[i] = std::sin(data.alpha[i]);
    }
    data.alpha_ready = true;
  }
  data.R[0].setIdentity();
  data.P[0].setZero();
  for (int i = 0; i < N; ++i) {
    const DhLink& l = model.links[i];
    const double theta = q[i] + l.offset, ct = std::cos(theta), st = std::sin(theta);
    const double ca = data.cos_alpha[i], sa = data.sin_alpha[i];
    data.R[i + 1] << ct, -st, 0, st * ca, ct * ca, -sa, st * sa, ct * sa, ca;
    data.P[i + 1] << l.a, -sa * l.d, ca * l.d;
  }
}

}  // namespace rrr
