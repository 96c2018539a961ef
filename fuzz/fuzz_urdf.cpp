// libFuzzer harness: the URDF loader on any bytes. Bad input must end in std::invalid_argument; anything
// else (another exception, a crash, a sanitizer report, a leak) is a bug. A model that loads must have
// finite dynamics at a fixed state, and survive export -> load with the same coordinates, mass and
// inverse dynamics (export may refuse a name XML cannot hold, with std::invalid_argument).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <mcmotion/algorithm/rnea.hpp>
#include <mcmotion/multibody/data.hpp>
#include <mcmotion/multibody/urdf.hpp>
#include <string>

namespace {
[[noreturn]] void bug(const std::string& what, const std::string& xml) {
  std::fprintf(stderr, "%s\n--- export ---\n%s\n", what.c_str(), xml.c_str());
  std::abort();
}
Eigen::VectorXd state(int n, double scale) {
  Eigen::VectorXd x(n);
  for (int k = 0; k < n; ++k) x[k] = scale * std::sin(1.0 + 0.7 * k);
  return x;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size > 200000) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  mcmotion::Model m;
  try {
    m = mcmotion::urdf::load_from_string(text);
  } catch (const std::invalid_argument&) {
    return 0;  // a clear error: what bad input must give
  }
  mcmotion::Data d(m);
  const Eigen::VectorXd q = state(m.nv(), 0.5), v = state(m.nv(), 0.3), a = state(m.nv(), 0.2);
  const Eigen::VectorXd tau = mcmotion::rnea(m, d, q, v, a);
  if (!tau.allFinite() || !std::isfinite(m.total_mass())) bug("non-finite dynamics of an accepted model", text);
  std::string xml;
  try {
    xml = mcmotion::urdf::to_string(m);
  } catch (const std::invalid_argument&) {
    return 0;  // a name with a control character
  }
  mcmotion::Model back;
  try {
    back = mcmotion::urdf::load_from_string(xml);
  } catch (const std::invalid_argument& e) {
    bug(std::string("export does not load: ") + e.what(), xml);
  }
  if (back.nv() != m.nv()) bug("export changed the number of coordinates", xml);
  if (std::abs(back.total_mass() - m.total_mass()) > 1e-12 * (1.0 + m.total_mass()))
    bug("export changed the mass", xml);
  for (const auto& f : m.frames())
    if (!back.has_frame(f.name)) bug("export lost frame '" + f.name + "'", xml);
  mcmotion::Data db(back);
  const Eigen::VectorXd tau_back = mcmotion::rnea(back, db, q, v, a);
  if (m.nv() == 0) return 0;  // the world alone: nothing moves (maxCoeff of an empty vector would assert)
  const double scale = 1.0 + tau.cwiseAbs().maxCoeff();
  if ((tau_back - tau).cwiseAbs().maxCoeff() > 1e-8 * scale) bug("export changed the inverse dynamics", xml);
  return 0;
}
