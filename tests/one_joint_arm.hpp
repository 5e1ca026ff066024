#pragma once
// A single rigid joint of inertia J (kg m^2) with no gravity: tau = J qdd.
// The smallest arm with an analytic answer for friction and elasticity.
#include "core/arm_model.hpp"

namespace rrr::test {

class OneJointArm final : public ArmModel {
 public:
  explicit OneJointArm(double inertia) : j_(inertia) {}
  int dof() const noexcept override { return 1; }
  const char* name() const noexcept override { return "one_joint"; }
  JointVector inverse_dynamics(const JointVector&, const JointVector&, const JointVector& qdd) const noexcept override {
    return j_ * qdd;
  }
  JointVector forward_dynamics(const JointVector&, const JointVector&, const JointVector& tau) const noexcept override {
    return tau / j_;
  }
  JointMatrix mass_matrix(const JointVector&) const noexcept override { return JointMatrix::Constant(1, 1, j_); }
  JointVector gravity_terms(const JointVector&) const noexcept override { return JointVector::Zero(1); }
  JointVector friction_terms(const JointVector&) const noexcept override { return JointVector::Zero(1); }
  bool has_analytic_derivatives() const noexcept override { return true; }
  void forward_dynamics_derivatives(const JointVector&, const JointVector&, const JointVector&, JointMatrix& dq,
                                    JointMatrix& dqd) const noexcept override {
    dq.setZero(1, 1);
    dqd.setZero(1, 1);
  }
  double potential_energy(const JointVector&) const noexcept override { return 0.0; }
  TipPose tip_pose(const JointVector&) const noexcept override { return {}; }
  std::unique_ptr<ArmModel> clone() const override { return std::make_unique<OneJointArm>(j_); }

 private:
  double j_;
};

inline JointVector joints(std::initializer_list<double> v) {
  JointVector out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

}  // namespace rrr::test
