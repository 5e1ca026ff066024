// The sliding-mode law (controller/sliding_mode.hpp), tick by tick:
//   tau = M^ a_r + C^ v_r + g^ + F^(v_r) - K sat(s / phi).
#include <catch2/catch.hpp>

#include <random>

#include "controller/sliding_mode.hpp"
#include "core/puma560_arm.hpp"
#include "core/rrr_arm_model.hpp"
#include "one_joint_arm.hpp"

using namespace rrr;

namespace {
// A random state on the reference (e = 0, e' = 0, so s = 0 and v_r = qd,
// a_r = qdd_d): the law must be the model's inverse dynamics there.
void check_on_the_reference_is_inverse_dynamics(const ArmModel& model) {
  const int n = model.dof();
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  // K is large: at s = 0 it must contribute nothing (sat(0) = 0, sign(0) = 0).
  for (double phi : {0.0, 0.3}) {
    SlidingModeController law(model, SlidingModeGains::uniform(n, 15.0, 50.0, phi));
    for (int trial = 0; trial < 20; ++trial) {
      DesiredState d{JointVector(n), JointVector(n), JointVector(n)};
      for (int i = 0; i < n; ++i) d.q[i] = u(rng), d.qd[i] = u(rng), d.qdd[i] = 3 * u(rng);
      PlantState x(n);
      x.q = d.q;
      x.qd = d.qd;
      const JointVector tau = law.compute(d, x);
      const JointVector id = model.inverse_dynamics(d.q, d.qd, d.qdd);
      INFO(model.name() << ", phi " << phi << ", trial " << trial << ": tau " << tau.transpose() << ", inverse dynamics "
                        << id.transpose());
      CHECK(law.sliding_variable(d, x).cwiseAbs().maxCoeff() == 0.0);
      CHECK((tau - id).cwiseAbs().maxCoeff() <= 1e-12 * (1.0 + id.cwiseAbs().maxCoeff()));
    }
  }
}
}  // namespace

TEST_CASE("on the reference (s = 0, e = 0) sliding mode is the RRR model's inverse dynamics", "[controller]") {
  check_on_the_reference_is_inverse_dynamics(RrrArmModel(RrrParameters{}));
}

TEST_CASE("on the reference (s = 0, e = 0) sliding mode is the PUMA 560 model's inverse dynamics", "[controller]") {
  check_on_the_reference_is_inverse_dynamics(*make_puma560_arm());
}

TEST_CASE("sliding mode on one joint: the hand computation inside and outside the boundary layer", "[controller]") {
  // J = 2 kg m^2, no gravity or friction, C = 0 (M is constant).
  // q = 0.1, qd = 0.3, q_d = 0, qd_d = 0.5, qdd_d = 1, lambda = 4:
  //   e = 0.1, e' = -0.2, s = -0.2 + 0.4 = 0.2 rad/s,
  //   a_r = 1 - 4 (-0.2) = 1.8 rad/s^2, so M a_r = 3.6 N m.
  const test::OneJointArm arm(2.0);
  DesiredState d{JointVector::Constant(1, 0.0), JointVector::Constant(1, 0.5), JointVector::Constant(1, 1.0)};
  PlantState x(1);
  x.q[0] = 0.1;
  x.qd[0] = 0.3;
  auto tau = [&](double k, double phi) {
    SlidingModeGains g = SlidingModeGains::uniform(1, 4.0, k, phi);
    return SlidingModeController(arm, g).compute(d, x)[0];
  };
  CHECK(SlidingModeController(arm, SlidingModeGains::uniform(1, 4.0, 1.0, 0.4)).sliding_variable(d, x)[0] ==
        Approx(0.2).epsilon(1e-14));
  CHECK(tau(0.0, 0.4) == Approx(3.6).epsilon(1e-14));        // no robust term
  CHECK(tau(1.0, 0.4) == Approx(3.6 - 0.5).epsilon(1e-14));  // inside the layer: sat = s / phi = 0.5
  CHECK(tau(1.0, 0.1) == Approx(3.6 - 1.0).epsilon(1e-14));  // outside: sat = 1
  CHECK(tau(1.0, 0.0) == Approx(3.6 - 1.0).epsilon(1e-14));  // phi = 0: K sign(s)
  // The other side of the surface: q = -0.1 gives e = -0.1, s = -0.6,
  // a_r = 1.8 still (it depends on e' only), sign(s) = -1.
  x.q[0] = -0.1;
  CHECK(tau(1.0, 0.0) == Approx(3.6 + 1.0).epsilon(1e-14));
  CHECK(tau(1.0, 1.2) == Approx(3.6 + 0.5).epsilon(1e-14));  // inside: -0.6 / 1.2
}

namespace {
// One joint of inertia J (kg m^2) with viscous friction b (N m s/rad), no
// gravity: tau = J qdd + b qd; M constant, so C = 0.
class ViscousJoint final : public ArmModel {
 public:
  ViscousJoint(double j, double b) : j_(j), b_(b) {}
  int dof() const noexcept override { return 1; }
  const char* name() const noexcept override { return "viscous_joint"; }
  JointVector inverse_dynamics(const JointVector&, const JointVector& qd, const JointVector& qdd) const noexcept override {
    return j_ * qdd + b_ * qd;
  }
  JointVector forward_dynamics(const JointVector&, const JointVector& qd, const JointVector& tau) const noexcept override {
    return (tau - b_ * qd) / j_;
  }
  JointMatrix mass_matrix(const JointVector&) const noexcept override { return JointMatrix::Constant(1, 1, j_); }
  JointMatrix coriolis_matrix(const JointVector&, const JointVector&) const noexcept override {
    return JointMatrix::Zero(1, 1);
  }
  JointVector gravity_terms(const JointVector&) const noexcept override { return JointVector::Zero(1); }
  JointVector friction_terms(const JointVector& qd) const noexcept override { return b_ * qd; }
  double potential_energy(const JointVector&) const noexcept override { return 0.0; }
  TipPose tip_pose(const JointVector&) const noexcept override { return {}; }
  void tool_jacobian(const JointVector&, ToolJacobian& J) const noexcept override { J.setZero(6, 1); }
  FrameOrigins frame_origins(const JointVector&) const noexcept override { return {}; }
  std::unique_ptr<ArmModel> clone() const override { return std::make_unique<ViscousJoint>(j_, b_); }

 private:
  double j_, b_;
};
}  // namespace

TEST_CASE("off the reference (e != 0) the friction term is taken at v_r = qd_d - lambda e, by hand", "[controller]") {
  // J = 2 kg m^2, b = 0.5 N m s/rad, lambda = 4 1/s, K = 0.
  // q = 0.1, qd = 0.3, q_d = 0, qd_d = 0.5, qdd_d = 1:
  //   e = 0.1, e' = -0.2, v_r = 0.5 - 4 (0.1) = 0.1 rad/s, a_r = 1 - 4 (-0.2) = 1.8 rad/s^2,
  //   tau = J a_r + b v_r = 3.6 + 0.05 = 3.65 N m
  // (with v_r = qd_d + lambda e it would be 3.6 + 0.45; with b qd, 3.75).
  const ViscousJoint arm(2.0, 0.5);
  DesiredState d{JointVector::Constant(1, 0.0), JointVector::Constant(1, 0.5), JointVector::Constant(1, 1.0)};
  PlantState x(1);
  x.q[0] = 0.1;
  x.qd[0] = 0.3;
  SlidingModeController law(arm, SlidingModeGains::uniform(1, 4.0, 0.0, 0.1));
  CHECK(law.compute(d, x)[0] == Approx(3.65).epsilon(1e-14));
}

TEST_CASE("off the reference on the RRR, C^ multiplies v_r and M^ a_r, with v_r and a_r by hand", "[controller]") {
  // K = 0, lambda = 5 1/s; q = (0.4, -0.3, 0.2), qd = (1.0, -0.8, 0.5) and
  // q_d = (0.3, -0.1, 0), qd_d = (0.6, -0.2, 0.1), qdd_d = (1, 2, -1):
  //   e = (0.1, -0.2, 0.2), e' = (0.4, -0.6, 0.4),
  //   v_r = qd_d - 5 e = (0.1, 0.8, -0.9) rad/s,  a_r = qdd_d - 5 e' = (-1, 5, -3) rad/s^2.
  // qd != v_r and q1 != q2 (C != 0), so C qd in place of C v_r, or F(qd) in
  // place of F(v_r), changes tau.
  RrrParameters p;
  p.b1 = 0.1, p.b2 = 0.2, p.b3 = 0.05;
  const RrrArmModel arm(p);
  DesiredState d{JointVector(3), JointVector(3), JointVector(3)};
  d.q << 0.3, -0.1, 0.0;
  d.qd << 0.6, -0.2, 0.1;
  d.qdd << 1.0, 2.0, -1.0;
  PlantState x(3);
  x.q << 0.4, -0.3, 0.2;
  x.qd << 1.0, -0.8, 0.5;
  const Vector3 v_r(0.1, 0.8, -0.9), a_r(-1.0, 5.0, -3.0);
  const Vector3 q(0.4, -0.3, 0.2), qd(1.0, -0.8, 0.5);
  const Vector3 expected = rrr::mass_matrix(p, q) * a_r + rrr::coriolis_matrix(p, q, qd) * v_r +
                           rrr::gravity_terms(p, q) + Vector3(0.1 * v_r[0], 0.2 * v_r[1], 0.05 * v_r[2]);
  SlidingModeController law(arm, SlidingModeGains::uniform(3, 5.0, 0.0, 0.1));
  const JointVector tau = law.compute(d, x);
  INFO("tau " << tau.transpose() << ", expected " << expected.transpose());
  for (int i = 0; i < 3; ++i) CHECK(tau[i] == Approx(expected[i]).epsilon(1e-13).margin(1e-15));
}

TEST_CASE("sat(s / phi) is linear inside the boundary layer, +-1 outside, and sign(s) for phi = 0", "[controller]") {
  CHECK(sliding_saturation(0.05, 0.1) == Approx(0.5));
  CHECK(sliding_saturation(-0.05, 0.1) == Approx(-0.5));
  CHECK(sliding_saturation(0.1, 0.1) == 1.0);
  CHECK(sliding_saturation(0.3, 0.1) == 1.0);
  CHECK(sliding_saturation(-7.0, 0.1) == -1.0);
  CHECK(sliding_saturation(1e-300, 0.0) == 1.0);
  CHECK(sliding_saturation(-1e-300, 0.0) == -1.0);
  CHECK(sliding_saturation(0.0, 0.0) == 0.0);
  CHECK(sliding_saturation(0.0, 0.1) == 0.0);
}

TEST_CASE("per joint: phi = 0 on one joint switches it, the others keep their layer", "[controller]") {
  // The RRR on the reference but for joint 2's velocity: s = (0, 0.01, 0).
  const RrrArmModel arm{RrrParameters{}};
  SlidingModeGains g = SlidingModeGains::uniform(3, 10.0, 2.0, 0.1);
  DesiredState d{JointVector::Constant(3, 0.2), JointVector::Zero(3), JointVector::Zero(3)};
  PlantState x(3);
  x.q = d.q;
  x.qd << 0.0, 0.01, 0.0;
  const JointVector base = SlidingModeController(arm, SlidingModeGains::uniform(3, 10.0, 0.0, 0.1)).compute(d, x);
  const JointVector layer = SlidingModeController(arm, g).compute(d, x);
  g.phi[1] = 0.0;
  const JointVector switching = SlidingModeController(arm, g).compute(d, x);
  CHECK(base[1] - layer[1] == Approx(2.0 * 0.01 / 0.1).epsilon(1e-10));  // K s / phi
  CHECK(base[1] - switching[1] == Approx(2.0).epsilon(1e-10));           // K sign(s)
  CHECK(layer[0] == base[0]);
  CHECK(switching[2] == base[2]);
}
