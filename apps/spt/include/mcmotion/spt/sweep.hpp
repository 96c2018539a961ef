#pragma once
// Parameter sweeps of the SPT study (docs/sweeps.md): the sweep file, its cases (axis values, stable
// file-safe names, configuration and its hash), each case's record, which cases are complete, the
// warm-start source of a case and the merged summary. No solver here: running a case is the study's
// (study.hpp), running many is sweep_run.hpp.
#include <climits>
#include <cmath>
#include <cstdint>
#include <ctime>
#include <filesystem>
#include <unordered_map>

#include <mcmotion/spt/config.hpp>
#include <mcmotion/spt/files.hpp>

namespace mcmotion::spt {
namespace sweep {

using json = nlohmann::json;

/// The axis that sets every passive-knee scenario's torque (what --knee-torque does).
inline const std::string kKneeTorque = "knee_torque";
/// No sweep has more cases than this, --yes or not (each is a folder and a Slurm array task).
constexpr std::size_t kMaxCases = 100000;
constexpr std::size_t kMaxNameLength = 128;

struct Axis {
  std::string key;  ///< "knee_torque" or a dotted configuration path ("subject.mass", "contacts.left_hand.position.1")
  std::vector<json> values;
  std::string label;  ///< the key's part in case names: its shortest dotted suffix unique among the axes
};

struct Spec {
  std::string source;  ///< names the sweep in messages: "sweep 'file.json'"
  json base;           ///< the configuration after the overrides, every key (config_to_json)
  std::vector<std::string> scenarios;
  std::vector<Axis> axes;
  bool zip = false;  ///< "combine": "zip" (the i-th value of every axis) instead of the product
};

struct Case {
  std::size_t index = 0;
  std::string name;
  std::vector<json> values;  ///< one per axis
  Config config;
  std::string hash;  ///< of the configuration and the scenarios (config_hash)
};

[[noreturn]] void fail(const std::string& source, const std::string& why);

std::string strip_prefix(std::string m, const std::string& prefix);

std::vector<std::string> split_path(const std::string& key);

bool all_digits(const std::string& s);

/// The configuration's name -> value maps: a sweep may set a key they do not hold yet (the reader
/// checks the name: Ipopt's options, the model's coordinates, the constraint terms).
bool open_map(const std::string& path);

/// The node a dotted path names in the configuration JSON; nullptr when a part is missing. `open_leaf`
/// is set when only the last part is missing, under an open_map.
const json* find_path(const json& root, const std::vector<std::string>& parts, bool* open_leaf = nullptr);

/// Sets the value at a dotted path (objects are merged into an object, as the overrides are).
void set_path(json& root, const std::vector<std::string>& parts, const json& value);

/// A value as it appears in case names: integral numbers as integers, others in their shortest exact form, strings with
/// every byte outside [A-Za-z0-9._-] as '_', array elements joined by '_'.
std::string name_part(const json& v);

/// 64-bit FNV-1a, as 16 hex digits.
std::string fnv1a_hex(const std::string& text);

/// What a case's results depend on: its configuration without the thread count (an execution setting:
/// a case solved with 1 or 4 threads is the same case) and the scenarios it runs.
std::string config_hash(const Config& c, const std::vector<std::string>& scenarios);

/// A value in a form where values that mean the same are equal: numbers of equal value (0, -0.0 and 0.0;
/// 1 and 1.0) print alike, recursively in arrays and objects.
std::string canonical(const json& v);

/// An axis's values: a non-empty array, or {"from", "to", "step"} (to included; integers when from and
/// step are integers, computed with checked 64-bit arithmetic). Two values that mean the same (0 and -0.0)
/// are refused: they would solve one case twice.
std::vector<json> axis_values(const json& a, const std::string& where, const std::string& source);

/// Refuses two axes of which one sets a part of the other ("subject" and "subject.mass"; a "position"
/// array and its element "position.2"): the later would silently override the earlier.
void check_overlap(const std::vector<Axis>& axes, const std::string& source);

/// The label of each axis in case names: the shortest dotted suffix of its key that is not a bare index
/// and that no other axis shares.
void set_labels(std::vector<Axis>& axes);

/// The passive-knee scenarios of `c` among `selected`, in the configuration's order.
std::vector<std::string> passive_scenarios(const Config& c, const std::vector<std::string>& selected);

/// \brief Reads a sweep file's text (`source` names it in errors; `folder` resolves a relative "base"
/// path). Checks everything that does not need the cases themselves; throws std::invalid_argument.
Spec spec_from_text(const std::string& text, const std::string& source, const std::filesystem::path& folder);

Spec load_spec(const std::string& path);

/// Number of cases (the product or the common length); kMaxCases + 1 when above kMaxCases.
std::size_t case_count(const Spec& s);

/// The case's axis values: the product with the first axis slowest, or the i-th of every axis.
std::vector<json> case_values(const Spec& s, std::size_t index);

std::string case_name(const Spec& s, const std::vector<json>& values);

/// The configuration of a case: the base with the case's values set (knee_torque: every passive scenario).
json case_config_json(const Spec& s, const std::vector<json>& values);

std::string describe_values(const Spec& s, const std::vector<json>& values);

/// Case `i`'s index, values and name, without its configuration (build_case).
Case case_at(const Spec& s, std::size_t i);

/// \brief Every case's index, values and name, without its configuration (build_case). Throws
/// std::invalid_argument for too many cases, a name too long or two cases of one name.
std::vector<Case> case_names(const Spec& s, std::size_t max_cases, bool allow_more);

/// \brief The case's configuration, read and validated (Config::validate), and its hash; throws
/// std::invalid_argument naming the case, its values and the reason.
void build_case(const Spec& s, Case& c);

/// \brief Every case, each configuration read and validated (case_names, then build_case for each); more
/// than `max_cases` cases is an error unless `allow_more` (never above kMaxCases).
std::vector<Case> expand(const Spec& s, std::size_t max_cases, bool allow_more);

/// The sweep as written into its output folder (DIR/sweep.json): the base inline with the overrides
/// applied and the axes as explicit values in their order (the order makes the case names), so each task
/// reads exactly the sweep it was planned from.
std::string resolved_text(const Spec& s);

// ---- A case's folder and record ----

inline std::string case_folder(const std::string& dir, const Case& c) { return dir + "/cases/" + c.name; }
inline std::string record_path(const std::string& dir, const Case& c) { return case_folder(dir, c) + "/case.json"; }

/// What a case's record says, when it has one (`exists`).
struct Record {
  bool exists = false;
  bool readable = false;
  std::string error;  ///< why it is not readable
  json data;
  std::string hash;
  int exit_code = -1;
};

/// Throws std::invalid_argument unless `j` has `key` of the type `is` checks (or null when `null_ok`);
/// absent keys pass unless `required`.
void need_type(const json& j, const char* key, bool (json::*is)() const noexcept, const char* type, bool required,
               bool null_ok = false);

/// A case's record, its types checked: a record that is truncated, foreign or of the wrong types is
/// unreadable (`error` says why) and the case runs again; nothing here throws.
Record read_record(const std::string& dir, const Case& c);

/// Complete: its record has this configuration's hash and says the study ran (exit 0, or 1 when some
/// scenario was not accepted), and its summary exists. With `rerun_failed`, 1 does not count.
bool complete(const std::string& dir, const Case& c, bool rerun_failed = false);

std::string utc_now();

json values_json(const Spec& s, const std::vector<json>& values);

/// The accepted scenarios of a complete case's study summary, by name.
std::set<std::string> accepted_scenarios(const std::string& dir, const Case& c);

/// The scenario a warm start from another case applies to: the case's passive-knee scenario.
std::string passive_scenario(const Spec& s, const Case& c);

/// The index of the knee_torque axis; axes.size() without one.
std::size_t knee_axis(const Spec& s);

/// \brief The warm-start source of a case (docs/sweeps.md): the complete case nearest along the
/// knee-torque axis with every other axis value equal and its passive scenario accepted (the higher
/// torque on a tie, the study's continuation direction); -1 without one, without a knee-torque axis or
/// when the case's solver.warm_start is false.
/// `is_complete[i]` says which cases count (those complete when the sweep was planned); `pending[i]`
/// adds cases that run before this one (`--chain`), taken without the acceptance check (made when this
/// case starts).
long warm_start_source(const Spec& s, const std::vector<Case>& cases, std::size_t i,
                       const std::vector<bool>& is_complete, const std::string& dir,
                       const std::vector<bool>* pending = nullptr);

/// One case to run: its index, its warm-start source (a case index, -1: none) and whether that source
/// runs in this sweep too (`--chain`: this case waits for it, and starts from it if it is accepted).
struct PlanEntry {
  std::size_t index = 0;
  long source = -1;
  bool source_runs = false;
};

/// \brief The cases to run (those not `done`) and their warm starts, fixed now so that the results do not
/// depend on the order in which parallel cases finish. Without `chain`, sources are complete cases only,
/// in case order. With `chain` (and a knee_torque axis), each subject group runs by decreasing knee torque
/// (the study's continuation) and a case may also start from a case of this run with a higher torque: it
/// then waits for it (a linear chain per group: the nearest such case is always the next higher one).
std::vector<PlanEntry> plan_cases(const Spec& s, const std::vector<Case>& cases, const std::vector<bool>& done,
                                  const std::string& dir, bool chain);

}  // namespace sweep
}  // namespace mcmotion::spt
