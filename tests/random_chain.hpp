#pragma once
/// \file random_chain.hpp
/// Random test arms shared by the dynamics tests: a 7-joint chain with
/// arbitrary placements (random proper rotations E_i and offsets p_i, as a
/// URDF gives them) and random physical bodies, so that no DH structure can
/// hide an error in the algorithms.

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "core/joint_vector.hpp"
#include "core/rigid_body/chain_model.hpp"

namespace rrr::test {

/// n joint values uniform in [-scale, scale] (rad, rad/s or rad/s^2).
inline JointVector random_joints(std::mt19937_64& rng, int n, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  JointVector v(n);
  for (int i = 0; i < n; ++i) v[i] = u(rng);
  return v;
}

/// Principal moments that satisfy the triangle inequality, in a random frame;
/// gravity off every axis. Masses 1.4-3 kg, COMs within 0.1 m, G 50.
inline ChainModel<7> random_seven_joint_chain(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.2, 1.0);
  ChainModel<7> m;
  for (int i = 0; i < 7; ++i) {
    const Vector3 axis = Vector3(u(rng), u(rng), u(rng)).normalized();
    m.joints[i].E = Eigen::AngleAxisd(M_PI * u(rng), axis).toRotationMatrix();
    m.joints[i].p = 0.3 * Vector3(u(rng), u(rng), u(rng));
    DhLinkInertia& b = m.bodies[i];
    b.m = 1.0 + 2.0 * pos(rng);
    b.r = 0.1 * Vector3(u(rng), u(rng), u(rng));
    const Vector3 l(pos(rng), pos(rng), pos(rng));
    const Matrix3 Q = Eigen::AngleAxisd(M_PI * u(rng), Vector3(u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
    b.I = 0.05 * Q * Vector3(l[1] + l[2], l[0] + l[2], l[0] + l[1]).asDiagonal() * Q.transpose();
    b.Jm = 1e-4 * pos(rng);
    b.G = 50.0;
    b.B = 0.1 * pos(rng);
  }
  m.gravity = Vector3(0.5, -1.0, -9.5);
  return m;
}

}  // namespace rrr::test
