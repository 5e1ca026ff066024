// Elementary rotations: orthonormal, det +1, the right sense of rotation.
#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>

#include "core/rotation.hpp"

using rrr::Matrix3;
using rrr::Vector3;

TEST_CASE("Rx, Ry, Rz are orthonormal with determinant +1", "[rotation]") {
  for (double angle : {-3.0, -1.2, 0.0, 0.4, 1.5707963267948966, 2.9}) {
    for (const Matrix3& R : {rrr::Rx(angle), rrr::Ry(angle), rrr::Rz(angle)}) {
      CHECK((R.transpose() * R - Matrix3::Identity()).norm() < 1e-15);
      CHECK(R.determinant() == Approx(1.0).epsilon(1e-14));
    }
  }
}

TEST_CASE("a quarter turn maps each axis by the right-hand rule", "[rotation]") {
  const double h = M_PI / 2;
  // Rz(90): x -> y; Rx(90): y -> z; Ry(90): z -> x.
  CHECK((rrr::Rz(h) * Vector3::UnitX() - Vector3::UnitY()).norm() < 1e-15);
  CHECK((rrr::Rx(h) * Vector3::UnitY() - Vector3::UnitZ()).norm() < 1e-15);
  CHECK((rrr::Ry(h) * Vector3::UnitZ() - Vector3::UnitX()).norm() < 1e-15);
}

TEST_CASE("rotations about one axis compose by adding angles", "[rotation]") {
  CHECK((rrr::Rz(0.3) * rrr::Rz(0.5) - rrr::Rz(0.8)).norm() < 1e-15);
  CHECK((rrr::Rx(-0.7) * rrr::Rx(0.2) - rrr::Rx(-0.5)).norm() < 1e-15);
  CHECK((rrr::Ry(1.1).transpose() - rrr::Ry(-1.1)).norm() < 1e-15);
}
