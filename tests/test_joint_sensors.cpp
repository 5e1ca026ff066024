// Joint sensors (joint_sensors.hpp): encoder quantization through the gear
// ratio, seeded Gaussian noise, and the filtered backward-difference velocity.
#include <catch2/catch.hpp>
#include <cmath>

#include "core/joint_sensors.hpp"

using namespace rrr;

namespace {

PlantState state(double q, double qd) {
  PlantState x(1);
  x.q[0] = q;
  x.qd[0] = qd;
  return x;
}

}  // namespace

TEST_CASE("an ideal sensor passes the true state through unchanged", "[sensors]") {
  JointSensors s(SensorSettings{}, 1, 1e-3);
  const PlantState m = s.measure(state(0.123456789, -2.5));
  CHECK(m.q[0] == 0.123456789);
  CHECK(m.qd[0] == -2.5);
}

TEST_CASE("a motor encoder reads whole counts of 2 pi / (N |G|) at the joint", "[sensors]") {
  SensorSettings ss;
  ss.counts_per_rev = 1000;
  ss.gear_ratio = JointVector::Constant(1, 100.0);
  JointSensors s(ss, 1, 1e-3);
  // 1000 counts x 100 turns: 1e5 counts per joint turn, 6.2832e-5 rad each.
  // 0.5 rad is 7957.747 counts: the encoder reads 7957.
  CHECK(ss.resolution(0) == Approx(6.28318530718e-5).epsilon(1e-10));
  CHECK(s.measure(state(0.5, 0)).q[0] == Approx(7957 * 6.28318530718e-5).epsilon(1e-10));
  // -0.5 rad is -7957.747 counts: coming down from 0.5 rad the last edge
  // passed is -7957.
  CHECK(s.measure(state(-0.5, 0)).q[0] == Approx(-7957 * 6.28318530718e-5).epsilon(1e-10));
  // 0.50001 rad is 7957.906 counts: still 7957.
  CHECK(s.measure(state(0.50001, 0)).q[0] == s.measure(state(0.5, 0)).q[0]);
}

TEST_CASE("noise is Gaussian with the set deviation and repeats for a seed", "[sensors]") {
  SensorSettings ss;
  ss.noise_std = 1e-3;
  ss.seed = 42;
  JointSensors a(ss, 1, 1e-3), b(ss, 1, 1e-3);
  ss.seed = 43;
  JointSensors c(ss, 1, 1e-3);
  const int N = 40000;
  double sum = 0, sum_sq = 0, beyond_2sigma = 0;
  bool same = true, differs = false;
  for (int k = 0; k < N; ++k) {
    const double e = a.measure(state(0.3, 0)).q[0] - 0.3;
    same = same && b.measure(state(0.3, 0)).q[0] - 0.3 == e;
    differs = differs || c.measure(state(0.3, 0)).q[0] - 0.3 != e;
    sum += e;
    sum_sq += e * e;
    beyond_2sigma += std::abs(e) > 2e-3;
  }
  const double mean = sum / N, sd = std::sqrt(sum_sq / N - mean * mean);
  CHECK(std::abs(mean) < 4 * 1e-3 / std::sqrt(N));
  CHECK(sd == Approx(1e-3).epsilon(0.02));
  CHECK(beyond_2sigma / N == Approx(0.0455).margin(0.005));  // P(|z| > 2) for a normal law
  CHECK(same);
  CHECK(differs);
}

TEST_CASE("the backward difference of a ramp is its slope, and the filter reaches 1 - 1/e after one time constant",
          "[sensors]") {
  SensorSettings ss;
  ss.velocity = VelocitySource::kBackwardDifference;
  const double dt = 1e-3, slope = 0.7;
  JointSensors raw(ss, 1, dt);
  ss.velocity_cutoff_hz = 1000.0 / (2 * M_PI * 20);  // time constant 20 ticks
  JointSensors filtered(ss, 1, dt);
  CHECK(raw.measure(state(0, slope)).qd[0] == 0.0);  // no history yet: starts at 0
  filtered.measure(state(0, slope));
  double v_raw = 0, v_filtered = 0;
  for (int k = 1; k <= 20; ++k) {
    v_raw = raw.measure(state(slope * k * dt, slope)).qd[0];
    v_filtered = filtered.measure(state(slope * k * dt, slope)).qd[0];
  }
  CHECK(v_raw == Approx(slope).epsilon(1e-9));
  CHECK(v_filtered == Approx(slope * (1 - std::exp(-1.0))).epsilon(1e-9));
}

TEST_CASE("bad sensor settings are refused naming the field", "[sensors]") {
  SensorSettings ss;
  ss.gear_ratio = JointVector::Constant(2, 1.0);
  CHECK(validate(ss, 3).value_or("").find("gear_ratio: 2 entries for 3 joints") != std::string::npos);
  ss = SensorSettings{};
  ss.noise_std = std::nan("");
  CHECK(validate(ss, 3).value_or("").find("noise_std_rad") != std::string::npos);
  ss = SensorSettings{};
  ss.counts_per_rev = -1;
  CHECK(validate(ss, 3).value_or("").find("counts_per_rev") != std::string::npos);
  CHECK_FALSE(validate(SensorSettings{}, 3));
}

TEST_CASE("an encoder reports the last edge it crossed, so its reading depends on the direction of travel",
          "[sensors]") {
  SensorSettings ss;
  ss.counts_per_rev = 1000;  // G = 1: 2 pi / 1000 = 6.283185e-3 rad per count
  const double d = 2 * M_PI / 1000;
  JointSensors s(ss, 1, 1e-3);
  // Typed-in angles in counts and the edge an encoder reports for each.
  // Up from 0.2 to 3.7 counts: edges 1, 2, 3 crossed, reads 3.
  CHECK(s.measure(state(0.2 * d, 0)).q[0] == 0.0);
  CHECK(s.measure(state(3.7 * d, 0)).q[0] == Approx(3 * d).epsilon(1e-12));
  // Back down to 3.1: no edge crossed, still 3; to 2.5: edge 3 crossed
  // going down, so the last edge passed is 3 (floor would say 2).
  CHECK(s.measure(state(3.1 * d, 0)).q[0] == Approx(3 * d).epsilon(1e-12));
  CHECK(s.measure(state(2.5 * d, 0)).q[0] == Approx(3 * d).epsilon(1e-12));
  // On down to 1.9: edge 2 crossed, reads 2; then -0.3: edges 1 and 0, reads 0;
  // -1.2: edge -1, reads -1 (floor: -2).
  CHECK(s.measure(state(1.9 * d, 0)).q[0] == Approx(2 * d).epsilon(1e-12));
  CHECK(s.measure(state(-0.3 * d, 0)).q[0] == 0.0);
  CHECK(s.measure(state(-1.2 * d, 0)).q[0] == Approx(-1 * d).epsilon(1e-12));
  // Up again to -0.6: nothing crossed; to 0.4: edge 0 crossed, reads 0.
  CHECK(s.measure(state(-0.6 * d, 0)).q[0] == Approx(-1 * d).epsilon(1e-12));
  CHECK(s.measure(state(0.4 * d, 0)).q[0] == 0.0);
}
