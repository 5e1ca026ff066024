#pragma once
// Test helper: the geometric Jacobian by central differences of forward
// kinematics. Linear rows from the tip origin; angular rows from
// dR R^T = [w]x (the skew part of the rotation's derivative).
#include "core/dh_chain.hpp"

namespace rrr::test {

template <int N>
Eigen::Matrix<double, 6, N> fk_finite_difference_jacobian(const DhChain<N>& chain,
                                                          const Eigen::Matrix<double, N, 1>& q, double h) {
  Eigen::Matrix<double, 6, N> J;
  const Matrix3 R = rotation_of(chain.forward_kinematics(q)[N]);
  for (int i = 0; i < N; ++i) {
    Eigen::Matrix<double, N, 1> qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    const Transform Tp = chain.forward_kinematics(qp)[N];
    const Transform Tm = chain.forward_kinematics(qm)[N];
    J.template block<3, 1>(0, i) = (translation_of(Tp) - translation_of(Tm)) / (2 * h);
    const Matrix3 W = (rotation_of(Tp) - rotation_of(Tm)) / (2 * h) * R.transpose();
    J.template block<3, 1>(3, i) = Vector3(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1)) / 2;
  }
  return J;
}

}  // namespace rrr::test
