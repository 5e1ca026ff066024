// The loop's one boundary to the arm (hardware/arm_interface.hpp): the loop
// reads the arm once and writes it once per tick, the torque it writes is
// within the limits and held over [t_k, t_{k+1}), and the controller cannot
// tell the simulated arm from any other arm that delivers the same states:
// a run through a forwarding arm is bit-identical to the default run.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "core/plant.hpp"
#include "hardware/simulated_arm.hpp"
#include "loop_fixtures.hpp"

using namespace rrr;
using namespace rrr::hardware;

namespace {

// Another implementation of the interface: it forwards to a simulated arm
// and records what the loop asked of it (the test's own record, not the
// loop's).
class RecordingArm final : public ArmInterface {
 public:
  explicit RecordingArm(std::unique_ptr<ArmInterface> inner, std::size_t capacity) : inner_(std::move(inner)) {
    calls.reserve(capacity);
  }
  ArmReading read(std::int64_t k, const std::atomic<bool>& stop) noexcept override {
    calls.push_back(Call{'r', k, 0.0, {}});
    return inner_->read(k, stop);
  }
  StepResult write(const JointVector& tau, double t_next) noexcept override {
    calls.push_back(Call{'w', -1, t_next, tau});
    return inner_->write(tau, t_next);
  }
  const PlantState& state() const noexcept override { return inner_->state(); }
  int friction_mode(int joint) const noexcept override { return inner_->friction_mode(joint); }

  struct Call {
    char what;
    std::int64_t k;
    double t_next;
    JointVector tau;
  };
  std::vector<Call> calls;

 private:
  std::unique_ptr<ArmInterface> inner_;
};

// An arm with its own clock (as a robot over the wire): read() returns the
// scripted ticks, jumping where states were skipped, then "lost". It
// forwards to a simulated arm for the states.
class PacingArm final : public ArmInterface {
 public:
  PacingArm(std::unique_ptr<ArmInterface> inner, std::vector<std::int64_t> ticks)
      : inner_(std::move(inner)), ticks_(std::move(ticks)) {}
  ArmReading read(std::int64_t k, const std::atomic<bool>& stop) noexcept override {
    asked.push_back(k);
    if (next_ >= ticks_.size()) {
      ArmReading r = inner_->read(k, stop);
      r.status = ArmReading::kLost;
      return r;
    }
    ArmReading r = inner_->read(k, stop);
    r.tick = ticks_[next_++];
    return r;
  }
  StepResult write(const JointVector& tau, double t_next) noexcept override {
    written.push_back(t_next);
    return inner_->write(tau, t_next);
  }
  const PlantState& state() const noexcept override { return inner_->state(); }
  bool paces_loop() const noexcept override { return true; }
  std::string stop_text() const override { return "scripted loss"; }
  std::vector<std::int64_t> asked;
  std::vector<double> written;

 private:
  std::unique_ptr<ArmInterface> inner_;
  std::vector<std::int64_t> ticks_;
  std::size_t next_ = 0;
};

std::unique_ptr<ArmInterface> simulated(const LoopConfig& c) {
  return std::make_unique<SimulatedArm>(make_plant(*c.plant_model(), c.integrator, 0.0, c.initial, c.plant_options),
                                        c.sensing, c.period_s(), c.faults.nan_state_tick);
}

// The shipped default with the sensors on (quantized, noisy, estimated
// rates), so that the sensors' reading is part of what must match.
LoopConfig noisy_default(double duration_s) {
  LoopConfig c = test::default_config();
  c.duration_s = duration_s;
  c.sensing.counts_per_rev = 4096;
  c.sensing.noise_std = 1e-5;
  c.sensing.velocity = VelocitySource::kBackwardDifference;
  c.sensing.velocity_cutoff_hz = 200;
  return c;
}

}  // namespace

TEST_CASE("the loop reads the arm at t_k and writes a saturated torque held until t_{k+1}, once each per tick") {
  const LoopConfig c = noisy_default(0.5);
  auto arm = std::make_unique<RecordingArm>(simulated(c), 4 * static_cast<std::size_t>(c.ticks()) + 8);
  RecordingArm* rec = arm.get();
  ControlLoop loop(c, LoopChannels{}, std::move(arm));
  loop.run(std::atomic<bool>{false});
  const std::int64_t n = c.ticks();
  REQUIRE(loop.result().ticks == n);
  REQUIRE(rec->calls.size() == static_cast<std::size_t>(2 * n));
  for (std::int64_t k = 0; k < n; ++k) {
    const auto& r = rec->calls[static_cast<std::size_t>(2 * k)];
    const auto& w = rec->calls[static_cast<std::size_t>(2 * k + 1)];
    REQUIRE(r.what == 'r');
    REQUIRE(r.k == k);
    REQUIRE(w.what == 'w');
    // Held until the next sample t_{k+1} = (k + 1) / rate (to a few ulp:
    // (k + 1) * T rounds differently), not from or to t_k.
    const double t_next = static_cast<double>(k + 1) / c.rate_hz;
    REQUIRE(std::abs(w.t_next - t_next) <= 4 * std::numeric_limits<double>::epsilon() * t_next);
    REQUIRE(w.tau.size() == c.dof());
    for (int i = 0; i < c.dof(); ++i) REQUIRE(std::abs(w.tau[i]) <= c.limits.tau_max[i]);
  }
}

TEST_CASE("a run through another arm delivering the same states is bit-identical to the default simulated arm") {
  const LoopConfig c = noisy_default(1.0);
  ControlLoop by_default(c, LoopChannels{});
  by_default.run(std::atomic<bool>{false});
  ControlLoop through(c, LoopChannels{},
                      std::make_unique<RecordingArm>(simulated(c), 4 * static_cast<std::size_t>(c.ticks()) + 8));
  through.run(std::atomic<bool>{false});
  const LoopResult& a = by_default.result();
  const LoopResult& b = through.result();
  REQUIRE(a.ticks == b.ticks);
  for (int i = 0; i < c.dof(); ++i) {
    CHECK(a.final_state.q[i] == b.final_state.q[i]);
    CHECK(a.final_state.qd[i] == b.final_state.qd[i]);
    CHECK(a.err_sq_sum[i] == b.err_sq_sum[i]);
    CHECK(a.peak_torque[i] == b.peak_torque[i]);
  }
}

TEST_CASE("the safe stop writes zero torque through the arm for one period after the stop tick") {
  LoopConfig c = noisy_default(0.5);
  c.faults.nan_torque_tick = 100;  // a fault: the loop stops at tick 100 and safe-stops
  auto arm = std::make_unique<RecordingArm>(simulated(c), 4 * static_cast<std::size_t>(c.ticks()) + 8);
  RecordingArm* rec = arm.get();
  ControlLoop loop(c, LoopChannels{}, std::move(arm));
  loop.run(std::atomic<bool>{false});
  REQUIRE(loop.result().reason == StopReason::kFault);
  REQUIRE(!rec->calls.empty());
  const auto& last = rec->calls.back();
  REQUIRE(last.what == 'w');
  REQUIRE(std::abs(last.t_next - 101.0 / c.rate_hz) <= 4 * std::numeric_limits<double>::epsilon() * last.t_next);
  REQUIRE(last.tau.isZero(0.0));
}

TEST_CASE("an arm that paces the loop sets its time: skipped states move k on, a lost arm ends the run with nothing written after",
          "[loop]") {
  LoopConfig c = test::default_config();
  c.duration_s = 0.5;
  auto arm = std::make_unique<PacingArm>(simulated(c), std::vector<std::int64_t>{0, 1, 2, 5, 6});
  PacingArm* p = arm.get();
  ControlLoop loop(c, LoopChannels{}, std::move(arm));
  loop.run(std::atomic<bool>{false});
  const LoopResult& r = loop.result();
  // Reads at k = 0, 1, 2, then 3 (answered by tick 5: k jumps), 6, and 7 (lost).
  CHECK(p->asked == std::vector<std::int64_t>{0, 1, 2, 3, 6, 7});
  // Each torque held to the tick after the state's: t = 1, 2, 3, 6, 7 ms; none after the loss.
  REQUIRE(p->written.size() == 5);
  const double expect_ms[5] = {1, 2, 3, 6, 7};
  for (int i = 0; i < 5; ++i) CHECK(std::abs(p->written[i] * 1e3 - expect_ms[i]) < 1e-9);
  CHECK(r.reason == StopReason::kArmLost);
  CHECK(r.ticks == 7);
  CHECK(r.fault == "the arm at tick 7: scripted loss");
  CHECK(r.overruns == 0);  // the arm's clock, not the loop's deadlines

  // A jump past the run's end completes it at its planned tick count.
  auto arm2 = std::make_unique<PacingArm>(simulated(c), std::vector<std::int64_t>{0, 1, 9999});
  PacingArm* p2 = arm2.get();
  ControlLoop loop2(c, LoopChannels{}, std::move(arm2));
  loop2.run(std::atomic<bool>{false});
  CHECK(loop2.result().reason == StopReason::kCompleted);
  CHECK(loop2.result().ticks == c.ticks());
  CHECK(p2->written.size() == 2);
}
