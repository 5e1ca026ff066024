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
  static_assert(N <= kMaxJoints, "more joints than JointVector holds");

 public:
  using Model = ChainModel<N>;
  using Fixed = typename Model::JointVector;

  /// `name` is returned by name() ("puma560", "ur5"); `tool` is ^N T_tool.
  ChainArmModel(const Model& model, std::string name, const Transform& tool = Transform::Identity())
      : model_(model), name_(std::move(name)), tool_(tool), parameter_names_(make_parameter_names()) {}

  int dof() const noexcept override { return N; }
  const char* name() const noexcept override { return name_.c_str(); }
  const Model& model() const noexcept { return model_; }
  const Transform& tool() const noexcept { return tool_; }

  JointVector inverse_dynamics(const JointVector& q, const JointVector& qd,
                               const JointVector& qdd) const noexcept override {
    return rrr::inverse_dynamics(model_, data_, Fixed(q), Fixed(qd), Fixed(qdd));
  }
  JointVector forward_dynamics(const JointVector& q, const JointVector& qd,
                               const JointVector& tau) const noexcept override {
    return rrr::forward_dynamics(model_, data_, Fixed(q), Fixed(qd), Fixed(tau));
  }
  JointMatrix mass_matrix(const JointVector& q) const noexcept override {
    return rrr::mass_matrix(model_, data_, Fixed(q));
  }
  JointVector gravity_terms(const JointVector& q) const noexcept override {
    return rrr::gravity_terms(model_, data_, Fixed(q));
  }
  JointVector friction_terms(const JointVector& qd) const noexcept override {
    return model_.viscous_friction().cwiseProduct(Fixed(qd));
  }
  double potential_energy(const JointVector& q) const noexcept override {
    double u = 0.0;
    for_each_link_frame(q, [&](int i, const Matrix3& R, const Vector3& p) {
      u -= model_.bodies[i - 1].m * model_.gravity.dot(p + R * model_.bodies[i - 1].r);
    });
    return u;
  }
  TipPose tip_pose(const JointVector& q) const noexcept override {
    TipPose pose;
    for_each_link_frame(q, [&](int i, const Matrix3& R, const Vector3& p) {
      if (i == N) {
        pose.position = p + R * tool_.template topRightCorner<3, 1>();
        pose.orientation = Eigen::Quaterniond(R * tool_.template topLeftCorner<3, 3>());
        pose.orientation.normalize();
      }
    });
    return pose;
  }
  /// J_i = [z_i x (o_tool - o_i); z_i], z_i = ^0_i R e_z and o_i the origin of
  /// frame {i} (joint i turns about its own z after its placement).
  void tool_jacobian(const JointVector& q, ToolJacobian& J) const noexcept override {
    std::array<Vector3, N> z, o;
    Vector3 o_tool = Vector3::Zero();
    for_each_link_frame(q, [&](int i, const Matrix3& R, const Vector3& p) {
      z[i - 1] = R.col(2);
      o[i - 1] = p;
      if (i == N) o_tool = p + R * tool_.template topRightCorner<3, 1>();
    });
    J.resize(6, N);
    for (int i = 0; i < N; ++i) {
      J.template block<3, 1>(0, i) = z[i].cross(o_tool - o[i]);
      J.template block<3, 1>(3, i) = z[i];
    }
  }
  /// The base, the origins of frames {1}..{N}, and the tool.
  FrameOrigins frame_origins(const JointVector& q) const noexcept override {
    FrameOrigins f;
    f.count = N + 2;
    f.p[0].setZero();
    for_each_link_frame(q, [&](int i, const Matrix3& R, const Vector3& p) {
      f.p[i] = p;
      if (i == N) f.p[N + 1] = p + R * tool_.template topRightCorner<3, 1>();
    });
    return f;
  }
  JointMatrix coriolis_matrix(const JointVector& q, const JointVector& qd) const noexcept override {
    return rrr::coriolis_matrix(model_, data_, Fixed(q), Fixed(qd));
  }
  int parameter_count() const noexcept override { return kChainParameters<N>; }
  ParameterVector dynamic_parameters() const noexcept override { return rrr::dynamic_parameters(model_); }
  /// G_j^2 Jm_j, theta[10N + j] (regressor.hpp).
  int joint_inertia_parameter(int j) const noexcept override { return j >= 0 && j < N ? 10 * N + j : -1; }
  const char* parameter_name(int k) const noexcept override {
    return k >= 0 && k < kChainParameters<N> ? parameter_names_[static_cast<std::size_t>(k)].c_str() : "";
  }
  void regressor(const JointVector& q, const JointVector& qd, const JointVector& v, const JointVector& a,
                 Regressor& Y) const noexcept override {
    Y.resize(N, kChainParameters<N>);  // within the fixed capacity: no allocation
    rrr::regressor(model_, data_, Fixed(q), Fixed(qd), Fixed(v), Fixed(a), Y);
  }
  /// Each link's pseudo-inertia >= 0, G^2 Jm >= 0, B >= 0 (parameter_projection.hpp;
  /// margin: eigenvalues >= margin lambda_max for a link that is outside).
  using ArmModel::project_parameters;
  int project_parameters(ParameterVector& theta, double margin) const noexcept override {
    return rrr::project_chain_parameters<N>(theta, margin);
  }
  std::unique_ptr<ArmModel> clone() const override { return std::make_unique<ChainArmModel>(model_, name_, tool_); }

 private:
  // Calls f(i, ^0_i R, ^0 p_i) for i = 1..N, composing ^0_i T = ^0_{i-1} T ^{i-1}_i T
  // from the link transforms at q.
  template <typename F>
  void for_each_link_frame(const JointVector& q, F&& f) const noexcept {
    joint_transforms(model_, data_, Fixed(q));
    Matrix3 R = Matrix3::Identity();
    Vector3 p = Vector3::Zero();
    for (int i = 1; i <= N; ++i) {
      p += R * data_.P[i];
      R = R * data_.R[i];
      f(i, R, p);
    }
  }

  // "m_3 [kg]", ... in the order of rigid_body/regressor.hpp (joints counted from 1).
  static std::vector<std::string> make_parameter_names() {
    static const char* const link[10][2] = {{"m", "kg"},        {"mr_x", "kg m"},    {"mr_y", "kg m"},
                                            {"mr_z", "kg m"},   {"Ixx", "kg m^2"},   {"Ixy", "kg m^2"},
                                            {"Iyy", "kg m^2"},  {"Ixz", "kg m^2"},   {"Iyz", "kg m^2"},
                                            {"Izz", "kg m^2"}};
    std::vector<std::string> names;
    names.reserve(kChainParameters<N>);
    for (int k = 1; k <= N; ++k)
      for (const auto& e : link) names.push_back(std::string(e[0]) + "_" + std::to_string(k) + " [" + e[1] + "]");
    for (int k = 1; k <= N; ++k) names.push_back("G2Jm_" + std::to_string(k) + " [kg m^2]");
    for (int k = 1; k <= N; ++k) names.push_back("B_" + std::to_string(k) + " [N m s/rad]");
    return names;
  }

  Model model_;
  std::string name_;
  Transform tool_;
  std::vector<std::string> parameter_names_;
  mutable ChainData<N> data_;  // scratch of the algorithms; hence one instance per thread
};

}  // namespace rrr
