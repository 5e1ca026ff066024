// Plant friction (joint_friction.hpp): Coulomb plus viscous, smooth and exact
// stick-slip, against closed-form answers for one joint and statics for the arm.
#include <catch2/catch.hpp>
#include <cmath>
#include <cvode/cvode.h>
#include <vector>

#include "core/plant.hpp"
#include "core/puma560_arm.hpp"
#include "core/rrr_arm_model.hpp"
#include "one_joint_arm.hpp"

using namespace rrr;
using rrr::test::joints;
using rrr::test::DraggedJointArm;
using rrr::test::OneJointArm;

namespace {

constexpr double kJ = 0.5;  // kg m^2
constexpr double kB = 0.2;  // N m s/rad
constexpr double kC = 0.3;  // N m, Coulomb level both ways

PlantOptions stick_slip(double static_ratio) {
  PlantOptions o;
  o.friction.model = FrictionModel::kStickSlip;
  o.friction.viscous = joints({kB});
  o.friction.coulomb_positive = joints({kC});
  o.friction.coulomb_negative = joints({kC});
  o.friction.static_ratio = static_ratio;
  return o;
}

IntegratorSettings settings_for(IntegratorMethod m, int rk4_substeps = 1) {
  IntegratorSettings s;
  s.method = m;
  s.rk4_substeps = rk4_substeps;
  return s;
}

// Runs `ticks` 1 ms ticks at constant torque; returns the number of events.
long run(Plant& plant, double tau, int ticks) {
  long events = 0;
  const double t0 = plant.time();
  for (int k = 1; k <= ticks; ++k) {
    const StepResult r = plant.step_to(JointVector::Constant(1, tau), t0 + k * 1e-3);
    REQUIRE(r.ok);
    events += r.stats.events;
  }
  return events;
}

}  // namespace

TEMPLATE_TEST_CASE_SIG("a joint held below breakaway stays exactly at rest", "[friction]", ((int M), M), 0, 1, 2) {
  const auto method = static_cast<IntegratorMethod>(M);
  // Breakaway 1.5 x 0.3 = 0.45 N m; 0.44 N m must not move it at all.
  auto plant = make_plant(OneJointArm(kJ), settings_for(method), 0.0, PlantState(1), stick_slip(1.5));
  run(*plant, 0.44, 1000);
  INFO(integrator_method_name(method));
  CHECK(plant->state().q[0] == 0.0);
  CHECK(plant->state().qd[0] == 0.0);
  CHECK(plant->friction_mode(0) == 0);
}

TEMPLATE_TEST_CASE_SIG("above breakaway the joint slides as J qdd = tau - b qd - c", "[friction]", ((int M), M), 0, 1,
                       2) {
  const auto method = static_cast<IntegratorMethod>(M);
  auto plant = make_plant(OneJointArm(kJ), settings_for(method), 0.0, PlantState(1), stick_slip(1.5));
  const double tau = 0.46;  // just above the 0.45 N m breakaway
  run(*plant, tau, 1000);
  // From rest: v = V (1 - e^(-t/T)), q = V (t - T (1 - e^(-t/T))), V = (tau - c) / b, T = J / b.
  const double V = (tau - kC) / kB, T = kJ / kB, t = 1.0;
  INFO(integrator_method_name(method));
  CHECK(plant->friction_mode(0) == 1);
  CHECK(plant->state().qd[0] == Approx(V * (1 - std::exp(-t / T))).epsilon(0).margin(1e-8));
  CHECK(plant->state().q[0] == Approx(V * (t - T * (1 - std::exp(-t / T)))).epsilon(0).margin(1e-8));
}

TEST_CASE("a sliding joint stops at the analytic time and sticks: RK4 stops late by up to a step",
          "[friction]") {
  // v0 = 1 rad/s, tau = 0: J v' = -b v - c until v = 0 at
  // t* = T ln(1 + b v0 / c), then stuck for good (0 is below breakaway).
  const double v0 = 1.0, T = kJ / kB;
  const double t_stop = T * std::log(1 + kB * v0 / kC);  // 1.277 s
  const double q_stop = T * (v0 + kC / kB) * (1 - std::exp(-t_stop / T)) - kC / kB * t_stop;
  PlantState x0(1);
  x0.qd = joints({v0});
  auto q_error = [&](IntegratorSettings s, long* events) {
    auto plant = make_plant(OneJointArm(kJ), s, 0.0, x0, stick_slip(1.0));
    *events = run(*plant, 0.0, 2000);
    CHECK(plant->friction_mode(0) == 0);
    CHECK(plant->state().qd[0] == 0.0);
    return std::abs(plant->state().q[0] - q_stop);
  };
  long ev_adams = 0, ev_bdf = 0, ev_rk4 = 0, ev_rk4_fine = 0;
  const double adams = q_error(settings_for(IntegratorMethod::kCvodeAdams), &ev_adams);
  const double bdf = q_error(settings_for(IntegratorMethod::kCvodeBdf), &ev_bdf);
  const double rk4 = q_error(settings_for(IntegratorMethod::kRk4, 1), &ev_rk4);
  const double rk4_fine = q_error(settings_for(IntegratorMethod::kRk4, 10), &ev_rk4_fine);
  WARN("stop at t* = " << t_stop << " s, q* = " << q_stop << " rad; |q - q*|: adams " << adams << ", bdf " << bdf
                       << ", rk4 " << rk4 << ", rk4 x10 " << rk4_fine);
  // The event is located: what is left is CVODE's tolerance over 1277
  // restarts (measured 2.1e-9 rad Adams, 1.9e-9 rad BDF; bounds 5x).
  CHECK(adams < 1e-8);
  CHECK(bdf < 1e-8);
  CHECK(ev_adams == 1);
  CHECK(ev_bdf == 1);
  // RK4 only notices at the end of the step where v changed sign: it
  // overshoots by up to one step (error ~ (c/J) h^2 / 2 = 3e-7 rad at 1 ms).
  CHECK(rk4 > 30 * adams);
  CHECK(rk4 < 0.5 * kC / kJ * 1e-6 * 1.01);
  CHECK(rk4_fine < rk4);
}

TEST_CASE("a stuck joint breaks away at the first tick whose torque exceeds breakaway, in its direction",
          "[friction]") {
  // A staircase tau_k = -r (t_k + 0.5 ms) passes the breakaway level 0.45 N m between ticks.
  auto plant = make_plant(OneJointArm(kJ), settings_for(IntegratorMethod::kCvodeAdams), 0.0, PlantState(1),
                          stick_slip(1.5));
  const double r = 1.0;  // N m/s
  int first_moving_tick = -1;
  for (int k = 1; k <= 600; ++k) {
    const double tau = -r * ((k - 1) * 1e-3 + 0.5e-3);  // held over [t_{k-1}, t_k)
    REQUIRE(plant->step_to(JointVector::Constant(1, tau), k * 1e-3).ok);
    if (first_moving_tick < 0 && plant->state().q[0] != 0.0) first_moving_tick = k;
  }
  // Tick 450 holds -0.4495 N m (below breakaway), tick 451 -0.4505 N m (above).
  CHECK(first_moving_tick == 451);
  CHECK(plant->friction_mode(0) == -1);
  CHECK(plant->state().qd[0] < 0.0);
}

TEST_CASE("smooth friction creeps under a torque that stick-slip holds", "[friction]") {
  // With b = 0 the smooth law c tanh(v / v_eps) = tau has the steady creep
  // v = v_eps atanh(tau / c); stick-slip friction holds the joint still.
  PlantOptions smooth = stick_slip(1.0);
  smooth.friction.model = FrictionModel::kSmooth;
  smooth.friction.viscous = joints({0.0});
  smooth.friction.smooth_velocity = 1e-3;
  auto plant = make_plant(OneJointArm(kJ), settings_for(IntegratorMethod::kCvodeBdf), 0.0, PlantState(1), smooth);
  const double tau = 0.15;
  run(*plant, tau, 1000);
  CHECK(plant->state().qd[0] == Approx(1e-3 * std::atanh(tau / kC)).epsilon(1e-6));
  auto held = make_plant(OneJointArm(kJ), settings_for(IntegratorMethod::kCvodeBdf), 0.0, PlantState(1),
                         stick_slip(1.0));
  run(*held, tau, 1000);
  CHECK(held->state().q[0] == 0.0);
}

TEST_CASE("the RRR arm at rest holds while gravity is within the elbow's breakaway, and falls past it",
          "[friction]") {
  const RrrParameters p;
  const RrrArmModel arm(p);
  PlantState x0(3);
  x0.q = joints({0.2, 0.2, 0.0});
  // Statics: holding link 3 still takes its gravity torque g2(q) at joint 2
  // (the arm is planar and vertical; joint 1 is held by a large breakaway).
  const double g2 = std::abs(arm.gravity_terms(x0.q)[1]);
  REQUIRE(g2 > 0.5);
  auto plant_with = [&](double elbow_coulomb) {
    PlantOptions o;
    o.friction.model = FrictionModel::kStickSlip;
    o.friction.coulomb_positive = o.friction.coulomb_negative = joints({100.0, elbow_coulomb, 0.1});
    auto plant = make_plant(arm, settings_for(IntegratorMethod::kCvodeAdams), 0.0, x0, o);
    for (int k = 1; k <= 300; ++k) REQUIRE(plant->step_to(JointVector::Zero(3), k * 1e-3).ok);
    return plant;
  };
  auto holds = plant_with(1.01 * g2);
  CHECK(holds->state().q == x0.q);
  CHECK(holds->friction_mode(1) == 0);
  auto falls = plant_with(0.99 * g2);
  CHECK(falls->state().q[1] < x0.q[1] - 1e-4);  // q2 is absolute, gravity pulls it down
  CHECK(falls->friction_mode(1) == -1);
  CHECK(falls->state().q[0] == x0.q[0]);  // joint 1 stays stuck while link 3 falls
  CHECK(falls->friction_mode(0) == 0);
}

TEST_CASE("the PUMA 560 friction is the Toolbox's motor-side table reflected through the gears, swapped where G < 0", "[friction]") {
  const JointFriction f = puma560_friction();
  // |G| Tc and G^2 B from Corke and Armstrong-Helouvry (1994), typed in.
  // Joint 1 has G = -62.6111: moving positive, its motor turns negative and
  // meets Tc- = -0.435, so c+ = 62.6111 x 0.435 and c- = 62.6111 x 0.395.
  CHECK(f.coulomb_positive[0] == Approx(27.2358).epsilon(1e-5));
  CHECK(f.coulomb_negative[0] == Approx(24.7314).epsilon(1e-5));
  CHECK(f.viscous[0] == Approx(5.80180).epsilon(1e-5));
  // Joint 3, G = -53.7063: c+ = 53.7063 x 0.105, c- = 53.7063 x 0.132.
  CHECK(f.coulomb_positive[2] == Approx(5.63916).epsilon(1e-5));
  CHECK(f.coulomb_negative[2] == Approx(7.08923).epsilon(1e-5));
  CHECK(f.viscous[2] == Approx(3.98042).epsilon(1e-5));
  // joint 2: 107.815 x 0.126, x 0.071, 107.815^2 x 0.817e-3.
  CHECK(f.coulomb_positive[1] == Approx(13.5847).epsilon(1e-5));
  CHECK(f.coulomb_negative[1] == Approx(7.65487).epsilon(1e-5));
  CHECK(f.viscous[1] == Approx(9.49688).epsilon(1e-5));
  // joint 6: 76.686 x 3.96e-3, x 10.5e-3, 76.686^2 x 36.7e-6.
  CHECK(f.coulomb_positive[5] == Approx(0.303677).epsilon(1e-5));
  CHECK(f.coulomb_negative[5] == Approx(0.805203).epsilon(1e-5));
  CHECK(f.viscous[5] == Approx(0.215822).epsilon(1e-5));
}

TEST_CASE("bad friction options are refused naming the field", "[friction]") {
  PlantOptions o = stick_slip(1.0);
  o.friction.coulomb_positive = joints({-0.1});
  CHECK_THROWS_WITH(make_plant(OneJointArm(kJ), IntegratorSettings{}, 0.0, PlantState(1), o),
                    Catch::Contains("friction.coulomb_positive[0]"));
  o = stick_slip(0.5);
  CHECK_THROWS_WITH(make_plant(OneJointArm(kJ), IntegratorSettings{}, 0.0, PlantState(1), o),
                    Catch::Contains("friction.static_ratio"));
  o = stick_slip(1.0);
  o.friction.viscous = joints({0.1, 0.2});
  CHECK_THROWS_WITH(make_plant(OneJointArm(kJ), IntegratorSettings{}, 0.0, PlantState(1), o),
                    Catch::Contains("friction.viscous: 2 entries for 1 joints"));
  CHECK(parse_friction_model("stick_slip") == FrictionModel::kStickSlip);
  CHECK_FALSE(parse_friction_model("stickslip"));
}

namespace {

// One flexible joint: a heavy link (a flywheel turning at v0) pulls a light
// motor with stick-slip friction through a stiff spring, the classic
// spring-driven stick-slip oscillator. Stuck, the spring's torque on the
// motor K (q - theta) grows at K v0 until it passes the breakaway s c; the
// motor then slips, rings at sqrt(K / B) and sticks again: a stick and a
// breakaway every 2 (s - 1) c / (K v0) + ~pi sqrt(B / K) s, here ~33 us
// (K = 1e6 N m/rad, B = 1e-6 kg m^2, c = 0.3 N m, s = 1.5, v0 = 0.01 rad/s),
// so ~60 events per 1 ms tick, each a restart of CVODE.
struct Chatter {
  PlantOptions options;
  PlantState x0{1};
  Chatter() {
    options.friction.model = FrictionModel::kStickSlip;
    options.friction.coulomb_positive = options.friction.coulomb_negative = joints({kC});
    options.friction.static_ratio = 1.5;
    options.flexible = true;
    options.joints.stiffness = joints({1e6});
    options.joints.damping = joints({0.0});
    options.joints.motor_inertia = joints({1e-6});
    x0.qd = joints({0.01});
    x0.thetad = joints({0.0});
  }
};

}  // namespace

TEMPLATE_TEST_CASE_SIG("a sinusoid above breakaway gives two breakaways and two sticks per period, on every integrator",
                       "[friction]", ((int M), M), 0, 1, 2) {
  const auto method = static_cast<IntegratorMethod>(M);
  // tau = A sin(w t), held over each 1 ms tick from its start. With a large
  // viscous b the joint follows quasi-statically (T = J / b = 0.1 s): it
  // breaks away where |tau| first exceeds s c = 0.45 N m, slides, and comes
  // to rest as |tau| falls back towards c = 0.3 N m < s c, so it sticks:
  // per period one breakaway and one stick in each direction.
  const double A = 0.6, w = 2 * M_PI * 1.0, b = 5.0;
  PlantOptions o = stick_slip(1.5);
  o.friction.viscous = joints({b});
  auto plant = make_plant(OneJointArm(kJ), settings_for(method), 0.0, PlantState(1), o);
  long sticks = 0, breakaways = 0;
  std::vector<FrictionEvent> log;
  const int periods = 3, ticks = periods * 1000;
  for (int k = 1; k <= ticks; ++k) {
    const double tau = A * std::sin(w * (k - 1) * 1e-3);
    const StepResult r = plant->step_to(JointVector::Constant(1, tau), k * 1e-3);
    REQUIRE(r.ok);
    sticks += r.stats.sticks;
    breakaways += r.stats.breakaways;
    CHECK(r.stats.events == r.stats.sticks + r.stats.breakaways);
    REQUIRE(r.stats.logged == r.stats.events);  // at most one per tick here
    for (int e = 0; e < r.stats.logged; ++e) log.push_back(r.stats.event_log[e]);
  }
  INFO(integrator_method_name(method));
  CHECK(breakaways == 2 * periods);
  CHECK(sticks == 2 * periods);
  // The breakaways fall on tick boundaries: the first t_k with |A sin(w t_k)|
  // > s c in each half period, t = (asin(s c / A) + j pi) / w rounded up to the ms.
  REQUIRE(log.size() == 4u * periods);
  const double t_first = std::asin(0.45 / A) / w;  // 0.1350 s
  for (int j = 0; j < 2 * periods; ++j) {
    const FrictionEvent& br = log[2 * j];
    const FrictionEvent& st = log[2 * j + 1];
    CHECK(br.kind == FrictionEvent::kBreakaway);
    CHECK(br.direction == (j % 2 == 0 ? 1 : -1));
    CHECK(br.t == Approx(std::ceil((t_first + j * 0.5) * 1e3) * 1e-3).margin(1e-12));
    CHECK(st.kind == FrictionEvent::kStick);
    CHECK(st.direction == br.direction);
    // It sticks before the next breakaway, where |tau| < s c holds it.
    CHECK(st.t > br.t);
    CHECK(st.t < (t_first + (j + 1) * 0.5));
    CHECK(std::abs(A * std::sin(w * st.t)) < 0.45);
  }
  CHECK(plant->friction_mode(0) == 0);
}

TEST_CASE("the step budget bounds a tick's total work across restarts at events", "[friction]") {
  const Chatter c;
  IntegratorSettings s = settings_for(IntegratorMethod::kCvodeAdams);
  s.max_steps_per_tick = 500;
  auto plant = make_plant(OneJointArm(100.0), s, 0.0, c.x0, c.options);
  // The chatter needs more than 500 steps in its first 1 ms tick (measured:
  // see the WARN); each restart's CVode() call alone needs fewer.
  const StepResult r = plant->step_to(JointVector::Zero(1), 1e-3);
  WARN("chatter tick: ok " << r.ok << ", " << plant_flag_name(s.method, r.flag) << ", " << r.stats.steps
                           << " steps, " << r.stats.events << " events, " << r.stats.restarts << " restarts");
  CHECK_FALSE(r.ok);
  CHECK(r.flag == CV_TOO_MUCH_WORK);
  CHECK(r.stats.steps <= 500);
  CHECK(r.stats.restarts > 1);  // it did restart within the tick
  CHECK(plant->time() == 0.0);  // the state stays at the last good sample
  CHECK(plant->state().q[0] == 0.0);
  // With a larger budget the same tick completes and counts its events.
  s.max_steps_per_tick = 1000000;
  auto roomy = make_plant(OneJointArm(100.0), s, 0.0, c.x0, c.options);
  const StepResult ok = roomy->step_to(JointVector::Zero(1), 1e-3);
  WARN("roomy: " << ok.stats.steps << " steps, " << ok.stats.events << " events");
  CHECK(ok.ok);
  CHECK(ok.stats.steps > 500);
  CHECK(ok.stats.events > 10);
}

TEST_CASE("more than 1000 friction restarts in one tick end it with TOO_MANY_FRICTION_EVENTS", "[friction]") {
  const Chatter c;
  IntegratorSettings s = settings_for(IntegratorMethod::kCvodeAdams);
  s.max_steps_per_tick = 100000000;  // the event cap, not the step budget, must end it
  auto plant = make_plant(OneJointArm(100.0), s, 0.0, c.x0, c.options);
  // ~33 us per stick-slip cycle: a 0.1 s "tick" holds ~3000 of them.
  const StepResult r = plant->step_to(JointVector::Zero(1), 0.1);
  WARN("long tick: " << r.stats.restarts << " restarts, " << r.stats.steps << " steps, reached " << r.stats.reached);
  CHECK_FALSE(r.ok);
  CHECK(r.flag == kTooManyFrictionEvents);
  CHECK(plant_flag_name(s.method, r.flag) == "TOO_MANY_FRICTION_EVENTS");
  CHECK(r.stats.restarts == kMaxFrictionRestartsPerTick + 1);
  CHECK(r.stats.reached < 0.1);
  CHECK(plant->time() == 0.0);
}

TEST_CASE("a motor without Coulomb friction under the stick-slip model is never held by zero breakaway",
          "[friction]") {
  // c+ = c- = 0: free both ways. c+ = 0, c- = 0.3: the spring pushes the motor
  // forward only (thetad = J v0 / (J + B) (1 - cos wn t) >= 0, touching 0 at
  // wn t = 2 pi, where the spring's torque is again exactly 0 and growing), so
  // the zero forward level must release it at t = 0 and at the touch-down,
  // and the motion is the free one below whatever c- is.
  const double c_neg = GENERATE(0.0, 0.3);
  // One flexible joint, link J turning at v0, motor B at rest, spring K, no
  // damping, no torque: the spring's torque on the motor starts at exactly
  // zero and grows. With c+ = c- = 0 (and b = 0) the motor is free: the
  // stretch r = theta - q obeys mu r'' + K r = 0, r(0) = 0, r'(0) = -v0, so
  // r = -(v0 / wn) sin(wn t), wn = sqrt(K / mu), mu = J B / (J + B), and the
  // centre of inertia moves at J v0 / (J + B): theta = x_c + J r / (J + B).
  const double J = 1.0, B = 0.01, K = 100.0, v0 = 1.0;
  PlantOptions o;
  o.friction.model = FrictionModel::kStickSlip;
  o.friction.static_ratio = 1.5;
  o.friction.coulomb_positive = joints({0.0});
  o.friction.coulomb_negative = joints({c_neg});
  o.flexible = true;
  o.joints.stiffness = joints({K});
  o.joints.damping = joints({0.0});
  o.joints.motor_inertia = joints({B});
  PlantState x0(1);
  x0.qd = joints({v0});
  x0.thetad = joints({0.0});
  INFO("c- = " << c_neg);
  for (int M = 0; M <= 2; ++M) {
    const auto method = static_cast<IntegratorMethod>(M);
    auto plant = make_plant(OneJointArm(J), settings_for(method, 10), 0.0, x0, o);
    long events = 0;
    for (int k = 1; k <= 100; ++k) {
      const StepResult r = plant->step_to(JointVector::Zero(1), k * 1e-3);
      REQUIRE(r.ok);
      events += r.stats.events;
    }
    const double t = 0.1, mu = J * B / (J + B), wn = std::sqrt(K / mu);
    const double r = -(v0 / wn) * std::sin(wn * t), xc = J * v0 / (J + B) * t;
    INFO(integrator_method_name(method));
    // Margins: CVODE's 1e-11 tolerance, RK4 x10 substeps' (wn h)^4 error (measured < 1e-9 rad).
    CHECK(plant->state().theta[0] == Approx(xc + J / (J + B) * r).epsilon(0).margin(1e-8));
    CHECK(plant->state().q[0] == Approx(xc - B / (J + B) * r).epsilon(0).margin(1e-8));
    if (c_neg == 0.0) CHECK(events == 0);  // nothing to stick on
  }
}

// --- stick-slip events inside a tick ----------------------------------------
// The torque is constant over each tick, so an event inside one must come
// from the state. The rig: a joint dragged through a spring by an anchor
// moving at v0 (one_joint_arm.hpp, DraggedJointArm), no viscous friction,
// Coulomb level c both ways, breakaway s c, no torque. From q0 = q1 = 0, at rest:
//   stuck:    q0 = const, the holding torque K (v0 t - q0) is a ramp;
//             it reaches s c at t_b = (s c / K + q0) / v0.
//   slipping: J q0'' = K (q1 - q0) - c. With x = q0 - q1 + c / K (the offset
//             from the sliding balance), x'' = -w^2 x, w = sqrt(K / J), from
//             x0 = -(s - 1) c / K, x0' = -v0 (q0' = 0 at breakaway):
//               x(tau) = x0 cos(w tau) - (v0 / w) sin(w tau),
//               q0'(tau) = v0 (1 - cos w tau) + a sin w tau,  a = w (s - 1) c / K,
//             zero again at tan(w tau / 2) = -a / v0:
//               tau_s = 2 (pi - atan(a / v0)) / w,
//             where x = -x0 (the other point of the ellipse with x' = -v0), so
//             it sticks at q0 = v0 t_s - (2 - s) c / K, holding (2 - s) c < s c.
//   then the ramp from (2 - s) c to s c takes 2 (s - 1) c / (K v0): the next breakaway.
// Numbers: J = 1e-4 kg m^2, K = 400 N m/rad (w = 2000 rad/s), c = 0.3 N m,
// s = 1.4, v0 = 0.6 rad/s (= a, which makes tau_s first-order insensitive
// to a late breakaway: d t_s / d t_b = 1 - 2 / (1 + (a / v0)^2) = 0). Then
// t_b1 = 1.75 ms, t_s1 = t_b1 + 3 pi / (2 w) = 4.106 ms, t_b2 = 5.106 ms,
// t_s2 = 7.462 ms: every event well inside a 1 ms tick.
namespace {

struct DraggedRig {
  static constexpr double J = 1e-4, K = 400.0, c = 0.3, s = 1.4, v0 = 0.6;
  const double w = std::sqrt(K / J);
  const double a = w * (s - 1) * c / K;
  const double t_b1 = s * c / (K * v0);
  const double tau_s = 2 * (M_PI - std::atan(a / v0)) / w;
  const double t_s1 = t_b1 + tau_s;
  const double q_s1 = v0 * t_s1 - (2 - s) * c / K;
  const double t_b2 = (s * c / K + q_s1) / v0;
  const double t_s2 = t_b2 + tau_s;
  const double q_s2 = v0 * t_s2 - (2 - s) * c / K;
  // q0 while slipping, tau after a breakaway at t_b.
  double q_slipping(double t, double t_b) const {
    const double tau = t - t_b, x0 = -(s - 1) * c / K;
    return v0 * t + x0 * std::cos(w * tau) - v0 / w * std::sin(w * tau) - c / K;
  }
  PlantOptions options() const {
    PlantOptions o;
    o.friction.model = FrictionModel::kStickSlip;
    o.friction.viscous = joints({0.0, 0.0});
    o.friction.coulomb_positive = o.friction.coulomb_negative = joints({c, 0.0});  // the anchor never sticks
    o.friction.static_ratio = s;
    return o;
  }
  PlantState x0() const {
    PlantState x(2);
    x.qd = joints({0.0, v0});
    return x;
  }
};

// Runs `ticks` 1 ms ticks under zero torque, collecting every event in order.
std::vector<FrictionEvent> run_logging(Plant& plant, int ticks) {
  std::vector<FrictionEvent> log;
  const int n = plant.model().dof();
  for (int k = 1; k <= ticks; ++k) {
    const StepResult r = plant.step_to(JointVector::Zero(n), k * 1e-3);
    REQUIRE(r.ok);
    REQUIRE(r.stats.logged == r.stats.events);  // none beyond the log's 4
    for (int e = 0; e < r.stats.logged; ++e) log.push_back(r.stats.event_log[e]);
  }
  return log;
}

// Whether t is a whole number of steps h.
bool on_step_boundary(double t, double h) { return std::abs(t / h - std::round(t / h)) < 1e-6; }

}  // namespace

TEMPLATE_TEST_CASE_SIG("CVODE finds a breakaway inside a tick at its closed-form time",
                       "[friction]", ((int M), M), 0, 1) {
  const auto method = static_cast<IntegratorMethod>(M);
  const DraggedRig rig;
  auto plant = make_plant(DraggedJointArm(rig.J, rig.K), settings_for(method), 0.0, rig.x0(), rig.options());
  // Tick 1: the ramp reaches 0.4 N m < s c = 0.42 N m: exactly still.
  REQUIRE(plant->step_to(JointVector::Zero(2), 1e-3).ok);
  CHECK(plant->state().q[0] == 0.0);
  CHECK(plant->friction_mode(0) == 0);
  // Tick 2 holds t_b1 = 1.75 ms.
  const StepResult r = plant->step_to(JointVector::Zero(2), 2e-3);
  REQUIRE(r.ok);
  INFO(integrator_method_name(method));
  REQUIRE(r.stats.events == 1);
  const FrictionEvent e = r.stats.event_log[0];
  CHECK(e.kind == FrictionEvent::kBreakaway);
  CHECK(e.joint == 0);
  CHECK(e.direction == 1);
  CHECK(r.stats.restarts == 1);  // a root return inside the tick, not the tick boundary
  WARN(integrator_method_name(method) << ": breakaway at " << e.t << " s, closed form " << rig.t_b1
                                      << " s, error " << e.t - rig.t_b1 << " s; q0(2 ms) error "
                                      << plant->state().q[0] - rig.q_slipping(2e-3, rig.t_b1) << " rad");
  // The ramp is linear and the anchor's motion exact for both methods, so
  // what is left is CVODE's root tolerance (measured ~1e-17 s; bound 1e-12 s).
  CHECK(e.t == Approx(rig.t_b1).epsilon(0).margin(1e-12));
  // The slide from there: 0.25 ms of it by the tick's end (q0 = 4.3e-5 rad;
  // measured error ~1e-14 rad, bound 1e-11 rad, 1e-7 of the value).
  CHECK(plant->state().q[0] == Approx(rig.q_slipping(2e-3, rig.t_b1)).epsilon(0).margin(1e-11));
  CHECK(plant->friction_mode(0) == 1);
}

TEST_CASE("RK4 sees a breakaway inside a tick at the end of the step that holds it", "[friction]") {
  const DraggedRig rig;
  for (int substeps : {1, 10}) {
    const double h = 1e-3 / substeps;
    auto plant = make_plant(DraggedJointArm(rig.J, rig.K), settings_for(IntegratorMethod::kRk4, substeps), 0.0,
                            rig.x0(), rig.options());
    const std::vector<FrictionEvent> log = run_logging(*plant, 2);
    INFO("substeps " << substeps);
    REQUIRE(log.size() == 1u);
    CHECK(log[0].kind == FrictionEvent::kBreakaway);
    CHECK(log[0].direction == 1);
    // RK4 is exact on the stuck phase (the anchor moves linearly), so it
    // finds the ramp past s c at the first step end after t_b1: 2 ms at
    // h = 1 ms, 1.8 ms at h = 0.1 ms.
    CHECK(on_step_boundary(log[0].t, h));
    CHECK(log[0].t >= rig.t_b1);
    CHECK(log[0].t < rig.t_b1 + h);
  }
}

TEMPLATE_TEST_CASE_SIG("a joint that breaks away inside a tick sticks again at the closed-form time, and the cycle "
                       "repeats", "[friction]", ((int M), M), 0, 1, 2) {
  const auto method = static_cast<IntegratorMethod>(M);
  const DraggedRig rig;
  // RK4 needs small steps for the w = 2000 rad/s slide (w h = 0.2 at 10 substeps).
  const int substeps = 10;
  const double h = 1e-3 / substeps;
  auto plant =
      make_plant(DraggedJointArm(rig.J, rig.K), settings_for(method, substeps), 0.0, rig.x0(), rig.options());
  // Ticks up to 8 ms: breakaway, stick, breakaway, stick (the next breakaway is at 8.46 ms).
  const std::vector<FrictionEvent> log = run_logging(*plant, 8);
  INFO(integrator_method_name(method));
  REQUIRE(log.size() == 4u);
  const double t_exact[4] = {rig.t_b1, rig.t_s1, rig.t_b2, rig.t_s2};
  for (int j = 0; j < 4; ++j) {
    CHECK(log[j].kind == (j % 2 == 0 ? FrictionEvent::kBreakaway : FrictionEvent::kStick));
    CHECK(log[j].joint == 0);
    CHECK(log[j].direction == 1);
    WARN(integrator_method_name(method) << " event " << j << ": t " << log[j].t << " s, closed form " << t_exact[j]
                                        << " s, error " << log[j].t - t_exact[j] << " s");
  }
  CHECK(plant->friction_mode(0) == 0);
  // Stuck since t_s2: q0 is the second sticking position.
  const double q_err = plant->state().q[0] - rig.q_s2;
  WARN(integrator_method_name(method) << ": q0 after the second stick " << plant->state().q[0] << " rad, closed form "
                                      << rig.q_s2 << " rad, error " << q_err << " rad");
  if (method != IntegratorMethod::kRk4) {
    // Located events: CVODE's tolerance on a w = 2000 rad/s slide (measured
    // up to 2.6e-12 s and 2.5e-12 rad, BDF; bounds 1e-10 s and 1e-11 rad).
    for (int j = 0; j < 4; ++j) CHECK(log[j].t == Approx(t_exact[j]).epsilon(0).margin(1e-10));
    CHECK(plant->state().q[0] == Approx(rig.q_s2).epsilon(0).margin(1e-11));
  } else {
    // RK4 sees each event at a step end, so each is late: a breakaway waits
    // for the next step end after its (already shifted) time, so the shift
    // grows by up to h a cycle; a stick comes the slide's shift later (the
    // choice a = v0 cancels the slide's own dependence on it to first order)
    // plus up to h to be seen. Bounds: h, 2 h, 2 h, 3 h (measured 0.50, 0.94,
    // 0.94, 1.38 h).
    const double late[4] = {h, 2 * h, 2 * h, 3 * h};
    for (int j = 0; j < 4; ++j) {
      CHECK(on_step_boundary(log[j].t, h));
      CHECK(log[j].t > t_exact[j] - 1e-12);
      CHECK(log[j].t < t_exact[j] + late[j]);
    }
    // The stuck position follows the anchor: a slide shifted by < 2 h ends
    // v0 x 2 h = 1.2e-4 rad further, plus the turn-back past the stick,
    // (s - 1) c / J h^2 / 2 = 6e-6 rad (measured 5.3e-5 rad; bound 1.3e-4 rad).
    CHECK(q_err > 0.0);
    CHECK(q_err < rig.v0 * 2 * h + (rig.s - 1) * rig.c / rig.J * h * h / 2);
  }
}

TEMPLATE_TEST_CASE_SIG("c+ and c- decelerate and hold a joint each in its own direction", "[friction]", ((int M), M),
                       0, 1, 2) {
  const auto method = static_cast<IntegratorMethod>(M);
  // One joint, J = 0.5 kg m^2, b = 0.2 N m s/rad (T = J / b = 2.5 s),
  // c+ = 0.3 N m, c- = 0.5 N m, s = 1.5: breakaway s c+ = 0.45 N m, s c- = 0.75 N m.
  const double cp = 0.3, cm = 0.5, T = kJ / kB;
  PlantOptions o = stick_slip(1.5);
  o.friction.coulomb_positive = joints({cp});
  o.friction.coulomb_negative = joints({cm});
  INFO(integrator_method_name(method));
  // Thrown at +-v0 with no torque, it slides against c = c+ (moving +) or
  // c- (moving -): J v' = -b v - c sign(v), so |v| = (v0 + c / b) e^(-t/T) - c / b,
  // at rest at t* = T ln(1 + b v0 / c), having gone T (v0 + c / b)(1 - e^(-t*/T)) - (c / b) t*.
  const double v0 = 1.0;
  for (int dir : {1, -1}) {
    const double c = dir > 0 ? cp : cm;
    const double t_stop = T * std::log(1 + kB * v0 / c);  // + 1.2771 s, - 0.8412 s
    const double q_stop = dir * (T * (v0 + c / kB) * (1 - std::exp(-t_stop / T)) - c / kB * t_stop);
    PlantState x0(1);
    x0.qd = joints({dir * v0});
    auto plant = make_plant(OneJointArm(kJ), settings_for(method), 0.0, x0, o);
    const std::vector<FrictionEvent> log = run_logging(*plant, 1500);
    INFO("direction " << dir);
    REQUIRE(log.size() == 1u);
    CHECK(log[0].kind == FrictionEvent::kStick);
    CHECK(log[0].direction == dir);
    CHECK(plant->friction_mode(0) == 0);
    WARN(integrator_method_name(method) << " dir " << dir << ": stop at " << log[0].t << " s, error "
                                        << log[0].t - t_stop << " s; q " << plant->state().q[0] << " rad, error "
                                        << plant->state().q[0] - q_stop << " rad");
    if (method != IntegratorMethod::kRk4) {
      // CVODE's tolerance over ~1000 restarts at ticks, as in the symmetric
      // case above: the velocity error at the stop, over the deceleration c / J,
      // is the time error (measured 1.4e-9 s and 2e-9 rad; bounds 1e-8 s, 1e-8 rad).
      CHECK(log[0].t == Approx(t_stop).epsilon(0).margin(1e-8));
      CHECK(plant->state().q[0] == Approx(q_stop).epsilon(0).margin(1e-8));
    } else {
      // At the first step end past t*, d = t - t* < h later. q* is the
      // turning point, so the slide law carried on past it comes back short of
      // q* by (c / J) d^2 / 2 (the viscous part adds b d / J ~ 4e-4 of that:
      // measured 2.63e-7 and 3.36e-7 rad, within 1e-3 of the formula; bound 1e-2).
      CHECK(on_step_boundary(log[0].t, 1e-3));
      const double d = log[0].t - t_stop;
      CHECK(d >= 0.0);
      CHECK(d < 1e-3);
      CHECK(plant->state().q[0] - q_stop == Approx(-dir * 0.5 * c / kJ * d * d).epsilon(1e-2));
    }
  }
  // At rest: 0.46 N m breaks it away forward (> s c+), -0.46 N m does not
  // move it backward (< s c-), -0.76 N m does (> s c-), and it slides back
  // as J v' = tau + c- - b v: v = -(0.76 - c-) / b (1 - e^(-t/T)).
  auto forward = make_plant(OneJointArm(kJ), settings_for(method), 0.0, PlantState(1), o);
  run(*forward, 0.46, 10);
  CHECK(forward->friction_mode(0) == 1);
  auto held = make_plant(OneJointArm(kJ), settings_for(method), 0.0, PlantState(1), o);
  run(*held, -0.46, 1000);
  CHECK(held->state().q[0] == 0.0);
  CHECK(held->friction_mode(0) == 0);
  auto back = make_plant(OneJointArm(kJ), settings_for(method), 0.0, PlantState(1), o);
  run(*back, -0.76, 1000);
  const double V = -(0.76 - cm) / kB, t = 1.0;
  CHECK(back->friction_mode(0) == -1);
  CHECK(back->state().qd[0] == Approx(V * (1 - std::exp(-t / T))).epsilon(0).margin(1e-8));
  CHECK(back->state().q[0] == Approx(V * (t - T * (1 - std::exp(-t / T)))).epsilon(0).margin(1e-8));
}
