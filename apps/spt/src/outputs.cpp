// The definitions of <mcmotion/spt/outputs.hpp> (the SPT study's library; the contracts are in the header).
#include <mcmotion/spt/outputs.hpp>

#include <mcmotion/contact/external_forces.hpp>
#include <mcmotion/human/isb_moments.hpp>

namespace mcmotion::spt {

nlohmann::json optional_json(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json profile_json(const mcmotion::nlp::SolveProfile& p) {
  const auto cb = [](const mcmotion::nlp::CallbackTime& t) {
    return nlohmann::json{{"calls", t.calls}, {"seconds", t.seconds}};
  };
  return {{"variables", p.variables},
          {"equality_rows", p.equality_rows},
          {"inequality_rows", p.inequality_rows},
          {"rows_per_term", p.rows_per_term},
          {"jacobian_nonzeros", p.jacobian_nonzeros},
          {"hessian_nonzeros", p.hessian_nonzeros},
          {"iterations", p.iterations},
          {"total_seconds", p.total_seconds},
          {"evaluation_seconds", p.evaluation_seconds()},
          {"solver_seconds", p.solver_seconds()},
          {"f", cb(p.f)},
          {"gradient", cb(p.gradient)},
          {"constraints", cb(p.constraints)},
          {"jacobian", cb(p.jacobian)},
          {"hessian", cb(p.hessian)},
          {"ipopt_search_direction_seconds", p.search_direction_seconds},
          {"ipopt_factorization_seconds", p.factorization_seconds},
          {"hessian_approximation", p.hessian_approximation},
          {"ipopt_backsolve_seconds", p.backsolve_seconds},
          {"ipopt_kkt_seconds", p.kkt_seconds()},
          {"ipopt_other_seconds", p.ipopt_other_seconds()},
          {"ipopt_regularized_iterations", p.regularized_iterations},
          {"kkt_factorizations", p.factorizations},
          {"ipopt_timers", p.ipopt_timers}};
}

nlohmann::json cost_terms_json(const ScenarioResult& r) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, value] : r.cost_terms) j[name] = value;
  return j;
}

nlohmann::json result_json(const ScenarioResult& r) {
  return {{"name", r.name},
          {"knee_torque", optional_json(r.knee_torque)},
          {"passive", r.passive},
          {"constant_torque", r.constant_torque},
          {"parameters", r.parameters},
          {"status", r.status},
          {"success", r.success},
          {"iterations", r.iterations},
          {"solve_time", r.solve_time},
          {"duration", r.duration},
          {"cost", r.cost},
          {"cost_torque", cost_torque(r)},
          {"cost_jerk", cost_jerk(r)},
          {"cost_duration", cost_duration(r)},
          {"cost_terms", cost_terms_json(r)},
          {"max_violation", r.max_violation},
          {"worst_constraint", r.worst_constraint},
          {"placement_violation", r.placement_violation},
          {"friction_violation", r.friction_violation},
          {"knee_torque_error", r.knee_torque_error},
          {"peak_force_leading_hand", r.peak_leading},
          {"peak_force_trailing_hand", r.peak_trailing},
          {"peak_force_leading_hand_percent_bw", r.body_weight > 0 ? 100.0 * r.peak_leading / r.body_weight : 0.0},
          {"peak_force_trailing_hand_percent_bw", r.body_weight > 0 ? 100.0 * r.peak_trailing / r.body_weight : 0.0},
          {"body_weight", r.body_weight},
          {"back_shift", r.back_shift},
          {"warm_start_from", r.warm_start_from},
          {"interval_pieces", r.interval_pieces},
          {"max_truncation", r.max_truncation},
          {"term_truncation", r.term_truncation},
          {"interval_gaps", r.interval_gaps},
          {"whole_motion",
           {{"max_excess", r.whole_motion_excess},
            {"worst", r.whole_motion_worst},
            {"terms", r.whole_motion_terms},
            {"interpolation_error", r.whole_motion_error},
            {"report", r.certificate}}},
          {"beta", std::vector<double>(r.beta.data(), r.beta.data() + r.beta.size())},
          {"profile", profile_json(r.profile)}};
}

int contact_index(const mcmotion::nlp::MotionProblem& p, const std::string& name) {
  const auto& cs = p.distribution().contacts();
  for (std::size_t c = 0; c < cs.size(); ++c)
    if (cs[c].name == name) return static_cast<int>(c);
  throw std::invalid_argument("SPT: no contact called '" + name + "'");
}

void measure_solution(ScenarioProblem& sp, const Scenario& sc, const Eigen::VectorXd& x, ScenarioResult& r) {
  mcmotion::nlp::MotionProblem& p = *sp.problem;
  const auto& fd = p.distribution();
  const int lh = contact_index(p, "left_hand"),
            rh = contact_index(p, "right_hand");  // the left hand leads, the right one trails
  const int lk = sp.human.model.idx_v("l_knee"), rk = sp.human.model.idx_v("r_knee");
  // One pass over the fine grid: the report and, at the same points, the peaks and the knee torque error.
  auto visit = [&](double, const mcmotion::nlp::PointValues& v) {
    if (!v.ok) return;
    r.peak_leading = std::max(r.peak_leading, fd.resultant(v.world_forces, lh).norm());
    r.peak_trailing = std::max(r.peak_trailing, fd.resultant(v.world_forces, rh).norm());
    if (sc.knee_torque)
      r.knee_torque_error =
          std::max({r.knee_torque_error, std::abs(v.tau[lk] + *sc.knee_torque), std::abs(v.tau[rk] + *sc.knee_torque)});
  };
  const mcmotion::nlp::ConstraintReport rep = mcmotion::nlp::check_constraints(p, x, 10, 1e-6, visit);
  r.max_violation = rep.max_violation;
  r.worst_constraint = rep.worst_term;
  r.report = rep.summary();
  for (const auto& e : rep.worst) {
    if (e.term == "contact_placement") r.placement_violation = std::max(r.placement_violation, e.violation);
    if (e.term == "friction") r.friction_violation = std::max(r.friction_violation, e.violation);
  }
  const mcmotion::nlp::Certificate cert = mcmotion::nlp::certify_constraints(p, x);
  r.whole_motion_excess = cert.max_excess;
  r.whole_motion_worst = cert.worst;
  r.whole_motion_error = cert.max_error;
  r.certificate = cert.summary();
  r.whole_motion_terms.clear();
  for (const auto& t : cert.terms) r.whole_motion_terms[t.term] = t.excess;
  r.duration = p.duration(x);
  r.beta = p.beta(x);
  r.body_weight = sp.human.model.weight();
}

const std::vector<std::string>& isb_moment_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const char* side : {"l_", "r_"})
      for (const char* q : {"shoulder_flexion", "shoulder_adduction", "shoulder_internal_rotation", "elbow_flexion",
                            "elbow_varus", "elbow_pronation", "shoulder_jcs_sine"})
        n.push_back(std::string(side) + q);
    return n;
  }();
  return names;
}

SampledMotion sample_motion(const ScenarioProblem& sp, const Eigen::VectorXd& x, const Eigen::VectorXd& s) {
  const mcmotion::nlp::MotionProblem& p = *sp.problem;
  const auto& fd = p.distribution();
  const int n = static_cast<int>(s.size()), nv = sp.human.model.nv(), np = fd.n_points(), nc = fd.n_contacts();
  const double T = p.duration(x);
  SampledMotion m;
  m.time = s * T;
  m.percent = 100.0 * s;
  for (auto* M : {&m.q, &m.v, &m.a, &m.tau}) M->setConstant(n, nv, NAN);
  m.world_forces.setConstant(n, 3 * np, NAN);
  m.forces.setConstant(n, 3 * np, NAN);
  m.resultants.setConstant(n, 3 * nc, NAN);
  m.isb.setConstant(n, static_cast<int>(isb_moment_names().size()), NAN);
  m.ok.setZero(n);
  const mcmotion::Model& model = sp.human.model;
  mcmotion::Data d(model);
  for (int i = 0; i < n; ++i) {
    const auto v = p.evaluate_at(x, s[i]);
    const std::pair<const Eigen::VectorXd*, Eigen::MatrixXd*> rows[] = {
        {&v.q, &m.q}, {&v.v, &m.v}, {&v.a, &m.a}, {&v.tau, &m.tau}};
    for (const auto& [from, to] : rows)
      if (from->size() == nv) to->row(i) = from->transpose();
    if (!v.ok) continue;
    m.ok[i] = 1;
    for (int j = 0; j < np; ++j) {
      m.world_forces.row(i).segment<3>(3 * j) = v.world_forces[j].transpose();
      m.forces.row(i).segment<3>(3 * j) = v.forces[j].transpose();
    }
    for (int c = 0; c < nc; ++c) m.resultants.row(i).segment<3>(3 * c) = fd.resultant(v.world_forces, c).transpose();
    m.isb.row(i) = isb_moments_at(sp.human, d, fd, v);
  }
  return m;
}

Eigen::RowVectorXd isb_moments_at(const mcmotion::human::HumanModel& h, mcmotion::Data& d,
                                  const mcmotion::ForceDistribution& fd, const mcmotion::nlp::PointValues& v) {
  // The joints' transmitted wrenches with the contact forces as external forces (rnea's Γ is v.tau).
  const mcmotion::Model& model = h.model;
  mcmotion::forward_kinematics(model, d, v.q);
  mcmotion::rnea(model, d, v.q, v.v, v.a, mcmotion::contact_external_forces(model, d, fd, v.world_forces));
  Eigen::RowVectorXd out(isb_moment_names().size());
  for (int side = 0; side < 2; ++side) {
    const std::string p = side == 0 ? "l_" : "r_";
    const mcmotion::human::JcsMoment sh = mcmotion::human::shoulder_moment_isb(h, d, p);
    out.segment<3>(7 * side) = sh.anatomical.transpose();
    out.segment<3>(7 * side + 3) = mcmotion::human::elbow_moment_isb(h, d, p).anatomical.transpose();
    out[7 * side + 6] = sh.sin_e1_e3;
  }
  return out;
}

std::string point_name(const mcmotion::ForceDistribution& fd, int i) {
  const int c = fd.point_contact(i);
  return fd.contacts()[c].name + "_p" + std::to_string(i - fd.contact_first_point(c));
}

const Eigen::Vector3d& point_offset(const mcmotion::ForceDistribution& fd, int i) {
  const int c = fd.point_contact(i);
  return fd.contacts()[c].points[i - fd.contact_first_point(c)].offset;
}

std::string trajectory_csv(const ScenarioProblem& sp, const Eigen::VectorXd& x, int n) {
  const mcmotion::Model& m = sp.human.model;
  const auto& fd = sp.problem->distribution();
  std::ostringstream os;
  os << std::setprecision(10) << "time,percent";
  for (const char* pre : {"q_", "v_", "a_", "tau_"})
    for (int k = 0; k < m.nv(); ++k) os << ',' << pre << m.coordinate_name(k);
  for (int i = 0; i < fd.n_points(); ++i)
    for (const char* f : {"_world_x", "_world_y", "_world_z", "_local_x", "_local_y", "_local_z"})
      os << ",F_" << point_name(fd, i) << f;
  for (int c = 0; c < fd.n_contacts(); ++c) os << ",F_" << fd.contacts()[c].name << "_resultant";
  for (const auto& name : isb_moment_names()) os << ",isb_" << name;
  // With passive moments: τ_p of each coordinate that has one (the joint's total moment is tau_ + this).
  const mcmotion::PassiveTorques& passive = sp.problem->phase(0).passive_torques();
  for (int e = 0; e < passive.size(); ++e) os << ",tau_passive_" << m.coordinate_name(passive.coordinate(e));
  os << ",ok\n";
  Eigen::VectorXd s(n + 1);
  for (int i = 0; i <= n; ++i) s[i] = double(i) / n;
  const SampledMotion sm = sample_motion(sp, x, s);
  for (int i = 0; i <= n; ++i) {
    os << sm.time[i] << ',' << sm.percent[i];
    for (const auto* M : {&sm.q, &sm.v, &sm.a, &sm.tau})
      for (int k = 0; k < m.nv(); ++k) os << ',' << (*M)(i, k);
    for (int j = 0; j < fd.n_points(); ++j) {
      for (int a = 0; a < 3; ++a) os << ',' << sm.world_forces(i, 3 * j + a);
      for (int a = 0; a < 3; ++a) os << ',' << sm.forces(i, 3 * j + a);
    }
    for (int c = 0; c < fd.n_contacts(); ++c)
      os << ',' << (sm.ok[i] ? sm.resultants.row(i).segment<3>(3 * c).norm() : NAN);
    for (int k = 0; k < sm.isb.cols(); ++k) os << ',' << sm.isb(i, k);
    for (int e = 0; e < passive.size(); ++e) {
      const int k = passive.coordinate(e);
      os << ',' << passive.moment<double>(e, sm.q(i, k), sm.v(i, k));
    }
    os << ',' << sm.ok[i] << '\n';
  }
  return os.str();
}

nlohmann::json solution_json(const ScenarioProblem& sp, const Eigen::VectorXd& x,
                             const mcmotion::nlp::SolveResult* solved) {
  mcmotion::nlp::MotionProblem& p = *sp.problem;
  const Eigen::MatrixXd P = p.control_points(x);
  nlohmann::json cp = nlohmann::json::object();
  for (int k = 0; k < P.rows(); ++k) {
    std::vector<double> row(P.cols());
    for (int i = 0; i < P.cols(); ++i) row[i] = P(k, i);
    cp[sp.human.model.coordinate_name(k)] = row;
  }
  const auto& kv = p.knots().knots();
  const Eigen::VectorXd beta = p.beta(x);
  nlohmann::json contacts = nlohmann::json::array();
  for (const auto& c : p.distribution().contacts()) contacts.push_back(c.name);
  nlohmann::json j = {{"x", std::vector<double>(x.data(), x.data() + x.size())},
                      {"duration", p.duration(x)},
                      {"beta", std::vector<double>(beta.data(), beta.data() + beta.size())},
                      {"beta_control_points", p.n_beta_control_points()},
                      {"contacts", contacts},
                      {"degree", p.knots().degree()},
                      {"knots", std::vector<double>(kv.data(), kv.data() + kv.size())},
                      {"control_points", cp}};
  if (solved && solved->lambda.size() == p.n_constraints() && solved->z_lower.size() == x.size()) {
    const auto vec = [](const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); };
    j["multipliers"] = {{"z_lower", vec(solved->z_lower)},
                        {"z_upper", vec(solved->z_upper)},
                        {"lambda", vec(solved->lambda)},
                        {"row_keys", p.row_keys()}};
  }
  return j;
}

Eigen::VectorXd solution_x(const SolutionFile& f, const mcmotion::nlp::MotionProblem& p) {
  const std::vector<double>& v = f.x;
  const int nc = p.distribution().n_contacts(), n_ctrl = p.beta_index(0), nbc = p.n_beta_control_points();
  if (nbc > 1 && f.beta_control_points == 1 && static_cast<int>(v.size()) == n_ctrl + nc + 1) {
    Eigen::VectorXd x(p.n_variables());
    x.head(n_ctrl) = Eigen::Map<const Eigen::VectorXd>(v.data(), n_ctrl);
    for (int c = 0; c < nc; ++c) x.segment(p.beta_index(c), nbc).setConstant(v[n_ctrl + c]);
    x[p.duration_index()] = v.back();
    x.tail(p.n_parameters()) = p.initial_parameters();
    start_peak_bound(p, x);
    return x;
  }
  if (p.n_parameters() && static_cast<int>(v.size()) == p.n_variables() - p.n_parameters()) {
    // a solution of the problem without parameters (e.g. the paper's): the parameters at their initial values
    Eigen::VectorXd x(p.n_variables());
    x << Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())), p.initial_parameters();
    start_peak_bound(p, x);
    return x;
  }
  if (static_cast<int>(v.size()) != p.n_variables())
    throw std::invalid_argument("solution '" + Config::printable(f.path) + "' has " + std::to_string(v.size()) +
                                " variables, the problem " + std::to_string(p.n_variables()) +
                                " (different spline or model settings)");
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

Eigen::VectorXd read_solution(const std::string& path, const mcmotion::nlp::MotionProblem& p) {
  return solution_x(read_solution_file(path), p);
}

int bound_start(const mcmotion::nlp::MotionProblem& p, Eigen::VectorXd& x, const std::string& path) {
  Eigen::VectorXd lo, hi;
  p.variable_bounds(lo, hi);
  const int t = p.duration_index();
  if (!(x[t] >= lo[t] && x[t] <= hi[t])) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "the duration T = %.17g s is outside its bounds [%g, %g] s", x[t], lo[t], hi[t]);
    throw std::invalid_argument("solution '" + Config::printable(path) + "': " + buf +
                                " (spline.duration_min / duration_max)");
  }
  int clipped = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double c = std::min(std::max(x[i], lo[i]), hi[i]);
    clipped += c != x[i];
    x[i] = c;
  }
  return clipped;
}

bool read_multipliers(const std::string& path, const Eigen::VectorXd& x, mcmotion::nlp::SolveResult& out,
                      std::vector<std::string>& row_keys) {
  return solution_multipliers(read_solution_file(path), x, out, row_keys);
}

std::string study_csv(const std::vector<ScenarioResult>& results) {
  std::ostringstream os;
  os << std::setprecision(8)
     << "name,knee_torque,duration,peak_force_leading_hand,peak_force_trailing_hand,peak_force_leading_hand_percent_bw,"
        "peak_force_trailing_hand_percent_bw,cost,cost_torque,cost_jerk,cost_duration,status,max_violation,placement_"
        "violation,"
        "friction_violation,whole_motion_excess,knee_torque_error,iterations,solve_time\n";
  for (const auto& r : results) {
    os << csv_quoted(r.name) << ',' << (r.knee_torque ? std::to_string(*r.knee_torque) : "") << ',' << r.duration << ','
       << r.peak_leading << ',' << r.peak_trailing << ','
       << (r.body_weight > 0 ? 100 * r.peak_leading / r.body_weight : 0) << ','
       << (r.body_weight > 0 ? 100 * r.peak_trailing / r.body_weight : 0) << ',' << r.cost << ',' << cost_torque(r)
       << ',' << cost_jerk(r) << ',' << cost_duration(r) << ',' << csv_quoted(r.status) << ',' << r.max_violation << ','
       << r.placement_violation << ',' << r.friction_violation << ',' << r.whole_motion_excess << ','
       << r.knee_torque_error << ',' << r.iterations << ',' << r.solve_time << '\n';
  }
  return os.str();
}

}  // namespace mcmotion::spt
