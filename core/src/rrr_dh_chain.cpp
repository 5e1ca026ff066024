#include "core/rrr_dh_chain.hpp"

#include <cmath>

namespace rrr {

ChainModel<3> rrr_dh_chain(const RrrParameters& p) noexcept {
  ChainModel<3> m;
  m.set_modified_dh({{{0.0, 0.0, 0.0, 0.0, JointType::kRevolute},
                      {0.0, p.L2, 0.0, -M_PI / 2, JointType::kRevolute},
                      {-M_PI / 2, 0.0, 0.0, 0.0, JointType::kRevolute}}});
  m.bodies[0].m = p.m2;
  m.bodies[0].r = Vector3(p.L2 / 2, 0, 0);
  m.bodies[0].I = Vector3(0, 0, p.I1).asDiagonal();
  m.bodies[1].m = p.m3;
  m.bodies[1].r = Vector3(0, p.L3 / 2, 0);
  m.bodies[1].I = Vector3(0, 0, p.I2).asDiagonal();
  m.bodies[2].m = 0.0;
  m.bodies[2].I = Vector3(0, 0, p.I3).asDiagonal();
  m.gravity = Vector3(0, -p.g, 0);
  m.motor_inertia = false;
  return m;
}

Matrix3 rrr_absolute_from_relative() noexcept {
  Matrix3 A;
  A << 1, 0, 0, 1, 1, 0, 0, 0, 1;
  return A;
}

}  // namespace rrr
