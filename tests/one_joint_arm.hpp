#pragma once
// A single rigid joint of inertia J (kg m^2) with no gravity: tau = J qdd.
// The smallest arm with an analytic answer for friction and elasticity.
// Also a joint dragged through a spring by an anchor (stick-slip inside a tick).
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
  // M = J does not depend on q, so every Christoffel symbol
  // c_ijk = (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) / 2 is 0: C = 0 exactly.
  JointMatrix coriolis_matrix(const JointVector&, const JointVector&) const noexcept override {
    return JointMatrix::Zero(1, 1);
  }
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
  // The tool does not move (tip_pose is constant).
  void tool_jacobian(const JointVector&, ToolJacobian& J) const noexcept override { J.setZero(6, 1); }
  FrameOrigins frame_origins(const JointVector&) const noexcept override { return {}; }
  std::unique_ptr<ArmModel> clone() const override { return std::make_unique<OneJointArm>(j_); }

 private:
  double j_;
};

/// A joint of inertia J (kg m^2) dragged through a spring K (N m/rad) by an
/// anchor, the classic spring-driven stick-slip rig, as a two-joint rigid
/// arm without gravity: joint 0 is the dragged joint, joint 1 the anchor.
///
///   J q0'' = tau0 - K (q0 - q1)        (the spring pulls joint 0 to the anchor)
///     q1'' = tau1                      (unit inertia; the spring's reaction is
///                                       left out, so an anchor set moving at
///                                       v0 keeps v0: a velocity source)
///
/// So the torque that holds joint 0 stuck at q0 is K (q1 - q0) - tau0: a
/// ramp in time, which crosses a breakaway level inside a tick whatever the
/// torque held over it. g(q) = [K (q0 - q1), 0] is not a gradient (the anchor
/// does work), so potential_energy is only the spring's energy.
class DraggedJointArm final : public ArmModel {
 public:
  DraggedJointArm(double inertia, double stiffness) : j_(inertia), k_(stiffness) {}
  int dof() const noexcept override { return 2; }
  const char* name() const noexcept override { return "dragged_joint"; }
  JointVector inverse_dynamics(const JointVector& q, const JointVector&, const JointVector& qdd) const noexcept override {
    return mass_matrix(q) * qdd + gravity_terms(q);
  }
  JointVector forward_dynamics(const JointVector& q, const JointVector&, const JointVector& tau) const noexcept override {
    const JointVector r = tau - gravity_terms(q);
    JointVector qdd(2);
    qdd << r[0] / j_, r[1];
    return qdd;
  }
  JointMatrix mass_matrix(const JointVector&) const noexcept override {
    JointMatrix m = JointMatrix::Zero(2, 2);
    m(0, 0) = j_;
    m(1, 1) = 1.0;
    return m;
  }
  // M = diag(J, 1) does not depend on q: C = 0 exactly (every dM/dq_k is 0).
  JointMatrix coriolis_matrix(const JointVector&, const JointVector&) const noexcept override {
    return JointMatrix::Zero(2, 2);
  }
  JointVector gravity_terms(const JointVector& q) const noexcept override {
    JointVector g(2);
    g << k_ * (q[0] - q[1]), 0.0;
    return g;
  }
  JointVector friction_terms(const JointVector&) const noexcept override { return JointVector::Zero(2); }
  bool has_analytic_derivatives() const noexcept override { return true; }
  void forward_dynamics_derivatives(const JointVector&, const JointVector&, const JointVector&, JointMatrix& dq,
                                    JointMatrix& dqd) const noexcept override {
    dq.setZero(2, 2);
    dq(0, 0) = -k_ / j_;
    dq(0, 1) = k_ / j_;
    dqd.setZero(2, 2);
  }
  double potential_energy(const JointVector& q) const noexcept override {
    return 0.5 * k_ * (q[0] - q[1]) * (q[0] - q[1]);
  }
  TipPose tip_pose(const JointVector&) const noexcept override { return {}; }
  // The tool does not move (tip_pose is constant).
  void tool_jacobian(const JointVector&, ToolJacobian& J) const noexcept override { J.setZero(6, 2); }
  FrameOrigins frame_origins(const JointVector&) const noexcept override { return {}; }
  std::unique_ptr<ArmModel> clone() const override { return std::make_unique<DraggedJointArm>(j_, k_); }

 private:
  double j_, k_;
};

inline JointVector joints(std::initializer_list<double> v) {
  JointVector out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

}  // namespace rrr::test
