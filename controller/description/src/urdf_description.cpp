// A URDF file's chain from base_link to tip_link as a RobotDescription,
// parsed by liburdfdom.
//
// Frames. A URDF joint places its child link at
//   ^P T_C(q) = T_o Rot(a, q)          (T_o: the joint's origin, a: its unit axis).
// The chain wants X_i Rz(q_i). Choose a rotation A_i with A_i z = a; then
//   Rot(a, q) = A_i Rz(q) A_i^T,
// so chain frame {i} = (child link frame) A_i, and with the link frames of
// the chain expressed as ^{i-1}T_P (the parent link in frame {i-1}),
//   X_i = ^{i-1}T_P T_o A_i,     ^{i}T_C = A_i^T (exact: no approximation).
// At the base link, ^{0}T_base = identity; a fixed joint on the path only
// carries ^{i-1}T forward (^{i-1}T_C = ^{i-1}T_P T_o). The tool is ^N T_tip.
//
// Bodies. Every link below the base link (held at q = 0 for the joints off
// the path: Pinocchio's buildReducedModel with them locked at 0) is lumped
// into the chain body whose frame carries it: mass added, centre of mass
// mass-weighted, inertia moved by the parallel-axis theorem,
//   I_com = sum_k [R_k I_k R_k^T + m_k (|d_k|^2 E - d_k d_k^T)],  d_k = c_k - c.
// Links rigidly attached to the base link do not move and are dropped.
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include "description/load_robot.hpp"

namespace rrr {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string num(double v) {
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

Transform pose_of(const urdf::Pose& p) {
  const Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  return homogeneous(q.normalized().toRotationMatrix(), Vector3(p.position.x, p.position.y, p.position.z));
}

// A rotation A with A z = a (|a| = 1): the shortest rotation taking z onto a,
//   A = E + [v]x + [v]x^2 / (1 + c),  v = z x a,  c = z . a   (c > -1),
// and for axes in the lower half (c < 0), the same formula taking -z onto a
// after Rx(pi) (which takes z onto -z), to stay clear of 1 + c -> 0.
// Axis-aligned axes give exact 0/+-1 entries; a = z gives the identity.
Matrix3 rotation_z_onto(const Vector3& a) {
  const auto shortest = [](const Vector3& from, const Vector3& to) {
    const Vector3 v = from.cross(to);
    const double c = from.dot(to);
    Matrix3 K;
    K << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return Matrix3(Matrix3::Identity() + K + K * K / (1.0 + c));
  };
  if (a.z() >= 0) return shortest(Vector3::UnitZ(), a);
  const Matrix3 rx_pi = Vector3(1, -1, -1).asDiagonal();
  return shortest(-Vector3::UnitZ(), a) * rx_pi;
}

std::string some_link_names(const urdf::ModelInterface& model) {
  std::vector<urdf::LinkSharedPtr> links;
  model.getLinks(links);
  std::string s;
  const std::size_t shown = std::min<std::size_t>(links.size(), 8);
  for (std::size_t k = 0; k < shown; ++k) s += (k ? ", " : "") + links[k]->name;
  if (links.size() > shown) s += ", ... (" + std::to_string(links.size()) + " links)";
  return s;
}

// The first problem with a link's own inertial element, or "".
std::string inertial_problem(const urdf::Inertial& in) {
  if (!(std::isfinite(in.mass) && in.mass >= 0)) return "mass must be finite and >= 0 (got " + num(in.mass) + " kg)";
  Matrix3 I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  if (!I.allFinite()) return "inertia must be finite";
  // Tolerances relative to the trace, as core's validate(): CAD exports
  // round their inertias, and a rounding is not an impossible body.
  const double tol = 1e-9 * std::max(I.trace(), 1e-300);
  const Vector3 l = Eigen::SelfAdjointEigenSolver<Matrix3>(I).eigenvalues();
  if (l.minCoeff() < -tol) {
    return "inertia is not positive semi-definite (principal moments " + num(l[0]) + ", " + num(l[1]) + ", " +
           num(l[2]) + " kg m^2)";
  }
  // The triangle inequality is asked of links with mass only (as core's validate()).
  for (int a = 0; in.mass > 0 && a < 3; ++a) {
    if (l[a] > l[(a + 1) % 3] + l[(a + 2) % 3] + tol) {
      return "inertia is not physical: principal moment " + num(l[a]) + " kg m^2 exceeds the sum of the other two";
    }
  }
  return "";
}

// Sums of one chain body's links, in its frame {i}.
struct Lump {
  double m = 0.0;
  Vector3 mc = Vector3::Zero();  // sum m_k c_k
  Matrix3 J = Matrix3::Zero();   // sum [R_k I_k R_k^T + m_k (|c_k|^2 E - c_k c_k^T)]: about the origin of {i}
};

void add_link(Lump& body, const urdf::Link& link, const Transform& T_link, const std::string& where) {
  if (!link.inertial) return;
  const urdf::Inertial& in = *link.inertial;
  if (const std::string err = inertial_problem(in); !err.empty()) {
    throw std::invalid_argument(where + ": link \"" + link.name + "\": " + err);
  }
  Matrix3 I;
  I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  const Transform T = T_link * pose_of(in.origin);  // the inertial frame in {i}
  const Matrix3 R = rotation_of(T);
  const Vector3 c = translation_of(T);
  body.m += in.mass;
  body.mc += in.mass * c;
  body.J += R * I * R.transpose() + in.mass * (c.squaredNorm() * Matrix3::Identity() - c * c.transpose());
}

DhLinkInertia to_body(const Lump& l) {
  DhLinkInertia b;
  b.m = l.m;
  if (l.m > 0) {
    b.r = l.mc / l.m;
    // Parallel-axis theorem back from the origin to the centre of mass.
    b.I = l.J - l.m * (b.r.squaredNorm() * Matrix3::Identity() - b.r * b.r.transpose());
    b.I = 0.5 * (b.I + b.I.transpose());
  } else {
    b.I = 0.5 * (l.J + l.J.transpose());  // massless: the same about every point
  }
  return b;
}

std::string joint_type_name(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "unknown";
  }
}

}  // namespace

RobotDescription load_urdf_description(const std::string& path, const std::string& base_link,
                                       const std::string& tip_link) {
  std::ifstream file(path);
  if (!file) throw std::invalid_argument(path + ": cannot read the URDF file (missing or unreadable)");
  std::stringstream xml;
  xml << file.rdbuf();
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml.str());
  } catch (const std::exception& e) {
    throw std::invalid_argument(path + ": not a valid URDF (" + e.what() + ")");
  }
  if (!model) throw std::invalid_argument(path + ": not a valid URDF (liburdfdom could not parse it; see its message above)");

  const urdf::LinkConstSharedPtr base = model->getLink(base_link);
  if (!base) {
    throw std::invalid_argument(path + ": base_link \"" + base_link + "\" is not a link of the URDF (links: " +
                                some_link_names(*model) + ")");
  }
  const urdf::LinkConstSharedPtr tip = model->getLink(tip_link);
  if (!tip) {
    throw std::invalid_argument(path + ": tip_link \"" + tip_link + "\" is not a link of the URDF (links: " +
                                some_link_names(*model) + ")");
  }

  // The path: the joints from the tip up to the base, then reversed.
  std::vector<urdf::JointSharedPtr> path_joints;
  for (urdf::LinkConstSharedPtr l = tip; l != base; l = l->getParent()) {
    if (!l->parent_joint || !l->getParent()) {
      throw std::invalid_argument(path + ": no chain from \"" + base_link + "\" to \"" + tip_link + "\" (\"" +
                                  tip_link + "\" is not a descendant of \"" + base_link + "\")");
    }
    path_joints.insert(path_joints.begin(), l->parent_joint);
  }
  std::map<const urdf::Joint*, int> on_path;  // joint -> index along the path
  int moving = 0;
  for (std::size_t k = 0; k < path_joints.size(); ++k) {
    const urdf::Joint& j = *path_joints[k];
    on_path[&j] = static_cast<int>(k);
    if (j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS) {
      ++moving;
    } else if (j.type != urdf::Joint::FIXED) {
      throw std::invalid_argument(path + ": joint \"" + j.name + "\" is " + joint_type_name(j.type) +
                                  ": only revolute, continuous and fixed joints are supported on the chain from \"" +
                                  base_link + "\" to \"" + tip_link + "\"");
    }
  }
  if (moving < 1 || moving > kMaxJoints) {
    throw std::invalid_argument(path + ": " + std::to_string(moving) + " revolute joints from \"" + base_link +
                                "\" to \"" + tip_link + "\"; an arm has 1.." + std::to_string(kMaxJoints));
  }

  RobotDescription d;
  d.name = model->getName();
  d.source = path;
  d.gravity = Vector3(0, 0, -9.81);
  d.motor_inertia = true;  // Jm = 0: no effect
  d.joints.resize(moving);
  d.bodies.resize(moving);
  std::vector<Lump> lumps(moving + 1);  // lumps[0]: rigid with the base, dropped

  // Depth-first from the base link. State: the chain frame index i that
  // carries the link, and ^{i}T_link.
  struct Item {
    urdf::LinkConstSharedPtr link;
    int body;
    Transform T;
  };
  std::vector<Item> stack{{base, 0, Transform::Identity()}};
  bool tip_seen = false;
  while (!stack.empty()) {
    const Item it = stack.back();
    stack.pop_back();
    add_link(lumps[it.body], *it.link, it.T, path);
    if (it.link == tip) {
      d.tool = it.T;
      tip_seen = true;
    }
    for (const urdf::JointSharedPtr& jp : it.link->child_joints) {
      const urdf::Joint& j = *jp;
      const urdf::LinkConstSharedPtr child = model->getLink(j.child_link_name);
      const Transform T_o = pose_of(j.parent_to_joint_origin_transform);
      const bool moves = on_path.count(&j) && (j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS);
      if (!moves) {  // fixed, or off the path and held at q = 0: its origin only
        stack.push_back({child, it.body, it.T * T_o});
        continue;
      }
      const Vector3 a(j.axis.x, j.axis.y, j.axis.z);
      if (!a.allFinite() || a.norm() < 1e-9) {
        throw std::invalid_argument(path + ": joint \"" + j.name + "\": axis must be a non-zero vector");
      }
      const Matrix3 A = rotation_z_onto(a.normalized());
      const Transform X = it.T * T_o * homogeneous(A, Vector3::Zero());
      JointDescription jd;
      jd.name = j.name;
      jd.placement.E = rotation_of(X);
      jd.placement.p = translation_of(X);
      if (j.limits) {
        if (j.type == urdf::Joint::REVOLUTE) {
          jd.q_min = j.limits->lower;
          jd.q_max = j.limits->upper;
        }
        // 0 (or absent) means none given; a negative or NaN limit is an error.
        for (const auto& [what, v] : {std::pair<const char*, double>{"velocity", j.limits->velocity},
                                      {"effort", j.limits->effort}}) {
          if (!(v >= 0) || !std::isfinite(v)) {
            throw std::invalid_argument(path + ": joint \"" + j.name + "\": " + what + " limit must be finite and >= 0 (got " +
                                        num(v) + ")");
          }
        }
        jd.qd_max = j.limits->velocity > 0 ? j.limits->velocity : kInf;
        jd.tau_max = j.limits->effort > 0 ? j.limits->effort : kInf;
      }
      const int i = it.body + 1;  // frame {i} of this joint
      d.joints[i - 1] = jd;
      // Viscous friction from the joint's <dynamics damping>, N m s/rad.
      d.bodies[i - 1].B = j.dynamics ? j.dynamics->damping : 0.0;
      stack.push_back({child, i, homogeneous(A.transpose(), Vector3::Zero())});
    }
  }
  if (!tip_seen) throw std::invalid_argument(path + ": the tip link \"" + tip_link + "\" was not reached from \"" + base_link + "\"");
  for (int i = 0; i < moving; ++i) {
    const double B = d.bodies[i].B;
    d.bodies[i] = to_body(lumps[i + 1]);
    d.bodies[i].B = B;
  }
  if (auto err = validate(d)) throw std::invalid_argument(path + ": " + *err);
  return d;
}

}  // namespace rrr
