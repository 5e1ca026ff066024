#pragma once
// Test helper: the shipped configurations (RRR default, PUMA 560), run in offline mode.
#include <atomic>
#include <cmath>
#include <vector>

#include "core/robot_description.hpp"
#include "loop/control_loop.hpp"

namespace rrr::test {

/// A shipped configuration, offline, without progress lines or a summary file.
inline LoopConfig shipped_config(const char* path) {
  LoopConfig c = load_loop_config(path);
  c.offline = true;
  c.progress = false;
  c.summary_path.clear();
  return c;
}

inline LoopConfig default_config() { return shipped_config(RRR_DEFAULT_CONFIG); }

/// The shipped PUMA 560 configuration, offline.
inline LoopConfig puma_config() { return shipped_config(RRR_PUMA_CONFIG); }

/// A 7-joint arm as data, built in code: the Franka Panda's kinematics in
/// Craig's modified DH (as Franka publishes them), link masses, centres of
/// mass and principal inertias of the order of Gaz et al. (2019)'s identified
/// values (rounded; plausible, not a calibrated model), and the Panda's joint
/// limits. No motor inertia (Jm = 0), no friction in the description.
inline RobotDescription seven_joint_arm() {
  const double h = M_PI / 2;
  const std::vector<DhLink> dh = {{0, 0, 0.333, 0},   {-h, 0, 0, 0},       {h, 0, 0.316, 0}, {h, 0.0825, 0, 0},
                                  {-h, -0.0825, 0.384, 0}, {h, 0, 0, 0}, {h, 0.088, 0, 0}};
  const double m[7] = {4.97, 0.647, 3.23, 3.59, 1.23, 1.67, 0.735};  // kg
  const Vector3 r[7] = {{0.0039, 0.0021, -0.0476}, {-0.0031, -0.0287, 0.0035}, {0.0275, 0.0392, -0.0666},
                        {-0.0532, 0.1043, 0.0274}, {-0.0120, 0.0411, -0.0384}, {0.0601, -0.0141, -0.0105},
                        {0.0105, -0.0043, 0.0617}};  // m, in frame {i}
  const Vector3 I[7] = {{0.703, 0.707, 0.0091}, {0.0079, 0.0281, 0.0260}, {0.0372, 0.0361, 0.0108},
                        {0.0259, 0.0195, 0.0283}, {0.0355, 0.0294, 0.0086}, {0.0020, 0.0043, 0.0054},
                        {0.0126, 0.0101, 0.0048}};  // kg m^2, principal, about the COM
  std::vector<DhLinkInertia> bodies(7);
  for (int i = 0; i < 7; ++i) {
    bodies[i].m = m[i];
    bodies[i].r = r[i];
    bodies[i].I = I[i].asDiagonal();
  }
  RobotDescription d = dh_description("seven_joint_test_arm", dh, bodies);
  const double q_lo[7] = {-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973};
  const double q_hi[7] = {2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973};
  const double qd[7] = {2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61};  // rad/s
  const double tau[7] = {87, 87, 87, 87, 12, 12, 12};                  // N m
  for (int i = 0; i < 7; ++i) {
    d.joints[i].q_min = q_lo[i];
    d.joints[i].q_max = q_hi[i];
    d.joints[i].qd_max = qd[i];
    d.joints[i].tau_max = tau[i];
  }
  return d;
}

/// The 7-joint arm's configuration, offline: from its ready pose through two
/// joint goals within its limits and back, 6 s of motion.
inline LoopConfig seven_joint_config() {
  LoopConfig c = loop_config_for(seven_joint_arm());
  JointVector ready(7);
  ready << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785;
  c.initial.q = ready;
  JointVector a(7), b(7);
  a << 0.5, -0.3, 0.4, -1.8, 0.3, 1.9, 0.2;
  b << -0.4, 0.2, -0.3, -2.6, -0.4, 1.2, 1.2;
  c.trajectory = {Waypoint{a, 2.0}, Waypoint{b, 2.0}, Waypoint{ready, 2.0}};
  c.duration_s = 6.0;
  c.offline = true;
  c.progress = false;
  return c;
}

inline LoopResult run_loop(const LoopConfig& c, SpscRing<TickSample>* ring = nullptr) {
  ControlLoop loop(c, ring);
  std::atomic<bool> stop{false};
  loop.run(stop);
  return loop.result();
}

/// run_loop with a ring large enough for every sample: the samples in tick
/// order (the safe-stop sample last, if any), and the result in `result`.
inline std::vector<TickSample> run_loop_samples(const LoopConfig& c, LoopResult* result = nullptr) {
  SpscRing<TickSample> ring(static_cast<std::size_t>(c.ticks()) + 16);
  const LoopResult r = run_loop(c, &ring);
  if (result) *result = r;
  std::vector<TickSample> out;
  TickSample s;
  while (ring.try_pop(s)) out.push_back(s);
  return out;
}

}  // namespace rrr::test
