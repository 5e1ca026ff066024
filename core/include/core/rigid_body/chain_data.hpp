#pragma once
/// \file chain_data.hpp
/// Workspaces of the rigid-body algorithms for a ChainModel<N>, sized at
/// compile time (Pinocchio's Data): the algorithms write here and allocate
/// nothing. Index i = 1..N is link i; index 0 is the base.

#include <Eigen/Core>
#include <array>
#include <cmath>

#include "core/rigid_body/chain_model.hpp"

namespace rrr {

template <int N>
struct ChainData {
  using Matrix6 = Eigen::Matrix<double, 6, 6>;
  std::array<Matrix3, N + 1> R;      ///< R[i] = ^{i-1}_i R (rotation of frame i in frame i-1)
  std::array<Vector3, N + 1> P;      ///< P[i] = ^{i-1}P_i, origin of frame i in frame i-1, m
  std::array<Vector3, N + 1> w;      ///< angular velocity of link i in frame {i}, rad/s
  std::array<Vector3, N + 1> wd;     ///< angular acceleration of link i in frame {i}, rad/s^2
  std::array<Vector3, N + 1> vd;     ///< linear acceleration of frame i's origin in {i}, m/s^2
  std::array<Vector3, N + 2> f, n;   ///< force (N) and moment (N m) exerted on link i by link i-1, in {i}
  std::array<Matrix6, N + 1> Ic;     ///< composite spatial inertia of links i..N at frame i (CRBA)
  typename ChainModel<N>::JointMatrix M;  ///< mass matrix (mass_matrix)
  typename ChainModel<N>::JointMatrix C;  ///< Coriolis matrix (coriolis_matrix)
  typename ChainModel<N>::JointVector tau, c, g;  ///< results of the algorithms
};

/// The joint transforms of `model` at q: fills data.R and data.P with
/// ^{i-1}_i T = X_i Rz(q_i):  R = E Rz(q_i), P = p.
/// E Rz(q) keeps E's third column and turns the first two:
///   [c e1 + s e2,  -s e1 + c e2,  e3].
template <int N>
void joint_transforms(const ChainModel<N>& model, ChainData<N>& data,
                      const typename ChainModel<N>::JointVector& q) noexcept {
  data.R[0].setIdentity();
  data.P[0].setZero();
  for (int i = 0; i < N; ++i) {
    const JointPlacement& x = model.joints[i];
    const double c = std::cos(q[i]), s = std::sin(q[i]);
    Matrix3& R = data.R[i + 1];
    R.col(0) = c * x.E.col(0) + s * x.E.col(1);
    R.col(1) = c * x.E.col(1) - s * x.E.col(0);
    R.col(2) = x.E.col(2);
    data.P[i + 1] = x.p;
  }
}

}  // namespace rrr
