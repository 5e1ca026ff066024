#pragma once
/// \file symbolic_arm.hpp
/// An arm's inverse dynamics and link geometry as CasADi expressions (SX),
/// so that the planner's solver gets exact derivatives by automatic
/// differentiation. Built from the same RobotDescription the plant and the
/// controllers use (core/robot_description.hpp), by the same equations:
///   - the RRR arm (description.rrr_closed_form): the seed's closed form,
///       tau = M(q) qdd + V(q, qd) + K(q) + F(qd)        (core/rrr_dynamics.hpp)
///     in the seed's coordinates (q2 absolute);
///   - any other chain: recursive Newton-Euler, Craig eqs. 6.45-6.53
///       tau = M(q) qdd + c(q, qd) + g(q) + B qd         (core/rigid_body/inverse_dynamics.hpp)
///     with G^2 Jm qdd on each joint when motor inertia is on.
/// The tests compare both, at random states, with core's double-precision
/// models (tests/test_planner_model.cpp).
///
/// Units: q rad, qd rad/s, qdd rad/s^2, tau N m, positions m (frame {0}).

#include <casadi/casadi.hpp>
#include <vector>

#include "core/robot_description.hpp"

namespace rrr::planner {

/// tau(q, qd, qdd), n x 1, N m. q, qd, qdd are n x 1 symbols or expressions.
casadi::SX symbolic_inverse_dynamics(const RobotDescription& arm, const casadi::SX& q, const casadi::SX& qd,
                                     const casadi::SX& qdd);

/// The points the arm is drawn through, in {0} (m), as 3 x 1 expressions of
/// q: the RRR's shoulder, elbow and tip (its vertical plane, z = 0), or a
/// chain's base origin, the origins of frames {1}..{N} and the tool origin,
/// as ArmModel::frame_origins() gives them.
std::vector<casadi::SX> symbolic_frame_origins(const RobotDescription& arm, const casadi::SX& q);

}  // namespace rrr::planner
