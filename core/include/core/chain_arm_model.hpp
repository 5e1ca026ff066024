#pragma once
/// \file chain_arm_model.hpp
/// A chain of N revolute joints (chain_model.hpp: a placement, then a
/// rotation about z, per joint) as an ArmModel, by the
/// rigid-body algorithms: recursive Newton-Euler for tau (inverse_dynamics.hpp),
/// composite rigid body for M (mass_matrix.hpp), and both with a Cholesky
/// solve for qdd (forward_dynamics.hpp). Keeps its ChainData workspace, so
/// one instance serves one thread.
///
/// Potential energy U = -sum_i m_i a0 . p_i, with a0 the gravity vector and
/// p_i link i's centre of mass in {0} (zero at the base origin). Tool frame:
/// frame {N} times a fixed ^N T_tool (identity for a DH table; the tip link's
/// own frame for a URDF, whose axis was turned onto z).
///
/// The Christoffel C (rigid_body/coriolis_matrix.hpp) and the regressor with
/// its theta (rigid_body/regressor.hpp: 12N parameters, per link m, m r, I
/// about the link frame's origin, then G^2 Jm and B per joint).

#include <Eigen/Geometry>
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "core/arm_model.hpp"
#include "core/rigid_body/bias_terms.hpp"
#include "core/rigid_body/forward_dynamics.hpp"
#include "core/rigid_body/parameter_projection.hpp"
#include "core/rigid_body/regressor.hpp"

namespace rrr {

template <int N>
class ChainArmModel final : public ArmModel {
  static_assert(N >= 1 && N <= kMaxJoints, "1..kMaxJoints joints: what JointVector holds");

 public:
  using Model = ChainModel<N>;
  using Fixed = typename Model::JointVector;

  /// `name` is returned by name() ("puma560", "ur5"); `tool` is ^N T_tool.
  ChainArmModel(const Model& model, std::string name, const Transform& tool = Transform::Identity());

  int dof() const noexcept override { return N; }
  const char* name() const noexcept override { return name_.c_str(); }
  const Model& model() const noexcept { return model_; }
  const Transform& tool() const noexcept { return tool_; }

  JointVector inverse_dynamics(const JointVector& q, const JointVector& qd,
                               const JointVector& qdd) const noexcept override;
  JointVector forward_dynamics(const JointVector& q, const JointVector& qd,
                               const JointVector& tau) const noexcept override;
  JointMatrix mass_matrix(const JointVector& q) const noexcept override;
  JointVector gravity_terms(const JointVector& q) const noexcept override;
  JointVector friction_terms(const JointVector& qd) const noexcept override;
  double potential_energy(const JointVector& q) const noexcept override;
  TipPose tip_pose(const JointVector& q) const noexcept override;
  /// J_i = [z_i x (o_tool - o_i); z_i], z_i = ^0_i R e_z and o_i the origin of
  /// frame {i} (joint i turns about its own z after its placement).
  void tool_jacobian(const JointVector& q, ToolJacobian& J) const noexcept override;
  /// The base, the origins of frames {1}..{N}, and the tool.
  FrameOrigins frame_origins(const JointVector& q) const noexcept override;
  JointMatrix coriolis_matrix(const JointVector& q, const JointVector& qd) const noexcept override;
  int parameter_count() const noexcept override { return kChainParameters<N>; }
  ParameterVector dynamic_parameters() const noexcept override;
  /// G_j^2 Jm_j, theta[10N + j] (regressor.hpp).
  int joint_inertia_parameter(int j) const noexcept override { return j >= 0 && j < N ? 10 * N + j : -1; }
  const char* parameter_name(int k) const noexcept override {
    return k >= 0 && k < kChainParameters<N> ? parameter_names_[static_cast<std::size_t>(k)].c_str() : "";
  }
  void regressor(const JointVector& q, const JointVector& qd, const JointVector& v, const JointVector& a,
                 Regressor& Y) const noexcept override;
  /// Each link's pseudo-inertia >= 0, G^2 Jm >= 0, B >= 0 (parameter_projection.hpp;
  /// margin: eigenvalues >= margin lambda_max for a link that is outside).
  using ArmModel::project_parameters;
  int project_parameters(ParameterVector& theta, double margin) const noexcept override;
  std::unique_ptr<ArmModel> clone() const override;

 private:
  // Calls f(i, ^0_i R, ^0 p_i) for i = 1..N, composing ^0_i T = ^0_{i-1} T ^{i-1}_i T
  // from the link transforms at q.
  template <typename F>
  void for_each_link_frame(const JointVector& q, F&& f) const noexcept;
  // "m_3 [kg]", ... in the order of rigid_body/regressor.hpp (joints counted from 1).
  static std::vector<std::string> make_parameter_names();

  Model model_;
  std::string name_;
  Transform tool_;
  std::vector<std::string> parameter_names_;
  mutable ChainData<N> data_;  // scratch of the algorithms; hence one instance per thread
};

// The member definitions are in chain_arm_model.hxx, compiled once per N in
// rrr_core (core/CMakeLists.txt generates one translation unit each): the
// rigid-body algorithms are heavy templates, and every user of a chain would
// otherwise compile them again.
static_assert(kMaxJoints == 7, "one extern declaration per N = 1..kMaxJoints, and core/CMakeLists.txt's RANGE");
extern template class ChainArmModel<1>;
extern template class ChainArmModel<2>;
extern template class ChainArmModel<3>;
extern template class ChainArmModel<4>;
extern template class ChainArmModel<5>;
extern template class ChainArmModel<6>;
extern template class ChainArmModel<7>;

}  // namespace rrr
