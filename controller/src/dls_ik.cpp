#include "controller/dls_ik.hpp"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace rrr {
namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;

// A joint within this of a limit counts as at it, rad (clamping puts it exactly there).
constexpr double kAtLimit = 1e-12;

// dq = J^T (J J^T + lambda^2 I)^-1 e by the SVD J = U S V^T:
//   dq = sum_i sigma_i / (sigma_i^2 + lambda^2) v_i (u_i . e),
// lambda^2 = min(lambda_max^2 (1 - (sigma_min / epsilon)^2), |e|^2) below epsilon, else 0.
Eigen::VectorXd dls_step(const Eigen::MatrixXd& J, const Vector6& e, const DlsIkSettings& s) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& sigma = svd.singularValues();  // min(6, n), descending
  const double sigma_min = sigma.size() < 6 ? 0.0 : sigma[sigma.size() - 1];
  const double ratio = sigma_min / s.singular_region;
  const double lambda2 =
      sigma_min < s.singular_region ? std::min(s.damping * s.damping * (1.0 - ratio * ratio), e.squaredNorm()) : 0.0;
  Eigen::VectorXd dq = Eigen::VectorXd::Zero(J.cols());
  for (Eigen::Index i = 0; i < sigma.size(); ++i) {
    const double d = sigma[i] * sigma[i] + lambda2;
    if (d <= 0.0) continue;  // sigma_i = 0 with no damping cannot happen (sigma_min >= epsilon then); guard anyway
    dq += (sigma[i] / d) * svd.matrixU().col(i).dot(e) * svd.matrixV().col(i);
  }
  return dq;
}

}  // namespace

Vector3 orientation_error(const Matrix3& R_target, const Matrix3& R) {
  // Quaternion (w, v) of R* R^T, w >= 0: theta u = 2 atan2(|v|, w) v / |v|
  // (-> 2 v as |v| -> 0, without dividing by it).
  Eigen::Quaterniond dq(R_target * R.transpose());
  if (dq.w() < 0) dq.coeffs() = -dq.coeffs();
  const Vector3 v = dq.vec();
  const double n = v.norm();
  if (n < 1e-12) return 2.0 * v;  // 2 atan2(n, w) / n = 2 / w (1 + O(n^2)), w = 1 - O(n^2)
  return (2.0 * std::atan2(n, dq.w()) / n) * v;
}

DlsIkResult dls_inverse_kinematics(const ArmModel& arm, const Transform& target, const JointVector& q_seed,
                                   const JointVector& q_min, const JointVector& q_max, const DlsIkSettings& s) {
  const int n = arm.dof();
  if (q_seed.size() != n || q_min.size() != n || q_max.size() != n) {
    throw std::invalid_argument("dls_inverse_kinematics: the seed and the limits need " + std::to_string(n) +
                                " joints");
  }
  for (int i = 0; i < n; ++i) {
    if (!(q_min[i] <= q_max[i])) {
      throw std::invalid_argument("dls_inverse_kinematics: joint " + std::to_string(i + 1) +
                                  " has q_min > q_max or a NaN limit");
    }
  }
  const Vector3 p_target = translation_of(target);
  const Matrix3 R_target = rotation_of(target);
  const auto clamp = [&](JointVector& q) {
    for (int i = 0; i < n; ++i) q[i] = std::clamp(q[i], q_min[i], q_max[i]);
  };
  const auto residual = [&](const JointVector& q) {
    const TipPose t = arm.tip_pose(q);
    Vector6 e;
    e.head<3>() = p_target - t.position;
    e.tail<3>() = orientation_error(R_target, t.orientation.toRotationMatrix());
    return e;
  };
  const auto reached = [&](const Vector6& e) {
    return e.head<3>().norm() < s.tolerance_position && e.tail<3>().norm() < s.tolerance_orientation;
  };

  DlsIkResult out;
  JointVector q = q_seed;
  clamp(q);
  Vector6 e = residual(q);
  bool stalled = false;
  ToolJacobian J;
  while (!reached(e) && out.iterations < s.max_iterations) {
    arm.tool_jacobian(q, J);
    Eigen::MatrixXd Jl = J;
    // Lock each joint at a limit whose step points outward, and solve again
    // without it (at most n passes: each locks one more).
    std::vector<bool> locked(n, false);
    Eigen::VectorXd dq = dls_step(Jl, e, s);
    for (int pass = 0; pass < n; ++pass) {
      bool changed = false;
      for (int i = 0; i < n; ++i) {
        if (locked[i]) continue;
        if ((q[i] <= q_min[i] && dq[i] < 0) || (q[i] >= q_max[i] && dq[i] > 0)) {
          locked[i] = true;
          Jl.col(i).setZero();
          changed = true;
        }
      }
      if (!changed) break;
      dq = dls_step(Jl, e, s);
    }
    for (int i = 0; i < n; ++i) {
      if (locked[i]) dq[i] = 0.0;
    }
    const double largest = dq.cwiseAbs().maxCoeff();
    if (largest > s.max_step) dq *= s.max_step / largest;
    // Halve the step until |e|^2 decreases (the DLS step is a descent
    // direction of |e|^2 / 2 for small steps; clamping may spoil a long one).
    const double cost = e.squaredNorm();
    bool accepted = false;
    for (int k = 0; k < 30 && !accepted; ++k, dq *= 0.5) {
      JointVector q_try = q + JointVector(dq);
      clamp(q_try);
      const Vector6 e_try = residual(q_try);
      if (e_try.squaredNorm() < cost) {
        q = q_try;
        e = e_try;
        accepted = true;
      }
    }
    ++out.iterations;
    if (!accepted) {
      stalled = true;
      break;
    }
  }

  out.q = q;
  out.position_error = e.head<3>().norm();
  out.orientation_error = e.tail<3>().norm();
  out.converged = reached(e);
  for (int i = 0; i < n; ++i) {
    if (q[i] - q_min[i] < kAtLimit || q_max[i] - q[i] < kAtLimit) out.joints_at_limit.push_back(i);
  }
  if (!out.converged) {
    std::ostringstream os;
    os << "unreachable or singular: the tool is still " << out.position_error << " m and " << out.orientation_error
       << " rad from the target after " << out.iterations << " iterations ("
       << (stalled ? "no step decreases the error" : "the iteration limit") << "; tolerances "
       << s.tolerance_position << " m, " << s.tolerance_orientation << " rad)";
    if (out.joints_at_limit.empty()) {
      os << "; no joint at a limit";
    } else {
      os << "; at a limit:";
      for (int i : out.joints_at_limit) {
        const bool low = q[i] - q_min[i] < kAtLimit;
        os << " joint " << i + 1 << " (" << (low ? "q_min " : "q_max ") << (low ? q_min[i] : q_max[i]) << " rad)";
      }
    }
    out.error = os.str();
  }
  return out;
}

}  // namespace rrr
