#pragma once
/// \file chain_arm_model.hxx
/// The member definitions of ChainArmModel<N> (chain_arm_model.hpp), included
/// only by the translation units that instantiate it, once per N
/// (core/CMakeLists.txt); every other user links to those.

#include <array>
#include <memory>

#include "core/chain_arm_model.hpp"

namespace rrr {

template <int N>
ChainArmModel<N>::ChainArmModel(const Model& model, std::string name, const Transform& tool)
    : model_(model), name_(std::move(name)), tool_(tool), parameter_names_(make_parameter_names()) {}

template <int N>
JointVector ChainArmModel<N>::inverse_dynamics(const JointVector& q, const JointVector& qd,
                                               const JointVector& qdd) const noexcept {
  return rrr::inverse_dynamics(model_, data_, Fixed(q), Fixed(qd), Fixed(qdd));
}

template <int N>
JointVector ChainArmModel<N>::forward_dynamics(const JointVector& q, const JointVector& qd,
                                               const JointVector& tau) const noexcept {
  return rrr::forward_dynamics(model_, data_, Fixed(q), Fixed(qd), Fixed(tau));
}

template <int N>
JointMatrix ChainArmModel<N>::mass_matrix(const JointVector& q) const noexcept {
  return rrr::mass_matrix(model_, data_, Fixed(q));
}

template <int N>
JointVector ChainArmModel<N>::gravity_terms(const JointVector& q) const noexcept {
  return rrr::gravity_terms(model_, data_, Fixed(q));
}

template <int N>
JointVector ChainArmModel<N>::friction_terms(const JointVector& qd) const noexcept {
  return model_.viscous_friction().cwiseProduct(Fixed(qd));
}

// U = -sum_i m_i a0 . p_i (chain_arm_model.hpp).
template <int N>
double ChainArmModel<N>::potential_energy(const JointVector& q) const noexcept {
  double u = 0.0;
  for_each_link_frame(q, [&](int i, const Matrix3& R, const Vector3& p) {
    u -= model_.bodies[i - 1].m * model_.gravity.dot(p + R * model_.bodies[i - 1].r);
  });
  return u;
}

template <int N>
TipPose ChainArmModel<N>::tip_pose(const JointVector& q) const noexcept {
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

template <int N>
void ChainArmModel<N>::tool_jacobian(const JointVector& q, ToolJacobian& J) const noexcept {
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

template <int N>
FrameOrigins ChainArmModel<N>::frame_origins(const JointVector& q) const noexcept {
  FrameOrigins f;
  f.count = N + 2;
  f.p[0].setZero();
  for_each_link_frame(q, [&](int i, const Matrix3& R, const Vector3& p) {
    f.p[i] = p;
    if (i == N) f.p[N + 1] = p + R * tool_.template topRightCorner<3, 1>();
  });
  return f;
}

template <int N>
JointMatrix ChainArmModel<N>::coriolis_matrix(const JointVector& q, const JointVector& qd) const noexcept {
  return rrr::coriolis_matrix(model_, data_, Fixed(q), Fixed(qd));
}

template <int N>
ParameterVector ChainArmModel<N>::dynamic_parameters() const noexcept {
  return rrr::dynamic_parameters(model_);
}

template <int N>
void ChainArmModel<N>::regressor(const JointVector& q, const JointVector& qd, const JointVector& v,
                                 const JointVector& a, Regressor& Y) const noexcept {
  Y.resize(N, kChainParameters<N>);  // within the fixed capacity: no allocation
  rrr::regressor(model_, data_, Fixed(q), Fixed(qd), Fixed(v), Fixed(a), Y);
}

template <int N>
int ChainArmModel<N>::project_parameters(ParameterVector& theta, double margin) const noexcept {
  return rrr::project_chain_parameters<N>(theta, margin);
}

template <int N>
std::unique_ptr<ArmModel> ChainArmModel<N>::clone() const {
  return std::make_unique<ChainArmModel>(model_, name_, tool_);
}

template <int N>
template <typename F>
void ChainArmModel<N>::for_each_link_frame(const JointVector& q, F&& f) const noexcept {
  joint_transforms(model_, data_, Fixed(q));
  Matrix3 R = Matrix3::Identity();
  Vector3 p = Vector3::Zero();
  for (int i = 1; i <= N; ++i) {
    p += R * data_.P[i];
    R = R * data_.R[i];
    f(i, R, p);
  }
}

template <int N>
std::vector<std::string> ChainArmModel<N>::make_parameter_names() {
  static const char* const link[10][2] = {{"m", "kg"},       {"mr_x", "kg m"},   {"mr_y", "kg m"},
                                          {"mr_z", "kg m"},  {"Ixx", "kg m^2"},  {"Ixy", "kg m^2"},
                                          {"Iyy", "kg m^2"}, {"Ixz", "kg m^2"},  {"Iyz", "kg m^2"},
                                          {"Izz", "kg m^2"}};
  std::vector<std::string> names;
  names.reserve(kChainParameters<N>);
  for (int k = 1; k <= N; ++k)
    for (const auto& e : link) names.push_back(std::string(e[0]) + "_" + std::to_string(k) + " [" + e[1] + "]");
  for (int k = 1; k <= N; ++k) names.push_back("G2Jm_" + std::to_string(k) + " [kg m^2]");
  for (int k = 1; k <= N; ++k) names.push_back("B_" + std::to_string(k) + " [N m s/rad]");
  return names;
}

}  // namespace rrr
