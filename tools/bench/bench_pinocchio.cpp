// bench_pinocchio: our rigid-body dynamics (core/rigid_body, fixed-size)
// against Pinocchio 4.1 on the same arms, in the same run:
//   - the PUMA 560, built in code for Pinocchio (its modified-DH placements);
//   - the UR5 and the Panda (shipped_description: example-robot-data's URDFs),
//     which Pinocchio loads with its own URDF parser (pinocchio::urdf::buildModel)
//     and reduces to our chain with buildReducedModel, every joint off
//     base..tip (the Panda's fingers) locked at 0;
//   - with --check also tests/urdf/two_joint_offaxis.urdf (unaligned axes, a
//     continuous joint, a revolute and a prismatic joint off the chain).
// First both are checked to agree at random states: M, c, g, inverse and
// forward dynamics, the Christoffel C (computeCoriolisMatrix), the regressor
// (computeJointTorqueRegressor: Y theta, and on the PUMA Y entry by entry),
// the frames and the tip pose, to 1e-12 (see Tolerance).
// Then RNEA, the regressor, C, CRBA and forward dynamics (ours CRBA + LLT,
// Pinocchio ABA) are timed in alternating rounds and the ratios
// ours/Pinocchio printed.
//
//   bench_pinocchio [--repeats N] [--json FILE]   agreement, then the timing table
//   bench_pinocchio --check [--states N]          agreement only; exit 1 on a disagreement
// Built when the PyPI wheel pin==4.1.0 is in .venv (`tools/install_deps.sh
// --with-pinocchio`); Pinocchio's algorithm templates are instantiated here,
// with our flags; only its URDF parser library (libpinocchio_parsers) is linked.
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/algorithm/model.hpp>
#include <pinocchio/algorithm/regressor.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>
#include <pinocchio/parsers/urdf.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench_common.hpp"
#include "core/chain_arm_model.hpp"
#include "core/puma560_dynamics.hpp"
#include "core/rigid_body/bias_terms.hpp"
#include "core/rigid_body/forward_dynamics.hpp"
#include "core/rigid_body/inverse_dynamics.hpp"
#include "core/rigid_body/mass_matrix.hpp"
#include "core/rigid_body/regressor.hpp"
#include "core/robot_description.hpp"
#include "description/load_robot.hpp"

using namespace rrr;
namespace pin = pinocchio;

namespace {

// Tolerance of every comparison. Dynamics: max |ours - Pinocchio| over the
// entries, relative to max |Pinocchio| (the inf-norm of the vector, the
// largest entry of M), per state. Frames: absolute, m for positions and
// unitless for rotation-matrix entries (the arms are about 1 m long, so this
// is also relative). Measured worst over 1000 states: see tools/bench/README.md.
constexpr double kTol = 1e-12;

// The worst error of each compared quantity over the states.
struct Agreement {
  std::string robot;
  int nq = 0, nv = 0;  // Pinocchio's configuration and velocity sizes (nq > nv: a continuous joint)
  double M = 0, c = 0, g = 0, nle = 0, tau = 0, qdd = 0;  // relative
  double C = 0;     // relative: ours against computeCoriolisMatrix (both the Christoffel C)
  double Ytau = 0;  // relative: our Y theta against Pinocchio's jointTorqueRegressor pi (+ armature qdd, + B qd)
  double Y = -1;    // relative, entry by entry, the 10 columns per link (-1: not compared: frames differ)
  double frames = 0, tip = 0, axes = 0;          // absolute
  double damping = 0, limits = 0;  // N m s/rad; limits: 1 when any differs (they are read, not computed)
  std::vector<std::string> failures;

  void check(const char* what, double err) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s %s: %.2e > 1e-12", robot.c_str(), what, err);
    if (!(err <= kTol)) failures.push_back(buf);
  }
  void finish() {
    check("M", M), check("c", c), check("g", g), check("c + g (nonLinearEffects)", nle), check("tau (rnea)", tau), check("qdd (aba)", qdd);
    check("C (computeCoriolisMatrix)", C), check("Y theta (computeJointTorqueRegressor)", Ytau);
    if (Y >= 0) check("Y, entry by entry", Y);
    check("frame placements", frames), check("tip pose", tip), check("joint axes", axes);
    if (damping != 0) failures.push_back(robot + " damping: ours differs from Pinocchio's model.damping");
    if (limits != 0) failures.push_back(robot + " limits: ours differ from Pinocchio's");
  }
  void print() const {
    std::printf("%-8s nq %d nv %d  M %.1e  c %.1e  g %.1e  c+g %.1e  rnea %.1e  aba %.1e  C %.1e  Y theta %.1e",
                robot.c_str(), nq, nv, M, c, g, nle, tau, qdd, C, Ytau);
    if (Y >= 0) std::printf("  Y %.1e", Y);
    std::printf(" (relative)  frames %.1e  tip %.1e  axes %.1e (m, 1)\n", frames, tip, axes);
  }
};

double rel_err(const Eigen::MatrixXd& ours, const Eigen::MatrixXd& ref) {
  return (ours - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff();
}

Eigen::MatrixXd symmetric(const Eigen::MatrixXd& upper) {
  Eigen::MatrixXd M = upper;
  M.triangularView<Eigen::StrictlyLower>() = M.transpose().triangularView<Eigen::StrictlyLower>();
  return M;
}

// ---- The PUMA 560, built in code ------------------------------------------

// The same arm in Pinocchio: each joint is its placement X_i (for modified DH,
// Rx(alpha) Dx(a) Dz(d) Rz(offset); chain_model.hpp) followed by a revolute
// joint about z. Inertias at the COM, the motor inertia as armature.
pin::Model pinocchio_puma(const Puma560Model& m) {
  pin::Model model;
  pin::JointIndex parent = 0;
  for (int i = 0; i < 6; ++i) {
    const pin::SE3 placement(m.joints[i].E, m.joints[i].p);
    parent = model.addJoint(parent, pin::JointModelRZ(), placement, "joint" + std::to_string(i + 1));
    const DhLinkInertia& b = m.bodies[i];
    model.appendBodyToJoint(parent, pin::Inertia(b.m, b.r, b.I), pin::SE3::Identity());
  }
  model.armature = m.reflected_motor_inertia();
  model.gravity.linear(m.gravity);
  return model;
}

// ---- An arm from a URDF ---------------------------------------------------

// Pinocchio's model of the chain, and where our joint k sits in it.
struct PinArm {
  pin::Model model;                    // reduced to the chain
  std::vector<int> idx_q, nq, idx_v;   // our joint k is Pinocchio's joint k + 1
  std::vector<pin::FrameIndex> child;  // the BODY frame of joint k's child link
  pin::FrameIndex tip = 0;             // the BODY frame of the tip link
  pin::SE3 base;                       // the base link in Pinocchio's world (constant)
};

// Pinocchio's configuration of our q: a revolute joint (JointModelRX/RY/RZ,
// RevoluteUnaligned) has nq = 1, q; a continuous one (JointModelRUBX..,
// RevoluteUnboundedUnaligned) nq = 2, (cos q, sin q).
template <typename V>
Eigen::VectorXd pin_q(const PinArm& a, const V& q) {
  Eigen::VectorXd x(a.model.nq);
  for (int k = 0; k < q.size(); ++k) {
    if (a.nq[k] == 1) {
      x[a.idx_q[k]] = q[k];
    } else {
      x[a.idx_q[k]] = std::cos(q[k]);
      x[a.idx_q[k] + 1] = std::sin(q[k]);
    }
  }
  return x;
}
template <typename V>
Eigen::VectorXd pin_v(const PinArm& a, const V& v) {
  Eigen::VectorXd x(a.model.nv);
  for (int k = 0; k < v.size(); ++k) x[a.idx_v[k]] = v[k];
  return x;
}
template <int N>
typename ChainModel<N>::JointVector ours_v(const PinArm& a, const Eigen::VectorXd& x) {
  typename ChainModel<N>::JointVector v;
  for (int k = 0; k < N; ++k) v[k] = x[a.idx_v[k]];
  return v;
}
template <int N>
typename ChainModel<N>::JointMatrix ours_m(const PinArm& a, const Eigen::MatrixXd& X) {
  typename ChainModel<N>::JointMatrix m;
  for (int i = 0; i < N; ++i)
    for (int k = 0; k < N; ++k) m(i, k) = X(a.idx_v[i], a.idx_v[k]);
  return m;
}

// Pinocchio's pi: each joint's body inertia as its 10 dynamic parameters
// (m, m c, I about the joint frame's origin: Pinocchio's order, as ours).
Eigen::VectorXd pinocchio_parameters(const pin::Model& m) {
  Eigen::VectorXd pi(10 * (m.njoints - 1));
  for (pin::JointIndex j = 1; j < static_cast<pin::JointIndex>(m.njoints); ++j)
    pi.segment<10>(10 * static_cast<Eigen::Index>(j - 1)) = m.inertias[j].toDynamicParameters();
  return pi;
}

PinArm load_pinocchio(const std::string& path, const RobotDescription& d, const std::string& base_link,
                      const std::string& tip_link) {
  pin::Model full;
  pin::urdf::buildModel(path, full);
  // Lock every joint whose name is not one of our chain's, at Pinocchio's
  // neutral configuration (0 for revolute and prismatic joints; (1, 0), that is 0 rad, for continuous ones).
  std::vector<pin::JointIndex> lock;
  for (pin::JointIndex j = 1; j < static_cast<pin::JointIndex>(full.njoints); ++j) {
    bool ours = false;
    for (const auto& jd : d.joints) ours = ours || jd.name == full.names[j];
    if (!ours) lock.push_back(j);
  }
  PinArm a;
  a.model = pin::buildReducedModel(full, lock, pin::neutral(full));
  const pin::Model& m = a.model;
  if (m.njoints - 1 != d.dof()) throw std::runtime_error(path + ": Pinocchio's reduced model has the wrong joint count");
  for (int k = 0; k < d.dof(); ++k) {
    const pin::JointIndex j = static_cast<pin::JointIndex>(k + 1);
    if (m.names[j] != d.joints[k].name || m.parents[j] != j - 1)
      throw std::runtime_error(path + ": Pinocchio's joint " + std::to_string(j) + " (" + m.names[j] +
                               ") is not our joint " + d.joints[k].name);
    a.idx_q.push_back(m.idx_qs[j]);
    a.nq.push_back(m.nqs[j]);
    a.idx_v.push_back(m.idx_vs[j]);
    const pin::FrameIndex jf = m.getFrameId(d.joints[k].name, pin::JOINT);
    pin::FrameIndex child = 0;
    for (pin::FrameIndex f = 0; f < m.frames.size(); ++f)
      if (m.frames[f].type == pin::BODY && m.frames[f].parentFrame == jf) child = f;
    if (child == 0) throw std::runtime_error(path + ": no child link frame for " + d.joints[k].name);
    a.child.push_back(child);
  }
  a.tip = m.getFrameId(tip_link, pin::BODY);
  pin::Data data(m);
  pin::framesForwardKinematics(m, data, pin::neutral(m));
  a.base = data.oMf[m.getFrameId(base_link, pin::BODY)];
  // Our gravity is given in the base link's frame; Pinocchio's in its world.
  a.model.gravity.linear(a.base.rotation() * d.gravity);
  return a;
}

// Random states: q, qd, qdd uniform in [-3, 3] (rad, rad/s, rad/s^2).
template <int N>
struct States {
  using V = typename ChainModel<N>::JointVector;
  std::vector<V> q, qd, qdd;
  States(int n, unsigned seed) : q(n), qd(n), qdd(n) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-3, 3);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < N; ++j) q[i][j] = u(rng), qd[i][j] = u(rng), qdd[i][j] = u(rng);
  }
};

// The worst error of each quantity over the states. Ours from the chain
// model (the algorithms the plant uses) and from the ArmModel (frames, tip).
template <int N>
Agreement compare_urdf(const std::string& robot, const ChainArmModel<N>& arm, const RobotDescription& d,
                       const PinArm& a, const States<N>& s) {
  using V = typename ChainModel<N>::JointVector;
  const ChainModel<N>& ours = arm.model();
  ChainData<N> data;
  pin::Data pd(a.model);
  // c alone from a gravity-free copy: nonLinearEffects - g would carry the
  // rounding of g (up to 100x |c| at low speeds) into the reference.
  pin::Model m0 = a.model;
  m0.gravity.setZero();
  pin::Data pd0(m0);
  Agreement r;
  r.robot = robot;
  r.nq = a.model.nq;
  r.nv = a.model.nv;
  // Pinocchio reads <dynamics damping> into model.damping but its rnea and
  // aba leave it out: B qd is added to its torques here (ours include it).
  const V B = ours_v<N>(a, a.model.damping);
  for (int k = 0; k < N; ++k) {
    r.damping = std::max(r.damping, std::abs(B[k] - d.bodies[k].B));
    if (a.nq[k] == 1) {  // a continuous joint has no position limit in either
      if (d.joints[k].q_min != a.model.lowerPositionLimit[a.idx_q[k]] ||
          d.joints[k].q_max != a.model.upperPositionLimit[a.idx_q[k]])
        r.limits = 1;
    }
    // An effort or velocity of 0 (or none) in the URDF is "none given": inf in
    // ours (controller/description/README.md), 0 in Pinocchio's.
    const auto none_is_inf = [](double x) { return x == 0 ? std::numeric_limits<double>::infinity() : x; };
    const double qd_max = none_is_inf(a.model.upperVelocityLimit[a.idx_v[k]]);
    const double tau_max = none_is_inf(a.model.upperEffortLimit[a.idx_v[k]]);
    if (d.joints[k].qd_max != qd_max || d.joints[k].tau_max != tau_max) r.limits = 1;
  }
  const Eigen::VectorXd pi_pin = pinocchio_parameters(a.model);
  const ChainParameterVector<N> theta = dynamic_parameters(ours);
  std::vector<Matrix3> A(N);  // ^link_i R_{i}: our frame {i} in the child link's frame, constant
  for (std::size_t i = 0; i < s.q.size(); ++i) {
    const V& q = s.q[i];
    const V& qd = s.qd[i];
    const Eigen::VectorXd x = pin_q(a, q), v = pin_v(a, qd), w = pin_v(a, s.qdd[i]);
    // M, g, c, rnea, aba.
    pin::crba(a.model, pd, x);
    r.M = std::max(r.M, rel_err(mass_matrix(ours, data, q), symmetric(pd.M)));
    const Eigen::VectorXd g = pin::computeGeneralizedGravity(a.model, pd, x);
    r.g = std::max(r.g, rel_err(gravity_terms(ours, data, q), ours_v<N>(a, g)));
    const V c = velocity_product_terms(ours, data, q, qd);
    r.c = std::max(r.c, rel_err(c, ours_v<N>(a, pin::nonLinearEffects(m0, pd0, x, v))));
    r.nle = std::max(r.nle, rel_err(c + gravity_terms(ours, data, q), ours_v<N>(a, pin::nonLinearEffects(a.model, pd, x, v))));
    const V tau = inverse_dynamics(ours, data, q, qd, s.qdd[i]);
    const V tau_pin = ours_v<N>(a, pin::rnea(a.model, pd, x, v, w)) + B.cwiseProduct(qd);
    r.tau = std::max(r.tau, rel_err(tau, tau_pin));
    const V qdd = forward_dynamics(ours, data, q, qd, tau);
    const V qdd_pin = ours_v<N>(a, pin::aba(a.model, pd, x, v, pin_v(a, tau - B.cwiseProduct(qd))));
    r.qdd = std::max(r.qdd, rel_err(qdd, qdd_pin));
    // C (both the Christoffel one) and the regressor at v = qd, a = qdd (Pinocchio's
    // jointTorqueRegressor is rnea's, without armature and damping). Our frames
    // are turned to put each axis on z, so Y is compared through Y theta only.
    r.C = std::max(r.C, rel_err(coriolis_matrix(ours, data, q, qd), ours_m<N>(a, pin::computeCoriolisMatrix(a.model, pd, x, v))));
    ChainRegressor<N> Y;
    regressor(ours, data, q, qd, qd, s.qdd[i], Y);
    pin::computeJointTorqueRegressor(a.model, pd, x, v, w);
    const Eigen::VectorXd Ypi = pd.jointTorqueRegressor * pi_pin + a.model.armature.cwiseProduct(w);
    r.Ytau = std::max(r.Ytau, rel_err(Y * theta, ours_v<N>(a, Ypi) + B.cwiseProduct(qd)));
    // Frames: the origin of our frame {i} is the child link's origin, and
    // frame {i} is that link's frame turned by a constant A_i with
    // A_i z = the joint's axis (in the link frame).
    pin::framesForwardKinematics(a.model, pd, x);
    pin::computeJointJacobians(a.model, pd, x);
    const pin::SE3 base_inv = a.base.inverse();
    const FrameOrigins f = arm.frame_origins(JointVector(q));
    joint_transforms(ours, data, q);
    Matrix3 R = Matrix3::Identity();
    for (int k = 0; k < N; ++k) {
      R = R * data.R[k + 1];
      const pin::SE3 link = base_inv * pd.oMf[a.child[k]];
      r.frames = std::max(r.frames, (f.p[k + 1] - link.translation()).cwiseAbs().maxCoeff());
      const Matrix3 Ak = link.rotation().transpose() * R;
      if (i == 0) A[k] = Ak;
      r.frames = std::max(r.frames, (Ak - A[k]).cwiseAbs().maxCoeff());
      // The joint's axis in the base: Pinocchio's motion subspace (angular part of J's column).
      pin::Data::Matrix6x J(6, a.model.nv);
      J.setZero();
      pin::getJointJacobian(a.model, pd, static_cast<pin::JointIndex>(k + 1), pin::WORLD, J);
      const Vector3 axis = base_inv.rotation() * J.col(a.idx_v[k]).tail<3>();
      r.axes = std::max(r.axes, (R.col(2) - axis).cwiseAbs().maxCoeff());
    }
    // The tip pose, fully, and the tool point of frame_origins.
    const pin::SE3 tip = base_inv * pd.oMf[a.tip];
    const TipPose p = arm.tip_pose(JointVector(q));
    r.tip = std::max({r.tip, (p.position - tip.translation()).cwiseAbs().maxCoeff(),
                      (p.orientation.toRotationMatrix() - tip.rotation()).cwiseAbs().maxCoeff(),
                      (f.p[N + 1] - tip.translation()).cwiseAbs().maxCoeff()});
  }
  r.finish();
  return r;
}

Agreement compare_puma(const Puma560Model& ours, const pin::Model& pm, const States<6>& s) {
  using V = Puma560Model::JointVector;
  ChainData<6> data;
  pin::Data pd(pm);
  pin::Model m0 = pm;
  m0.gravity.setZero();
  pin::Data pd0(m0);
  Agreement r;
  r.robot = "puma560";
  r.Y = 0;
  const Eigen::VectorXd pi_pin = pinocchio_parameters(pm);
  const ChainParameterVector<6> theta = dynamic_parameters(ours);
  r.nq = pm.nq;
  r.nv = pm.nv;
  for (std::size_t i = 0; i < s.q.size(); ++i) {
    const Eigen::VectorXd x = s.q[i], v = s.qd[i], w = s.qdd[i];
    pin::crba(pm, pd, x);
    r.M = std::max(r.M, rel_err(mass_matrix(ours, data, s.q[i]), symmetric(pd.M)));
    const Eigen::VectorXd g = pin::computeGeneralizedGravity(pm, pd, x);
    r.g = std::max(r.g, rel_err(gravity_terms(ours, data, s.q[i]), g));
    const V c = velocity_product_terms(ours, data, s.q[i], s.qd[i]);
    r.c = std::max(r.c, rel_err(c, pin::nonLinearEffects(m0, pd0, x, v)));
    r.nle = std::max(r.nle, rel_err(c + gravity_terms(ours, data, s.q[i]), pin::nonLinearEffects(pm, pd, x, v)));
    const V tau = inverse_dynamics(ours, data, s.q[i], s.qd[i], s.qdd[i]);  // B = 0 for the PUMA
    r.tau = std::max(r.tau, rel_err(tau, pin::rnea(pm, pd, x, v, w)));
    r.qdd = std::max(r.qdd, rel_err(forward_dynamics(ours, data, s.q[i], s.qd[i], tau),
                                    pin::aba(pm, pd, x, v, Eigen::VectorXd(tau))));
    // C, and Y entry by entry: the frames are the same, so our 10 columns per
    // link are Pinocchio's; the last 12 (G^2 Jm, B) are its armature qdd (B = 0).
    r.C = std::max(r.C, rel_err(coriolis_matrix(ours, data, s.q[i], s.qd[i]), pin::computeCoriolisMatrix(pm, pd, x, v)));
    ChainRegressor<6> Y;
    regressor(ours, data, s.q[i], s.qd[i], s.qd[i], s.qdd[i], Y);
    pin::computeJointTorqueRegressor(pm, pd, x, v, w);
    r.Y = std::max(r.Y, rel_err(Y.leftCols<60>(), pd.jointTorqueRegressor));
    r.Ytau = std::max(r.Ytau, rel_err(Y * theta, pd.jointTorqueRegressor * pi_pin + pm.armature.cwiseProduct(w)));
    // Frame {i} in full: Pinocchio's joint placement oMi.
    pin::forwardKinematics(pm, pd, x);
    joint_transforms(ours, data, s.q[i]);
    Matrix3 R = Matrix3::Identity();
    Vector3 p = Vector3::Zero();
    for (int k = 1; k <= 6; ++k) {
      p += R * data.P[k];
      R = R * data.R[k];
      r.frames = std::max({r.frames, (p - pd.oMi[k].translation()).cwiseAbs().maxCoeff(),
                           (R - pd.oMi[k].rotation()).cwiseAbs().maxCoeff()});
    }
  }
  r.tip = r.frames;   // the PUMA's tool is frame {6}
  r.axes = r.frames;  // frames compared in full, rotation included
  r.finish();
  return r;
}

// ---- Timing ---------------------------------------------------------------

struct Row {
  std::string robot, name;
  bench::PairStats t;
  double target;  // ours/Pinocchio at most this (0: none)
};

// RNEA, CRBA and forward dynamics of one arm, ours and Pinocchio's in
// alternating rounds of n calls; the ratio is the median of the rounds' own
// ratios (min..max across rounds).
template <int N, typename ToQ, typename ToV>
void time_arm(std::vector<Row>& rows, const std::string& robot, const ChainModel<N>& ours, const pin::Model& pm,
              const States<N>& s, int repeats, ToQ&& to_q, ToV&& to_v) {
  ChainData<N> data;
  pin::Data pd(pm);
  const int n_states = static_cast<int>(s.q.size());  // a power of 2
  std::vector<Eigen::VectorXd> x(n_states), v(n_states), w(n_states);
  for (int i = 0; i < n_states; ++i) x[i] = to_q(s.q[i]), v[i] = to_v(s.qd[i]), w[i] = to_v(s.qdd[i]);
  const long n = 200000;
  const int mask = n_states - 1;
  rows.push_back({robot, "inverse dynamics (RNEA)",
                  bench::time_pair_ns_per_call(
                      repeats, n,
                      [&](long i) {
                        const int k = static_cast<int>(i & mask);
                        bench::do_not_optimize(inverse_dynamics(ours, data, s.q[k], s.qd[k], s.qdd[k]));
                      },
                      [&](long i) {
                        const int k = static_cast<int>(i & mask);
                        bench::do_not_optimize(pin::rnea(pm, pd, x[k], v[k], w[k]));
                      }),
                  0.35});
  ChainRegressor<N> Y;
  rows.push_back({robot, "regressor Y(q, qd, qd, qdd)",
                  bench::time_pair_ns_per_call(
                      repeats, n,
                      [&](long i) {
                        const int k = static_cast<int>(i & mask);
                        regressor(ours, data, s.q[k], s.qd[k], s.qd[k], s.qdd[k], Y);
                        bench::do_not_optimize(Y);
                      },
                      [&](long i) {
                        const int k = static_cast<int>(i & mask);
                        bench::do_not_optimize(pin::computeJointTorqueRegressor(pm, pd, x[k], v[k], w[k]));
                      }),
                  0});
  rows.push_back({robot, "Coriolis matrix C(q, qd)",
                  bench::time_pair_ns_per_call(
                      repeats, n,
                      [&](long i) {
                        const int k = static_cast<int>(i & mask);
                        bench::do_not_optimize(coriolis_matrix(ours, data, s.q[k], s.qd[k]));
                      },
                      [&](long i) {
                        const int k = static_cast<int>(i & mask);
                        bench::do_not_optimize(pin::computeCoriolisMatrix(pm, pd, x[k], v[k]));
                      }),
                  0});
  rows.push_back({robot, "mass matrix (CRBA)",
                  bench::time_pair_ns_per_call(
                      repeats, n, [&](long i) { bench::do_not_optimize(mass_matrix(ours, data, s.q[i & mask])); },
                      [&](long i) { bench::do_not_optimize(pin::crba(pm, pd, x[i & mask])); }),
                  0});
  rows.push_back({robot, "forward dynamics (ours CRBA + LLT, Pinocchio ABA)",
                  bench::time_pair_ns_per_call(
                      repeats, n,
                      [&](long i) {
                        const int k = static_cast<int>(i & mask);
                        bench::do_not_optimize(forward_dynamics(ours, data, s.q[k], s.qd[k], s.qdd[k]));
                      },
                      [&](long i) {
                        const int k = static_cast<int>(i & mask);
                        bench::do_not_optimize(pin::aba(pm, pd, x[k], v[k], w[k]));
                      }),
                  0.5});
}

template <int N>
const ChainArmModel<N>& chain_of(const ArmModel& m, const std::string& robot) {
  const auto* c = dynamic_cast<const ChainArmModel<N>*>(&m);
  if (!c) throw std::runtime_error(robot + ": not a " + std::to_string(N) + "-joint chain");
  return *c;
}

}  // namespace

int main(int argc, char** argv) {
  bench::Flags f;
  f.repeats = 15;
  bool check_only = false;
  int n_states = 1000;
  CLI::App app{"bench_pinocchio: dynamics of the PUMA 560, UR5 and Panda, ours against Pinocchio 4.1",
               "bench_pinocchio"};
  app.add_option("--repeats", f.repeats, "timing rounds (median reported)")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--json", f.json, "write the figures as JSON");
  app.add_flag("--check", check_only, "compare only (also the off-axis fixture); exit 1 when a quantity differs by > 1e-12");
  app.add_option("--states", n_states, "random states compared")->capture_default_str()->check(CLI::PositiveNumber);
  bench::parse_or_exit(app, argc, argv);

  try {
    std::vector<Agreement> agree;
    // The PUMA 560.
    const Puma560Model puma = puma560_model();
    const pin::Model pin_puma = pinocchio_puma(puma);
    agree.push_back(compare_puma(puma, pin_puma, States<6>(n_states, 1)));
    // The UR5 and the Panda from example-robot-data's URDFs.
    const std::string erd = example_robot_data_dir();
    if (erd.empty()) throw std::runtime_error("example-robot-data not found: run tools/install_deps.sh, then re-run cmake");
    const std::string ur5_path = erd + "/ur_description/urdf/ur5_robot.urdf";
    const std::string panda_path = erd + "/panda_description/urdf/panda.urdf";
    const RobotDescription ur5_d = load_urdf_description(ur5_path, "base_link", "tool0");
    const RobotDescription panda_d = load_urdf_description(panda_path, "panda_link0", "panda_link8");
    const auto ur5_m = make_arm_model(ur5_d);
    const auto panda_m = make_arm_model(panda_d);
    const ChainArmModel<6>& ur5 = chain_of<6>(*ur5_m, "ur5");
    const ChainArmModel<7>& panda = chain_of<7>(*panda_m, "panda");
    const PinArm pin_ur5 = load_pinocchio(ur5_path, ur5_d, "base_link", "tool0");
    const PinArm pin_panda = load_pinocchio(panda_path, panda_d, "panda_link0", "panda_link8");
    agree.push_back(compare_urdf<6>("ur5", ur5, ur5_d, pin_ur5, States<6>(n_states, 2)));
    agree.push_back(compare_urdf<7>("panda", panda, panda_d, pin_panda, States<7>(n_states, 3)));
#ifdef RRR_URDF_FIXTURES
    if (check_only) {
      const std::string off_path = std::string(RRR_URDF_FIXTURES) + "/two_joint_offaxis.urdf";
      const RobotDescription off_d = load_urdf_description(off_path, "base", "flange");
      const auto off_m = make_arm_model(off_d);
      const PinArm pin_off = load_pinocchio(off_path, off_d, "base", "flange");
      agree.push_back(compare_urdf<2>("offaxis", chain_of<2>(*off_m, "offaxis"), off_d, pin_off, States<2>(n_states, 4)));
    }
#endif
    std::printf("agreement over %d random states (q, qd, qdd uniform in [-3, 3]), worst; tolerance 1e-12:\n", n_states);
    int failures = 0;
    for (const auto& a : agree) {
      a.print();
      for (const auto& e : a.failures) std::fprintf(stderr, "bench_pinocchio: DISAGREE: %s\n", e.c_str());
      failures += static_cast<int>(a.failures.size());
    }
    if (failures > 0) {
      std::fprintf(stderr, "bench_pinocchio: %d disagreement(s)%s\n", failures, check_only ? "" : "; not timing");
      return 1;
    }
    if (check_only) return 0;

    std::vector<Row> rows;
    const auto id = [](const auto& v) { return Eigen::VectorXd(v); };
    time_arm<6>(rows, "puma560", puma, pin_puma, States<6>(1024, 11), f.repeats, id, id);
    time_arm<6>(rows, "ur5", ur5.model(), pin_ur5.model, States<6>(1024, 12), f.repeats,
                [&](const auto& q) { return pin_q(pin_ur5, q); }, [&](const auto& v) { return pin_v(pin_ur5, v); });
    time_arm<7>(rows, "panda", panda.model(), pin_panda.model, States<7>(1024, 13), f.repeats,
                [&](const auto& q) { return pin_q(pin_panda, q); }, [&](const auto& v) { return pin_v(pin_panda, v); });
    std::printf("%-8s %-50s %9s %9s %7s %12s  %s\n", "robot", "median of rounds", "ours ns", "pin ns", "ratio",
                "range", "target (ours/pin)");
    nlohmann::json out = nlohmann::json::array();
    for (const auto& r : rows) {
      std::string target = "-";
      if (r.target > 0) target = (r.t.ratio.median <= r.target ? "<= " : "MISSED <= ") + std::to_string(r.target).substr(0, 4);
      std::printf("%-8s %-50s %9.1f %9.1f %7.2f %5.2f..%.2f  %s\n", r.robot.c_str(), r.name.c_str(), r.t.a.median,
                  r.t.b.median, r.t.ratio.median, r.t.ratio.min, r.t.ratio.max, target.c_str());
      out.push_back({{"robot", r.robot},
                     {"name", r.name},
                     {"ours_ns", r.t.a.json()},
                     {"pinocchio_ns", r.t.b.json()},
                     {"ratio", r.t.ratio.median},
                     {"ratio_range", {r.t.ratio.min, r.t.ratio.max}},
                     {"target", r.target}});
    }
    if (!f.json.empty()) std::ofstream(f.json) << out.dump(2) << "\n";
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_pinocchio: %s\n", e.what());
    return 1;
  }
  return 0;
}
