#pragma once
// CVODE plant (private header). RAII over SUNContext, N_Vector, CVODE memory,
// dense matrix and linear / nonlinear solvers; all created in the constructor.
#include <cvode/cvode.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nonlinearsolver.h>
#include <sundials/sundials_nvector.h>

#include <array>

#include "core/plant.hpp"
#include "plant_dynamics.hpp"

namespace rrr {

class CvodePlant final : public Plant {
 public:
  CvodePlant(const ArmModel& model, const IntegratorSettings& s, double t0, const PlantState& x0,
             const PlantOptions& options);
  ~CvodePlant() override;
  CvodePlant(const CvodePlant&) = delete;
  CvodePlant& operator=(const CvodePlant&) = delete;

  void reset(double t0, const PlantState& x0) noexcept override;
  StepResult step_to(const JointVector& tau, double t_next) noexcept override;
  const PlantState& state() const noexcept override { return x_; }
  double time() const noexcept override { return t_; }
  void set_state(const PlantState& x) noexcept override { reset(t_, x); }
  const ArmModel& model() const noexcept override { return dyn_.model(); }
  int friction_mode(int joint) const noexcept override { return dyn_.mode(joint); }
  JointVector acceleration(const PlantState& x, const JointVector& tau) const noexcept override {
    return dyn_.acceleration(x, tau);
  }

 private:
  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data);
  static int jacobian(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J, void* user_data, N_Vector, N_Vector,
                      N_Vector);
  static int roots(sunrealtype t, N_Vector y, sunrealtype* g, void* user_data);
  static void silent_error_handler(int, const char*, const char*, char*, void*) {}
  void load_state_into_y() noexcept;
  void release() noexcept;
  int restart(double t) noexcept;  // CVodeReInit at t with y_ (and the root directions)

  PlantDynamics dyn_;
  int n_;  // joints
  int m_;  // entries of y: 2 n rigid, 4 n flexible
  IntegratorSettings s_;
  double t_ = 0.0;
  PlantState x_;
  bool restart_pending_ = true;

  SUNContext ctx_ = nullptr;
  std::array<sunrealtype, 4 * kMaxJoints> y_storage_{};
  std::array<int, kMaxJoints> roots_found_{};
  std::array<int, kMaxJoints> root_dir_{};
  N_Vector y_ = nullptr;  // wraps y_storage_ (N_VMake_Serial: no copy)
  void* cvode_ = nullptr;
  SUNMatrix A_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
  SUNNonlinearSolver nls_ = nullptr;
};

}  // namespace rrr
