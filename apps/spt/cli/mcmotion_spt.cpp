// mcmotion-spt: the sitting pivot transfer study (paper §IV). Runs all or chosen scenarios of a JSON
// configuration, writes per-scenario trajectories, solutions and summaries and the study summary into
// the output folder, and prints a summary table. A scenario that fails is reported and the study goes on.
// Exit codes: 0 every scenario accepted; 1 some scenario not accepted; 2 bad input (command line,
// configuration, --initial file, output folder), reported before anything is written; 3 an output could
// not be written (the table of results is printed all the same).
// `mcmotion-spt sweep` and `mcmotion-spt merge` run parameter sweeps (sweep_command.cpp, docs/sweeps.md).
#include <CLI/CLI.hpp>

#include <mcmotion/spt/study.hpp>
#include <mcmotion/spt/transfer_study.hpp>

#include "sweep_command.hpp"

namespace spt = mcmotion::spt;

namespace {

/// The study's exit code: 3 when an output was not written, 1 when a scenario was not accepted, else 0.
int study_exit_code(const std::vector<spt::ScenarioResult>& results, const std::vector<std::string>& write_errors) {
  for (const auto& e : write_errors) std::fprintf(stderr, "mcmotion-spt: %s\n", e.c_str());
  const bool outputs_ok =
      write_errors.empty() &&
      std::none_of(results.begin(), results.end(), [](const spt::ScenarioResult& r) { return !r.write_error.empty(); });
  if (!outputs_ok) return 3;
  const bool all_ok =
      std::all_of(results.begin(), results.end(), [](const spt::ScenarioResult& r) { return r.success; });
  return all_ok ? 0 : 1;
}

/// Runs a study and prints its table; the exit code as the command's (2 bad input, 3 outputs). With
/// `out`, the results are kept there (the whole transfer starts from them).
int run_and_report(const spt::Config& cfg, const std::vector<spt::Scenario>& scenarios, const spt::RunOptions& run,
                   std::vector<spt::ScenarioResult>* out = nullptr) {
  std::vector<spt::ScenarioResult> results;
  std::vector<std::string> write_errors;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    results = spt::run_study(cfg, scenarios, run, &write_errors);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "mcmotion-spt: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {  // the output folder or the configuration record cannot be written
    std::fprintf(stderr, "mcmotion-spt: %s\n", e.what());
    return 3;
  }
  const double total = spt::seconds_since(t0);
  spt::print_table(results);
  std::printf("study: %zu scenarios in %.1f s; results in %s/\n", results.size(), total, run.output.c_str());
  if (out) *out = results;
  return study_exit_code(results, write_errors);
}

/// The whole transfer after the lift study (seeded by its solutions), into `run.output`; the exit code as
/// the command's.
int run_transfer_and_report(const spt::Config& cfg, const std::vector<spt::Scenario>& scenarios,
                            const spt::RunOptions& run, const std::vector<spt::ScenarioResult>& lift) {
  std::vector<spt::TransferResult> results;
  std::vector<std::string> write_errors;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    results = spt::run_transfer_study(cfg, scenarios, run, lift, &write_errors);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "mcmotion-spt: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mcmotion-spt: %s\n", e.what());
    return 3;
  }
  spt::print_transfer_table(results);
  std::printf("whole transfer: %zu scenarios in %.1f s; results in %s/\n", results.size(), spt::seconds_since(t0),
              run.output.c_str());
  for (const auto& e : write_errors) std::fprintf(stderr, "mcmotion-spt: %s\n", e.c_str());
  if (!write_errors.empty() ||
      std::any_of(results.begin(), results.end(), [](const spt::TransferResult& r) { return !r.write_error.empty(); }))
    return 3;
  return std::all_of(results.begin(), results.end(), [](const spt::TransferResult& r) { return r.success; }) ? 0 : 1;
}

/// The study side of `sweep`: the full configuration check and one case's study.
spt::sweep::Hooks sweep_hooks() {
  spt::sweep::Hooks h;
  h.check = [](const spt::Config& c) { spt::check_config(c); };
  h.run_case = [](const spt::Config& cfg, const std::vector<std::string>& names, const std::string& folder,
                  const std::map<std::string, std::string>& initial_for, bool quiet,
                  const std::function<bool()>& stop) {
    std::vector<spt::Scenario> scenarios;
    for (const auto& n : names)
      for (const auto& s : cfg.scenarios)
        if (s.name == n) scenarios.push_back(s);
    spt::RunOptions run;
    run.output = folder;
    run.quiet = quiet;
    run.initial_for = initial_for;
    run.progress = [stop](const std::string&, const mcmotion::nlp::IterationInfo&) { return !stop(); };
    run.cancelled = stop;
    return run_and_report(cfg, scenarios, run);
  };
  return h;
}

}  // namespace

int main(int argc, char** argv) {
  struct {
    std::string config;
    std::vector<std::string> only;
    std::optional<double> knee_torque, mass, height;
    std::optional<int> threads, control_points, max_iterations, beta_control_points, stall_iterations;
    std::optional<std::string> evaluation, interval_polynomial, hessian, kkt_solver;
    std::optional<double> torque_margin;
    bool no_warm_start = false;
    std::string transfer;
  } opt;
  spt::RunOptions run;
  CLI::App app{"mcmotion-spt: optimal sitting pivot transfers with FES-held knees (the paper's seven scenarios)"};
  app.add_option("-c,--config", opt.config, "study configuration (JSON); default: the paper's settings");
  app.add_option("-o,--output", run.output, "output folder")->capture_default_str();
  app.add_option("-s,--scenario", opt.only, "run only these scenarios (e.g. -s Sc1 -s Sc5)");
  app.add_option("--knee-torque", opt.knee_torque,
                 "override: every passive-knee scenario at this torque (N·m, extension positive)");
  app.add_option("--mass", opt.mass, "override: subject mass (kg)");
  app.add_option("--height", opt.height, "override: subject height (m)");
  app.add_option("-j,--threads", opt.threads, "override: evaluation threads");
  app.add_option("--control-points", opt.control_points, "override: control points per coordinate");
  app.add_option("--beta-control-points", opt.beta_control_points,
                 "override: beta control points per contact (1: constant beta)");
  app.add_option("--max-iterations", opt.max_iterations, "override: Ipopt iteration limit");
  app.add_option("--hessian", opt.hessian,
                 "override: Hessian of the Lagrangian, \"auto\", \"exact\" or \"limited-memory\" (docs/nlp.md)");
  app.add_option("--kkt-solver", opt.kkt_solver,
                 "override: Ipopt's KKT solver, \"mumps\" or \"condensed\" (dense, inequalities condensed; "
                 "benchmarks/README.md)");
  app.add_option("--stall-iterations", opt.stall_iterations,
                 "override: stalled-objective acceptance after N iterations (0: off, Ipopt's own tests only)");
  app.add_option("--evaluation", opt.evaluation,
                 "override: constraints between samples, \"grid\" or \"interval\" (docs/interval.md)");
  app.add_option("--interval-polynomial", opt.interval_polynomial,
                 "override: interval pieces as \"taylor\" series or \"chebyshev\" interpolation");
  app.add_option("--torque-margin", opt.torque_margin, "override: torque-limit margin at the samples (fraction)");
  app.add_option("--initial", run.initial, "start from this solution file (a *_solution.json of the same settings)");
  app.add_option("--progress-every", run.progress_every, "print a progress line every N Ipopt iterations")
      ->capture_default_str();
  app.add_flag("--no-warm-start", opt.no_warm_start, "start every scenario from the initial guess");
  app.add_option("--transfer", opt.transfer,
                 "also solve the whole transfer (pre-lift, lift, post-lift; the `phases` section) into this folder, "
                 "each scenario seeded by its lift solution");
  app.add_flag("-q,--quiet", run.quiet, "no progress lines");
  spt::sweep::Command sweep;
  spt::sweep::add_commands(app, sweep);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {  // CLI11's own codes (104, 109, ...) would break the documented 2
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  if (sweep.sweep->parsed() || sweep.merge->parsed()) return spt::sweep::run_command(sweep, sweep_hooks());

  spt::Config cfg;
  std::vector<spt::Scenario> scenarios;
  try {
    if (!opt.config.empty()) {
      cfg = spt::load_config(opt.config);
      spt::check_config(cfg, "spt config '" + opt.config + "'");  // the checks that need the model and Ipopt
    }
    if (opt.mass) cfg.mass = *opt.mass;
    if (opt.height) cfg.height = *opt.height;
    if (opt.threads) cfg.problem.threads = *opt.threads;
    if (opt.control_points) cfg.problem.n_ctrl = *opt.control_points;
    if (opt.beta_control_points) cfg.problem.beta_control_points = *opt.beta_control_points;
    if (opt.max_iterations) cfg.solver.max_iterations = *opt.max_iterations;
    if (opt.hessian) cfg.solver.hessian = spt::hessian_mode_from(*opt.hessian);
    if (opt.kkt_solver) cfg.solver.kkt_solver = spt::kkt_solver_from(*opt.kkt_solver);
    if (opt.stall_iterations) cfg.solver.stall_iterations = *opt.stall_iterations;
    if (opt.no_warm_start) cfg.warm_start = false;
    if (opt.evaluation) cfg.evaluation = *opt.evaluation;
    if (opt.torque_margin) cfg.problem.torque_limit_margin = *opt.torque_margin;
    if (opt.interval_polynomial)
      cfg.problem.interval_polynomial = spt::interval_polynomial_from(*opt.interval_polynomial);
    if (opt.knee_torque)
      for (auto& s : cfg.scenarios)
        if (s.knee_torque) s.knee_torque = *opt.knee_torque;
    for (const auto& s : cfg.scenarios)
      if (opt.only.empty() || std::find(opt.only.begin(), opt.only.end(), s.name) != opt.only.end())
        scenarios.push_back(s);
    for (const auto& n : opt.only)
      if (std::none_of(cfg.scenarios.begin(), cfg.scenarios.end(), [&](const spt::Scenario& s) { return s.name == n; }))
        throw std::invalid_argument("unknown scenario '" + spt::Config::printable(n) + "'");
    try {
      spt::check_run(cfg, scenarios, run);
      if (!opt.transfer.empty()) {
        spt::RunOptions tr = run;
        tr.output = opt.transfer;
        tr.initial.clear();
        spt::check_run(cfg, scenarios, tr);
        if (!cfg.environment.empty())
          throw std::invalid_argument("--transfer with environment.parameters in '" +
                                      spt::Config::printable(opt.config) +
                                      "': the whole transfer starts and ends in fixed seated postures on the "
                                      "configured seats and handles; the placements are unknowns of the lift study only");
        if (std::filesystem::weakly_canonical(tr.output) == std::filesystem::weakly_canonical(run.output))
          throw std::invalid_argument("--transfer '" + spt::Config::printable(tr.output) +
                                      "' is the lift study's output folder: give the whole transfer its own");
      }
    } catch (const std::invalid_argument& e) {  // the file passed: a command-line value is the cause
      throw std::invalid_argument("command line: " + std::string(e.what()));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mcmotion-spt: %s\n", e.what());
    return 2;
  }
  if (opt.transfer.empty()) return run_and_report(cfg, scenarios, run);
  std::vector<spt::ScenarioResult> lift;
  const int lift_rc = run_and_report(cfg, scenarios, run, &lift);
  if (lift_rc == 2) return lift_rc;
  spt::RunOptions tr = run;
  tr.output = opt.transfer;
  tr.initial.clear();
  const int transfer_rc = run_transfer_and_report(cfg, scenarios, tr, lift);
  return std::max(lift_rc, transfer_rc);  // 3 outputs, 2 bad input, 1 not accepted, 0 all accepted
}
