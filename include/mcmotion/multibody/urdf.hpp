#pragma once
/// \file
/// \brief URDF import and export (tinyxml2 parses the XML).
///
/// Import: revolute, continuous, prismatic and fixed joints. Fixed joints are merged into their parent
/// body (the child link becomes a Fixed frame). The root link gets a floating base joint (x, y, z,
/// then x-y-z Euler angles) unless `floating_base` is false, in which case it is welded to the world;
/// a root link named `world` is the world itself (ROS convention). Chains of three revolute joints
/// through massless links and identity origins become one spherical joint, and world -> 3 prismatic
/// (x, y, z) -> 3 revolute the floating base, so that export -> import is exact.
///
/// Numbers are decimal, read independently of the locale; hexadecimal, inf and nan are errors.
///
/// Export: spherical joints as three revolute joints through massless links, the floating base as an
/// explicit prismatic x, y, z + revolute chain from a `world` link, extra frames as fixed joints. The
/// file is valid for urdfdom (ROS tools, DART, Pinocchio's parser): names XML-escaped, invented link and
/// joint names distinct from the model's, every link but `world` with an explicit inertial (zero for
/// massless links), every revolute/prismatic joint with a full `<limit>`, an unbounded limit written as
/// ±DBL_MAX (read back as unbounded).

#include <tinyxml2.h>

#include <fstream>
#include <iomanip>
#include <limits>
#include <locale>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "mcmotion/io/atomic_file.hpp"
#include "mcmotion/io/parse_number.hpp"
#include "mcmotion/io/read_file.hpp"
#include "mcmotion/io/xml_text.hpp"
#include "mcmotion/multibody/model.hpp"

namespace mcmotion {
namespace urdf {

struct LoadOptions {
  bool floating_base = true;  ///< give the root link a floating base (else weld it)
  std::string root_joint_name = "root_joint";
  bool fuse_euler_chains = true;     ///< rebuild spherical / floating joints from their chains
  double fuse_mass_threshold = 0.0;  ///< intermediate links up to this mass may be fused (merged
                                     ///< into the chain's last body); 0 keeps the import exact
};

namespace detail {

[[noreturn]] inline void fail(const std::string& msg) { throw std::invalid_argument("urdf: " + msg); }

inline double parse_double(const char* s, const std::string& what) {
  if (!s) fail(what + ": missing value");
  double x = 0.0;
  std::string why;
  if (!io::parse_finite_real(s, x, why)) fail(what + ": " + why + " '" + std::string(s) + "'");
  return x;
}

/// A limit value; ±DBL_MAX, what export writes for an unbounded limit (URDF has no infinity), is read
/// back as ±infinity.
inline double parse_limit(const char* s, const std::string& what) {
  const double x = parse_double(s, what);
  return std::abs(x) == std::numeric_limits<double>::max() ? std::copysign(std::numeric_limits<double>::infinity(), x)
                                                           : x;
}

inline Eigen::Vector3d parse_vec3(const char* s, const std::string& what, const Eigen::Vector3d& dflt) {
  if (!s) return dflt;
  std::istringstream in(s);
  Eigen::Vector3d v;
  std::string tok;
  for (int k = 0; k < 3; ++k) {
    if (!(in >> tok)) fail(what + ": expected 3 numbers in '" + std::string(s) + "'");
    v[k] = parse_double(tok.c_str(), what);
  }
  if (in >> tok) fail(what + ": expected 3 numbers in '" + std::string(s) + "'");
  return v;
}

inline SE3 parse_origin(const tinyxml2::XMLElement* parent, const std::string& what) {
  const tinyxml2::XMLElement* o = parent->FirstChildElement("origin");
  if (!o) return SE3::Identity();
  const Eigen::Vector3d xyz = parse_vec3(o->Attribute("xyz"), what + " origin xyz", Eigen::Vector3d::Zero());
  const Eigen::Vector3d rpy = parse_vec3(o->Attribute("rpy"), what + " origin rpy", Eigen::Vector3d::Zero());
  return SE3(rpy_to_matrix(rpy[0], rpy[1], rpy[2]), xyz);
}

struct Link {
  std::string name;
  Inertia inertia = Inertia::Zero();
  std::vector<int> child_joints;
  int parent_joint = -1;
};

struct Joint {
  std::string name, type, parent, child;
  SE3 origin = SE3::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  double lower = -std::numeric_limits<double>::infinity(), upper = std::numeric_limits<double>::infinity();
  double velocity = std::numeric_limits<double>::infinity(), effort = std::numeric_limits<double>::infinity();
};

inline Link parse_link(const tinyxml2::XMLElement* e) {
  Link l;
  const char* name = e->Attribute("name");
  if (!name || !*name) fail("a <link> has no name");
  l.name = name;
  const std::string what = "link '" + l.name + "'";
  if (const tinyxml2::XMLElement* in = e->FirstChildElement("inertial")) {
    const SE3 o = parse_origin(in, what + " inertial");
    const tinyxml2::XMLElement* m = in->FirstChildElement("mass");
    if (!m) fail(what + ": <inertial> without <mass>");
    const double mass = parse_double(m->Attribute("value"), what + " mass");
    Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
    if (const tinyxml2::XMLElement* t = in->FirstChildElement("inertia")) {
      // every value parsed before any is stored (a throw inside Eigen's comma initializer asserts)
      auto get = [&](const char* k) { return parse_double(t->Attribute(k), what + " inertia " + k); };
      const double xx = get("ixx"), xy = get("ixy"), xz = get("ixz"), yy = get("iyy"), yz = get("iyz"), zz = get("izz");
      I(0, 0) = xx, I(1, 1) = yy, I(2, 2) = zz;
      I(0, 1) = I(1, 0) = xy, I(0, 2) = I(2, 0) = xz, I(1, 2) = I(2, 1) = yz;
    }
    l.inertia = Inertia(mass, o.translation, o.rotation * I * o.rotation.transpose());
    check_inertia(l.inertia, what);
  }
  return l;
}

inline Joint parse_joint(const tinyxml2::XMLElement* e) {
  Joint j;
  const char* name = e->Attribute("name");
  if (!name || !*name) fail("a <joint> has no name");
  j.name = name;
  const std::string what = "joint '" + j.name + "'";
  const char* type = e->Attribute("type");
  if (!type) fail(what + ": no type");
  j.type = type;
  if (j.type == "floating" || j.type == "planar") fail(what + ": unsupported joint type '" + j.type + "'");
  if (j.type != "revolute" && j.type != "continuous" && j.type != "prismatic" && j.type != "fixed")
    fail(what + ": unknown joint type '" + j.type + "'");
  const tinyxml2::XMLElement* p = e->FirstChildElement("parent");
  const tinyxml2::XMLElement* c = e->FirstChildElement("child");
  if (!p || !p->Attribute("link")) fail(what + ": missing <parent link=...>");
  if (!c || !c->Attribute("link")) fail(what + ": missing <child link=...>");
  j.parent = p->Attribute("link");
  j.child = c->Attribute("link");
  j.origin = parse_origin(e, what);
  if (const tinyxml2::XMLElement* a = e->FirstChildElement("axis"))
    j.axis = parse_vec3(a->Attribute("xyz"), what + " axis", Eigen::Vector3d::UnitX());
  if (j.type != "fixed" && j.axis.norm() < 1e-12) fail(what + ": zero axis");
  j.axis.normalize();
  if (const tinyxml2::XMLElement* l = e->FirstChildElement("limit")) {
    if (j.type != "continuous") {
      if (l->Attribute("lower")) j.lower = parse_limit(l->Attribute("lower"), what + " lower limit");
      if (l->Attribute("upper")) j.upper = parse_limit(l->Attribute("upper"), what + " upper limit");
    }
    if (l->Attribute("velocity")) j.velocity = parse_limit(l->Attribute("velocity"), what + " velocity limit");
    if (l->Attribute("effort")) j.effort = parse_limit(l->Attribute("effort"), what + " effort limit");
    if (j.lower > j.upper) fail(what + ": lower limit above upper limit");
  }
  return j;
}

/// Builds the model from parsed links and joints.
class TreeBuilder {
 public:
  TreeBuilder(std::string robot, std::vector<Link> links, std::vector<Joint> joints, const LoadOptions& opt)
      : links_(std::move(links)), joints_(std::move(joints)), opt_(opt), builder_(std::move(robot)) {
    for (int i = 0; i < static_cast<int>(links_.size()); ++i)
      if (!link_index_.emplace(links_[i].name, i).second) fail("duplicate link name '" + links_[i].name + "'");
    std::map<std::string, int> joint_names;
    for (int j = 0; j < static_cast<int>(joints_.size()); ++j) {
      const Joint& jt = joints_[j];
      if (!joint_names.emplace(jt.name, j).second) fail("duplicate joint name '" + jt.name + "'");
      const int p = link(jt.parent, "joint '" + jt.name + "': missing parent link");
      const int c = link(jt.child, "joint '" + jt.name + "': missing child link");
      if (links_[c].parent_joint >= 0)
        fail("link '" + jt.child + "' has two parents (joints '" + joints_[links_[c].parent_joint].name + "' and '" +
             jt.name + "')");
      links_[c].parent_joint = j;
      links_[p].child_joints.push_back(j);
    }
  }

  Model build() {
    if (links_.empty()) fail("the robot has no link");
    std::vector<std::string> roots;
    for (const Link& l : links_)
      if (l.parent_joint < 0) roots.push_back(l.name);
    if (roots.empty()) fail("no root link: the joints form a cycle");
    if (roots.size() > 1)
      fail("several root links ('" + roots[0] + "', '" + roots[1] + "'): the links are not one tree");
    const int root = link_index_.at(roots[0]);
    std::vector<bool> seen(links_.size(), false);
    mark(root, seen);
    for (std::size_t i = 0; i < links_.size(); ++i)
      if (!seen[i])
        fail("link '" + links_[i].name + "' is not connected to the root '" + roots[0] + "' (the joints form a cycle)");

    const Link& r = links_[root];
    if (r.name == "world") {
      if (scalar_value(r.inertia.mass) > 0.0) fail("link 'world' has mass");
      children(root, 0, SE3::Identity());
    } else if (opt_.floating_base) {
      const int b =
          builder_.add_joint(0, JointModel::floating(), SE3::Identity(), opt_.root_joint_name, r.name, r.inertia);
      children(root, b, SE3::Identity());
    } else {
      builder_.add_fixed_body(0, SE3::Identity(), r.name, r.inertia);
      children(root, 0, SE3::Identity());
    }
    return builder_.build();
  }

 private:
  int link(const std::string& n, const std::string& what) const {
    auto it = link_index_.find(n);
    if (it == link_index_.end()) fail(what + " '" + n + "'");
    return it->second;
  }
  void mark(int root, std::vector<bool>& seen) const {  // iterative: chains may be 100 000 links long
    std::vector<int> stack{root};
    while (!stack.empty()) {
      const int l = stack.back();
      stack.pop_back();
      seen[l] = true;
      for (int j : links_[l].child_joints) {
        const int c = link_index_.at(joints_[j].child);
        if (!seen[c]) stack.push_back(c);
      }
    }
  }

  bool light(const Link& l) const { return l.inertia.mass <= opt_.fuse_mass_threshold; }
  /// The single joint below link `l` if it is of one of the two types and has an identity origin.
  int next_in_chain(const Link& l, const char* t1, const char* t2) const {
    if (l.child_joints.size() != 1 || !light(l)) return -1;
    const Joint& j = joints_[l.child_joints[0]];
    if ((j.type != t1 && j.type != t2) || !j.origin.isApprox(SE3::Identity(), 0.0)) return -1;
    return l.child_joints[0];
  }
  /// Joints j0, j0+... forming a chain of `n` joints of the given types from joint j0.
  std::vector<int> chain(int j0, int n, const char* t1, const char* t2) const {
    std::vector<int> c{j0};
    while (static_cast<int>(c.size()) < n) {
      const int next = next_in_chain(links_[link_index_.at(joints_[c.back()].child)], t1, t2);
      if (next < 0) return {};
      c.push_back(next);
    }
    return c;
  }
  static std::string common_name(const std::vector<int>& c, const std::vector<Joint>& joints) {
    std::string p = joints[c[0]].name;
    for (int j : c) {
      std::size_t k = 0;
      while (k < p.size() && k < joints[j].name.size() && p[k] == joints[j].name[k]) ++k;
      p.resize(k);
    }
    while (!p.empty() && (p.back() == '_' || p.back() == '-')) p.pop_back();
    return p.empty() ? joints[c[0]].name : p;
  }
  static bool orthonormal_xyz(const std::vector<int>& c, const std::vector<Joint>& joints, int first) {
    for (int k = 0; k < 3; ++k)
      if (!joints[c[first + k]].axis.isApprox(Eigen::Vector3d::Unit(k), 0.0)) return false;
    return true;
  }

  /// Where a link sits: rigidly attached to builder body `body` at body_T_link.
  struct Attached {
    int link, body;
    SE3 body_T_link;
  };
  /// Adds every joint below link `l`, depth first in document order (as a recursion would, without its
  /// stack depth: a chain of 100 000 links overflowed it).
  void children(int l, int body, const SE3& body_T_link) {
    std::vector<std::pair<int, Attached>> stack;  // (joint, where its parent link sits)
    auto push_children = [&](const Attached& a) {
      const auto& kids = links_[a.link].child_joints;
      for (auto it = kids.rbegin(); it != kids.rend(); ++it) stack.emplace_back(*it, a);
    };
    push_children({l, body, body_T_link});
    while (!stack.empty()) {
      const auto [j, a] = stack.back();
      stack.pop_back();
      push_children(add(j, a.body, a.body_T_link));
    }
  }

  /// Adds joint j (and the chain it starts, when fused); returns where the last child link sits.
  Attached add(int j, int body, const SE3& body_T_link) {
    const Joint& jt = joints_[j];
    const SE3 placement = body_T_link * jt.origin;
    const int child = link_index_.at(jt.child);
    if (jt.type == "fixed") {
      builder_.add_fixed_body(body, placement, jt.child, links_[child].inertia);
      return {child, body, placement};
    }
    if (opt_.fuse_euler_chains) {
      std::vector<int> c;
      if (jt.type == "prismatic" && body == 0 && jt.parent == "world") c = floating_chain(j);
      if (c.size() == 6) return add_euler(c, JointType::Floating, body, placement);
      if (jt.type != "prismatic") {
        c = chain(j, 3, "revolute", "continuous");
        if (c.size() == 3 && euler_axes_ok(c)) return add_euler(c, JointType::Spherical, body, placement);
      }
    }
    JointLimits lim;
    lim.lower = Eigen::VectorXd::Constant(1, jt.lower);
    lim.upper = Eigen::VectorXd::Constant(1, jt.upper);
    lim.velocity = Eigen::VectorXd::Constant(1, jt.velocity);
    lim.effort = Eigen::VectorXd::Constant(1, jt.effort);
    const JointModel jm = jt.type == "prismatic" ? JointModel::prismatic(jt.axis) : JointModel::revolute(jt.axis);
    const int b = builder_.add_joint(body, jm, placement, jt.name, jt.child, links_[child].inertia, lim);
    return {child, b, SE3::Identity()};
  }

  /// world -> prismatic x, y, z -> three revolute joints, all through light links: a floating base.
  std::vector<int> floating_chain(int j) const {
    std::vector<int> t = chain(j, 3, "prismatic", "prismatic");
    if (t.size() != 3 || !orthonormal_xyz(t, joints_, 0)) return {};
    const int r = next_in_chain(links_[link_index_.at(joints_[t[2]].child)], "revolute", "continuous");
    if (r < 0) return {};
    std::vector<int> rot = chain(r, 3, "revolute", "continuous");
    if (rot.size() != 3 || !euler_axes_ok(rot)) return {};
    t.insert(t.end(), rot.begin(), rot.end());
    return t;
  }

  bool euler_axes_ok(const std::vector<int>& c) const {
    for (int k = 0; k < 2; ++k)
      if (std::abs(joints_[c[k]].axis.dot(joints_[c[k + 1]].axis)) > 1.0 - 1e-9) return false;
    return true;
  }

  Attached add_euler(const std::vector<int>& c, JointType type, int body, const SE3& placement) {
    const int n = static_cast<int>(c.size());
    Eigen::Matrix3d axes;
    for (int k = 0; k < 3; ++k) axes.col(k) = joints_[c[n - 3 + k]].axis;
    JointLimits lim{Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n)};
    for (int k = 0; k < n; ++k) {
      const Joint& jk = joints_[c[k]];
      lim.lower[k] = jk.lower;
      lim.upper[k] = jk.upper;
      lim.velocity[k] = jk.velocity;
      lim.effort[k] = jk.effort;
    }
    const int last = link_index_.at(joints_[c.back()].child);
    Inertia I = links_[last].inertia;
    for (int k = 0; k + 1 < n; ++k) I += links_[link_index_.at(joints_[c[k]].child)].inertia;  // light links
    const JointModel jm = type == JointType::Floating ? JointModel::floating(axes) : JointModel::spherical(axes);
    std::vector<std::string> names;
    for (int j : c) names.push_back(joints_[j].name);
    const int b = builder_.add_joint(body, jm, placement, common_name(c, joints_), links_[last].name, I, lim, names);
    return {last, b, SE3::Identity()};
  }

  std::vector<Link> links_;
  std::vector<Joint> joints_;
  LoadOptions opt_;
  ModelBuilder builder_;
  std::map<std::string, int> link_index_;
};

}  // namespace detail

/// \brief Model from URDF text. Throws std::invalid_argument naming the offending element.
inline Model load_from_string(const std::string& xml, const LoadOptions& options = {}) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS)
    detail::fail(std::string("malformed XML: ") + (doc.ErrorStr() ? doc.ErrorStr() : "parse error"));
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) detail::fail("no <robot> element");
  std::vector<detail::Link> links;
  std::vector<detail::Joint> joints;
  for (const auto* e = robot->FirstChildElement("link"); e; e = e->NextSiblingElement("link"))
    links.push_back(detail::parse_link(e));
  for (const auto* e = robot->FirstChildElement("joint"); e; e = e->NextSiblingElement("joint"))
    joints.push_back(detail::parse_joint(e));
  const char* name = robot->Attribute("name");
  return detail::TreeBuilder(name ? name : "robot", std::move(links), std::move(joints), options).build();
}

/// \brief Model from a URDF file.
/// Only a regular file of at most io::kMaxInputBytes is read; a bad path or file throws std::invalid_argument.
inline Model load(const std::string& path, const LoadOptions& options = {}) {
  const std::string text = io::read_regular_file(path, "urdf");
  try {
    return load_from_string(text, options);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(e.what()) + " (in '" + path + "')");
  }
}

namespace detail {
inline std::string num(double x) { return io::xml_number(x); }
/// An unbounded limit: URDF has no infinity and urdfdom requires lower/upper on prismatic and
/// effort/velocity on revolute and prismatic joints, so ±DBL_MAX (read back as ±infinity by parse_limit).
inline std::string limit_num(double x) {
  return std::isfinite(x) ? num(x) : num(std::copysign(std::numeric_limits<double>::max(), x));
}
inline std::string xml(const std::string& name) { return io::xml_attribute(name, "urdf"); }
inline std::string vec(const Eigen::Vector3d& v) { return num(v[0]) + " " + num(v[1]) + " " + num(v[2]); }
inline std::string origin(const SE3& M) {
  return "<origin xyz=\"" + vec(M.translation) + "\" rpy=\"" + vec(matrix_to_rpy(M.rotation)) + "\"/>";
}
/// A link; a massless one with an explicit zero inertial (a bare <link/> is 1 kg with unit inertia in DART).
inline void write_link(std::ostream& os, const std::string& name, const Inertia& I) {
  const Eigen::Matrix3d& J = I.inertia;
  os << "  <link name=\"" << xml(name) << "\">\n    <inertial>\n      <origin xyz=\"" << vec(I.lever)
     << "\" rpy=\"0 0 0\"/>\n"
     << "      <mass value=\"" << num(I.mass) << "\"/>\n      <inertia ixx=\"" << num(J(0, 0)) << "\" ixy=\""
     << num(J(0, 1)) << "\" ixz=\"" << num(J(0, 2)) << "\" iyy=\"" << num(J(1, 1)) << "\" iyz=\"" << num(J(1, 2))
     << "\" izz=\"" << num(J(2, 2)) << "\"/>\n    </inertial>\n  </link>\n";
}
inline void write_joint(std::ostream& os, const std::string& name, const char* type, const std::string& parent,
                        const std::string& child, const SE3& M, const Eigen::Vector3d& axis, const Model& model,
                        int k) {
  std::string t = type;
  const double lo = k >= 0 ? model.lower_position_limit()[k] : 0, up = k >= 0 ? model.upper_position_limit()[k] : 0;
  if (t == "revolute" && !(std::isfinite(lo) && std::isfinite(up))) t = "continuous";
  os << "  <joint name=\"" << xml(name) << "\" type=\"" << t << "\">\n    <parent link=\"" << xml(parent)
     << "\"/>\n    <child link=\"" << xml(child) << "\"/>\n    " << origin(M) << "\n";
  if (t != "fixed") {
    os << "    <axis xyz=\"" << vec(axis) << "\"/>\n";
    const double effort = model.effort_limit()[k], velocity = model.velocity_limit()[k];
    if (t == "continuous") {
      std::string lim;
      if (std::isfinite(effort)) lim += " effort=\"" + num(effort) + "\"";
      if (std::isfinite(velocity)) lim += " velocity=\"" + num(velocity) + "\"";
      if (!lim.empty()) os << "    <limit" << lim << "/>\n";
    } else {
      os << "    <limit lower=\"" << limit_num(lo) << "\" upper=\"" << limit_num(up) << "\" effort=\""
         << limit_num(effort) << "\" velocity=\"" << limit_num(velocity) << "\"/>\n";
    }
  }
  os << "  </joint>\n";
}
/// Names for the links and joints export invents (chain links, frame joints), distinct from every
/// name of the model and from each other.
class NameSet {
 public:
  explicit NameSet(const Model& model) {
    for (int i = 0; i < model.nbodies(); ++i) used_.insert(model.body_name(i)), used_.insert(model.joint_name(i));
    for (int k = 0; k < model.nv(); ++k) used_.insert(model.coordinate_name(k));
    for (const auto& f : model.frames()) used_.insert(f.name);
  }
  std::string invent(const std::string& base) {
    std::string n = base;
    for (int k = 2; used_.count(n); ++k) n = base + "_" + std::to_string(k);
    used_.insert(n);
    return n;
  }

 private:
  std::set<std::string> used_;
};
}  // namespace detail

/// \brief URDF text of a model (see the file comment for how 3- and 6-dof joints are written).
inline std::string to_string(const Model& model) {
  std::ostringstream os;
  detail::NameSet names(model);
  os << "<?xml version=\"1.0\"?>\n<!-- exported by mcmotion -->\n<robot name=\"" << detail::xml(model.name)
     << "\">\n  <link name=\"world\"/>\n";
  auto link_name = [&](int b) { return b == 0 ? std::string("world") : model.body_name(b); };
  for (int i = 1; i < model.nbodies(); ++i) {
    const auto& jm = model.joint(i);
    const std::string parent = link_name(model.parent(i));
    detail::write_link(os, model.body_name(i), model.inertia(i));
    if (jm.type == JointType::Revolute || jm.type == JointType::Prismatic) {
      detail::write_joint(os, model.joint_name(i), jm.type == JointType::Revolute ? "revolute" : "prismatic", parent,
                          model.body_name(i), model.joint_placement(i), jm.axes.col(0), model, jm.idx_v);
      continue;
    }
    std::string prev = parent;
    for (int k = 0; k < jm.nv; ++k) {
      const bool last = k == jm.nv - 1;
      const std::string child =
          last ? model.body_name(i) : names.invent(model.joint_name(i) + "_link" + std::to_string(k + 1));
      if (!last) detail::write_link(os, child, Inertia::Zero());
      const bool translation = jm.type == JointType::Floating && k < 3;
      const Eigen::Vector3d axis =
          translation ? Eigen::Vector3d::Unit(k) : Eigen::Vector3d(jm.axes.col(k - (jm.nv - 3)));
      detail::write_joint(os, model.coordinate_name(jm.idx_v + k), translation ? "prismatic" : "revolute", prev, child,
                          k == 0 ? model.joint_placement(i) : SE3::Identity(), axis, model, jm.idx_v + k);
      prev = child;
    }
  }
  for (const auto& f : model.frames()) {
    if (f.type == FrameType::Body) continue;
    detail::write_link(os, f.name, Inertia::Zero());
    detail::write_joint(os, names.invent(f.name + "_fixed"), "fixed", link_name(f.body), f.name, f.body_T_frame,
                        Eigen::Vector3d::UnitX(), model, -1);
  }
  os << "</robot>\n";
  return os.str();
}

/// \brief Writes the URDF of a model to `path` atomically (temporary file, then rename).
inline void save(const Model& model, const std::string& path) {
  try {
    io::write_file_atomically(path, to_string(model));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("urdf: ") + e.what());
  }
}

}  // namespace urdf
}  // namespace mcmotion
