#pragma once
/// \file joint_vector.hpp
/// Joint-space vectors and matrices for arms of up to kMaxJoints joints, with
/// the size set at run time (3 for the RRR arm, 6 for the PUMA 560, 1..7 for an
/// arm from a description) and the
/// storage fixed at compile time: Eigen keeps a JointVector inside the object,
/// like a fixed-size vector, so none of them ever touches the heap.
///
/// The rigid-body algorithms (rigid_body/) stay templated on N with fully
/// fixed sizes; these types carry their results through the plant, the
/// controllers and the loop, which serve either arm.

#include <Eigen/Core>

namespace rrr {

/// The most joints an arm may have: seven, as a Franka Panda or a KUKA iiwa.
inline constexpr int kMaxJoints = 7;

using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxJoints, 1>;
using JointMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxJoints, kMaxJoints>;

/// dst[i] = src[i] for i < n <= kMaxJoints, as straight-line moves. A loop
/// (or an Eigen assignment) of a few doubles with a run-time count becomes a
/// call to memcpy, twice for Eigen's packets and tail, which costs more than
/// the copy: measured 10 % of the RRR's RK4 tick (perf, bench_loop).
inline void copy_joints(double* dst, const double* src, int n) noexcept {
  static_assert(kMaxJoints <= 7, "copy_joints: add the cases for more joints");
  switch (n) {
    case 7: dst[6] = src[6]; [[fallthrough]];
    case 6: dst[5] = src[5]; [[fallthrough]];
    case 5: dst[4] = src[4]; [[fallthrough]];
    case 4: dst[3] = src[3]; [[fallthrough]];
    case 3: dst[2] = src[2]; [[fallthrough]];
    case 2: dst[1] = src[1]; [[fallthrough]];
    case 1: dst[0] = src[0]; [[fallthrough]];
    default: break;
  }
}

/// n zeros (n <= kMaxJoints).
inline JointVector joint_zeros(int n) noexcept { return JointVector::Zero(n); }

}  // namespace rrr
