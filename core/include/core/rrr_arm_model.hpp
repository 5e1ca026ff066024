#pragma once
/// \file rrr_arm_model.hpp
/// The seed's RRR arm as an ArmModel: the closed-form Lagrange-Euler
/// dynamics of rrr_dynamics.hpp, in the seed's coordinates (q1, q2 absolute
/// angles from the horizontal, q3 the tool roll). The fast path.
///
/// Tool frame: at the tip, its x axis along the forearm, turned about it by
/// the roll q3: R = Rz(q2) Rx(q3). Potential energy zero at shoulder height.

#include <Eigen/Geometry>
#include <cmath>

#include "core/arm_model.hpp"
#include "core/rrr_dynamics.hpp"
#include "core/rrr_regressor.hpp"

namespace rrr {

class RrrArmModel final : public ArmModel {
 public:
  /// `p` validated by the caller (validate(RrrParameters)).
  explicit RrrArmModel(const RrrParameters& p) noexcept : p_(p) {}

  int dof() const noexcept override { return 3; }
  const char* name() const noexcept override { return "rrr"; }
  const RrrParameters& parameters() const noexcept { return p_; }

  JointVector inverse_dynamics(const JointVector& q, const JointVector& qd,
                               const JointVector& qdd) const noexcept override {
    return rrr::inverse_dynamics(p_, v3(q), v3(qd), v3(qdd));
  }
  JointVector forward_dynamics(const JointVector& q, const JointVector& qd,
                               const JointVector& tau) const noexcept override {
    return rrr::forward_dynamics(p_, v3(q), v3(qd), v3(tau));
  }
  JointMatrix mass_matrix(const JointVector& q) const noexcept override { return rrr::mass_matrix(p_, v3(q)); }
  JointVector gravity_terms(const JointVector& q) const noexcept override {
    return rrr::gravity_terms(p_, v3(q));
  }
  JointVector friction_terms(const JointVector& qd) const noexcept override {
    return rrr::friction_terms(p_, v3(qd));
  }
  /// The Christoffel C of rrr_dynamics.hpp (Mdot - 2C skew), kg m^2/s.
  JointMatrix coriolis_matrix(const JointVector& q, const JointVector& qd) const noexcept override {
    return rrr::coriolis_matrix(p_, v3(q), v3(qd));
  }
  /// The 8 base parameters of rrr_regressor.hpp (the closed form's own, not
  /// a chain's 10 per link).
  int parameter_count() const noexcept override { return kRrrParameterCount; }
  ParameterVector dynamic_parameters() const noexcept override { return rrr_base_parameters(p_); }
  const char* parameter_name(int k) const noexcept override { return rrr_parameter_name(k); }
  /// Y's columns a1 e1, a2 e2, a3 e3 are theta1, theta3, theta4 (rrr_regressor.hpp).
  int joint_inertia_parameter(int j) const noexcept override {
    constexpr int k[3] = {0, 2, 3};
    return j >= 0 && j < 3 ? k[j] : -1;
  }
  void regressor(const JointVector& q, const JointVector& qd, const JointVector& v, const JointVector& a,
                 Regressor& Y) const noexcept override {
    Y = rrr_regressor(p_, v3(q), v3(qd), v3(v), v3(a));
  }
  /// theta1, theta3, theta4 > 0, theta2, theta5, b >= 0, theta1 theta3 >= (L2 theta2)^2 (rrr_regressor.hpp).
  using ArmModel::project_parameters;
  int project_parameters(ParameterVector& theta, double margin) const noexcept override {
    return project_rrr_parameters(p_, theta.data(), margin);
  }
  bool has_analytic_derivatives() const noexcept override { return true; }
  void forward_dynamics_derivatives(const JointVector& q, const JointVector& qd, const JointVector& tau,
                                    JointMatrix& dqdd_dq, JointMatrix& dqdd_dqd) const noexcept override {
    Matrix3 dq, dqd;
    rrr::forward_dynamics_derivatives(p_, v3(q), v3(qd), v3(tau), dq, dqd);
    dqdd_dq = dq;
    dqdd_dqd = dqd;
  }
  double potential_energy(const JointVector& q) const noexcept override {
    return rrr::potential_energy(p_, v3(q));
  }
  TipPose tip_pose(const JointVector& q) const noexcept override {
    TipPose pose;
    pose.position = tip_position(p_, v3(q));
    pose.orientation = Eigen::AngleAxisd(q[1], Vector3::UnitZ()) * Eigen::AngleAxisd(q[2], Vector3::UnitX());
    return pose;
  }
  /// In the seed's coordinates (q2 absolute, so not the chain's z_i x r form):
  ///   p = L2 (c1, s1, 0) + L3 (c2, s2, 0)  ->  dp/dq = [L2 (-s1, c1, 0), L3 (-s2, c2, 0), 0];
  ///   R = Rz(q2) Rx(q3)  ->  w = q2' e_z + q3' Rz(q2) e_x = q2' (0, 0, 1) + q3' (c2, s2, 0).
  void tool_jacobian(const JointVector& q, ToolJacobian& J) const noexcept override {
    const double c1 = std::cos(q[0]), s1 = std::sin(q[0]), c2 = std::cos(q[1]), s2 = std::sin(q[1]);
    J.setZero(6, 3);
    J.col(0).head<3>() << -p_.L2 * s1, p_.L2 * c1, 0.0;
    J.col(1).head<3>() << -p_.L3 * s2, p_.L3 * c2, 0.0;
    J(5, 1) = 1.0;
    J(3, 2) = c2;
    J(4, 2) = s2;
  }
  /// Shoulder (the origin), elbow and tip, in the arm's vertical plane (z = 0).
  FrameOrigins frame_origins(const JointVector& q) const noexcept override {
    FrameOrigins f;
    f.count = 3;
    f.p[0].setZero();
    f.p[1] = elbow_position(p_, v3(q));
    f.p[2] = tip_position(p_, v3(q));
    return f;
  }
  std::unique_ptr<ArmModel> clone() const override { return std::make_unique<RrrArmModel>(*this); }

 private:
  static Vector3 v3(const JointVector& v) noexcept { return Vector3(v[0], v[1], v[2]); }
  RrrParameters p_;
};

}  // namespace rrr
