#pragma once
/// \file loop_channels.hpp
/// The loop's optional links to the outside, all preallocated rings or atomics.

#include <atomic>
#include <cstdint>

#include "loop/loop_command.hpp"
#include "loop/loop_event.hpp"
#include "loop/parameter_sample.hpp"
#include "loop/spsc_ring.hpp"
#include "loop/tick_sample.hpp"
#include "planner/plan_exchange.hpp"

namespace rrr {

struct LoopChannels {
  SpscRing<TickSample>* telemetry = nullptr;  ///< loop -> publisher
  SpscRing<LoopCommand>* commands = nullptr;  ///< command thread -> loop
  SpscRing<LoopEvent>* events = nullptr;      ///< loop -> publisher
  /// Set (to the command's seq, >= 0) by the command thread for an emergency
  /// stop; checked by the loop every tick, so it bypasses any full queue.
  std::atomic<std::int64_t>* emergency_stop = nullptr;
  /// Set by the loop once it takes no more commands (any thread may read it).
  std::atomic<bool>* commands_closed = nullptr;
  /// loop -> publisher: theta^ of the adaptive law, every
  /// parameter_sample_every(rate) ticks and after the last; unused by the other laws.
  SpscRing<ParameterSample>* parameters = nullptr;
  /// The planner thread (config.planner.enabled; both or neither): every
  /// planner period the loop hands over the measured state and follows the
  /// plans that come back. In real time it never waits for one (a late plan
  /// is applied when it arrives); offline it waits for the answer to the
  /// state just handed over, so two offline runs are bit-identical.
  SpscRing<planner::MeasuredState>* planner_states = nullptr;  ///< loop -> planner
  SpscRing<planner::PlanMessage>* plans = nullptr;             ///< planner -> loop
};

}  // namespace rrr
