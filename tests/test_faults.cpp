// Faults the loop survives or stops from: injected overruns (counted
// exactly, policy applied, phase kept), and the status it reports.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include "loop_fixtures.hpp"

using namespace rrr;

namespace {

// A slow real-time loop (50 Hz, RK4, 20 ms period): natural jitter, even under
// the sanitizers on a loaded machine, stays far below a period, so the
// overruns are the injected ones, whose ticks follow from the arithmetic.
LoopConfig realtime(double seconds, double rate_hz = 50.0) {
  LoopConfig c = test::default_config();
  c.offline = false;
  c.duration_s = seconds;
  c.rate_hz = rate_hz;
  c.integrator.method = IntegratorMethod::kRk4;
  return c;
}

// The ticks whose samples say they overran (the running count went up).
std::vector<std::int64_t> overrun_ticks(SpscRing<TickSample>& ring, std::vector<TickSample>& keep) {
  std::vector<std::int64_t> ticks;
  std::int64_t before = 0;
  TickSample s;
  while (ring.try_pop(s)) {
    if (s.overruns > before) ticks.push_back(s.tick);
    before = s.overruns;
    keep.push_back(s);
  }
  return ticks;
}

}  // namespace

TEST_CASE("injected delays overrun exactly the ticks they must, and no others", "[faults][overrun]") {
  // Period P = 20 ms; a tick overruns when it ends after its deadline + P.
  //  - ticks 20, 21, 22 each busy-wait 30 ms (1.5 P): tick 20 ends at D20 + 30;
  //    21 starts at once, 10 ms late, and ends at D21 + 40; 22 ends at D22 + 50;
  //    23 (no delay) starts 30 ms late and ends at D23 + 30 + its compute:
  //    overruns 20, 21, 22, 23. Tick 24 starts 10 ms late, ends in time.
  //  - ticks 60, 61 each busy-wait 8 ms (0.4 P): late in no sense, no overrun.
  LoopConfig c = realtime(2.0);
  c.faults.delays[0] = {20, 3, 30000};
  c.faults.delays[1] = {60, 2, 8000};
  SpscRing<TickSample> ring(1024);
  const LoopResult r = test::run_loop(c, &ring);
  std::vector<TickSample> samples;
  const auto ticks = overrun_ticks(ring, samples);
  REQUIRE(r.reason == StopReason::kCompleted);
  REQUIRE(samples.size() == 100);
  // A stall of the machine longer than a period could add an overrun
  // elsewhere; such a tick shows it in its own wake latency (> P / 2), and
  // only such a tick is excused. Every other tick must be exactly as computed.
  std::vector<std::int64_t> unexplained;
  for (const std::int64_t k : ticks) {
    const bool expected = k >= 20 && k <= 23;
    if (!expected && !(samples[static_cast<std::size_t>(k)].wake_latency_ns > 10e6)) unexplained.push_back(k);
  }
  for (const std::int64_t k : {20, 21, 22, 23}) {
    INFO("tick " << k);
    CHECK(std::find(ticks.begin(), ticks.end(), k) != ticks.end());
  }
  // Tick 24 starts 10 ms late by the delays alone; its own compute is far
  // below the other 10 ms of its period unless the machine stalled or the
  // ticks before ran slow (a sanitizer next to a spinning test: tick 23
  // started 40.5 ms late once). Such a start, > 5 ms beyond what the delays
  // explain, excuses an overrun of 24, as the P / 2 rule does for the others.
  for (const std::int64_t k : {24, 60, 61, 62}) {
    INFO("tick " << k << ", wake latency " << samples[static_cast<std::size_t>(k)].wake_latency_ns * 1e-6 << " ms");
    const double explained = k == 24 ? 10e6 : 0.0;
    if (samples[static_cast<std::size_t>(k)].wake_latency_ns > explained + 5e6) continue;
    CHECK(std::find(ticks.begin(), ticks.end(), k) == ticks.end());
  }
  CHECK(unexplained.empty());
  CHECK(r.overruns == static_cast<std::int64_t>(ticks.size()));
  CHECK(r.max_consecutive_overruns >= 4);
  // Phase kept: the ticks after the delays start late by the computed amounts.
  // These are lower bounds by construction (a tick cannot start before the
  // one before it ends): what fails if the loop reset its deadlines. Above
  // them, each late start also carries the delayed ticks' own work beyond
  // their 30 ms wait (compute_ns runs from wake to the end of the tick, wait
  // included), measured per tick: a few ms under the sanitizers on a loaded
  // machine. So the upper bounds check that a late tick starts straight
  // after the one before (no sleep between overrunning ticks), with 2 ms for
  // that hand-over (the telemetry hand-off and the next wake), above tick
  // 20's own start.
  auto extra_ns = [&](int from, int to) {  // work of ticks from..to beyond their 30 ms waits
    double e = 0.0;
    for (int k = from; k <= to; ++k) e += samples[static_cast<std::size_t>(k)].compute_ns - 30e6;
    return e;
  };
  INFO("ticks 20..22 worked " << extra_ns(20, 22) * 1e-6 << " ms beyond their waits");
  CHECK(samples[21].wake_latency_ns >= 10e6 - 0.1e6);
  const double late20 = samples[20].wake_latency_ns;  // tick 20's own start, the chain's origin
  CHECK(samples[21].wake_latency_ns < 10e6 + late20 + extra_ns(20, 20) + 2e6);
  CHECK(samples[23].wake_latency_ns >= 30e6 - 0.1e6);
  CHECK(samples[23].wake_latency_ns < 30e6 + late20 + extra_ns(20, 22) + 2e6);
  // ... and 20 ticks later the loop is back on its grid.
  CHECK(samples[45].wake_latency_ns < 5e6);
}

TEST_CASE("the overrun policy stops after N consecutive overruns", "[faults][overrun]") {
  LoopConfig c = realtime(2.0, 200.0);
  c.faults.delays[0] = {100, 10, 7500};  // 1.5 periods
  c.stop_after_consecutive_overruns = 4;
  const LoopResult r = test::run_loop(c);
  CHECK(r.reason == StopReason::kOverruns);
  CHECK(r.max_consecutive_overruns == 4);
  CHECK(r.ticks == 104);  // ticks 100..103 overran; the loop stopped after the fourth
  CHECK(r.fault == "4 consecutive overruns (limit 4)");
  CHECK(r.final_torque.isZero());
}

TEST_CASE("offline mode has no deadlines: injected delays are not overruns", "[faults][overrun]") {
  LoopConfig c = test::default_config();
  c.duration_s = 0.3;
  c.faults.delays[0] = {10, 5, 2000};
  const LoopResult r = test::run_loop(c);
  CHECK(r.reason == StopReason::kCompleted);
  CHECK(r.overruns == 0);
}

TEST_CASE("a fault is announced on the event ring as the final mode", "[faults]") {
  LoopConfig c = test::default_config();
  c.faults.nan_torque_tick = 50;
  SpscRing<LoopEvent> events(64);
  LoopChannels ch;
  ch.events = &events;
  ControlLoop loop(c, ch);
  std::atomic<bool> stop{false};
  loop.run(stop);
  LoopEvent e, last;
  bool any = false;
  while (events.try_pop(e)) {
    last = e;
    any = true;
  }
  REQUIRE(any);
  CHECK(last.kind == LoopEvent::kRunEnded);
  CHECK(last.mode == LoopMode::kFault);
  CHECK(last.tick == 50);
  CHECK(loop.result().fault == "non-finite commanded torque at tick 50");
}

TEST_CASE("a safe stop ends with a zero-torque sample and the state one period after it", "[faults][safe_stop]") {
  // A joint-1 position limit just inside the demo's first segment: q1 goes
  // 0 -> 0.8 rad, so q1 > 0.3 trips the limit on the way.
  LoopConfig c = test::default_config();
  c.limits.q_max[0] = 0.3;
  c.trajectory[0].q[0] = 0.29;  // the goal itself is inside the limit ...
  c.trajectory[1].q = Vector3(0.29, 0.2, 1.5);
  c.controller_robot.rrr_closed_form->m2 *= 1.5;  // ... but a wrong model overshoots it
  c.trajectory.resize(2);
  SpscRing<TickSample> ring(1 << 14);
  const LoopResult r = test::run_loop(c, &ring);
  REQUIRE(r.reason == StopReason::kFault);
  CHECK(r.fault.find("joint 1 position above q_max after tick") != std::string::npos);
  std::vector<TickSample> samples;
  TickSample s;
  while (ring.try_pop(s)) samples.push_back(s);
  REQUIRE(samples.size() == static_cast<std::size_t>(r.ticks) + 1);
  TickSample& last = samples.back();
  const TickSample& before = samples[samples.size() - 2];
  TickDerivation(*c.plant_model(), c.plant_options).fill(last);  // qdd, as the publisher computes it
  // The fault tick itself was published with its real torque, then the safe stop.
  CHECK_FALSE(before.safe_stop);
  CHECK(before.q[0] <= 0.3);
  CHECK(last.safe_stop);
  CHECK(last.tick == r.ticks);
  for (int i = 0; i < 3; ++i) {
    CHECK(last.tau[i] == 0.0);
    CHECK(last.tau_cmd[i] == 0.0);
  }
  CHECK(last.q[0] > 0.3);  // the state that tripped the limit
  CHECK(r.safe_stop);
  CHECK(r.final_torque.isZero());
  // The final state is one period after the zero torque, by Taylor to second
  // order, q + qd dt + qdd dt^2 / 2 with the sample's zero-torque qdd (the
  // third-order rest is below 1e-7 rad); not the sample's own state.
  const double dt = c.period_s();
  for (int i = 0; i < 2; ++i) {
    INFO("joint " << i);
    CHECK(r.final_state.q[i] != last.q[i]);
    CHECK(r.final_state.q[i] == Approx(last.q[i] + last.qd[i] * dt + 0.5 * last.qdd[i] * dt * dt).margin(1e-7));
  }
}

TEST_CASE("a stop by signal publishes the zero-torque sample too: completion does not", "[faults][safe_stop]") {
  LoopConfig c = test::default_config();
  c.duration_s = 0.2;
  SpscRing<TickSample> ring(1 << 10);
  {
    const LoopResult r = test::run_loop(c, &ring);
    CHECK(r.reason == StopReason::kCompleted);
    CHECK_FALSE(r.safe_stop);
    CHECK(ring.size() == 200);
    TickSample s;
    while (ring.try_pop(s)) CHECK_FALSE(s.safe_stop);
  }
  ControlLoop loop(c, &ring);
  std::atomic<bool> stop{true};  // a signal before the first tick
  loop.run(stop);
  CHECK(loop.result().reason == StopReason::kSignal);
  CHECK(loop.result().ticks == 0);
  REQUIRE(ring.size() == 1);
  TickSample s;
  ring.try_pop(s);
  CHECK(s.safe_stop);
  CHECK(s.tick == 0);
  CHECK(s.tau[0] == 0.0);
  CHECK(loop.result().safe_stop);
}

TEST_CASE("the loop itself stops within a period of the stop request, plus its wake latency", "[faults][signal]") {
  // In process: a real-time loop at 200 Hz (5 ms period) is asked to stop at
  // a known instant. The loop checks the flag on waking, so the first tick to
  // wake after the request is the stop: no tick wakes after it and runs on,
  // and run() returns one period at most after the request, plus that tick's
  // wake latency (its lateness on the loop's own clock), plus the safe stop's
  // work. Measured over 40 runs on a 2-core machine at load 4.5-7: 0.92 to
  // 4.9 ms from the request to the return (p50 2.56 ms); over 150 earlier
  // runs the stop tick was at most 0.47 ms late, the safe stop and return
  // took 62-84 us.
  // Bounds: the period plus the stop tick's lateness plus 5 ms (for a stall
  // of a loaded machine under the sanitizers: test_faults' tick-latency bound
  // above); 1 ms of slack between the loop's wall clock (utime) and the test's.
  LoopConfig c = test::default_config();
  c.offline = false;
  c.duration_s = 10.0;
  c.rate_hz = 200.0;
  SpscRing<TickSample> ring(1 << 12);  // 10 s at 200 Hz: the ring never fills in 0.3 s
  ControlLoop loop(c, &ring);
  std::atomic<bool> stop{false};
  auto wall_us = [] {
    return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
        .count();
  };
  std::chrono::steady_clock::time_point t_returned;
  std::thread rt([&] {
    loop.run(stop);
    t_returned = std::chrono::steady_clock::now();
  });
  // 60.5 periods: the request lands mid-period (the ticks fall on the whole
  // periods after start-up), so a tick that woke after it and ran on would be
  // 2.5 ms past it, beyond the clocks' slack.
  std::this_thread::sleep_for(std::chrono::microseconds(302500));
  const std::int64_t request_us = wall_us();
  const auto t_stop = std::chrono::steady_clock::now();
  stop.store(true);
  const std::int64_t stored_us = wall_us();
  rt.join();
  const double ms = std::chrono::duration<double, std::milli>(t_returned - t_stop).count();
  TickSample s, last{}, safe{};
  while (ring.try_pop(s)) (s.safe_stop ? safe : last) = s;
  REQUIRE(safe.safe_stop);
  // The stop tick's deadline: the last running tick's (its wake minus its
  // latency) plus a period; its lateness: the safe stop's start after it.
  const double stop_deadline_us = static_cast<double>(last.utime) - last.wake_latency_ns / 1e3 + 5000.0;
  const double lateness_ms = std::max(0.0, (static_cast<double>(safe.utime) - stop_deadline_us) / 1e3);
  WARN("stop request to the loop's return: " << ms << " ms (period 5 ms; the stop tick " << lateness_ms
                                              << " ms late)");
  CHECK(loop.result().reason == StopReason::kSignal);
  CHECK(safe.tick == last.tick + 1);
  CHECK(last.utime <= stored_us + 1000);    // the last running tick woke before the request
  CHECK(safe.utime >= request_us - 1000);   // the stop came after it
  CHECK(ms < 5.0 + lateness_ms + 5.0);
}

TEST_CASE("loop.profile_plant splits each tick: an injected delay shows in the loop's own time, never in the plant's",
          "[faults][overrun]") {
  // The delay is busy-waited after the plant's step, inside the tick's
  // compute: loop_own (compute less the plant's step, tick by tick) holds
  // it whole, the plant's histogram does not.
  LoopConfig c = test::default_config();
  c.duration_s = 0.5;
  c.profile_plant = true;
  c.faults.delays[0] = {100, 2, 20000};  // ticks 100 and 101, 20 ms each
  const LoopResult r = test::run_loop(c);
  REQUIRE(r.reason == StopReason::kCompleted);
  REQUIRE(r.compute.count() == 500);
  CHECK(r.plant.count() == 500);
  CHECK(r.loop_own.count() == 500);
  INFO("max: compute " << r.compute.max_ns() * 1e-6 << " ms, plant " << r.plant.max_ns() * 1e-6 << " ms, own "
                       << r.loop_own.max_ns() * 1e-6 << " ms");
  CHECK(r.loop_own.max_ns() >= 20e6);
  CHECK(r.plant.max_ns() < 20e6);
  // Tick by tick compute = plant + own, so the exact means add up (to the
  // sums' rounding).
  CHECK(std::abs(r.compute.mean_ns() - r.plant.mean_ns() - r.loop_own.mean_ns()) < 1e-9 * r.compute.mean_ns());
  // Without profiling there is nothing to split.
  c.profile_plant = false;
  const LoopResult plain = test::run_loop(c);
  CHECK(plain.loop_own.count() == 0);
}
