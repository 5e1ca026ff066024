// Homogeneous transforms: inverse, composition, the four DH factors.
#include <Eigen/Dense>
#include <catch2/catch.hpp>

#include "core/transform.hpp"

using rrr::Transform;
using rrr::Vector3;

TEST_CASE("a transform times its cheap inverse is the identity", "[transform]") {
  const Transform T = rrr::homogeneous(rrr::Rz(0.4) * rrr::Ry(-1.1) * rrr::Rx(2.0), Vector3(0.3, -1.2, 0.7));
  CHECK((T * rrr::inverse_transform(T) - Transform::Identity()).norm() < 1e-14);
  CHECK((rrr::inverse_transform(T) * T - Transform::Identity()).norm() < 1e-14);
  CHECK((rrr::inverse_transform(T) - T.inverse()).norm() < 1e-14);
}

TEST_CASE("a transform maps a point as R p + p_org", "[transform]") {
  const Transform T = rrr::homogeneous(rrr::Rz(M_PI / 2), Vector3(1, 2, 3));
  const Eigen::Vector4d p = T * Eigen::Vector4d(1, 0, 0, 1);
  CHECK((p.head<3>() - Vector3(1, 3, 3)).norm() < 1e-15);
  CHECK(p[3] == 1.0);
}

TEST_CASE("composition chains frames: A_T_C = A_T_B B_T_C", "[transform]") {
  const Transform AB = rrr::homogeneous(rrr::Rx(0.5), Vector3(0, 1, 0));
  const Transform BC = rrr::homogeneous(rrr::Rz(-0.2), Vector3(2, 0, 0));
  const Eigen::Vector4d p_c(0.1, 0.2, 0.3, 1);
  CHECK(((AB * BC) * p_c - AB * (BC * p_c)).norm() < 1e-15);
  CHECK((rrr::screw_dx(0.3) * rrr::screw_dx(0.2) - rrr::screw_dx(0.5)).norm() < 1e-15);
  CHECK((rrr::screw_dz(0.3) * rrr::screw_dz(-0.3) - Transform::Identity()).norm() < 1e-15);
}
