#pragma once
/// \file loop_event.hpp
/// What the loop tells the non-real-time side: mode changes, applied
/// commands, and the end of the run (the final mode).

#include <cstdint>

namespace rrr {

/// The loop's mode; the values are those of status_t.mode.
enum class LoopMode : std::int8_t { kRunning = 1, kHolding = 2, kStopped = 3, kFault = 4, kEmergencyStopped = 5 };

struct LoopEvent {
  /// kCommandFailed: a queued command the loop could not apply (its
  /// trajectory did not build from the arm's state at that tick).
  enum Kind : std::int8_t { kModeChanged = 1, kCommandApplied = 2, kRunEnded = 3, kCommandFailed = 4 };
  Kind kind = kModeChanged;
  LoopMode mode = LoopMode::kRunning;
  std::int64_t tick = 0;
  std::int64_t seq = -1;           ///< the command applied or failed (kCommandApplied, kCommandFailed)
  const char* reason = nullptr;    ///< kCommandFailed: why (a string of static storage)
  bool planner_goal = false;       ///< the command was a planner goal (planner_goal_t), not a command_t
};

}  // namespace rrr
