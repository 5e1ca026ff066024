// Flexible joints (Spong 1987, flexible_joints.hpp): one elastic joint
// against its closed-form solution, energy balance on the RRR arm, and the
// rigid limit (M + B) qdd + c + g = tau as the stiffness grows.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/motor_inertia_arm.hpp"
#include "core/plant.hpp"
#include "core/puma560_arm.hpp"
#include "core/rrr_arm_model.hpp"
#include "one_joint_arm.hpp"
#include "two_mass.hpp"

using namespace rrr;
using rrr::test::joints;
using rrr::test::OneJointArm;

namespace {

IntegratorSettings settings_for(IntegratorMethod m, int rk4_substeps = 1) {
  IntegratorSettings s;
  s.method = m;
  s.rk4_substeps = rk4_substeps;
  return s;
}

PlantOptions flexible(const JointVector& k, const JointVector& d, const JointVector& b) {
  PlantOptions o;
  o.flexible = true;
  o.joints = {k, d, b};
  return o;
}

// Total energy of the flexible RRR arm: the link's kinetic and potential
// energy, the motors' kinetic energy and the springs' energy, J.
double total_energy(const ArmModel& links, const FlexibleJoints& f, const PlantState& x) {
  const JointVector stretch = x.theta - x.q;
  return links.kinetic_energy(x.q, x.qd) + links.potential_energy(x.q) +
         0.5 * x.thetad.dot(f.motor_inertia.cwiseProduct(x.thetad)) + 0.5 * stretch.dot(f.stiffness.cwiseProduct(stretch));
}

}  // namespace

TEMPLATE_TEST_CASE_SIG("one elastic joint under constant torque follows the two-mass closed form", "[flexible]",
                       ((int M), M), 0, 1, 2) {
  const auto method = static_cast<IntegratorMethod>(M);
  // Link J, motor B, spring K, damper D, torque tau from rest (two_mass.hpp).
  const double J = 0.4, B = 0.1, K = 400.0, D = 0.8, tau = 2.0;
  auto plant = make_plant(OneJointArm(J), settings_for(method, 4), 0.0, PlantState(1),
                          flexible(joints({K}), joints({D}), joints({B})));
  INFO(integrator_method_name(method));
  for (int k = 1; k <= 500; ++k) {
    REQUIRE(plant->step_to(JointVector::Constant(1, tau), k * 1e-3).ok);
    if (k % 50 != 0) continue;
    const test::TwoMassState exact = test::two_mass_response(J, B, K, D, tau, k * 1e-3);
    CHECK(plant->state().q[0] == Approx(exact.q).epsilon(0).margin(1e-9));
    CHECK(plant->state().theta[0] == Approx(exact.theta).epsilon(0).margin(1e-9));
  }
}

TEMPLATE_TEST_CASE_SIG("undamped flexible joints conserve link, motor and spring energy", "[flexible]", ((int M), M),
                       0, 1, 2) {
  const auto method = static_cast<IntegratorMethod>(M);
  const RrrArmModel links{RrrParameters{}};
  const PlantOptions o = flexible(joints({2e3, 1e3, 500}), joints({0, 0, 0}), joints({0.05, 0.02, 0.002}));
  PlantState x0(3);
  x0.q = joints({0.3, 1.0, 0.0});
  x0.qd = joints({0.0, 0.0, 2.0});
  x0.theta = joints({0.32, 0.97, 0.01});  // springs wound up
  x0.thetad = joints({0.0, 0.5, 2.0});
  auto plant = make_plant(links, settings_for(method, 10), 0.0, x0, o);
  const double e0 = total_energy(links, o.joints, x0);
  double worst = 0;
  for (int k = 1; k <= 2000; ++k) {
    REQUIRE(plant->step_to(JointVector::Zero(3), k * 1e-3).ok);
    worst = std::max(worst, std::abs(total_energy(links, o.joints, plant->state()) - e0));
  }
  INFO(integrator_method_name(method) << ": worst energy drift " << worst << " J of " << e0 << " J");
  WARN(integrator_method_name(method) << ": flexible RRR energy drift over 2 s " << worst << " J of " << e0 << " J");
  // Measured over 2 s of 2.66 J: Adams 2.4e-8 J, BDF 2.7e-8 J, RK4 (10
  // substeps of 0.1 ms) 4.6e-7 J. Bounds about 4x: 1e-7 J, and 2e-6 J for RK4.
  CHECK(worst < (method == IntegratorMethod::kRk4 ? 2e-6 : 1e-7));
  CHECK(plant->state().theta != x0.theta);
}

TEST_CASE("the damper's work is the energy the flexible arm loses", "[flexible]") {
  const RrrArmModel links{RrrParameters{}};
  const PlantOptions o = flexible(joints({2e3, 1e3, 500}), joints({3, 1, 0.2}), joints({0.05, 0.02, 0.002}));
  PlantState x0(3);
  x0.q = joints({0.3, 1.0, 0.0});
  x0.theta = joints({0.35, 0.95, 0.02});
  x0.thetad = joints({0.0, 0.0, 0.0});  // the energy below reads it
  auto plant = make_plant(links, settings_for(IntegratorMethod::kCvodeBdf), 0.0, x0, o);
  // Dissipated power D (thetad - qd)^2, integrated by Simpson's rule over
  // 0.1 ms samples (tau = 0: no work goes in).
  const double h = 1e-4;
  auto power = [&](const PlantState& x) {
    const JointVector rate = x.thetad - x.qd;
    return rate.dot(o.joints.damping.cwiseProduct(rate));
  };
  double dissipated = 0, p_prev = power(plant->state());
  for (int k = 1; k <= 2000; k += 2) {
    REQUIRE(plant->step_to(JointVector::Zero(3), k * h).ok);
    const double p_mid = power(plant->state());
    REQUIRE(plant->step_to(JointVector::Zero(3), (k + 1) * h).ok);
    const double p_end = power(plant->state());
    dissipated += h / 3 * (p_prev + 4 * p_mid + p_end);
    p_prev = p_end;
  }
  const double loss = total_energy(links, o.joints, x0) - total_energy(links, o.joints, plant->state());
  INFO("lost " << loss << " J, damper work " << dissipated << " J");
  REQUIRE(loss > 0.05);
  CHECK(loss == Approx(dissipated).epsilon(1e-5));
}

TEST_CASE("stiffer joints approach the rigid arm with the motors' inertia, error about 1/Kj", "[flexible]") {
  // Rigid limit: (M + B) qdd + c + g = tau. Joints damped near critically so
  // the fast mode dies out; the slow motion's error shrinks like 1/Kj.
  const RrrArmModel links{RrrParameters{}};
  const JointVector B = joints({0.05, 0.02, 0.002});
  PlantState x0(3);
  x0.q = joints({0.2, 0.6, 0.0});
  const JointVector tau = joints({1.0, 0.5, 0.01});
  IntegratorSettings rigid_settings = settings_for(IntegratorMethod::kCvodeBdf);
  rigid_settings.analytic_jacobian = false;  // MotorInertiaArm has no analytic derivatives
  auto rigid = make_plant(MotorInertiaArm(links, B), rigid_settings, 0.0, x0);
  auto error_at = [&](double scale) {
    const JointVector K = scale * joints({1.0, 0.5, 0.2});
    JointVector D(3);
    for (int i = 0; i < 3; ++i) D[i] = 2 * std::sqrt(K[i] * B[i]);
    IntegratorSettings s = settings_for(IntegratorMethod::kCvodeBdf);
    s.analytic_jacobian = true;
    auto plant = make_plant(links, s, 0.0, x0, flexible(K, D, B));
    for (int k = 1; k <= 500; ++k) REQUIRE(plant->step_to(tau, k * 1e-3).ok);
    return plant->state().q;
  };
  for (int k = 1; k <= 500; ++k) REQUIRE(rigid->step_to(tau, k * 1e-3).ok);
  const double e4 = (error_at(1e4) - rigid->state().q).cwiseAbs().maxCoeff();
  const double e6 = (error_at(1e6) - rigid->state().q).cwiseAbs().maxCoeff();
  WARN("flexible vs rigid (M + B) after 0.5 s: Kj x 1e4 " << e4 << " rad, x 1e6 " << e6 << " rad");
  CHECK(e4 > 1e-5);  // flexibility shows
  CHECK(e6 < e4 / 30);
}

namespace {

constexpr int kJacobianTicks = 300;  // 1 ms ticks

// The flexible RRR arm under a sinusoid on joint 1 for 0.3 s, CVODE BDF with
// the analytic Jacobian and with difference quotients at the tolerances
// given: the final states and the integrators' summed work.
struct JacobianRun {
  PlantState analytic, differences;
  StepStats work_analytic, work_differences;  // steps, rhs_evals, jacobian_evals summed over the ticks
};

JacobianRun run_both_jacobians(double rtol, double atol) {
  const RrrArmModel links{RrrParameters{}};
  const PlantOptions o = flexible(joints({1e5, 5e4, 2e4}), joints({5, 2, 0.5}), joints({0.05, 0.02, 0.002}));
  PlantState x0(3);
  x0.q = joints({0.2, 0.6, 0.0});
  IntegratorSettings a = settings_for(IntegratorMethod::kCvodeBdf);
  a.rtol = rtol;
  a.atol = atol;
  IntegratorSettings d = a;
  a.analytic_jacobian = true;
  d.analytic_jacobian = false;
  auto pa = make_plant(links, a, 0.0, x0, o), pd = make_plant(links, d, 0.0, x0, o);
  JacobianRun run;
  auto add = [](StepStats& sum, const StepStats& s) {
    sum.steps += s.steps;
    sum.rhs_evals += s.rhs_evals;
    sum.jacobian_evals += s.jacobian_evals;
  };
  for (int k = 1; k <= kJacobianTicks; ++k) {
    const JointVector tau = joints({std::sin(10 * k * 1e-3), 0.5, 0.01});
    const StepResult ra = pa->step_to(tau, k * 1e-3), rd = pd->step_to(tau, k * 1e-3);
    REQUIRE(ra.ok);
    REQUIRE(rd.ok);
    add(run.work_analytic, ra.stats);
    add(run.work_differences, rd.stats);
  }
  run.analytic = pa->state();
  run.differences = pd->state();
  REQUIRE(run.analytic.q != x0.q);
  return run;
}

}  // namespace

// The Jacobians themselves are checked against central differences of the
// right-hand side, flexible joints included, in test_plant_dynamics. Here:
// what a wrong one does to the integration.
TEST_CASE("the analytic and difference-quotient Jacobians give the same flexible motion", "[flexible]") {
  // At the plant's default tolerances (rtol 1e-11) Newton converges with
  // either, to the same point within its own tolerance: the two motions
  // agree to 3.2e-13 rad (measured), bound 5e-12 (15x). A Jacobian with the
  // motor's K/B dropped puts them 1.3e-10 apart, one with Kj 10 % low 1.6e-11.
  const JacobianRun run = run_both_jacobians(1e-11, 1e-13);
  const double dq = (run.analytic.q - run.differences.q).cwiseAbs().maxCoeff();
  const double dtheta = (run.analytic.theta - run.differences.theta).cwiseAbs().maxCoeff();
  INFO("motions apart by " << dq << " rad (links), " << dtheta << " rad (motors)");
  CHECK(dq < 5e-12);
  CHECK(dtheta < 5e-12);
}

TEST_CASE("a correct Jacobian costs Newton no extra iterations or evaluations", "[flexible]") {
  // At rtol 1e-6 the steps are long against the springs' period (about
  // 4 ms at Kj = 1e5, 0.1 kg m^2), so modified Newton relies on the
  // Jacobian. Measured, the analytic and the difference-quotient runs do the
  // same work: 2820 steps, 5017 right-hand sides (one per Newton iteration
  // and one per step's prediction), and 300 Jacobians, one at the restart of
  // each of the 300 ticks. Bounds: within 5 % of each other and at most 10 %
  // more Jacobians than ticks. Dropping the motor's K/B from the analytic
  // Jacobian takes 3297 steps, 7744 right-hand sides and 684 Jacobians.
  const JacobianRun run = run_both_jacobians(1e-6, 1e-8);
  const StepStats& a = run.work_analytic;
  const StepStats& d = run.work_differences;
  INFO("analytic: " << a.steps << " steps, " << a.rhs_evals << " right-hand sides, " << a.jacobian_evals
                    << " Jacobians; differences: " << d.steps << ", " << d.rhs_evals << ", " << d.jacobian_evals);
  auto within = [](long x, long y, double fraction) { return std::abs(x - y) <= fraction * static_cast<double>(y); };
  CHECK(within(a.steps, d.steps, 0.05));
  CHECK(within(a.rhs_evals, d.rhs_evals, 0.05));
  CHECK(within(a.jacobian_evals, d.jacobian_evals, 0.05));
  CHECK(a.jacobian_evals <= 1.1 * kJacobianTicks);
  CHECK(d.jacobian_evals <= 1.1 * kJacobianTicks);
  CHECK(a.rhs_evals < 2 * a.steps);  // measured 1.78 per step
  // The two still follow the same motion: measured 1.6e-11 rad apart, bound
  // 1e-9; a Jacobian with Kj 10 % low, which costs no extra work, 1.1e-7.
  CHECK((run.analytic.q - run.differences.q).cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("motor angles start at the links' unless given, and bad flexible options are refused by name",
          "[flexible]") {
  const RrrArmModel links{RrrParameters{}};
  PlantState x0(3);
  x0.q = joints({0.1, 0.2, 0.3});
  x0.qd = joints({0.0, 1.0, 0.0});
  const PlantOptions o = flexible(joints({1e3, 1e3, 1e3}), joints({1, 1, 1}), joints({0.05, 0.02, 0.002}));
  auto plant = make_plant(links, IntegratorSettings{}, 0.0, x0, o);
  CHECK(plant->state().theta == x0.q);
  CHECK(plant->state().thetad == x0.qd);
  PlantOptions bad = o;
  bad.joints.stiffness[1] = 0.0;
  CHECK_THROWS_WITH(make_plant(links, IntegratorSettings{}, 0.0, x0, bad), Catch::Contains("flexible.stiffness[1]"));
  bad = o;
  bad.joints.motor_inertia = joints({0.1, 0.1});
  CHECK_THROWS_WITH(make_plant(links, IntegratorSettings{}, 0.0, x0, bad),
                    Catch::Contains("flexible.motor_inertia: 2 entries for 3 joints"));
  PlantState with_motors = x0;
  with_motors.theta = x0.q;
  CHECK_THROWS_WITH(make_plant(links, IntegratorSettings{}, 0.0, with_motors),
                    Catch::Contains("flexible joints only"));
}

TEST_CASE("the PUMA's reflected motor inertia is G^2 Jm from Armstrong, Khatib and Burdick", "[flexible]") {
  const JointVector b = puma560_reflected_motor_inertia();
  // 62.6111^2 x 291e-6 and 107.815^2 x 409e-6, 76.686^2 x 35e-6, typed in.
  CHECK(b[0] == Approx(1.14076).epsilon(1e-4));
  CHECK(b[1] == Approx(4.75423).epsilon(1e-4));
  CHECK(b[5] == Approx(0.205823).epsilon(1e-4));
}

// Motor-side stick-slip: the friction acts on theta. One elastic joint, link
// J = 0.01 kg m^2, motor B = 1e-3 kg m^2, spring K = 100 N m/rad, no damper,
// no torque; the link starts at q = 0 moving at v0 = 1 rad/s, the motor at
// theta = 0 at rest. While the motor is stuck, the link is a spring-mass on a
// fixed anchor: J q'' = -K q, so q = (v0 / w) sin(w t), w = sqrt(K / J) =
// 100 rad/s exactly (not the free two-mass sqrt(K (J + B) / (J B)) = 332
// rad/s), and the motor must be held by B 0 = -K (theta - q) - hold, i.e.
// hold = K q = (K v0 / w) sin(w t), amplitude 1 N m. With breakaway s c above
// that the motor never moves; below, it breaks away, forward, where
// (K v0 / w) sin(w t_b) = s c: t_b = asin(s c w / (K v0)) / w.
namespace {

constexpr double kLinkJ = 0.01, kMotorB = 1e-3, kSpringK = 100.0, kLinkV0 = 1.0;

PlantOptions motor_stick_slip(double coulomb, double static_ratio) {
  PlantOptions o = flexible(joints({kSpringK}), joints({0.0}), joints({kMotorB}));
  o.friction.model = FrictionModel::kStickSlip;
  o.friction.viscous = joints({0.0});
  o.friction.coulomb_positive = o.friction.coulomb_negative = joints({coulomb});
  o.friction.static_ratio = static_ratio;
  return o;
}

PlantState link_moving_motor_stuck() {
  PlantState x(1);
  x.qd = joints({kLinkV0});
  x.theta = joints({0.0});
  x.thetad = joints({0.0});
  return x;
}

}  // namespace

TEMPLATE_TEST_CASE_SIG("a stuck motor holds while the link rings about it at sqrt(Kj / J) exactly", "[flexible]",
                       ((int M), M), 0, 1, 2) {
  const auto method = static_cast<IntegratorMethod>(M);
  // Breakaway 1.5 x 1 N m = 1.5 N m > the spring's 1 N m peak.
  auto plant =
      make_plant(OneJointArm(kLinkJ), settings_for(method), 0.0, link_moving_motor_stuck(), motor_stick_slip(1.0, 1.5));
  const double w = std::sqrt(kSpringK / kLinkJ);
  INFO(integrator_method_name(method));
  long events = 0;
  double worst = 0.0;
  for (int k = 1; k <= 200; ++k) {  // 3.2 periods
    const StepResult r = plant->step_to(JointVector::Zero(1), k * 1e-3);
    REQUIRE(r.ok);
    events += r.stats.events;
    const double t = k * 1e-3;
    worst = std::max(worst, std::abs(plant->state().q[0] - kLinkV0 / w * std::sin(w * t)));
    worst = std::max(worst, std::abs(plant->state().qd[0] - kLinkV0 * std::cos(w * t)) / w);
  }
  WARN(integrator_method_name(method) << ": link off the spring-mass closed form by up to " << worst
                                      << " rad (amplitude 1e-2 rad)");
  CHECK(events == 0);
  CHECK(plant->friction_mode(0) == 0);
  CHECK(plant->state().theta[0] == 0.0);
  CHECK(plant->state().thetad[0] == 0.0);
  // CVODE's tolerance, and RK4's phase error at w h = 0.1 over 200 steps
  // (measured 1.3e-11 rad Adams, 6.4e-11 BDF, 1.6e-7 RK4; bounds 1e-9 rad
  // CVODE, 15x, and 3e-7 rad RK4, 2x: RK4's error is deterministic).
  CHECK(worst < (method == IntegratorMethod::kRk4 ? 3e-7 : 1e-9));
}

TEMPLATE_TEST_CASE_SIG("a stuck motor breaks away when the spring's torque reaches s c: CVODE at the closed-form "
                       "time, RK4 at the next step end",
                       "[flexible]", ((int M), M), 0, 1, 2) {
  const auto method = static_cast<IntegratorMethod>(M);
  // Breakaway 1.5 x 0.5 = 0.75 N m < the 1 N m peak: t_b = asin(0.75) / w = 8.481 ms.
  const double c = 0.5, s = 1.5, w = std::sqrt(kSpringK / kLinkJ);
  const double t_b = std::asin(s * c * w / (kSpringK * kLinkV0)) / w;
  auto plant =
      make_plant(OneJointArm(kLinkJ), settings_for(method), 0.0, link_moving_motor_stuck(), motor_stick_slip(c, s));
  INFO(integrator_method_name(method));
  for (int k = 1; k <= 8; ++k) {
    const StepResult r = plant->step_to(JointVector::Zero(1), k * 1e-3);
    REQUIRE(r.ok);
    REQUIRE(r.stats.events == 0);
  }
  CHECK(plant->state().theta[0] == 0.0);
  // Measured 5.0e-9 rad off for RK4 (w h = 0.1), < 1e-11 for CVODE: bounds 2e-8 and 1e-9 rad.
  CHECK(plant->state().q[0] == Approx(kLinkV0 / w * std::sin(w * 8e-3))
                                   .epsilon(0)
                                   .margin(method == IntegratorMethod::kRk4 ? 2e-8 : 1e-9));
  const StepResult r = plant->step_to(JointVector::Zero(1), 9e-3);
  REQUIRE(r.ok);
  REQUIRE(r.stats.events >= 1);
  const FrictionEvent e = r.stats.event_log[0];
  CHECK(e.kind == FrictionEvent::kBreakaway);
  CHECK(e.direction == 1);
  WARN(integrator_method_name(method) << ": motor breakaway at " << e.t << " s, closed form " << t_b << " s, error "
                                      << e.t - t_b << " s");
  if (method != IntegratorMethod::kRk4) {
    // The margin s c - K q falls at K v0 cos(w t_b) = 66 N m/s, so a link
    // error of 1e-12 rad moves the root by ~1.5e-12 s (measured 1.7e-13 s
    // Adams, 5.4e-12 s BDF; bound 1e-10 s).
    CHECK(e.t == Approx(t_b).epsilon(0).margin(1e-10));
    CHECK(r.stats.restarts >= 1);
    CHECK(plant->state().theta[0] > 0.0);  // dragged forward by the spring for 0.52 ms
  } else {
    // At the step end after t_b = 8.481 ms: released there, not yet moved.
    CHECK(e.t == Approx(9e-3).epsilon(0).margin(1e-12));
    CHECK(plant->friction_mode(0) == 1);
  }
}
