#pragma once
/// \file puma560_arm.hpp
/// The PUMA 560 (puma560_dynamics.hpp) as an ArmModel for the plant and the
/// controllers, optionally carrying a payload on link 6.

#include <memory>

#include "core/arm_model.hpp"
#include "core/rigid_body/chain_model.hpp"

namespace rrr {

/// Options of the PUMA 560 model (the configuration's "puma560" objects).
struct Puma560Options {
  bool motor_inertia = true;                      ///< add G^2 Jm to M's diagonal
  double payload_kg = 0.0;                        ///< point mass carried by link 6, kg (>= 0)
  Vector3 payload_com_m = Vector3(0, 0, 0.1);     ///< its position in frame {6}, m
  /// Every link's mass and inertia times this (not the motors'): a model
  /// that over- or underestimates the arm, for mass-mismatch studies.
  double mass_scale = 1.0;
};

/// Throws std::invalid_argument naming the option if one is out of range.
std::unique_ptr<ArmModel> make_puma560_arm(const Puma560Options& options = Puma560Options{});

}  // namespace rrr
