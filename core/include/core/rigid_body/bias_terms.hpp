#pragma once
/// \file bias_terms.hpp
/// The velocity-product and gravity torques of a serial chain (chain_model.hpp), apart:
///   c(q, qd) = rnea(q, qd, 0) without gravity and friction   (Coriolis, centrifugal)
///   g(q)     = rnea(q, 0, 0)  with gravity                    (the torque that holds the arm still)
/// so that tau = M(q) qdd + c(q, qd) + g(q) + B qd (inverse_dynamics.hpp).

#include "core/rigid_body/inverse_dynamics.hpp"

namespace rrr {

/// c(q, qd), N m. Leaves it in data.c.
template <int N>
const typename ChainModel<N>::JointVector& velocity_product_terms(const ChainModel<N>& model, ChainData<N>& data,
                                                                     const typename ChainModel<N>::JointVector& q,
                                                                     const typename ChainModel<N>::JointVector& qd) noexcept {
  using V = typename ChainModel<N>::JointVector;
  joint_transforms(model, data, q);
  detail::rnea_links(model, data, qd, V::Zero(), Vector3::Zero(), data.c);
  return data.c;
}

/// g(q), N m. Leaves it in data.g.
template <int N>
const typename ChainModel<N>::JointVector& gravity_terms(const ChainModel<N>& model, ChainData<N>& data,
                                                            const typename ChainModel<N>::JointVector& q) noexcept {
  using V = typename ChainModel<N>::JointVector;
  joint_transforms(model, data, q);
  detail::rnea_links(model, data, V::Zero(), V::Zero(), -model.gravity, data.g);
  return data.g;
}

}  // namespace rrr
