// The definitions of <mcmotion/spt/sweep_summary.hpp> (the SPT study's library; the contracts are in the header).
#include <mcmotion/spt/sweep_summary.hpp>

namespace mcmotion::spt {
namespace sweep {

const std::vector<std::string>& summary_fields() {
  static const std::vector<std::string> f = {"knee_torque",
                                             "peak_force_leading_hand",
                                             "peak_force_trailing_hand",
                                             "peak_force_leading_hand_percent_bw",
                                             "peak_force_trailing_hand_percent_bw",
                                             "body_weight",
                                             "duration",
                                             "cost",
                                             "cost_torque",
                                             "cost_jerk",
                                             "cost_duration",
                                             "max_violation",
                                             "iterations",
                                             "solve_time",
                                             "warm_start_from"};
  return f;
}

std::string case_state(const std::string& dir, const Case& c, const Record& r) {
  if (!r.exists) {
    std::error_code ec;
    if (std::filesystem::exists(case_folder(dir, c) + "/.lock", ec)) {
      try {
        FileLock probe(case_folder(dir, c) + "/.lock", false);
        if (!probe.locked()) return kRunningElsewhere;
      } catch (const std::exception&) {
      }
    }
    return "missing";
  }
  if (!r.readable) return "error: unreadable record " + record_path(dir, c) + ": " + r.error;
  if (r.hash != c.hash) return "stale: run with another configuration (hash " + r.hash + ", now " + c.hash + ")";
  if (r.exit_code != 0 && r.exit_code != 1)
    return "error: " + r.data.value("status", std::string("exit code ") + std::to_string(r.exit_code));
  return {};
}

json scenario_entry(const json& study, const std::string& sc) {
  if (!study.is_object()) throw std::invalid_argument("not a JSON object");
  need_type(study, "scenarios", &json::is_array, "an array", true);
  for (const auto& r : study.at("scenarios")) {
    if (!r.is_object())
      throw std::invalid_argument("\"scenarios\" holds " + r.dump().substr(0, 40) + ", not an object");
    need_type(r, "name", &json::is_string, "a string", true);
    if (r.at("name").get<std::string>() != sc) continue;
    need_type(r, "status", &json::is_string, "a string", false);
    need_type(r, "success", &json::is_boolean, "true or false", false);
    for (const auto& f : summary_fields())
      if (f == "warm_start_from") need_type(r, f.c_str(), &json::is_string, "a string", false, true);
      else need_type(r, f.c_str(), &json::is_number, "a number", false, true);
    if (r.contains("whole_motion")) {
      need_type(r, "whole_motion", &json::is_object, "an object", false);
      need_type(r.at("whole_motion"), "max_excess", &json::is_number, "a number", false, true);
    }
    return r;
  }
  return nullptr;
}

json summary_json(const Spec& s, const std::vector<Case>& cases, const std::string& dir) {
  json entries = json::array();
  std::size_t complete_cases = 0, missing = 0, failed = 0, accepted = 0;
  for (const auto& c : cases) {
    const Record rec = read_record(dir, c);
    std::string state = case_state(dir, c, rec);
    std::map<std::string, json> found;
    if (state.empty()) {
      const std::string path = case_folder(dir, c) + "/study_summary.json";
      try {
        const json study = read_json_file(path, "study summary");
        for (const auto& sc : s.scenarios) found[sc] = scenario_entry(study, sc);
      } catch (const std::exception& e) {
        state = "error: unreadable study summary " + path + ": " + e.what();
        found.clear();
      }
    }
    if (state.empty()) ++complete_cases;
    else if (state == "missing" || state == kRunningElsewhere) ++missing;
    else ++failed;
    for (const auto& sc : s.scenarios) {
      json e = {{"name", c.name}, {"scenario", sc}, {"values", values_json(s, c.values)}};
      const json f = found.count(sc) ? found.at(sc) : json(nullptr);
      if (f.is_object()) {
        e["status"] = f.value("status", std::string());
        e["success"] = f.value("success", false);
        for (const auto& k : summary_fields()) e[k] = f.contains(k) ? f.at(k) : json(nullptr);
        e["whole_motion_excess"] =
            f.contains("whole_motion") ? f.at("whole_motion").value("max_excess", json()) : json(nullptr);
      } else {
        e["status"] = state.empty() ? "error: no result for this scenario" : state;
        e["success"] = false;
        for (const auto& k : summary_fields()) e[k] = nullptr;
        e["whole_motion_excess"] = nullptr;
      }
      if (e["success"].get<bool>()) ++accepted;
      entries.push_back(std::move(e));
    }
  }
  json axes = json::array();
  for (const auto& a : s.axes) axes.push_back({{"key", a.key}, {"label", a.label}, {"values", a.values}});
  return {{"axes", axes},
          {"combine", s.zip ? "zip" : "product"},
          {"scenarios", s.scenarios},
          {"counts",
           {{"cases", cases.size()},
            {"complete", complete_cases},
            {"missing", missing},
            {"failed", failed},
            {"entries", entries.size()},
            {"accepted", accepted}}},
          {"cases", entries}};
}

std::string csv_value(const json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return csv_quoted(v.get<std::string>());
  if (v.is_boolean()) return csv_quoted(v.get<bool>() ? "true" : "false");
  if (v.is_number_integer()) return csv_quoted(v.dump());
  if (v.is_number()) {
    std::ostringstream os;
    os << std::setprecision(10) << v.get<double>();
    return csv_quoted(os.str());
  }
  return csv_quoted(v.dump());  // arrays and objects as JSON
}

std::string summary_csv(const Spec& s, const json& summary) {
  std::ostringstream os;
  std::vector<std::string> header = {"name", "scenario"};
  for (const auto& a : s.axes) header.push_back("values." + a.key);  // as in the JSON entries
  header.insert(header.end(), {"status", "success"});
  header.insert(header.end(), summary_fields().begin(), summary_fields().end());
  header.push_back("whole_motion_excess");
  for (std::size_t k = 0; k < header.size(); ++k) os << (k ? "," : "") << csv_quoted(header[k]);
  os << '\n';
  for (const auto& e : summary.at("cases")) {
    os << csv_value(e.at("name")) << ',' << csv_value(e.at("scenario"));
    for (const auto& a : s.axes) os << ',' << csv_value(e.at("values").at(a.key));
    os << ',' << csv_value(e.at("status")) << ',' << csv_value(e.at("success"));
    for (const auto& f : summary_fields()) os << ',' << csv_value(e.at(f));
    os << ',' << csv_value(e.at("whole_motion_excess")) << '\n';
  }
  return os.str();
}

}  // namespace sweep
}  // namespace mcmotion::spt
