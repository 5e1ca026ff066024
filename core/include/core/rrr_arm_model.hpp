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
