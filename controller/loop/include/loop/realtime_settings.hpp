#pragma once
/// \file realtime_settings.hpp
/// Real-time settings of the loop thread, asked for by default like
/// ros2_control's controller manager does (SCHED_FIFO, locked memory), each
/// falling back with one warning where it is not permitted.

#include <functional>
#include <string>

namespace rrr {

struct RealtimeSettings {
  int fifo_priority = 50;       ///< SCHED_FIFO priority 1..99 for the loop thread; 0 = normal scheduling
  bool lock_memory = true;      ///< mlockall(MCL_CURRENT | MCL_FUTURE)
  int cpu = -1;                 ///< pin the loop thread to this CPU; -1 = any
  double spin_margin_us = 0.0;  ///< sleep until this long before each deadline, then spin, us
  bool low_timer_slack = true;  ///< prctl(PR_SET_TIMERSLACK, 1 ns) on the loop thread
};

/// Which of the asked-for settings the kernel granted (false where not asked).
struct RealtimeGrant {
  bool fifo = false;
  int fifo_priority = 0;
  bool memory_locked = false;
  bool pinned = false;
  bool low_timer_slack = false;
};

/// Applies `s` to the calling thread. Each setting that cannot be applied is
/// passed to `warn` at once (one line, no newline) and left as it was; by
/// default the warning goes to stderr. Start-up only (allocates).
RealtimeGrant apply_realtime_settings(const RealtimeSettings& s,
                                      const std::function<void(const std::string&)>& warn = {});

/// Gives the calling thread the loop's SCHED_FIFO priority and low timer
/// slack, nothing else (memory locking is process-wide, pinning is the
/// loop's), silently: for the I/O threads on the loop's path to and from a
/// robot, whose refusals the loop thread reports. Start-up only.
void apply_link_thread_priority(const RealtimeSettings& loop);

}  // namespace rrr
