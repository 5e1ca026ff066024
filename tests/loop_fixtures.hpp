#pragma once
// Test helper: the shipped default configuration, run in batch mode.
#include <atomic>

#include "app/control_loop.hpp"

namespace rrr::test {

inline LoopConfig default_config() {
  LoopConfig c = load_loop_config(RRR_DEFAULT_CONFIG);
  c.batch = true;
  c.progress = false;
  c.summary_path.clear();
  return c;
}

inline LoopResult run_batch(const LoopConfig& c, SpscRing<TickSample>* ring = nullptr) {
  ControlLoop loop(c, ring);
  std::atomic<bool> stop{false};
  loop.run(stop);
  return loop.result();
}

}  // namespace rrr::test
