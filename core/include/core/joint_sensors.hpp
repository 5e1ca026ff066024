#pragma once
/// \file joint_sensors.hpp
/// What the controller sees of the plant: joint encoders and a velocity
/// estimate, never the true state.
///
///   position:  q_m = Delta k, k the last encoder edge that q + n crossed:
///              k = floor((q + n) / Delta) moving up, ceil(...) moving down,
///              unchanged within one count of k,  Delta = 2 pi / (N |G|)
///              N encoder counts per motor revolution, G the gear ratio (the
///              encoder sits on the motor, so the joint sees N |G| counts per
///              turn); n ~ Gaussian(0, sigma^2) from a seeded generator.
///   velocity:  the true rate, or the backward difference
///              v_raw,k = (q_m,k - q_m,k-1) / dt through a first-order low pass
///              v_k = v_k-1 + a (v_raw,k - v_k-1), a = 1 - exp(-2 pi f_c dt)
///              (f_c = 0: no filter, a = 1). The estimate starts at 0.
///
/// For flexible joints the motor angle theta and the link angle q are both
/// measured this way (motor encoder and link-side encoder of the same
/// resolution). Not round, and not floor alone: an incremental encoder
/// reports the last edge it passed, so the reading lags the motion by up to
/// one count in either direction, and depends on the direction of travel.
///
/// Deterministic for a given seed (std::mt19937_64 and the Box-Muller
/// transform written out here, not std::normal_distribution, whose algorithm
/// is the library's choice). measure() allocates nothing and cannot throw.
///
/// Units: rad, rad/s, Hz, s.

#include <cstdint>
#include <optional>
#include <random>
#include <string>

#include "core/plant.hpp"

namespace rrr {

enum class VelocitySource {
  kTrue,                ///< the plant's true rate (an ideal tachometer)
  kBackwardDifference,  ///< filtered backward difference of the measured angle
};

struct SensorSettings {
  long counts_per_rev = 0;       ///< N, encoder counts per motor revolution; 0 = no quantization
  JointVector gear_ratio;        ///< |G| per joint (motor turns per joint turn); empty = 1
  double noise_std = 0.0;        ///< sigma, Gaussian angle noise at the joint, rad; 0 = none
  std::uint64_t seed = 1;        ///< seed of the noise generator
  VelocitySource velocity = VelocitySource::kTrue;
  double velocity_cutoff_hz = 0.0;  ///< f_c of the low pass on the difference; 0 = none

  /// The controller sees the true state exactly.
  bool ideal() const noexcept {
    return counts_per_rev == 0 && noise_std == 0.0 && velocity == VelocitySource::kTrue;
  }
  /// Joint-side resolution of joint i, rad per count (0 without quantization).
  double resolution(int i) const noexcept;
};

/// Checks ranges (counts 0..2^31, gear ratios n entries > 0 or empty, noise
/// 0..1 rad, cut-off 0..1e6 Hz). The message names the field.
std::optional<std::string> validate(const SensorSettings& s, int n);

class JointSensors {
 public:
  /// For n joints sampled every dt seconds. Start-up only.
  JointSensors(const SensorSettings& settings, int n, double dt);

  /// The measured state for this tick from the true one (same shape: theta
  /// and thetad too for flexible joints). Advances the filter and the noise
  /// generator, so call it once per tick.
  PlantState measure(const PlantState& truth) noexcept;

  const SensorSettings& settings() const noexcept { return s_; }

 private:
  // The last edge an encoder crossed, in counts (whole numbers).
  struct Edge {
    double count = 0.0;
    bool primed = false;
  };
  double read_angle(int i, Edge& e, double angle) noexcept;
  double gaussian() noexcept;
  // One velocity estimator per measured angle: previous reading and estimate.
  struct Estimator {
    double last = 0.0, v = 0.0;
    bool primed = false;
  };
  double estimate(Estimator& e, double reading, double true_rate) noexcept;

  SensorSettings s_;
  int n_;
  double dt_;
  double alpha_;
  std::mt19937_64 rng_;
  bool has_spare_ = false;
  double spare_ = 0.0;
  Estimator link_[kMaxJoints], motor_[kMaxJoints];
  Edge link_edge_[kMaxJoints], motor_edge_[kMaxJoints];
};

}  // namespace rrr
