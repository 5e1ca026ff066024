#include "core/rigid_body/parameter_projection.hpp"

#include <Eigen/Eigenvalues>

namespace rrr {

// Compiled once here: the 4x4 eigen-decomposition is the heaviest template
// of the projection, and every chain size and test uses this one function.
bool project_link_parameters(double* pi, double floor, double margin) noexcept {
  const PseudoInertia J = pseudo_inertia(pi);
  if (!J.allFinite()) return false;
  // Inside with half the floor to spare: a J this function returned has
  // eigenvalues at the floor up to rounding, and must test inside next time.
  const Eigen::LLT<PseudoInertia> inside(J - 0.5 * floor * PseudoInertia::Identity());
  if (inside.info() == Eigen::Success) return false;
  const Eigen::SelfAdjointEigenSolver<PseudoInertia> eig(J);
  if (eig.info() != Eigen::Success) return false;
  const double least = std::max(floor, margin * eig.eigenvalues().maxCoeff());
  const PseudoInertia P =
      eig.eigenvectors() * eig.eigenvalues().cwiseMax(least).asDiagonal() * eig.eigenvectors().transpose();
  const Matrix3 Sigma = 0.5 * (P.topLeftCorner<3, 3>() + P.topLeftCorner<3, 3>().transpose());
  write_link_parameters(P(3, 3), P.topRightCorner<3, 1>(), Sigma.trace() * Matrix3::Identity() - Sigma, pi);
  return true;
}

}  // namespace rrr
