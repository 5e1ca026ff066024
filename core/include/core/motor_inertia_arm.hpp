#pragma once
/// \file motor_inertia_arm.hpp
/// An arm model with each joint's motor inertia B (reflected to the joint)
/// added to its mass matrix:
///
///   tau = (M(q) + B) qdd + c(q, qd) + g(q) + F(qd)
///
/// This is the rigid limit of the flexible-joint arm (flexible_joints.hpp) as
/// Kj grows: the "slow" model a computed-torque controller of that arm uses.
/// Units: B kg m^2 per joint; the rest as arm_model.hpp.

#include <Eigen/Cholesky>

#include "core/arm_model.hpp"

namespace rrr {

class MotorInertiaArm final : public ArmModel {
 public:
  /// `arm` (copied) plus `motor_inertia` B, one entry per joint, kg m^2.
  MotorInertiaArm(const ArmModel& arm, const JointVector& motor_inertia)
      : arm_(arm.clone()), b_(motor_inertia) {}

  int dof() const noexcept override { return arm_->dof(); }
  const char* name() const noexcept override { return arm_->name(); }

  JointVector inverse_dynamics(const JointVector& q, const JointVector& qd,
                               const JointVector& qdd) const noexcept override {
    return arm_->inverse_dynamics(q, qd, qdd) + b_.cwiseProduct(qdd);
  }
  JointVector forward_dynamics(const JointVector& q, const JointVector& qd,
                               const JointVector& tau) const noexcept override {
    // (M + B) qdd = tau - (c + g + F), the bias from one inverse-dynamics call at qdd = 0.
    const JointVector bias = arm_->inverse_dynamics(q, qd, JointVector::Zero(dof()));
    return mass_matrix(q).llt().solve(tau - bias);
  }
  JointMatrix mass_matrix(const JointVector& q) const noexcept override {
    JointMatrix M = arm_->mass_matrix(q);
    M.diagonal() += b_;
    return M;
  }
  JointVector gravity_terms(const JointVector& q) const noexcept override { return arm_->gravity_terms(q); }
  JointVector friction_terms(const JointVector& qd) const noexcept override { return arm_->friction_terms(qd); }
  double potential_energy(const JointVector& q) const noexcept override { return arm_->potential_energy(q); }
  TipPose tip_pose(const JointVector& q) const noexcept override { return arm_->tip_pose(q); }
  void tool_jacobian(const JointVector& q, ToolJacobian& J) const noexcept override { arm_->tool_jacobian(q, J); }
  FrameOrigins frame_origins(const JointVector& q) const noexcept override { return arm_->frame_origins(q); }
  std::unique_ptr<ArmModel> clone() const override { return std::make_unique<MotorInertiaArm>(*arm_, b_); }

  const JointVector& motor_inertia() const noexcept { return b_; }

 private:
  std::unique_ptr<ArmModel> arm_;
  JointVector b_;
};

}  // namespace rrr
