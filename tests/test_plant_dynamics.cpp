// The plant's right-hand side (core/src/plant_dynamics, white-box): its two
// Jacobians, the analytic one and the difference quotients CVODE BDF uses
// for a model without derivatives (the PUMA), against central differences
// of the right-hand side, for rigid and flexible joints, with and without
// smooth friction.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "core/rrr_arm_model.hpp"
#include "one_joint_arm.hpp"
#include "plant_dynamics.hpp"

using namespace rrr;
using rrr::test::joints;

namespace {

PlantOptions options(bool flexible, FrictionModel fm) {
  PlantOptions o;
  o.flexible = flexible;
  o.joints = {joints({1e5, 5e4, 2e4}), joints({5, 2, 0.5}), joints({0.05, 0.02, 0.002})};
  o.friction.model = fm;
  o.friction.viscous = joints({0.1, 0.2, 0.01});
  o.friction.coulomb_positive = o.friction.coulomb_negative = joints({0.5, 0.3, 0.05});
  o.friction.smooth_velocity = 0.05;
  return o;
}

// Worst |J_ij - central difference| / max(1, |central difference|) over y's entries.
double worst_against_central_differences(const PlantDynamics& dyn, const double* y, const double* J) {
  const int m = dyn.size();
  double worst = 0;
  for (int j = 0; j < m; ++j) {
    double yp[24], ym[24], fp[24], fm[24];
    std::copy(y, y + m, yp);
    std::copy(y, y + m, ym);
    const double h = 1e-6;
    yp[j] += h;
    ym[j] -= h;
    dyn.derivative(yp, fp);
    dyn.derivative(ym, fm);
    for (int i = 0; i < m; ++i) {
      const double fd = (fp[i] - fm[i]) / (2 * h);
      worst = std::max(worst, std::abs(J[i + m * j] - fd) / std::max(1.0, std::abs(fd)));
    }
  }
  return worst;
}

}  // namespace

TEST_CASE("the analytic Jacobian matches central differences, and the difference quotients match it", "[plant]") {
  const RrrArmModel arm{RrrParameters{}};
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const bool flexible : {false, true}) {
    for (const FrictionModel fm : {FrictionModel::kNone, FrictionModel::kSmooth}) {
      PlantDynamics dyn(arm, options(flexible, fm));
      const int m = dyn.size();
      for (int trial = 0; trial < 10; ++trial) {
        dyn.set_torque(joints({5 * u(rng), 5 * u(rng), 0.5 * u(rng)}));
        double y[24];
        for (int i = 0; i < m; ++i) y[i] = 3 * u(rng);
        if (flexible) {
          // Motors near their links, as the springs keep them.
          for (int i = 0; i < 3; ++i) y[6 + i] = y[i] + 0.01 * u(rng);
        }
        double analytic[576], differences[576], f0[24];
        REQUIRE(dyn.analytic_jacobian(y, analytic, m));
        dyn.derivative(y, f0);
        dyn.difference_jacobian(y, f0, differences, m);
        INFO((flexible ? "flexible" : "rigid") << ", friction " << friction_model_name(fm) << ", trial " << trial);
        CHECK(worst_against_central_differences(dyn, y, analytic) < 1e-5);
        // Forward differences are good to about sqrt(eps) relative: within
        // 1e-6 (1 + |J|) of the analytic Jacobian (Frobenius norms).
        const Eigen::Map<const Eigen::MatrixXd> A(analytic, m, m), D(differences, m, m);
        CHECK((D - A).norm() < 1e-6 * (1.0 + A.norm()));
      }
    }
  }
}

TEST_CASE("a rigid arm with a stuck joint has no analytic Jacobian, and its difference quotients hold it still",
          "[plant]") {
  PlantOptions o = options(false, FrictionModel::kStickSlip);
  o.friction.coulomb_positive = o.friction.coulomb_negative = joints({100.0, 0.1, 0.1});
  PlantDynamics dyn(RrrArmModel{RrrParameters{}}, o);
  double y[6] = {0.2, 0.3, 0.0, 0.0, 1.0, 0.5};  // joint 1 at rest: it sticks
  StepStats stats;
  dyn.update_modes(y, nullptr, 0.0, stats);
  REQUIRE(dyn.mode(0) == 0);
  double J[36], f0[6];
  CHECK_FALSE(dyn.analytic_jacobian(y, J, 6));
  dyn.derivative(y, f0);
  dyn.difference_jacobian(y, f0, J, 6);
  for (int j = 0; j < 6; ++j) CHECK(J[3 + 6 * j] == 0.0);  // qdd_1 = 0 whatever the state
  CHECK(worst_against_central_differences(dyn, y, J) < 1e-5);
}
