#pragma once
/// \file payload.hpp
/// A payload carried by one link, lumped into that link's inertial
/// parameters: a point mass m_p at r_p (link frame). The combined body has
///   m' = m + m_p,  c' = (m r + m_p r_p) / m',
///   I' = I + m (|d|^2 1 - d d^T) + m_p (|d_p|^2 1 - d_p d_p^T),
///   d = r - c', d_p = r_p - c'   (parallel-axis theorem about c').
/// Used to give the plant a load its controller does not know (model
/// mismatch).

#include <stdexcept>
#include <string>

#include "core/rigid_body/chain_model.hpp"

namespace rrr {

/// Adds a point mass `mass` (kg, >= 0, finite) at `r` (m, in frame {link},
/// finite) to link `link` (1..N). Throws std::invalid_argument naming the bad
/// argument. Start-up only.
template <int N>
void add_point_payload(ChainModel<N>& model, int link, double mass, const Vector3& r) {
  if (link < 1 || link > N) throw std::invalid_argument("payload link must be 1.." + std::to_string(N));
  if (!(std::isfinite(mass) && mass >= 0)) throw std::invalid_argument("payload mass must be finite and >= 0");
  if (!r.allFinite()) throw std::invalid_argument("payload position must be finite");
  if (mass == 0) return;
  DhLinkInertia& b = model.bodies[link - 1];
  const double m = b.m + mass;
  const Vector3 c = (b.m * b.r + mass * r) / m;
  auto shift = [](double mi, const Vector3& d) {
    return Matrix3(mi * (d.squaredNorm() * Matrix3::Identity() - d * d.transpose()));
  };
  b.I += shift(b.m, b.r - c) + shift(mass, r - c);
  b.m = m;
  b.r = c;
}

}  // namespace rrr
