#pragma once
/// \file joint_vector.hpp
/// Joint-space vectors and matrices for arms of up to kMaxJoints joints, with
/// the size set at run time (3 for the RRR arm, 6 for the PUMA 560) and the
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

/// n zeros (n <= kMaxJoints).
inline JointVector joint_zeros(int n) noexcept { return JointVector::Zero(n); }

}  // namespace rrr
