#include "core/plant.hpp"

#include <cvode/cvode.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "cvode_plant.hpp"
#include "core/rrr_arm_model.hpp"
#include "rk4_plant.hpp"

namespace rrr {

std::optional<IntegratorMethod> parse_integrator_method(const std::string& name) {
  if (name == "cvode-adams") return IntegratorMethod::kCvodeAdams;
  if (name == "cvode-bdf") return IntegratorMethod::kCvodeBdf;
  if (name == "rk4") return IntegratorMethod::kRk4;
  return std::nullopt;
}

const char* integrator_method_name(IntegratorMethod m) noexcept {
  switch (m) {
    case IntegratorMethod::kCvodeAdams: return "cvode-adams";
    case IntegratorMethod::kCvodeBdf: return "cvode-bdf";
    case IntegratorMethod::kRk4: return "rk4";
  }
  return "?";
}

std::optional<std::string> validate(const IntegratorSettings& s) {
  std::ostringstream os;
  if (!(std::isfinite(s.rtol) && s.rtol > 0 && s.rtol < 1)) {
    os << "rtol must be finite and in (0, 1) (got " << s.rtol << ")";
  } else if (!(std::isfinite(s.atol) && s.atol > 0)) {
    os << "atol must be finite and > 0 (got " << s.atol << ")";
  } else if (s.max_steps_per_tick < 1) {
    os << "max_steps_per_tick must be >= 1 (got " << s.max_steps_per_tick << ")";
  } else if (!(std::isfinite(s.initial_step) && s.initial_step >= 0)) {
    os << "initial_step must be finite and >= 0 (got " << s.initial_step << ")";
  } else if (s.max_order < 0 || s.max_order > (s.method == IntegratorMethod::kCvodeBdf ? 5 : 12)) {
    os << "max_order must be 0 (default) or 1.." << (s.method == IntegratorMethod::kCvodeBdf ? 5 : 12)
       << " for " << integrator_method_name(s.method) << " (got " << s.max_order << ")";
  } else if (s.rk4_substeps < 1 || s.rk4_substeps > 10000) {
    os << "rk4_substeps must be in 1..10000 (got " << s.rk4_substeps << ")";
  } else {
    return std::nullopt;
  }
  return os.str();
}

std::optional<std::string> validate(const PlantOptions& o, int n) {
  if (auto e = validate(o.friction, n)) return "friction." + *e;
  if (o.flexible) {
    if (auto e = validate(o.joints, n)) return "flexible." + *e;
  }
  return std::nullopt;
}

std::unique_ptr<Plant> make_plant(const ArmModel& model, const IntegratorSettings& settings, double t0,
                                  const PlantState& x0_in, const PlantOptions& options) {
  if (auto err = validate(settings)) throw std::invalid_argument(*err);
  const int n = model.dof();
  if (auto err = validate(options, n)) throw std::invalid_argument(*err);
  // An empty q or qd stands for zeros (a default-constructed PlantState: at rest at q = 0).
  PlantState x0 = x0_in;
  if (x0.q.size() == 0) x0.q = JointVector::Zero(n);
  if (x0.qd.size() == 0) x0.qd = JointVector::Zero(n);
  if (x0.q.size() != n || x0.qd.size() != n) {
    throw std::invalid_argument("initial state: " + std::to_string(x0.q.size()) + " joint angles and " +
                                std::to_string(x0.qd.size()) + " rates for the " + model.name() + " arm's " +
                                std::to_string(n) + " joints");
  }
  if (options.flexible) {
    // The motors start where the links are unless told otherwise.
    if (x0.theta.size() == 0) x0.theta = x0.q;
    if (x0.thetad.size() == 0) x0.thetad = x0.qd;
    if (x0.theta.size() != n || x0.thetad.size() != n) {
      throw std::invalid_argument("initial state: " + std::to_string(x0.theta.size()) + " motor angles and " +
                                  std::to_string(x0.thetad.size()) + " motor rates for " + std::to_string(n) +
                                  " flexible joints");
    }
  } else if (x0.theta.size() != 0 || x0.thetad.size() != 0) {
    throw std::invalid_argument("initial state: motor angles (theta, thetad) are for flexible joints only");
  }
  if (settings.method == IntegratorMethod::kCvodeBdf && settings.analytic_jacobian &&
      !model.has_analytic_derivatives()) {
    throw std::invalid_argument(std::string("analytic_jacobian: the ") + model.name() +
                                " model has no analytic derivatives of its forward dynamics; use "
                                "forward difference quotients (analytic_jacobian false)");
  }
  if (settings.method == IntegratorMethod::kRk4) {
    return std::make_unique<Rk4Plant>(model, settings.rk4_substeps, t0, x0, options);
  }
  return std::make_unique<CvodePlant>(model, settings, t0, x0, options);
}

std::unique_ptr<Plant> make_plant(const RrrParameters& params, const IntegratorSettings& settings, double t0,
                                  const PlantState& x0) {
  if (auto err = validate(params)) throw std::invalid_argument(*err);
  return make_plant(RrrArmModel(params), settings, t0, x0);
}

PlantAccelerations::PlantAccelerations(const ArmModel& model, const PlantOptions& options) {
  if (auto err = validate(options, model.dof())) throw std::invalid_argument(*err);
  dyn_ = std::make_unique<PlantDynamics>(model, options);
}

PlantAccelerations::~PlantAccelerations() = default;

const ArmModel& PlantAccelerations::model() const noexcept { return dyn_->model(); }

JointVector PlantAccelerations::at_tick_start(const PlantState& x, const JointVector& tau,
                                              const std::int8_t* modes_before, std::int8_t* modes_at_tk) noexcept {
  const int n = dyn_->dof();
  StateVector y(dyn_->size()), ydot(dyn_->size());
  dyn_->pack(x, y.data());
  if (!y.allFinite()) {
    if (modes_at_tk) std::fill(modes_at_tk, modes_at_tk + n, std::int8_t{0});
    return JointVector::Constant(n, std::numeric_limits<double>::quiet_NaN());
  }
  if (dyn_->stick_slip()) {
    // What step_to does first (Rk4Plant, CvodePlant): the new torque, then the modes.
    dyn_->set_modes(modes_before);
    dyn_->set_torque(tau);
    StepStats ignored;  // the plant counts its own events; this copy only reads the modes
    dyn_->update_modes(y.data(), nullptr, 0.0, ignored);
  }
  if (modes_at_tk) {
    for (int i = 0; i < n; ++i) modes_at_tk[i] = static_cast<std::int8_t>(dyn_->mode(i));
  }
  dyn_->derivative(y.data(), tau, ydot.data());
  return ydot.segment(n, n);
}

std::string plant_flag_name(IntegratorMethod method, int flag) {
  if (flag == kTooManyFrictionEvents) return "TOO_MANY_FRICTION_EVENTS";
  if (flag == kNonFiniteState) return "NON_FINITE_STATE";
  if (method == IntegratorMethod::kRk4) return flag == 0 ? "OK" : "RK4_FAILURE";
  char* name = CVodeGetReturnFlagName(flag);
  std::string out = name ? name : "UNKNOWN";
  std::free(name);
  return out;
}

}  // namespace rrr
