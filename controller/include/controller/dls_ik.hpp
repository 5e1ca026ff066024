#pragma once
/// \file dls_ik.hpp
/// Inverse kinematics of the tool pose for any arm (ArmModel), for arms with
/// no closed form: damped least squares (Wampler 1986, "Manipulator inverse
/// kinematic solutions based on vector formulations and damped least-squares
/// methods"; Nakamura and Hanafusa 1986, "singularity-robust inverse"). Each
/// iteration, with J the tool's geometric Jacobian (ArmModel::tool_jacobian,
/// 6 x n, [v; w] in {0}) and the pose error
///   e = [p* - p;  theta u],   theta u the axis-angle of R* R^T (in {0}),
/// steps
///   dq = J^T (J J^T + lambda^2 I)^-1 e = sum_i sigma_i / (sigma_i^2 + lambda^2) v_i u_i^T e
/// (J = U S V^T). The damping is variable (Nakamura-Hanafusa's idea, on the
/// smallest singular value as Maciejewski and Klein 1988 do):
///   lambda^2 = min(lambda_max^2 (1 - (sigma_min / epsilon)^2), |e|^2)  if sigma_min < epsilon, else 0,
/// so that far from a singularity the step is Gauss-Newton (quadratic
/// convergence) and near one it stays bounded. The cap |e|^2 (Sugihara 2011,
/// "Solvability-unconcerned inverse kinematics by the Levenberg-Marquardt
/// method") lets the damping fade as the error does, so a solution near a
/// singularity is still reached quickly, while an unreachable target (|e|
/// stays large) keeps it. An arm of fewer than 6
/// joints (sigma_min of the 6-dimensional task taken as 0) is always damped.
/// Position (m) and orientation (rad) are weighed 1 m per rad.
///
/// Joint limits: after each step q is clamped into [q_min, q_max]; a joint
/// sitting at a limit whose step points outward is locked (its column of J
/// dropped) and the step recomputed, so the others do what they can. The
/// step is scaled so that no joint moves more than max_step, and halved
/// (up to 30 times) until |e|^2 decreases; when it cannot decrease, or after
/// max_iterations, the solve fails with what is left.
///
/// Start-up only: allocates (SVD, strings). Runs when a configuration is
/// read, not per tick.

#include <string>
#include <vector>

#include "core/arm_model.hpp"
#include "core/transform.hpp"

namespace rrr {

struct DlsIkSettings {
  /// lambda_max: the damping at a singularity, m (= m per rad of orientation
  /// error). Larger: steadier near singularities, slower there.
  double damping = 0.05;
  /// epsilon: below this smallest singular value of J (m/rad) damping
  /// starts; above it the step is undamped.
  double singular_region = 0.05;
  double tolerance_position = 1e-10;     ///< |p* - p| below this, m
  double tolerance_orientation = 1e-10;  ///< |theta u| below this, rad
  int max_iterations = 500;              ///< steps before giving up
  double max_step = 0.3;                 ///< largest |dq_i| per step, rad
};

struct DlsIkResult {
  bool converged = false;
  /// The last iterate: the solution when converged; always within [q_min, q_max].
  JointVector q;
  double position_error = 0.0;     ///< |p* - p| at q, m
  double orientation_error = 0.0;  ///< angle of R* R^T at q, rad
  int iterations = 0;              ///< steps taken
  /// 0-based joints at a limit at q (|q_i - limit| < 1e-12 rad).
  std::vector<int> joints_at_limit;
  /// Empty when converged; else "unreachable or singular" with the errors
  /// left, the iterations, and each joint at a limit (1-based, with the limit).
  std::string error;
};

/// The axis-angle theta u (rad, in the frame R and R_target are given in) of
/// R_target R^T: the rotation that takes R to R_target.
Vector3 orientation_error(const Matrix3& R_target, const Matrix3& R);

/// The joints (rad) that put the tool of `arm` at `target` (^0 T_tool, m),
/// starting from `q_seed` (clamped into the limits first), each q_i kept in
/// [q_min_i, q_max_i] (rad; infinite for none). Never throws for an
/// unreachable target: see DlsIkResult::error. Throws std::invalid_argument
/// if the sizes disagree with arm.dof() or a limit is NaN or q_min > q_max.
DlsIkResult dls_inverse_kinematics(const ArmModel& arm, const Transform& target, const JointVector& q_seed,
                                   const JointVector& q_min, const JointVector& q_max,
                                   const DlsIkSettings& settings = DlsIkSettings{});

}  // namespace rrr
