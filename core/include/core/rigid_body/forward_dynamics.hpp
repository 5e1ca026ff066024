#pragma once
/// \file forward_dynamics.hpp
/// Forward dynamics of a serial chain (chain_model.hpp):
///   qdd = M(q)^-1 (tau - c(q, qd) - g(q) - B qd),
/// M by the composite rigid body algorithm, c + g by one Newton-Euler pass
/// with qdd = 0 (the link transforms computed once for both), and the solve
/// by a Cholesky (LL^T) factorisation of the symmetric positive definite M,
/// in fixed-size storage.

#include <Eigen/Cholesky>

#include "core/rigid_body/inverse_dynamics.hpp"
#include "core/rigid_body/mass_matrix.hpp"

namespace rrr {

/// qdd, rad/s^2, for q rad, qd rad/s and tau N m.
template <int N>
typename ChainModel<N>::JointVector forward_dynamics(const ChainModel<N>& model, ChainData<N>& data,
                                                       const typename ChainModel<N>::JointVector& q,
                                                       const typename ChainModel<N>::JointVector& qd,
                                                       const typename ChainModel<N>::JointVector& tau) noexcept {
  using V = typename ChainModel<N>::JointVector;
  joint_transforms(model, data, q);  // once, for both passes
  detail::crba_links(model, data);
  // c + g + B qd in one pass: the Newton-Euler torques at qdd = 0.
  V bias;
  detail::rnea_links(model, data, qd, V::Zero(), -model.gravity, bias);
  bias += model.viscous_friction().cwiseProduct(qd);
  const Eigen::LLT<typename ChainModel<N>::JointMatrix> llt(data.M);
  return llt.solve(tau - bias);
}

}  // namespace rrr
