#include "lcm_bridge/message_mapping.hpp"

#include <cstring>
#include <limits>

namespace rrr {
namespace {

std::vector<double> joints(const double* src, int n) { return std::vector<double>(src, src + n); }

std::vector<std::vector<double>> points(const FrameOrigins& f) {
  std::vector<std::vector<double>> out(static_cast<std::size_t>(f.count));
  for (int i = 0; i < f.count; ++i) out[static_cast<std::size_t>(i)] = {f.p[i].x(), f.p[i].y(), f.p[i].z()};
  return out;
}

}  // namespace

rrr_msgs::arm_state_t to_state_message(const TickSample& s) {
  TickFrames none;
  none.tip_position_des[0] = none.tip_position_des[1] = none.tip_position_des[2] =
      std::numeric_limits<double>::quiet_NaN();
  return to_state_message(s, none);
}

rrr_msgs::arm_state_t to_state_message(const TickSample& s, const TickFrames& frames) {
  rrr_msgs::arm_state_t m;
  m.utime = s.utime;
  m.tick = s.tick;
  m.t = s.t;
  const int n = s.joints;
  m.num_joints = n;
  m.q = joints(s.q, n);
  m.qd = joints(s.qd, n);
  m.q_true = joints(s.q_true, n);
  m.qd_true = joints(s.qd_true, n);
  m.num_motors = s.motors;
  m.theta = joints(s.theta, s.motors);
  m.thetad = joints(s.thetad, s.motors);
  m.qdd = joints(s.qdd, n);
  m.tau_cmd = joints(s.tau_cmd, n);
  m.tau = joints(s.tau, n);
  m.q_des = joints(s.q_d, n);
  m.qd_des = joints(s.qd_d, n);
  m.qdd_des = joints(s.qdd_d, n);
  m.error = joints(s.error, n);
  m.num_sliding = s.sliding_joints;
  m.sliding = joints(s.sliding, s.sliding_joints);
  m.num_disturbance = s.observer_joints;
  m.disturbance = joints(s.disturbance, s.observer_joints);
  m.disturbance_true = joints(s.disturbance_true, s.observer_joints);
  std::memcpy(m.tip_position, s.tip_position, sizeof m.tip_position);
  std::memcpy(m.tip_orientation, s.tip_orientation, sizeof m.tip_orientation);
  std::memcpy(m.tip_position_des, frames.tip_position_des, sizeof m.tip_position_des);
  m.num_frames = frames.at_true.count;
  m.frame_origins = points(frames.at_true);
  m.num_frames_measured = frames.measured.count;
  m.frame_origins_measured = points(frames.measured);
  m.safe_stop = s.safe_stop;
  return m;
}

rrr_msgs::loop_timing_t to_timing_message(const TickSample& s, double period_s) {
  rrr_msgs::loop_timing_t m;
  m.utime = s.utime;
  m.tick = s.tick;
  m.period_us = period_s * 1e6;
  m.wake_latency_us = s.wake_latency_ns * 1e-3;
  m.compute_us = s.compute_ns * 1e-3;
  m.overruns = s.overruns;
  m.telemetry_dropped = s.dropped;
  m.integrator_steps = s.steps;
  m.rhs_evals = s.rhs_evals;
  return m;
}

}  // namespace rrr
