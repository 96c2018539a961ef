// Models (names <-> indices, limits, inertias), their Data buffers, URDF, sample models, locked joints.
#include <optional>

#include <mcmotion/multibody/lock_joints.hpp>
#include <mcmotion/multibody/mjcf.hpp>
#include <mcmotion/multibody/sample_models.hpp>
#include <mcmotion/multibody/urdf.hpp>

#include "common.hpp"

namespace mcmotion::python {

namespace {
using Frame = FrameTpl<double>;

urdf::LoadOptions load_options(bool floating_base, const std::string& root_joint_name, bool fuse_euler_chains,
                               double fuse_mass_threshold) {
  urdf::LoadOptions o;
  o.floating_base = floating_base;
  o.root_joint_name = root_joint_name;
  o.fuse_euler_chains = fuse_euler_chains;
  o.fuse_mass_threshold = fuse_mass_threshold;
  return o;
}
template <typename F>
std::vector<std::string> names(int n, F name) {
  std::vector<std::string> out;
  for (int i = 0; i < n; ++i) out.push_back(name(i));
  return out;
}
}  // namespace

void bind_model(py::module_& m) {
  py::class_<Inertia>(m, "Inertia",
                      "Spatial inertia of a body: mass (kg), centre of mass (m, body frame), "
                      "rotational inertia about the centre of mass (kg m^2, body axes)")
      .def_readonly("mass", &Inertia::mass)
      .def_readonly("lever", &Inertia::lever)
      .def_readonly("inertia", &Inertia::inertia)
      .def("matrix", &Inertia::matrix, "the 6x6 spatial inertia about the body origin (linear rows first)");

  py::class_<Frame>(m, "Frame", "A named frame rigidly attached to a body")
      .def_readonly("name", &Frame::name)
      .def_readonly("body", &Frame::body, "index of the body it moves with (0: the world)")
      .def_readonly("placement", &Frame::body_T_frame, "body_T_frame")
      .def_readonly("type", &Frame::type);

  py::class_<Model>(m, "Model",
                    "A kinematic tree of rigid bodies. Body 0 is the world; body i > 0 moves with joint i. "
                    "Coordinates: q, v and a have nv entries (nq = nv: spherical and floating joints use "
                    "Euler-angle coordinates).")
      .def_readwrite("name", &Model::name)
      .def_property_readonly("nv", &Model::nv, "number of velocity coordinates")
      .def_property_readonly("nq", &Model::nq, "number of position coordinates (= nv)")
      .def_property_readonly("nbodies", &Model::nbodies, "number of bodies, the world (0) included")
      .def_property_readonly("nframes", &Model::nframes)
      .def_property_readonly("parents", &Model::parents, "parent body of each body (parents[0] = -1 or 0)")
      .def(
          "parent", [](const Model& md, const IndexOrName& b) { return md.parent(body_index(md, b)); }, py::arg("body"))
      .def(
          "children", [](const Model& md, const IndexOrName& b) { return md.children(body_index(md, b)); },
          py::arg("body"))
      .def_property_readonly(
          "body_names", [](const Model& md) { return names(md.nbodies(), [&](int i) { return md.body_name(i); }); })
      .def_property_readonly(
          "joint_names", [](const Model& md) { return names(md.nbodies(), [&](int i) { return md.joint_name(i); }); },
          "name of the joint of each body (entry 0: the world's, empty)")
      .def_property_readonly(
          "coordinate_names",
          [](const Model& md) { return names(md.nv(), [&](int k) { return md.coordinate_name(k); }); },
          "name of each coordinate of q (a 1-dof joint's coordinate has the joint's name)")
      .def_property_readonly(
          "frame_names", [](const Model& md) { return names(md.nframes(), [&](int f) { return md.frame(f).name; }); })
      .def("has_body", &Model::has_body, py::arg("name"))
      .def("has_joint", &Model::has_joint, py::arg("name"))
      .def("has_frame", &Model::has_frame, py::arg("name"))
      .def("body_id", &Model::body_id, py::arg("name"), "index of a body; ValueError if unknown")
      .def("joint_id", &Model::joint_id, py::arg("name"), "index of the body a joint moves; ValueError if unknown")
      .def("frame_id", &Model::frame_id, py::arg("name"), "index of a frame; ValueError if unknown")
      .def("idx_v", &Model::idx_v, py::arg("name"), "first index in q and v of a joint, or the index of a coordinate")
      .def("joint_nv", &Model::joint_nv, py::arg("name"), "number of coordinates of a joint")
      .def(
          "body_name",
          [](const Model& md, int i) {
            check_index(i, md.nbodies(), "body");
            return md.body_name(i);
          },
          py::arg("index"))
      .def(
          "joint_name",
          [](const Model& md, int i) {
            check_index(i, md.nbodies(), "body");
            return md.joint_name(i);
          },
          py::arg("index"))
      .def(
          "coordinate_name",
          [](const Model& md, int k) {
            check_index(k, md.nv(), "coordinate");
            return md.coordinate_name(k);
          },
          py::arg("index"))
      .def(
          "coordinate_body",
          [](const Model& md, int k) {
            check_index(k, md.nv(), "coordinate");
            return md.coordinate_body(k);
          },
          py::arg("index"), "the body whose joint a coordinate belongs to")
      .def(
          "joint_type", [](const Model& md, const IndexOrName& b) { return md.joint(body_index(md, b)).type; },
          py::arg("body"))
      .def(
          "joint_axes", [](const Model& md, const IndexOrName& b) { return md.joint(body_index(md, b)).axes; },
          py::arg("body"), "column 0: the axis (revolute, prismatic); columns 0..2: the Euler axes (spherical)")
      .def(
          "joint_idx_v", [](const Model& md, const IndexOrName& b) { return md.joint(body_index(md, b)).idx_v; },
          py::arg("body"))
      .def(
          "joint_placement",
          [](const Model& md, const IndexOrName& b) { return md.joint_placement(body_index(md, b)); }, py::arg("body"),
          "parent_T_joint at q = 0")
      .def(
          "inertia", [](const Model& md, const IndexOrName& b) { return md.inertia(body_index(md, b)); },
          py::arg("body"))
      .def_property_readonly("frames", &Model::frames)
      .def(
          "frame", [](const Model& md, const IndexOrName& f) { return md.frame(frame_index(md, f)); }, py::arg("frame"))
      .def_property_readonly("gravity", &Model::gravity, "gravity as a spatial acceleration (m/s^2)")
      .def_property_readonly("lower_position_limit", &Model::lower_position_limit, "rad or m; -inf where unbounded")
      .def_property_readonly("upper_position_limit", &Model::upper_position_limit, "rad or m; +inf where unbounded")
      .def_property_readonly("velocity_limit", &Model::velocity_limit, "rad/s or m/s; +inf where unbounded")
      .def_property_readonly("effort_limit", &Model::effort_limit, "N m or N; +inf where unbounded")
      .def("total_mass", &Model::total_mass, "kg")
      .def("with_position_limits", &Model::with_position_limits, py::arg("name"), py::arg("lower"), py::arg("upper"),
           "a copy with new position limits of a 1-dof joint or coordinate")
      .def("with_effort_limit", &Model::with_effort_limit, py::arg("name"), py::arg("limit"),
           "a copy with a new effort limit of a 1-dof joint or coordinate")
      .def(
          "create_data", [](const Model& md) { return Data(md); }, "buffers for the algorithms on this model")
      .def("copy", [](const Model& md) { return md; })
      .def("__copy__", [](const Model& md) { return md; })
      .def("__deepcopy__", [](const Model& md, py::dict) { return md; })
      .def("__repr__", [](const Model& md) {
        return "Model('" + md.name + "', nv=" + std::to_string(md.nv()) + ", nbodies=" + std::to_string(md.nbodies()) +
               ", nframes=" + std::to_string(md.nframes()) + ")";
      });

  // Data: read-only views of the buffers (they change with the next computation into this Data).
  auto view = [](auto member) {
    return [member](py::object self) { return readonly_view(self.cast<Data&>().*member, self); };
  };
  auto list = [](auto member) { return [member](const Data& d) { return d.*member; }; };
  py::class_<Data>(m, "Data",
                   "Buffers and results of the algorithms for one model (one per thread). The arrays are read-only "
                   "views that the next computation into this Data overwrites: copy() what you keep.")
      .def(py::init<const Model&>(), py::arg("model"))
      .def_readonly("nv", &Data::nv)
      .def_property_readonly("tau", view(&Data::tau), "rnea output (nv,)")
      .def_property_readonly("nle", view(&Data::nle), "C(q, v) + G(q) (nv,)")
      .def_property_readonly("g", view(&Data::g), "G(q) (nv,)")
      .def_property_readonly("M", view(&Data::M), "joint-space inertia (nv, nv), crba")
      .def_property_readonly("J", view(&Data::J), "joint Jacobian columns in the world frame (6, nv)")
      .def_property_readonly("Jcom", view(&Data::Jcom), "centre-of-mass Jacobian (3, nv)")
      .def_property_readonly("com", view(&Data::com), "centre of mass (3,), m, world")
      .def_property_readonly("vcom", view(&Data::vcom), "centre-of-mass velocity (3,), m/s, world")
      .def_property_readonly("oMi", list(&Data::oMi), "world_T_body of every body (copies)")
      .def_property_readonly("liMi", list(&Data::liMi), "parent_T_body of every body (copies)")
      .def_property_readonly("oMf", list(&Data::oMf), "world_T_frame of every frame (copies)")
      .def_property_readonly("v", list(&Data::v), "body spatial velocities, body frames (copies)")
      .def_property_readonly("a", list(&Data::a), "body spatial accelerations, body frames, without gravity (copies)")
      .def_property_readonly("f", list(&Data::f), "rnea: net force transmitted by each joint, body frames (copies)")
      .def_property_readonly("mass_subtree", list(&Data::mass_subtree), "kg");

  py::module_ u = submodule(m, "urdf", "URDF models: load, save, to_string");
  const char* load_doc =
      "A model from a URDF. The root link gets a floating base (6 coordinates, named after root_joint_name) "
      "unless floating_base is False; chains of revolute joints through massless links become spherical "
      "joints when fuse_euler_chains. ValueError naming the element for a bad file.";
  u.def(
      "load",
      [](const std::string& path, bool fb, const std::string& root, bool fuse, double thr) {
        return urdf::load(path, load_options(fb, root, fuse, thr));
      },
      py::arg("path"), py::kw_only(), py::arg("floating_base") = true, py::arg("root_joint_name") = "root_joint",
      py::arg("fuse_euler_chains") = true, py::arg("fuse_mass_threshold") = 0.0, load_doc);
  u.def(
      "load_from_string",
      [](const std::string& xml, bool fb, const std::string& root, bool fuse, double thr) {
        return urdf::load_from_string(xml, load_options(fb, root, fuse, thr));
      },
      py::arg("xml"), py::kw_only(), py::arg("floating_base") = true, py::arg("root_joint_name") = "root_joint",
      py::arg("fuse_euler_chains") = true, py::arg("fuse_mass_threshold") = 0.0, load_doc);
  u.def("to_string", &urdf::to_string, py::arg("model"),
        "The model as URDF text (spherical and floating joints as chains of 1-dof joints; loads back the same).");
  u.def(
      "save", [](const Model& md, const std::string& path) { raising_os_error([&] { urdf::save(md, path); }); },
      py::arg("model"), py::arg("path"), "Writes to_string(model) atomically (OSError if it cannot).");

  py::module_ mj = submodule(m, "mjcf", "MJCF (MuJoCo) export: to_string, save, keyframes_to_string (docs/viewer.md)");
  const auto mj_options = [](bool frame_sites, bool segment_geoms, bool motors, double timestep) {
    mjcf::Options o;
    o.frame_sites = frame_sites, o.segment_geoms = segment_geoms, o.motors = motors, o.timestep = timestep;
    return o;
  };
  const char* mj_doc =
      "The model as MJCF: one MuJoCo joint per coordinate, same names and order (qpos, qvel, qacc = q, v, a; "
      "spherical = 3 hinges, floating base = 3 slides + 3 hinges), principal inertias, frames as sites "
      "(frame_sites), viewing capsules (segment_geoms), a motor per coordinate outside the floating base "
      "(motors, ctrlrange = effort limit). ValueError for what MuJoCo would refuse.";
  mj.def(
      "to_string",
      [mj_options](const Model& md, bool fs, bool sg, bool mo, double ts) {
        return mjcf::to_string(md, mj_options(fs, sg, mo, ts));
      },
      py::arg("model"), py::kw_only(), py::arg("frame_sites") = true, py::arg("segment_geoms") = true,
      py::arg("motors") = true, py::arg("timestep") = 0.002, mj_doc);
  mj.def(
      "save",
      [mj_options](const Model& md, const std::string& path, bool fs, bool sg, bool mo, double ts) {
        raising_os_error([&] { mjcf::save(md, path, mj_options(fs, sg, mo, ts)); });
      },
      py::arg("model"), py::arg("path"), py::kw_only(), py::arg("frame_sites") = true, py::arg("segment_geoms") = true,
      py::arg("motors") = true, py::arg("timestep") = 0.002,
      "Writes to_string(model, ...) atomically (OSError if it cannot).");
  mj.def(
      "keyframes_to_string",
      [](const std::string& model_file, const Eigen::VectorXd& time, const Eigen::MatrixXd& q,
         const std::optional<Eigen::MatrixXd>& v, const std::string& prefix) {
        return mjcf::keyframes_to_string(model_file, time, q, v ? &*v : nullptr, prefix);
      },
      py::arg("model_file"), py::arg("time"), py::arg("q"), py::arg("v") = py::none(), py::arg("prefix") = "t",
      "MJCF holding one MuJoCo key per row of q (n, nq) (and v, else qvel 0) at time (n,) s, named prefix + row, "
      "that includes model_file (relative to the keyframe file). ValueError for mismatched sizes or NaN.");

  py::module_ s = submodule(m, "sample_models", "Small models for tests and examples");
  s.def("pendulum", &sample_models::pendulum, py::arg("mass") = 1.0, py::arg("length") = 1.0, py::arg("inertia") = 0.0,
        "a point mass (plus rotational inertia) on a revolute joint about y");
  s.def("double_pendulum", &sample_models::double_pendulum, py::arg("m1") = 1.0, py::arg("m2") = 1.0,
        py::arg("l1") = 1.0, py::arg("l2") = 1.0,
        "two point masses on massless links l1, l2 (m), both hinges about y, hanging along -z");
  s.def("free_body", &sample_models::free_body, py::arg("mass") = 2.0, py::arg("com") = Eigen::Vector3d::Zero().eval(),
        "one body on a floating base");
  s.def(
      "all_joints_tree",
      [](unsigned seed, int depth) {
        if (depth < 0 || depth > 10000) throw std::invalid_argument("all_joints_tree: depth must be in [0, 10000]");
        return sample_models::all_joints_tree(seed, depth);
      },
      py::arg("seed") = 7u, py::arg("depth") = 3, "a random tree with every joint type, two arms of `depth` bodies");

  m.def("lock_joints", &lock_joints, py::arg("model"), py::arg("locked"), py::arg("q_ref"),
        "The model with the joints named in `locked` welded at their values in q_ref (inertias merged).");
  m.def("reduce_configuration", &reduce_configuration, py::arg("full"), py::arg("reduced"), py::arg("q_full"),
        "The coordinates of q_full (of `full`) that `reduced` keeps, matched by name.");
}

}  // namespace mcmotion::python
