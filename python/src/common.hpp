#pragma once
// Shared pieces of the Python bindings: NumPy views of Eigen buffers, index and name arguments, and the
// per-topic binding functions (one translation unit each, so that the module compiles in parallel).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <mcmotion/algorithm/check.hpp>
#include <mcmotion/contact/force_distribution.hpp>
#include <mcmotion/human/anthropometry.hpp>
#include <mcmotion/multibody/data.hpp>
#include <mcmotion/multibody/model.hpp>
#include <string>
#include <variant>

namespace mcmotion::python {

namespace py = pybind11;
using VectorRef = Eigen::Ref<const Eigen::VectorXd>;
using MatrixRef = Eigen::Ref<const Eigen::MatrixXd>;
/// A frame, body or joint given by its index or its name.
using IndexOrName = std::variant<int, std::string>;

/// A read-only NumPy view of an Eigen vector or matrix owned by `owner` (kept alive by the view). Views
/// follow the buffer: the next computation into the same Data changes them (copy() to keep a value).
template <typename Derived>
py::array readonly_view(const Eigen::PlainObjectBase<Derived>& m, py::handle owner) {
  constexpr py::ssize_t s = sizeof(typename Derived::Scalar);
  py::array a;
  if (Derived::ColsAtCompileTime == 1)
    a = py::array(py::dtype::of<typename Derived::Scalar>(), {py::ssize_t(m.rows())}, {s}, m.data(), owner);
  else
    a = py::array(py::dtype::of<typename Derived::Scalar>(), {py::ssize_t(m.rows()), py::ssize_t(m.cols())},
                  {s, s * py::ssize_t(m.rows())}, m.data(), owner);  // column-major, as Eigen stores it
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

/// The Python object that wraps `obj` (registered by pybind11), to own views of its buffers.
template <typename T>
py::object owner_of(T& obj) {
  return py::cast(&obj, py::return_value_policy::reference);
}

/// Runs `f`; a std::runtime_error (a file that cannot be written) becomes Python's OSError.
template <typename F>
auto raising_os_error(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::runtime_error& e) {
    py::gil_scoped_acquire gil;  // also called with the GIL released (the study)
    PyErr_SetString(PyExc_OSError, e.what());
    throw py::error_already_set();
  }
}

/// NaN or inf in a state vector is an error, not a NaN result.
inline void check_finite(const VectorRef& x, const char* fn, const char* what) {
  if (!x.allFinite()) throw std::invalid_argument(std::string(fn) + ": " + what + " is not finite");
}

inline void check_index(int i, int n, const char* what) {
  if (i < 0 || i >= n)
    throw py::index_error(std::string(what) + " index " + std::to_string(i) + " out of range [0, " + std::to_string(n) +
                          ")");
}

inline int frame_index(const Model& m, const IndexOrName& f) {
  if (const auto* name = std::get_if<std::string>(&f)) return m.frame_id(*name);
  check_index(std::get<int>(f), m.nframes(), "frame");
  return std::get<int>(f);
}

inline int body_index(const Model& m, const IndexOrName& b) {
  if (const auto* name = std::get_if<std::string>(&b)) return m.body_id(*name);
  check_index(std::get<int>(b), m.nbodies(), "body");
  return std::get<int>(b);
}

inline human::Sex sex_from(const std::string& s) {
  if (s == "male") return human::Sex::Male;
  if (s == "female") return human::Sex::Female;
  throw std::invalid_argument("sex must be \"male\" or \"female\", not '" + s + "'");
}

/// (n x 3) array of a list of 3-vectors.
inline Eigen::MatrixXd rows_of(const std::vector<Eigen::Vector3d>& v) {
  Eigen::MatrixXd m(v.size(), 3);
  for (std::size_t i = 0; i < v.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  return m;
}

/// The contact of each force-distribution point.
inline std::vector<int> point_contacts(const ForceDistribution& fd) {
  std::vector<int> c;
  for (int i = 0; i < fd.n_points(); ++i) c.push_back(fd.point_contact(i));
  return c;
}

void bind_spatial(py::module_& m);
void bind_model(py::module_& m);
void bind_algorithms(py::module_& m);
void bind_human(py::module_& m);
void bind_contact(py::module_& m);
void bind_trajectory(py::module_& m);
void bind_spt(py::module_& m);

/// A submodule that `import mcmotion.<name>` and `from mcmotion.<name> import f` also find.
inline py::module_ submodule(py::module_& parent, const char* name, const char* doc) {
  py::module_ sub = parent.def_submodule(name, doc);
  py::module_::import("sys").attr("modules")[(std::string("mcmotion.") + name).c_str()] = sub;
  return sub;
}

}  // namespace mcmotion::python
