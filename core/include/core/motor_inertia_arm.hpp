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
///
/// C is the arm's (B is constant). B a is linear in B, and its Y column for
/// joint j is a_j alone, which the arm's regressor already has
/// (ArmModel::joint_inertia_parameter: the chain's G^2 Jm_j, the RRR's
/// theta1/theta3/theta4): B_j is added into that entry, Y is the arm's and p
/// is unchanged (appended diag(a) columns would duplicate them). An arm
/// without such an entry for every joint reports no regressor (p = 0).

#include <Eigen/Cholesky>

#include "core/arm_model.hpp"

namespace rrr {

class MotorInertiaArm final : public ArmModel {
 public:
  /// `arm` (copied) plus `motor_inertia` B, one entry per joint, kg m^2.
  MotorInertiaArm(const ArmModel& arm, const JointVector& motor_inertia)
      : arm_(arm.clone()), b_(motor_inertia) {
    // Decided once here, not per tick.
    fold_ = arm_->parameter_count() > 0;
    for (int j = 0; fold_ && j < arm_->dof(); ++j) fold_ = arm_->joint_inertia_parameter(j) >= 0;
  }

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
  JointMatrix coriolis_matrix(const JointVector& q, const JointVector& qd) const noexcept override {
    return arm_->coriolis_matrix(q, qd);
  }
  int parameter_count() const noexcept override { return fold_ ? arm_->parameter_count() : 0; }
  ParameterVector dynamic_parameters() const noexcept override {
    if (!fold_) return ParameterVector(0);
    ParameterVector theta = arm_->dynamic_parameters();
    for (int j = 0; j < dof(); ++j) theta[arm_->joint_inertia_parameter(j)] += b_[j];
    return theta;
  }
  /// The arm's names: the joint-inertia entries now hold the arm's value + B_j.
  const char* parameter_name(int k) const noexcept override { return fold_ ? arm_->parameter_name(k) : ""; }
  int joint_inertia_parameter(int j) const noexcept override { return arm_->joint_inertia_parameter(j); }
  void regressor(const JointVector& q, const JointVector& qd, const JointVector& v, const JointVector& a,
                 Regressor& Y) const noexcept override {
    if (!fold_) {
      Y.setZero(dof(), 0);
      return;
    }
    arm_->regressor(q, qd, v, a, Y);  // column joint_inertia_parameter(j) is a_j
  }
  /// The arm's set: B adds to its joint-inertia entries, which stay >= 0.
  using ArmModel::project_parameters;
  int project_parameters(ParameterVector& theta, double margin) const noexcept override {
    return fold_ ? arm_->project_parameters(theta, margin) : 0;
  }
  std::unique_ptr<ArmModel> clone() const override { return std::make_unique<MotorInertiaArm>(*arm_, b_); }

  const JointVector& motor_inertia() const noexcept { return b_; }

 private:
  std::unique_ptr<ArmModel> arm_;
  JointVector b_;
  bool fold_ = false;  // B folded into the arm's joint-inertia entries (constructor)
};

}  // namespace rrr
