#pragma once
/// \file rrr_regressor.hpp
/// The base-parameter regressor of the seed's closed-form RRR dynamics
/// (rrr_dynamics.hpp), in the Slotine-Li form
///
///   M(q) a + C(q, qd) v + K(q) + F(v) = Y(q, qd, v, a) theta,
///
/// v a reference velocity (rad/s), a a reference acceleration (rad/s^2), C the
/// Christoffel factorisation of rrr::coriolis_matrix. v = qd, a = qdd gives
/// inverse_dynamics. The link lengths and g are known constants (geometry and
/// the site), not parameters: Y reads L2 and g; theta holds the rest.
///
/// Derivation, from the seed's Equations 1-3 (rrr_dynamics.hpp), with
/// delta = q1 - q2, cd = cos delta, sd = sin delta:
///   M11 = I1 + L2^2 (m2/4 + m3)                    -> theta1
///   M12 = (L2 L3 m3 / 2) cd = L2 (L3 m3 / 2) cd    -> L2 theta2
///   M22 = I2 + L3^2 m3 / 4                         -> theta3
///   M33 = I3                                       -> theta4
///   C   = L2 theta2 sd [0 qd2 0; -qd1 0 0; 0 0 0] (same constant as M12)
///   K1  = g (m2/2 + m3) L2 cos q1                  -> g theta5
///   K2  = g (L3 m3 / 2) cos q2                     -> g theta2
///   F   = (b1 v1, b2 v2, b3 v3)                    -> theta6..8
/// The seed's M12 constant L2 L3 m3 / 2 and its K2 constant L3 m3 / 2 are
/// one inertial parameter, the first moment m3 c3 of link 3 about the elbow
/// (kg m), times the known L2 or g: keeping both as separate entries would
/// give 9 entries tied by theta_M12 = L2 theta_K2, which an estimator would
/// not respect. Their Y columns are not linearly dependent (one is
/// acceleration/velocity terms, the other cos q2), so a rank test cannot find
/// this merge; it follows from the physics. With them merged, the 8 columns
///   Y = [ a1  L2 (cd a2 + sd qd2 v2)           0   0   g cos q1  v1  0   0  ]
///       [ 0   L2 (cd a1 - sd qd1 v1) + g cos q2 a2  0   0         0   v2  0  ]
///       [ 0   0                               0   a3  0         0   0   v3 ]
/// are linearly independent functions of the state (test_rrr_regressor:
/// full column rank over random states), so no smaller linear set exists:
///   theta1 = I1 + L2^2 (m2/4 + m3)   kg m^2  (link 2 about the shoulder, plus m3 at the elbow)
///   theta2 = L3 m3 / 2               kg m    (first moment of link 3 about the elbow)
///   theta3 = I2 + L3^2 m3 / 4        kg m^2  (link 3 about the elbow)
///   theta4 = I3                      kg m^2  (tool roll)
///   theta5 = (m2/2 + m3) L2          kg m    (first moment of links 2 and 3 about the shoulder)
///   theta6..8 = b1, b2, b3           N m s/rad
/// m1 and L1 (the pedestal) do not appear: it does not move.
///
/// Everything is fixed-size: no allocation (the real-time rule).

#include <Eigen/Core>

#include "core/rrr_dynamics.hpp"
#include "core/rrr_parameters.hpp"

namespace rrr {

/// p, the number of base parameters of the RRR closed form.
inline constexpr int kRrrParameterCount = 8;
using RrrParameterVector = Eigen::Matrix<double, kRrrParameterCount, 1>;
using RrrRegressor = Eigen::Matrix<double, 3, kRrrParameterCount>;

/// theta of `p` (units per entry above).
RrrParameterVector rrr_base_parameters(const RrrParameters& p) noexcept;

/// Y(q, qd, v, a), N m per unit of each theta entry. Reads only the known
/// constants p.L2 (m) and p.g (m/s^2).
RrrRegressor rrr_regressor(const RrrParameters& p, const Vector3& q, const Vector3& qd, const Vector3& v,
                           const Vector3& a) noexcept;

/// "theta1 = I1 + L2^2 (m2/4 + m3) [kg m^2]" etc., k in [0, 8); "" outside.
const char* rrr_parameter_name(int k) noexcept;

/// The least theta1, theta3, theta4 the projection keeps, kg m^2.
inline constexpr double kRrrInertiaFloor = 1e-12;

/// Moves `theta` (8 entries) onto the set a physical RRR arm has, in place:
///   theta1, theta3, theta4 >= kRrrInertiaFloor;  theta2, theta5, b1..b3 >= 0;
///   L2 theta2 < sqrt(theta1 theta3)   (theta1 >= L2^2 m3 and theta3 >= L3^2
///   m3 / 4 give theta1 theta3 >= (L2 theta2)^2 for any physical arm),
/// on which M(q) = [theta1, L2 theta2 cd, 0; L2 theta2 cd, theta3, 0; 0, 0,
/// theta4] is positive definite at every q. Each violated constraint is
/// enforced by moving that one entry to its bound (theta2 last, after the
/// inertias); with `margin` in [0, 1), theta2 goes to (1 - margin) times its
/// bound instead (an interior point). Returns how many it enforced; 0 =
/// unchanged. NaN entries are left as they are. Reads p.L2 (m).
int project_rrr_parameters(const RrrParameters& p, double* theta, double margin = 0.0) noexcept;

}  // namespace rrr
