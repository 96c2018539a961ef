// The definitions of <mcmotion/spt/study.hpp> (the SPT study's library; the contracts are in the header).
#include <mcmotion/spt/study.hpp>

namespace mcmotion::spt {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

StartPoint choose_start(const Config& cfg, const Scenario& sc, const RunOptions& opt, ScenarioProblem& sp,
                        const std::map<std::string, Solved>& solved, const std::vector<Scenario>& all,
                        const StartFiles& files) {
  mcmotion::nlp::MotionProblem& p = *sp.problem;
  StartPoint start;
  const Solved* source = nullptr;
  Solved from_file;
  auto file = [&](const std::string& path) -> const SolutionFile& {
    const auto it = files.find(path);
    if (it == files.end()) throw std::logic_error("solution '" + path + "' was not read by check_run");
    return it->second;
  };
  auto take = [&](const SolutionFile& f) {
    start.x = solution_x(f, p);
    const int clipped = bound_start(p, start.x, f.path);
    if (clipped && !opt.quiet)
      std::printf("  %s: %d values of '%s' clipped into their bounds\n", sc.name.c_str(), clipped, f.path.c_str());
    start.from = f.path;
    if (solution_multipliers(f, start.x, from_file.result, from_file.row_keys)) source = &from_file;
  };
  const auto given = opt.initial_for.find(sc.name);
  if (!opt.initial.empty()) {
    take(file(opt.initial));
  } else if (given != opt.initial_for.end()) {
    try {
      take(file(given->second));
    } catch (const std::invalid_argument&) {  // another problem size or bounds: start as without it
      start.x.resize(0), source = nullptr;
    }
  }
  if (start.x.size() == 0 && cfg.warm_start) {
    double best = 1e300;
    for (const auto& other : all) {
      const auto it = solved.find(other.name);
      if (it == solved.end() || it->second.result.x.size() != p.n_variables()) continue;
      // the nearest knee torque of the same injury level (other passive joints: another mechanism)
      const double d = ((sc.knee_torque && other.knee_torque) ? std::abs(*sc.knee_torque - *other.knee_torque)
                                                              : (!sc.knee_torque && !other.knee_torque ? 0.0 : 1e6)) +
                       (sc.passive == other.passive ? 0.0 : 1e3);
      if (d < best) best = d, start.x = it->second.result.x, source = &it->second, start.from = other.name;
    }
  }
  if (start.x.size() == 0) start.x = initial_guess(sp, cfg);
  if (cfg.warm_start_multipliers && source)
    start.warm = mcmotion::nlp::carry_multipliers(source->result, source->row_keys, p.row_keys());
  return start;
}

mcmotion::nlp::SolveResult solve_with_retries(const Config& cfg, const Scenario& sc, const RunOptions& opt,
                                              ScenarioProblem& sp, const StartPoint& start, ScenarioResult& r) {
  mcmotion::nlp::MotionProblem& p = *sp.problem;
  mcmotion::nlp::SolverOptions so = solver_options(cfg);
  const std::string tag = sc.name;
  so.callback = [&](const mcmotion::nlp::IterationInfo& it) {
    if (!opt.quiet && it.iteration % opt.progress_every == 0)
      std::printf("  %s  iter %5d  cost %11.4f  infeasibility %9.2e  dual %9.2e  %7.1f s\n", tag.c_str(), it.iteration,
                  it.cost, it.infeasibility, it.dual_infeasibility, it.seconds);
    std::fflush(stdout);
    return opt.progress ? opt.progress(tag, it) : true;
  };
  auto attempt = [&](const Eigen::VectorXd& x0, ScenarioResult& out, const mcmotion::nlp::SolveResult* with) {
    mcmotion::nlp::SolveResult res = mcmotion::nlp::solve_refined(p, x0, so, refine_options(cfg, p), with);
    out.max_truncation = res.max_truncation;
    out.term_truncation = res.term_truncation;
    out.interval_pieces = p.has_interval_terms() ? static_cast<int>(p.pieces().size()) : 0;
    out.interval_gaps = res.interval_gaps;
    out.iterations += res.iterations;
    out.cost = res.cost;
    out.cost_terms = res.cost_terms;
    out.profile.add(res.profile);
    measure_solution(sp, sc, res.x, out);
    out.success = res.success && out.max_violation <= cfg.acceptable_violation &&
                  out.whole_motion_excess <= cfg.acceptable_violation;
    return res;
  };
  r.warm_start_from = start.from;
  mcmotion::nlp::SolveResult sr = attempt(start.x, r, start.warm ? &*start.warm : nullptr);
  const bool infeasible = sr.status.find("infeasible") != std::string::npos;
  const bool retry = cfg.retry_from_guess == "always" || (cfg.retry_from_guess == "unless_infeasible" && !infeasible);
  if (!r.success && retry && !r.warm_start_from.empty() && opt.initial.empty()) {
    if (!opt.quiet)
      std::printf("  %s: %s from %s; again from the initial guess\n", tag.c_str(), sr.status.c_str(),
                  r.warm_start_from.c_str());
    ScenarioResult again = r;
    again.warm_start_from.clear();
    again.placement_violation = again.friction_violation = again.knee_torque_error = again.peak_leading =
        again.peak_trailing = 0.0;
    mcmotion::nlp::SolveResult sr2 = attempt(initial_guess(sp, cfg), again, nullptr);
    if (again.success || (!sr.success && sr2.success) ||
        (sr.success == sr2.success && again.max_violation < r.max_violation)) {
      r = again;
      sr = sr2;
    } else {
      r.iterations = again.iterations;
    }
  }
  const bool grid_bad = r.max_violation > cfg.acceptable_violation;
  r.status =
      r.success ? sr.status
                : sr.status + (sr.success ? " but" : ";") +
                      (grid_bad || r.whole_motion_excess <= cfg.acceptable_violation
                           ? " fine-grid violation " + std::to_string(r.max_violation) + " (" + r.worst_constraint + ")"
                           : " whole-motion excess " + std::to_string(r.whole_motion_excess) + " (" +
                                 r.whole_motion_worst + ")");
  if (!r.interval_gaps.empty()) r.status += "; interval mode: " + r.interval_gaps;
  return sr;
}

void try_write(std::vector<std::string>& errors, const std::function<void()>& write) {
  try {
    write();
  } catch (const std::exception& e) {
    errors.push_back(e.what());
  }
}

void write_all(const std::vector<std::function<void()>>& writes) {
  std::vector<std::string> errors;
  for (const auto& w : writes) try_write(errors, w);
  if (errors.empty()) return;
  std::string all = errors.front();
  for (std::size_t k = 1; k < errors.size(); ++k) all += "; " + errors[k];
  throw std::runtime_error(all);
}

void write_scenario_files(const std::string& folder, const Scenario& sc, const ScenarioProblem& sp,
                          const mcmotion::nlp::SolveResult& sr, const ScenarioResult& r) {
  const std::string base = folder + "/" + sc.name;
  write_all({[&] { mcmotion::io::write_file_atomically(base + "_trajectory.csv", trajectory_csv(sp, sr.x)); },
             [&] { mcmotion::io::write_file_atomically(base + "_skeleton.csv", skeleton_csv(sp, sr.x)); },
             [&] { write_json(base + "_solution.json", solution_json(sp, sr.x, &sr)); },
             [&] { mcmotion::io::write_file_atomically(base + "_motion.xml", motion_keyframes(sp, sr.x)); },
             [&] {
               nlohmann::json summary = result_json(r);
               summary["constraint_report"] = r.report;
               write_json(base + "_summary.json", summary);
             }});
}

ScenarioResult run_scenario(const Config& cfg, const Scenario& sc, const RunOptions& opt, const EndPostures* ends,
                            std::map<std::string, Solved>& solved, const std::vector<Scenario>& all,
                            const StartFiles& files) {
  ScenarioResult r;
  r.name = sc.name;
  r.knee_torque = sc.knee_torque;
  r.passive = sc.passive;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    auto sp = build_scenario(cfg, sc, ends);
    r.back_shift = sp->ends.back_shift;
    r.constant_torque = split_json(sp->split);
    const StartPoint start = choose_start(cfg, sc, opt, *sp, solved, all, files);
    const mcmotion::nlp::SolveResult sr = solve_with_retries(cfg, sc, opt, *sp, start, r);
    r.solve_time = seconds_since(t0);
    if (r.success)
      solved[sc.name] = Solved{sr, sp->problem->row_keys()};  // only accepted solutions seed the neighbours
    r.x = sr.x;
    r.parameters = parameters_json(*sp->problem, sr.x);
    if (opt.on_solution) opt.on_solution(sc, *sp, sr, r);
    if (opt.write_files) {
      try {
        write_scenario_files(opt.output, sc, *sp, sr, r);
      } catch (const std::exception& e) {  // keep the solve's own status: the failure is the write's
        r.write_error = e.what();
        r.status += "; outputs not written: " + r.write_error;
        r.success = false;
      }
    }
  } catch (const std::exception& e) {
    r.status = std::string("error: ") + e.what();
    r.success = false;
    r.solve_time = seconds_since(t0);
  }
  return r;
}

void print_table(const std::vector<ScenarioResult>& rs) {
  std::printf("\n%-5s %8s %7s %21s %21s %9s %9s %9s %11s %11s %6s %7s  %s\n", "scen", "knee Nm", "T_f s",
              "leading hand N (%BW)", "trailing hand N (%BW)", "c_torque", "c_jerk", "c_time", "max viol", "whole mot.",
              "iter", "time s", "status");
  for (const auto& r : rs) {
    const double bw = r.body_weight > 0 ? r.body_weight : 1.0;
    char knee[16];
    if (r.knee_torque) std::snprintf(knee, sizeof knee, "%.1f", *r.knee_torque);
    else std::snprintf(knee, sizeof knee, "healthy");
    std::printf("%-5s %8s %7.3f %12.1f (%5.1f%%) %12.1f (%5.1f%%) %9.3f %9.3f %9.3f %11.2e %11.2e %6d %7.1f  %s\n",
                r.name.c_str(), knee, r.duration, r.peak_leading, 100 * r.peak_leading / bw, r.peak_trailing,
                100 * r.peak_trailing / bw, cost_torque(r), cost_jerk(r), cost_duration(r), r.max_violation,
                r.whole_motion_excess, r.iterations, r.solve_time, r.status.c_str());
  }
  std::vector<std::pair<std::string, mcmotion::nlp::SolveProfile>> profiles;
  for (const auto& r : rs) profiles.emplace_back(r.name, r.profile);
  print_profiles(profiles);
}

void print_profiles(const std::vector<std::pair<std::string, mcmotion::nlp::SolveProfile>>& profiles) {
  // Where the time went (nlp::SolveProfile), without overlap: solve = our evaluations (f, ∇f, g, Jacobian,
  // Hessian) + Ipopt's KKT work (PDSystemSolverTotal: every factorization and solve, wherever asked for) +
  // Ipopt's other work; then where the KKT solves were asked for (search direction, the adaptive
  // barrier's oracle), the regularized iterations and the problem's size.
  std::printf("\n%-5s %6s %8s %8s %8s %8s %8s %8s %8s %8s %8s %8s %6s %6s %5s %6s %6s %9s %8s\n", "scen", "iter",
              "solve s", "f s", "grad s", "g s", "jac s", "hess s", "KKT s", "other s", "dir s", "mu s", "reg it",
              "fact", "n", "m_eq", "m_ineq", "jac nnz", "hess nnz");
  for (const auto& [name, p] : profiles)
    std::printf("%-5s %6d %8.1f %8.2f %8.2f %8.2f %8.2f %8.1f %8.1f %8.1f %8.1f %8.1f %6d %6lld %5d %6d %6d %9lld %8lld\n",
                name.c_str(), p.iterations, p.total_seconds, p.f.seconds, p.gradient.seconds, p.constraints.seconds,
                p.jacobian.seconds, p.hessian.seconds, p.kkt_seconds(), p.ipopt_other_seconds(),
                p.search_direction_seconds, p.ipopt_timer("UpdateBarrierParameter"), p.regularized_iterations,
                p.factorizations, p.variables, p.equality_rows, p.inequality_rows, p.jacobian_nonzeros, p.hessian_nonzeros);
}

void check_config(const Config& c) {
  c.validate();
  mcmotion::human::HumanModel h;
  try {
    h = build_human(c);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("spt config: subject: ") + e.what());
  }
  try {
    check_injury(h, build_contacts(h, c), c);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("spt config: ") + e.what());
  }
  try {
    mcmotion::nlp::check_solver_options(c.solver);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("spt config: solver: ") + e.what());
  }
}

void check_config(const Config& c, const std::string& source) {
  try {
    check_config(c);
  } catch (const std::invalid_argument& e) {
    static const std::string prefix = "spt config: ";
    std::string m = e.what();
    if (m.rfind(prefix, 0) == 0) m.erase(0, prefix.size());
    throw std::invalid_argument(source + ": " + m);
  }
}

StartFiles check_run(const Config& cfg, const std::vector<Scenario>& scenarios, const RunOptions& opt) {
  check_config(cfg);
  if (scenarios.empty()) throw std::invalid_argument("no scenario to run");
  for (const auto& s : scenarios)
    if (std::none_of(cfg.scenarios.begin(), cfg.scenarios.end(), [&](const Scenario& c) { return c.name == s.name; }))
      throw std::invalid_argument("scenario '" + Config::printable(s.name) + "' is not in the configuration");
  if (opt.write_files) {
    if (opt.output.empty()) throw std::invalid_argument("the output folder name is empty");
    mcmotion::io::check_path(opt.output, "output");
    std::error_code ec;
    if (std::filesystem::exists(opt.output, ec) && !std::filesystem::is_directory(opt.output, ec))
      throw std::invalid_argument("output '" + Config::printable(opt.output) + "' exists and is not a folder");
  }
  if (opt.progress_every < 1) throw std::invalid_argument("--progress-every must be >= 1");
  StartFiles files;
  if (!opt.initial.empty()) files.emplace(opt.initial, read_solution_file(opt.initial));
  for (const auto& [name, file] : opt.initial_for) {
    if (std::none_of(scenarios.begin(), scenarios.end(), [&](const Scenario& s) { return s.name == name; }))
      throw std::invalid_argument("a start is given for scenario '" + Config::printable(name) +
                                  "', which does not run");
    if (!files.count(file)) files.emplace(file, read_solution_file(file));
  }
  if (!opt.initial.empty()) {
    // Every scenario's problem has the same variables; its layout does not depend on the end postures.
    const EndPostures unused{};
    const auto sp = build_scenario(cfg, scenarios.front(), &unused);
    Eigen::VectorXd x = solution_x(files.at(opt.initial), *sp->problem);
    bound_start(*sp->problem, x, opt.initial);
  }
  return files;
}

std::vector<ScenarioResult> run_study(const Config& cfg, const std::vector<Scenario>& scenarios, const RunOptions& opt,
                                      std::vector<std::string>* write_errors) {
  const StartFiles files = check_run(cfg, scenarios, opt);
  std::optional<FileLock> lock;  // one study at a time in a folder: two would mix their files
  if (opt.write_files) {
    std::filesystem::create_directories(opt.output);
    lock.emplace(opt.output + "/.study.lock", false);
    if (!lock->locked())
      throw std::invalid_argument("output '" + Config::printable(opt.output) +
                                  "': another study is writing into this folder (it holds .study.lock)");
    write_json(opt.output + "/config_used.json", config_to_json(cfg));
    // The subject, for other tools: URDF, MJCF with the scene (MuJoCo), what the viewer draws.
    const auto human = build_human(cfg);
    const mcmotion::ForceDistribution fd(human.model, build_contacts(human, cfg));
    mcmotion::urdf::save(human.model, opt.output + "/model.urdf");
    mcmotion::io::write_file_atomically(opt.output + "/model.xml", scene_mjcf(human, fd, cfg));
    write_json(opt.output + "/viewer_scene.json", viewer_scene_json(human, fd, cfg));
  }
  const auto t0 = std::chrono::steady_clock::now();
  // The end postures of the initial guess do not depend on the scenario: solved once.
  std::optional<EndPostures> ends;
  std::string ends_error;
  try {
    const auto human = build_human(cfg);
    ends = solve_end_postures(human, build_contacts(human, cfg), cfg);
    if (!opt.quiet) std::printf("initial guess: back %.3f m behind the configured seat points\n", ends->back_shift);
  } catch (const std::exception& e) {
    ends_error = e.what();
  }
  // Solve order, a continuation: the healthy case first (from the initial guess), then the passive-knee
  // cases by decreasing knee torque, each warm-started from its solved neighbour (a healthy subject's
  // knees extend at roughly 40-50 N.m here, so the strongest FES case is the nearest). Reported in the
  // configured order.
  std::vector<Scenario> order = scenarios;
  if (cfg.warm_start)
    std::stable_sort(order.begin(), order.end(), [](const Scenario& a, const Scenario& b) {
      if (!a.knee_torque || !b.knee_torque) return !a.knee_torque && b.knee_torque;
      return *a.knee_torque > *b.knee_torque;
    });
  std::map<std::string, ScenarioResult> by_name;
  std::map<std::string, Solved> solved;
  for (const auto& sc : order) {
    if (!opt.quiet) {
      if (sc.knee_torque) std::printf("%s (knees passive at %g N.m)\n", sc.name.c_str(), *sc.knee_torque);
      else std::printf("%s (healthy)\n", sc.name.c_str());
      std::fflush(stdout);
    }
    ScenarioResult r;
    if (opt.cancelled && opt.cancelled()) {
      r.name = sc.name, r.knee_torque = sc.knee_torque, r.status = "cancelled";
    } else if (!ends) {
      r.name = sc.name, r.knee_torque = sc.knee_torque, r.status = "error: " + ends_error;
    } else {
      r = run_scenario(cfg, sc, opt, &*ends, solved, scenarios, files);
    }
    if (!opt.quiet)
      std::printf("  -> %s, %d iterations, %.1f s, peak hand forces %.1f / %.1f N\n", r.status.c_str(), r.iterations,
                  r.solve_time, r.peak_leading, r.peak_trailing);
    by_name[sc.name] = r;
  }
  std::vector<ScenarioResult> results;
  for (const auto& sc : scenarios) results.push_back(by_name[sc.name]);
  nlohmann::json study = {
      {"scenarios", nlohmann::json::array()}, {"total_time", seconds_since(t0)}, {"config", config_to_json(cfg)}};
  for (const auto& r : results) study["scenarios"].push_back(result_json(r));
  std::vector<std::string> errors;
  if (opt.write_files) {
    try_write(errors, [&] { write_json(opt.output + "/study_summary.json", study); });
    try_write(errors,
              [&] { mcmotion::io::write_file_atomically(opt.output + "/study_summary.csv", study_csv(results)); });
  }
  if (write_errors) *write_errors = errors;
  else if (!errors.empty()) throw std::runtime_error(errors.front());
  return results;
}

}  // namespace mcmotion::spt
