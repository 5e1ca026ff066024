#include "lcm_bridge/message_mapping.hpp"

#include <cstring>

namespace rrr {
namespace {

std::vector<double> joints(const double* src, int n) { return std::vector<double>(src, src + n); }

}  // namespace

rrr_msgs::arm_state_t to_state_message(const TickSample& s) {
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
  std::memcpy(m.tip_position, s.tip_position, sizeof m.tip_position);
  std::memcpy(m.tip_orientation, s.tip_orientation, sizeof m.tip_orientation);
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
