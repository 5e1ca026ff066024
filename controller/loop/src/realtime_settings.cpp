#include "loop/realtime_settings.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace rrr {

RealtimeGrant apply_realtime_settings(const RealtimeSettings& s, const std::function<void(const std::string&)>& warn) {
  // Each warning is given as soon as its setting fails, not collected for later.
  auto say = [&warn](const std::string& text) {
    if (warn) {
      warn(text);
    } else {
      std::fprintf(stderr, "rrr_control: warning: %s\n", text.c_str());
    }
  };
  RealtimeGrant g;
  if (s.low_timer_slack) {
    if (prctl(PR_SET_TIMERSLACK, 1UL, 0, 0, 0) == 0) {
      g.low_timer_slack = true;
    } else {
      say("could not lower the timer slack (" + std::string(std::strerror(errno)) + "); wake-ups may be 50 us late");
    }
  }
  if (s.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      g.memory_locked = true;
    } else {
      say("mlockall failed (" + std::string(std::strerror(errno)) + "); memory may page");
    }
  }
  if (s.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(s.cpu, &set);
    const int rc = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
    if (rc == 0) {
      g.pinned = true;
    } else {
      say("could not pin the loop thread to CPU " + std::to_string(s.cpu) + " (" + std::strerror(rc) + ")");
    }
  }
  if (s.fifo_priority > 0) {
    sched_param sp{};
    sp.sched_priority = s.fifo_priority;
    const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    if (rc == 0) {
      g.fifo = true;
      g.fifo_priority = s.fifo_priority;
    } else {
      say("SCHED_FIFO priority " + std::to_string(s.fifo_priority) + " not permitted (" + std::strerror(rc) +
          "); running with normal scheduling");
    }
  }
  return g;
}

void apply_link_thread_priority(const RealtimeSettings& loop) {
  RealtimeSettings s;
  s.fifo_priority = loop.fifo_priority;
  s.lock_memory = false;
  s.low_timer_slack = loop.low_timer_slack;
  apply_realtime_settings(s, [](const std::string&) {});
}

}  // namespace rrr
