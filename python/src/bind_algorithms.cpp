// Kinematics, frames, Jacobians, inverse dynamics and its derivatives, CRBA, centre of mass.
#include <mcmotion/algorithm/center_of_mass.hpp>
#include <mcmotion/algorithm/crba.hpp>
#include <mcmotion/algorithm/frames.hpp>
#include <mcmotion/algorithm/jacobian.hpp>
#include <mcmotion/algorithm/kinematics.hpp>
#include <mcmotion/algorithm/rnea.hpp>
#include <mcmotion/algorithm/rnea_derivatives.hpp>

#include "common.hpp"

namespace mcmotion::python {

namespace {
/// External forces: None, a list of nbodies Force, or an (nbodies, 6) array [force, moment] per body.
std::vector<Force> external_forces(const Model& model, const py::handle& fext) {
  std::vector<Force> out;
  if (py::isinstance<py::list>(fext) || py::isinstance<py::tuple>(fext)) {
    const py::sequence seq = py::reinterpret_borrow<py::sequence>(fext);
    for (const auto& item : seq) {
      if (!py::isinstance<Force>(item))
        throw py::type_error("rnea: fext must be a list of Force or an (nbodies, 6) array");
      out.push_back(item.cast<Force>());
    }
  } else {
    const auto arr = real_array(fext, 2, "rnea: fext");
    const Eigen::MatrixXd F = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        arr.data(), arr.shape(0), arr.shape(1));
    if (F.cols() != 6)
      throw std::invalid_argument("rnea: fext must have shape (nbodies, 6), got (" + std::to_string(F.rows()) + ", " +
                                  std::to_string(F.cols()) + ")");
    for (Eigen::Index i = 0; i < F.rows(); ++i) out.emplace_back(F.row(i).transpose());
  }
  if (static_cast<int>(out.size()) != model.nbodies())
    throw std::invalid_argument("rnea: fext has " + std::to_string(out.size()) +
                                " entries, expected nbodies = " + std::to_string(model.nbodies()));
  for (const auto& f : out)
    if (!f.toVector().allFinite()) throw std::invalid_argument("rnea: fext is not finite");
  return out;
}
/// A frame motion function taking the frame by index or name.
template <Motion (*F)(const Model&, const Data&, int, ReferenceFrame)>
auto by_frame() {
  return [](const Model& md, const Data& d, const IndexOrName& f, ReferenceFrame rf) {
    return F(md, d, frame_index(md, f), rf);
  };
}
}  // namespace

void bind_algorithms(py::module_& m) {
  const auto q_ = py::arg("q"), v_ = py::arg("v"), a_ = py::arg("a"), model_ = py::arg("model"),
             data_ = py::arg("data");
  m.def(
      "forward_kinematics",
      [](const Model& md, Data& d, VectorRef q) {
        check_finite(q, "forward_kinematics", "q");
        forward_kinematics(md, d, q);
      },
      model_, data_, q_, "Placements of every body into data.oMi, data.liMi.");
  m.def(
      "forward_kinematics",
      [](const Model& md, Data& d, VectorRef q, VectorRef v) {
        check_finite(q, "forward_kinematics", "q");
        check_finite(v, "forward_kinematics", "v");
        forward_kinematics(md, d, q, v);
      },
      model_, data_, q_, v_, "Placements and body velocities (data.v).");
  m.def(
      "forward_kinematics",
      [](const Model& md, Data& d, VectorRef q, VectorRef v, VectorRef a) {
        check_finite(q, "forward_kinematics", "q");
        check_finite(v, "forward_kinematics", "v");
        check_finite(a, "forward_kinematics", "a");
        forward_kinematics(md, d, q, v, a);
      },
      model_, data_, q_, v_, a_, "Placements, velocities and accelerations (data.a, without gravity).");
  m.def("update_frame_placements", &update_frame_placements<double>, model_, data_,
        "world_T_frame of every frame into data.oMf (after forward_kinematics).");
  m.def(
      "frame_placement",
      [](const Model& md, Data& d, const IndexOrName& f) { return frame_placement(md, d, frame_index(md, f)); }, model_,
      data_, py::arg("frame"), "world_T_frame of one frame (index or name), after forward_kinematics.");
  const auto rf_ = py::arg("reference_frame") = ReferenceFrame::Local;
  m.def("frame_velocity", by_frame<&frame_velocity<double>>(), model_, data_, py::arg("frame"), rf_,
        "Spatial velocity of a frame after forward_kinematics(q, v); LOCAL_WORLD_ALIGNED gives the velocity of the "
        "frame origin and the angular velocity in world axes.");
  m.def("frame_acceleration", by_frame<&frame_acceleration<double>>(), model_, data_, py::arg("frame"), rf_,
        "Spatial acceleration of a frame after forward_kinematics(q, v, a): the derivative of its LOCAL velocity, "
        "expressed in reference_frame.");
  m.def("frame_classical_acceleration", by_frame<&frame_classical_acceleration<double>>(), model_, data_,
        py::arg("frame"), py::arg("reference_frame") = ReferenceFrame::LocalWorldAligned,
        "Acceleration of the frame origin (m/s^2) and angular acceleration, LOCAL or LOCAL_WORLD_ALIGNED.");
  m.def("frame_jdot_v", by_frame<&frame_jdot_v<double>>(), model_, data_, py::arg("frame"), rf_,
        "dJ/dt v of a frame (after forward_kinematics(q, v)).");
  m.def(
      "compute_joint_jacobians",
      [](const Model& md, Data& d, VectorRef q) {
        check_finite(q, "compute_joint_jacobians", "q");
        return readonly_view(compute_joint_jacobians(md, d, q), owner_of(d));
      },
      model_, data_, q_,
      "Placements and the world-frame joint Jacobian data.J (6, nv): column k is the world spatial velocity (at "
      "the world origin, linear rows first) for v_k = 1. Returns a read-only view of data.J.");
  m.def(
      "frame_jacobian",
      [](const Model& md, const Data& d, const IndexOrName& f, ReferenceFrame rf) {
        Eigen::MatrixXd J(6, md.nv());
        frame_jacobian(md, d, frame_index(md, f), rf, J);
        return J;
      },
      model_, data_, py::arg("frame"), rf_,
      "Jacobian (6, nv) of a frame from data.J (after compute_joint_jacobians): J v = frame_velocity(..., "
      "reference_frame).");
  m.def(
      "compute_frame_jacobian",
      [](const Model& md, Data& d, VectorRef q, const IndexOrName& f, ReferenceFrame rf) {
        check_finite(q, "compute_frame_jacobian", "q");
        Eigen::MatrixXd J(6, md.nv());
        compute_frame_jacobian(md, d, q, frame_index(md, f), rf, J);
        return J;
      },
      model_, data_, q_, py::arg("frame"), rf_, "compute_joint_jacobians(q) then frame_jacobian: a new (6, nv) array.");
  m.def(
      "rnea",
      [](const Model& md, Data& d, VectorRef q, VectorRef v, VectorRef a, const py::object& fext) {
        check_finite(q, "rnea", "q");
        check_finite(v, "rnea", "v");
        check_finite(a, "rnea", "a");
        if (fext.is_none()) return readonly_view(finite_result(rnea(md, d, q, v, a), "rnea"), owner_of(d));
        return readonly_view(finite_result(rnea(md, d, q, v, a, external_forces(md, fext)), "rnea"), owner_of(d));
      },
      model_, data_, q_, v_, a_, py::arg("fext") = py::none(),
      "Inverse dynamics (recursive Newton-Euler): tau = M(q) a + C(q, v) + G(q) - sum_i J_i^T fext_i, in N m "
      "or N per coordinate, shape (nv,).\n\nfext: None, or one external force per body (nbodies, entry 0 "
      "ignored) applied to the body and expressed in its frame (moment about the body origin), as a list of "
      "Force or an (nbodies, 6) array [force, moment]. Returns a read-only view of data.tau.");
  m.def(
      "nonlinear_effects",
      [](const Model& md, Data& d, VectorRef q, VectorRef v) {
        check_finite(q, "nonlinear_effects", "q");
        check_finite(v, "nonlinear_effects", "v");
        return readonly_view(finite_result(nonlinear_effects(md, d, q, v), "nonlinear_effects"), owner_of(d));
      },
      model_, data_, q_, v_, "C(q, v) + G(q), shape (nv,): a view of data.nle.");
  m.def(
      "compute_generalized_gravity",
      [](const Model& md, Data& d, VectorRef q) {
        check_finite(q, "compute_generalized_gravity", "q");
        return readonly_view(finite_result(compute_generalized_gravity(md, d, q), "compute_generalized_gravity"), owner_of(d));
      },
      model_, data_, q_, "G(q), shape (nv,): a view of data.g.");
  m.def(
      "crba",
      [](const Model& md, Data& d, VectorRef q) {
        check_finite(q, "crba", "q");
        return readonly_view(finite_result(crba(md, d, q), "crba"), owner_of(d));
      },
      model_, data_, q_,
      "Joint-space inertia M(q) (nv, nv), both triangles (composite rigid bodies): a view of data.M.");
  m.def(
      "compute_rnea_derivatives",
      [](const Model& md, Data& d, VectorRef q, VectorRef v, VectorRef a) {
        check_finite(q, "compute_rnea_derivatives", "q");
        check_finite(v, "compute_rnea_derivatives", "v");
        check_finite(a, "compute_rnea_derivatives", "a");
        RneaDerivatives rd(md);
        compute_rnea_derivatives(md, d, q, v, a, rd);
        finite_result(rd.dtau_dq, "compute_rnea_derivatives"), finite_result(rd.dtau_dv, "compute_rnea_derivatives");
        return py::make_tuple(rd.dtau_dq, rd.dtau_dv, rd.M);
      },
      model_, data_, q_, v_, a_, "Analytic derivatives of rnea: (dtau_dq, dtau_dv, M), each (nv, nv), new arrays.");
  m.def(
      "center_of_mass",
      [](const Model& md, Data& d, VectorRef q) {
        check_finite(q, "center_of_mass", "q");
        return center_of_mass(md, d, q);
      },
      model_, data_, q_, "Centre of mass (3,), m, world frame (also data.com).");
  m.def(
      "center_of_mass",
      [](const Model& md, Data& d, VectorRef q, VectorRef v) {
        check_finite(q, "center_of_mass", "q");
        check_finite(v, "center_of_mass", "v");
        center_of_mass(md, d, q, v);
        finite_result(d.vcom, "center_of_mass");
        return py::make_tuple(Eigen::Vector3d(d.com), Eigen::Vector3d(d.vcom));
      },
      model_, data_, q_, v_, "(com, vcom): the centre of mass (m) and its velocity (m/s), world frame.");
  m.def(
      "jacobian_center_of_mass",
      [](const Model& md, Data& d, VectorRef q) {
        check_finite(q, "jacobian_center_of_mass", "q");
        return readonly_view(jacobian_center_of_mass(md, d, q), owner_of(d));
      },
      model_, data_, q_, "Jacobian of the centre of mass (3, nv), world frame: a view of data.Jcom.");
}

}  // namespace mcmotion::python
