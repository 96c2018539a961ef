// mcmotion-spt sweep / merge (docs/sweeps.md). Exit codes as the study's: 0 every case ran and every
// scenario was accepted; 1 some case failed or some scenario was not accepted; 2 bad input (sweep file,
// a case's configuration, command line), reported before anything is written or submitted; 3 an output
// could not be written or sbatch refused a job; 4 (--case) the case is running in another process;
// 130 interrupted.
#include "sweep_command.hpp"

#include <unistd.h>

namespace mcmotion::spt {
namespace sweep {

void add_commands(CLI::App& app, Command& cmd) {
  CLI::App* s = app.add_subcommand("sweep", "run a parameter sweep: one study per case (docs/sweeps.md)");
  s->add_option("sweep", cmd.file, "the sweep file (JSON: base, overrides, scenarios, axes, combine)")->required();
  s->add_option("-o,--output", cmd.output, "the sweep's folder (cases, logs, summary, figures)")->required();
  s->add_option("--jobs", cmd.jobs, "cases in parallel on this machine (processes)")->capture_default_str();
  s->add_option("-j,--threads", cmd.threads, "evaluation threads per solve (default: the configuration's)");
  s->add_option("--case", cmd.case_index, "run only case I (0-based; what each Slurm array task runs)");
  s->add_option("--warm-from", cmd.warm_from,
                "with --case: start its passive scenario from this case's solution (\"-\": from nothing); "
                "default: the nearest complete case along knee_torque");
  s->add_option("--warm-from-case", cmd.warm_from_case,
                "with --case: as --warm-from, the source by its index (-1: from nothing); the task then builds "
                "only its own case and its source (what the local runner and the Slurm script pass)");
  s->add_option("--max-cases", cmd.max_cases, "more cases than this need --yes")->capture_default_str();
  s->add_flag("--yes", cmd.yes, "run more than --max-cases cases");
  s->add_flag("--chain", cmd.chain,
              "run each subject group by decreasing knee torque, each case warm-started from the one before "
              "(fewer cases at once: one per group)");
  s->add_flag("--rerun-failed", cmd.rerun_failed, "also run again the complete cases with a scenario not accepted");
  s->add_flag("--dry-run", cmd.dry_run, "list the cases and what would run; write nothing");
  s->add_flag("--no-figures", cmd.no_figures, "merge without drawing the figures");
  s->add_option("--heatmap", cmd.heatmap, "the heat map's two axes, A,B (default: the first two with several values)");
  s->add_flag("-q,--quiet", cmd.quiet, "no progress lines");
  s->add_flag("--slurm", cmd.slurm, "submit the cases as a Slurm job array and a merge job after it");
  s->add_option("--partition", cmd.slurm_options.partition, "--slurm: sbatch --partition");
  s->add_option("--time", cmd.slurm_options.time, "--slurm: sbatch --time per case (e.g. 00:30:00)");
  s->add_option("--mem", cmd.slurm_options.mem, "--slurm: sbatch --mem per case (e.g. 2G)");
  s->add_option("--max-parallel", cmd.slurm_options.max_parallel, "--slurm: at most M tasks at once (--array=0-K%M)");
  s->add_option("--job-name", cmd.slurm_options.job_name, "--slurm: the jobs' name")->capture_default_str();
  s->add_option("--sbatch-arg", cmd.slurm_options.extra,
                "--slurm: a further sbatch option (repeatable, e.g. --account=lab)")
      ->allow_extra_args(false);
  cmd.sweep = s;
  CLI::App* m = app.add_subcommand("merge", "build a sweep's summary and figures from whatever cases finished");
  m->add_option("folder", cmd.merge_dir, "the sweep's folder")->required();
  m->add_flag("--no-figures", cmd.no_figures, "only the summary (JSON and CSV)");
  m->add_option("--heatmap", cmd.heatmap, "the heat map's two axes, A,B (default: the first two with several values)");
  cmd.merge = m;
}

namespace {

int fail_input(const std::string& what) {
  std::fprintf(stderr, "mcmotion-spt: %s\n", what.c_str());
  return 2;
}

int report_merge(const json& summary, const std::vector<std::string>& errors, const std::string& dir) {
  const json& n = summary.at("counts");
  std::printf(
      "merged: %zu cases (%zu complete, %zu missing, %zu failed), %zu of %zu entries accepted -> "
      "%s/sweep_summary.json\n",
      n.at("cases").get<std::size_t>(), n.at("complete").get<std::size_t>(), n.at("missing").get<std::size_t>(),
      n.at("failed").get<std::size_t>(), n.at("accepted").get<std::size_t>(), n.at("entries").get<std::size_t>(),
      dir.c_str());
  for (const auto& e : errors) std::fprintf(stderr, "mcmotion-spt: %s\n", e.c_str());
  return errors.empty() ? 0 : 3;
}

std::string host_name() {
  char buf[256] = {0};
  return ::gethostname(buf, sizeof buf - 1) == 0 ? std::string(buf) : std::string();
}

/// `--case I`: the case's study in DIR/cases/<name>, under its lock, then its record (written last: a
/// case killed before it is missing, and runs again). Its warm-start source is `given` (--warm-from,
/// --warm-from-case; null: none) or, with `all` (neither option), the nearest complete case now.
int run_one(const Command& cmd, const Hooks& hooks, const Spec& spec, const Case& c, std::size_t n_cases,
            const Case* given, const std::vector<Case>* all) {
  const std::string folder = case_folder(cmd.output, c);
  std::map<std::string, std::string> initial_for;
  std::string warm;
  try {
    std::filesystem::create_directories(folder);
    FileLock lock(folder + "/.lock", false);
    if (!lock.locked()) {
      std::fprintf(stderr, "mcmotion-spt: case %s is running in another process\n", c.name.c_str());
      return 4;
    }
    std::filesystem::remove(record_path(cmd.output, c));
    const Case* source_case = given;
    if (all) {
      std::vector<bool> done(all->size());
      for (std::size_t i = 0; i < all->size(); ++i) done[i] = i != c.index && complete(cmd.output, (*all)[i]);
      const long source = warm_start_source(spec, *all, c.index, done, cmd.output);
      source_case = source >= 0 ? &(*all)[static_cast<std::size_t>(source)] : nullptr;
    }
    const std::string passive = passive_scenario(spec, c);
    if (source_case && !passive.empty()) {
      const Case& src = *source_case;
      const std::string file = case_folder(cmd.output, src) + "/" + passive + "_solution.json";
      std::error_code ec;
      if (complete(cmd.output, src) && accepted_scenarios(cmd.output, src).count(passive) &&
          std::filesystem::exists(file, ec)) {
        initial_for[passive] = file;
        warm = src.name;
      } else if (!cmd.quiet) {
        std::printf("%s: no accepted %s in case %s: %s starts as in a single study\n", c.name.c_str(), passive.c_str(),
                    src.name.c_str(), passive.c_str());
      }
    }
    if (!cmd.quiet)
      std::printf("--case %zu (of %zu): %s (%s)%s\n", c.index, n_cases, c.name.c_str(),
                  describe_values(spec, c.values).c_str(), warm.empty() ? "" : (", warm start from " + warm).c_str());
    std::fflush(stdout);
    const std::string started = utc_now();
    const auto t0 = std::chrono::steady_clock::now();
    // A stopped case gets no record (it is missing, and runs with the next sweep); its files are whole.
    struct sigaction sa {};
    sa.sa_handler = detail::on_stop_signal;
    sigemptyset(&sa.sa_mask);
    ::sigaction(SIGINT, &sa, nullptr), ::sigaction(SIGTERM, &sa, nullptr);
    detail::g_stop = 0;
    const int code =
        hooks.run_case(c.config, spec.scenarios, folder, initial_for, cmd.quiet, [] { return detail::g_stop != 0; });
    if (detail::g_stop) {
      std::fprintf(stderr, "mcmotion-spt: case %s stopped by a signal: it runs again with the next sweep\n",
                   c.name.c_str());
      return 130;
    }
    const json record = {{"name", c.name},
                         {"index", c.index},
                         {"values", values_json(spec, c.values)},
                         {"config_hash", c.hash},
                         {"scenarios", spec.scenarios},
                         {"exit_code", code},
                         {"status", outcome(code)},
                         {"warm_start_from", warm.empty() ? json(nullptr) : json(warm)},
                         {"threads", c.config.problem.threads},
                         {"host", host_name()},
                         {"started", started},
                         {"finished", utc_now()},
                         {"wall_time", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()}};
    write_json(record_path(cmd.output, c), record);
    return code;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mcmotion-spt: case %s: %s\n", c.name.c_str(), e.what());
    return 3;
  }
}

int run_merge(const Command& cmd) {
  const std::string dir = cmd.merge_dir;
  Spec spec;
  std::vector<Case> cases;
  try {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(dir + "/sweep.json", ec))
      throw std::invalid_argument("'" + Config::printable(dir) + "' is not a sweep folder (no sweep.json)");
    spec = load_spec(dir + "/sweep.json");
    cases = expand(spec, kMaxCases, true);
    check_heatmap(spec, cmd.heatmap);
  } catch (const std::exception& e) {
    return fail_input(e.what());
  }
  std::vector<std::string> errors;
  const json summary = merge(spec, cases, dir, !cmd.no_figures, cmd.heatmap, errors);
  return report_merge(summary, errors, dir);
}

/// The hooks' check of a case's configuration (the model, Ipopt's options), named after the case.
void check_case(const Spec& spec, const Hooks& hooks, const Case& c) {
  try {
    hooks.check(c.config);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(spec.source + ": case " + std::to_string(c.index) + " " + c.name + ": " +
                                strip_prefix(e.what(), "spt config: "));
  }
}

/// \brief `--case I`: the task. With --warm-from-case J (what the runner and the Slurm script pass) it builds
/// only case I and case J, without a look at the others (the sweep was validated when it was planned;
/// benchmarks/bench_sweep.cpp); --warm-from NAME also computes every case's name; neither: every case is
/// built, to find the nearest complete neighbour.
int run_task(const Command& cmd, const Hooks& hooks, const Spec& spec) {
  std::optional<Case> own, source;
  std::vector<Case> all;
  std::size_t n = 0;
  try {
    n = case_count(spec);
    if (n > kMaxCases) fail(spec.source, "more than 100000 cases: split the sweep");
    auto in_range = [&](long i, const char* what) {
      if (i < 0 || static_cast<std::size_t>(i) >= n)
        throw std::invalid_argument(std::string(what) + " " + std::to_string(i) + ": the sweep has " +
                                    std::to_string(n) + " cases (0.." + std::to_string(n - 1) + ")");
      return static_cast<std::size_t>(i);
    };
    auto make = [&](std::size_t i) {
      Case c = case_at(spec, i);
      build_case(spec, c);
      if (cmd.threads) c.config.problem.threads = *cmd.threads;
      return c;
    };
    own = make(in_range(*cmd.case_index, "--case"));
    check_case(spec, hooks, *own);
    if (cmd.warm_from_case) {
      if (*cmd.warm_from_case != -1) source = make(in_range(*cmd.warm_from_case, "--warm-from-case"));
    } else if (cmd.warm_from) {
      if (*cmd.warm_from != "-") {
        const auto names = case_names(spec, kMaxCases, true);
        const auto it =
            std::find_if(names.begin(), names.end(), [&](const Case& c) { return c.name == *cmd.warm_from; });
        if (it == names.end())
          throw std::invalid_argument("--warm-from: no case '" + Config::printable(*cmd.warm_from) + "' in the sweep");
        source = make(it->index);
      }
    } else {
      all = expand(spec, kMaxCases, true);
      for (auto& c : all)
        if (cmd.threads) c.config.problem.threads = *cmd.threads;
    }
  } catch (const std::exception& e) {
    return fail_input(e.what());
  }
  return run_one(cmd, hooks, spec, *own, n, source ? &*source : nullptr,
                 cmd.warm_from || cmd.warm_from_case ? nullptr : &all);
}

}  // namespace

int run_command(const Command& cmd, const Hooks& hooks) {
  if (cmd.merge && cmd.merge->parsed()) return run_merge(cmd);
  if (cmd.case_index && !follow_parent()) {
    std::fprintf(stderr, "mcmotion-spt: the sweep that started case %ld has ended: not starting it\n", *cmd.case_index);
    return 130;
  }
  Spec spec;
  std::vector<Case> cases;
  std::string sbatch;
  int threads = 0;
  try {
    if (cmd.output.empty()) throw std::invalid_argument("-o/--output: the sweep's folder name is empty");
    std::error_code ec;
    if (std::filesystem::exists(cmd.output, ec) && !std::filesystem::is_directory(cmd.output, ec))
      throw std::invalid_argument("output '" + Config::printable(cmd.output) + "' exists and is not a folder");
    if (cmd.jobs < 1 || cmd.jobs > 256) throw std::invalid_argument("--jobs must be in 1..256");
    if (cmd.threads && (*cmd.threads < 1 || *cmd.threads > Config::kMaxThreads))
      throw std::invalid_argument("--threads must be in 1..256");
    if (cmd.case_index && cmd.slurm) throw std::invalid_argument("--case runs one case here: not with --slurm");
    if ((cmd.warm_from || cmd.warm_from_case) && !cmd.case_index)
      throw std::invalid_argument("--warm-from and --warm-from-case go with --case");
    if (cmd.warm_from && cmd.warm_from_case)
      throw std::invalid_argument("--warm-from and --warm-from-case name the same thing: give one");
    spec = load_spec(cmd.file);
    if (!cmd.case_index) {
      cases = expand(spec, cmd.max_cases, cmd.yes);
      for (auto& c : cases)
        if (cmd.threads) c.config.problem.threads = *cmd.threads;
      threads = cases.front().config.problem.threads;
      for (const auto& c : cases) check_case(spec, hooks, c);
    }
    check_heatmap(spec, cmd.heatmap);
    if (cmd.slurm) sbatch = check_slurm(cmd.slurm_options), check_slurm_folder(cmd.output);
  } catch (const std::exception& e) {
    return fail_input(e.what());
  }
  if (cmd.case_index) return run_task(cmd, hooks, spec);

  // Which cases run, and their warm starts: fixed now (from the cases complete now and, with --chain, the
  // cases of this run with a higher knee torque), so that the results do not depend on the order in which
  // parallel cases finish.
  std::vector<bool> done(cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) done[i] = complete(cmd.output, cases[i], cmd.rerun_failed);
  const std::vector<PlanEntry> plan = plan_cases(spec, cases, done, cmd.output, cmd.chain);
  std::printf("sweep %s: %zu cases, %zu complete, %zu to run (%s, %d threads per solve%s)\n", cmd.output.c_str(),
              cases.size(), cases.size() - plan.size(), plan.size(),
              cmd.slurm ? "Slurm array" : (std::to_string(cmd.jobs) + " at a time").c_str(), threads,
              cmd.chain ? ", chains by knee torque" : "");
  std::fflush(stdout);  // before the cases' lines, also into a file
  if (cmd.dry_run) {
    for (const auto& c : cases) {
      const auto p = std::find_if(plan.begin(), plan.end(), [&](const PlanEntry& q) { return q.index == c.index; });
      std::string what = p == plan.end() ? "complete" : "to run";
      if (p != plan.end() && p->source >= 0)
        what += ", warm start from " + cases[static_cast<std::size_t>(p->source)].name +
                (p->source_runs ? " (after it runs, if it is accepted)" : "");
      std::printf("  %4zu %-40s %s\n", c.index, c.name.c_str(), what.c_str());
    }
    return 0;
  }
  try {
    std::filesystem::create_directories(cmd.output);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mcmotion-spt: %s\n", e.what());
    return 3;
  }
  std::optional<FileLock> lock;
  try {
    lock.emplace(cmd.output + "/.sweep.lock", false);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mcmotion-spt: %s\n", e.what());
    return 3;
  }
  if (!lock->locked()) return fail_input("another sweep is running in '" + cmd.output + "'");
  try {
    mcmotion::io::write_file_atomically(cmd.output + "/sweep.json", resolved_text(spec));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mcmotion-spt: %s\n", e.what());
    return 3;
  }
  if (cmd.slurm && !plan.empty()) {
    try {
      const Submitted s =
          submit_slurm(sbatch, cases, plan, cmd.output, threads, cmd.slurm_options, !cmd.no_figures, cmd.heatmap);
      std::printf("submitted: array job %s (%zu tasks), merge job %s (after it); logs in %s/logs/\n",
                  s.array_job.c_str(), s.tasks, s.merge_job.c_str(), cmd.output.c_str());
      return 0;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "mcmotion-spt: %s\n", e.what());
      return 3;
    }
  }
  long failed = 0;
  if (!plan.empty()) {
    try {
      failed = run_local(cases, plan, cmd.output, cmd.jobs, threads, cmd.quiet);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "mcmotion-spt: %s\n", e.what());
      return 3;
    }
    if (failed < 0) return 130;
  }
  std::vector<std::string> errors;
  const json summary = merge(spec, cases, cmd.output, !cmd.no_figures, cmd.heatmap, errors);
  const int rc = report_merge(summary, errors, cmd.output);
  if (rc != 0) return rc;
  const json& n = summary.at("counts");
  return failed == 0 && n.at("accepted") == n.at("entries") ? 0 : 1;
}

}  // namespace sweep
}  // namespace mcmotion::spt
