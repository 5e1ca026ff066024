#include "core/rrr_regressor.hpp"

#include <algorithm>
#include <cmath>

namespace rrr {

RrrParameterVector rrr_base_parameters(const RrrParameters& p) noexcept {
  RrrParameterVector theta;
  theta << p.I1 + p.L2 * p.L2 * (0.25 * p.m2 + p.m3),  // kg m^2
      0.5 * p.L3 * p.m3,                                 // kg m
      p.I2 + 0.25 * p.L3 * p.L3 * p.m3,                  // kg m^2
      p.I3,                                              // kg m^2
      (0.5 * p.m2 + p.m3) * p.L2,                        // kg m
      p.b1, p.b2, p.b3;                                  // N m s/rad
  return theta;
}

RrrRegressor rrr_regressor(const RrrParameters& p, const Vector3& q, const Vector3& qd, const Vector3& v,
                           const Vector3& a) noexcept {
  const double cd = std::cos(q[0] - q[1]), sd = std::sin(q[0] - q[1]);
  RrrRegressor Y = RrrRegressor::Zero();
  Y(0, 0) = a[0];
  // theta2 = m3 L3/2: M12 = L2 theta2 cd, C12 = L2 theta2 sd qd2, C21 = -L2 theta2 sd qd1, K2 = g theta2 cos q2.
  Y(0, 1) = p.L2 * (cd * a[1] + sd * qd[1] * v[1]);
  Y(1, 1) = p.L2 * (cd * a[0] - sd * qd[0] * v[0]) + p.g * std::cos(q[1]);
  Y(1, 2) = a[1];
  Y(2, 3) = a[2];
  Y(0, 4) = p.g * std::cos(q[0]);
  Y(0, 5) = v[0];
  Y(1, 6) = v[1];
  Y(2, 7) = v[2];
  return Y;
}

const char* rrr_parameter_name(int k) noexcept {
  static const char* const kNames[kRrrParameterCount] = {
      "theta1 = I1 + L2^2 (m2/4 + m3) [kg m^2]",
      "theta2 = L3 m3 / 2 [kg m]",
      "theta3 = I2 + L3^2 m3 / 4 [kg m^2]",
      "theta4 = I3 [kg m^2]",
      "theta5 = (m2/2 + m3) L2 [kg m]",
      "theta6 = b1 [N m s/rad]",
      "theta7 = b2 [N m s/rad]",
      "theta8 = b3 [N m s/rad]",
  };
  return k >= 0 && k < kRrrParameterCount ? kNames[k] : "";
}

int project_rrr_parameters(const RrrParameters& p, double* theta, double margin) noexcept {
  int active = 0;
  auto at_least = [&](int k, double lo) {
    if (theta[k] < lo) {  // NaN is left alone: its torque is the fault
      theta[k] = lo;
      ++active;
    }
  };
  at_least(0, kRrrInertiaFloor);
  at_least(2, kRrrInertiaFloor);
  at_least(3, kRrrInertiaFloor);
  at_least(1, 0.0);
  at_least(4, 0.0);
  for (int k = 5; k < kRrrParameterCount; ++k) at_least(k, 0.0);
  // det of M's upper 2 x 2 block is theta1 theta3 - (L2 theta2 cos delta)^2 >=
  // theta1 theta3 - (L2 theta2)^2: keep that strictly positive.
  const double bound = std::sqrt(theta[0] * theta[2]) / p.L2 * (1.0 - std::max(1e-9, margin));
  if (theta[1] > bound) {
    theta[1] = bound;
    ++active;
  }
  return active;
}

}  // namespace rrr
