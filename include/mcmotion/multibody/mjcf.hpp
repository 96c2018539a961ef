#pragma once
/// \file
/// \brief MJCF export (MuJoCo's model format) of a model, and keyframe files for its motions.
///
/// Every coordinate of the model becomes one MuJoCo joint of the same name, in the same order, so that
/// MuJoCo's qpos, qvel and qacc are our q, v and a, number for number:
///  - revolute → `hinge`, prismatic → `slide`, about the model's axis;
///  - spherical → three `hinge`s in the child body, about the three Euler axes. MuJoCo applies the joints
///    of a body one after the other, each about its axis in the frame the previous ones left, which is
///    exactly the product of exponentials R = exp([a0]q0) exp([a1]q1) exp([a2]q2) (multibody/joint.hpp);
///  - the floating base → three `slide`s (x, y, z in the parent frame), then three `hinge`s. Not a MuJoCo
///    `free` joint: a free joint's qpos holds a quaternion and its qvel mixes world and body axes, so
///    every state and limit would need converting; the 6-dof chain keeps the coordinates, their limits
///    and the replay of a motion exact (a free joint is written by nothing here).
/// Bodies keep their names and their joint placement (`pos`, `quat`); inertias are explicit
/// (`inertial` at the centre of mass, principal axes and moments, `inertiafromgeom="false"`). MuJoCo refuses a
/// moving body without mass or with a zero principal moment: a massless body whose only child sits at its
/// origin with the same axes and which holds no frame (the links of a joint chain, e.g. elbow → forearm
/// rotation) is merged into that child, its joints first, which is exact; any other such body gets the
/// floors `Options::min_mass` and `min_inertia` (the one place where the export is not exact, by
/// about min_inertia × acceleration; a point mass is such a body; a principal moment below
/// min_inertia is raised to it). Armature,
/// damping and friction loss are 0; position limits become `range` with `limited="true"` (MuJoCo has no
/// velocity limits; effort limits become the motors' `ctrlrange`). Frames become sites of the same name;
/// `Options::sites` adds more (contact points). Geometry is for viewing only: capsules from each body to
/// its children, sized from the body's mass, with no mass and no collision (`contype="0"
/// conaffinity="0"`), and the `world_geoms` (floor, seats, ...).

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "mcmotion/io/atomic_file.hpp"
#include "mcmotion/io/xml_text.hpp"
#include "mcmotion/multibody/model.hpp"

namespace mcmotion {
namespace mjcf {

/// A geometry for viewing: MuJoCo `type` (plane, box, sphere, capsule, cylinder) and `size` (its
/// half-sizes, as MuJoCo reads them), placed by `pose` in the world.
struct Geom {
  std::string name;
  std::string type = "box";
  SE3 pose = SE3::Identity();
  Eigen::Vector3d size = Eigen::Vector3d::Constant(0.05);
  Eigen::Vector4d rgba = Eigen::Vector4d(0.6, 0.6, 0.6, 1.0);
};

/// A site at `frame_T_site` in a frame of the model (by frame index).
struct Site {
  std::string name;
  int frame = 0;
  SE3 frame_T_site = SE3::Identity();
  double size = 0.012;
  Eigen::Vector4d rgba = Eigen::Vector4d(0.9, 0.2, 0.1, 1.0);
};

struct Options {
  bool frame_sites = true;        ///< every frame of the model (but the bodies') as a site of its name
  bool segment_geoms = true;      ///< capsules from each body to its children (viewing only)
  double segment_density = 1000;  ///< kg/m³: a segment's radius is that of a cylinder of its mass
  bool motors = true;             ///< one motor per coordinate outside the floating base, gear 1
  double timestep = 0.002;        ///< s, MuJoCo's integration step
  double min_mass = 1e-9;         ///< kg, floor of a moving body's mass (MuJoCo refuses 0)
  double min_inertia = 1e-12;     ///< kg·m², added to the principal moments of an inertia below it
  std::vector<Geom> world_geoms;
  std::vector<Site> sites;
};

namespace detail {
[[noreturn]] inline void fail(const std::string& msg) { throw std::invalid_argument("mjcf: " + msg); }
inline std::string num(double x) { return io::xml_number(x); }
inline std::string name(const std::string& s) { return io::xml_attribute(s, "mjcf"); }
inline std::string vec(const Eigen::Ref<const Eigen::VectorXd>& v) {
  std::string s;
  for (Eigen::Index k = 0; k < v.size(); ++k) s += (k ? " " : "") + num(v[k]);
  return s;
}
/// pos and quat (w x y z) attributes of a placement.
inline std::string pose(const SE3& M) {
  const Eigen::Quaterniond q(M.rotation);
  return "pos=\"" + vec(M.translation) + "\" quat=\"" + vec(Eigen::Vector4d(q.w(), q.x(), q.y(), q.z())) + "\"";
}
inline std::string rgba(const Eigen::Vector4d& c) { return "rgba=\"" + vec(c) + "\""; }
inline bool finite(const SE3& M) { return M.rotation.allFinite() && M.translation.allFinite(); }

/// MuJoCo wants names unique per kind (body, joint, site, geom, actuator); ours may be reused across kinds.
class Names {
 public:
  void claim(const std::string& kind, const std::string& n) {
    if (n.empty()) fail("an empty " + kind + " name");
    if (!used_.insert(kind + '\n' + n).second) fail("the " + kind + " name '" + n + "' is used twice");
  }
  std::string invent(const std::string& kind, const std::string& base) {
    std::string n = base;
    for (int k = 2; used_.count(kind + '\n' + n); ++k) n = base + "_" + std::to_string(k);
    claim(kind, n);
    return n;
  }

 private:
  std::set<std::string> used_;
};

class Writer {
 public:
  Writer(const Model& m, const Options& o) : m_(m), o_(o) {
    names_.claim("body", "world");  // MuJoCo's world body (a Model already has it as body 0)
    for (int b = 1; b < m.nbodies(); ++b) names_.claim("body", m.body_name(b));
    for (int k = 0; k < m.nv(); ++k) names_.claim("joint", m.coordinate_name(k));
    sites_.resize(m.nbodies());
    if (o.frame_sites)
      for (int f = 0; f < m.nframes(); ++f)
        if (m.frame(f).type != FrameType::Body) add_site(m.frame(f).name, f, SE3::Identity(), 0.01, {0.2, 0.5, 0.9, 1});
    for (const Site& s : o.sites) {
      if (s.frame < 0 || s.frame >= m.nframes()) fail("site '" + s.name + "': no frame " + std::to_string(s.frame));
      if (!(std::isfinite(s.size) && s.size > 0)) fail("site '" + s.name + "': size must be positive");
      add_site(s.name, s.frame, s.frame_T_site, s.size, s.rgba);
    }
  }

  std::string write() {
    const Eigen::Vector3d g = m_.gravity().linear;
    if (!g.allFinite()) fail("gravity is not finite");
    if (!(std::isfinite(o_.timestep) && o_.timestep > 0)) fail("timestep must be positive");
    os_ << "<mujoco model=\"" << name(m_.name.empty() ? std::string("mcmotion") : m_.name) << "\">\n"
        << "  <!-- exported by mcmotion: qpos, qvel, qacc are the model's q, v, a "
           "(include/mcmotion/multibody/mjcf.hpp) "
           "-->\n"
        << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
        << "  <option timestep=\"" << num(o_.timestep) << "\" gravity=\"" << vec(g) << "\"/>\n"
        << "  <default>\n    <joint armature=\"0\" damping=\"0\" frictionloss=\"0\" limited=\"false\"/>\n"
        << "    <geom contype=\"0\" conaffinity=\"0\" group=\"1\"/>\n  </default>\n"
        << "  <worldbody>\n    <light name=\"" << names_.invent("light", "top") << "\" pos=\"0 0 3\" dir=\"0 0 -1\" "
        << "directional=\"true\"/>\n";
    for (const Geom& gm : o_.world_geoms) write_world_geom(gm);
    write_sites(0, "    ");
    for (int c : m_.children(0)) write_body(c, "    ");
    os_ << "  </worldbody>\n";
    if (next_dof_ != m_.nv()) fail("the bodies are not in depth-first order");  // Model guarantees it
    write_motors();
    os_ << "</mujoco>\n";
    return os_.str();
  }

 private:
  void add_site(const std::string& n, int frame, const SE3& frame_T_site, double size, const Eigen::Vector4d& c) {
    const auto& f = m_.frame(frame);
    const SE3 body_T_site = f.body_T_frame * frame_T_site;
    if (!finite(body_T_site)) fail("site '" + n + "': placement is not finite");
    names_.claim("site", n);
    sites_[f.body].push_back("<site name=\"" + name(n) + "\" " + pose(body_T_site) + " size=\"" + num(size) + "\" " +
                             rgba(c) + "/>");
  }

  void write_world_geom(const Geom& gm) {
    static const std::set<std::string> types = {"plane", "box", "sphere", "capsule", "cylinder", "ellipsoid"};
    if (!types.count(gm.type)) fail("geom '" + gm.name + "': unknown type '" + gm.type + "'");
    if (!gm.size.allFinite() || (gm.size.array() < 0).any()) fail("geom '" + gm.name + "': bad size");
    if (!finite(gm.pose) || !gm.rgba.allFinite()) fail("geom '" + gm.name + "': pose or colour not finite");
    const std::string n = gm.name.empty() ? names_.invent("geom", "world_geom") : gm.name;
    if (!gm.name.empty()) names_.claim("geom", n);
    os_ << "    <geom name=\"" << name(n) << "\" type=\"" << gm.type << "\" " << pose(gm.pose) << " size=\""
        << vec(gm.size) << "\" " << rgba(gm.rgba) << "/>\n";
  }

  void write_sites(int body, const std::string& in) {
    for (const auto& s : sites_[body]) os_ << in << s << "\n";
  }

  /// A massless body merged into its only child (see the file comment).
  bool merged_into_child(int b) const {
    const Inertia& I = m_.inertia(b);
    if (I.mass != 0.0 || !I.inertia.isZero(0.0) || m_.children(b).size() != 1) return false;
    const SE3& M = m_.joint_placement(m_.children(b)[0]);
    if (!M.translation.isZero(0.0) || !M.rotation.isIdentity(0.0)) return false;
    for (const auto& f : m_.frames())
      if (f.body == b && f.type != FrameType::Body) return false;
    return true;
  }

  /// `inertial` of a body: principal axes (`quat`) and moments (`diaginertia`) from Eigen's solver, since
  /// MuJoCo's own diagonalization of a `fullinertia` is accurate to only ~1e-9 (measured: torques off by
  /// 5e-9 relative); a mass or principal moment below the floors raised to them.
  std::string inertial(int b) const {
    const Inertia& I = m_.inertia(b);
    if (!I.inertia.allFinite() || !std::isfinite(I.mass) || !I.lever.allFinite())
      fail("body '" + m_.body_name(b) + "': inertia is not finite");
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I.inertia);
    Eigen::Matrix3d R = eig.eigenvectors();
    if (R.determinant() < 0) R.col(2) = -R.col(2);
    const Eigen::Vector3d d = eig.eigenvalues().cwiseMax(o_.min_inertia);
    return "<inertial " + pose(SE3(R, I.lever)) + " mass=\"" + num(std::max(I.mass, o_.min_mass)) +
           "\" diaginertia=\"" + vec(d) + "\"/>";
  }

  void write_joints(int b, const std::string& in) {
    const JointModel& jm = m_.joint(b);
    for (int k = 0; k < jm.nv; ++k) {
      const int dof = jm.idx_v + k;
      if (dof != next_dof_++) fail("the bodies are not in depth-first order");
      const bool slide = jm.type == JointType::Prismatic || (jm.type == JointType::Floating && k < 3);
      const Eigen::Vector3d axis = jm.type == JointType::Floating && k < 3
                                       ? Eigen::Vector3d::Unit(k)
                                       : Eigen::Vector3d(jm.axes.col(jm.type == JointType::Floating ? k - 3 : k));
      os_ << in << "<joint name=\"" << name(m_.coordinate_name(dof)) << "\" type=\"" << (slide ? "slide" : "hinge")
          << "\" pos=\"0 0 0\" axis=\"" << vec(axis) << "\"";
      const double lo = m_.lower_position_limit()[dof], up = m_.upper_position_limit()[dof];
      if (std::isfinite(lo) && std::isfinite(up))
        os_ << " limited=\"true\" range=\"" << num(lo) << ' ' << num(up) << '"';
      os_ << "/>\n";
    }
  }

  void write_body(int first, const std::string& in) {
    int b = first;
    while (merged_into_child(b)) b = m_.children(b)[0];
    if (!finite(m_.joint_placement(first))) fail("body '" + m_.body_name(first) + "': placement is not finite");
    const std::string in2 = in + "  ";
    os_ << in << "<body name=\"" << name(m_.body_name(b)) << "\" " << pose(m_.joint_placement(first)) << ">\n"
        << in2 << inertial(b) << "\n";
    for (int c = first;; c = m_.children(c)[0]) {
      write_joints(c, in2);
      if (c == b) break;
    }
    if (o_.segment_geoms) write_segments(b, in2);
    write_sites(b, in2);
    for (int c : m_.children(b)) write_body(c, in2);
    os_ << in << "</body>\n";
  }

  /// Capsules from the body origin to each child's joint (to twice the centre of mass for a leaf), of the
  /// radius of a cylinder holding the body's mass (shared among its segments), 1.5 to 15 cm.
  void write_segments(int b, const std::string& in) {
    std::vector<Eigen::Vector3d> ends;
    for (int c : m_.children(b)) ends.push_back(m_.joint_placement(c).translation);
    if (ends.empty()) ends.push_back(2.0 * m_.inertia(b).lever);
    const double mass = m_.inertia(b).mass / static_cast<double>(ends.size());
    const double density = std::isfinite(o_.segment_density) && o_.segment_density > 0 ? o_.segment_density : 1000.0;
    for (const auto& e : ends) {
      const double L = e.norm();
      const double r = std::clamp(L > 1e-9 ? std::sqrt(mass / (density * double(EIGEN_PI) * L)) : 0.05, 0.015, 0.15);
      const std::string n = names_.invent("geom", m_.body_name(b) + "_segment");
      if (L < 2 * r) {
        os_ << in << "<geom name=\"" << name(n) << "\" type=\"sphere\" size=\"" << num(r) << "\" pos=\"" << vec(0.5 * e)
            << "\" rgba=\"0.85 0.7 0.55 1\"/>\n";
        continue;
      }
      os_ << in << "<geom name=\"" << name(n) << "\" type=\"capsule\" size=\"" << num(r) << "\" fromto=\"0 0 0 "
          << vec(e) << "\" rgba=\"0.85 0.7 0.55 1\"/>\n";
    }
  }

  void write_motors() {
    if (!o_.motors) return;
    std::string body;
    for (int k = 0; k < m_.nv(); ++k) {
      if (m_.joint(m_.coordinate_body(k)).type == JointType::Floating) continue;
      const double e = m_.effort_limit()[k];
      body += "    <motor name=\"" + name(names_.invent("actuator", m_.coordinate_name(k) + "_motor")) + "\" joint=\"" +
              name(m_.coordinate_name(k)) + "\" gear=\"1\"";
      if (std::isfinite(e) && e > 0) body += " ctrllimited=\"true\" ctrlrange=\"" + num(-e) + " " + num(e) + "\"";
      body += "/>\n";
    }
    if (!body.empty()) os_ << "  <actuator>\n" << body << "  </actuator>\n";
  }

  const Model& m_;
  const Options& o_;
  Names names_;
  std::vector<std::vector<std::string>> sites_;
  std::ostringstream os_;
  int next_dof_ = 0;
};
}  // namespace detail

/// \brief MJCF text of a model (see the file comment for how joints, inertias and frames are written).
inline std::string to_string(const Model& model, const Options& options = {}) {
  return detail::Writer(model, options).write();
}

/// \brief Writes the MJCF of a model to `path` atomically.
inline void save(const Model& model, const std::string& path, const Options& options = {}) {
  const std::string text = to_string(model, options);
  try {
    io::write_file_atomically(path, text);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("mjcf: ") + e.what());
  }
}

/// \brief A motion as MuJoCo keyframes: an MJCF file that includes `model_file` (a path relative to the
/// keyframe file, as MuJoCo resolves it) and holds one `key` per row of `q` (and of `v` when given, else
/// qvel 0), named `<prefix><row>`, at `time`. Open it in MuJoCo's `simulate` and step through the keys.
inline std::string keyframes_to_string(const std::string& model_file, const Eigen::VectorXd& time,
                                       const Eigen::MatrixXd& q, const Eigen::MatrixXd* v = nullptr,
                                       const std::string& prefix = "t") {
  if (q.rows() != time.size())
    detail::fail("keyframes: " + std::to_string(q.rows()) + " rows of q for " + std::to_string(time.size()) + " times");
  if (v && (v->rows() != q.rows() || v->cols() != q.cols())) detail::fail("keyframes: v and q differ in size");
  if (!time.allFinite() || !q.allFinite() || (v && !v->allFinite())) detail::fail("keyframes: a value is not finite");
  std::ostringstream os;
  os << "<mujoco>\n  <include file=\"" << detail::name(model_file) << "\"/>\n  <keyframe>\n";
  for (Eigen::Index i = 0; i < q.rows(); ++i) {
    os << "    <key name=\"" << detail::name(prefix + std::to_string(i)) << "\" time=\"" << detail::num(time[i])
       << "\" qpos=\"" << detail::vec(q.row(i).transpose()) << '"';
    if (v) os << " qvel=\"" << detail::vec(v->row(i).transpose()) << '"';
    os << "/>\n";
  }
  os << "  </keyframe>\n</mujoco>\n";
  return os.str();
}

}  // namespace mjcf
}  // namespace mcmotion
