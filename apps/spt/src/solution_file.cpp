// The definitions of <mcmotion/spt/solution_file.hpp> (the SPT study's library; the contracts are in the header).
#include <mcmotion/spt/solution_file.hpp>

namespace mcmotion::spt {

SolutionFile solution_file_from_text(const std::string& text, const std::string& path) {
  const std::string where = "solution '" + Config::printable(path) + "'";
  const nlohmann::json j = parse_json_text(text, where);
  if (!j.is_object() || !j.contains("x") || !j.at("x").is_array())
    throw std::invalid_argument(where + " has no array \"x\"");
  SolutionFile f;
  f.path = path;
  const auto& x = j.at("x");
  f.x.reserve(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!x[i].is_number() || !std::isfinite(x[i].get<double>()))
      throw std::invalid_argument(where + ": \"x\"[" + std::to_string(i) + "] must be a finite number, not " +
                                  x[i].dump().substr(0, 40));
    f.x.push_back(x[i].get<double>());
  }
  if (j.contains("beta_control_points")) {
    const auto& b = j.at("beta_control_points");
    if (!b.is_number_integer() || b.get<std::int64_t>() < 1 || b.get<std::int64_t>() > 20)
      throw std::invalid_argument(where + ": \"beta_control_points\" must be an integer in 1..20");
    f.beta_control_points = static_cast<int>(b.get<std::int64_t>());
  }
  if (j.contains("multipliers")) {
    if (!j.at("multipliers").is_object()) throw std::invalid_argument(where + ": \"multipliers\" must be an object");
    f.multipliers = j.at("multipliers");
  }
  return f;
}

SolutionFile read_solution_file(const std::string& path) {
  return solution_file_from_text(read_text_file(path, "solution", kMaxSolutionBytes), path);
}

bool solution_multipliers(const SolutionFile& f, const Eigen::VectorXd& x, mcmotion::nlp::SolveResult& out,
                          std::vector<std::string>& row_keys) {
  if (f.multipliers.is_null()) return false;
  std::vector<double> zl, zu, lambda;
  try {
    const auto& m = f.multipliers;
    zl = m.at("z_lower").get<std::vector<double>>();
    zu = m.at("z_upper").get<std::vector<double>>();
    lambda = m.at("lambda").get<std::vector<double>>();
    row_keys = m.at("row_keys").get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument("solution '" + Config::printable(f.path) + "': malformed \"multipliers\" (" + e.what() +
                                ")");
  }
  if (lambda.size() != row_keys.size())
    throw std::invalid_argument("solution '" + Config::printable(f.path) +
                                "': \"lambda\" and \"row_keys\" differ in size");
  for (const auto* v : {&zl, &zu, &lambda})
    if (!std::all_of(v->begin(), v->end(), [](double d) { return std::isfinite(d); }))
      throw std::invalid_argument("solution '" + Config::printable(f.path) + "': a multiplier is not finite");
  if (zl.size() != static_cast<std::size_t>(x.size()) || zu.size() != zl.size()) return false;
  out = mcmotion::nlp::SolveResult{};
  out.x = x;
  out.z_lower = Eigen::Map<const Eigen::VectorXd>(zl.data(), static_cast<Eigen::Index>(zl.size()));
  out.z_upper = Eigen::Map<const Eigen::VectorXd>(zu.data(), static_cast<Eigen::Index>(zu.size()));
  out.lambda = Eigen::Map<const Eigen::VectorXd>(lambda.data(), static_cast<Eigen::Index>(lambda.size()));
  return true;
}

}  // namespace mcmotion::spt
