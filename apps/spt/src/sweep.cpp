// The definitions of <mcmotion/spt/sweep.hpp> (the SPT study's library; the contracts are in the header).
#include <mcmotion/spt/sweep.hpp>

namespace mcmotion::spt {
namespace sweep {

[[noreturn]] void fail(const std::string& source, const std::string& why) {
  throw std::invalid_argument(source + ": " + why);
}

std::string strip_prefix(std::string m, const std::string& prefix) {
  if (m.rfind(prefix, 0) == 0) m.erase(0, prefix.size());
  return m;
}

std::vector<std::string> split_path(const std::string& key) {
  std::vector<std::string> parts;
  std::size_t from = 0;
  for (;;) {
    const std::size_t dot = key.find('.', from);
    parts.push_back(key.substr(from, dot - from));
    if (dot == std::string::npos) return parts;
    from = dot + 1;
  }
}

bool all_digits(const std::string& s) {
  return !s.empty() && s.size() <= 9 && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

bool open_map(const std::string& path) {
  return path == "subject.effort_override" || path == "solver.ipopt_options" ||
         path == "constraints.term_truncation_tolerance" || path == "constraints.term_focus_margin";
}

const json* find_path(const json& root, const std::vector<std::string>& parts, bool* open_leaf) {
  const json* node = &root;
  std::string walked;
  if (open_leaf) *open_leaf = false;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const std::string& p = parts[k];
    if (node->is_object() && node->contains(p)) {
      node = &node->at(p);
    } else if (node->is_array() && all_digits(p) && std::stoul(p) < node->size()) {
      node = &(*node)[std::stoul(p)];
    } else {
      if (open_leaf && k + 1 == parts.size() && open_map(walked)) *open_leaf = true;
      return nullptr;
    }
    walked += (k ? "." : "") + p;
  }
  return node;
}

void set_path(json& root, const std::vector<std::string>& parts, const json& value) {
  json* node = &root;
  for (const auto& p : parts) node = node->is_array() ? &(*node)[std::stoul(p)] : &(*node)[p];
  if (node->is_object() && value.is_object()) node->merge_patch(value);
  else *node = value;
}

std::string name_part(const json& v) {
  if (v.is_number_integer()) return v.dump();
  if (v.is_number()) {
    const double x = v.get<double>();
    char buf[40];
    if (x == std::floor(x) && std::abs(x) < 1e15) {  // 100.0 is "100", not "1e02"
      std::snprintf(buf, sizeof buf, "%.0f", x);
      return buf;
    }
    for (int digits = 1; digits <= 17; ++digits) {
      std::snprintf(buf, sizeof buf, "%.*g", digits, x);
      if (std::strtod(buf, nullptr) == x) break;
    }
    std::string s = buf;
    const auto e = s.find("e+");
    if (e != std::string::npos) s.erase(e + 1, 1);
    return s;
  }
  if (v.is_string()) {
    std::string s = v.get<std::string>();
    for (char& c : s)
      if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '-'))
        c = '_';
    return s.empty() ? "empty" : s;
  }
  if (v.is_array()) {
    std::string s;
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "_" : "") + name_part(v[i]);
    return s.empty() ? "empty" : s;
  }
  if (v.is_object()) {
    std::string s;
    for (auto it = v.begin(); it != v.end(); ++it)
      s += (it == v.begin() ? "" : "_") + name_part(json(it.key())) + "-" + name_part(it.value());
    return s.empty() ? "empty" : s;
  }
  return v.dump();  // true, false, null
}

std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string config_hash(const Config& c, const std::vector<std::string>& scenarios) {
  json j = config_to_json(c);
  j["solver"].erase("threads");
  std::string text = j.dump();
  for (const auto& s : scenarios) text += "|" + s;
  return fnv1a_hex(text);
}

std::string canonical(const json& v) {
  if (v.is_number()) {
    if (v.is_number_integer())
      return v.is_number_unsigned() ? std::to_string(v.get<std::uint64_t>()) : std::to_string(v.get<std::int64_t>());
    const double x = v.get<double>();
    if (x == 0) return "0";
    if (x == std::floor(x) && std::abs(x) < 9.2e18) return std::to_string(static_cast<std::int64_t>(x));
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", x);
    return buf;
  }
  if (v.is_array()) {
    std::string s = "[";
    for (const auto& x : v) s += canonical(x) + ",";
    return s + "]";
  }
  if (v.is_object()) {
    std::string s = "{";
    for (auto it = v.begin(); it != v.end(); ++it) s += json(it.key()).dump() + ":" + canonical(it.value()) + ",";
    return s + "}";
  }
  return v.dump();
}

std::vector<json> axis_values(const json& a, const std::string& where, const std::string& source) {
  if (a.is_array()) {
    if (a.empty()) fail(source, where + " is empty: give at least one value");
    if (a.size() > kMaxCases) fail(source, where + " has " + std::to_string(a.size()) + " values (at most 100000)");
    std::vector<json> v(a.begin(), a.end());
    std::map<std::string, std::size_t> seen;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const auto [it, fresh] = seen.emplace(canonical(v[i]), i);
      if (!fresh && v[it->second].dump() == v[i].dump())
        fail(source, where + " lists " + v[i].dump() + " twice (two cases would have the same name)");
      if (!fresh)
        fail(source, where + " lists " + v[it->second].dump() + " and " + v[i].dump() +
                         ", which mean the same (one case would run twice)");
    }
    return v;
  }
  if (!a.is_object()) fail(source, where + " must be an array of values or {\"from\", \"to\", \"step\"}");
  for (auto it = a.begin(); it != a.end(); ++it)
    if (it.key() != "from" && it.key() != "to" && it.key() != "step")
      fail(source, where + ": unknown key '" + Config::printable(it.key()) + "' (from, to, step)");
  double r[3];
  const char* names[3] = {"from", "to", "step"};
  for (int k = 0; k < 3; ++k) {
    if (!a.contains(names[k])) fail(source, where + " needs \"" + names[k] + "\"");
    const json& x = a.at(names[k]);
    if (!x.is_number() || !std::isfinite(x.get<double>()))
      fail(source, where + "." + names[k] + " must be a finite number, not " + x.dump());
    if (x.is_number_unsigned() && x.get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX))
      fail(source, where + "." + names[k] + " " + x.dump() + " is outside the 64-bit integer range");
    r[k] = x.get<double>();
  }
  const double from = r[0], to = r[1], step = r[2];
  if (step == 0) fail(source, where + ".step is 0");
  if ((to - from) * step < 0)
    fail(source, where + ".step " + a.at("step").dump() + " has the wrong sign to go from " + a.at("from").dump() +
                     " to " + a.at("to").dump());
  const double n = std::floor((to - from) / step * (1 + 1e-12) + 1e-9);
  if (!(n + 1 <= double(kMaxCases)))
    fail(source, where + " has more than 100000 values (from " + a.at("from").dump() + " to " + a.at("to").dump() +
                     " by " + a.at("step").dump() + ")");
  const bool integers = a.at("from").is_number_integer() && a.at("step").is_number_integer();
  std::vector<json> v;
  for (std::int64_t k = 0; k <= static_cast<std::int64_t>(n); ++k) {
    if (integers) {
      std::int64_t offset = 0, value = 0;
      if (__builtin_mul_overflow(k, a.at("step").get<std::int64_t>(), &offset) ||
          __builtin_add_overflow(a.at("from").get<std::int64_t>(), offset, &value))
        fail(source, where + ": from " + a.at("from").dump() + " by " + a.at("step").dump() +
                         " leaves the 64-bit integer range");
      v.emplace_back(value);
    } else {  // 12 significant digits: 0.1 * 3 is 0.3, as the file means
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.12g", from + static_cast<double>(k) * step);
      v.emplace_back(std::strtod(buf, nullptr));
    }
  }
  return v;
}

void check_overlap(const std::vector<Axis>& axes, const std::string& source) {
  for (std::size_t i = 0; i < axes.size(); ++i)
    for (std::size_t k = 0; k < axes.size(); ++k) {
      const std::string &a = axes[i].key, &b = axes[k].key;
      if (i != k && b.size() > a.size() && b.compare(0, a.size(), a) == 0 && b[a.size()] == '.')
        fail(source, "axes." + Config::printable(a) + " and axes." + Config::printable(b) +
                         " overlap (the second sets a part of the first): sweep one of them");
    }
}

void set_labels(std::vector<Axis>& axes) {
  for (auto& a : axes) {
    const auto parts = split_path(a.key);
    for (std::size_t take = 1; take <= parts.size(); ++take) {
      std::string label;
      for (std::size_t k = parts.size() - take; k < parts.size(); ++k) label += (label.empty() ? "" : ".") + parts[k];
      if (all_digits(label)) continue;
      const bool shared = std::any_of(axes.begin(), axes.end(), [&](const Axis& o) {
        const bool suffix = o.key.size() > label.size() && o.key[o.key.size() - label.size() - 1] == '.' &&
                            o.key.compare(o.key.size() - label.size(), label.size(), label) == 0;
        return &o != &a && (o.key == label || suffix);
      });
      if (!shared || take == parts.size()) {
        a.label = name_part(json(label));  // file-safe as the values (the keys are checked too)
        break;
      }
    }
  }
}

std::vector<std::string> passive_scenarios(const Config& c, const std::vector<std::string>& selected) {
  std::vector<std::string> names;
  for (const auto& sc : c.scenarios)
    if (sc.knee_torque && std::find(selected.begin(), selected.end(), sc.name) != selected.end())
      names.push_back(sc.name);
  return names;
}

Spec spec_from_text(const std::string& text, const std::string& source, const std::filesystem::path& folder) {
  Spec s;
  s.source = source;
  const json j = parse_json_text(text, source);                                // strict: UTF-8, no key twice
  const nlohmann::ordered_json ordered = nlohmann::ordered_json::parse(text);  // the axes in the file's order
  if (!j.is_object())
    fail(source, "a sweep is a JSON object {\"base\", \"overrides\", \"scenarios\", \"axes\", \"combine\"}");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (it.key() != "base" && it.key() != "overrides" && it.key() != "scenarios" && it.key() != "axes" &&
        it.key() != "combine" && it.key() != "comment")
      fail(source,
           "unknown key '" + Config::printable(it.key()) + "' (base, overrides, scenarios, axes, combine, comment)");
  Config base;
  if (j.contains("base")) {
    const json& b = j.at("base");
    if (b.is_string()) {
      std::filesystem::path p = b.get<std::string>();
      if (p.empty()) fail(source, "base: the configuration file name is empty");
      if (p.is_relative()) p = folder / p;
      try {
        base = load_config(p.string());
      } catch (const std::invalid_argument& e) {
        fail(source, std::string("base: ") + e.what());
      }
    } else if (b.is_object()) {
      try {
        base = config_from_json(b);
      } catch (const std::exception& e) {
        fail(source, "base: " + strip_prefix(e.what(), "spt config: "));
      }
    } else {
      fail(source, "base must be a configuration object or the path of a configuration file");
    }
  }
  json merged = config_to_json(base);
  if (j.contains("overrides")) {
    if (!j.at("overrides").is_object()) fail(source, "overrides must be an object (a partial configuration)");
    merged.merge_patch(j.at("overrides"));
  }
  Config config;
  try {
    config = config_from_json(merged);
  } catch (const std::exception& e) {
    fail(source, "overrides: " + strip_prefix(e.what(), "spt config: "));
  }
  s.base = config_to_json(config);
  if (j.contains("scenarios")) {
    const json& list = j.at("scenarios");
    if (!list.is_array() || list.empty()) fail(source, "scenarios must be a non-empty array of scenario names");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string where = "scenarios[" + std::to_string(i) + "]";
      if (!list[i].is_string()) fail(source, where + " must be a scenario name");
      const std::string n = list[i].get<std::string>();
      if (std::none_of(config.scenarios.begin(), config.scenarios.end(),
                       [&](const Scenario& c) { return c.name == n; })) {
        std::string known;
        for (const auto& c : config.scenarios) known += (known.empty() ? "" : ", ") + c.name;
        fail(source, where + ": no scenario '" + Config::printable(n) + "' in the configuration (" + known + ")");
      }
      if (std::find(s.scenarios.begin(), s.scenarios.end(), n) != s.scenarios.end())
        fail(source, where + ": '" + n + "' is listed twice");
      s.scenarios.push_back(n);
    }
  } else {
    for (const auto& c : config.scenarios) s.scenarios.push_back(c.name);
  }
  if (j.contains("combine")) {
    const json& c = j.at("combine");
    if (!c.is_string() || (c != "product" && c != "zip")) fail(source, "combine must be \"product\" or \"zip\"");
    s.zip = c == "zip";
  }
  if (j.contains("axes")) {
    if (!j.at("axes").is_object()) fail(source, "axes must be an object {key: values}");
    for (auto it = ordered.at("axes").begin(); it != ordered.at("axes").end(); ++it) {
      Axis a;
      a.key = it.key();
      const std::string where = "axes." + Config::printable(a.key);
      if (a.key == kKneeTorque) {
        const std::size_t passive = passive_scenarios(config, s.scenarios).size();
        if (passive != 1)
          fail(source, where + " sets every passive-knee scenario's torque: run exactly one of them (now " +
                           std::to_string(passive) + "), with the healthy one if wanted");
      } else {
        const auto parts = split_path(a.key);
        bool open_leaf = false;
        if (a.key.empty() || parts.front() == "scenarios" || parts.front() == "comment" ||
            std::any_of(parts.begin(), parts.end(), [](const std::string& p) { return p.empty(); }) ||
            (!find_path(s.base, parts, &open_leaf) && !open_leaf))
          fail(source, where +
                           ": unknown key path (knee_torque, or a configuration key by its dotted path, e.g. "
                           "subject.mass, friction.hands, contacts.left_hand.position.1)");
      }
      a.values = axis_values(j.at("axes").at(a.key), where, source);
      if (a.key == kKneeTorque)
        for (const auto& v : a.values)
          if (!v.is_number() || std::abs(v.get<double>()) > Config::kMaxKneeTorque)
            fail(source, where + ": " + v.dump() + " is not a knee torque (a number within ±1000 N·m)");
      s.axes.push_back(std::move(a));
    }
  }
  check_overlap(s.axes, source);
  if (s.zip)
    for (const auto& a : s.axes)
      if (a.values.size() != s.axes.front().values.size())
        fail(source, "combine \"zip\" needs axes of one length: " + s.axes.front().key + " has " +
                         std::to_string(s.axes.front().values.size()) + " values, " + a.key + " " +
                         std::to_string(a.values.size()));
  set_labels(s.axes);
  return s;
}

Spec load_spec(const std::string& path) {
  return spec_from_text(read_text_file(path, "sweep"), "sweep '" + Config::printable(path) + "'",
                        std::filesystem::path(path).parent_path());
}

std::size_t case_count(const Spec& s) {
  if (s.axes.empty()) return 1;
  if (s.zip) return s.axes.front().values.size();
  std::size_t n = 1;
  for (const auto& a : s.axes) {
    n *= a.values.size();
    if (n > kMaxCases) return kMaxCases + 1;
  }
  return n;
}

std::vector<json> case_values(const Spec& s, std::size_t index) {
  std::vector<json> v(s.axes.size());
  for (std::size_t k = s.axes.size(); k-- > 0;) {
    const auto& vals = s.axes[k].values;
    v[k] = vals[s.zip ? index : index % vals.size()];
    if (!s.zip) index /= vals.size();
  }
  return v;
}

std::string case_name(const Spec& s, const std::vector<json>& values) {
  if (s.axes.empty()) return "base";
  std::string n;
  for (std::size_t k = 0; k < s.axes.size(); ++k) n += (k ? "__" : "") + s.axes[k].label + "-" + name_part(values[k]);
  return n;
}

json case_config_json(const Spec& s, const std::vector<json>& values) {
  json j = s.base;
  for (std::size_t k = 0; k < s.axes.size(); ++k) {
    if (s.axes[k].key == kKneeTorque) {
      for (auto& sc : j["scenarios"])
        if (!sc["knee_torque"].is_null()) sc["knee_torque"] = values[k];
    } else {
      set_path(j, split_path(s.axes[k].key), values[k]);
    }
  }
  return j;
}

std::string describe_values(const Spec& s, const std::vector<json>& values) {
  std::string d;
  for (std::size_t k = 0; k < s.axes.size(); ++k) d += (k ? ", " : "") + s.axes[k].key + " = " + values[k].dump();
  return d;
}

Case case_at(const Spec& s, std::size_t i) {
  Case c;
  c.index = i;
  c.values = case_values(s, i);
  c.name = case_name(s, c.values);
  return c;
}

std::vector<Case> case_names(const Spec& s, std::size_t max_cases, bool allow_more) {
  const std::size_t n = case_count(s);
  if (n > kMaxCases) fail(s.source, "more than 100000 cases: split the sweep");
  if (n > max_cases && !allow_more)
    fail(s.source, std::to_string(n) + " cases, more than --max-cases " + std::to_string(max_cases) +
                       ": pass --yes to run them all");
  std::vector<Case> cases(n);
  std::unordered_map<std::string, std::size_t> names;
  names.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    Case& c = cases[i] = case_at(s, i);
    if (c.name.size() > kMaxNameLength)
      fail(s.source, "case " + std::to_string(i) + " (" + describe_values(s, c.values) + "): its name '" + c.name +
                         "' is longer than 128 characters (shorter values or keys)");
    const auto [it, fresh] = names.emplace(c.name, i);
    if (!fresh)
      fail(s.source, "duplicate case name '" + c.name + "': case " + std::to_string(it->second) + " (" +
                         describe_values(s, cases[it->second].values) + ") and case " + std::to_string(i) + " (" +
                         describe_values(s, c.values) + ")");
  }
  return cases;
}

void build_case(const Spec& s, Case& c) {
  try {
    c.config = config_from_json(case_config_json(s, c.values));
  } catch (const std::exception& e) {
    fail(s.source, "case " + std::to_string(c.index) + " (" + describe_values(s, c.values) +
                       "): " + strip_prefix(e.what(), "spt config: "));
  }
  c.hash = config_hash(c.config, s.scenarios);
}

std::vector<Case> expand(const Spec& s, std::size_t max_cases, bool allow_more) {
  std::vector<Case> cases = case_names(s, max_cases, allow_more);
  for (auto& c : cases) build_case(s, c);
  return cases;
}

std::string resolved_text(const Spec& s) {
  nlohmann::ordered_json axes = nlohmann::ordered_json::object();
  for (const auto& a : s.axes) axes[a.key] = a.values;
  nlohmann::ordered_json j;
  j["comment"] = "written by mcmotion-spt sweep: the sweep with its base configuration inline";
  j["base"] = s.base;
  j["scenarios"] = s.scenarios;
  j["combine"] = s.zip ? "zip" : "product";
  j["axes"] = axes;
  return j.dump(2) + "\n";
}

void need_type(const json& j, const char* key, bool (json::*is)() const noexcept, const char* type, bool required,
               bool null_ok) {
  if (!j.contains(key)) {
    if (required) throw std::invalid_argument(std::string("no \"") + key + "\"");
    return;
  }
  const json& v = j.at(key);
  if (!(v.*is)() && !(null_ok && v.is_null()))
    throw std::invalid_argument(std::string("\"") + key + "\" must be " + type + ", not " + v.dump().substr(0, 40));
}

Record read_record(const std::string& dir, const Case& c) {
  Record r;
  std::error_code ec;
  if (!std::filesystem::exists(record_path(dir, c), ec)) return r;
  r.exists = true;
  try {
    r.data = read_json_file(record_path(dir, c), "case record");
    if (!r.data.is_object()) throw std::invalid_argument("not a JSON object");
    need_type(r.data, "config_hash", &json::is_string, "a string", true);
    need_type(r.data, "exit_code", &json::is_number_integer, "an integer", true);
    need_type(r.data, "status", &json::is_string, "a string", false);
    need_type(r.data, "warm_start_from", &json::is_string, "a string", false, true);
    need_type(r.data, "scenarios", &json::is_array, "an array", false);
    const json& code = r.data.at("exit_code");
    if (code.is_number_unsigned() ? code.get<std::uint64_t>() > 255 : std::abs(code.get<std::int64_t>()) > 255)
      throw std::invalid_argument("\"exit_code\" " + code.dump() + " is not an exit code");
    r.hash = r.data.at("config_hash").get<std::string>();
    r.exit_code = static_cast<int>(code.get<std::int64_t>());
    r.readable = true;
  } catch (const std::exception& e) {
    r.error = e.what();
  }
  return r;
}

bool complete(const std::string& dir, const Case& c, bool rerun_failed) {
  const Record r = read_record(dir, c);
  std::error_code ec;
  return r.readable && r.hash == c.hash && (r.exit_code == 0 || (r.exit_code == 1 && !rerun_failed)) &&
         std::filesystem::exists(case_folder(dir, c) + "/study_summary.json", ec);
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

json values_json(const Spec& s, const std::vector<json>& values) {
  json v = json::object();
  for (std::size_t k = 0; k < s.axes.size(); ++k) v[s.axes[k].key] = values[k];
  return v;
}

std::set<std::string> accepted_scenarios(const std::string& dir, const Case& c) {
  std::set<std::string> ok;
  try {
    const json st = read_json_file(case_folder(dir, c) + "/study_summary.json", "study summary");
    for (const auto& e : st.at("scenarios"))
      if (e.at("success").get<bool>()) ok.insert(e.at("name").get<std::string>());
  } catch (const std::exception&) {  // an unreadable summary accepts nothing
    ok.clear();
  }
  return ok;
}

std::string passive_scenario(const Spec& s, const Case& c) {
  const auto names = passive_scenarios(c.config, s.scenarios);
  return names.empty() ? std::string() : names.front();
}

std::size_t knee_axis(const Spec& s) {
  for (std::size_t k = 0; k < s.axes.size(); ++k)
    if (s.axes[k].key == kKneeTorque) return k;
  return s.axes.size();
}

long warm_start_source(const Spec& s, const std::vector<Case>& cases, std::size_t i,
                       const std::vector<bool>& is_complete, const std::string& dir, const std::vector<bool>* pending) {
  const std::size_t kt = knee_axis(s);
  if (kt == s.axes.size() || !cases[i].config.warm_start) return -1;  // solver.warm_start false: from the guess
  const std::string passive = passive_scenario(s, cases[i]);
  const double mine = cases[i].values[kt].get<double>();
  long best = -1;
  double best_d = 0, best_t = 0;
  for (std::size_t o = 0; o < cases.size(); ++o) {
    const bool waits = pending && (*pending)[o];
    if (o == i || (!is_complete[o] && !waits)) continue;
    bool same = true;
    for (std::size_t k = 0; k < s.axes.size() && same; ++k)
      if (k != kt && cases[o].values[k] != cases[i].values[k]) same = false;
    if (!same) continue;
    const double t = cases[o].values[kt].get<double>(), d = std::abs(t - mine);
    if (best >= 0 && (d > best_d || (d == best_d && t < best_t))) continue;
    if (!waits && !accepted_scenarios(dir, cases[o]).count(passive)) continue;
    best = static_cast<long>(o), best_d = d, best_t = t;
  }
  return best;
}

std::vector<PlanEntry> plan_cases(const Spec& s, const std::vector<Case>& cases, const std::vector<bool>& done,
                                  const std::string& dir, bool chain) {
  std::vector<std::size_t> order;
  for (const auto& c : cases)
    if (!done[c.index]) order.push_back(c.index);
  const std::size_t kt = knee_axis(s);
  chain = chain && kt < s.axes.size();
  if (chain) {
    auto group = [&](std::size_t i) {
      std::string g;
      for (std::size_t k = 0; k < s.axes.size(); ++k)
        if (k != kt) g += cases[i].values[k].dump() + "|";
      return g;
    };
    std::map<std::string, std::size_t> first;  // groups in the order of their first case
    for (const auto i : order) first.emplace(group(i), first.size());
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      const std::size_t ga = first.at(group(a)), gb = first.at(group(b));
      if (ga != gb) return ga < gb;
      return cases[a].values[kt].get<double>() > cases[b].values[kt].get<double>();
    });
  }
  std::vector<PlanEntry> plan;
  std::vector<bool> pending(cases.size(), false);
  for (const auto i : order) {
    PlanEntry e;
    e.index = i;
    e.source = warm_start_source(s, cases, i, done, dir, chain ? &pending : nullptr);
    e.source_runs = e.source >= 0 && pending[static_cast<std::size_t>(e.source)];
    plan.push_back(e);
    pending[i] = true;
  }
  return plan;
}

}  // namespace sweep
}  // namespace mcmotion::spt
