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
#include <cstdint>
#include <string>
#include <variant>

namespace mcmotion::python {

namespace py = pybind11;

/// \brief A vector argument read strictly (docs/python.md): a 1-D NumPy array or sequence of real numbers
/// (bool, integer or float dtype), seen as float64 without a copy when it already is one (C-contiguous).
/// Complex values (NumPy would drop the imaginary part), strings (NumPy would parse them), objects and
/// other shapes raise TypeError before any work; the size is the library's check (ValueError).
struct RealVector : Eigen::Map<const Eigen::VectorXd> {
  RealVector() : Eigen::Map<const Eigen::VectorXd>(nullptr, 0) {}
  RealVector(const double* data, Eigen::Index n, py::object owner)
      : Eigen::Map<const Eigen::VectorXd>(data, n), owner(std::move(owner)) {}
  RealVector(const RealVector& o) : Eigen::Map<const Eigen::VectorXd>(o.data(), o.size()), owner(o.owner) {}
  RealVector& operator=(const RealVector& o) {
    if (this != &o) {
      this->~RealVector();
      new (this) RealVector(o);
    }
    return *this;
  }
  py::object owner;  ///< the float64 array the map reads
};
using VectorRef = RealVector;

/// \brief `obj` as a C-contiguous float64 array of `ndim` dimensions (checks as RealVector: TypeError).
/// \param what names the argument in the message
inline py::array_t<double, py::array::c_style> real_array(py::handle obj, int ndim, const std::string& what) {
  py::object arr;
  try {
    arr = py::module_::import("numpy").attr("asarray")(obj);
  } catch (py::error_already_set& e) {
    throw py::type_error(what + ": not an array of numbers (" + std::string(py::str(e.value())) + ")");
  }
  const std::string kind = py::str(arr.attr("dtype").attr("kind"));
  const std::string dtype = py::str(arr.attr("dtype"));
  if (kind == "c")
    throw py::type_error(what + ": complex values (dtype " + dtype + "): the imaginary part would be dropped");
  if (kind != "b" && kind != "i" && kind != "u" && kind != "f")
    throw py::type_error(what + ": expected real numbers, got an array of dtype " + dtype);
  const int n = arr.attr("ndim").cast<int>();
  if (n != ndim)
    throw py::type_error(what + ": expected a " + std::to_string(ndim) + "-D array, got shape " +
                         std::string(py::str(arr.attr("shape"))));
  return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(arr);
}

/// A frame, body or joint given by its index or its name (an integer beyond int64 still reaches the
/// range check: IndexError, not TypeError).
using IndexOrName = std::variant<std::int64_t, std::string, py::int_>;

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

inline void check_index(std::int64_t i, int n, const char* what) {
  if (i < 0 || i >= n)
    throw py::index_error(std::string(what) + " index " + std::to_string(i) + " out of range [0, " + std::to_string(n) +
                          ")");
}

/// The index of `x` checked against [0, n): an integer too large for int64 is out of range too.
inline int checked_index(const IndexOrName& x, int n, const char* what) {
  if (const auto* big = std::get_if<py::int_>(&x))
    throw py::index_error(std::string(what) + " index " + py::str(py::handle(*big)).cast<std::string>() + " out of range [0, " +
                          std::to_string(n) + ")");
  const std::int64_t i = std::get<std::int64_t>(x);
  check_index(i, n, what);
  return static_cast<int>(i);
}

inline int frame_index(const Model& m, const IndexOrName& f) {
  if (const auto* name = std::get_if<std::string>(&f)) return m.frame_id(*name);
  return checked_index(f, m.nframes(), "frame");
}

inline int body_index(const Model& m, const IndexOrName& b) {
  if (const auto* name = std::get_if<std::string>(&b)) return m.body_id(*name);
  return checked_index(b, m.nbodies(), "body");
}

/// A result that overflowed (a finite but huge state, e.g. v = 1e200) is an error, not a NaN answer.
template <typename Derived>
const Derived& finite_result(const Eigen::MatrixBase<Derived>& x, const char* fn) {
  if (!x.allFinite())
    throw std::invalid_argument(std::string(fn) +
                                ": the result is not finite (the state is too large: it overflows double precision)");
  return x.derived();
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

namespace pybind11::detail {
/// Strict vector arguments (mcmotion::python::RealVector).
template <>
struct type_caster<mcmotion::python::RealVector> {
  PYBIND11_TYPE_CASTER(mcmotion::python::RealVector, const_name("numpy.ndarray[numpy.float64[n]]"));
  bool load(handle src, bool) {
    if (!src || src.is_none()) return false;
    auto a = mcmotion::python::real_array(src, 1, "a vector argument");
    value = mcmotion::python::RealVector(a.data(), static_cast<Eigen::Index>(a.size()), a);
    return true;
  }
  static handle cast(const mcmotion::python::RealVector& v, return_value_policy, handle) {
    return array_t<double>(v.size(), v.data()).release();
  }
};
}  // namespace pybind11::detail
