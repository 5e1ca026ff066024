#pragma once
/// \file arm_model.hpp
/// The joint-space dynamics of one arm behind one interface, so that the
/// plant, the controllers and the loop serve any arm:
///
///   tau = M(q) qdd + c(q, qd) + g(q) + F(qd)
///
/// Implementations:
///   - RrrArmModel (rrr_arm_model.hpp): the seed's RRR arm in closed form, in
///     the seed's coordinates (q2 absolute). The fast path.
///   - ChainArmModel<N> (chain_arm_model.hpp): a chain of N revolute joints
///     (placements, or modified DH) by the rigid-body algorithms (rigid_body/);
///     the PUMA 560 and any arm from a description.
///
/// Every method is real-time safe: no allocation, no exceptions, no I/O.
/// A model may keep scratch space (the rigid-body workspaces), so one
/// instance serves one thread: the plant and the controller each own theirs.
///
/// Units: q rad, qd rad/s, qdd rad/s^2, tau N m, M kg m^2, energy J,
/// positions m.

#include <Eigen/Geometry>
#include <array>
#include <memory>

#include "core/joint_vector.hpp"

namespace rrr {

/// Pose of the arm's tool frame in the base frame {0}.
struct TipPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();                  ///< m
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();     ///< unit quaternion (w, x, y, z)
};

/// The most points FrameOrigins holds: the base, one per joint frame, the tool.
inline constexpr int kMaxFrameOrigins = kMaxJoints + 2;

/// The points a viewer draws the arm through, in the base frame {0}, m:
/// p[0] the base, then the frames in chain order, p[count - 1] the tool.
/// Consecutive points may coincide (e.g. the PUMA's wrist frames).
struct FrameOrigins {
  int count = 0;
  std::array<Eigen::Vector3d, kMaxFrameOrigins> p{};
};

/// The tool's geometric Jacobian, 6 x n (fixed storage): [v; w] = J qd, with
/// v (m/s) the velocity of the tool origin and w (rad/s) the tool's angular
/// velocity, both in {0}. Columns m/rad (rows 0-2) and 1 (rows 3-5).
using ToolJacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxJoints>;

/// The most inertial parameters a model's regressor has: per link 10
/// (m, m r, I about the link frame's origin), then one G^2 Jm and one
/// viscous coefficient per joint.
inline constexpr int kMaxParameters = 12 * kMaxJoints;
/// theta, the parameters the dynamics are linear in (units per entry: see
/// ArmModel::parameter_name).
using ParameterVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxParameters, 1>;
/// Y(q, qd, v, a), n x p (fixed storage): the regressor, Y theta in N m.
using Regressor =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, kMaxJoints, kMaxParameters>;

class ArmModel {
 public:
  virtual ~ArmModel() = default;

  /// Number of joints n (all vectors below have n entries).
  virtual int dof() const noexcept = 0;
  /// "rrr" or "puma560".
  virtual const char* name() const noexcept = 0;

  /// tau = M qdd + c + g + F, N m.
  virtual JointVector inverse_dynamics(const JointVector& q, const JointVector& qd,
                                       const JointVector& qdd) const noexcept = 0;
  /// qdd = M^-1 (tau - c - g - F), rad/s^2.
  virtual JointVector forward_dynamics(const JointVector& q, const JointVector& qd,
                                       const JointVector& tau) const noexcept = 0;
  /// M(q), kg m^2 (symmetric positive definite).
  virtual JointMatrix mass_matrix(const JointVector& q) const noexcept = 0;
  /// g(q), N m: the torque that holds the arm still.
  virtual JointVector gravity_terms(const JointVector& q) const noexcept = 0;
  /// F(qd), N m (viscous joint friction).
  virtual JointVector friction_terms(const JointVector& qd) const noexcept = 0;

  /// Whether forward_dynamics_derivatives() is implemented (analytic
  /// Jacobian for implicit integrators).
  virtual bool has_analytic_derivatives() const noexcept { return false; }
  /// dqdd/dq (1/s^2) and dqdd/dqd (1/s). Only where has_analytic_derivatives().
  virtual void forward_dynamics_derivatives(const JointVector& q, const JointVector& qd, const JointVector& tau,
                                            JointMatrix& dqdd_dq, JointMatrix& dqdd_dqd) const noexcept {
    (void)q, (void)qd, (void)tau;
    dqdd_dq.setZero(dof(), dof());
    dqdd_dqd.setZero(dof(), dof());
  }

  /// T = 0.5 qd^T M(q) qd, J.
  double kinetic_energy(const JointVector& q, const JointVector& qd) const noexcept {
    return 0.5 * qd.dot(mass_matrix(q) * qd);
  }
  /// U(q), J, with g(q) = dU/dq; the zero is the model's own (documented there).
  virtual double potential_energy(const JointVector& q) const noexcept = 0;
  /// Pose of the tool frame at q.
  virtual TipPose tip_pose(const JointVector& q) const noexcept = 0;
  /// The tool's geometric Jacobian at q (ToolJacobian, resized to 6 x n): the
  /// derivative of tip_pose, rows 0-2 d(position)/dq, rows 3-5 the angular
  /// velocity w with dR/dt R^T = [w]x. For a chain of revolute joints,
  ///   J_i = [z_i x (o_tool - o_i); z_i],  z_i, o_i the axis and origin of frame {i}.
  virtual void tool_jacobian(const JointVector& q, ToolJacobian& J) const noexcept = 0;
  /// The frame origins a viewer draws at q (FrameOrigins), so that no tool
  /// computes the arm's kinematics again.
  virtual FrameOrigins frame_origins(const JointVector& q) const noexcept = 0;

  /// C(q, qd), kg m^2/s: a factorisation of the velocity terms, c = C qd,
  /// for which Mdot - 2C is skew-symmetric (the one from the Christoffel
  /// symbols of M), as the passivity-based laws need.
  /// Pure virtual: a zero default would pass for an exact C on any arm whose
  /// M depends on q (sliding mode's C^ v_r would silently vanish).
  virtual JointMatrix coriolis_matrix(const JointVector& q, const JointVector& qd) const noexcept = 0;

  /// Linearity in the parameters (Slotine and Li):
  ///   M(q) a + C(q, qd) v + g(q) + F(v) = Y(q, qd, v, a) theta,
  /// with v a reference velocity (rad/s) and a a reference acceleration
  /// (rad/s^2); v = qd and a = qdd give inverse_dynamics. p =
  /// parameter_count() is 0 where a model has no regressor.
  virtual int parameter_count() const noexcept { return 0; }
  /// theta of this model (p entries; Pinocchio calls it the dynamic parameters).
  virtual ParameterVector dynamic_parameters() const noexcept { return ParameterVector(0); }
  /// The name and unit of theta[k], e.g. "m_3 [kg]" (owned by the model).
  virtual const char* parameter_name(int k) const noexcept {
    (void)k;
    return "";
  }
  /// The index k of the theta entry whose Y column is a_j alone (a reference
  /// acceleration of joint j times 1, a diagonal inertia of joint j), or -1:
  /// where a joint-side inertia such as a motor's adds to theta (MotorInertiaArm).
  virtual int joint_inertia_parameter(int j) const noexcept {
    (void)j;
    return -1;
  }
  /// Y(q, qd, v, a) into `Y` (resized to n x p).
  virtual void regressor(const JointVector& q, const JointVector& qd, const JointVector& v, const JointVector& a,
                         Regressor& Y) const noexcept {
    (void)q, (void)qd, (void)v, (void)a;
    Y.setZero(dof(), 0);
  }

  /// Moves `theta` (p entries, dynamic_parameters()' order) onto this
  /// model's physically consistent set, in place: every mass >= 0 and M(q)
  /// positive definite at every q for the parameters theta (the chain: each
  /// link's pseudo-inertia, rigid_body/parameter_projection.hpp; the RRR:
  /// rrr_regressor.hpp). Returns how many constraints it enforced; 0 means
  /// theta was inside and is unchanged. No allocation. A model with a
  /// regressor overrides it; p = 0 has nothing to project. `margin` in
  /// [0, 1): 0 moves theta just onto the set's boundary (the per-tick use);
  /// > 0 moves what is outside to a point that far inside (relative, per
  /// model), for a starting estimate that must not sit on the boundary.
  /// NaN entries are left as they are (the torque they give is the fault).
  virtual int project_parameters(ParameterVector& theta, double margin) const noexcept {
    (void)theta, (void)margin;
    return 0;
  }
  int project_parameters(ParameterVector& theta) const noexcept { return project_parameters(theta, 0.0); }

  /// A copy with its own scratch space (for another thread). Start-up only.
  virtual std::unique_ptr<ArmModel> clone() const = 0;
};

}  // namespace rrr
