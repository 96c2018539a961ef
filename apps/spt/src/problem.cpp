// The definitions of <mcmotion/spt/problem.hpp> (the SPT study's library; the contracts are in the header).
#include <mcmotion/spt/problem.hpp>

namespace mcmotion::spt {

mcmotion::SE3 placement_se3(const Placement& p) {
  return mcmotion::SE3(
      mcmotion::rotation_about_axis(Eigen::Vector3d(Eigen::Vector3d::UnitZ()), p.yaw_deg * M_PI / 180.0), p.position);
}

mcmotion::human::HumanModel build_human(const Config& c) {
  mcmotion::human::Subject s;
  s.mass = c.mass;
  s.height = c.height;
  s.sex = c.sex == "female" ? mcmotion::human::Sex::Female : mcmotion::human::Sex::Male;
  s.effort_override = c.effort_override;
  mcmotion::human::BuildOptions o;
  o.lock_head = c.lock_head;
  return mcmotion::human::build_model(s, o);
}

const std::vector<std::string>& contact_names() {
  static const std::vector<std::string> n = {"right_foot", "left_foot", "right_hand", "left_hand"};
  return n;
}

std::vector<mcmotion::Contact> build_contacts(const mcmotion::human::HumanModel& h, const Config& c) {
  using namespace mcmotion;
  std::vector<Contact> out;
  for (const auto& [side, where] : {std::pair<std::string, Placement>{"r_", c.right_foot}, {"l_", c.left_foot}})
    out.push_back(make_contact(h.model, side == "r_" ? "right_foot" : "left_foot", side + "sole",
                               human::sole_corners(h, side, c.mu_feet, c.alpha_feet), placement_se3(where)));
  for (const auto& [side, where] : {std::pair<std::string, Placement>{"r_", c.right_hand}, {"l_", c.left_hand}}) {
    const std::vector<ContactPoint> points =
        c.hand_points == "corners"
            ? human::palm_corners(h, side, c.mu_hands, c.alpha_hands)
            : std::vector<ContactPoint>{ContactPoint{Eigen::Vector3d::Zero(), c.mu_hands, c.alpha_hands}};
    out.push_back(make_contact(h.model, side == "r_" ? "right_hand" : "left_hand", side + "palm", points,
                               placement_se3(where),
                               c.hand_grip == "handle" ? OrientationMatch::Hinge : OrientationMatch::Yaw));
  }
  return out;
}

mcmotion::Contact back_target(const mcmotion::Model& m, const std::string& name, const mcmotion::SE3& where) {
  return mcmotion::make_contact(m, name, "seat", {mcmotion::ContactPoint{}}, where, mcmotion::OrientationMatch::Yaw);
}

Eigen::VectorXd sitting_on(const mcmotion::human::HumanModel& h, const mcmotion::SE3& where) {
  using namespace mcmotion;
  Eigen::VectorXd q = h.sitting;
  const double yaw = std::atan2(where.rotation(1, 0), where.rotation(0, 0));
  q[h.model.idx_v("pelvis_rz")] = yaw;
  Data d(h.model);
  forward_kinematics(h.model, d, q);
  update_frame_placements(h.model, d);
  const Eigen::Vector3d shift = where.translation - d.oMf[h.model.frame_id("seat")].translation;
  for (int k = 0; k < 3; ++k) q[k] += shift[k];
  return q;
}

Eigen::VectorXd hands_on_handles(const mcmotion::human::HumanModel& h, Eigen::VectorXd q) {
  for (const std::string s : {"l_", "r_"}) {
    q[h.model.idx_v(s + "shoulder_abduction")] = 0.2;
    q[h.model.idx_v(s + "elbow")] = 0.5;
    q[h.model.idx_v(s + "pronation")] = 1.3;
    q[h.model.idx_v(s + "wrist")] = -1.0;
  }
  return q;
}

EndPostures solve_end_postures(const mcmotion::human::HumanModel& h, const std::vector<mcmotion::Contact>& contacts,
                               const Config& c) {
  using namespace mcmotion;
  auto solve_on = [&](const SE3& seat, const Eigen::VectorXd* q0, const char* which) {
    std::vector<Contact> targets = contacts;
    targets.push_back(back_target(h.model, which, seat));
    const Eigen::VectorXd ref = hands_on_handles(h, sitting_on(h, seat));
    return nlp::solve_posture(h.model, targets, q0 ? *q0 : ref, ref);
  };
  std::vector<double> shifts;
  for (int k = 0; k <= 2 * static_cast<int>(c.seat_depth / 0.005) + 1; ++k) {
    const double sh = c.back_shift_guess + (k % 2 ? 1 : -1) * 0.005 * ((k + 1) / 2);
    if (sh >= -1e-12 && sh <= c.seat_depth + 1e-12) shifts.push_back(std::max(sh, 0.0));
  }
  std::string last;
  for (double shift : shifts) {
    SE3 a = placement_se3(c.initial_back), b = placement_se3(c.final_back);
    a.translation.x() -= shift;
    b.translation.x() -= shift;
    const nlp::PostureResult ra = solve_on(a, nullptr, "initial_back");
    if (!ra.converged) {
      last = "initial posture: " + ra.message;
      continue;
    }
    const Eigen::VectorXd mirrored = human::mirror_configuration(h.model, ra.q);
    const nlp::PostureResult rb = solve_on(b, &mirrored, "final_back");
    if (!rb.converged) {
      last = "final posture: " + rb.message;
      continue;
    }
    return EndPostures{ra.q, rb.q, shift};
  }
  throw std::runtime_error("SPT end postures unreachable within the joint ranges even with the back " +
                           std::to_string(c.seat_depth) + " m behind the configured seat point (" + last + ")");
}

void add_study_terms(mcmotion::nlp::Phase& phase, const mcmotion::nlp::PaperTerms& terms, const Config& c) {
  mcmotion::nlp::add_paper_terms(phase, terms);
  if (c.hand_force_weight > 0.0) {
    const mcmotion::Model& m = phase.model();
    const double bw = m.weight();
    phase.add_integrand(std::make_shared<mcmotion::nlp::ContactResultantSquaredIntegrand>(
        phase.distribution(), std::vector<std::string>{"right_hand", "left_hand"}, c.hand_force_weight, bw));
  }
}

void set_interval_terms(mcmotion::nlp::MotionProblem& problem, const Config& c) {
  if (c.evaluation != "interval") return;
  for (const auto& name : c.interval_terms)
    for (int k = 0; k < problem.n_phases(); ++k)
      if (problem.phase(k).term_index(name) >= 0)
        problem.phase(k).set_evaluation(name, mcmotion::nlp::Evaluation::Interval);
}

std::size_t scenario_index(const Config& c, const Scenario& sc) {
  for (std::size_t i = 0; i < c.scenarios.size(); ++i)
    if (c.scenarios[i].name == sc.name) return i;
  return 0;
}

std::unique_ptr<ScenarioProblem> build_scenario(const Config& c, const Scenario& sc, const EndPostures* ends) {
  auto out = std::make_unique<ScenarioProblem>();
  out->human = build_human(c);
  const mcmotion::Model& m = out->human.model;
  out->contacts = build_contacts(out->human, c);
  out->ends = ends ? *ends : solve_end_postures(out->human, out->contacts, c);
  // At rest at both ends (q̇ = 0); q̈ is free there unless `rest_acceleration`: at seat-off the seat
  // force has just vanished and the body accelerates (a static start would need the hands and feet alone
  // to hold a seated posture, which the passive knees cannot do within the friction cones). The end
  // postures themselves are unknowns: the back on each seat (anywhere along its depth), hands and feet
  // on their placements (placement_at_ends).
  std::vector<mcmotion::CoordinateConditions> bc(m.nv());
  for (int j = 0; j < m.nv(); ++j) {
    bc[j].start = {std::nullopt, true, c.rest_acceleration};
    bc[j].end = {std::nullopt, true, c.rest_acceleration};
  }
  // The constant-torque rows (knees at their FES torque, the scenario's passive joints at zero), split by
  // Ω's rank along the initial guess's reference path (the end postures and their blends).
  const ConstantTorqueSet set = constant_torque_set(m, sc, scenario_index(c, sc));
  const bool have_ends = out->ends.start.size() == m.nv() && out->ends.end.size() == m.nv();
  // (a problem built for its size only, without end postures: the model's sitting posture)
  const std::vector<Eigen::VectorXd> path = have_ends ? blended_postures(out->ends.start, out->ends.end)
                                                      : std::vector<Eigen::VectorXd>{out->human.sitting};
  out->split = split_constant_torque(m, out->contacts, set, path, c, "scenario '" + sc.name + "'");
  out->problem = std::make_unique<mcmotion::nlp::MotionProblem>(m, out->contacts, out->split.carried.names,
                                                                out->split.carried.targets, c.problem, bc);
  apply_injury(out->problem->phase(0), out->split, study_passive_torques(m, c), c);
  add_study_terms(out->problem->phase(0), c.problem, c);
  using FP = mcmotion::nlp::FramePlacementConstraint;
  for (const auto& [name, where, when] :
       {std::tuple<const char*, Placement, FP::When>{"initial_back", c.initial_back, FP::When::Start},
        {"final_back", c.final_back, FP::When::End}}) {
    auto term = std::make_shared<FP>(m, name, "seat", placement_se3(where), mcmotion::OrientationMatch::Yaw, when);
    Eigen::VectorXd lo = Eigen::VectorXd::Zero(6), hi = Eigen::VectorXd::Zero(6);
    lo[0] = -c.seat_depth;  // world x: anywhere along the seat, behind the configured point
    hi[3] = hi[4] = std::sin(c.seat_tilt_deg * M_PI / 180.0);  // rows 3, 4: the frame's z axis off vertical
    lo[3] = lo[4] = -hi[3];
    term->set_bounds(lo, hi);
    out->problem->add_constraint(term);
  }
  add_environment_parameters(*out->problem, c);
  add_peak_hand_force(*out->problem, c);
  set_interval_terms(*out->problem, c);
  return out;
}

Eigen::VectorXd initial_guess(const ScenarioProblem& sp, const Config& c) {
  using namespace mcmotion;
  const nlp::MotionProblem& p = *sp.problem;
  const Model& m = sp.human.model;
  SE3 a = placement_se3(c.initial_back), b = placement_se3(c.final_back);
  a.translation.x() -= sp.ends.back_shift;
  b.translation.x() -= sp.ends.back_shift;
  const double ya = c.initial_back.yaw_deg * M_PI / 180.0, yb = c.final_back.yaw_deg * M_PI / 180.0;
  const int n = 4 * p.knots().n_ctrl();
  Eigen::VectorXd s(n + 1);
  Eigen::MatrixXd Y(m.nv(), n + 1);
  Eigen::VectorXd q = sp.ends.start;
  for (int i = 0; i <= n; ++i) {
    const double si = double(i) / n;
    const double w = 0.5 - 0.5 * std::cos(M_PI * si);  // smooth 0 -> 1
    SE3 seat(rotation_about_axis(Eigen::Vector3d(Eigen::Vector3d::UnitZ()), ya + w * (yb - ya)),
             (1 - w) * a.translation + w * b.translation + Eigen::Vector3d(0, 0, c.lift_height * std::sin(M_PI * si)));
    std::vector<Contact> targets = sp.contacts;
    targets.push_back(back_target(m, "back", seat));
    const Eigen::VectorXd ref = (1 - w) * sp.ends.start + w * sp.ends.end;
    const nlp::PostureResult r = nlp::solve_posture(m, targets, q, ref);
    q = r.q;  // even if not exact: the optimizer closes the chains
    s[i] = si;
    Y.col(i) = q;
  }
  Eigen::VectorXd x(p.n_variables());
  x.head(p.parameterization().n_free()) = fit_free_control_points(p.parameterization(), p.knots(), s, Y);
  for (int k = 0; k < p.distribution().n_contacts() && c.problem.optimize_beta; ++k)
    for (int i = 0; i < p.n_beta_control_points(); ++i) x[p.beta_index(k, i)] = c.beta_initial;
  x[p.duration_index()] = c.duration_initial;
  x.tail(p.n_parameters()) = p.initial_parameters();
  start_peak_bound(p, x);
  return x;
}

}  // namespace mcmotion::spt
