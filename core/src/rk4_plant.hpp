#pragma once
// Fixed-step classical Runge-Kutta 4 plant (private header), for any ArmModel
// and every plant option. With stick-slip friction it cannot locate an event
// inside a step: a joint is found at rest only at the step boundary after its
// velocity changed sign, and a breakaway only at a boundary. The error this
// costs is measured in test_plant_friction and bench_integrators.
#include "core/plant.hpp"
#include "plant_dynamics.hpp"

namespace rrr {

class Rk4Plant final : public Plant {
 public:
  Rk4Plant(const ArmModel& model, int substeps, double t0, const PlantState& x0, const PlantOptions& options)
      : dyn_(model, options), substeps_(substeps), t_(t0), x_(x0), y_(dyn_.size()) {
    dyn_.pack(x_, y_.data());
    dyn_.start_modes(y_.data());
  }

  void reset(double t0, const PlantState& x0) noexcept override {
    t_ = t0;
    x_ = x0;
    dyn_.pack(x_, y_.data());
    dyn_.start_modes(y_.data());
  }

  StepResult step_to(const JointVector& tau, double t_next) noexcept override {
    if (!dyn_.flexible() && !dyn_.stick_slip()) return step_rigid(tau, t_next);
    StepResult r;
    const double h = (t_next - t_) / substeps_;
    const int m = dyn_.size(), n = dyn_.dof();
    dyn_.set_torque(tau);
    // Events at the tick boundary (a new torque) count like those inside it.
    dyn_.update_modes(y_.data(), nullptr, t_, r.stats);
    StateVector k1(m), k2(m), k3(m), k4(m), yt(m);
    std::array<int, kMaxJoints> came_to_rest{};
    double t = t_;
    bool finite = true;
    for (int s = 0; s < substeps_ && finite; ++s) {
      finite = dyn_.derivative(y_.data(), k1.data());
      yt = y_ + 0.5 * h * k1;
      finite = dyn_.derivative(yt.data(), k2.data()) && finite;
      yt = y_ + 0.5 * h * k2;
      finite = dyn_.derivative(yt.data(), k3.data()) && finite;
      yt = y_ + h * k3;
      finite = dyn_.derivative(yt.data(), k4.data()) && finite;
      // In place: a failed step restores y_ from x_ below, so no copy of y is kept.
      y_ += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      finite = finite && y_.allFinite();
      if (!finite) break;
      t += h;
      if (dyn_.stick_slip()) {
        // Events only at step boundaries: a slipping joint whose velocity
        // changed sign over the step is taken to be at rest now.
        bool any = false;
        for (int i = 0; i < n; ++i) {
          const int mode = dyn_.mode(i);
          came_to_rest[i] = mode != 0 && y_[dyn_.velocity_index(i)] * mode <= 0.0;
          any = any || came_to_rest[i];
        }
        dyn_.update_modes(y_.data(), any ? came_to_rest.data() : nullptr, t, r.stats);
      }
    }
    r.stats.steps = substeps_;
    r.stats.rhs_evals = 4L * substeps_;
    r.stats.last_step = h;
    r.stats.reached = t;
    if (!finite) {
      // A non-finite state or derivative: reported, and the state stays at
      // the last good sample (as CVODE's failures leave it).
      r.ok = false;
      r.flag = kNonFiniteState;
      dyn_.pack(x_, y_.data());
      dyn_.start_modes(y_.data());
      return r;
    }
    t_ = t_next;
    dyn_.unpack(y_.data(), x_);
    return r;
  }

  // The rigid arm without stick-slip (no modes, no events): the same RK4 on
  // q and qd directly, the stages as JointVectors, with no y to pack and no
  // copies in and out of the right-hand side. Element by element the same
  // operations in the same order as the general path (k1 = [qd; a1], y + h/2
  // k1 = [q + h/2 qd; qd + h/2 a1], ...), so the same bits.
  StepResult step_rigid(const JointVector& tau, double t_next) noexcept {
    StepResult r;
    const double h = (t_next - t_) / substeps_;
    dyn_.set_torque(tau);
    JointVector q, qd;
    assign_joints(q, x_.q);
    assign_joints(qd, x_.qd);
    double t = t_;
    bool finite = true;
    for (int s = 0; s < substeps_ && finite; ++s) {
      const JointVector a1 = dyn_.free_accelerations(q, qd, tau);
      finite = qd.allFinite() && a1.allFinite();
      const JointVector q2 = q + 0.5 * h * qd, v2 = qd + 0.5 * h * a1;
      const JointVector a2 = dyn_.free_accelerations(q2, v2, tau);
      finite = v2.allFinite() && a2.allFinite() && finite;
      const JointVector q3 = q + 0.5 * h * v2, v3 = qd + 0.5 * h * a2;
      const JointVector a3 = dyn_.free_accelerations(q3, v3, tau);
      finite = v3.allFinite() && a3.allFinite() && finite;
      const JointVector q4 = q + h * v3, v4 = qd + h * a3;
      const JointVector a4 = dyn_.free_accelerations(q4, v4, tau);
      finite = v4.allFinite() && a4.allFinite() && finite;
      q += h / 6.0 * (qd + 2.0 * v2 + 2.0 * v3 + v4);
      qd += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
      finite = finite && q.allFinite() && qd.allFinite();
      if (finite) t += h;
    }
    r.stats.steps = substeps_;
    r.stats.rhs_evals = 4L * substeps_;
    r.stats.last_step = h;
    r.stats.reached = t;
    if (!finite) {  // the state stays at the last good sample, as in step_to
      r.ok = false;
      r.flag = kNonFiniteState;
      return r;
    }
    t_ = t_next;
    assign_joints(x_.q, q);
    assign_joints(x_.qd, qd);  // y_ is the general path's alone: not kept here
    return r;
  }

  const PlantState& state() const noexcept override { return x_; }
  double time() const noexcept override { return t_; }
  void set_state(const PlantState& x) noexcept override { reset(t_, x); }
  const ArmModel& model() const noexcept override { return dyn_.model(); }
  int friction_mode(int joint) const noexcept override { return dyn_.mode(joint); }
  JointVector acceleration(const PlantState& x, const JointVector& tau) const noexcept override {
    return dyn_.acceleration(x, tau);
  }

 private:
  PlantDynamics dyn_;
  int substeps_;
  double t_;
  PlantState x_;
  StateVector y_;
};

}  // namespace rrr
