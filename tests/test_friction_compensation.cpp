// Friction feed-forward (controller/friction_compensation.hpp): the torque
// it adds, from which velocity, and what it buys in closed loop on the PUMA
// 560 whose plant has Corke and Armstrong-Helouvry's friction.
#include <catch2/catch.hpp>

#include <memory>

#include "controller/friction_compensation.hpp"
#include "loop_fixtures.hpp"

using namespace rrr;

namespace {
// A law that commands a fixed torque, so the feed-forward is what changes.
class ConstantLaw final : public Controller {
 public:
  explicit ConstantLaw(JointVector tau) : tau_(std::move(tau)) {}
  JointVector compute(const DesiredState&, const PlantState&) noexcept override { return tau_; }
  const char* name() const noexcept override { return "constant"; }

 private:
  JointVector tau_;
};

JointFriction two_joint_model() {
  JointFriction f;
  f.model = FrictionModel::kSmooth;
  f.viscous = JointVector::Constant(2, 2.0);           // N m s/rad
  f.coulomb_positive = JointVector::Constant(2, 3.0);  // N m
  f.coulomb_negative = JointVector::Constant(2, 5.0);  // N m
  f.smooth_velocity = 0.1;                             // rad/s
  return f;
}

DesiredState desired(double qd0, double qd1) {
  DesiredState d{JointVector::Zero(2), JointVector::Zero(2), JointVector::Zero(2)};
  d.qd << qd0, qd1;
  return d;
}

double max_error(const LoopResult& r) { return r.err_max.maxCoeff(); }
}  // namespace

TEST_CASE("the feed-forward adds b v + c(v) tanh(v / v_eps), with each direction's Coulomb level",
          "[control][friction_compensation]") {
  JointVector tau0(2);
  tau0 << 1.0, -1.0;
  FrictionCompensatedController law(std::make_unique<ConstantLaw>(tau0), two_joint_model(),
                                    CompensationVelocity::kDesired);
  PlantState x(2);
  // By hand: v = 0.1: 2 (0.1) + 3 tanh(1) = 2.4847824678672947;
  //          v = -0.2: 2 (-0.2) - 5 tanh(2) = -5.220137900379084.
  const JointVector tau = law.compute(desired(0.1, -0.2), x);
  CHECK(tau[0] == Approx(1.0 + 2.4847824678672947).epsilon(1e-14));
  CHECK(tau[1] == Approx(-1.0 - 5.220137900379084).epsilon(1e-14));
  // At rest it adds nothing.
  CHECK(law.compute(desired(0.0, 0.0), x) == tau0);
  CHECK(std::string(law.name()) == "constant");
}

TEST_CASE("the feed-forward is evaluated at the velocity asked for: desired or measured",
          "[control][friction_compensation]") {
  const JointVector zero = JointVector::Zero(2);
  FrictionCompensatedController at_desired(std::make_unique<ConstantLaw>(zero), two_joint_model(),
                                           CompensationVelocity::kDesired);
  FrictionCompensatedController at_measured(std::make_unique<ConstantLaw>(zero), two_joint_model(),
                                            CompensationVelocity::kMeasured);
  PlantState x(2);
  x.qd << -0.2, 0.1;  // measured: the opposite of the desired rates below
  const DesiredState d = desired(0.1, -0.2);
  CHECK(at_desired.compute(d, x)[0] == Approx(2.4847824678672947).epsilon(1e-14));
  CHECK(at_measured.compute(d, x)[0] == Approx(-5.220137900379084).epsilon(1e-14));
  CHECK(at_measured.compute(d, x)[1] == Approx(2.4847824678672947).epsilon(1e-14));
}

TEST_CASE("on the PUMA with smooth friction, the exact model's feed-forward gives back the ideal plant's tracking, "
          "and a model 20 % off leaves a fifth of the error",
          "[control][friction_compensation][loop]") {
  LoopConfig ideal = test::puma_config();
  const double e_ideal = max_error(test::run_loop(ideal));

  LoopConfig plant_friction = ideal;
  plant_friction.plant_options.friction = puma560_friction(FrictionModel::kSmooth).resized(6);
  const double e_uncompensated = max_error(test::run_loop(plant_friction));

  auto compensated = [&](double scale) {
    LoopConfig c = plant_friction;
    LoopConfig::FrictionCompensationSettings fc;
    fc.model = puma560_friction(FrictionModel::kSmooth).resized(6);  // the same values as the plant's
    fc.model.viscous *= scale;
    fc.model.coulomb_positive *= scale;
    fc.model.coulomb_negative *= scale;
    fc.scale = scale;
    c.friction_compensation = fc;
    const LoopResult r = test::run_loop(c);
    REQUIRE(r.reason == StopReason::kCompleted);
    return max_error(r);
  };
  const double e_exact = compensated(1.0), e_low = compensated(0.8), e_high = compensated(1.2);
  WARN("max error: ideal " << e_ideal << ", friction uncompensated " << e_uncompensated << ", compensated x1.0 "
                           << e_exact << ", x0.8 " << e_low << ", x1.2 " << e_high << " rad");
  // Measured: 7.6e-6 ideal, 2.3e-2 uncompensated (3000x), 8.5e-6 exact (1.11x).
  // Bound 1.5x the ideal: margin 35 % over the measured 1.11.
  CHECK(e_uncompensated > 1000.0 * e_ideal);
  CHECK(e_exact < 1.5 * e_ideal);
  // Computed torque's error dynamics are linear in the torque it does not
  // model, M^-1 (f - f^), and f - f^ is 0.2 f either way: the error is a fifth
  // of the uncompensated one (measured 4.51e-3 both, ratio 5.0). Bound: 4-6.
  for (double e : {e_low, e_high}) {
    CHECK(e_uncompensated / e > 4.0);
    CHECK(e_uncompensated / e < 6.0);
  }
}
