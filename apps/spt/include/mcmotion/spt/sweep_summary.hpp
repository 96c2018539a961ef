#pragma once
// The merged summary of a sweep (DIR/sweep_summary.json and .csv): one entry per case and scenario,
// from whatever cases have finished; the others are listed with their status (missing, stale, error).
#include <iomanip>
#include <sstream>

#include <mcmotion/spt/sweep.hpp>

namespace mcmotion::spt {
namespace sweep {

/// The scenario summary fields copied into each entry (outputs.hpp result_json), in CSV order.
const std::vector<std::string>& summary_fields();

/// The state of a case whose lock another process holds (exit 4 of `--case`, the merge's status).
inline const std::string kRunningElsewhere = "running in another process";

/// Why a case has no results: "missing", kRunningElsewhere, "stale (…)" or "error: …"; empty when its
/// results count.
std::string case_state(const std::string& dir, const Case& c, const Record& r);

/// The entry of scenario `sc` in a case's study summary, its types checked (null: no entry). Throws
/// std::invalid_argument naming the field of a malformed summary.
json scenario_entry(const json& study, const std::string& sc);

/// \brief The summary of every case and scenario of the sweep in `dir`. A case whose record or study
/// summary is unreadable (truncated, wrong types) is reported as an error, and the merge goes on.
json summary_json(const Spec& s, const std::vector<Case>& cases, const std::string& dir);

std::string csv_value(const json& v);

/// The summary as CSV, every field quoted (RFC 4180): name, scenario, one column per axis (values.<key>), status,
/// success, then summary_fields().
std::string summary_csv(const Spec& s, const json& summary);

}  // namespace sweep
}  // namespace mcmotion::spt
