#pragma once
/// \file
/// \brief ModelBuilder: the one way to make a Model. Checks every input and names the offending
/// element; build() numbers the bodies depth-first (so subtrees are contiguous) and derives lookups.
/// Body ids returned by the builder are the builder's own; after build() refer to bodies by name.
///
/// Magnitudes are bounded so that a model's derived quantities (merged and composite inertias, total
/// mass, placements) stay finite: translations and centres of mass within kMaxLength of their frame,
/// masses up to kMaxMass, rotational inertias up to kMaxMass * kMaxLength^2 (docs/reliability.md).

#include <string>
#include <vector>

#include "mcmotion/multibody/model.hpp"

namespace mcmotion {

/// Largest placement translation or centre-of-mass offset accepted by the builder, m.
constexpr double kMaxLength = 1e6;
/// Largest body mass accepted by the builder, kg.
constexpr double kMaxMass = 1e9;

template <typename Scalar_>
class ModelBuilderTpl {
 public:
  using Scalar = Scalar_;
  using Model = ModelTpl<Scalar>;
  using SE3 = SE3Tpl<Scalar>;
  using Inertia = InertiaTpl<Scalar>;
  using JointModel = JointModelTpl<Scalar>;

  explicit ModelBuilderTpl(std::string name = "model") {
    m_.name = std::move(name);
    m_.parents_.push_back(-1);
    m_.joints_.push_back(JointModel());
    m_.joints_.back().nv = 0;
    m_.placements_.push_back(SE3::Identity());
    m_.inertias_.push_back(Inertia::Zero());
    m_.body_names_.push_back("world");
    m_.joint_names_.push_back("universe");
    lim_.push_back(JointLimits{});
    names_.push_back({});
  }

  int nbodies() const { return static_cast<int>(m_.parents_.size()); }
  int body_id(const std::string& n) const {
    for (int i = 0; i < nbodies(); ++i)
      if (m_.body_names_[i] == n) return i;
    throw std::invalid_argument("model builder: unknown body '" + n + "'");
  }

  /// \brief Adds body `body_name` moved by joint `joint_name` relative to body `parent`.
  /// \param parent_T_joint the joint frame in the parent body frame; the body frame is the joint
  ///        frame moved by the joint, X_J(q).
  /// \param I the body's inertia in its own frame.
  /// \param coordinate_names optional names of the joint's coordinates (default: joint name, or joint
  ///        name + axis suffix for multi-dof joints)
  int add_joint(int parent, const JointModel& joint, const SE3& parent_T_joint, const std::string& joint_name,
                const std::string& body_name, const Inertia& I, const JointLimits& limits = {},
                const std::vector<std::string>& coordinate_names = {}) {
    if (!coordinate_names.empty() && static_cast<int>(coordinate_names.size()) != joint.nv)
      throw std::invalid_argument("joint '" + joint_name + "': " + std::to_string(coordinate_names.size()) +
                                  " coordinate names for " + std::to_string(joint.nv) + " coordinates");
    check_parent(parent, "joint '" + joint_name + "'");
    check_placement(parent_T_joint, "joint '" + joint_name + "' placement");
    check_body_inertia(I, "body '" + body_name + "'");
    check_limits(limits, joint.nv, joint_name);
    m_.parents_.push_back(parent);
    m_.joints_.push_back(joint);
    m_.placements_.push_back(parent_T_joint);
    m_.inertias_.push_back(I);
    m_.body_names_.push_back(body_name);
    m_.joint_names_.push_back(joint_name);
    lim_.push_back(limits);
    names_.push_back(coordinate_names);
    return nbodies() - 1;
  }

  /// \brief Adds a body welded to `parent` (a fixed joint): its inertia is merged into the parent and
  /// it becomes a frame of type Fixed named `body_name`. Returns the frame's index.
  int add_fixed_body(int parent, const SE3& parent_T_body, const std::string& body_name, const Inertia& I) {
    check_parent(parent, "fixed body '" + body_name + "'");
    check_placement(parent_T_body, "fixed body '" + body_name + "' placement");
    check_body_inertia(I, "body '" + body_name + "'");
    add_inertia(parent, Inertia::transformed(parent_T_body, I));
    return add_frame(body_name, parent, parent_T_body, FrameType::Fixed);
  }

  /// \brief Adds inertia (expressed in the body frame) to a body.
  void add_inertia(int body, const Inertia& I) {
    check_parent(body, "inertia");
    check_body_inertia(I, "inertia added to body '" + m_.body_names_[body] + "'");
    Inertia sum = m_.inertias_[body];
    sum += I;
    check_inertia(sum, "body '" + m_.body_names_[body] + "' with merged inertia");  // finite and physical
    m_.inertias_[body] = sum;
  }

  /// \brief Adds a named frame attached to `body`. Returns its index among the extra frames.
  int add_frame(const std::string& name, int body, const SE3& body_T_frame, FrameType type = FrameType::Operational) {
    check_parent(body, "frame '" + name + "'");
    check_placement(body_T_frame, "frame '" + name + "'");
    extra_frames_.push_back(FrameTpl<Scalar>{name, body, body_T_frame, type});
    return static_cast<int>(extra_frames_.size()) - 1;
  }

  void set_gravity(const Vector3Tpl<Scalar>& g) { m_.gravity_ = MotionTpl<Scalar>(g, Vector3Tpl<Scalar>::Zero()); }

  /// \brief The model, bodies numbered depth-first from the world.
  Model build() const {
    const int nb = nbodies();
    std::vector<std::vector<int>> kids(nb);
    for (int i = 1; i < nb; ++i) kids[m_.parents_[i]].push_back(i);
    std::vector<int> order, new_id(nb, -1), stack{0};
    while (!stack.empty()) {
      const int b = stack.back();
      stack.pop_back();
      new_id[b] = static_cast<int>(order.size());
      order.push_back(b);
      for (auto it = kids[b].rbegin(); it != kids[b].rend(); ++it) stack.push_back(*it);
    }
    Model m;
    m.name = m_.name;
    m.gravity_ = m_.gravity_;
    std::vector<JointLimits> lims;
    std::vector<std::vector<std::string>> cnames;
    for (int b : order) {
      cnames.push_back(names_[b]);
      m.parents_.push_back(b == 0 ? -1 : new_id[m_.parents_[b]]);
      m.joints_.push_back(m_.joints_[b]);
      m.placements_.push_back(m_.placements_[b]);
      m.inertias_.push_back(m_.inertias_[b]);
      m.body_names_.push_back(m_.body_names_[b]);
      m.joint_names_.push_back(m_.joint_names_[b]);
      lims.push_back(lim_[b]);
    }
    for (const auto& P : m.placements_)
      m.placement_is_translation_.push_back(P.rotation == Matrix3Tpl<Scalar>::Identity() ? 1 : 0);
    m.children_.assign(nb, {});
    for (int i = 1; i < nb; ++i) m.children_[m.parents_[i]].push_back(i);
    m.subtree_end_.assign(nb, 0);
    for (int i = nb - 1; i >= 0; --i) {
      m.subtree_end_[i] = i + 1;
      for (int c : m.children_[i]) m.subtree_end_[i] = std::max(m.subtree_end_[i], m.subtree_end_[c]);
    }
    int nv = 0;
    for (int i = 1; i < nb; ++i) {
      m.joints_[i].idx_v = nv;
      nv += m.joints_[i].nv;
    }
    m.nv_ = nv;
    const double inf = std::numeric_limits<double>::infinity();
    Eigen::VectorXd lo = Eigen::VectorXd::Constant(nv, -inf), up = Eigen::VectorXd::Constant(nv, inf),
                    vel = Eigen::VectorXd::Constant(nv, inf), eff = Eigen::VectorXd::Constant(nv, inf);
    m.coordinate_names_.clear();
    m.coordinate_body_.clear();
    for (int i = 1; i < nb; ++i) {
      const auto& j = m.joints_[i];
      const JointLimits& l = lims[i];
      if (l.lower.size()) lo.segment(j.idx_v, j.nv) = l.lower;
      if (l.upper.size()) up.segment(j.idx_v, j.nv) = l.upper;
      if (l.velocity.size()) vel.segment(j.idx_v, j.nv) = l.velocity;
      if (l.effort.size()) eff.segment(j.idx_v, j.nv) = l.effort;
      for (int k = 0; k < j.nv; ++k) {
        m.coordinate_names_.push_back(cnames[i].empty() ? coordinate_name(m.joint_names_[i], j, k) : cnames[i][k]);
        m.coordinate_body_.push_back(i);
      }
    }
    m.lower_ = lo.template cast<Scalar>();
    m.upper_ = up.template cast<Scalar>();
    m.velocity_ = vel.template cast<Scalar>();
    m.effort_ = eff.template cast<Scalar>();
    for (int i = 0; i < nb; ++i)
      m.frames_.push_back(FrameTpl<Scalar>{m.body_names_[i], i, SE3::Identity(), FrameType::Body});
    for (auto f : extra_frames_) {
      f.body = new_id[f.body];
      m.frames_.push_back(f);
    }
    for (int i = 0; i < nb; ++i) {
      insert_unique(m.body_index_, m.body_names_[i], i, "body");
      insert_unique(m.joint_index_, m.joint_names_[i], i, "joint");
    }
    for (int k = 0; k < nv; ++k)
      if (!m.joint_index_.count(m.coordinate_names_[k]))
        insert_unique(m.coordinate_index_, m.coordinate_names_[k], k, "coordinate");
    for (int f = 0; f < static_cast<int>(m.frames_.size()); ++f)
      insert_unique(m.frame_index_, m.frames_[f].name, f, "frame");
    return m;
  }

  /// \brief Coordinate k of a joint: its name, or name + axis suffix (x/y/z; tx..rz for a floating base).
  static std::string coordinate_name(const std::string& joint_name, const JointModel& j, int k) {
    if (j.nv == 1) return joint_name;
    static const char* xyz[] = {"x", "y", "z"};
    if (j.type == JointType::Floating && k < 3) return joint_name + "_t" + xyz[k];
    const int a = j.type == JointType::Floating ? k - 3 : k;
    const std::string axis = j.principal[a] >= 0 ? xyz[j.principal[a]] : std::to_string(a);
    return joint_name + (j.type == JointType::Floating ? "_r" : "_") + axis;
  }

 private:
  static void check_placement(const SE3& M, const std::string& what) {
    check_rotation(M.rotation, what);
    if (!M.translation.allFinite()) throw std::invalid_argument(what + ": non-finite translation");
    if (scalar_value(M.translation.norm()) > kMaxLength)
      throw std::invalid_argument(what + ": translation " + std::to_string(scalar_value(M.translation.norm())) +
                                  " m is beyond the " + std::to_string(kMaxLength) + " m limit");
  }
  static void check_body_inertia(const Inertia& I, const std::string& what) {
    check_inertia(I, what);
    if (scalar_value(I.mass) > kMaxMass)
      throw std::invalid_argument(what + ": mass " + std::to_string(scalar_value(I.mass)) + " kg is beyond the " +
                                  std::to_string(kMaxMass) + " kg limit");
    if (scalar_value(I.lever.norm()) > kMaxLength)
      throw std::invalid_argument(what + ": centre of mass " + std::to_string(scalar_value(I.lever.norm())) +
                                  " m from the body frame, beyond the " + std::to_string(kMaxLength) + " m limit");
    if (scalar_value(I.inertia.cwiseAbs().maxCoeff()) > kMaxMass * kMaxLength * kMaxLength)
      throw std::invalid_argument(what + ": rotational inertia beyond the " +
                                  std::to_string(kMaxMass * kMaxLength * kMaxLength) + " kg m^2 limit");
  }
  void check_parent(int parent, const std::string& what) const {
    if (parent < 0 || parent >= nbodies())
      throw std::invalid_argument(what + ": parent body " + std::to_string(parent) + " does not exist");
  }
  static void check_limits(const JointLimits& l, int nv, const std::string& joint) {
    auto size_ok = [&](const Eigen::VectorXd& v, const char* what) {
      if (v.size() != 0 && v.size() != nv)
        throw std::invalid_argument("joint '" + joint + "': " + what + " limit has size " + std::to_string(v.size()) +
                                    ", expected " + std::to_string(nv));
      if (v.hasNaN()) throw std::invalid_argument("joint '" + joint + "': NaN in " + what + " limit");
    };
    size_ok(l.lower, "lower");
    size_ok(l.upper, "upper");
    size_ok(l.velocity, "velocity");
    size_ok(l.effort, "effort");
    if (l.lower.size() && l.upper.size() && (l.lower.array() > l.upper.array()).any())
      throw std::invalid_argument("joint '" + joint + "': lower limit above upper limit");
    if ((l.velocity.array() < 0).any() || (l.effort.array() < 0).any())
      throw std::invalid_argument("joint '" + joint + "': negative velocity or effort limit");
  }
  static void insert_unique(std::unordered_map<std::string, int>& map, const std::string& n, int i, const char* what) {
    if (!map.emplace(n, i).second)
      throw std::invalid_argument(std::string("model: duplicate ") + what + " name '" + n + "'");
  }

  Model m_;
  std::vector<JointLimits> lim_;
  std::vector<std::vector<std::string>> names_;
  std::vector<FrameTpl<Scalar>> extra_frames_;
};

using ModelBuilder = ModelBuilderTpl<double>;

}  // namespace mcmotion
