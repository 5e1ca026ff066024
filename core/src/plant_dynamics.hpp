#pragma once
// The plant's right-hand side y' = f(y, tau) for every plant option (private
// header), shared by the CVODE and RK4 plants:
//
//   rigid:     y = [q; qd],               qdd = M^-1 (tau - c - g - F - f(qd))
//   flexible:  y = [q; qd; theta; thetad] (Spong 1987, flexible_joints.hpp)
//              tau_s  = Kj (theta - q) + Dj (thetad - qd)
//              qdd     = M^-1 (tau_s - c - g - F)
//              thetadd = B^-1 (tau - tau_s - f(thetad))
//
// f is the plant's joint friction (joint_friction.hpp), on the coordinate v
// = qd (rigid) or thetad (flexible). With stick-slip friction every joint
// has a mode: slipping in direction +1 / -1 (f = b v + direction c, smooth
// while the mode lasts), or stuck (0: v = 0 and its acceleration 0; the
// friction is whatever torque holds it, within the breakaway level). The
// modes change only at events, which the integrator locates with
// root_functions() and hands to update_modes(); the right-hand side is
// smooth between them. Allocation-free after construction.
#include <algorithm>
#include <array>

#include "core/plant.hpp"

namespace rrr {

/// Up to 4 kMaxJoints entries (flexible joints), stored inline.
using StateVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, 4 * kMaxJoints, 1>;

/// dst = src without a call to memcpy (copy_joints).
inline void assign_joints(JointVector& dst, const JointVector& src) noexcept {
  dst.resize(src.size());
  copy_joints(dst.data(), src.data(), static_cast<int>(src.size()));
}

class PlantDynamics {
 public:
  PlantDynamics(const ArmModel& model, const PlantOptions& options);

  int dof() const noexcept { return n_; }
  int size() const noexcept { return flexible_ ? 4 * n_ : 2 * n_; }  ///< entries of y
  bool flexible() const noexcept { return flexible_; }
  bool stick_slip() const noexcept { return friction_.model == FrictionModel::kStickSlip; }
  const ArmModel& model() const noexcept { return *model_; }

  void pack(const PlantState& x, double* y) const noexcept;
  void unpack(const double* y, PlantState& x) const noexcept;

  /// The torque held over the current interval, N m.
  void set_torque(const JointVector& tau) noexcept { assign_joints(tau_, tau); }

  /// y' = f(y) with the current modes. False if it is not finite.
  bool derivative(const double* y, double* ydot) const noexcept { return derivative(y, tau_, ydot); }
  /// The same under another torque (telemetry).
  bool derivative(const double* y, const JointVector& tau, double* ydot) const noexcept;
  /// qdd = FD(q, qd, tau - f(qd)) of a rigid arm with no joint stuck (the
  /// right-hand side's second half, without y: RK4's rigid fast path).
  JointVector free_accelerations(const JointVector& q, const JointVector& qd, const JointVector& tau) const noexcept;
  /// qdd at x under tau, with the current modes.
  JointVector acceleration(const PlantState& x, const JointVector& tau) const noexcept {
    StateVector y(size()), ydot(size());
    pack(x, y.data());
    derivative(y.data(), tau, ydot.data());
    return ydot.segment(n_, n_);
  }

  /// The analytic Jacobian df/dy (column-major, leading dimension ld), where
  /// the model has analytic derivatives and the modes allow it (no stuck
  /// joint of a rigid arm); false otherwise (use difference_jacobian).
  bool analytic_jacobian(const double* y, double* J, int ld) const noexcept;
  /// df/dy by forward differences of derivative(), f0 = f(y): size() more
  /// evaluations; the kinematic rows (q' = qd, theta' = thetad) exact. For
  /// CVODE BDF where the model has no analytic derivatives (the PUMA).
  void difference_jacobian(const double* y, const double* f0, double* J, int ld) const noexcept;

  // --- stick-slip ---------------------------------------------------------
  /// Index in y of joint i's friction coordinate (qd_i or thetad_i).
  int velocity_index(int i) const noexcept { return (flexible_ ? 3 * n_ : n_) + i; }
  int mode(int i) const noexcept { return mode_[i]; }
  /// Sets the modes (n entries: +1, -1, 0) as a plant had them, to evaluate
  /// its right-hand side elsewhere (PlantAccelerations).
  void set_modes(const std::int8_t* modes) noexcept {
    for (int i = 0; i < n_; ++i) mode_[i] = modes[i];
  }
  /// g_i(y), one per joint: v_i while slipping (a zero is the joint coming to
  /// rest); while stuck the margin of the holding torque h to the nearer
  /// edge of [-s c-, s c+], min(s c+ - h, s c- + h) (a zero is breakaway);
  /// 1 for a joint that never sticks.
  void root_functions(const double* y, double* g) const noexcept;
  /// The direction each root is looked for in (CVodeSetRootDirection).
  void root_directions(int* dir) const noexcept;
  /// Sets the modes at a restart (tick start or event, time t) from y: a
  /// joint whose velocity root was found (`came_to_rest[i]`, may be null) or
  /// whose velocity is exactly zero is tried as stuck (its velocity set to
  /// zero in y); a stuck joint whose holding torque exceeds its breakaway
  /// level slips in the direction of that torque, and one exactly at the
  /// level breaks away if the holding torque is moving past it. Adds each
  /// stick and breakaway to `stats` (counts, and the log). Returns the number
  /// of joints whose mode changed.
  int update_modes(double* y, const int* came_to_rest, double t, StepStats& stats) noexcept;
  /// Modes from the velocities alone, at a (re)start from a given state:
  /// slipping in the direction of v, stuck where v = 0.
  void start_modes(const double* y) noexcept {
    for (int i = 0; i < n_; ++i) {
      const double v = y[velocity_index(i)];
      mode_[i] = v > 0 ? 1 : (v < 0 ? -1 : (never_sticks(i) ? 1 : 0));
    }
  }
  /// A joint without Coulomb friction either way never sticks: its friction
  /// b v is smooth, and a stuck joint with a zero breakaway level would have
  /// no root to leave by. It is always "slipping" (mode +1 or -1 by the sign of v).
  bool never_sticks(int i) const noexcept {
    return friction_.coulomb_positive[i] == 0.0 && friction_.coulomb_negative[i] == 0.0;
  }

 private:
  // The torque each stuck joint needs to stay stuck (0 for slipping joints), N m.
  void holding_torques(const double* y, JointVector& hold) const noexcept;
  // Rigid arm, some joints stuck: qdd of the free joints from the reduced
  // system M_FF qdd_F = r_F; qdd_S = 0. Also hold_S = r_S - M_SF qdd_F.
  void constrained_accelerations(const double* y, const JointVector& tau, JointVector& qdd,
                                 JointVector* hold) const noexcept;
  // qdd of a rigid arm at y under tau_in (q, qd: y's first two blocks).
  JointVector rigid_accelerations(const double* y, const JointVector& q, const JointVector& qd,
                                  const JointVector& tau_in) const noexcept;
  // f(v) on joint i with the current mode (0 when stuck: the constraint holds it).
  double friction_torque(int i, double v) const noexcept;
  bool any_stuck() const noexcept;
  // Margin of a stuck joint's holding torque h to its stick interval [-s c-, s c+].
  double stick_margin(int i, double h) const noexcept {
    return std::min(friction_.breakaway(i, 1) - h, friction_.breakaway(i, -1) + h);
  }
  void log_event(StepStats& stats, double t, int joint, FrictionEvent::Kind kind, int direction) const noexcept;

  std::unique_ptr<ArmModel> model_;
  int n_;
  bool flexible_;
  JointFriction friction_;  // resized to n
  FlexibleJoints joints_;
  JointVector tau_;
  std::array<int, kMaxJoints> mode_{};
};

}  // namespace rrr
