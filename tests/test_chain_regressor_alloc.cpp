// No heap allocation in ChainArmModel::regressor and ::coriolis_matrix (the
// adaptive law calls them every tick): every allocation function is counted
// (tools/common/alloc_counter.hpp), so this binary is labelled alloc (not run
// under the sanitizers, which have their own allocator).
#include <catch2/catch.hpp>

#include "alloc_counter.hpp"
#include "core/chain_arm_model.hpp"
#include "core/motor_inertia_arm.hpp"
#include "core/robot_description.hpp"

using namespace rrr;

namespace {
// One PUMA state, v != qd (rad, rad/s, rad/s, rad/s^2).
struct PumaState {
  JointVector q, qd, v, a;
  PumaState() : q(6), qd(6), v(6), a(6) {
    q << 0.1, -0.4, 0.7, 1.0, -0.3, 0.2;
    qd << 0.5, -1.0, 0.3, 2.0, 0.1, -0.7;
    v << -0.2, 0.4, 1.1, -0.5, 0.9, 0.3;
    a << 1.0, 2.0, -3.0, 0.5, -1.5, 2.5;
  }
};
}  // namespace

TEST_CASE("the PUMA's regressor and Coriolis matrix allocate nothing", "[alloc][regressor]") {
  const auto arm = make_arm_model(puma560_description());
  const PumaState x;
  const JointVector &q = x.q, &qd = x.qd, &v = x.v, &a = x.a;
  Regressor Y;
  JointMatrix C;
  ParameterVector theta;
  arm->regressor(q, qd, v, a, Y);  // a first call outside the scope, as the loop's start-up does
  long regressor_count = -1, coriolis_count = -1, theta_count = -1, probe = -1;
  {
    test::AllocationScope scope;
    for (int i = 0; i < 100; ++i) arm->regressor(q, qd, v, a, Y);
    regressor_count = scope.count();
    for (int i = 0; i < 100; ++i) C = arm->coriolis_matrix(q, qd);
    coriolis_count = scope.count() - regressor_count;
    theta = arm->dynamic_parameters();
    theta_count = scope.count() - regressor_count - coriolis_count;
    // The counter is live in this scope (the test can fail).
    delete new int(1);
    probe = scope.count() - regressor_count - coriolis_count - theta_count;
  }
  CHECK(regressor_count == 0);
  CHECK(coriolis_count == 0);
  CHECK(theta_count == 0);
  CHECK(probe == 1);
  CHECK((Y * theta).norm() > 0.0);
  CHECK(C.norm() > 0.0);
}

TEST_CASE("MotorInertiaArm's regressor (B folded into the chain's) allocates nothing", "[alloc][regressor]") {
  const auto puma = make_arm_model(puma560_description());
  const MotorInertiaArm arm(*puma, JointVector::Constant(6, 0.2));
  const PumaState x;
  const JointVector &q = x.q, &qd = x.qd, &v = x.v, &a = x.a;
  Regressor Y;
  arm.regressor(q, qd, v, a, Y);  // a first call outside the scope, as the loop's start-up does
  long count = -1, probe = -1;
  {
    test::AllocationScope scope;
    for (int i = 0; i < 100; ++i) arm.regressor(q, qd, v, a, Y);
    count = scope.count();
    delete new int(1);  // the counter is live in this scope
    probe = scope.count() - count;
  }
  CHECK(count == 0);
  CHECK(probe == 1);
  CHECK(Y.cols() == 72);
  CHECK(Y.norm() > 0.0);
}
