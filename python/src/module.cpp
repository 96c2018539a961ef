// The `mcmotion` Python module: thin bindings of the library and of the SPT study (docs/python.md).
#include "common.hpp"

PYBIND11_MODULE(mcmotion, m) {
  using namespace mcmotion::python;
  m.doc() =
      "mcmotion: whole-body multi-contact motions with passive joints (rigid-body dynamics, human models, contact "
      "force distribution, B-spline trajectories and the sitting-pivot-transfer study). Units: SI (m, kg, s, N, "
      "N m, rad). Configurations q, velocities v and accelerations a are float64 arrays of shape (nv,). Errors in "
      "the inputs raise ValueError (IndexError for an index out of range) with the library's message.";
  m.attr("__version__") = MCMOTION_VERSION;
  bind_spatial(m);
  bind_model(m);
  bind_algorithms(m);
  bind_contact(m);
  bind_human(m);
  bind_trajectory(m);
  bind_spt(m);
}
