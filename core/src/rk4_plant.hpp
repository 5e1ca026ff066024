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
