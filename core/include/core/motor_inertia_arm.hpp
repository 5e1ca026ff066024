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
/// C is the arm's (B is constant). B a is linear in B. A chain's theta
/// (ChainArmModel, 12 n parameters) already has a per-joint motor column,
/// theta[10n + j] = G_j^2 Jm_j with Y column a_j (its parameter_name starts
/// "G2Jm_"): there B is added into that entry, Y is the chain's and p stays
/// 12 n (appending diag(a) would duplicate those columns, and a 7-joint chain
/// would overflow kMaxParameters: 84 + 7 > 84). Any other arm with a regressor
/// (the RRR) gets n more: theta = [theta_arm; Jr_1 .. Jr_n], Y = [Y_arm, diag(a)],
/// so M a + C v + g + F(v) + B a = Y theta; if p + n exceeds kMaxParameters it
/// reports no regressor (p = 0).

#include <Eigen/Cholesky>
#include <array>
#include <string>

#include "core/arm_model.hpp"

namespace rrr {

class MotorInertiaArm final : public ArmModel {
 public:
  /// `arm` (copied) plus `motor_inertia` B, one entry per joint, kg m^2.
  MotorInertiaArm(const ArmModel& arm, const JointVector& motor_inertia)
      : arm_(arm.clone()), b_(motor_inertia) {
    for (int k = 0; k < kMaxJoints; ++k) names_[static_cast<std::size_t>(k)] = "Jr_" + std::to_string(k + 1) + " [kg m^2]";
    // Decided once here, not per tick: does theta have the chain's G^2 Jm columns?
    const int n = arm_->dof(), p = arm_->parameter_count();
    fold_ = p == 12 * n;
    for (int j = 0; fold_ && j < n; ++j) fold_ = std::string(arm_->parameter_name(10 * n + j)).rfind("G2Jm_", 0) == 0;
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
  int parameter_count() const noexcept override {
    const int p = arm_->parameter_count();
    if (fold_) return p;
    return p > 0 && p + dof() <= kMaxParameters ? p + dof() : 0;
  }
  ParameterVector dynamic_parameters() const noexcept override {
    if (parameter_count() == 0) return ParameterVector(0);
    const int p = arm_->parameter_count();
    if (fold_) {
      ParameterVector theta = arm_->dynamic_parameters();
      theta.segment(10 * dof(), dof()) += b_;
      return theta;
    }
    ParameterVector theta(p + dof());
    theta.head(p) = arm_->dynamic_parameters();
    theta.tail(dof()) = b_;
    return theta;
  }
  const char* parameter_name(int k) const noexcept override {
    if (parameter_count() == 0) return "";
    const int p = arm_->parameter_count();
    if (k >= 0 && k < p) return arm_->parameter_name(k);  // folded: G2Jm_j now holds G^2 Jm + Jr
    if (fold_) return "";
    if (k >= p && k < p + dof()) return names_[static_cast<std::size_t>(k - p)].c_str();
    return "";
  }
  void regressor(const JointVector& q, const JointVector& qd, const JointVector& v, const JointVector& a,
                 Regressor& Y) const noexcept override {
    if (parameter_count() == 0) {
      Y.setZero(dof(), 0);
      return;
    }
    const int p = arm_->parameter_count();
    arm_->regressor(q, qd, v, a, Y);  // n x p
    if (fold_) return;  // column 10n + j is already a_j
    Y.conservativeResize(dof(), p + dof());  // fixed capacity: no allocation
    Y.rightCols(dof()).setZero();
    Y.rightCols(dof()).diagonal() = a;
  }
  std::unique_ptr<ArmModel> clone() const override { return std::make_unique<MotorInertiaArm>(*arm_, b_); }

  const JointVector& motor_inertia() const noexcept { return b_; }

 private:
  std::unique_ptr<ArmModel> arm_;
  JointVector b_;
  bool fold_ = false;  // B folded into the chain's G^2 Jm entries (constructor)
  std::array<std::string, kMaxJoints> names_;  // "Jr_k [kg m^2]", built once
};

}  // namespace rrr
