#include "cvode_plant.hpp"

#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace rrr {
namespace {

void check_flag(int flag, const char* call) {
  if (flag < 0) {
    char* name = CVodeGetReturnFlagName(flag);
    const std::string text = std::string(call) + " failed: " + (name ? name : "?");
    free(name);
    throw std::runtime_error(text);
  }
}

template <typename T>
T* check_ptr(T* ptr, const char* call) {
  if (!ptr) throw std::runtime_error(std::string(call) + " returned NULL");
  return ptr;
}

}  // namespace

CvodePlant::CvodePlant(const ArmModel& model, const IntegratorSettings& s, double t0, const PlantState& x0,
                       const PlantOptions& options)
    : dyn_(model, options), n_(model.dof()), m_(dyn_.size()), s_(s), t_(t0), x_(x0) {
  try {
    if (SUNContext_Create(nullptr, &ctx_) != 0) throw std::runtime_error("SUNContext_Create failed");
    load_state_into_y();
    y_ = check_ptr(N_VMake_Serial(m_, y_storage_.data(), ctx_), "N_VMake_Serial");
    // Fused vector operations (linear combinations in one pass): fewer calls
    // through the N_Vector table per internal step; CVODE clones y for its
    // own vectors, so they inherit the setting.
    if (s.fused_vector_ops && N_VEnableFusedOps_Serial(y_, SUNTRUE) != 0) {
      throw std::runtime_error("N_VEnableFusedOps_Serial failed");
    }
    const bool bdf = s.method == IntegratorMethod::kCvodeBdf;
    cvode_ = check_ptr(CVodeCreate(bdf ? CV_BDF : CV_ADAMS, ctx_), "CVodeCreate");
    check_flag(CVodeSetErrHandlerFn(cvode_, &CvodePlant::silent_error_handler, nullptr), "CVodeSetErrHandlerFn");
    check_flag(CVodeInit(cvode_, &CvodePlant::rhs, t0, y_), "CVodeInit");
    check_flag(CVodeSetUserData(cvode_, this), "CVodeSetUserData");
    check_flag(CVodeSStolerances(cvode_, s.rtol, s.atol), "CVodeSStolerances");
    check_flag(CVodeSetMaxNumSteps(cvode_, s.max_steps_per_tick), "CVodeSetMaxNumSteps");
    if (s.max_order > 0) check_flag(CVodeSetMaxOrd(cvode_, s.max_order), "CVodeSetMaxOrd");
    if (s.initial_step > 0) check_flag(CVodeSetInitStep(cvode_, s.initial_step), "CVodeSetInitStep");
    if (dyn_.stick_slip()) {
      // One root function per joint: its velocity while it slips, its margin
      // to breakaway while it sticks (plant_dynamics.hpp).
      check_flag(CVodeRootInit(cvode_, n_, &CvodePlant::roots), "CVodeRootInit");
    }
    if (bdf) {
      A_ = check_ptr(SUNDenseMatrix(m_, m_, ctx_), "SUNDenseMatrix");
      ls_ = check_ptr(SUNLinSol_Dense(y_, A_, ctx_), "SUNLinSol_Dense");
      check_flag(CVodeSetLinearSolver(cvode_, ls_, A_), "CVodeSetLinearSolver");
      // Always our own Jacobian function: analytic where the model has
      // derivatives, else difference quotients computed here. CVODE's own
      // dense difference-quotient Jacobian allocates on every evaluation
      // (measured: 3 allocations per tick, test_control_loop_alloc).
      check_flag(CVodeSetJacFn(cvode_, &CvodePlant::jacobian), "CVodeSetJacFn");
    } else {
      // Non-stiff: fixed-point iteration, no Jacobian and no linear solver.
      nls_ = check_ptr(SUNNonlinSol_FixedPoint(y_, 0, ctx_), "SUNNonlinSol_FixedPoint");
      check_flag(CVodeSetNonlinearSolver(cvode_, nls_), "CVodeSetNonlinearSolver");
    }
    restart_pending_ = true;
    // CVODE sets up the linear solver lazily, allocating inside the first
    // CVode() call (cvLsInitialize clones the matrix). Take one tiny step
    // now, at start-up, and restart from x0, so no tick ever allocates.
    // A step budget too small for even that (max_steps_per_tick = 1) is left
    // to the first tick, which reports it through its StepResult; any other
    // failure here is a plant that cannot start, named now.
    const StepResult warm_up = step_to(JointVector::Zero(n_), t0 + 1e-9);
    if (!warm_up.ok && warm_up.flag != CV_TOO_MUCH_WORK) check_flag(warm_up.flag, "the warm-up step (CVode)");
    reset(t0, x0);
  } catch (...) {
    release();
    throw;
  }
}

CvodePlant::~CvodePlant() { release(); }

void CvodePlant::release() noexcept {
  if (cvode_) CVodeFree(&cvode_);
  if (nls_) SUNNonlinSolFree(nls_);
  if (ls_) SUNLinSolFree(ls_);
  if (A_) SUNMatDestroy(A_);
  if (y_) N_VDestroy(y_);
  if (ctx_) SUNContext_Free(&ctx_);
  cvode_ = nullptr;
  nls_ = nullptr;
  ls_ = nullptr;
  A_ = nullptr;
  y_ = nullptr;
  ctx_ = nullptr;
}

void CvodePlant::load_state_into_y() noexcept { dyn_.pack(x_, y_storage_.data()); }

void CvodePlant::reset(double t0, const PlantState& x0) noexcept {
  t_ = t0;
  x_ = x0;
  load_state_into_y();
  dyn_.start_modes(y_storage_.data());
  restart_pending_ = true;
}

int CvodePlant::restart(double t) noexcept {
  // CVodeReInit allocates nothing; it drops the history (order 1 again).
  const int flag = CVodeReInit(cvode_, t, y_);
  if (flag < 0 || !dyn_.stick_slip()) return flag;
  dyn_.root_directions(root_dir_.data());
  return CVodeSetRootDirection(cvode_, root_dir_.data());
}

StepResult CvodePlant::step_to(const JointVector& tau, double t_next) noexcept {
  StepResult r;
  dyn_.set_torque(tau);
  load_state_into_y();
  // A new torque can start or stop a stuck joint at the tick boundary; those
  // events are counted like the ones inside the tick.
  const bool modes_changed = dyn_.update_modes(y_storage_.data(), nullptr, t_, r.stats) > 0;
  // Every flag is checked: the first failing call ends the tick (CVODE's flag).
  int flag = 0;
  auto ok = [&](int f) {
    if (f < 0 && flag >= 0) flag = f;
    return f >= 0;
  };
  long steps0 = 0, rhs0 = 0, jac0 = 0;
  ok(CVodeGetNumSteps(cvode_, &steps0));
  ok(CVodeGetNumRhsEvals(cvode_, &rhs0));
  if (A_) ok(CVodeGetNumJacEvals(cvode_, &jac0));
  // CVodeReInit zeroes CVODE's counters, so the counts are summed per segment.
  long steps = 0, rhs = 0, jac = 0;
  auto add_counts = [&] {
    long s1 = 0, f1 = 0, j1 = 0;
    ok(CVodeGetNumSteps(cvode_, &s1));
    ok(CVodeGetNumRhsEvals(cvode_, &f1));
    if (A_) ok(CVodeGetNumJacEvals(cvode_, &j1));
    steps += s1 - steps0;
    rhs += f1 - rhs0;
    jac += j1 - jac0;
  };
  if (restart_pending_ || s_.reinit_each_tick || modes_changed) {
    if (ok(restart(t_))) {
      restart_pending_ = false;
      steps0 = rhs0 = jac0 = 0;
    }
  }
  sunrealtype t_ret = t_;
  int last = 0;  // CVODE's last return (CV_TSTOP_RETURN on success)
  while (flag >= 0) {
    // The step budget bounds the whole tick: each CVode() call after a
    // restart may take only what the earlier segments left. (CVODE counts
    // mxstep per call; 0 would mean its default of 500, so none left is a
    // failure of ours, with CVODE's flag for it.)
    const long left = s_.max_steps_per_tick - steps;
    if (left < 1) {
      flag = CV_TOO_MUCH_WORK;
      break;
    }
    if (!ok(CVodeSetMaxNumSteps(cvode_, left))) break;
    // Disabled after each return at the stop time: set it again every call,
    // so CVODE never steps past the sample time with the old torque.
    if (!ok(CVodeSetStopTime(cvode_, t_next))) break;
    const int f = CVode(cvode_, t_next, y_, &t_ret, CV_NORMAL);
    last = f;
    add_counts();
    if (!ok(f) || f != CV_ROOT_RETURN) break;
    // A friction event inside the tick: change the modes there and restart
    // from the event, since the right-hand side is discontinuous across it.
    if (++r.stats.restarts > kMaxFrictionRestartsPerTick) {
      flag = kTooManyFrictionEvents;
      break;
    }
    if (!ok(CVodeGetRootInfo(cvode_, roots_found_.data()))) break;
    dyn_.update_modes(y_storage_.data(), roots_found_.data(), t_ret, r.stats);
    if (!ok(restart(t_ret))) break;
    steps0 = rhs0 = jac0 = 0;
    if (t_ret >= t_next) break;
  }
  r.flag = flag < 0 ? flag : last;
  r.stats.steps = steps;
  r.stats.rhs_evals = rhs;
  r.stats.jacobian_evals = jac;
  sunrealtype h_last = 0;
  CVodeGetLastStep(cvode_, &h_last);  // statistics only: 0 if it fails
  r.stats.last_step = h_last;
  r.stats.reached = t_ret;
  if (flag < 0) {
    // The state stays at the last good sample; the caller goes to its safe stop.
    r.ok = false;
    restart_pending_ = true;
    load_state_into_y();
    dyn_.start_modes(y_storage_.data());
    return r;
  }
  t_ = t_next;
  dyn_.unpack(y_storage_.data(), x_);
  return r;
}

int CvodePlant::rhs(sunrealtype, N_Vector y, N_Vector ydot, void* user_data) {
  auto* self = static_cast<CvodePlant*>(user_data);
  // A non-finite derivative is recoverable once (CVODE retries a smaller
  // step), and becomes CV_REPTD_RHSFUNC_ERR / CV_FIRST_RHSFUNC_ERR if it persists.
  return self->dyn_.derivative(N_VGetArrayPointer(y), N_VGetArrayPointer(ydot)) ? 0 : 1;
}

int CvodePlant::roots(sunrealtype, N_Vector y, sunrealtype* g, void* user_data) {
  static_cast<CvodePlant*>(user_data)->dyn_.root_functions(N_VGetArrayPointer(y), g);
  return 0;
}

int CvodePlant::jacobian(sunrealtype, N_Vector y, N_Vector fy, SUNMatrix J, void* user_data, N_Vector, N_Vector,
                         N_Vector) {
  auto* self = static_cast<CvodePlant*>(user_data);
  const sunrealtype* yv = N_VGetArrayPointer(y);
  // SUNDenseMatrix is column-major with leading dimension M.
  sunrealtype* Jd = SM_DATA_D(J);
  const int ld = static_cast<int>(SM_ROWS_D(J));
  if (self->s_.analytic_jacobian && self->dyn_.analytic_jacobian(yv, Jd, ld)) return 0;
  self->dyn_.difference_jacobian(yv, N_VGetArrayPointer(fy), Jd, ld);
  return 0;
}

}  // namespace rrr
