// Clamped B-spline trajectories q(t) = sum_i b_i(t / T) p_i (paper eq. 3).
#include <mcmotion/trajectory/spline.hpp>

#include "common.hpp"

namespace mcmotion::python {

void bind_trajectory(py::module_& m) {
  py::class_<KnotVector>(m, "KnotVector", "A clamped knot vector on the normalized time s = t / T in [0, 1]")
      .def(py::init<int, std::vector<double>>(), py::arg("degree"), py::arg("knots"),
           "General clamped knots (the first and last degree + 1 knots at 0 and 1, nondecreasing).")
      .def_static("clamped_uniform", &KnotVector::clamped_uniform, py::arg("degree"), py::arg("n_ctrl"))
      .def_static("clamped", &KnotVector::clamped, py::arg("degree"), py::arg("interior"),
                  "clamped knots with these interior knots (strictly inside (0, 1))")
      .def_property_readonly("degree", &KnotVector::degree)
      .def_property_readonly("n_ctrl", &KnotVector::n_ctrl, "number of control points per coordinate")
      .def_property_readonly("knots", &KnotVector::knots);

  py::class_<SplineTrajectory>(m, "SplineTrajectory",
                               "n coordinates, each a B-spline with m control points, over a duration T (s)")
      .def(py::init([](const KnotVector& k, const Eigen::MatrixXd& P, double T) {
             if (!P.allFinite()) throw std::invalid_argument("spline: control points are not finite");
             return SplineTrajectory(k, P, T);
           }),
           py::arg("knots"), py::arg("control_points"), py::arg("duration"),
           "control_points: (n, m), row j holds the control points of coordinate j.")
      .def_property_readonly("degree", &SplineTrajectory::degree)
      .def_property_readonly("n_coordinates", &SplineTrajectory::n_coordinates)
      .def_property_readonly("n_ctrl", &SplineTrajectory::n_ctrl)
      .def_property_readonly("knots", &SplineTrajectory::knots)
      .def_property_readonly("control_points",
                             [](const SplineTrajectory& s) { return Eigen::MatrixXd(s.control_points()); })
      .def_property("duration", &SplineTrajectory::duration, &SplineTrajectory::set_duration, "T (s), > 0")
      .def(
          "evaluate",
          [](const SplineTrajectory& s, double t, int order) {
            if (order < 0 || order > 3) throw std::invalid_argument("spline: order must be 0..3");
            Eigen::MatrixXd out(s.n_coordinates(), order + 1);
            s.evaluate(t, order, out);
            return out;
          },
          py::arg("t"), py::arg("order") = 3,
          "(n, order + 1): q, q', q'', q''' at time t in [0, T] (s), derivatives in time units (1/s^k).")
      .def(
          "sample",
          [](const SplineTrajectory& s, const VectorRef& times, int order) {
            if (order < 0 || order > 3) throw std::invalid_argument("spline: order must be 0..3");
            Eigen::MatrixXd all(s.n_coordinates(), order + 1), out(times.size(), s.n_coordinates());
            for (Eigen::Index i = 0; i < times.size(); ++i) {
              s.evaluate(times[i], order, all);
              out.row(i) = all.col(order).transpose();
            }
            return out;
          },
          py::arg("times"), py::arg("order") = 0,
          "(len(times), n): the order-th time derivative at each time (ValueError outside [0, T]).")
      .def("position", &SplineTrajectory::position, py::arg("t"))
      .def("velocity", &SplineTrajectory::velocity, py::arg("t"))
      .def("acceleration", &SplineTrajectory::acceleration, py::arg("t"))
      .def("jerk", &SplineTrajectory::jerk, py::arg("t"));
}

}  // namespace mcmotion::python
