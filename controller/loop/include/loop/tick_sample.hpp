#pragma once
/// \file tick_sample.hpp
/// One tick of the loop as it is handed to telemetry: fixed size, trivially
/// copyable, filled in place in the ring's slot by the real-time thread.

#include <cstdint>

#include "core/joint_vector.hpp"

namespace rrr {

struct TickSample {
  std::int64_t tick = 0;
  double t = 0.0;                     ///< sample time t_k, s
  std::int64_t utime = 0;             ///< wall clock at the tick, us since the epoch
  std::int32_t joints = 0;            ///< n: the first n entries of each joint array are used
  // Joint arrays, entry i for joint i + 1:
  double q[kMaxJoints], qd[kMaxJoints];          ///< measured at t_k: what the controller saw (rad, rad/s)
  double q_true[kMaxJoints], qd_true[kMaxJoints];  ///< the plant's true state at t_k (rad, rad/s)
  double qdd[kMaxJoints];                        ///< plant's link accelerations at t_k under tau, rad/s^2
  std::int32_t motors = 0;                       ///< n for flexible joints, else 0
  double theta[kMaxJoints], thetad[kMaxJoints];  ///< true motor angles and rates (flexible), rad, rad/s
  double q_d[kMaxJoints], qd_d[kMaxJoints], qdd_d[kMaxJoints];  ///< desired at t_k (rad, rad/s, rad/s^2)
  double tau_cmd[kMaxJoints], tau[kMaxJoints];  ///< commanded (before saturation) and applied torque, N m
  double error[kMaxJoints];           ///< tracking error q_d - q_true, rad
  double tip_position[3];             ///< tool frame origin in {0} at t_k, m
  double tip_orientation[4];          ///< tool frame orientation in {0}, unit quaternion (w, x, y, z)
  double wake_latency_ns = 0.0;       ///< wake time minus deadline, ns (0 offline)
  double compute_ns = 0.0;            ///< controller + plant + checks, ns
  std::int64_t overruns = 0;          ///< total so far
  std::int64_t dropped = 0;           ///< telemetry samples dropped so far
  std::int32_t steps = 0, rhs_evals = 0;  ///< integrator cost of this tick
  bool safe_stop = false;             ///< the loop's last sample: zero torque after a stop
};

}  // namespace rrr
