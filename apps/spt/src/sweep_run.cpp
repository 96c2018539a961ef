// The definitions of <mcmotion/spt/sweep_run.hpp> (the SPT study's library; the contracts are in the header).
#include <mcmotion/spt/sweep_run.hpp>

namespace mcmotion::spt {
namespace sweep {

std::string self_executable() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find this program's file (/proc/self/exe): " + ec.message());
  return p.string();
}

std::string find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path) return {};
  std::string all = path;
  std::size_t from = 0;
  for (;;) {
    const std::size_t colon = all.find(':', from);
    const std::string dir = all.substr(from, colon - from);
    const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/" + program;
    if (::access(candidate.c_str(), X_OK) == 0 && !std::filesystem::is_directory(candidate)) return candidate;
    if (colon == std::string::npos) return {};
    from = colon + 1;
  }
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

bool follow_parent() {
  const char* v = std::getenv(kParentVariable);
  if (!v) return true;
  const long parent = std::strtol(v, nullptr, 10);
  ::unsetenv(kParentVariable);  // not for the case's own children
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  return ::getppid() == static_cast<pid_t>(parent);  // it died before prctl: no signal will come
}

pid_t spawn_logged(const std::vector<std::string>& args, const std::string& log) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const std::string parent = std::string(kParentVariable) + "=";
  std::vector<std::string> env_text;
  for (char** e = environ; *e; ++e)
    if (std::string(*e).rfind(parent, 0) != 0) env_text.emplace_back(*e);  // ours replaces an inherited one
  env_text.push_back(parent + std::to_string(::getpid()));
  std::vector<char*> envp;
  for (auto& e : env_text) envp.push_back(e.data());
  envp.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error("cannot start '" + args[0] + "': " + std::strerror(rc));
  return pid;
}

std::pair<std::string, int> run_capture(const std::vector<std::string>& args) {
  std::string cmd;
  for (const auto& a : args) cmd += (cmd.empty() ? "" : " ") + shell_quote(a);
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) throw std::runtime_error("cannot run '" + args.front() + "': " + std::strerror(errno));
  std::string out;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  const int st = ::pclose(p);
  return {out, WIFEXITED(st) ? WEXITSTATUS(st) : 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0)};
}

std::string clock_text(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buf[32];
  if (s >= 3600) std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  else std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

std::string outcome(int code) {
  switch (code) {
    case 0:
      return "every scenario accepted";
    case 1:
      return "some scenario not accepted";
    case 2:
      return "bad input";
    case 3:
      return "outputs not written";
    case 4:
      return kRunningElsewhere;
    case 130:
      return "stopped by a signal";
    default:
      return code >= 128 ? "killed by signal " + std::to_string(code - 128) : "exit " + std::to_string(code);
  }
}

long run_local(const std::vector<Case>& cases, const std::vector<PlanEntry>& plan, const std::string& dir, int jobs,
               int threads, bool quiet) {
  const std::string self = self_executable(), sweep_file = dir + "/sweep.json";
  std::filesystem::create_directories(dir + "/logs");
  struct sigaction sa {
  }, old_int{}, old_term{};
  sa.sa_handler = detail::on_stop_signal;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGINT, &sa, &old_int), ::sigaction(SIGTERM, &sa, &old_term);
  detail::g_stop = 0;
  std::map<pid_t, std::pair<std::size_t, std::chrono::steady_clock::time_point>> running;
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t started = 0, done = 0;
  long bad = 0, not_accepted = 0, elsewhere = 0;
  double busy = 0;                          // seconds of finished cases
  std::vector<int> state(cases.size(), 2);  // per case: 0 planned, 1 running, 2 ended (or not planned)
  for (const auto& e : plan) state[e.index] = 0;
  auto ready = [&](const PlanEntry& e) {
    return state[e.index] == 0 && (!e.source_runs || state[static_cast<std::size_t>(e.source)] == 2);
  };
  // Depth in its chain (0 without --chain): the shallowest ready case first, so that chains advance in
  // turn and none is left to run alone at the end (3 chains of 6 on 2 slots: 9 rounds, not 12).
  std::vector<std::size_t> depth(cases.size(), 0);
  for (const auto& e : plan)
    if (e.source_runs) depth[e.index] = depth[static_cast<std::size_t>(e.source)] + 1;
  auto pick = [&]() -> long {
    long best = -1;
    for (std::size_t k = 0; k < plan.size(); ++k)
      if (ready(plan[k]) && (best < 0 || depth[plan[k].index] < depth[plan[static_cast<std::size_t>(best)].index]))
        best = static_cast<long>(k);
    return best;
  };
  while ((started < plan.size() || !running.empty()) && !detail::g_stop) {
    for (long k; static_cast<int>(running.size()) < jobs && !detail::g_stop && (k = pick()) >= 0;) {
      const std::size_t next = static_cast<std::size_t>(k);
      const Case& c = cases[plan[next].index];
      const std::vector<std::string> args = {self,
                                             "sweep",
                                             sweep_file,
                                             "-o",
                                             dir,
                                             "--case",
                                             std::to_string(c.index),
                                             "--warm-from-case",
                                             warm_from_arg(plan[next]),
                                             "--threads",
                                             std::to_string(threads)};
      running[spawn_logged(args, dir + "/logs/" + c.name + ".log")] = {next, std::chrono::steady_clock::now()};
      state[c.index] = 1, ++started;
    }
    int st = 0;
    const pid_t pid = ::waitpid(-1, &st, 0);
    if (pid < 0) continue;  // EINTR: a signal, looked at above
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const Case& c = cases[plan[it->second.first].index];
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.second).count();
    running.erase(it);
    state[c.index] = 2;
    const int code = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
    ++done, busy += took;
    if (code == 1) ++not_accepted;
    else if (code == 4) ++elsewhere;  // still running under another runner: not a failure, merged when done
    else if (code != 0) ++bad;
    if (!quiet) {
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double eta = busy / done * static_cast<double>(plan.size() - done) / std::max(1, jobs);
      std::printf(
          "[%zu/%zu] %s: %s (%.1f s)  |  %ld not accepted, %ld failed, %ld elsewhere, %zu running  |  %s "
          "elapsed, ETA %s\n",
          done, plan.size(), c.name.c_str(), outcome(code).c_str(), took, not_accepted, bad, elsewhere, running.size(),
          clock_text(elapsed).c_str(), done < plan.size() ? clock_text(eta).c_str() : "0:00");
      std::fflush(stdout);
    }
  }
  if (detail::g_stop) {
    for (const auto& [pid, what] : running) ::kill(pid, SIGTERM);
    for (const auto& [pid, what] : running) ::waitpid(pid, nullptr, 0);
    std::fprintf(stderr, "mcmotion-spt: sweep interrupted: %zu cases stopped, they run again with the next sweep\n",
                 running.size());
  }
  ::sigaction(SIGINT, &old_int, nullptr), ::sigaction(SIGTERM, &old_term, nullptr);
  return detail::g_stop ? -1 : bad;
}

std::string check_slurm(const SlurmOptions& o) {
  const std::string sbatch = find_on_path("sbatch");
  if (sbatch.empty()) throw std::invalid_argument("--slurm: no 'sbatch' on the PATH (is this a Slurm login node?)");
  auto plain = [](const std::string& v, const std::string& what) {
    if (std::any_of(v.begin(), v.end(), [](unsigned char c) { return c <= 0x20 || c >= 0x7f; }))
      throw std::invalid_argument(what + " '" + Config::printable(v) + "' has a blank or a control character");
  };
  plain(o.partition, "--partition"), plain(o.time, "--time"), plain(o.mem, "--mem"), plain(o.job_name, "--job-name");
  if (o.job_name.empty()) throw std::invalid_argument("--job-name is empty");
  if (o.max_parallel < 0) throw std::invalid_argument("--max-parallel must be >= 0");
  for (const auto& e : o.extra) {
    if (e.size() < 2 || e[0] != '-')
      throw std::invalid_argument("--sbatch-arg '" + Config::printable(e) +
                                  "' is not an sbatch option (-x or --name=value)");
    if (std::any_of(e.begin(), e.end(), [](unsigned char c) { return c < 0x20 || c == 0x7f; }))
      throw std::invalid_argument("--sbatch-arg '" + Config::printable(e) + "' has a control character");
  }
  return sbatch;
}

std::string slurm_pattern_literal(const std::string& s) {
  std::string out;
  for (const char c : s) out += c == '%' ? std::string("%%") : std::string(1, c);
  return out;
}

void check_slurm_folder(const std::string& folder) {
  const std::string dir = std::filesystem::absolute(folder).lexically_normal().string();
  if (dir.find('\\') != std::string::npos)
    throw std::invalid_argument("--slurm: the sweep folder '" + Config::printable(dir) +
                                "' has a backslash, which sbatch's --output patterns cannot hold");
  if (std::any_of(dir.begin(), dir.end(), [](unsigned char c) { return c < 0x20 || c == 0x7f; }))
    throw std::invalid_argument("--slurm: the sweep folder '" + Config::printable(dir) + "' has a control character");
}

std::string job_id(const std::string& out) {
  std::string id;
  for (const char c : out) {
    if (c >= '0' && c <= '9') id += c;
    else if (!id.empty()) break;
  }
  return id;
}

std::vector<std::vector<const PlanEntry*>> array_tasks(const std::vector<PlanEntry>& plan) {
  std::vector<std::vector<const PlanEntry*>> tasks;
  std::map<long, std::size_t> task_of;  // case index -> its task
  for (const auto& e : plan) {
    std::size_t t = tasks.size();
    if (e.source_runs) t = task_of.at(e.source);
    else tasks.emplace_back();
    tasks[t].push_back(&e);
    task_of[static_cast<long>(e.index)] = t;
  }
  return tasks;
}

Submitted submit_slurm(const std::string& sbatch, const std::vector<Case>& cases, const std::vector<PlanEntry>& plan,
                       const std::string& folder, int threads, const SlurmOptions& o, bool figures,
                       const std::string& heatmap) {
  const std::string self = self_executable();
  // The tasks run elsewhere, perhaps in another folder: every path in the scripts is absolute.
  const std::string dir = std::filesystem::absolute(folder).lexically_normal().string();
  std::filesystem::create_directories(dir + "/slurm");
  std::filesystem::create_directories(dir + "/logs");
  const auto tasks = array_tasks(plan);
  std::string idx, warm;  // one word per task: its cases (and their sources) joined by ','
  for (const auto& t : tasks) {
    std::string i, w;
    for (const auto* e : t)
      i += (i.empty() ? "" : ",") + std::to_string(e->index), w += (w.empty() ? "" : ",") + warm_from_arg(*e);
    idx += " " + shell_quote(i), warm += " " + shell_quote(w);  // every word from the sweep quoted
  }
  const std::string array_script = dir + "/slurm/sweep_array.sh", merge_script = dir + "/slurm/sweep_merge.sh";
  mcmotion::io::write_file_atomically(
      array_script,
      "#!/bin/bash\n# The sweep's cases, one array task each (with --chain: a chain of cases, in order), written by\n"
      "# mcmotion-spt sweep --slurm (docs/sweeps.md). A failed case does not stop its chain: the next starts\n"
      "# from the guess.\nCASES=(" +
          idx.substr(1) + ")\nWARM=(" + warm.substr(1) +
          ")\ni=${SLURM_ARRAY_TASK_ID:?run by sbatch --array}\nIFS=, read -r -a cases <<< \"${CASES[$i]}\"\n"
          "IFS=, read -r -a warm <<< \"${WARM[$i]}\"\nrc=0\nfor k in \"${!cases[@]}\"; do\n  " +
          shell_quote(self) + " sweep " + shell_quote(dir + "/sweep.json") + " -o " + shell_quote(dir) +
          " --case \"${cases[$k]}\" --warm-from-case \"${warm[$k]}\" --threads " + std::to_string(threads) +
          " || rc=$?\ndone\nexit $rc\n");
  mcmotion::io::write_file_atomically(
      merge_script, "#!/bin/bash\n# The sweep's summary and figures from whatever cases finished.\nexec " +
                        shell_quote(self) + " merge " + shell_quote(dir) + (figures ? "" : " --no-figures") +
                        (heatmap.empty() ? "" : " --heatmap " + shell_quote(heatmap)) + "\n");
  std::vector<std::string> common;
  if (!o.partition.empty()) common.push_back("--partition=" + o.partition);
  if (!o.time.empty()) common.push_back("--time=" + o.time);
  if (!o.mem.empty()) common.push_back("--mem=" + o.mem);
  common.insert(common.end(), o.extra.begin(), o.extra.end());
  std::vector<std::string> array = {sbatch,
                                    "--parsable",
                                    "--job-name=" + o.job_name,
                                    "--array=0-" + std::to_string(tasks.size() - 1) +
                                        (o.max_parallel > 0 ? "%" + std::to_string(o.max_parallel) : ""),
                                    "--cpus-per-task=" + std::to_string(threads),
                                    "--output=" + slurm_pattern_literal(dir) + "/logs/slurm-%A_%a.out"};
  array.insert(array.end(), common.begin(), common.end());
  array.push_back(array_script);
  Submitted s;
  s.tasks = tasks.size();
  auto [out, rc] = run_capture(array);
  s.array_job = job_id(out);
  if (rc != 0 || s.array_job.empty())
    throw std::runtime_error("sbatch did not take the array job (exit " + std::to_string(rc) + ")");
  std::vector<std::string> merge = {sbatch, "--parsable", "--job-name=" + o.job_name + "-merge",
                                    "--dependency=afterany:" + s.array_job,
                                    "--output=" + slurm_pattern_literal(dir) + "/logs/slurm-%j-merge.out"};
  merge.insert(merge.end(), common.begin(), common.end());
  merge.push_back(merge_script);
  auto [mout, mrc] = run_capture(merge);
  s.merge_job = job_id(mout);
  json cases_run = json::array();
  for (const auto& p : plan) cases_run.push_back(cases[p.index].name);
  write_json(dir + "/slurm/jobs.json",
             {{"array_job", s.array_job}, {"merge_job", s.merge_job}, {"submitted", utc_now()}, {"cases", cases_run}});
  if (mrc != 0 || s.merge_job.empty())
    throw std::runtime_error("sbatch took the array job " + s.array_job + " but not the merge job (exit " +
                             std::to_string(mrc) + "): run `mcmotion-spt merge " + dir + "` when it ends");
  return s;
}

void check_heatmap(const Spec& s, const std::string& heatmap) {
  if (heatmap.empty()) return;
  const auto comma = heatmap.find(',');
  const std::string a = heatmap.substr(0, comma), b = comma == std::string::npos ? "" : heatmap.substr(comma + 1);
  for (const auto& k : {a, b})
    if (std::none_of(s.axes.begin(), s.axes.end(), [&](const Axis& x) { return x.key == k; }))
      throw std::invalid_argument("--heatmap '" + Config::printable(heatmap) + "': '" + Config::printable(k) +
                                  "' is not an axis of the sweep (give two axis keys: A,B)");
}

std::string plot_script() {
  const std::filesystem::path exe_dir = std::filesystem::path(self_executable()).parent_path();
  for (const auto& p : {exe_dir / "plot_sweep.py", exe_dir / ".." / "share" / "mcmotion" / "plot_sweep.py"}) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(p, ec)) return p.string();
  }
  return {};
}

json merge(const Spec& s, const std::vector<Case>& cases, const std::string& dir, bool figures,
           const std::string& heatmap, std::vector<std::string>& errors) {
  json summary;
  {
    FileLock lock(dir + "/.merge.lock", true);
    summary = summary_json(s, cases, dir);
    try {
      write_json(dir + "/sweep_summary.json", summary);
      mcmotion::io::write_file_atomically(dir + "/sweep_summary.csv", summary_csv(s, summary));
    } catch (const std::exception& e) {
      errors.push_back(e.what());
    }
    if (figures && errors.empty()) {
      const std::string script = plot_script();
      const std::string python = ::access("/usr/bin/python3", X_OK) == 0 ? "/usr/bin/python3" : find_on_path("python3");
      if (script.empty() || python.empty()) {
        errors.push_back("figures not drawn: " + std::string(script.empty() ? "plot_sweep.py" : "python3") +
                         " not found (merge --no-figures skips them)");
      } else {
        std::vector<std::string> args = {python, script, dir};
        if (!heatmap.empty()) args.insert(args.end(), {"--heatmap", heatmap});
        const auto [out, rc] = run_capture(args);
        std::fputs(out.c_str(), stdout);
        if (rc != 0) errors.push_back("figures not drawn: plot_sweep.py exit " + std::to_string(rc));
      }
    }
  }
  return summary;
}

}  // namespace sweep
}  // namespace mcmotion::spt
