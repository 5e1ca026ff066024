// Quintic rest-to-rest segments: endpoints, rest at the ends, derivatives
// consistent with the positions, hold after the end, bad input rejected.
#include <catch2/catch.hpp>
#include <vector>

#include "controller/trajectory.hpp"

using namespace rrr;

namespace {
QuinticTrajectory demo() {
  QuinticTrajectory t;
  const std::vector<Waypoint> w = {{Vector3(1, -1, 0.5), 2.0}, {Vector3(0, 0.5, -1), 1.5}};
  REQUIRE_FALSE(QuinticTrajectory::build(Vector3(0, 0, 0), 0.0, w, t).has_value());
  return t;
}
}  // namespace

TEST_CASE("each segment starts and ends at its waypoints, at rest", "[trajectory]") {
  const auto t = demo();
  for (double time : {0.0, 2.0, 3.5}) {
    const DesiredState d = t.evaluate(time);
    CHECK(d.qd.norm() < 1e-12);
    CHECK(d.qdd.norm() < 1e-9);
  }
  CHECK((t.evaluate(0.0).q - Vector3(0, 0, 0)).norm() < 1e-15);
  CHECK((t.evaluate(2.0).q - Vector3(1, -1, 0.5)).norm() < 1e-12);
  CHECK((t.evaluate(3.5).q - Vector3(0, 0.5, -1)).norm() < 1e-12);
  CHECK(t.end_time() == Approx(3.5));
}

TEST_CASE("the minimum-jerk profile passes the midpoint at half time", "[trajectory]") {
  // p(1/2) = 10/8 - 15/16 + 6/32 = 1/2; peak speed 15/8 delta / T.
  const auto t = demo();
  const DesiredState d = t.evaluate(1.0);
  CHECK((d.q - Vector3(0.5, -0.5, 0.25)).norm() < 1e-12);
  CHECK(d.qd[0] == Approx(15.0 / 8.0 / 2.0));
}

TEST_CASE("velocity and acceleration are the derivatives of position", "[trajectory]") {
  const auto t = demo();
  const double h = 1e-5;
  for (double time = 0.05; time < 3.45; time += 0.137) {
    const DesiredState d = t.evaluate(time);
    const Vector3 v = (t.evaluate(time + h).q - t.evaluate(time - h).q) / (2 * h);
    const Vector3 a = (t.evaluate(time + h).qd - t.evaluate(time - h).qd) / (2 * h);
    CHECK((d.qd - v).cwiseAbs().maxCoeff() < 1e-7);
    CHECK((d.qdd - a).cwiseAbs().maxCoeff() < 1e-6);
  }
}

TEST_CASE("after the last segment the last waypoint is held", "[trajectory]") {
  const auto t = demo();
  const DesiredState d = t.evaluate(100.0);
  CHECK(d.q == Vector3(0, 0.5, -1));
  CHECK(d.qd.isZero());
  CHECK(d.qdd.isZero());
  CHECK(QuinticTrajectory::hold(Vector3(1, 2, 3)).evaluate(5.0).q == Vector3(1, 2, 3));
}

TEST_CASE("non-positive or non-finite durations and non-finite goals are rejected", "[trajectory]") {
  QuinticTrajectory t;
  for (double bad : {0.0, -1.0, std::nan("")}) {
    const std::vector<Waypoint> w = {{Vector3(1, 0, 0), 1.0}, {Vector3(0, 0, 0), bad}};
    const auto err = QuinticTrajectory::build(Vector3::Zero(), 0.0, w, t);
    REQUIRE(err.has_value());
    CHECK(err->find("waypoint 1: duration") == 0);
  }
  const std::vector<Waypoint> w = {{Vector3(1, std::nan(""), 0), 1.0}};
  CHECK(QuinticTrajectory::build(Vector3::Zero(), 0.0, w, t).has_value());
  CHECK(QuinticTrajectory::build_rt(Vector3::Zero(), 0.0, w.data(), 1, t) != nullptr);
  std::vector<Waypoint> many(QuinticTrajectory::kMaxWaypoints + 1);
  CHECK(QuinticTrajectory::build(Vector3::Zero(), 0.0, many, t).has_value());
}
