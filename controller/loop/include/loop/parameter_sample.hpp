#pragma once
/// \file parameter_sample.hpp
/// The adaptive law's estimate theta^ as the loop hands it to telemetry
/// (parameter_estimate_t): fixed size, trivially copyable, filled in place in
/// the ring's slot by the real-time thread. The names, the start, the gains
/// and the plant's truth do not change during a run; the publisher adds them.

#include <cstdint>

#include "core/arm_model.hpp"

namespace rrr {

struct ParameterSample {
  std::int64_t tick = 0;   ///< the tick whose update gave theta_hat (used from tick + 1); -1: none ran
  double t = 0.0;          ///< that tick's sample time, s
  std::int64_t utime = 0;  ///< wall clock at that tick, us since the epoch
  bool run_ended = false;  ///< the sample after the run's last tick: the final theta^
  std::int32_t count = 0;  ///< p: the first p entries of theta_hat are used
  double theta_hat[kMaxParameters];  ///< theta^, the controller model's order and units (ArmModel::parameter_name)
  std::int64_t projection_ticks = 0;       ///< ticks so far on which the projection acted
  std::int64_t projected_constraints = 0;  ///< constraints it enforced so far
};

/// Ticks between two parameter samples: round(rate / 100), at least 1 (every
/// 10 ms of simulated time at rates that are multiples of 100 Hz), so that a
/// 1 kHz PUMA loop hands over 100 samples of its 72 parameters a second
/// rather than 1000.
inline long parameter_sample_every(double rate_hz) noexcept {
  const long every = static_cast<long>(rate_hz / 100.0 + 0.5);
  return every < 1 ? 1 : every;
}

}  // namespace rrr
