// The plant integrators against analytic solutions, a tight reference, and
// energy conservation; failures are reported, never silent.
#include <catch2/catch.hpp>
#include <cmath>

#include <cvode/cvode.h>

#include "core/plant.hpp"
#include "core/puma560_arm.hpp"

using namespace rrr;

namespace {

IntegratorSettings settings_for(IntegratorMethod m) {
  IntegratorSettings s;
  s.method = m;
  return s;
}

double energy(const RrrParameters& p, const PlantState& x) {
  return kinetic_energy(p, x.q, x.qd) + potential_energy(p, x.q);
}

}  // namespace

TEMPLATE_TEST_CASE_SIG("q3 under constant torque follows the exact quadratic", "[plant]", ((int M), M), 0, 1, 2) {
  const auto method = static_cast<IntegratorMethod>(M);
  const RrrParameters p;  // b3 = 0: q3(t) = q3_0 + qd3_0 t + tau3 / (2 I3) t^2
  PlantState x0(3);
  x0.q = Vector3(0.2, -0.1, 0.3);
  x0.qd = Vector3(0, 0, -0.5);
  auto plant = make_plant(p, settings_for(method), 0.0, x0);
  const double dt = 1e-3, tau3 = 0.01;
  for (int k = 1; k <= 2000; ++k) {
    plant->step_to(Vector3(0, 0, tau3), k * dt);
  }
  const double t = 2.0;
  const double exact = 0.3 - 0.5 * t + 0.5 * tau3 / p.I3 * t * t;
  INFO(integrator_method_name(method));
  CHECK(plant->time() == t);
  // RK4 is exact for a quadratic; CVODE is held to its tolerances (BDF is
  // at most order 5 and restarts at order 1 every tick: measured 1.4e-8 rad).
  const double margin = method == IntegratorMethod::kRk4 ? 1e-11 : method == IntegratorMethod::kCvodeAdams ? 1e-8 : 1e-7;
  CHECK(plant->state().q[2] == Approx(exact).epsilon(0).margin(margin));
  CHECK(plant->state().qd[2] == Approx(-0.5 + tau3 / p.I3 * t).epsilon(0).margin(margin));
}

TEMPLATE_TEST_CASE_SIG("the full arm matches a tight-tolerance reference", "[plant]", ((int M), M), 0, 1, 2) {
  const auto method = static_cast<IntegratorMethod>(M);
  RrrParameters p;
  p.b1 = 0.05;
  PlantState x0(3);
  x0.q = Vector3(0.5, -0.3, 0.0);
  x0.qd = Vector3(1.0, -2.0, 0.5);
  IntegratorSettings tight;
  tight.method = IntegratorMethod::kRk4;
  tight.rk4_substeps = 200;
  auto reference = make_plant(p, tight, 0.0, x0);
  auto plant = make_plant(p, settings_for(method), 0.0, x0);
  // 1 s of swinging with a torque that changes every tick (zero-order hold).
  for (int k = 0; k < 1000; ++k) {
    const double t = k * 1e-3;
    const Vector3 tau(0.5 * std::sin(3 * t), 0.2 * std::cos(5 * t), 0.01);
    reference->step_to(tau, (k + 1) * 1e-3);
    REQUIRE(plant->step_to(tau, (k + 1) * 1e-3).ok);
  }
  INFO(integrator_method_name(method));
  const double err = (plant->state().q - reference->state().q).cwiseAbs().maxCoeff();
  CHECK(err < 1e-6);
}

TEMPLATE_TEST_CASE_SIG("energy is conserved with zero torque and no friction over 10 s", "[plant]", ((int M), M), 0,
                       1, 2) {
  const auto method = static_cast<IntegratorMethod>(M);
  const RrrParameters p;
  PlantState x0(3);
  x0.q = Vector3(0.3, 1.0, 0.0);
  x0.qd = Vector3(0.0, 0.0, 2.0);
  auto plant = make_plant(p, settings_for(method), 0.0, x0);
  const double e0 = energy(p, x0);
  double worst = 0;
  for (int k = 1; k <= 10000; ++k) {
    REQUIRE(plant->step_to(Vector3::Zero(), k * 1e-3).ok);
    worst = std::max(worst, std::abs(energy(p, plant->state()) - e0));
  }
  // Measured here (E0 = 1.78 J): adams 8.6e-8 J, bdf 2.6e-7 J, rk4 2.7e-8 J;
  // the bounds are about 10x those.
  const double bound = method == IntegratorMethod::kRk4 ? 3e-7 : method == IntegratorMethod::kCvodeAdams ? 1e-6 : 3e-6;
  INFO(integrator_method_name(method) << ": worst energy drift " << worst << " J of " << e0 << " J");
  WARN(integrator_method_name(method) << ": worst energy drift over 10 s " << worst << " J of " << e0 << " J");
  CHECK(worst < bound);
  CHECK(worst > 0.0);  // a plant that never moved would pass trivially
}

TEST_CASE("a CVODE failure is reported with its flag and leaves the last good state", "[plant]") {
  const RrrParameters p;
  IntegratorSettings s;
  // History kept: after the first ticks CVODE needs a step or two per tick,
  // until a violent torque jump at tick 50 needs far more than 30.
  s.reinit_each_tick = false;
  s.max_steps_per_tick = 30;
  s.rtol = 1e-10;
  s.atol = 1e-12;
  PlantState x0(3);
  x0.qd = Vector3(3, -3, 1);
  auto plant = make_plant(p, s, 0.0, x0);
  StepResult r;
  PlantState last_good = x0;
  double last_good_t = 0.0;
  int k = 1;
  for (; k <= 100; ++k) {
    r = plant->step_to(k < 50 ? Vector3::Zero() : Vector3(1e6, -1e6, 1e6), k * 1e-3);
    if (!r.ok) break;
    last_good = plant->state();
    last_good_t = plant->time();
  }
  REQUIRE_FALSE(r.ok);
  CHECK(r.flag == CV_TOO_MUCH_WORK);
  CHECK(plant_flag_name(IntegratorMethod::kCvodeAdams, r.flag) == "CV_TOO_MUCH_WORK");
  CHECK(plant->time() == last_good_t);
  CHECK(r.stats.reached < k * 1e-3);  // CVODE itself did not get to the sample time
  // Exactly the state of the last tick that succeeded, not CVODE's partial step.
  for (int i = 0; i < 3; ++i) {
    CHECK(plant->state().q[i] == last_good.q[i]);
    CHECK(plant->state().qd[i] == last_good.qd[i]);
  }
  CHECK(last_good.q != x0.q);  // it had moved: the comparison above is not trivial
}

TEST_CASE("an RK4 state that is no longer finite is reported and leaves the last good state", "[plant]") {
  const RrrParameters p;
  IntegratorSettings s;
  s.method = IntegratorMethod::kRk4;
  PlantState x0(3);
  x0.qd = Vector3(1, -1, 0.5);
  auto plant = make_plant(p, s, 0.0, x0);
  REQUIRE(plant->step_to(Vector3::Zero(), 1e-3).ok);
  const PlantState last_good = plant->state();
  // A torque of 1e308 N m overflows the state to infinity within the step.
  const StepResult r = plant->step_to(Vector3(1e308, -1e308, 1e308), 2e-3);
  CHECK_FALSE(r.ok);
  CHECK(r.flag == kNonFiniteState);
  CHECK(plant_flag_name(IntegratorMethod::kRk4, r.flag) == "NON_FINITE_STATE");
  CHECK(plant->time() == 1e-3);
  CHECK(plant->state().q == last_good.q);
  CHECK(plant->state().qd == last_good.qd);
  // And the next good tick starts from there.
  CHECK(plant->step_to(Vector3::Zero(), 2e-3).ok);
}

TEST_CASE("each tick ends where the integrator says, at the sample time, and the state is continuous", "[plant]") {
  for (auto m : {IntegratorMethod::kCvodeAdams, IntegratorMethod::kCvodeBdf, IntegratorMethod::kRk4}) {
    INFO(integrator_method_name(m));
    const double dt = 1e-3;
    auto plant = make_plant(RrrParameters{}, settings_for(m));
    PlantState prev = plant->state();
    double worst = 0.0;
    for (int k = 1; k <= 200; ++k) {
      const StepResult r = plant->step_to(Vector3(1, 0.5, 0.1), k * dt);
      REQUIRE(r.ok);
      // The time CVODE (or RK4) reports reaching, not the one the plant stores.
      CHECK(r.stats.reached == Approx(k * dt).epsilon(0).margin(1e-15));
      CHECK(plant->time() == k * dt);
      CHECK(r.stats.steps >= 1);
      CHECK(r.stats.rhs_evals >= r.stats.steps);
      CHECK(r.stats.last_step > 0);
      CHECK(r.stats.last_step <= dt + 1e-15);
      // Continuity: each tick starts where the last one ended, so the change
      // in q over a tick is the trapezoid of qd to O(dt^3); a jump or a restart
      // from a wrong state shows (a restart from rest would be off by qd dt).
      const PlantState& x = plant->state();
      const Vector3 trapezoid = 0.5 * dt * (prev.qd + x.qd);
      worst = std::max(worst, (x.q - prev.q - trapezoid).cwiseAbs().maxCoeff());
      prev = x;
    }
    // Measured: 2.5e-8 rad for all three integrators alike, which is the
    // trapezoid rule's own error dt^3 |qddd| / 12 with |qddd| about 300 rad/s^3
    // after the torque step at t = 0. Bound: twice that.
    INFO("worst trapezoid defect " << worst << " rad");
    CHECK(worst < 5e-8);
    CHECK(prev.q.norm() > 1e-3);  // it moved
  }
}

TEST_CASE("invalid integrator settings and parameters are rejected naming the field", "[plant]") {
  IntegratorSettings s;
  s.rtol = -1;
  CHECK_THROWS_WITH(make_plant(RrrParameters{}, s), Catch::StartsWith("rtol"));
  s = IntegratorSettings{};
  s.max_steps_per_tick = 0;
  CHECK_THROWS_WITH(make_plant(RrrParameters{}, s), Catch::StartsWith("max_steps_per_tick"));
  RrrParameters p;
  p.I3 = 0;
  CHECK_THROWS_WITH(make_plant(p, IntegratorSettings{}), Catch::StartsWith("I3"));
}

// --- The PUMA 560 through the same Plant interface -------------------------

namespace {

IntegratorSettings puma_settings(IntegratorMethod m) {
  IntegratorSettings s;
  s.method = m;
  s.analytic_jacobian = false;  // the chain has none: CVODE's difference quotients
  s.rk4_substeps = 4;
  return s;
}

PlantState puma_start() {
  JointVector q(6), qd(6);
  q << 0.3, -0.5, 0.4, 0.2, -0.6, 0.1;
  qd << 0.5, -0.4, 0.8, -1.0, 0.7, 1.5;
  return PlantState(q, qd);
}

double puma_energy(const ArmModel& arm, const PlantState& x) {
  return arm.kinetic_energy(x.q, x.qd) + arm.potential_energy(x.q);
}

}  // namespace

TEMPLATE_TEST_CASE_SIG("the PUMA plant conserves energy when it falls freely", "[plant]", ((int M), M), 0, 1, 2) {
  // No friction, no torque: T + U stays constant while the arm swings under
  // gravity, whatever the integrator does internally.
  const auto method = static_cast<IntegratorMethod>(M);
  const auto arm = make_puma560_arm();
  const PlantState x0 = puma_start();
  auto plant = make_plant(*arm, puma_settings(method), 0.0, x0);
  const double e0 = puma_energy(*arm, x0);
  double worst = 0.0;
  for (int k = 1; k <= 1000; ++k) {
    REQUIRE(plant->step_to(JointVector::Zero(6), k * 1e-3).ok);
    worst = std::max(worst, std::abs(puma_energy(*arm, plant->state()) - e0));
  }
  INFO(integrator_method_name(method) << ": energy drift " << worst << " J of " << e0 << " J");
  WARN(integrator_method_name(method) << ": PUMA energy drift over 1 s " << worst << " J");
  // Measured: Adams 1.4e-7 J, BDF 5.4e-7 J, RK4 (4 substeps of 0.25 ms) 1.3e-13 J.
  // Bounds: 1e-6 J for CVODE (7x, 1.9x), 1e-12 J for RK4 (8x).
  CHECK(worst < (method == IntegratorMethod::kRk4 ? 1e-12 : 1e-6));
  CHECK((plant->state().q - x0.q).norm() > 0.1);  // it did swing
}

TEMPLATE_TEST_CASE_SIG("the held torque's work is the PUMA's energy gain", "[plant]", ((int M), M), 0, 1, 2) {
  // Power balance: with tau constant over a tick, its work over the tick is
  // exactly tau . (q(t+dt) - q(t)); with no friction the sum over all ticks
  // is E(T) - E(0).
  const auto method = static_cast<IntegratorMethod>(M);
  const auto arm = make_puma560_arm();
  const PlantState x0 = puma_start();
  auto plant = make_plant(*arm, puma_settings(method), 0.0, x0);
  double work = 0.0;
  for (int k = 1; k <= 1000; ++k) {
    JointVector tau(6);
    for (int i = 0; i < 6; ++i) tau[i] = (i < 3 ? 20.0 : 1.0) * std::sin(0.013 * k * (i + 1) + i);
    const JointVector q_before = plant->state().q;
    REQUIRE(plant->step_to(tau, k * 1e-3).ok);
    work += tau.dot(plant->state().q - q_before);
  }
  const double gain = puma_energy(*arm, plant->state()) - puma_energy(*arm, x0);
  INFO(integrator_method_name(method) << ": work " << work << " J, energy gain " << gain << " J");
  WARN(integrator_method_name(method) << ": PUMA work - energy gain over 1 s " << gain - work << " J of " << work);
  CHECK(std::abs(work) > 1.0);  // the torque did real work
  // Measured: Adams 1.4e-7 J, BDF 6.5e-7 J, RK4 5.8e-14 J, of 3.8 J of work.
  // Bounds: 1e-6 J for CVODE (7x, 1.5x), 5e-13 J for RK4 (8.6x).
  CHECK(std::abs(gain - work) < (method == IntegratorMethod::kRk4 ? 5e-13 : 1e-6));
}

TEST_CASE("the three integrators agree on the PUMA to their tolerances", "[plant]") {
  const auto arm = make_puma560_arm();
  const PlantState x0 = puma_start();
  IntegratorSettings fine = puma_settings(IntegratorMethod::kRk4);
  fine.rk4_substeps = 100;
  auto reference = make_plant(*arm, fine, 0.0, x0);
  for (int k = 1; k <= 500; ++k) reference->step_to(JointVector::Zero(6), k * 1e-3);
  for (auto m : {IntegratorMethod::kCvodeAdams, IntegratorMethod::kCvodeBdf, IntegratorMethod::kRk4}) {
    auto plant = make_plant(*arm, puma_settings(m), 0.0, x0);
    for (int k = 1; k <= 500; ++k) plant->step_to(JointVector::Zero(6), k * 1e-3);
    INFO(integrator_method_name(m));
    CHECK((plant->state().q - reference->state().q).norm() < 1e-6);
    CHECK((plant->state().qd - reference->state().qd).norm() < 1e-5);
  }
}

TEST_CASE("a PUMA plant refuses an analytic Jacobian and a state of the wrong size, by name", "[plant]") {
  const auto arm = make_puma560_arm();
  IntegratorSettings bdf = puma_settings(IntegratorMethod::kCvodeBdf);
  bdf.analytic_jacobian = true;
  CHECK_THROWS_WITH(make_plant(*arm, bdf), Catch::Contains("analytic_jacobian") && Catch::Contains("puma560"));
  PlantState three(3);
  CHECK_THROWS_WITH(make_plant(*arm, puma_settings(IntegratorMethod::kRk4), 0.0, three),
                    Catch::Contains("3 joint angles") && Catch::Contains("6 joints"));
}
