#pragma once
// Running the SPT study: one scenario (build, start point, Ipopt, fine-grid check, outputs) and the whole
// list (end postures once, warm starts from the nearest solved knee torque, study summary). A scenario
// that fails is reported in its result and the study goes on.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <mcmotion/nlp/ipopt_solver.hpp>

#include <mcmotion/spt/scene.hpp>

namespace mcmotion::spt {

struct RunOptions {
  std::string output = "results";
  std::string initial;  ///< start every scenario from this solution file
  /// Start these scenarios from these solution files (a sweep's neighbouring case, docs/sweeps.md); unlike
  /// `initial`, a start that fails is solved again from the guess, and a file of another problem size is
  /// ignored (the scenario then starts as without it).
  std::map<std::string, std::string> initial_for;
  int progress_every = 25;  ///< Ipopt iterations between progress lines
  bool quiet = false;
  bool write_files = true;  ///< false: nothing is written (no folder, scenario files or summaries)
  /// Called at every Ipopt iteration with the scenario's name; returning false stops that solve.
  std::function<bool(const std::string&, const mcmotion::nlp::IterationInfo&)> progress;
  /// Asked before each scenario: true skips the remaining ones (status "cancelled").
  std::function<bool()> cancelled;
  /// Called after each scenario's solve (accepted or not) while its problem exists, before its files are
  /// written: a caller's own measurements of the solution `sr.x`.
  std::function<void(const Scenario&, const ScenarioProblem&, const mcmotion::nlp::SolveResult& sr,
                     const ScenarioResult&)>
      on_solution;
};

double seconds_since(std::chrono::steady_clock::time_point t0);

/// The study's Ipopt settings (`solver` section) and interval-mode refinement (`constraints` section).
inline const mcmotion::nlp::SolverOptions& solver_options(const Config& cfg) { return cfg.solver; }
inline const mcmotion::nlp::RefineOptions& refine_options(const Config& cfg) { return cfg.refine; }
/// \return the refinement options for `problem`: the configuration's, without the per-term overrides of
/// study terms that no phase of `problem` has (the conditional held_torque and hand_peak of
/// Config::constraint_terms; the configuration check has refused every other name already)
inline mcmotion::nlp::RefineOptions refine_options(const Config& cfg, const mcmotion::nlp::MotionProblem& problem) {
  mcmotion::nlp::RefineOptions r = cfg.refine;
  auto has = [&](const std::string& name) {
    for (int k = 0; k < problem.n_phases(); ++k)
      if (problem.phase(k).term_index(name) >= 0) return true;
    return false;
  };
  for (auto* m : {&r.term_truncation_tolerance, &r.term_focus_margin})
    for (auto it = m->begin(); it != m->end();) it = has(it->first) ? std::next(it) : m->erase(it);
  return r;
}

/// An accepted scenario, for its neighbours' warm starts: the solution and its rows' names.
struct Solved {
  mcmotion::nlp::SolveResult result;
  std::vector<std::string> row_keys;
};

/// Where a scenario starts: X and, for a warm start, the solution whose multipliers come along.
struct StartPoint {
  Eigen::VectorXd x;
  std::string from;                                ///< a solution file or a scenario name; empty: the initial guess
  std::optional<mcmotion::nlp::SolveResult> warm;  ///< multipliers carried to this problem's rows
};

/// The solution files of a run (--initial, a sweep's warm starts) by path, read and checked once (check_run).
using StartFiles = std::map<std::string, SolutionFile>;

/// The start: a given solution file (with its multipliers, if it has them), else the solved scenario with
/// the nearest knee torque (healthy with healthy), else the initial guess. With `warm_start_multipliers`,
/// the source's multipliers are carried row by row (the healthy case has knee torque-limit rows the
/// passive cases do not).
StartPoint choose_start(const Config& cfg, const Scenario& sc, const RunOptions& opt, ScenarioProblem& sp,
                        const std::map<std::string, Solved>& solved, const std::vector<Scenario>& all,
                        const StartFiles& files);

/// Solves from the start; accepted when Ipopt succeeds (or the stall rule accepts) and the fine grid and
/// the whole-motion certificate confirm it. A failed warm start is solved again from the initial guess
/// (`retry_from_guess`) and the better outcome kept. Fills r (measurements, status) and returns the solve.
mcmotion::nlp::SolveResult solve_with_retries(const Config& cfg, const Scenario& sc, const RunOptions& opt,
                                              ScenarioProblem& sp, const StartPoint& start, ScenarioResult& r);

/// Runs one write; a failure is added to `errors` instead of stopping the writes after it (one file that
/// cannot be written must not cost the others).
void try_write(std::vector<std::string>& errors, const std::function<void()>& write);

/// Runs every write (try_write); throws std::runtime_error naming every one that failed ("; "-joined)
/// after trying them all.
void write_all(const std::vector<std::function<void()>>& writes);

/// The scenario's files in `folder`: trajectory and skeleton CSV, solution (with its multipliers), MuJoCo
/// keyframes and summary;
/// throws std::runtime_error naming every file that could not be written after trying them all.
void write_scenario_files(const std::string& folder, const Scenario& sc, const ScenarioProblem& sp,
                          const mcmotion::nlp::SolveResult& sr, const ScenarioResult& r);

/// Solves one scenario; every failure ends up in the result (status), never as an exception.
ScenarioResult run_scenario(const Config& cfg, const Scenario& sc, const RunOptions& opt, const EndPostures* ends,
                            std::map<std::string, Solved>& solved, const std::vector<Scenario>& all,
                            const StartFiles& files = {});

void print_table(const std::vector<ScenarioResult>& rs);

/// Where each solve's time went (nlp::SolveProfile), one line per (name, profile): our evaluations per
/// callback, Ipopt's own work and its KKT factorizations, the problem's size.
void print_profiles(const std::vector<std::pair<std::string, mcmotion::nlp::SolveProfile>>& profiles);

/// \brief Every check a configuration needs before anything runs or is written: its own ranges
/// (Config::validate), the subject's model (an effort_override of an unknown coordinate) and the Ipopt
/// options (names, types, ranges). Throws std::invalid_argument naming the key.
void check_config(const Config& c);

/// \brief check_config with the errors named after `source` (e.g. "spt config 'file.json'") instead of
/// "spt config".
void check_config(const Config& c, const std::string& source);

/// \brief Every check of the run's inputs, before anything is written: the configuration (check_config),
/// the scenarios chosen, the output folder (a folder or nothing yet) and the solution files (--initial and
/// the sweep's starts: read_solution_file; --initial also sized against the problem, its duration within
/// its bounds). Throws std::invalid_argument.
/// \return the solution files, read once (run_study starts from them)
StartFiles check_run(const Config& cfg, const std::vector<Scenario>& scenarios, const RunOptions& opt);

/// Runs `scenarios` (in order) and writes the study summary; returns the results. Bad input throws
/// std::invalid_argument before anything is written (check_run), and so does an output folder that
/// another study is writing into (its .study.lock is held); a folder or configuration record that
/// cannot be written throws std::runtime_error before any solve; a scenario's outputs that cannot be
/// written are in its status; the study summaries that cannot be written are in `write_errors` (without
/// it, the first such failure throws after both were tried).
std::vector<ScenarioResult> run_study(const Config& cfg, const std::vector<Scenario>& scenarios, const RunOptions& opt,
                                      std::vector<std::string>* write_errors = nullptr);

}  // namespace mcmotion::spt
