#include "core/puma560.hpp"
#include "core/puma560_dynamics.hpp"
#include "core/puma560_arm.hpp"
#include "core/chain_arm_model.hpp"
#include "core/rigid_body/payload.hpp"

#include <cmath>
#include <stdexcept>

namespace rrr {

Puma560Chain puma560_chain() noexcept {
  constexpr double kDeg = M_PI / 180.0;
  constexpr double kMm = 1e-3;
  const std::array<DhLink, 6> links{{
      {0.0 * kDeg, 0.0 * kMm, 0.0 * kMm, 0.0, JointType::kRevolute},
      {-90.0 * kDeg, 0.0 * kMm, 243.5 * kMm, 0.0, JointType::kRevolute},
      {0.0 * kDeg, 431.8 * kMm, -93.4 * kMm, 0.0, JointType::kRevolute},
      {90.0 * kDeg, -20.3 * kMm, 433.1 * kMm, 0.0, JointType::kRevolute},
      {-90.0 * kDeg, 0.0 * kMm, 0.0 * kMm, 0.0, JointType::kRevolute},
      {90.0 * kDeg, 0.0 * kMm, 0.0 * kMm, 0.0, JointType::kRevolute},
  }};
  return Puma560Chain(links, DhConvention::kModified);
}

Puma560Model puma560_model(bool motor_inertia) noexcept {
  Puma560Model model;
  model.set_modified_dh(puma560_chain().links());
  // Armstrong, Khatib and Burdick (1986), via the Robotics Toolbox's mdl_puma560akb.
  const double m[6] = {0.0, 17.4, 4.8, 0.82, 0.34, 0.09};
  const Vector3 r[6] = {{0, 0, 0}, {0.068, 0.006, -0.016}, {0, -0.070, 0.014},
                        {0, 0, -0.019}, {0, 0, 0}, {0, 0, 0.032}};
  const Vector3 I[6] = {{0, 0, 0.35}, {0.13, 0.524, 0.539}, {0.066, 0.0125, 0.066},
                        {1.8e-3, 1.8e-3, 1.3e-3}, {0.3e-3, 0.3e-3, 0.4e-3}, {0.15e-3, 0.15e-3, 0.04e-3}};
  const double Jm[6] = {291e-6, 409e-6, 299e-6, 35e-6, 35e-6, 35e-6};
  const double G[6] = {-62.6111, 107.815, -53.7063, 76.0364, 71.923, 76.686};
  for (int i = 0; i < 6; ++i) {
    DhLinkInertia& b = model.bodies[i];
    b.m = m[i];
    b.r = r[i];
    b.I = I[i].asDiagonal();
    b.Jm = Jm[i];
    b.G = G[i];
    b.B = 0.0;
  }
  model.gravity = Vector3(0, 0, -9.81);
  model.motor_inertia = motor_inertia;
  return model;
}

std::array<Puma560Model::JointVector, 2> puma560_joint_limits() noexcept {
  constexpr double kDeg = M_PI / 180.0;
  Puma560Model::JointVector lo, hi;
  lo << -160, -45, -225, -110, -100, -266;
  hi << 160, 225, 45, 170, 100, 266;
  return {lo * kDeg, hi * kDeg};
}

Puma560Model::JointVector puma560_torque_limits() noexcept {
  // Armstrong, Khatib and Burdick (1986), Table 7, "Maximum Torque (N-m)".
  Puma560Model::JointVector t;
  t << 97.6, 186.4, 89.4, 24.2, 20.1, 21.3;
  return t;
}

std::unique_ptr<ArmModel> make_puma560_arm(const Puma560Options& options) {
  Puma560Model model = puma560_model(options.motor_inertia);
  if (!(std::isfinite(options.mass_scale) && options.mass_scale > 0)) {
    throw std::invalid_argument("mass_scale: must be finite and > 0");
  }
  for (auto& body : model.bodies) {
    body.m *= options.mass_scale;
    body.I *= options.mass_scale;
  }
  add_point_payload(model, 6, options.payload_kg, options.payload_com_m);
  return std::make_unique<ChainArmModel<6>>(model, "puma560");
}

}  // namespace rrr
