// libFuzzer harness: the study's solution-file reader (solution_file_from_text: --initial, a sweep's warm
// starts) on any bytes. Bad input must end in std::invalid_argument; an accepted file has finite X, and
// its multipliers are read (solution_multipliers) or refused the same way.
#include <Eigen/Core>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <mcmotion/spt/solution_file.hpp>

namespace spt = mcmotion::spt;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  spt::SolutionFile f;
  try {
    f = spt::solution_file_from_text(text, "fuzz");
  } catch (const std::invalid_argument&) {
    return 0;
  }
  for (const double v : f.x)
    if (!std::isfinite(v)) {
      std::fprintf(stderr, "accepted a non-finite X entry\n");
      std::abort();
    }
  if (f.beta_control_points < 1 || f.beta_control_points > 20) std::abort();
  const Eigen::VectorXd x = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(f.x.size()));
  mcmotion::nlp::SolveResult r;
  std::vector<std::string> keys;
  try {
    if (spt::solution_multipliers(f, x, r, keys) && (r.z_lower.size() != x.size() || !r.lambda.allFinite())) {
      std::fprintf(stderr, "multipliers of the wrong size or not finite\n");
      std::abort();
    }
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
