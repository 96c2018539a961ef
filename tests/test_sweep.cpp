// Sweep files, their cases and the merged summary (apps/spt: mcmotion/spt/sweep*.hpp, docs/sweeps.md): case
// order, names and configurations; every bad input named; the hash; the resolved sweep a task reads;
// which cases count as complete, the warm-start source, and the summary of finished and missing cases.
#include <gtest/gtest.h>

#include <unistd.h>

#include <fstream>

#include <mcmotion/spt/sweep_run.hpp>

namespace spt = mcmotion::spt;

namespace {

using spt::sweep::Case;
using spt::sweep::json;
using spt::sweep::Spec;

Spec spec_of(const std::string& text, const std::filesystem::path& folder = ".") {
  return spt::sweep::spec_from_text(text, "sweep 'test.json'", folder);
}

std::string error_of(const std::string& text, std::size_t max_cases = 500) {
  try {
    const Spec s = spec_of(text);
    spt::sweep::expand(s, max_cases, false);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

#define EXPECT_ERROR(text, fragment)                                   \
  do {                                                                 \
    const std::string message = error_of(text);                        \
    EXPECT_NE(message.find(fragment), std::string::npos) << message;   \
    EXPECT_EQ(message.rfind("sweep 'test.json': ", 0), 0u) << message; \
  } while (0)

TEST(Sweep, ProductRunsTheFirstAxisSlowestAndSetsEveryValue) {
  const Spec s = spec_of(R"({"scenarios": ["Sc1", "Sc5"],
    "axes": {"knee_torque": {"from": 20, "to": 30, "step": 5}, "subject.mass": [70, 82.5]}})");
  const auto cases = spt::sweep::expand(s, 500, false);
  ASSERT_EQ(cases.size(), 6u);
  const std::vector<std::string> names = {"knee_torque-20__mass-70", "knee_torque-20__mass-82.5",
                                          "knee_torque-25__mass-70", "knee_torque-25__mass-82.5",
                                          "knee_torque-30__mass-70", "knee_torque-30__mass-82.5"};
  for (std::size_t i = 0; i < cases.size(); ++i) {
    EXPECT_EQ(cases[i].name, names[i]);
    EXPECT_EQ(cases[i].index, i);
    const spt::Config& c = cases[i].config;
    EXPECT_DOUBLE_EQ(c.mass, i % 2 ? 82.5 : 70.0);
    for (const auto& sc : c.scenarios) {
      if (sc.name == "Sc1") EXPECT_FALSE(sc.knee_torque);  // the healthy case stays healthy
      else EXPECT_DOUBLE_EQ(*sc.knee_torque, 20.0 + 5.0 * static_cast<double>(i / 2));
    }
  }
  EXPECT_TRUE(cases[0].values[0].is_number_integer());  // integer from and step: integers
  EXPECT_EQ(s.scenarios, (std::vector<std::string>{"Sc1", "Sc5"}));
}

TEST(Sweep, ZipTakesTheIthValueOfEveryAxisAndKeepsTheFilesAxisOrder) {
  const Spec s = spec_of(R"({"scenarios": ["Sc5"], "combine": "zip",
    "axes": {"subject.mass": [60, 90], "subject.height": [1.6, 1.9], "friction.hands": [0.5, 1.0]}})");
  const auto cases = spt::sweep::expand(s, 500, false);
  ASSERT_EQ(cases.size(), 2u);
  EXPECT_EQ(cases[0].name, "mass-60__height-1.6__hands-0.5");
  EXPECT_EQ(cases[1].name, "mass-90__height-1.9__hands-1");
  EXPECT_DOUBLE_EQ(cases[1].config.height, 1.9);
  EXPECT_DOUBLE_EQ(cases[1].config.mu_hands, 1.0);
}

TEST(Sweep, RangesAreExactInTheirDecimalsAndMayGoDown) {
  const Spec up = spec_of(R"({"axes": {"friction.hands": {"from": 0.1, "to": 0.5, "step": 0.1}}})");
  ASSERT_EQ(up.axes[0].values.size(), 5u);
  EXPECT_EQ(up.axes[0].values[2].get<double>(), 0.3);  // 0.1 + 2 * 0.1 is 0.30000000000000004
  EXPECT_EQ(spt::sweep::expand(up, 500, false)[2].name, "hands-0.3");
  const Spec down = spec_of(R"({"scenarios": ["Sc5"], "axes": {"knee_torque": {"from": 50, "to": 0, "step": -25}}})");
  EXPECT_EQ(down.axes[0].values, (std::vector<json>{50, 25, 0}));
  const Spec one = spec_of(R"({"scenarios": ["Sc5"], "axes": {"knee_torque": {"from": 5, "to": 5, "step": 1}}})");
  EXPECT_EQ(one.axes[0].values.size(), 1u);
}

TEST(Sweep, LabelsAreTheShortestUniqueSuffixes) {
  const Spec s = spec_of(R"({"axes": {"friction.hands": [1], "alpha.hands": [1],
    "contacts.left_hand.position.1": [0.3, 0.35], "subject.mass": [75]}})");
  EXPECT_EQ(s.axes[0].label, "friction.hands");
  EXPECT_EQ(s.axes[1].label, "alpha.hands");
  EXPECT_EQ(s.axes[2].label, "position.1");  // never a bare index
  EXPECT_EQ(s.axes[3].label, "mass");
  const auto cases = spt::sweep::expand(s, 500, false);
  EXPECT_EQ(cases[1].name, "friction.hands-1__alpha.hands-1__position.1-0.35__mass-75");
  EXPECT_DOUBLE_EQ(cases[0].config.left_hand.position.y(), 0.3);
  EXPECT_DOUBLE_EQ(cases[0].config.left_hand.position.x(), -0.05);  // the rest of the vector kept
}

TEST(Sweep, ValuesOfEveryKindMakeFileSafeNames) {
  const Spec s = spec_of(R"({"axes": {"subject.sex": ["male", "female"], "contacts.left_hand.position":
    [[-0.05, 0.35, 0.5]], "subject.lock_head": [false], "subject.mass": [1e2]}})");
  const auto cases = spt::sweep::expand(s, 500, false);
  EXPECT_EQ(cases[1].name, "sex-female__position--0.05_0.35_0.5__lock_head-false__mass-100");
  for (const auto& c : cases) EXPECT_TRUE(spt::Config::safe_file_name(c.name.substr(0, 64))) << c.name;
  EXPECT_EQ(cases[1].config.sex, "female");
  EXPECT_FALSE(cases[1].config.lock_head);
  EXPECT_EQ(spt::sweep::name_part(json(1.5e-7)), "1.5e-07");
  EXPECT_EQ(spt::sweep::name_part(json(2e300)), "2e300");
  EXPECT_EQ(spt::sweep::name_part(json("../a b")), ".._a_b");
}

TEST(Sweep, AnOpenMapTakesANewKeyThatTheReaderThenChecks) {
  const Spec s = spec_of(R"({"axes": {"solver.ipopt_options.mu_strategy": ["monotone", "adaptive"]}})");
  const auto cases = spt::sweep::expand(s, 500, false);
  EXPECT_EQ(cases[1].name, "mu_strategy-adaptive");
  EXPECT_EQ(cases[1].config.solver.string_options.at("mu_strategy"), "adaptive");
}

TEST(Sweep, BadInputIsNamedBeforeAnyCaseRuns) {
  EXPECT_ERROR(R"({"axes": {"subject.mas": [70]}})", "axes.subject.mas: unknown key path");
  EXPECT_ERROR(R"({"axes": {"scenarios.0.knee_torque": [1]}})", "unknown key path");
  EXPECT_ERROR(R"({"axes": {"subject..mass": [1]}})", "unknown key path");
  EXPECT_ERROR(R"({"axes": {"contacts.left_hand.position.3": [1]}})", "unknown key path");
  EXPECT_ERROR(R"({"axes": {"subject.mass": []}})", "axes.subject.mass is empty");
  EXPECT_ERROR(R"({"axes": {"subject.mass": 70}})", "must be an array of values or");
  EXPECT_ERROR(R"({"axes": {"subject.mass": {"from": 60, "to": 80, "step": 0}}})", "step is 0");
  EXPECT_ERROR(R"({"axes": {"subject.mass": {"from": 60, "to": 80, "step": -5}}})", "wrong sign");
  EXPECT_ERROR(R"({"axes": {"subject.mass": {"from": 60, "to": 80}}})", "needs \"step\"");
  EXPECT_ERROR(R"({"axes": {"subject.mass": {"from": 60, "to": 80, "step": 5, "by": 1}}})", "unknown key 'by'");
  EXPECT_ERROR(R"({"axes": {"subject.mass": {"from": 0, "to": 1e300, "step": 1}}})", "more than 100000 values");
  EXPECT_ERROR(R"({"axes": {"subject.mass": {"from": "60", "to": 80, "step": 5}}})", "finite number");
  EXPECT_ERROR(R"({"axes": {"subject.mass": [70, 70]}})", "lists 70 twice");
  EXPECT_ERROR(R"({"axes": {"solver.ipopt_options.linear_solver": ["ma 27", "ma_27"]}})",
               "duplicate case name 'linear_solver-ma_27'");
  EXPECT_ERROR(R"({"axes": {"subject.mass": [-5]}})", "case 0 (subject.mass = -5): subject.mass/height");
  EXPECT_ERROR(R"({"axes": {"subject.sex": ["other"]}})", "subject sex must be");
  EXPECT_ERROR(R"({"axes": {"knee_torque": [10]}})", "run exactly one of them (now 6)");
  EXPECT_ERROR(R"({"scenarios": ["Sc1"], "axes": {"knee_torque": [10]}})", "(now 0)");
  EXPECT_ERROR(R"({"scenarios": ["Sc5"], "axes": {"knee_torque": ["strong"]}})", "is not a knee torque");
  EXPECT_ERROR(R"({"scenarios": ["Sc5"], "axes": {"knee_torque": [2000]}})", "is not a knee torque");
  EXPECT_ERROR(R"({"scenarios": ["Sc9"]})", "no scenario 'Sc9' in the configuration (Sc1, Sc2");
  EXPECT_ERROR(R"({"scenarios": ["Sc5", "Sc5"]})", "listed twice");
  EXPECT_ERROR(R"({"scenarios": []})", "non-empty array");
  EXPECT_ERROR(R"({"combine": "cross"})", "combine must be");
  EXPECT_ERROR(R"({"combine": "zip", "axes": {"subject.mass": [60, 70], "subject.height": [1.7]}})", "one length");
  EXPECT_ERROR(R"({"axis": {}})", "unknown key 'axis'");
  EXPECT_ERROR(R"({"overrides": {"subject": {"mas": 70}}})", "overrides: unknown key 'subject.mas'");
  EXPECT_ERROR(R"({"overrides": []})", "overrides must be an object");
  EXPECT_ERROR(R"({"base": {"solver": {"max_iterations": 0}}})", "base: solver.max_iterations");
  EXPECT_ERROR(R"({"base": "no_such_config.json"})", "base: spt config: cannot open");
  EXPECT_ERROR(R"({"base": 3})", "base must be");
  EXPECT_ERROR(R"({"axes": {"subject.mass": [1, 2]}, "axes": {}})", "duplicate key 'axes'");
  EXPECT_ERROR("{\"comment\": \"\xff\"}", "not valid JSON");
  EXPECT_ERROR(R"([1, 2])", "a sweep is a JSON object");
  // Too many cases: an error without --yes, and never above the hard limit.
  const std::string eleven = R"({"axes": {"subject.mass": {"from": 60, "to": 70, "step": 1}}})";
  EXPECT_NE(error_of(eleven, 10).find("11 cases, more than --max-cases 10: pass --yes"), std::string::npos);
  EXPECT_EQ(spt::sweep::expand(spec_of(eleven), 10, true).size(), 11u);
  const std::string huge = R"({"axes": {"subject.mass": {"from": 60, "to": 90, "step": 0.01},
    "subject.height": {"from": 1.5, "to": 1.9, "step": 0.001}}})";
  EXPECT_NE(error_of(huge, 1u << 30).find("more than 100000 cases"), std::string::npos);
}

TEST(Sweep, ABasePathIsRelativeToTheSweepFile) {
  const auto dir = std::filesystem::temp_directory_path() / ("mcmotion_sweep_base_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "light.json") << R"({"subject": {"mass": 55.0}, "solver": {"max_iterations": 7}})";
  std::ofstream(dir / "sweep.json") << R"({"base": "light.json", "overrides": {"subject": {"height": 1.6}},
    "axes": {"friction.hands": [0.6]}})";
  const Spec s = spt::sweep::load_spec((dir / "sweep.json").string());
  const auto cases = spt::sweep::expand(s, 500, false);
  EXPECT_DOUBLE_EQ(cases[0].config.mass, 55.0);
  EXPECT_DOUBLE_EQ(cases[0].config.height, 1.6);
  EXPECT_EQ(cases[0].config.solver.max_iterations, 7);
  std::filesystem::remove_all(dir);
}

TEST(Sweep, TheHashFollowsTheConfigurationAndScenariosButNotTheThreads) {
  spt::Config a, b;
  b.problem.threads = 7;
  EXPECT_EQ(spt::sweep::config_hash(a, {"Sc5"}), spt::sweep::config_hash(b, {"Sc5"}));
  EXPECT_NE(spt::sweep::config_hash(a, {"Sc5"}), spt::sweep::config_hash(a, {"Sc1", "Sc5"}));
  b.mass += 1e-9;
  EXPECT_NE(spt::sweep::config_hash(a, {"Sc5"}), spt::sweep::config_hash(b, {"Sc5"}));
  EXPECT_EQ(spt::sweep::config_hash(a, {"Sc5"}).size(), 16u);
}

TEST(Sweep, TheResolvedSweepGivesTheSameCases) {
  const Spec s = spec_of(R"({"overrides": {"solver": {"max_iterations": 5}}, "scenarios": ["Sc5"],
    "axes": {"subject.mass": [80, 60], "knee_torque": {"from": 10, "to": 20, "step": 10}}})");
  const Spec r = spec_of(spt::sweep::resolved_text(s));
  const auto a = spt::sweep::expand(s, 500, false), b = spt::sweep::expand(r, 500, false);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].name, b[i].name);
    EXPECT_EQ(a[i].hash, b[i].hash);
    EXPECT_EQ(a[i].values, b[i].values);
  }
  EXPECT_EQ(a[0].name, "mass-80__knee_torque-10");  // the file's order, not alphabetical
  EXPECT_EQ(b[0].config.solver.max_iterations, 5);
}

// A fake sweep folder: records and study summaries as `mcmotion-spt sweep --case` writes them.
class SweepFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = (std::filesystem::temp_directory_path() / ("mcmotion_sweep_" + std::to_string(::getpid()))).string();
    std::filesystem::remove_all(dir);
    spec = spec_of(R"({"scenarios": ["Sc1", "Sc5"],
      "axes": {"subject.mass": [70, 80], "knee_torque": [20, 30, 40]}})");
    cases = spt::sweep::expand(spec, 500, false);
  }
  void TearDown() override { std::filesystem::remove_all(dir); }
  void finish(std::size_t i, int exit_code, bool sc5_accepted, const std::string& hash = "") {
    const Case& c = cases[i];
    std::filesystem::create_directories(spt::sweep::case_folder(dir, c));
    json study = {{"scenarios",
                   {{{"name", "Sc1"},
                     {"knee_torque", nullptr},
                     {"status", "solved"},
                     {"success", true},
                     {"peak_force_leading_hand", 300.0},
                     {"whole_motion", {{"max_excess", 0.0}}}},
                    {{"name", "Sc5"},
                     {"knee_torque", c.values[1]},
                     {"status", sc5_accepted ? "solved" : "max iter"},
                     {"success", sc5_accepted},
                     {"peak_force_leading_hand", 200.0 + static_cast<double>(i)},
                     {"iterations", 12},
                     {"whole_motion", {{"max_excess", 1e-3}}}}}}};
    spt::write_json(spt::sweep::case_folder(dir, c) + "/study_summary.json", study);
    spt::write_json(spt::sweep::record_path(dir, c),
                    {{"config_hash", hash.empty() ? c.hash : hash}, {"exit_code", exit_code}, {"status", "x"}});
  }
  std::string dir;
  Spec spec;
  std::vector<Case> cases;
};

TEST_F(SweepFolder, CompleteMeansThisHashAndAStudyThatRan) {
  finish(0, 0, true);
  finish(1, 1, false);
  finish(2, 0, true, "0000000000000000");
  finish(3, 3, true);
  std::filesystem::create_directories(spt::sweep::case_folder(dir, cases[4]));
  std::ofstream(spt::sweep::record_path(dir, cases[4])) << "{\"config_hash\": ";  // killed mid-write
  EXPECT_TRUE(spt::sweep::complete(dir, cases[0]));
  EXPECT_TRUE(spt::sweep::complete(dir, cases[1]));
  EXPECT_FALSE(spt::sweep::complete(dir, cases[1], true));  // --rerun-failed
  EXPECT_FALSE(spt::sweep::complete(dir, cases[2]));        // another configuration
  EXPECT_FALSE(spt::sweep::complete(dir, cases[3]));        // outputs not written
  EXPECT_FALSE(spt::sweep::complete(dir, cases[4]));        // truncated record
  EXPECT_FALSE(spt::sweep::complete(dir, cases[5]));        // never ran
}

TEST_F(SweepFolder, WarmStartsComeFromTheNearestAcceptedKneeTorqueOfTheSameSubject) {
  // cases: 0..2 mass 70 at 20/30/40 N·m, 3..5 mass 80.
  std::vector<bool> done(cases.size(), false);
  EXPECT_EQ(spt::sweep::warm_start_source(spec, cases, 1, done, dir), -1);  // nothing solved yet
  finish(0, 0, true), finish(2, 0, true), finish(4, 1, false), finish(5, 0, true);
  for (std::size_t i = 0; i < cases.size(); ++i) done[i] = spt::sweep::complete(dir, cases[i]);
  EXPECT_EQ(spt::sweep::warm_start_source(spec, cases, 1, done, dir), 2);  // tie 20/40: the higher torque
  EXPECT_EQ(spt::sweep::warm_start_source(spec, cases, 3, done, dir), 5);  // 4 did not accept Sc5; never mass 70
  EXPECT_EQ(spt::sweep::passive_scenario(spec, cases[3]), "Sc5");
  done[2] = false;  // not complete when the sweep was planned
  EXPECT_EQ(spt::sweep::warm_start_source(spec, cases, 1, done, dir), 0);
  Spec cold = spec;  // solver.warm_start false: every case from the guess
  auto cold_cases = cases;
  for (auto& c : cold_cases) c.config.warm_start = false;
  EXPECT_EQ(spt::sweep::warm_start_source(cold, cold_cases, 1, std::vector<bool>(cases.size(), true), dir), -1);
  const Spec no_knee = spec_of(R"({"axes": {"subject.mass": [70, 80]}})");
  const auto nk = spt::sweep::expand(no_knee, 500, false);
  EXPECT_EQ(spt::sweep::warm_start_source(no_knee, nk, 0, std::vector<bool>(2, true), dir), -1);
}

TEST_F(SweepFolder, APlanFixesEveryWarmStartAndChainsRunByDecreasingKneeTorque) {
  // cases: 0..2 mass 70 at 20/30/40 N·m, 3..5 mass 80.
  std::vector<bool> none(cases.size(), false);
  const auto flat = spt::sweep::plan_cases(spec, cases, none, dir, false);
  ASSERT_EQ(flat.size(), 6u);
  for (std::size_t k = 0; k < flat.size(); ++k) {
    EXPECT_EQ(flat[k].index, k);  // case order, all from the guess
    EXPECT_EQ(flat[k].source, -1);
  }
  EXPECT_EQ(spt::sweep::array_tasks(flat).size(), 6u);
  const auto chained = spt::sweep::plan_cases(spec, cases, none, dir, true);
  const std::vector<std::size_t> order = {2, 1, 0, 5, 4, 3};
  const std::vector<long> source = {-1, 2, 1, -1, 5, 4};
  for (std::size_t k = 0; k < chained.size(); ++k) {
    EXPECT_EQ(chained[k].index, order[k]);
    EXPECT_EQ(chained[k].source, source[k]);
    EXPECT_EQ(chained[k].source_runs, source[k] >= 0);
  }
  const auto tasks = spt::sweep::array_tasks(chained);
  ASSERT_EQ(tasks.size(), 2u);  // one chain per subject group, in order
  EXPECT_EQ(tasks[1][0]->index, 5u);
  EXPECT_EQ(tasks[1][2]->index, 3u);
  // A complete, accepted neighbour is nearer than a case of this run: no waiting.
  finish(1, 0, true);
  std::vector<bool> done(cases.size(), false);
  done[1] = spt::sweep::complete(dir, cases[1]);
  const auto partial = spt::sweep::plan_cases(spec, cases, done, dir, true);
  ASSERT_EQ(partial.size(), 5u);
  EXPECT_EQ(partial[0].index, 2u);
  EXPECT_EQ(partial[0].source, 1);
  EXPECT_FALSE(partial[0].source_runs);
  EXPECT_EQ(partial[1].index, 0u);
  EXPECT_EQ(partial[1].source, 1);  // 30 N·m (complete) is nearer than 40 (in this run)
  EXPECT_FALSE(partial[1].source_runs);
  EXPECT_EQ(spt::sweep::array_tasks(partial).size(), 3u);  // 2, 0, and the mass-80 chain
}

TEST_F(SweepFolder, TheSummaryListsEveryCaseAndScenarioWithItsState) {
  finish(0, 0, true);
  finish(1, 1, false);
  finish(2, 0, true, "0000000000000000");
  finish(3, 3, true);
  const json s = spt::sweep::summary_json(spec, cases, dir);
  ASSERT_EQ(s.at("cases").size(), 12u);
  EXPECT_EQ(s.at("counts").at("complete"), 2);
  EXPECT_EQ(s.at("counts").at("missing"), 2);
  EXPECT_EQ(s.at("counts").at("failed"), 2);
  EXPECT_EQ(s.at("counts").at("accepted"), 3);  // case 0 both, case 1 Sc1
  const json& e1 = s.at("cases")[3];            // case 1, Sc5
  EXPECT_EQ(e1.at("name"), cases[1].name);
  EXPECT_EQ(e1.at("scenario"), "Sc5");
  EXPECT_EQ(e1.at("values"), (json{{"subject.mass", 70}, {"knee_torque", 30}}));
  EXPECT_EQ(e1.at("status"), "max iter");
  EXPECT_FALSE(e1.at("success").get<bool>());
  EXPECT_DOUBLE_EQ(e1.at("peak_force_leading_hand").get<double>(), 201.0);
  EXPECT_DOUBLE_EQ(e1.at("whole_motion_excess").get<double>(), 1e-3);
  EXPECT_TRUE(e1.at("duration").is_null());  // a field the case's summary lacks
  EXPECT_EQ(s.at("cases")[4].at("status").get<std::string>().rfind("stale", 0), 0u);
  EXPECT_EQ(s.at("cases")[6].at("status"), "error: x");
  EXPECT_EQ(s.at("cases")[8].at("status"), "missing");
  EXPECT_TRUE(s.at("cases")[8].at("peak_force_leading_hand").is_null());
  const std::string csv = spt::sweep::summary_csv(spec, s);
  // Every field quoted (issue 32): a ',' or '"' in a name cannot shift the columns.
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "\"name\",\"scenario\",\"values.subject.mass\",\"values.knee_torque\",\"status\",\"success\",\"knee_"
            "torque\",\"peak_force_leading_hand\",\"peak_force_trailing_hand\",\"peak_force_leading_hand_percent_bw\","
            "\"peak_force_trailing_hand_percent_bw\",\"body_weight\",\"duration\",\"cost\",\"cost_torque\",\"cost_"
            "jerk\",\"cost_duration\",\"max_violation\",\"iterations\",\"solve_time\",\"warm_start_from\",\"whole_"
            "motion_excess\"");
  EXPECT_NE(csv.find("\n\"mass-70__knee_torque-30\",\"Sc5\",\"70\",\"30\",\"max iter\",\"false\",\"30\",\"201\","
                     ",,,,,,,,,,\"12\",,,\"0.001\"\n"),
            std::string::npos)
      << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 13);
}

// Issue 32 item 5: a record or study summary with fields of the wrong type is reported as unreadable,
// and the merge goes on (it aborted with SIGABRT).
TEST_F(SweepFolder, WrongTypedRecordsAndSummariesAreUnreadableAndTheMergeGoesOn) {
  for (std::size_t i = 0; i < cases.size(); ++i) finish(i, 0, true);
  const auto record = [&](std::size_t i, const json& j) { spt::write_json(spt::sweep::record_path(dir, cases[i]), j); };
  const auto study = [&](std::size_t i, const json& j) {
    spt::write_json(spt::sweep::case_folder(dir, cases[i]) + "/study_summary.json", j);
  };
  record(0, {{"config_hash", cases[0].hash}, {"exit_code", 3}, {"status", 5}});
  record(1, {{"config_hash", cases[1].hash}, {"exit_code", "0"}});
  study(2, {{"scenarios", 5}});
  study(3, {{"scenarios", {{{"name", "Sc5"}, {"success", "yes"}}}}});
  study(4, {{"scenarios", {{{"name", "Sc5"}, {"success", true}, {"peak_force_leading_hand", "many"}}}}});
  json s;
  ASSERT_NO_THROW(s = spt::sweep::summary_json(spec, cases, dir));
  EXPECT_EQ(s.at("counts").at("failed"), 5);
  EXPECT_EQ(s.at("counts").at("complete"), 1);
  auto status = [&](std::size_t i) { return s.at("cases")[2 * i + 1].at("status").get<std::string>(); };
  EXPECT_NE(status(0).find("unreadable record"), std::string::npos) << status(0);
  EXPECT_NE(status(0).find("\"status\" must be a string"), std::string::npos) << status(0);
  EXPECT_NE(status(1).find("\"exit_code\" must be an integer"), std::string::npos) << status(1);
  EXPECT_NE(status(2).find("unreadable study summary"), std::string::npos) << status(2);
  EXPECT_NE(status(3).find("\"success\" must be true or false"), std::string::npos) << status(3);
  EXPECT_NE(status(4).find("\"peak_force_leading_hand\" must be a number"), std::string::npos) << status(4);
  EXPECT_EQ(status(5), "solved");
  EXPECT_NO_THROW(spt::sweep::summary_csv(spec, s));
  EXPECT_FALSE(spt::sweep::complete(dir, cases[1]));
  EXPECT_TRUE(spt::sweep::accepted_scenarios(dir, cases[3]).empty());
}

// Issue 32 item 2: every word of a generated script is quoted. The array the Slurm script writes is read
// back by bash itself: hostile words come back unchanged and run nothing.
TEST(Sweep, ShellQuotedWordsReadBackUnchangedInBash) {
  const std::string marker =
      std::filesystem::temp_directory_path().string() + "/mcmotion_quote_" + std::to_string(::getpid());
  const std::vector<std::string> words = {"plain",
                                          "$(touch " + marker + ")",
                                          "`touch " + marker + "`",
                                          "a b",
                                          "it's",
                                          "x\"y",
                                          "%A_%a",
                                          "semi;colon",
                                          "new\nline",
                                          "*",
                                          ""};
  std::string script = "W=(";
  for (const auto& w : words) script += " " + spt::sweep::shell_quote(w);
  script += ")\nfor w in \"${W[@]}\"; do printf '%s\\0' \"$w\"; done\n";
  const std::string file = marker + ".sh";
  std::ofstream(file) << script;
  FILE* p = ::popen(("bash " + file).c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  char buf[256];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  ASSERT_EQ(::pclose(p), 0);
  std::vector<std::string> back;
  for (std::size_t from = 0, nul; (nul = out.find('\0', from)) != std::string::npos; from = nul + 1)
    back.push_back(out.substr(from, nul - from));
  EXPECT_EQ(back, words);
  EXPECT_FALSE(std::filesystem::exists(marker)) << "a quoted word ran a command";
  std::filesystem::remove(file);
  EXPECT_EQ(spt::sweep::slurm_pattern_literal("/a/100%A_x"), "/a/100%%A_x");
}

// Issue 32 item 6 and 4 (also in sweep_hostile.sh): equal values, overlapping axes, wrapping ranges.
TEST(Sweep, SameValuesOverlapsAndWrappingRangesAreRefused) {
  EXPECT_ERROR(R"({"scenarios": ["Sc5"], "axes": {"knee_torque": [0, -0.0]}})", "which mean the same");
  EXPECT_ERROR(R"({"axes": {"subject.mass": [[1, 2], [1.0, 2.0]]}})", "which mean the same");
  EXPECT_ERROR(R"({"axes": {"subject": [{"mass": 70}], "subject.mass": [80]}})", "overlap");
  EXPECT_ERROR(R"({"axes": {"subject.mass": {"from": 18446744073709551615, "to": 0, "step": -1}}})",
               "outside the 64-bit integer range");
  EXPECT_ERROR(R"({"axes": {"subject.mass": {"from": 9223372036854775000, "to": 9.5e18, "step": 100000000000000000}}})",
               "leaves the 64-bit integer range");
  EXPECT_EQ(spt::sweep::canonical(json(0)), spt::sweep::canonical(json(-0.0)));
  EXPECT_NE(spt::sweep::canonical(json(9007199254740993)), spt::sweep::canonical(json(9007199254740992)));
}

}  // namespace
