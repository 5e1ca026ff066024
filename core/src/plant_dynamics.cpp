#include "plant_dynamics.hpp"

#include <Eigen/Cholesky>
#include <cmath>

namespace rrr {
namespace {

using Map = Eigen::Map<const JointVector>;

int sign_of(double x) noexcept { return x > 0 ? 1 : (x < 0 ? -1 : 0); }

}  // namespace

PlantDynamics::PlantDynamics(const ArmModel& model, const PlantOptions& o)
    : model_(model.clone()),
      n_(model.dof()),
      flexible_(o.flexible),
      friction_(o.friction.resized(model.dof())),
      joints_(o.joints),
      tau_(JointVector::Zero(model.dof())) {}

void PlantDynamics::pack(const PlantState& x, double* y) const noexcept {
  for (int i = 0; i < n_; ++i) {
    y[i] = x.q[i];
    y[n_ + i] = x.qd[i];
    if (flexible_) {
      y[2 * n_ + i] = x.theta[i];
      y[3 * n_ + i] = x.thetad[i];
    }
  }
}

void PlantDynamics::unpack(const double* y, PlantState& x) const noexcept {
  x.q.resize(n_);
  x.qd.resize(n_);
  copy_joints(x.q.data(), y, n_);
  copy_joints(x.qd.data(), y + n_, n_);
  if (flexible_) {
    x.theta.resize(n_);
    x.thetad.resize(n_);
    copy_joints(x.theta.data(), y + 2 * n_, n_);
    copy_joints(x.thetad.data(), y + 3 * n_, n_);
  }
}

bool PlantDynamics::any_stuck() const noexcept {
  if (!stick_slip()) return false;
  for (int i = 0; i < n_; ++i)
    if (mode_[i] == 0) return true;
  return false;
}

double PlantDynamics::friction_torque(int i, double v) const noexcept {
  switch (friction_.model) {
    case FrictionModel::kNone: return 0.0;
    case FrictionModel::kSmooth: return friction_.smooth_torque(i, v);
    case FrictionModel::kStickSlip: return mode_[i] == 0 ? 0.0 : friction_.sliding_torque(i, v, mode_[i]);
  }
  return 0.0;
}

void PlantDynamics::constrained_accelerations(const double* y, const JointVector& tau, JointVector& qdd,
                                              JointVector* hold) const noexcept {
  const JointVector q = Map(y, n_), qd = Map(y + n_, n_);
  // r = tau - (c + g + F) - f_slipping: what M qdd plus the holding torques must equal.
  JointVector r = tau - model_->inverse_dynamics(q, qd, JointVector::Zero(n_));
  for (int i = 0; i < n_; ++i) r[i] -= friction_torque(i, qd[i]);
  const JointMatrix M = model_->mass_matrix(q);
  std::array<int, kMaxJoints> free_idx{};
  int k = 0;
  for (int i = 0; i < n_; ++i)
    if (mode_[i] != 0) free_idx[k++] = i;
  qdd.setZero(n_);
  if (k > 0) {
    JointMatrix Mff(k, k);
    JointVector rf(k);
    for (int a = 0; a < k; ++a) {
      rf[a] = r[free_idx[a]];
      for (int b = 0; b < k; ++b) Mff(a, b) = M(free_idx[a], free_idx[b]);
    }
    const JointVector af = Eigen::LLT<JointMatrix>(Mff).solve(rf);
    for (int a = 0; a < k; ++a) qdd[free_idx[a]] = af[a];
  }
  if (hold) {
    // hold_S = r_S - M_S. qdd (qdd_S = 0, so only the free columns count).
    const JointVector h = r - M * qdd;
    hold->setZero(n_);
    for (int i = 0; i < n_; ++i)
      if (mode_[i] == 0) (*hold)[i] = h[i];
  }
}

JointVector PlantDynamics::rigid_accelerations(const double* y, const JointVector& q, const JointVector& qd,
                                               const JointVector& tau_in) const noexcept {
  if (any_stuck()) {
    JointVector qdd;
    constrained_accelerations(y, tau_in, qdd, nullptr);
    return qdd;
  }
  return free_accelerations(q, qd, tau_in);
}

JointVector PlantDynamics::free_accelerations(const JointVector& q, const JointVector& qd,
                                              const JointVector& tau_in) const noexcept {
  if (friction_.active()) {
    JointVector tau(n_);
    for (int i = 0; i < n_; ++i) tau[i] = tau_in[i] - friction_torque(i, qd[i]);
    return model_->forward_dynamics(q, qd, tau);
  }
  return model_->forward_dynamics(q, qd, tau_in);  // returned in place, not copied
}

bool PlantDynamics::derivative(const double* y, const JointVector& tau_in, double* ydot) const noexcept {
  const int n = n_;
  JointVector q(n), qd(n);
  copy_joints(q.data(), y, n);
  copy_joints(qd.data(), y + n, n);
  if (!flexible_) {
    const JointVector qdd = rigid_accelerations(y, q, qd, tau_in);
    copy_joints(ydot, qd.data(), n);
    copy_joints(ydot + n, qdd.data(), n);
    return qd.allFinite() && qdd.allFinite();
  }
  const JointVector theta = Map(y + 2 * n, n), thetad = Map(y + 3 * n, n);
  // tau_s = Kj (theta - q) + Dj (thetad - qd): the spring-damper torque on the link.
  const JointVector tau_s =
      joints_.stiffness.cwiseProduct(theta - q) + joints_.damping.cwiseProduct(thetad - qd);
  const JointVector qdd = model_->forward_dynamics(q, qd, tau_s);
  bool finite = qd.allFinite() && qdd.allFinite();
  for (int i = 0; i < n; ++i) {
    ydot[i] = qd[i];
    ydot[n + i] = qdd[i];
    ydot[2 * n + i] = thetad[i];
    const bool stuck = stick_slip() && mode_[i] == 0;
    // B thetadd = tau - tau_s - f(thetad)
    ydot[3 * n + i] = stuck ? 0.0 : (tau_in[i] - tau_s[i] - friction_torque(i, thetad[i])) / joints_.motor_inertia[i];
    finite = finite && std::isfinite(ydot[3 * n + i]);
  }
  return finite;
}

bool PlantDynamics::analytic_jacobian(const double* y, double* J, int ld) const noexcept {
  if (!model_->has_analytic_derivatives()) return false;
  if (!flexible_ && any_stuck()) return false;
  const int n = n_, m = size();
  auto at = [&](int i, int j) -> double& { return J[i + j * ld]; };
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) at(i, j) = 0.0;
  const JointVector q = Map(y, n), qd = Map(y + n, n);
  JointMatrix dq, dqd;
  if (!flexible_) {
    // qdd = FD(q, qd, tau - f(qd)): d/dqd gains -M^-1 diag(f'(qd)).
    JointVector tau = tau_;
    JointVector slope = JointVector::Zero(n);
    for (int i = 0; i < n; ++i) {
      tau[i] -= friction_torque(i, qd[i]);
      if (friction_.model == FrictionModel::kSmooth) slope[i] = friction_.smooth_slope(i, qd[i]);
      if (friction_.model == FrictionModel::kStickSlip) slope[i] = friction_.viscous[i];
    }
    model_->forward_dynamics_derivatives(q, qd, tau, dq, dqd);
    if (friction_.active()) {
      const JointMatrix Minv = model_->mass_matrix(q).llt().solve(JointMatrix::Identity(n, n));
      dqd -= Minv * slope.asDiagonal();
    }
    for (int i = 0; i < n; ++i) {
      at(i, n + i) = 1.0;
      for (int j = 0; j < n; ++j) {
        at(n + i, j) = dq(i, j);
        at(n + i, n + j) = dqd(i, j);
      }
    }
    return true;
  }
  const JointVector theta = Map(y + 2 * n, n), thetad = Map(y + 3 * n, n);
  const JointVector tau_s =
      joints_.stiffness.cwiseProduct(theta - q) + joints_.damping.cwiseProduct(thetad - qd);
  model_->forward_dynamics_derivatives(q, qd, tau_s, dq, dqd);
  const JointMatrix Minv = model_->mass_matrix(q).llt().solve(JointMatrix::Identity(n, n));
  // qdd = FD(q, qd, tau_s(q, qd, theta, thetad)): the chain rule through
  // dtau_s/dq = -Kj, dtau_s/dqd = -Dj, dtau_s/dtheta = Kj, dtau_s/dthetad = Dj.
  const JointMatrix MK = Minv * joints_.stiffness.asDiagonal(), MD = Minv * joints_.damping.asDiagonal();
  for (int i = 0; i < n; ++i) {
    at(i, n + i) = 1.0;
    at(2 * n + i, 3 * n + i) = 1.0;
    for (int j = 0; j < n; ++j) {
      at(n + i, j) = dq(i, j) - MK(i, j);
      at(n + i, n + j) = dqd(i, j) - MD(i, j);
      at(n + i, 2 * n + j) = MK(i, j);
      at(n + i, 3 * n + j) = MD(i, j);
    }
    if (stick_slip() && mode_[i] == 0) continue;  // a stuck motor's thetadd is 0
    const double B = joints_.motor_inertia[i], K = joints_.stiffness[i], D = joints_.damping[i];
    double slope = 0.0;
    if (friction_.model == FrictionModel::kSmooth) slope = friction_.smooth_slope(i, thetad[i]);
    if (friction_.model == FrictionModel::kStickSlip) slope = friction_.viscous[i];
    at(3 * n + i, i) = K / B;
    at(3 * n + i, n + i) = D / B;
    at(3 * n + i, 2 * n + i) = -K / B;
    at(3 * n + i, 3 * n + i) = -(D + slope) / B;
  }
  return true;
}

void PlantDynamics::difference_jacobian(const double* y, const double* f0, double* J, int ld) const noexcept {
  const int n = n_, m = size();
  StateVector yp = Eigen::Map<const StateVector>(y, m), fp(m);
  constexpr double kSqrtEps = 1.4901161193847656e-08;
  for (int j = 0; j < m; ++j) {
    const double h = kSqrtEps * std::max(std::abs(y[j]), 1.0);
    yp[j] = y[j] + h;
    derivative(yp.data(), fp.data());
    yp[j] = y[j];
    for (int i = 0; i < m; ++i) J[i + j * ld] = (fp[i] - f0[i]) / h;
  }
  // The kinematic rows q' = qd (and theta' = thetad) are exact.
  const int blocks = flexible_ ? 2 : 1;
  for (int b = 0; b < blocks; ++b) {
    const int r0 = 2 * b * n;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < m; ++j) J[r0 + i + j * ld] = (j == r0 + n + i) ? 1.0 : 0.0;
  }
}

void PlantDynamics::holding_torques(const double* y, JointVector& hold) const noexcept {
  if (!flexible_) {
    JointVector qdd;
    constrained_accelerations(y, tau_, qdd, &hold);
    return;
  }
  const int n = n_;
  hold.setZero(n);
  for (int i = 0; i < n; ++i) {
    if (mode_[i] != 0) continue;
    // A stuck motor (thetad = 0): B 0 = tau - Kj (theta - q) - Dj (0 - qd) - hold.
    hold[i] = tau_[i] - joints_.stiffness[i] * (y[2 * n + i] - y[i]) + joints_.damping[i] * y[n + i];
  }
}

void PlantDynamics::root_functions(const double* y, double* g) const noexcept {
  JointVector hold;
  bool have_hold = false;
  for (int i = 0; i < n_; ++i) {
    if (never_sticks(i)) {
      g[i] = 1.0;
      continue;
    }
    if (mode_[i] != 0) {
      g[i] = y[velocity_index(i)];
      continue;
    }
    if (!have_hold) {
      holding_torques(y, hold);
      have_hold = true;
    }
    g[i] = stick_margin(i, hold[i]);
  }
}

void PlantDynamics::root_directions(int* dir) const noexcept {
  // Slipping in +1: look for v falling through 0; in -1: rising; stuck: the
  // margin to breakaway falling through 0.
  for (int i = 0; i < n_; ++i) dir[i] = mode_[i] == 0 ? -1 : -mode_[i];
}

void PlantDynamics::log_event(StepStats& stats, double t, int joint, FrictionEvent::Kind kind,
                              int direction) const noexcept {
  if (kind == FrictionEvent::kStick) {
    ++stats.sticks;
  } else {
    ++stats.breakaways;
  }
  ++stats.events;
  if (stats.logged < StepStats::kEventLog) stats.event_log[stats.logged++] = FrictionEvent{t, joint, kind, direction};
}

int PlantDynamics::update_modes(double* y, const int* came_to_rest, double t, StepStats& stats) noexcept {
  if (!stick_slip()) return 0;
  const std::array<int, kMaxJoints> before = mode_;
  for (int i = 0; i < n_; ++i) {
    double& v = y[velocity_index(i)];
    if (never_sticks(i)) {
      mode_[i] = v < 0 ? -1 : 1;
      continue;
    }
    const bool rest_found = came_to_rest && came_to_rest[i] && mode_[i] != 0;
    if (rest_found || v == 0.0 || mode_[i] == 0) {
      v = 0.0;
      mode_[i] = 0;
    } else {
      mode_[i] = sign_of(v);
    }
    // A slipping joint that came to rest, or whose velocity passed through
    // zero between two looks (RK4's step boundary), stuck there.
    if (before[i] != 0 && mode_[i] != before[i]) log_event(stats, t, i, FrictionEvent::kStick, before[i]);
    if (before[i] != 0 && mode_[i] == -before[i]) log_event(stats, t, i, FrictionEvent::kBreakaway, mode_[i]);
  }
  // Release, one at a time, the stuck joint that most exceeds its breakaway
  // level (releasing one changes the others' holding torques). A joint
  // exactly at its level (a zero level with no holding torque, say) is
  // released if a short look ahead, y + delta y', takes the holding torque past it.
  JointVector hold, hold_ahead;
  bool have_ahead = false;
  for (int round = 0; round < n_; ++round) {
    holding_torques(y, hold);
    int worst = -1;
    double worst_excess = 0.0;
    int worst_dir = 0;
    for (int i = 0; i < n_; ++i) {
      if (mode_[i] != 0) continue;
      double excess = -stick_margin(i, hold[i]);
      double h = hold[i];
      if (excess == 0.0) {
        if (!have_ahead) {
          StateVector ydot(size()), ya(size());
          derivative(y, ydot.data());
          constexpr double kLookAhead = 1e-9;  // s; the sign of dh/dt is all that counts
          ya = Eigen::Map<const StateVector>(y, size()) + kLookAhead * ydot;
          holding_torques(ya.data(), hold_ahead);
          have_ahead = true;
        }
        h = hold_ahead[i];
        excess = -stick_margin(i, h);
      }
      if (excess > worst_excess) {
        worst_excess = excess;
        worst = i;
        worst_dir = h > 0 ? 1 : -1;
      }
    }
    if (worst < 0) break;
    mode_[worst] = worst_dir;
    have_ahead = false;
    log_event(stats, t, worst, FrictionEvent::kBreakaway, worst_dir);
  }
  int changed = 0;
  for (int i = 0; i < n_; ++i) changed += mode_[i] != before[i];
  return changed;
}

}  // namespace rrr
