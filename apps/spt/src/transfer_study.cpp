// The definitions of <mcmotion/spt/transfer_study.hpp> (the SPT study's library; the contracts are in the header).
#include <mcmotion/spt/transfer_study.hpp>

#include <cstring>

namespace mcmotion::spt {
namespace {

// The configuration's name of a transfer contact (a seat patch stands for its seat).
std::string group_name(const std::string& contact) {
  const std::string seat = seat_of_contact(contact);
  return seat.empty() ? contact : seat;
}

int index_of(const std::vector<std::string>& v, const std::string& n) {
  const auto it = std::find(v.begin(), v.end(), n);
  return it == v.end() ? -1 : static_cast<int>(it - v.begin());
}

// The centre of mass of phase k at s.
Eigen::Vector3d com_at(const mcmotion::Model& m, mcmotion::Data& d, const mcmotion::SplineTrajectory& tr, double s) {
  Eigen::MatrixXd out(m.nv(), 1);
  tr.evaluate_normalized(std::clamp(s, 0.0, 1.0), 0, out);
  const Eigen::VectorXd q = out.col(0);
  mcmotion::center_of_mass(m, d, q);
  return d.com;
}

// d²c/dt² of the centre of mass of a phase at s by finite differences in time (step h s): central inside,
// the second-order one-sided formula (2c0 − 5c1 + 4c2 − c3)/h² at the ends.
Eigen::Vector3d com_acceleration(const mcmotion::Model& m, mcmotion::Data& d, const mcmotion::SplineTrajectory& tr,
                                 double s, double T, double h) {
  const double ds = h / T;
  if (s - ds >= 0.0 && s + ds <= 1.0)
    return (com_at(m, d, tr, s + ds) - 2.0 * com_at(m, d, tr, s) + com_at(m, d, tr, s - ds)) / (h * h);
  const double dir = s - ds < 0.0 ? 1.0 : -1.0;
  return (2.0 * com_at(m, d, tr, s) - 5.0 * com_at(m, d, tr, s + dir * ds) + 4.0 * com_at(m, d, tr, s + 2 * dir * ds) -
          com_at(m, d, tr, s + 3 * dir * ds)) /
         (h * h);
}

}  // namespace

std::vector<mcmotion::Contact> transfer_contacts(const TransferProblem& tp) {
  std::vector<mcmotion::Contact> out;
  for (const auto& cs : tp.contacts)
    for (const auto& c : cs)
      if (std::none_of(out.begin(), out.end(), [&](const mcmotion::Contact& o) { return o.name == c.name; }))
        out.push_back(c);
  return out;
}

TransferSamples sample_transfer(const TransferProblem& tp, const Eigen::VectorXd& x, int per_phase) {
  const mcmotion::nlp::MotionProblem& p = *tp.problem;
  TransferSamples out;
  const mcmotion::ForceDistribution all(tp.human.model, transfer_contacts(tp));
  for (const auto& c : all.contacts()) out.contacts.push_back(c.name);
  for (int i = 0; i < all.n_points(); ++i) out.points.push_back(point_name(all, i));
  const int K = p.n_phases(), n = K * (per_phase + 1), nv = tp.human.model.nv(),
            nc = static_cast<int>(out.contacts.size());
  out.time.resize(n), out.percent.resize(n), out.phase.resize(n), out.ok.setZero(n);
  for (auto* M : {&out.q, &out.v, &out.a, &out.tau}) M->setConstant(n, nv, NAN);
  out.resultants.setZero(n, 3 * nc);
  out.point_forces.setZero(n, 3 * all.n_points());
  out.isb.setConstant(n, static_cast<int>(isb_moment_names().size()), NAN);
  mcmotion::Data d(tp.human.model);
  const mcmotion::nlp::TimeMap tm = p.time_map(x);
  int row = 0;
  for (int k = 0; k < K; ++k) {
    const mcmotion::nlp::Phase& ph = p.phase(k);
    const Eigen::VectorXd xk = p.phase_point(x, k);  // with the parameters (the epigraph's rows)
    const auto& fd = ph.distribution();
    for (int i = 0; i <= per_phase; ++i, ++row) {
      const double s = double(i) / per_phase;
      const mcmotion::nlp::PointValues v = ph.evaluate_at(xk, s);
      out.time[row] = tm.time(k, s);
      out.percent[row] = 100.0 * out.time[row] / tm.duration();
      out.phase[row] = k;
      out.q.row(row) = v.q.transpose(), out.v.row(row) = v.v.transpose(), out.a.row(row) = v.a.transpose();
      out.ok[row] = v.ok;
      if (!v.ok) {
        out.resultants.row(row).setConstant(NAN);
        out.point_forces.row(row).setConstant(NAN);
        continue;
      }
      out.tau.row(row) = v.tau.transpose();
      for (int c = 0; c < fd.n_contacts(); ++c) {
        const int u = index_of(out.contacts, fd.contacts()[c].name);
        out.resultants.block<1, 3>(row, 3 * u) = fd.resultant(v.world_forces, c).transpose();
        const int first = fd.contact_first_point(c), n_points = static_cast<int>(fd.contacts()[c].points.size());
        for (int j = 0; j < n_points; ++j)
          out.point_forces.block<1, 3>(row, 3 * (all.contact_first_point(u) + j)) =
              v.world_forces[static_cast<std::size_t>(first + j)].transpose();
      }
      out.isb.row(row) = isb_moments_at(tp.human, d, fd, v);
    }
  }
  return out;
}

std::string transfer_skeleton_csv(const TransferProblem& tp, const Eigen::VectorXd& x, int n) {
  const mcmotion::nlp::MotionProblem& p = *tp.problem;
  const mcmotion::nlp::TimeMap tm = p.time_map(x);
  std::vector<mcmotion::SplineTrajectory> trs;
  for (int k = 0; k < p.n_phases(); ++k) trs.push_back(p.phase(k).trajectory(p.phase_variables(x, k)));
  const mcmotion::ForceDistribution all(tp.human.model, transfer_contacts(tp));
  Eigen::MatrixXd out(tp.human.model.nv(), 1);
  const double T = tm.duration();
  return skeleton_table(
      tp.human.model, all, T, n,
      [&](double s) {
        const mcmotion::nlp::TimeMap::Location l = tm.locate(s * T);
        trs[static_cast<std::size_t>(l.phase)].evaluate_normalized(std::clamp(l.s, 0.0, 1.0), 0, out);
        return Eigen::VectorXd(out.col(0));
      },
      [&](double s) { return tm.locate(s * T).phase; });
}

void measure_transfer(TransferProblem& tp, const Scenario& sc, const Eigen::VectorXd& x, TransferResult& r) {
  static_cast<void>(sc);
  mcmotion::nlp::MotionProblem& p = *tp.problem;
  const mcmotion::Model& m = tp.human.model;
  const int per_phase = 100;
  const TransferSamples S = sample_transfer(tp, x, per_phase);
  const mcmotion::nlp::TimeMap tm = p.time_map(x);
  r.body_weight = m.weight();
  r.duration = tm.duration();
  const int lh = index_of(S.contacts, "left_hand"), rh = index_of(S.contacts, "right_hand");
  auto norm_at = [&](int row, int c) { return c < 0 ? 0.0 : S.resultants.block<1, 3>(row, 3 * c).norm(); };
  r.phases.clear();
  r.peak_leading = r.peak_trailing = 0.0;
  for (int k = 0; k < p.n_phases(); ++k) {
    PhaseOutcome o;
    o.name = tp.phase_names[k];
    for (const auto& c : tp.contacts[k])
      if (index_of(o.contacts, group_name(c.name)) < 0) o.contacts.push_back(group_name(c.name));
    o.start = tm.start(k), o.duration = tm.phase_duration(k), o.share = o.duration / r.duration;
    for (int row = k * (per_phase + 1); row < (k + 1) * (per_phase + 1); ++row) {
      if (!S.ok[row]) continue;
      if (norm_at(row, lh) > o.peak_leading) o.peak_leading = norm_at(row, lh), o.peak_leading_time = S.time[row];
      if (norm_at(row, rh) > o.peak_trailing) o.peak_trailing = norm_at(row, rh), o.peak_trailing_time = S.time[row];
    }
    r.peak_leading = std::max(r.peak_leading, o.peak_leading);
    r.peak_trailing = std::max(r.peak_trailing, o.peak_trailing);
    r.phases.push_back(o);
  }
  // The switches: released and landing contacts' forces, and the jumps of the others'.
  r.seat_off_force = r.seat_on_force = r.force_jump = 0.0;
  r.force_jump_contact.clear();
  for (int k = 0; k + 1 < p.n_phases(); ++k) {
    const int end = (k + 1) * (per_phase + 1) - 1, begin = end + 1;
    auto in = [&](int phase, const std::string& n) {
      const auto& cs = tp.contacts[phase];
      return std::any_of(cs.begin(), cs.end(), [&](const mcmotion::Contact& c) { return c.name == n; });
    };
    for (int c = 0; c < static_cast<int>(S.contacts.size()); ++c) {
      const std::string& n = S.contacts[c];
      if (in(k, n) && in(k + 1, n)) {
        const double jump = (S.resultants.block<1, 3>(end, 3 * c) - S.resultants.block<1, 3>(begin, 3 * c)).norm();
        if (!(jump <= r.force_jump)) r.force_jump = jump, r.force_jump_contact = n + " at switch " + std::to_string(k);
      } else if (in(k, n) && is_seat_contact(n)) {
        r.seat_off_force = std::max(r.seat_off_force, norm_at(end, c));
      } else if (in(k + 1, n) && is_seat_contact(n)) {
        r.seat_on_force = std::max(r.seat_on_force, norm_at(begin, c));
      }
    }
  }
  // Whole-body balance, independently of the distribution: Σ F + M g = M a_com.
  mcmotion::Data d(m);
  const double M = m.total_mass();
  r.balance_residual = 0.0;
  for (int k = 0; k < p.n_phases(); ++k) {
    const Eigen::VectorXd xk = p.phase_variables(x, k);
    const mcmotion::SplineTrajectory tr = p.phase(k).trajectory(xk);
    for (int i = 0; i <= per_phase; ++i) {
      const int row = k * (per_phase + 1) + i;
      if (!S.ok[row]) continue;
      Eigen::Vector3d F = Eigen::Vector3d::Zero();
      for (int c = 0; c < static_cast<int>(S.contacts.size()); ++c) F += S.resultants.block<1, 3>(row, 3 * c).transpose();
      const Eigen::Vector3d a = com_acceleration(m, d, tr, double(i) / per_phase, tm.phase_duration(k), 1e-3);
      r.balance_residual = std::max(r.balance_residual, (F + M * m.gravity().linear - M * a).norm());
    }
  }
  const mcmotion::nlp::ConstraintReport rep = mcmotion::nlp::check_constraints(p, x);
  r.max_violation = rep.max_violation;
  r.worst_constraint = rep.worst_term;
  r.report = rep.summary();
  const mcmotion::nlp::Certificate cert = mcmotion::nlp::certify_constraints(p, x);
  r.whole_motion_excess = cert.max_excess;
  r.whole_motion_worst = cert.worst;
}

nlohmann::json transfer_result_json(const TransferResult& r) {
  nlohmann::json phases = nlohmann::json::array();
  const double bw = r.body_weight > 0 ? r.body_weight : 1.0;
  for (const auto& o : r.phases)
    phases.push_back({{"name", o.name},
                      {"contacts", o.contacts},
                      {"start", o.start},
                      {"duration", o.duration},
                      {"share", o.share},
                      {"peak_force_leading_hand", o.peak_leading},
                      {"peak_force_leading_hand_percent_bw", 100 * o.peak_leading / bw},
                      {"peak_force_leading_hand_time", o.peak_leading_time},
                      {"peak_force_trailing_hand", o.peak_trailing},
                      {"peak_force_trailing_hand_percent_bw", 100 * o.peak_trailing / bw},
                      {"peak_force_trailing_hand_time", o.peak_trailing_time}});
  nlohmann::json costs = nlohmann::json::object();
  for (const auto& [n, v] : r.cost_terms) costs[n] = v;
  return {{"name", r.name},
          {"knee_torque", optional_json(r.knee_torque)},
          {"passive", r.passive},
          {"constant_torque", r.constant_torque},
          {"parameters", r.parameters},
          {"status", r.status},
          {"success", r.success},
          {"duration", r.duration},
          {"phases", phases},
          {"seat_off_force", r.seat_off_force},
          {"seat_on_force", r.seat_on_force},
          {"force_jump", r.force_jump},
          {"force_jump_contact", r.force_jump_contact},
          {"balance_residual", r.balance_residual},
          {"peak_force_leading_hand", r.peak_leading},
          {"peak_force_trailing_hand", r.peak_trailing},
          {"peak_force_leading_hand_percent_bw", 100 * r.peak_leading / bw},
          {"peak_force_trailing_hand_percent_bw", 100 * r.peak_trailing / bw},
          {"body_weight", r.body_weight},
          {"cost", r.cost},
          {"cost_terms", costs},
          {"max_violation", r.max_violation},
          {"worst_constraint", r.worst_constraint},
          {"whole_motion_excess", r.whole_motion_excess},
          {"whole_motion_worst", r.whole_motion_worst},
          {"seats_from", r.seats_from},
          {"iterations", r.iterations},
          {"solve_time", r.solve_time},
          {"profile", profile_json(r.profile)}};
}

std::string transfer_trajectory_csv(const TransferProblem& tp, const Eigen::VectorXd& x, int per_phase) {
  const TransferSamples S = sample_transfer(tp, x, per_phase);
  const mcmotion::Model& m = tp.human.model;
  std::ostringstream os;
  os << std::setprecision(10) << "time,percent,phase";
  for (const char* pre : {"q_", "v_", "a_", "tau_"})
    for (int j = 0; j < m.nv(); ++j) os << ',' << pre << m.coordinate_name(j);
  for (const auto& p : S.points) os << ",F_" << p << "_world_x,F_" << p << "_world_y,F_" << p << "_world_z";
  for (const auto& c : S.contacts) os << ",F_" << c << "_x,F_" << c << "_y,F_" << c << "_z,F_" << c << "_resultant";
  for (const auto& n : isb_moment_names()) os << ",isb_" << n;
  os << ",ok\n";
  for (int i = 0; i < S.time.size(); ++i) {
    os << S.time[i] << ',' << S.percent[i] << ',' << S.phase[i];
    for (const Eigen::MatrixXd* M : {&S.q, &S.v, &S.a, &S.tau})
      for (int j = 0; j < m.nv(); ++j) os << ',' << (*M)(i, j);
    for (int j = 0; j < S.point_forces.cols(); ++j) os << ',' << S.point_forces(i, j);
    for (int c = 0; c < static_cast<int>(S.contacts.size()); ++c)
      os << ',' << S.resultants(i, 3 * c) << ',' << S.resultants(i, 3 * c + 1) << ',' << S.resultants(i, 3 * c + 2)
         << ',' << S.resultants.block<1, 3>(i, 3 * c).norm();
    for (int j = 0; j < S.isb.cols(); ++j) os << ',' << S.isb(i, j);
    os << ',' << S.ok[i] << '\n';
  }
  return os.str();
}

nlohmann::json transfer_solution_json(const TransferProblem& tp, const Eigen::VectorXd& x) {
  const mcmotion::nlp::MotionProblem& p = *tp.problem;
  nlohmann::json phases = nlohmann::json::array();
  for (int k = 0; k < p.n_phases(); ++k) {
    const auto& ph = p.phase(k);
    const Eigen::VectorXd xk = p.phase_variables(x, k);
    const Eigen::MatrixXd P = ph.control_points(xk);
    nlohmann::json cps = nlohmann::json::array(), contacts = nlohmann::json::array();
    for (int j = 0; j < P.rows(); ++j) {
      std::vector<double> row(P.cols());
      for (int i = 0; i < P.cols(); ++i) row[i] = P(j, i);
      cps.push_back(row);
    }
    for (const auto& c : tp.contacts[k]) contacts.push_back(c.name);
    const Eigen::VectorXd beta = ph.beta(xk);
    phases.push_back({{"name", tp.phase_names[k]},
                      {"first_column", p.phase_column(k)},
                      {"n_variables", ph.n_variables()},
                      {"duration", ph.duration(xk)},
                      {"contacts", contacts},
                      {"beta", std::vector<double>(beta.data(), beta.data() + beta.size())},
                      {"control_points", cps}});
  }
  std::vector<std::string> coords;
  for (int j = 0; j < tp.human.model.nv(); ++j) coords.push_back(tp.human.model.coordinate_name(j));
  return {{"problem", "whole transfer"},
          {"x", std::vector<double>(x.data(), x.data() + x.size())},
          {"coordinates", coords},
          {"phases", phases}};
}

std::unique_ptr<TransferProblem> transfer_problem(const Config& cfg, const Scenario& sc, const EndPostures& ends,
                                                  const Eigen::VectorXd& lift_x,
                                                  std::unique_ptr<ScenarioProblem>* lift) {
  std::unique_ptr<ScenarioProblem> l = build_scenario(cfg, sc, &ends);
  const bool seeded = lift_x.size() == l->problem->n_variables();
  auto tp = build_transfer(cfg, sc, seeded ? seats_from_lift(*l, lift_x) : seats_from_guess(cfg, ends));
  if (lift) *lift = std::move(l);
  return tp;
}

TransferResult run_transfer(const Config& cfg, const Scenario& sc, const RunOptions& opt, const EndPostures& ends,
                            const Eigen::VectorXd& lift_x) {
  TransferResult r;
  r.name = sc.name;
  r.knee_torque = sc.knee_torque;
  r.passive = sc.passive;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    std::unique_ptr<ScenarioProblem> lift;
    auto tp = transfer_problem(cfg, sc, ends, lift_x, &lift);
    for (const auto& split : tp->splits) r.constant_torque.push_back(split_json(split));
    const bool seeded = lift_x.size() == lift->problem->n_variables();
    r.seats_from = tp->seats.from;
    mcmotion::nlp::MotionProblem& p = *tp->problem;
    mcmotion::nlp::SolverOptions so = cfg.solver;
    const std::string tag = sc.name + " transfer";
    so.callback = [&](const mcmotion::nlp::IterationInfo& it) {
      if (!opt.quiet && it.iteration % opt.progress_every == 0)
        std::printf("  %s  iter %5d  cost %11.4f  infeasibility %9.2e  dual %9.2e  %7.1f s\n", tag.c_str(),
                    it.iteration, it.cost, it.infeasibility, it.dual_infeasibility, it.seconds);
      std::fflush(stdout);
      return opt.progress ? opt.progress(tag, it) : true;
    };
    auto attempt = [&](const Eigen::VectorXd& x0, const mcmotion::nlp::SolveResult* with) {
      const mcmotion::nlp::SolveResult res = mcmotion::nlp::solve_refined(p, x0, so, refine_options(cfg, p), with);
      r.iterations += res.iterations;
      r.cost = res.cost;
      r.cost_terms = res.cost_terms;
      r.profile.add(res.profile);
      r.x = res.x;
      r.parameters = parameters_json(p, res.x);
      measure_transfer(*tp, sc, res.x, r);
      r.success = res.success && r.max_violation <= cfg.acceptable_violation &&
                  r.whole_motion_excess <= cfg.acceptable_violation;
      r.status = r.success ? res.status
                           : res.status + (res.success ? " but" : ";") + " fine-grid violation " +
                                 std::to_string(r.max_violation) + " (" + r.worst_constraint +
                                 "), whole-motion excess " + std::to_string(r.whole_motion_excess) + " (" +
                                 r.whole_motion_worst + ")";
      return res;
    };
    auto seed = [&] {
      mcmotion::nlp::SolveResult lift_solution;
      lift_solution.x = lift_x;
      return transfer_guess(*tp, cfg, *lift, seeded ? &lift_solution : nullptr).x;
    };
    const mcmotion::nlp::SolveResult res = attempt(seed(), nullptr);
    r.solve_time = seconds_since(t0);
    if (opt.write_files) {
      const std::string base = opt.output + "/" + sc.name;
      try {
        write_all({[&] {
                     mcmotion::io::write_file_atomically(base + "_trajectory.csv", transfer_trajectory_csv(*tp, res.x));
                   },
                   [&] {
                     mcmotion::io::write_file_atomically(base + "_skeleton.csv", transfer_skeleton_csv(*tp, res.x));
                   },
                   [&] { write_json(base + "_solution.json", transfer_solution_json(*tp, res.x)); },
                   [&] {
                     const int n = 150;
                     const mcmotion::nlp::TimeMap tm = p.time_map(res.x);
                     Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(n + 1, 0.0, tm.duration());
                     Eigen::MatrixXd Q(n + 1, tp->human.model.nv()), V(n + 1, tp->human.model.nv());
                     for (int i = 0; i <= n; ++i) {
                       const mcmotion::nlp::PointValues v = p.evaluate_at_time(res.x, t[i]);
                       Q.row(i) = v.q.transpose(), V.row(i) = v.v.transpose();
                     }
                     mcmotion::io::write_file_atomically(base + "_motion.xml",
                                                         mcmotion::mjcf::keyframes_to_string("model.xml", t, Q, &V));
                   },
                   [&] {
                     nlohmann::json summary = transfer_result_json(r);
                     summary["constraint_report"] = r.report;
                     write_json(base + "_summary.json", summary);
                   }});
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

void print_transfer_table(const std::vector<TransferResult>& rs) {
  std::printf("\nwhole transfer (pre-lift, lift, post-lift)\n%-5s %8s %7s %19s %21s %21s %8s %8s %8s %9s %9s %6s %7s  %s\n",
              "scen", "knee Nm", "T s", "phases s", "leading hand N (%BW)", "trailing hand N (%BW)", "seat-off",
              "seat-on", "jump N", "cost", "max viol", "iter", "time s", "status");
  for (const auto& r : rs) {
    const double bw = r.body_weight > 0 ? r.body_weight : 1.0;
    char knee[16], phases[64] = "";
    if (r.knee_torque) std::snprintf(knee, sizeof knee, "%.1f", *r.knee_torque);
    else std::snprintf(knee, sizeof knee, "healthy");
    for (std::size_t k = 0; k < r.phases.size(); ++k)
      std::snprintf(phases + std::strlen(phases), sizeof phases - std::strlen(phases), "%s%.3f", k ? "/" : "",
                    r.phases[k].duration);
    std::printf("%-5s %8s %7.3f %19s %12.1f (%5.1f%%) %12.1f (%5.1f%%) %8.2f %8.2f %8.2f %9.3f %9.2e %6d %7.1f  %s\n",
                r.name.c_str(), knee, r.duration, phases, r.peak_leading, 100 * r.peak_leading / bw, r.peak_trailing,
                100 * r.peak_trailing / bw, r.seat_off_force, r.seat_on_force, r.force_jump, r.cost, r.max_violation,
                r.iterations, r.solve_time, r.status.c_str());
  }
  std::vector<std::pair<std::string, mcmotion::nlp::SolveProfile>> profiles;
  for (const auto& r : rs) profiles.emplace_back(r.name, r.profile);
  print_profiles(profiles);
}

namespace {
std::string transfer_csv(const std::vector<TransferResult>& rs) {
  std::ostringstream os;
  os << std::setprecision(8)
     << "name,knee_torque,duration,pre_lift_duration,lift_duration,post_lift_duration,peak_force_leading_hand,"
        "peak_force_trailing_hand,seat_off_force,seat_on_force,force_jump,balance_residual,cost,status,max_violation,"
        "whole_motion_excess,iterations,solve_time\n";
  for (const auto& r : rs) {
    os << csv_quoted(r.name) << ',' << (r.knee_torque ? std::to_string(*r.knee_torque) : "") << ',' << r.duration;
    for (std::size_t k = 0; k < 3; ++k) os << ',' << (k < r.phases.size() ? r.phases[k].duration : 0.0);
    os << ',' << r.peak_leading << ',' << r.peak_trailing << ',' << r.seat_off_force << ',' << r.seat_on_force << ','
       << r.force_jump << ',' << r.balance_residual << ',' << r.cost << ',' << csv_quoted(r.status) << ','
       << r.max_violation << ',' << r.whole_motion_excess << ',' << r.iterations << ',' << r.solve_time << '\n';
  }
  return os.str();
}
}  // namespace

std::vector<TransferResult> run_transfer_study(const Config& cfg, const std::vector<Scenario>& scenarios,
                                               const RunOptions& opt, const std::vector<ScenarioResult>& lift,
                                               std::vector<std::string>* write_errors) {
  check_run(cfg, scenarios, opt);
  std::optional<FileLock> lock;
  const auto human = build_human(cfg);
  const EndPostures ends = solve_end_postures(human, build_contacts(human, cfg), cfg);
  if (opt.write_files) {
    std::filesystem::create_directories(opt.output);
    lock.emplace(opt.output + "/.study.lock", false);
    if (!lock->locked())
      throw std::invalid_argument("output '" + Config::printable(opt.output) +
                                  "': another study is writing into this folder (it holds .study.lock)");
    write_json(opt.output + "/config_used.json", config_to_json(cfg));
    std::vector<mcmotion::Contact> all = build_contacts(human, cfg);
    for (const auto& [seat, q] : {std::pair<const char*, const Eigen::VectorXd*>{"initial_seat", &ends.start},
                                  {"final_seat", &ends.end}}) {
      const auto s = seat_contacts(human, cfg, seat, *q);
      all.insert(all.end(), s.begin(), s.end());
    }
    const mcmotion::ForceDistribution fd(human.model, all);
    mcmotion::urdf::save(human.model, opt.output + "/model.urdf");
    mcmotion::io::write_file_atomically(opt.output + "/model.xml", scene_mjcf(human, fd, cfg));
    write_json(opt.output + "/viewer_scene.json", viewer_scene_json(human, fd, cfg));
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<Scenario> order = scenarios;
  std::stable_sort(order.begin(), order.end(), [](const Scenario& a, const Scenario& b) {
    if (!a.knee_torque || !b.knee_torque) return !a.knee_torque && b.knee_torque;
    return *a.knee_torque > *b.knee_torque;
  });
  std::map<std::string, TransferResult> by_name;
  for (const auto& sc : order) {
    if (!opt.quiet) std::printf("%s, whole transfer\n", sc.name.c_str()), std::fflush(stdout);
    TransferResult r;
    if (opt.cancelled && opt.cancelled()) {
      r.name = sc.name, r.knee_torque = sc.knee_torque, r.status = "cancelled";
    } else {
      Eigen::VectorXd lift_x;
      for (const auto& l : lift)
        if (l.name == sc.name && l.success) lift_x = l.x;
      // Each scenario from its own lift solution: the neighbouring transfer (nearest knee torque, with its
      // multipliers, as the lift study continues) was no better a start, since its seats and fixed seated
      // postures are another lift's (measured in session 5: Sc7 from Sc1 69 iterations against 73 from its
      // seed; Sc6 from Sc7 started at cost 162 against 90 from its seed).
      r = run_transfer(cfg, sc, opt, ends, lift_x);
    }
    if (!opt.quiet)
      std::printf("  -> %s, %d iterations, %.1f s, seat-off %.2f N, seat-on %.2f N\n", r.status.c_str(), r.iterations,
                  r.solve_time, r.seat_off_force, r.seat_on_force);
    by_name[sc.name] = r;
  }
  std::vector<TransferResult> results;
  for (const auto& sc : scenarios) results.push_back(by_name[sc.name]);
  nlohmann::json study = {{"scenarios", nlohmann::json::array()}, {"total_time", seconds_since(t0)}};
  for (const auto& r : results) study["scenarios"].push_back(transfer_result_json(r));
  std::vector<std::string> errors;
  if (opt.write_files) {
    try_write(errors, [&] { write_json(opt.output + "/transfer_summary.json", study); });
    try_write(errors,
              [&] { mcmotion::io::write_file_atomically(opt.output + "/transfer_summary.csv", transfer_csv(results)); });
  }
  if (write_errors) *write_errors = errors;
  else if (!errors.empty()) throw std::runtime_error(errors.front());
  return results;
}

}  // namespace mcmotion::spt
