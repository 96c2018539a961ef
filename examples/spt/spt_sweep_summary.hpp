#pragma once
// The merged summary of a sweep (DIR/sweep_summary.json and .csv): one entry per case and scenario,
// from whatever cases have finished; the others are listed with their status (missing, stale, error).
#include <iomanip>
#include <sstream>

#include "spt_sweep.hpp"

namespace spt {
namespace sweep {

/// The scenario summary fields copied into each entry (spt_outputs.hpp result_json), in CSV order.
inline const std::vector<std::string>& summary_fields() {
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

/// Why a case has no results: "missing", "stale (…)" or "error: …"; empty when its results count.
inline std::string case_state(const std::string& dir, const Case& c, const Record& r) {
  if (!r.exists) return "missing";
  if (!r.readable) return "error: unreadable record " + record_path(dir, c);
  if (r.hash != c.hash) return "stale: run with another configuration (hash " + r.hash + ", now " + c.hash + ")";
  if (r.exit_code != 0 && r.exit_code != 1)
    return "error: " + r.data.value("status", std::string("exit code ") + std::to_string(r.exit_code));
  return {};
}

/// \brief The summary of every case and scenario of the sweep in `dir`.
inline json summary_json(const Spec& s, const std::vector<Case>& cases, const std::string& dir) {
  json entries = json::array();
  std::size_t complete_cases = 0, missing = 0, failed = 0, accepted = 0;
  for (const auto& c : cases) {
    const Record rec = read_record(dir, c);
    std::string state = case_state(dir, c, rec);
    json study;
    if (state.empty()) {
      try {
        study = read_json_file(case_folder(dir, c) + "/study_summary.json", "study summary");
      } catch (const std::exception& e) {
        state = std::string("error: ") + e.what();
      }
    }
    if (state.empty()) ++complete_cases;
    else if (state == "missing") ++missing;
    else ++failed;
    for (const auto& sc : s.scenarios) {
      json e = {{"name", c.name}, {"scenario", sc}, {"values", values_json(s, c.values)}};
      json found;
      if (state.empty() && study.contains("scenarios"))
        for (const auto& r : study.at("scenarios"))
          if (r.value("name", std::string()) == sc) found = r;
      if (found.is_object()) {
        e["status"] = found.value("status", std::string());
        e["success"] = found.value("success", false);
        for (const auto& f : summary_fields()) e[f] = found.contains(f) ? found.at(f) : json(nullptr);
        e["whole_motion_excess"] =
            found.contains("whole_motion") ? found["whole_motion"].value("max_excess", json()) : json(nullptr);
      } else {
        e["status"] = state.empty() ? "error: no result for this scenario" : state;
        e["success"] = false;
        for (const auto& f : summary_fields()) e[f] = nullptr;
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

inline std::string csv_value(const json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return csv_quoted(v.get<std::string>());
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_integer()) return v.dump();
  if (v.is_number()) {
    std::ostringstream os;
    os << std::setprecision(10) << v.get<double>();
    return os.str();
  }
  return csv_quoted(v.dump());  // arrays and objects as JSON
}

/// The summary as CSV: name, scenario, one column per axis (values.<key>), status, success, then summary_fields().
inline std::string summary_csv(const Spec& s, const json& summary) {
  std::ostringstream os;
  os << "name,scenario";
  for (const auto& a : s.axes) os << ',' << csv_quoted("values." + a.key);  // as in the JSON entries
  os << ",status,success";
  for (const auto& f : summary_fields()) os << ',' << f;
  os << ",whole_motion_excess\n";
  for (const auto& e : summary.at("cases")) {
    os << e.at("name").get<std::string>() << ',' << e.at("scenario").get<std::string>();
    for (const auto& a : s.axes) os << ',' << csv_value(e.at("values").at(a.key));
    os << ',' << csv_value(e.at("status")) << ',' << csv_value(e.at("success"));
    for (const auto& f : summary_fields()) os << ',' << csv_value(e.at(f));
    os << ',' << csv_value(e.at("whole_motion_excess")) << '\n';
  }
  return os.str();
}

}  // namespace sweep
}  // namespace spt
