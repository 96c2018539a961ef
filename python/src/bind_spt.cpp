// The sitting-pivot-transfer study of apps/spt: configurations as dicts or files, one scenario or the
// study with a progress callback, results and solutions as dicts of NumPy arrays.
#include <mcmotion/spt/study.hpp>
#include <mcmotion/spt/transfer_study.hpp>
#include <mutex>

#include "common.hpp"

namespace mcmotion::python {

namespace {

/// A str or os.PathLike as a path string.
std::string path_of(const py::handle& p) { return py::str(py::module_::import("os").attr("fspath")(p)); }

py::object json_to_python(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

/// A configuration from a dict (any JSON-like object), a path (str or os.PathLike) or None (the paper's).
spt::Config config_from(const py::object& config) {
  spt::Config c;
  if (config.is_none()) return c;
  if (py::isinstance<py::dict>(config)) {
    std::string text;
    try {
      text = py::module_::import("json").attr("dumps")(config, py::arg("allow_nan") = false).cast<std::string>();
    } catch (py::error_already_set& e) {
      throw std::invalid_argument(std::string("spt config (dict): not JSON: ") + e.what());
    }
    c = spt::config_from_text(text, "spt config (dict)");
    spt::check_config(c, "spt config (dict)");
    return c;
  }
  const std::string path = path_of(config);
  c = spt::load_config(path);
  spt::check_config(c, "spt config '" + path + "'");
  return c;
}

spt::Scenario scenario_of(const spt::Config& c, const std::string& name) {
  for (const auto& s : c.scenarios)
    if (s.name == name) return s;
  throw std::invalid_argument("scenario '" + spt::Config::printable(name) + "' is not in the configuration");
}

/// (n, k, 3) array from an (n, 3k) matrix.
py::array_t<double> blocks_of_three(const Eigen::MatrixXd& m) {
  const py::ssize_t n = m.rows(), k = m.cols() / 3;
  py::array_t<double> a({n, k, py::ssize_t(3)});
  auto r = a.mutable_unchecked<3>();
  for (py::ssize_t i = 0; i < n; ++i)
    for (py::ssize_t j = 0; j < k; ++j)
      for (py::ssize_t c = 0; c < 3; ++c) r(i, j, c) = m(i, 3 * j + c);
  return a;
}

/// The motion of a solution at normalized times s, with the names that label its axes.
py::dict motion_dict(const spt::ScenarioProblem& sp, const Eigen::VectorXd& x, const Eigen::VectorXd& s) {
  spt::SampledMotion sm;
  {
    py::gil_scoped_release release;
    sm = spt::sample_motion(sp, x, s);
  }
  const auto& fd = sp.problem->distribution();
  std::vector<std::string> coords, contacts, points;
  for (int k = 0; k < sp.human.model.nv(); ++k) coords.push_back(sp.human.model.coordinate_name(k));
  for (const auto& c : fd.contacts()) contacts.push_back(c.name);
  for (int i = 0; i < fd.n_points(); ++i) points.push_back(spt::point_name(fd, i));
  py::dict d;
  d["time"] = sm.time;
  d["percent"] = sm.percent;
  d["q"] = sm.q;
  d["v"] = sm.v;
  d["a"] = sm.a;
  d["tau"] = sm.tau;
  d["point_forces"] = blocks_of_three(sm.world_forces);
  d["point_forces_local"] = blocks_of_three(sm.forces);
  d["resultants"] = blocks_of_three(sm.resultants);
  d["isb_moments"] = sm.isb;
  d["isb_moment_names"] = spt::isb_moment_names();
  d["ok"] = py::array(py::cast(sm.ok)).attr("astype")("bool");
  d["coordinate_names"] = coords;
  d["contact_names"] = contacts;
  d["point_names"] = points;
  d["point_contacts"] = point_contacts(fd);
  return d;
}

Eigen::VectorXd uniform_s(int n) {
  if (n < 2 || n > 100000) throw std::invalid_argument("samples must be in [2, 100000]");
  Eigen::VectorXd s(n);
  for (int i = 0; i < n; ++i) s[i] = double(i) / (n - 1);
  return s;
}

/// A solution of one scenario: its problem (built from the configuration) and X, to evaluate at any time.
struct Solution {
  spt::Config config;
  spt::Scenario scenario;
  std::unique_ptr<spt::ScenarioProblem> sp;
  Eigen::VectorXd x;

  Solution(const py::object& cfg, const std::string& name, const py::object& source) : config(config_from(cfg)) {
    scenario = scenario_of(config, name);
    {
      py::gil_scoped_release release;
      sp = spt::build_scenario(config, scenario);
    }
    if (py::isinstance<py::str>(source) || py::hasattr(source, "__fspath__")) {
      x = spt::read_solution(path_of(source), *sp->problem);
    } else {
      const auto a = real_array(source, 1, "solution: x");  // TypeError, never "Unable to cast"
      x = Eigen::Map<const Eigen::VectorXd>(a.data(), static_cast<Eigen::Index>(a.size()));
      if (x.size() != sp->problem->n_variables())
        throw std::invalid_argument("solution: x has " + std::to_string(x.size()) + " variables, the problem " +
                                    std::to_string(sp->problem->n_variables()));
    }
    if (!x.allFinite()) throw std::invalid_argument("solution: x is not finite");
    if (!(sp->problem->duration(x) > 0.0)) throw std::invalid_argument("solution: the duration is not positive");
  }
  double duration() const { return sp->problem->duration(x); }
  py::dict evaluate(const VectorRef& times) const {
    const double T = duration();
    Eigen::VectorXd s(times.size());
    for (Eigen::Index i = 0; i < times.size(); ++i) {
      if (!(times[i] >= 0.0 && times[i] <= T))
        throw std::invalid_argument("solution: time " + std::to_string(times[i]) +
                                    " outside [0, T = " + std::to_string(T) + "] s");
      s[i] = std::min(times[i] / T, 1.0);
    }
    return motion_dict(*sp, x, s);
  }
};

/// Set while this thread runs a study (run): a study started from its own progress callback is refused.
thread_local bool in_study = false;

/// Runs `names` (all when empty) of `cfg`; the Python progress callback and Ctrl-C stop the study.
/// A whole transfer's result as a dict: its summary (with the phases), x, and its motion phase by phase
/// (sample_transfer: `per_phase` + 1 points per phase).
py::dict transfer_dict(const spt::Config& cfg, const spt::Scenario& sc, const spt::EndPostures& ends,
                       const Eigen::VectorXd& lift_x, const spt::TransferResult& r, int per_phase) {
  py::dict d = json_to_python(spt::transfer_result_json(r));
  d["constraint_report"] = r.report;
  d["x"] = r.x;
  const auto tp = spt::transfer_problem(cfg, sc, ends, lift_x);
  if (r.x.size() != tp->problem->n_variables() || !r.x.allFinite()) return d;
  spt::TransferSamples m;
  {
    py::gil_scoped_release release;
    m = spt::sample_transfer(*tp, r.x, per_phase);
  }
  d["time"] = m.time, d["percent"] = m.percent, d["phase"] = m.phase, d["ok"] = m.ok;
  d["q"] = m.q, d["v"] = m.v, d["a"] = m.a, d["tau"] = m.tau;
  d["resultants"] = blocks_of_three(m.resultants);
  d["contact_names"] = m.contacts;
  d["isb_moments"] = m.isb;
  d["isb_moment_names"] = spt::isb_moment_names();
  std::vector<std::string> names;
  for (int j = 0; j < tp->human.model.nv(); ++j) names.push_back(tp->human.model.coordinate_name(j));
  d["coordinate_names"] = names;
  return d;
}

py::list run(const py::object& config, const std::vector<std::string>& names, const py::object& output,
             const py::object& initial, const py::object& progress, int samples, const std::optional<double>& knee,
             bool quiet, bool transfer = false) {
  // A study started from inside a running study's callback (same thread) would wait for itself forever.
  if (in_study)
    throw std::runtime_error(
        "a study is already running in this thread: a study cannot be started from inside another study's "
        "progress callback (run it after that study returns)");
  spt::Config cfg = config_from(config);
  if (knee) {
    if (!std::isfinite(*knee) || std::abs(*knee) > spt::Config::kMaxKneeTorque)
      throw std::invalid_argument("knee_torque must be finite within +-1000 N m");
    for (auto& s : cfg.scenarios)
      if (s.knee_torque) s.knee_torque = *knee;
  }
  std::vector<spt::Scenario> scenarios;
  if (names.empty()) scenarios = cfg.scenarios;
  for (const auto& n : names) scenarios.push_back(scenario_of(cfg, n));
  const Eigen::VectorXd s = uniform_s(samples);
  spt::RunOptions opt;
  opt.quiet = quiet;
  opt.write_files = !output.is_none();
  if (opt.write_files) opt.output = path_of(output);
  if (!initial.is_none()) opt.initial = path_of(initial);

  // A Python exception in the callback (KeyboardInterrupt included) stops the solve and the study, then
  // is raised again here; it never crosses Ipopt.
  std::optional<py::error_already_set> error;
  std::map<std::string, py::dict> motions;
  opt.progress = [&](const std::string& scenario, const nlp::IterationInfo& it) {
    py::gil_scoped_acquire gil;
    if (error) return false;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (progress.is_none()) return true;
      py::dict info;
      info["iteration"] = it.iteration;
      info["cost"] = it.cost;
      info["infeasibility"] = it.infeasibility;
      info["dual_infeasibility"] = it.dual_infeasibility;
      info["seconds"] = it.seconds;
      const py::object r = progress(scenario, info);
      return r.is_none() || static_cast<bool>(py::bool_(r));  // truth of any object; raising if it has none
    } catch (py::error_already_set& e) {
      error = std::move(e);
      return false;
    } catch (const std::exception& e) {  // nothing may cross Ipopt
      PyErr_SetString(PyExc_RuntimeError, e.what());
      error = py::error_already_set();
      return false;
    }
  };
  opt.cancelled = [&] {
    py::gil_scoped_acquire gil;
    return error.has_value();
  };
  opt.on_solution = [&](const spt::Scenario& sc, const spt::ScenarioProblem& sp, const nlp::SolveResult& sr,
                        const spt::ScenarioResult&) {
    py::gil_scoped_acquire gil;
    if (sr.x.size() == sp.problem->n_variables() && sr.x.allFinite()) motions[sc.name] = motion_dict(sp, sr.x, s);
  };
  std::vector<spt::ScenarioResult> results;
  std::vector<spt::TransferResult> transfers;
  std::optional<spt::EndPostures> ends;
  std::vector<std::string> write_errors;
  {
    struct Flag {
      Flag() { in_study = true; }
      ~Flag() { in_study = false; }
    } flag;
    py::gil_scoped_release release;
    // One study at a time per process: Ipopt's MUMPS (sequential, with its MPI stubs) keeps global state.
    // Locked without the GIL, so a waiting thread never blocks the running one's callbacks.
    static std::mutex one_solve_at_a_time;
    const std::lock_guard<std::mutex> lock(one_solve_at_a_time);
    results = raising_os_error([&] { return spt::run_study(cfg, scenarios, opt, &write_errors); });
    if (transfer && !error) {  // the whole transfer, seeded by these lift solutions (beside them on disk)
      spt::RunOptions tr = opt;
      tr.initial.clear();
      tr.on_solution = nullptr;
      if (tr.write_files) tr.output = opt.output + "/transfer";
      std::vector<std::string> transfer_errors;
      transfers = raising_os_error([&] { return spt::run_transfer_study(cfg, scenarios, tr, results, &transfer_errors); });
      write_errors.insert(write_errors.end(), transfer_errors.begin(), transfer_errors.end());
      const auto human = spt::build_human(cfg);
      ends = spt::solve_end_postures(human, spt::build_contacts(human, cfg), cfg);
    }
  }
  if (error) throw std::move(*error);
  py::list out;
  for (const auto& r : results) {
    py::dict d = json_to_python(spt::result_json(r));
    d["constraint_report"] = r.report;
    d["x"] = r.x;
    const auto it = motions.find(r.name);
    if (it != motions.end())
      for (const auto& [k, v] : it->second) d[k] = v;
    if (!write_errors.empty()) d["summary_write_errors"] = write_errors;
    for (const auto& t : transfers)
      if (t.name == r.name)
        d["transfer"] = transfer_dict(cfg, scenario_of(cfg, r.name), *ends, r.success ? r.x : Eigen::VectorXd(), t,
                                      std::max(1, samples / 3));
    out.append(d);
  }
  return out;
}

}  // namespace

void bind_spt(py::module_& m) {
  py::module_ s = submodule(m, "spt", "The sitting-pivot-transfer study of the paper (docs/spt.md)");
  s.def(
      "default_config", [] { return json_to_python(spt::config_to_json(spt::Config{})); },
      "The paper's study configuration as a dict (the keys of apps/spt/spt_paper.json).");
  s.def(
      "load_config", [](const py::object& path) { return json_to_python(spt::config_to_json(config_from(path))); },
      py::arg("path"), "A configuration file read and checked as mcmotion-spt does, as a complete dict.");
  s.def(
      "check_config", [](const py::object& config) { static_cast<void>(config_from(config)); }, py::arg("config"),
      "ValueError naming the key if the configuration (dict or path) is not valid.");
  const char* run_doc =
      "Runs scenarios of a study configuration (a dict, a path, or None for the paper's) as mcmotion-spt does: "
      "end postures once, then each scenario warm-started from the nearest solved knee torque. Returns one dict "
      "per scenario (configured order) with the summary fields of <Sc>_summary.json (status, success, "
      "iterations, cost, duration (s), peak_force_leading_hand / peak_force_trailing_hand (N), ...), the "
      "solution x, and the motion on `samples` evenly spaced times: time (n,) s, percent, q, v, a, tau (n, nv) "
      "in rad, rad/s, rad/s^2, N m; point_forces and point_forces_local (n, n_points, 3) N (environment on "
      "body, world axes / contact frames); resultants (n, n_contacts, 3) N, world; isb_moments (n, 14) N m, "
      "the shoulder and elbow moments in the ISB joint coordinate systems and the shoulder JCS's distance from "
      "its singularity (columns isb_moment_names; flexion, adduction, internal rotation, pronation positive); ok (n,); "
      "and the names of the coordinates, contacts "
      "and points. Nothing is written unless `output` (a folder) is given; `initial` "
      "starts every scenario from a solution file. progress(scenario, info) is called at every Ipopt iteration "
      "(info: iteration, cost, infeasibility, dual_infeasibility, seconds); returning False stops that solve, "
      "an exception (Ctrl-C included) stops the study and is raised. knee_torque overrides every passive-knee "
      "scenario (N m, extension positive). With transfer=True each scenario's whole transfer (pre-lift, lift, "
      "post-lift: the configuration's `phases`) is solved too, seeded by its lift solution, and its dict is under "
      "\"transfer\": the summary of <Sc>_summary.json of the transfer (phases: name, contacts, start, duration, "
      "share, each hand's peak force and its time; seat_off_force, seat_on_force, force_jump, balance_residual), "
      "x, and its motion phase by phase (time, percent, phase, q, v, a, tau, resultants (n, n_contacts, 3) with "
      "contact_names, isb_moments, ok; a switch appears twice); written under output/transfer.";
  s.def(
      "run",
      [](const py::object& config, const std::optional<std::vector<std::string>>& scenarios, const py::object& output,
         const py::object& initial, const py::object& progress, int samples, const std::optional<double>& knee,
         bool quiet, bool transfer) {
        if (scenarios && scenarios->empty()) throw std::invalid_argument("scenarios: empty list");
        return run(config, scenarios.value_or(std::vector<std::string>{}), output, initial, progress, samples, knee,
                   quiet, transfer);
      },
      py::arg("config") = py::none(), py::kw_only(), py::arg("scenarios") = py::none(), py::arg("output") = py::none(),
      py::arg("initial") = py::none(), py::arg("progress") = py::none(), py::arg("samples") = 201,
      py::arg("knee_torque") = py::none(), py::arg("quiet") = true, py::arg("transfer") = false, run_doc);
  s.def(
      "run_scenario",
      [](const py::object& config, const std::string& scenario, const py::object& output, const py::object& initial,
         const py::object& progress, int samples, const std::optional<double>& knee, bool quiet, bool transfer) {
        const py::list all = run(config, {scenario}, output, initial, progress, samples, knee, quiet, transfer);
        return py::object(all[std::size_t{0}]);
      },
      py::arg("config"), py::arg("scenario"), py::kw_only(), py::arg("output") = py::none(),
      py::arg("initial") = py::none(), py::arg("progress") = py::none(), py::arg("samples") = 201,
      py::arg("knee_torque") = py::none(), py::arg("quiet") = true, py::arg("transfer") = false,
      "run(config, scenarios=[scenario], ...)[0]: one scenario's result dict (see run).");

  py::class_<Solution>(s, "Solution",
                       "A scenario's solution (a *_solution.json file or an x array) with its problem, to evaluate "
                       "the motion at any time.")
      .def(py::init<const py::object&, const std::string&, const py::object&>(), py::arg("config"), py::arg("scenario"),
           py::arg("solution"),
           "config: dict, path or None (the paper's); scenario: its name; solution: a file path or the array x.")
      .def_readonly("x", &Solution::x)
      .def_property_readonly("duration", &Solution::duration, "T_f (s)")
      .def_property_readonly(
          "model", [](const Solution& sol) { return sol.sp->human.model; }, "the subject's model")
      .def_property_readonly(
          "beta", [](const Solution& sol) { return sol.sp->problem->beta(sol.x); },
          "repartition weights (per contact and beta control point)")
      .def_property_readonly(
          "control_points", [](const Solution& sol) { return sol.sp->problem->control_points(sol.x); },
          "(nv, n_ctrl) control points of q")
      .def("evaluate", &Solution::evaluate, py::arg("times"),
           "The motion at `times` (s, within [0, T_f]) as a dict of arrays, the keys of run()'s motion.")
      .def(
          "sample", [](const Solution& sol, int n) { return motion_dict(*sol.sp, sol.x, uniform_s(n)); },
          py::arg("samples") = 201, "The motion on `samples` evenly spaced times.");
}

}  // namespace mcmotion::python
