// Contacts, friction cones and the closed-form force distribution (paper eqs. 8-13).
#include <mcmotion/contact/contact.hpp>
#include <mcmotion/contact/force_distribution.hpp>
#include <mcmotion/contact/friction.hpp>

#include "common.hpp"

namespace mcmotion::python {

namespace {
/// A force distribution with the model it was built for (compute needs the same model).
struct PyForceDistribution {
  Model model;
  ForceDistribution fd;
  PyForceDistribution(const Model& m, const std::vector<Contact>& contacts, const std::vector<std::string>& constant,
                      double max_condition)
      : model(m), fd(model, contacts, constant, max_condition) {}

  Eigen::VectorXd targets_or_zero(const std::optional<Eigen::VectorXd>& targets) const {
    if (targets) return *targets;
    if (fd.n_constant_torque() > 0)
      throw std::invalid_argument("force distribution: targets (one torque per constant-torque joint) are required");
    return Eigen::VectorXd(0);
  }
  Eigen::MatrixXd resultants(const ForceDistributionData& r) const {
    Eigen::MatrixXd out(fd.n_contacts(), 3);
    for (int c = 0; c < fd.n_contacts(); ++c) out.row(c) = fd.resultant(r.world_forces, c).transpose();
    return out;
  }
};
}  // namespace

void bind_contact(py::module_& m) {
  py::enum_<OrientationMatch>(m, "OrientationMatch", "Which part of a contact frame's orientation must match")
      .value("NONE", OrientationMatch::None, "position only")
      .value("NORMAL", OrientationMatch::Normal, "z axes aligned (2 equations)")
      .value("YAW", OrientationMatch::Yaw, "the full orientation (3 equations)")
      .value("HINGE", OrientationMatch::Hinge, "y axes aligned (2 equations), free to turn about y");

  py::class_<ContactPoint>(m, "ContactPoint", "One point force of a contact")
      .def(py::init([](const Eigen::Vector3d& offset, double mu, double alpha) {
             return ContactPoint{offset, mu, alpha};
           }),
           py::arg("offset") = Eigen::Vector3d::Zero().eval(), py::arg("mu") = 0.8, py::arg("alpha") = 1.0)
      .def_readwrite("offset", &ContactPoint::offset, "position in the contact frame (m)")
      .def_readwrite("mu", &ContactPoint::mu, "friction coefficient")
      .def_readwrite("alpha", &ContactPoint::alpha, "weight of the tangential components (eq. 8)")
      .def("__repr__", [](const ContactPoint& p) {
        return "ContactPoint(offset=[" + std::to_string(p.offset[0]) + ", " + std::to_string(p.offset[1]) + ", " +
               std::to_string(p.offset[2]) + "], mu=" + std::to_string(p.mu) + ", alpha=" + std::to_string(p.alpha) +
               ")";
      });

  py::class_<Contact>(m, "Contact",
                      "A model frame carrying point forces and the environment frame it must coincide with. Forces "
                      "are those the environment exerts on the body, in the contact frame (z: the normal into the "
                      "body, F_z > 0 pushes). Make one with make_contact.")
      .def_readonly("name", &Contact::name)
      .def_readonly("frame", &Contact::frame, "index of the model frame")
      .def_readonly("points", &Contact::points)
      .def_readonly("world_T_environment", &Contact::world_T_environment)
      .def_readonly("orientation", &Contact::orientation);
  m.def("make_contact", &make_contact, py::arg("model"), py::arg("name"), py::arg("frame"), py::arg("points"),
        py::arg("world_T_environment") = SE3::Identity(), py::arg("orientation") = OrientationMatch::Yaw,
        "A contact on the model frame named `frame` with its points (ValueError for an unknown frame, no point, "
        "a negative or non-finite mu, alpha <= 0, a non-finite offset or a non-rotation placement).");
  m.def("contact_placement_dim", &contact_placement_dim<double>, py::arg("contact"),
        "number of rows of contact_placement_residual: the masked position rows, then 0, 2 or 3 orientation rows");
  m.def(
      "contact_placement_residual",
      [](const Model& md, const Data& d, const Contact& c) {
        if (c.frame < 0 || c.frame >= md.nframes())
          throw std::invalid_argument("contact '" + c.name + "': frame not in this model");
        Eigen::VectorXd r(contact_placement_dim(c));
        contact_placement_residual(md, d, c, r);
        return r;
      },
      py::arg("model"), py::arg("data"), py::arg("contact"),
      "Placement residual of a contact (m for the position rows, axis components for the orientation rows): "
      "zero when the contact frame is on its environment frame. Needs forward_kinematics.");
  m.def("friction_cone", &friction_cone<double>, py::arg("force"), py::arg("mu"),
        "mu^2 F_z^2 - (F_x^2 + F_y^2): >= 0 inside the cone (with F_z >= 0)");
  m.def("friction_cone_smooth", &friction_cone_smooth<double>, py::arg("force"), py::arg("mu"), py::arg("delta"),
        "mu F_z - sqrt(F_x^2 + F_y^2 + delta^2)");
  m.def("unilaterality", &unilaterality<double>, py::arg("force"), py::arg("epsilon"), "F_z - epsilon");

  py::class_<ForceDistributionData>(m, "ForceDistributionData",
                                    "Results of one force distribution: forces, multipliers, torques, diagnostics")
      .def_readonly("ok", &ForceDistributionData::ok)
      .def_readonly("message", &ForceDistributionData::message, "why the solve failed, if it did")
      .def_property_readonly(
          "forces", [](const ForceDistributionData& r) { return rows_of(r.forces); },
          "(n_points, 3) N, contact frames (environment on body)")
      .def_property_readonly(
          "world_forces", [](const ForceDistributionData& r) { return rows_of(r.world_forces); },
          "(n_points, 3) N, world axes")
      .def_property_readonly(
          "positions", [](const ForceDistributionData& r) { return rows_of(r.positions); },
          "(n_points, 3) m, world positions of the points")
      .def_readonly("tau", &ForceDistributionData::tau, "joint torques Gamma = D - sum_i J_i^T A_i F_i (nv,)")
      .def_readonly("multipliers", &ForceDistributionData::lambda, "lambda of eqs. 11-12 (n_rows,)")
      .def_readonly("C", &ForceDistributionData::C, "effects of the point forces on the rows (n_rows, 3 n_points)")
      .def_readonly("Omega", &ForceDistributionData::Omega, "eq. 13 (n_rows, n_rows)")
      .def_readonly("b", &ForceDistributionData::b, "eq. 12 right-hand side (n_rows,)")
      .def_readonly("omega_condition", &ForceDistributionData::omega_condition, "condition estimate of Omega")
      .def("omega_condition_number", &ForceDistributionData::omega_condition_number, "exact 2-norm condition number")
      .def_readonly("residual_base", &ForceDistributionData::residual_base, "max |Gamma| on the floating-base rows")
      .def_readonly("residual_constant", &ForceDistributionData::residual_constant,
                    "max |Gamma_e - target| on the constant-torque rows");

  py::class_<PyForceDistribution>(
      m, "ForceDistribution",
      "Contact forces that balance the floating base exactly and give the constant-torque (passive or "
      "stimulated) joints their prescribed torques, by the weighted least squares of paper eqs. 8-13.")
      .def(py::init<const Model&, const std::vector<Contact>&, const std::vector<std::string>&, double>(),
           py::arg("model"), py::arg("contacts"), py::arg("constant_torque") = std::vector<std::string>{},
           py::arg("max_condition") = 1e12,
           "constant_torque: names of the constant-torque joints or coordinates; a larger condition number of "
           "Omega is reported as singular (ok False).")
      .def_property_readonly("model", [](const PyForceDistribution& p) { return p.model; })
      .def_property_readonly("n_contacts", [](const PyForceDistribution& p) { return p.fd.n_contacts(); })
      .def_property_readonly("n_points", [](const PyForceDistribution& p) { return p.fd.n_points(); })
      .def_property_readonly("n_base_rows", [](const PyForceDistribution& p) { return p.fd.n_base_rows(); })
      .def_property_readonly("n_rows", [](const PyForceDistribution& p) { return p.fd.n_rows(); })
      .def_property_readonly("n_constant_torque", [](const PyForceDistribution& p) { return p.fd.n_constant_torque(); })
      .def_property_readonly(
          "row_coordinates", [](const PyForceDistribution& p) { return p.fd.row_coordinates(); },
          "coordinate of each row (base rows first)")
      .def_property_readonly("contacts", [](const PyForceDistribution& p) { return p.fd.contacts(); })
      .def_property_readonly(
          "point_contacts", [](const PyForceDistribution& p) { return point_contacts(p.fd); },
          "the contact of each point")
      .def("create_data", [](const PyForceDistribution& p) { return ForceDistributionData(p.fd); })
      .def(
          "compute",
          [](const PyForceDistribution& p, Data& d, VectorRef q, VectorRef v, VectorRef a, VectorRef beta,
             const std::optional<Eigen::VectorXd>& targets) {
            detail::check_data(p.model, d, "force distribution");
            check_finite(q, "force distribution", "q"), check_finite(v, "force distribution", "v");
            check_finite(a, "force distribution", "a");
            ForceDistributionData r(p.fd);
            p.fd.compute(p.model, d, q, v, a, beta, p.targets_or_zero(targets), r);
            return r;
          },
          py::arg("data"), py::arg("q"), py::arg("v"), py::arg("a"), py::arg("beta"), py::arg("targets") = py::none(),
          "Forces and torques at the state (q, v, a): rnea with the joint Jacobians, then eqs. 11-13. beta: one "
          "repartition weight per contact (> 0); targets: the prescribed torque of each constant-torque joint (N m). "
          "Returns a new ForceDistributionData; ok False (forces zero, message set) when Omega is singular.")
      .def(
          "resultants", [](const PyForceDistribution& p, const ForceDistributionData& r) { return p.resultants(r); },
          py::arg("result"), "(n_contacts, 3) N: the world resultant of each contact's point forces");
}

}  // namespace mcmotion::python
