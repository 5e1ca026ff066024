#pragma once
/// \file dh_chain.hpp
/// Serial kinematic chains described by Denavit-Hartenberg parameters.
///
/// Modified (proximal, Craig) convention, as in the seed:
///
///   ^{i-1}_i T = R_X(alpha_{i-1}) D_X(a_{i-1}) R_Z(theta_i) D_Z(d_i)
///
/// Standard (distal) convention, selectable per chain:
///
///   ^{i-1}_i T = R_Z(theta_i) D_Z(d_i) D_X(a_i) R_X(alpha_i)
///
/// A DhLink stores (alpha, a, d, offset, type). In the modified convention
/// `alpha` and `a` are alpha_{i-1} and a_{i-1}; in the standard one, alpha_i
/// and a_i. The joint variable q_i adds to theta_i (revolute) or to d_i
/// (prismatic): theta_i = q_i + offset, or d_i = d + q_i with theta_i = offset.
/// Lengths in metres, angles in radians.

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross product
#include <array>
#include <cstddef>

#include "core/transform.hpp"

namespace rrr {

enum class JointType { kRevolute, kPrismatic };
enum class DhConvention { kModified, kStandard };

struct DhLink {
  double alpha = 0.0;   ///< twist, rad (alpha_{i-1} modified, alpha_i standard)
  double a = 0.0;       ///< link length, m (a_{i-1} modified, a_i standard)
  double d = 0.0;       ///< link offset d_i, m (constant part for a prismatic joint)
  double offset = 0.0;  ///< theta_i offset, rad (added to q_i for a revolute joint)
  JointType type = JointType::kRevolute;
};

/// One link's transform ^{i-1}_i T for joint value q (rad or m).
inline Transform dh_transform(const DhLink& link, double q, DhConvention convention) noexcept {
  const bool revolute = link.type == JointType::kRevolute;
  const double theta = revolute ? q + link.offset : link.offset;
  const double d = revolute ? link.d : link.d + q;
  if (convention == DhConvention::kModified) {
    // Closed form of Rx(alpha) Dx(a) Rz(theta) Dz(d) (Craig, eq. 3.6).
    const double ca = std::cos(link.alpha), sa = std::sin(link.alpha);
    const double ct = std::cos(theta), st = std::sin(theta);
    Transform T;
    T << ct,      -st,      0,   link.a,
         st * ca, ct * ca, -sa, -sa * d,
         st * sa, ct * sa,  ca,  ca * d,
         0,       0,        0,   1;
    return T;
  }
  // Closed form of Rz(theta) Dz(d) Dx(a) Rx(alpha).
  const double ca = std::cos(link.alpha), sa = std::sin(link.alpha);
  const double ct = std::cos(theta), st = std::sin(theta);
  Transform T;
  T << ct, -st * ca,  st * sa, link.a * ct,
       st,  ct * ca, -ct * sa, link.a * st,
       0,   sa,       ca,      d,
       0,   0,        0,       1;
  return T;
}

/// A serial chain of N joints. Fixed-size throughout: no heap.
template <int N>
class DhChain {
 public:
  using JointVector = Eigen::Matrix<double, N, 1>;
  using Jacobian = Eigen::Matrix<double, 6, N>;
  /// frames[i] = ^0_i T, i = 0..N (frames[0] is the identity).
  using Frames = std::array<Transform, N + 1>;

  DhChain(const std::array<DhLink, N>& links, DhConvention convention) noexcept
      : links_(links), convention_(convention) {}

  const std::array<DhLink, N>& links() const noexcept { return links_; }
  DhConvention convention() const noexcept { return convention_; }

  /// Forward kinematics: every frame ^0_i T = ^0_1 T ^1_2 T ... ^{i-1}_i T.
  Frames forward_kinematics(const JointVector& q) const noexcept {
    Frames frames;
    frames[0] = Transform::Identity();
    for (int i = 0; i < N; ++i) {
      frames[i + 1] = frames[i] * dh_transform(links_[i], q[i], convention_);
    }
    return frames;
  }

  /// Geometric Jacobian of the origin of the last frame, in frame {0}:
  /// rows 0-2 linear velocity (m/s per joint rate), rows 3-5 angular (rad/s).
  /// Joint i moves along/about axis z and through origin o of
  /// frame {i} (modified convention) or frame {i-1} (standard convention):
  ///   revolute:  J_i = [ z x (o_N - o) ; z ],  prismatic: J_i = [ z ; 0 ].
  Jacobian geometric_jacobian(const JointVector& q) const noexcept {
    const Frames frames = forward_kinematics(q);
    const Vector3 o_n = translation_of(frames[N]);
    Jacobian J;
    for (int i = 0; i < N; ++i) {
      const Transform& axis_frame = convention_ == DhConvention::kModified ? frames[i + 1] : frames[i];
      const Vector3 z = axis_frame.template block<3, 1>(0, 2);
      const Vector3 o = translation_of(axis_frame);
      if (links_[i].type == JointType::kRevolute) {
        J.template block<3, 1>(0, i) = z.cross(o_n - o);
        J.template block<3, 1>(3, i) = z;
      } else {
        J.template block<3, 1>(0, i) = z;
        J.template block<3, 1>(3, i).setZero();
      }
    }
    return J;
  }

 private:
  std::array<DhLink, N> links_;
  DhConvention convention_;
};

}  // namespace rrr
