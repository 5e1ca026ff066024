#pragma once
/// \file message_mapping.hpp
/// Loop samples to LCM messages, field by field (units are the same: SI,
/// with the timing message in microseconds as its fields say).

#include "loop/tick_sample.hpp"
#include "rrr_msgs/arm_state_t.hpp"
#include "rrr_msgs/loop_timing_t.hpp"

namespace rrr {

/// The arm state message of a tick, with the drawing's points `frames`
/// (TickDerivation::frames) in its frame fields.
rrr_msgs::arm_state_t to_state_message(const TickSample& s, const TickFrames& frames);
/// The same without frames (num_frames = num_frames_measured = 0, the
/// desired tip NaN): messages built in tests.
rrr_msgs::arm_state_t to_state_message(const TickSample& s);
/// The timing message of a tick; `period_s` in s.
rrr_msgs::loop_timing_t to_timing_message(const TickSample& s, double period_s);

}  // namespace rrr
