// The definitions of <mcmotion/spt/config.hpp> (the SPT study's library; the contracts are in the header).
#include <mcmotion/spt/config.hpp>

namespace mcmotion::spt {

mcmotion::nlp::IntervalPolynomial interval_polynomial_from(const std::string& name) {
  if (name == "taylor") return mcmotion::nlp::IntervalPolynomial::Taylor;
  if (name == "chebyshev") return mcmotion::nlp::IntervalPolynomial::Chebyshev;
  throw std::invalid_argument(
      "spt config: constraints.interval_polynomial must be \"taylor\" or \"chebyshev\", not \"" + name + "\"");
}

mcmotion::nlp::HessianMode hessian_mode_from(const std::string& name) {
  if (name == "auto") return mcmotion::nlp::HessianMode::Auto;
  if (name == "exact") return mcmotion::nlp::HessianMode::Exact;
  if (name == "limited-memory") return mcmotion::nlp::HessianMode::LimitedMemory;
  throw std::invalid_argument("spt config: solver.hessian must be \"auto\", \"exact\" or \"limited-memory\", not \"" +
                              name + "\"");
}

mcmotion::nlp::KktSolver kkt_solver_from(const std::string& name) {
  if (name == "mumps") return mcmotion::nlp::KktSolver::Mumps;
  if (name == "condensed") return mcmotion::nlp::KktSolver::Condensed;
  throw std::invalid_argument("spt config: solver.kkt_solver must be \"mumps\" or \"condensed\", not \"" + name + "\"");
}

namespace detail {
void reject_unknown(const json& j, const std::set<std::string>& known, const std::string& where) {
  if (!j.is_object()) throw std::invalid_argument("spt config: '" + where + "' must be an object");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!known.count(it.key()))
      throw std::invalid_argument("spt config: unknown key '" + (where.empty() ? "" : where + ".") + it.key() + "'");
}

[[noreturn]] void bad_value(const std::string& where, const std::string& why) {
  throw std::invalid_argument("spt config: " + where + ": " + why);
}

void read(const json& j, const std::string& where, double& value) {
  if (!j.is_number()) bad_value(where, std::string("must be a number, not ") + j.type_name());
  value = j.get<double>();
}

void read(const json& j, const std::string& where, int& value) {
  if (!j.is_number()) bad_value(where, std::string("must be an integer, not ") + j.type_name());
  const double x = j.get<double>();
  const bool in_range = j.is_number_unsigned() ? j.get<std::uint64_t>() <= std::uint64_t(INT32_MAX)
                        : j.is_number_integer()
                            ? j.get<std::int64_t>() >= INT32_MIN && j.get<std::int64_t>() <= INT32_MAX
                            : x >= INT32_MIN && x <= INT32_MAX;
  if (!in_range) bad_value(where, "integer out of range: " + j.dump());
  if (!j.is_number_integer() && x != std::floor(x)) bad_value(where, "must be an integer, not " + j.dump());
  value = j.is_number_integer() ? static_cast<int>(j.get<std::int64_t>()) : static_cast<int>(x);
}

void read(const json& j, const std::string& where, bool& value) {
  if (!j.is_boolean()) bad_value(where, std::string("must be true or false, not ") + j.type_name());
  value = j.get<bool>();
}

void read(const json& j, const std::string& where, std::string& value) {
  if (!j.is_string()) bad_value(where, std::string("must be a string, not ") + j.type_name());
  value = j.get<std::string>();
}

void read(const json& j, const std::string& where, std::vector<std::string>& value) {
  if (!j.is_array()) bad_value(where, std::string("must be an array of strings, not ") + j.type_name());
  value.clear();
  for (std::size_t i = 0; i < j.size(); ++i) read(j[i], where + "[" + std::to_string(i) + "]", value.emplace_back());
}

void read(const json& j, const std::string& where, std::map<std::string, double>& value) {
  if (!j.is_object()) bad_value(where, "must be an object (term: value)");
  for (const auto& [k, v] : j.items()) read(v, where + "." + k, value[k]);
}

void read(const json& e, const std::string& where, Placement& p) {
  reject_unknown(e, {"position", "yaw_deg"}, where);
  if (e.contains("position")) {
    const json& v = e.at("position");
    if (!v.is_array() || v.size() != 3) bad_value(where + ".position", "needs 3 numbers");
    for (int k = 0; k < 3; ++k) read(v[k], where + ".position[" + std::to_string(k) + "]", p.position[k]);
  }
  if (e.contains("yaw_deg")) read(e.at("yaw_deg"), where + ".yaw_deg", p.yaw_deg);
}

void read(const json& j, const std::string& where, std::map<std::string, EnvironmentParameter>& value) {
  if (!j.is_object()) bad_value(where, "must be an object (name: {\"lower\", \"upper\", \"regularization\"})");
  value.clear();
  for (const auto& [k, v] : j.items()) {
    const std::string at = where + "." + Config::printable(k);
    reject_unknown(v, {"lower", "upper", "regularization"}, at);
    if (!v.contains("lower") || !v.contains("upper")) bad_value(at, "needs \"lower\" and \"upper\" (m)");
    EnvironmentParameter e;
    read(v.at("lower"), at + ".lower", e.lower);
    read(v.at("upper"), at + ".upper", e.upper);
    if (v.contains("regularization")) read(v.at("regularization"), at + ".regularization", e.regularization);
    value[k] = e;
  }
}

void read(const json& j, const std::string& where, std::vector<PhaseConfig>& phases) {
  if (!j.is_array()) bad_value(where, "must be an array of phases");
  const std::vector<PhaseConfig> defaults = TransferConfig::default_phases();
  std::vector<PhaseConfig> out;
  for (std::size_t k = 0; k < j.size(); ++k) {
    const std::string at = where + "[" + std::to_string(k) + "]";
    const json& e = j[k];
    if (!e.is_object()) bad_value(at, "must be an object");
    reject_unknown(e, {"name", "contacts", "duration", "control_points", "beta_control_points", "knees"}, at);
    if (!e.contains("name")) bad_value(at, "has no name");
    std::string name;
    read(e.at("name"), at + ".name", name);
    const auto same = std::find_if(defaults.begin(), defaults.end(), [&](const PhaseConfig& d) { return d.name == name; });
    PhaseConfig ph = same != defaults.end() ? *same : (k < defaults.size() ? defaults[k] : defaults.back());
    ph.name = name;
    if (e.contains("contacts")) read(e.at("contacts"), at + ".contacts", ph.contacts);
    if (e.contains("duration")) {
      const json& d = e.at("duration");
      reject_unknown(d, {"min", "max", "initial"}, at + ".duration");
      if (d.contains("min")) read(d.at("min"), at + ".duration.min", ph.duration_min);
      if (d.contains("max")) read(d.at("max"), at + ".duration.max", ph.duration_max);
      if (d.contains("initial")) read(d.at("initial"), at + ".duration.initial", ph.duration_initial);
    }
    if (e.contains("control_points")) read(e.at("control_points"), at + ".control_points", ph.control_points);
    if (e.contains("beta_control_points"))
      read(e.at("beta_control_points"), at + ".beta_control_points", ph.beta_control_points);
    if (e.contains("knees")) read(e.at("knees"), at + ".knees", ph.knees);
    out.push_back(ph);
  }
  phases = out;
}

void read(const json& j, const std::string& where, mcmotion::nlp::IntervalPolynomial& value) {
  std::string name;
  read(j, where, name);
  value = interval_polynomial_from(name);
}

void read(const json& j, const std::string& where, mcmotion::nlp::HessianMode& value) {
  std::string name;
  read(j, where, name);
  value = hessian_mode_from(name);
}

void read(const json& j, const std::string& where, mcmotion::nlp::KktSolver& value) {
  std::string name;
  read(j, where, name);
  value = kkt_solver_from(name);
}

void read(const json& j, const std::string& where, mcmotion::nlp::SolverOptions& so) {
  if (!j.is_object()) bad_value(where, "must be an object (name: value)");
  so.string_options.clear(), so.integer_options.clear(), so.numeric_options.clear();
  for (const auto& [k, v] : j.items()) {
    if (v.is_string()) so.string_options[k] = v.get<std::string>();
    else if (v.is_number_integer()) read(v, where + "." + k, so.integer_options[k]);
    else if (v.is_number()) so.numeric_options[k] = v.get<double>();
    else bad_value(where + "." + k, "must be a string or a number");
  }
}

json write(const Placement& p) {
  return {{"position", {p.position.x(), p.position.y(), p.position.z()}}, {"yaw_deg", p.yaw_deg}};
}

json write(const std::map<std::string, EnvironmentParameter>& value) {
  json j = json::object();
  for (const auto& [k, e] : value) j[k] = {{"lower", e.lower}, {"upper", e.upper}, {"regularization", e.regularization}};
  return j;
}

json write(const std::vector<PhaseConfig>& phases) {
  json out = json::array();
  for (const auto& ph : phases)
    out.push_back({{"name", ph.name},
                   {"contacts", ph.contacts},
                   {"duration", {{"min", ph.duration_min}, {"max", ph.duration_max}, {"initial", ph.duration_initial}}},
                   {"control_points", ph.control_points},
                   {"beta_control_points", ph.beta_control_points},
                   {"knees", ph.knees}});
  return out;
}

json write(const mcmotion::nlp::IntervalPolynomial& v) {
  return v == mcmotion::nlp::IntervalPolynomial::Chebyshev ? "chebyshev" : "taylor";
}

json write(const mcmotion::nlp::HessianMode& v) {
  return v == mcmotion::nlp::HessianMode::Exact  ? "exact"
         : v == mcmotion::nlp::HessianMode::Auto ? "auto"
                                                 : "limited-memory";
}

json write(const mcmotion::nlp::KktSolver& v) {
  return v == mcmotion::nlp::KktSolver::Condensed ? "condensed" : "mumps";
}

json write(const mcmotion::nlp::SolverOptions& so) {
  json j = json::object();
  for (const auto& [k, v] : so.string_options) j[k] = v;
  for (const auto& [k, v] : so.integer_options) j[k] = v;
  for (const auto& [k, v] : so.numeric_options) j[k] = v;
  return j;
}

}  // namespace detail
Config config_from_json(const nlohmann::json& j) {
  Config c;
  std::map<std::string, std::set<std::string>> known;
  detail::visit_keys(c, [&](const char* section, const char* key, auto&) { known[section].insert(key); });
  std::set<std::string> top = {"scenarios", "comment"};
  for (const auto& [section, keys] : known) top.insert(section);
  detail::reject_unknown(j, top, "");
  for (const auto& [section, keys] : known)
    if (j.contains(section)) detail::reject_unknown(j.at(section), keys, section);
  detail::visit_keys(c, [&](const char* section, const char* key, auto& field) {
    if (j.contains(section) && j.at(section).contains(key))
      detail::read(j.at(section).at(key), std::string(section) + "." + key, field);
  });
  if (j.contains("scenarios")) {
    c.scenarios.clear();
    const auto& list = j.at("scenarios");
    if (!list.is_array())
      detail::bad_value("scenarios", "must be an array of {\"name\", \"knee_torque\", \"passive\"}");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string where = "scenarios[" + std::to_string(i) + "]";
      const auto& e = list[i];
      detail::reject_unknown(e, {"name", "knee_torque", "passive"}, where);
      Scenario s;
      if (!e.contains("name")) detail::bad_value(where, "has no name");
      detail::read(e.at("name"), where + ".name", s.name);
      if (e.contains("knee_torque") && !e.at("knee_torque").is_null())
        detail::read(e.at("knee_torque"), where + ".knee_torque", s.knee_torque.emplace());
      if (e.contains("passive")) detail::read(e.at("passive"), where + ".passive", s.passive);
      c.scenarios.push_back(s);
    }
  }
  c.validate();
  return c;
}

nlohmann::json parse_json_text(const std::string& text, const std::string& source) {
  struct Level {
    std::set<std::string> keys;
    std::string path;
    bool object;
  };
  std::vector<Level> levels;
  std::string last_key;
  auto child_path = [&] {
    if (levels.empty()) return std::string();
    const Level& up = levels.back();
    return up.object ? (up.path.empty() ? last_key : up.path + "." + last_key) : up.path + "[]";
  };
  const nlohmann::json::parser_callback_t check = [&](int, nlohmann::json::parse_event_t event, nlohmann::json& v) {
    using E = nlohmann::json::parse_event_t;
    if (event == E::object_start || event == E::array_start) {
      levels.push_back({{}, child_path(), event == E::object_start});
    } else if (event == E::object_end || event == E::array_end) {
      if (!levels.empty()) levels.pop_back();
    } else if (event == E::key) {
      last_key = v.get<std::string>();
      Level& l = levels.back();
      if (!l.keys.insert(last_key).second)
        throw std::invalid_argument(source + ": duplicate key '" + (l.path.empty() ? "" : l.path + ".") + last_key +
                                    "'");
    }
    return true;
  };
  try {
    return nlohmann::json::parse(text, check, true, false);
  } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range for 1e999
    throw std::invalid_argument(source + ": not valid JSON: " + e.what());
  }
}

std::string read_text_file(const std::string& path, const std::string& what, std::int64_t max_bytes) {
  return mcmotion::io::read_regular_file(path, what, max_bytes);
}

nlohmann::json read_json_file(const std::string& path, const std::string& what) {
  return parse_json_text(read_text_file(path, what), what + ": '" + path + "'");
}

Config config_from_text(const std::string& text, const std::string& source) {
  const nlohmann::json j = parse_json_text(text, source);
  try {
    return config_from_json(j);
  } catch (const std::exception& e) {  // std::invalid_argument ("spt config: key: reason"), nlohmann's
    std::string m = e.what();
    if (m.rfind("spt config: ", 0) == 0) m.erase(0, 12);
    throw std::invalid_argument(source + ": " + m);
  }
}

Config load_config(const std::string& path) {
  return config_from_text(read_text_file(path, "spt config"), "spt config '" + path + "'");
}

nlohmann::json config_to_json(const Config& c) {
  nlohmann::json j = nlohmann::json::object();
  detail::visit_keys(
      c, [&](const char* section, const char* key, const auto& field) { j[section][key] = detail::write(field); });
  nlohmann::json sc = nlohmann::json::array();
  for (const auto& s : c.scenarios) {
    nlohmann::json e = {{"name", s.name},
                        {"knee_torque", s.knee_torque ? nlohmann::json(*s.knee_torque) : nlohmann::json(nullptr)}};
    if (!s.passive.empty()) e["passive"] = s.passive;  // the paper's scenarios are written as before
    sc.push_back(e);
  }
  j["scenarios"] = sc;
  return j;
}

}  // namespace mcmotion::spt
