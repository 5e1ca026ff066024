#include "core/robot_description.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/chain_arm_model.hpp"
#include "core/puma560.hpp"
#include "core/puma560_dynamics.hpp"
#include "core/rrr_arm_model.hpp"

namespace rrr {
namespace {

std::string num(double v) {
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

std::string joint_label(const RobotDescription& d, int i) {
  return "joint " + std::to_string(i + 1) + " (\"" + d.joints[i].name + "\")";
}

// The first problem of body i's inertial parameters, or nothing.
std::optional<std::string> body_problem(const DhLinkInertia& b) {
  if (!(std::isfinite(b.m) && b.m >= 0)) return "mass must be finite and >= 0 (got " + num(b.m) + " kg)";
  if (!b.r.allFinite()) return std::string("centre of mass must be finite");
  if (!b.I.allFinite()) return std::string("inertia must be finite");
  const double scale = std::max(1.0, b.I.cwiseAbs().maxCoeff());
  if ((b.I - b.I.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) return std::string("inertia is not symmetric");
  // Principal moments: I = Q diag(l) Q^T with l >= 0 and l_a <= l_b + l_c
  // (a rigid body's triangle inequality), to a rounding tolerance.
  const Eigen::SelfAdjointEigenSolver<Matrix3> eig(0.5 * (b.I + b.I.transpose()));
  const Vector3 l = eig.eigenvalues();
  // Relative to the trace: CAD exports round their inertias.
  const double tol = 1e-9 * std::max(b.I.trace(), 1e-300);
  if (l.minCoeff() < -tol) {
    return "inertia about the centre of mass is not positive semi-definite (principal moments " + num(l[0]) + ", " +
           num(l[1]) + ", " + num(l[2]) + " kg m^2)";
  }
  // A massless body's inertia may be a lumped figure rather than a rigid
  // body's (the PUMA's link 1: Armstrong gives Izz = 0.35 kg m^2 alone), so
  // the triangle inequality is asked of bodies with mass.
  for (int a = 0; b.m > 0 && a < 3; ++a) {
    if (l[a] > l[(a + 1) % 3] + l[(a + 2) % 3] + tol) {
      return "inertia is not physical: principal moment " + num(l[a]) + " kg m^2 exceeds the sum of the other two";
    }
  }
  if (!(std::isfinite(b.Jm) && b.Jm >= 0)) return "motor inertia Jm must be finite and >= 0 (got " + num(b.Jm) + ")";
  if (!(std::isfinite(b.G) && b.G != 0)) return "gear ratio G must be finite and non-zero (got " + num(b.G) + ")";
  if (!(std::isfinite(b.B) && b.B >= 0)) return "viscous friction B must be finite and >= 0 (got " + num(b.B) + ")";
  return std::nullopt;
}

template <int N>
std::unique_ptr<ArmModel> make_chain(const RobotDescription& d) {
  ChainModel<N> m;
  for (int i = 0; i < N; ++i) {
    m.joints[i] = d.joints[i].placement;
    m.bodies[i] = d.bodies[i];
  }
  m.gravity = d.gravity;
  m.motor_inertia = d.motor_inertia;
  return std::make_unique<ChainArmModel<N>>(m, d.name, d.tool);
}

}  // namespace

std::optional<std::string> validate(const RobotDescription& d) {
  const int n = d.dof();
  if (n < 1 || n > kMaxJoints) {
    return "robot \"" + d.name + "\": " + std::to_string(n) + " joints; an arm has 1.." + std::to_string(kMaxJoints);
  }
  if (static_cast<int>(d.bodies.size()) != n) {
    return "robot \"" + d.name + "\": " + std::to_string(d.bodies.size()) + " bodies for " + std::to_string(n) +
           " joints (one body per joint)";
  }
  if (!d.gravity.allFinite()) return std::string("gravity must be finite");
  if (!d.tool.allFinite()) return std::string("the tool transform must be finite");
  {
    const Matrix3 R = d.tool.topLeftCorner<3, 3>();
    if ((R.transpose() * R - Matrix3::Identity()).cwiseAbs().maxCoeff() > 1e-9 || R.determinant() < 0 ||
        d.tool.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) {
      return std::string("the tool transform is not a rigid transform (proper rotation, last row 0 0 0 1)");
    }
  }
  for (int i = 0; i < n; ++i) {
    const JointDescription& j = d.joints[i];
    const JointPlacement& x = j.placement;
    if (!x.E.allFinite() || !x.p.allFinite()) return joint_label(d, i) + ": placement must be finite";
    if ((x.E.transpose() * x.E - Matrix3::Identity()).cwiseAbs().maxCoeff() > 1e-9 || x.E.determinant() < 0) {
      return joint_label(d, i) + ": placement rotation is not a proper rotation (orthonormal, det +1)";
    }
    if (std::isnan(j.q_min) || std::isnan(j.q_max) || !(j.q_min < j.q_max)) {
      return joint_label(d, i) + ": position limits need q_min < q_max (got " + num(j.q_min) + ", " + num(j.q_max) +
             " rad)";
    }
    if (!(j.qd_max > 0)) return joint_label(d, i) + ": velocity limit must be > 0 (got " + num(j.qd_max) + " rad/s)";
    if (!(j.tau_max > 0)) return joint_label(d, i) + ": effort limit must be > 0 (got " + num(j.tau_max) + " N m)";
    if (auto err = body_problem(d.bodies[i])) return "the body moved by " + joint_label(d, i) + ": " + *err;
  }
  if (d.rrr_closed_form) {
    if (n != 3) return std::string("the RRR closed form has 3 joints");
    if (auto err = validate(*d.rrr_closed_form)) return "rrr parameters: " + *err;
  }
  return std::nullopt;
}

std::unique_ptr<ArmModel> make_arm_model(const RobotDescription& d) {
  if (auto err = validate(d)) throw std::invalid_argument(*err);
  std::unique_ptr<ArmModel> arm;
  if (d.rrr_closed_form) {
    arm = std::make_unique<RrrArmModel>(*d.rrr_closed_form);
  } else {
    switch (d.dof()) {
      case 1: arm = make_chain<1>(d); break;
      case 2: arm = make_chain<2>(d); break;
      case 3: arm = make_chain<3>(d); break;
      case 4: arm = make_chain<4>(d); break;
      case 5: arm = make_chain<5>(d); break;
      case 6: arm = make_chain<6>(d); break;
      case 7: arm = make_chain<7>(d); break;
      default: throw std::invalid_argument("unreachable joint count");  // validate() bounds it
    }
  }
  // A joint that moves no inertia leaves M singular: forward dynamics would
  // divide by zero. Checked at q = 0 (M is PD everywhere for a proper arm).
  const JointMatrix M = arm->mass_matrix(JointVector::Zero(d.dof()));
  const Eigen::LLT<JointMatrix> llt(M);
  if (llt.info() != Eigen::Success || !M.allFinite()) {
    int weakest = 0;
    for (int i = 1; i < d.dof(); ++i) {
      if (M(i, i) < M(weakest, weakest)) weakest = i;
    }
    throw std::invalid_argument("robot \"" + d.name + "\": the mass matrix is not positive definite at q = 0 (" +
                                joint_label(d, weakest) + " has M_ii = " + num(M(weakest, weakest)) +
                                " kg m^2: does it move any inertia?)");
  }
  return arm;
}

RobotDescription dh_description(const std::string& name, const std::vector<DhLink>& links,
                                const std::vector<DhLinkInertia>& bodies) {
  RobotDescription d;
  d.name = name;
  for (std::size_t i = 0; i < links.size(); ++i) {
    JointDescription j;
    j.name = "joint" + std::to_string(i + 1);
    j.placement = placement_from_modified_dh(links[i]);
    d.joints.push_back(j);
  }
  d.bodies = bodies;
  return d;
}

RobotDescription rrr_description(const RrrParameters& p) {
  RobotDescription d;
  d.name = "rrr";
  d.rrr_closed_form = p;
  d.gravity = Vector3(0, -p.g, 0);
  d.motor_inertia = false;
  const double q_lim[3] = {3.2, 3.2, 6.3}, qd_lim[3] = {15.0, 15.0, 30.0}, tau_lim[3] = {20.0, 10.0, 2.0};
  const char* names[3] = {"shoulder", "elbow", "tool_roll"};
  for (int i = 0; i < 3; ++i) {
    JointDescription j;
    j.name = names[i];
    j.q_min = -q_lim[i];
    j.q_max = q_lim[i];
    j.qd_max = qd_lim[i];
    j.tau_max = tau_lim[i];
    d.joints.push_back(j);
    DhLinkInertia b;  // placeholders: the closed form carries the dynamics
    b.m = 0.0;
    d.bodies.push_back(b);
  }
  return d;
}

RobotDescription puma560_description(bool motor_inertia) {
  const Puma560Model m = puma560_model(motor_inertia);
  const auto q_lim = puma560_joint_limits();
  const auto tau_lim = puma560_torque_limits();
  RobotDescription d;
  d.name = "puma560";
  for (int i = 0; i < 6; ++i) {
    JointDescription j;
    j.name = "joint" + std::to_string(i + 1);
    j.placement = m.joints[i];
    j.q_min = q_lim[0][i];
    j.q_max = q_lim[1][i];
    j.qd_max = 10.0;  // a safety envelope, not a manufacturer figure
    j.tau_max = tau_lim[i];
    d.joints.push_back(j);
    d.bodies.push_back(m.bodies[i]);  // the published table as is (validate() asks no triangle of massless link 1)
  }
  d.gravity = m.gravity;
  d.motor_inertia = motor_inertia;
  return d;
}

}  // namespace rrr
