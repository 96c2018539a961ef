// SE3 placements, spatial motions and forces (linear part first), and the enumerations.
#include <pybind11/operators.h>
#include <mcmotion/math/rotation.hpp>
#include <mcmotion/multibody/frame.hpp>
#include <mcmotion/spatial/spatial.hpp>
#include <sstream>

#include "common.hpp"

namespace mcmotion::python {

namespace {
SE3 se3_from(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  check_rotation(R, "SE3: rotation");
  if (!p.allFinite()) throw std::invalid_argument("SE3: translation is not finite");
  return SE3(R, p);
}
SE3 se3_from_homogeneous(const Eigen::Matrix4d& H) {
  if (!(H.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).isZero(0.0))
    throw std::invalid_argument("SE3: the last row of a homogeneous matrix must be [0, 0, 0, 1]");
  return se3_from(H.topLeftCorner<3, 3>(), H.topRightCorner<3, 1>());
}
Eigen::Matrix4d homogeneous(const SE3& M) {
  Eigen::Matrix4d H = Eigen::Matrix4d::Identity();
  H.topLeftCorner<3, 3>() = M.rotation;
  H.topRightCorner<3, 1>() = M.translation;
  return H;
}
template <typename T>
std::string repr6(const char* name, const T& x) {
  std::ostringstream os;
  os << name << "(linear=[" << x.linear.transpose() << "], angular=[" << x.angular.transpose() << "])";
  return os.str();
}
}  // namespace

void bind_spatial(py::module_& m) {
  py::enum_<ReferenceFrame>(m, "ReferenceFrame",
                            "In which frame a frame velocity, acceleration or Jacobian is expressed")
      .value("LOCAL", ReferenceFrame::Local, "the frame itself")
      .value("LOCAL_WORLD_ALIGNED", ReferenceFrame::LocalWorldAligned,
             "at the frame origin with world axes (linear part = velocity of the origin)")
      .value("WORLD", ReferenceFrame::World, "the world frame, at the world origin");
  py::enum_<JointType>(m, "JointType")
      .value("REVOLUTE", JointType::Revolute)
      .value("PRISMATIC", JointType::Prismatic)
      .value("SPHERICAL", JointType::Spherical)
      .value("FLOATING", JointType::Floating);
  py::enum_<FrameType>(m, "FrameType")
      .value("BODY", FrameType::Body)
      .value("FIXED", FrameType::Fixed)
      .value("OPERATIONAL", FrameType::Operational);

  py::class_<SE3>(m, "SE3",
                  "A rigid placement a_T_b: rotation R (3x3, orthonormal, det +1) and translation p (m); "
                  "x_a = R x_b + p.")
      .def(py::init(&SE3::Identity), "The identity placement.")
      .def(py::init(&se3_from), py::arg("rotation"), py::arg("translation"),
           "From a rotation matrix (3x3) and a translation (3,), in m. ValueError if R is not a rotation.")
      .def(py::init(&se3_from_homogeneous), py::arg("homogeneous"), "From a 4x4 homogeneous matrix.")
      .def_static("Identity", &SE3::Identity)
      .def_property(
          "rotation", [](const SE3& M) { return M.rotation; },
          [](SE3& M, const Eigen::Matrix3d& R) {
            check_rotation(R, "SE3: rotation");
            M.rotation = R;
          },
          "rotation matrix (3x3)")
      .def_property(
          "translation", [](const SE3& M) { return M.translation; },
          [](SE3& M, const Eigen::Vector3d& p) {
            if (!p.allFinite()) throw std::invalid_argument("SE3: translation is not finite");
            M.translation = p;
          },
          "translation (3,), m")
      .def_property_readonly("homogeneous", &homogeneous, "the 4x4 homogeneous matrix")
      .def("inverse", &SE3::inverse)
      .def(
          "__mul__", [](const SE3& a, const SE3& b) { return a * b; }, py::is_operator())
      .def(
          "act", [](const SE3& M, const Eigen::Vector3d& x) { return M.act(x); }, py::arg("point"),
          "R x + p: a point of frame b in frame a")
      .def(
          "act", [](const SE3& M, const Motion& v) { return M.act(v); }, py::arg("motion"))
      .def(
          "act", [](const SE3& M, const Force& f) { return M.act(f); }, py::arg("force"))
      .def(
          "act_inv", [](const SE3& M, const Eigen::Vector3d& x) { return M.actInv(x); }, py::arg("point"),
          "R^T (x - p)")
      .def(
          "act_inv", [](const SE3& M, const Motion& v) { return M.actInv(v); }, py::arg("motion"))
      .def(
          "act_inv", [](const SE3& M, const Force& f) { return M.actInv(f); }, py::arg("force"))
      .def("action", &SE3::toActionMatrix, "the 6x6 motion transform (linear rows first)")
      .def("dual_action", &SE3::toDualActionMatrix, "the 6x6 force transform (linear rows first)")
      .def("is_approx", &SE3::isApprox, py::arg("other"), py::arg("precision") = 1e-12)
      .def("copy", [](const SE3& M) { return M; })
      .def("__copy__", [](const SE3& M) { return M; })
      .def("__deepcopy__", [](const SE3& M, py::dict) { return M; })
      .def("__repr__", [](const SE3& M) {
        std::ostringstream os;
        os << "SE3(rotation=" << Eigen::Map<const Eigen::Matrix<double, 1, 9>>(M.rotation.data()) << " (column-major), "
           << "translation=[" << M.translation.transpose() << "])";
        return os.str();
      });

  py::class_<Motion>(m, "Motion", "A spatial motion (twist): linear (m/s) and angular (rad/s) parts.")
      .def(py::init(&Motion::Zero))
      .def(py::init<const Eigen::Vector3d&, const Eigen::Vector3d&>(), py::arg("linear"), py::arg("angular"))
      .def(py::init([](const Eigen::Matrix<double, 6, 1>& v) { return Motion(v); }), py::arg("vector"),
           "From a 6-vector [linear, angular].")
      .def_static("Zero", &Motion::Zero)
      .def_readwrite("linear", &Motion::linear)
      .def_readwrite("angular", &Motion::angular)
      .def_property_readonly("vector", &Motion::toVector, "[linear, angular] (6,)")
      .def(py::self + py::self)
      .def(py::self - py::self)
      .def(-py::self)
      .def(
          "__mul__", [](const Motion& v, double s) { return v * s; }, py::is_operator())
      .def(
          "__rmul__", [](const Motion& v, double s) { return v * s; }, py::is_operator())
      .def(
          "cross", [](const Motion& a, const Motion& b) { return a.cross(b); }, py::arg("motion"))
      .def(
          "cross", [](const Motion& a, const Force& f) { return a.cross(f); }, py::arg("force"))
      .def("is_approx", &Motion::isApprox, py::arg("other"), py::arg("precision") = 1e-12)
      .def("__repr__", [](const Motion& v) { return repr6("Motion", v); });

  py::class_<Force>(m, "Force", "A spatial force (wrench): linear (N) and angular (moment, N m) parts.")
      .def(py::init(&Force::Zero))
      .def(py::init<const Eigen::Vector3d&, const Eigen::Vector3d&>(), py::arg("linear"), py::arg("angular"))
      .def(py::init([](const Eigen::Matrix<double, 6, 1>& f) { return Force(f); }), py::arg("vector"),
           "From a 6-vector [force, moment].")
      .def_static("Zero", &Force::Zero)
      .def_readwrite("linear", &Force::linear)
      .def_readwrite("angular", &Force::angular)
      .def_property_readonly("vector", &Force::toVector, "[linear, angular] (6,)")
      .def(py::self + py::self)
      .def(py::self - py::self)
      .def(-py::self)
      .def(
          "__mul__", [](const Force& f, double s) { return f * s; }, py::is_operator())
      .def(
          "__rmul__", [](const Force& f, double s) { return f * s; }, py::is_operator())
      .def("dot", &Force::dot, py::arg("motion"), "power f . v (W)")
      .def("__repr__", [](const Force& f) { return repr6("Force", f); });
}

}  // namespace mcmotion::python
