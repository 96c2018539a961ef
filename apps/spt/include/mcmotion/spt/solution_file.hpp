#pragma once
// A solution file of the study (outputs.hpp solution_json) read once and checked: X, its β layout and
// its multipliers, without the problem (outputs.hpp sizes X against a problem). Light: the fuzz
// harness (fuzz/fuzz_spt_solution.cpp) builds it alone.
#include <cmath>

#include <mcmotion/spt/config.hpp>

namespace mcmotion::spt {

/// Largest solution file read (one motion's X and multipliers: ~100 kB).
constexpr std::int64_t kMaxSolutionBytes = std::int64_t(16) << 20;

/// A solution file (solution_json) read once and its types checked: X, its β layout, its multipliers.
struct SolutionFile {
  std::string path;
  std::vector<double> x;        ///< every entry finite
  int beta_control_points = 1;  ///< of the problem it was solved in
  nlohmann::json multipliers;   ///< the "multipliers" object, or null
};

/// \brief Checks the text of a solution file (`path` names it): a JSON object with an array "x" of finite
/// numbers, an optional "beta_control_points" in 1..20 and "multipliers" object. Throws
/// std::invalid_argument naming the file and the field.
SolutionFile solution_file_from_text(const std::string& text, const std::string& path);

/// \brief Reads and checks a solution file: a regular file of at most kMaxSolutionBytes
/// (solution_file_from_text). Throws std::invalid_argument naming the file and the reason.
SolutionFile read_solution_file(const std::string& path);

/// The multipliers of a solution file for X = `x`: false when the file has none or they belong to another
/// number of variables; a malformed "multipliers" entry throws.
bool solution_multipliers(const SolutionFile& f, const Eigen::VectorXd& x, mcmotion::nlp::SolveResult& out,
                          std::vector<std::string>& row_keys);

}  // namespace mcmotion::spt
