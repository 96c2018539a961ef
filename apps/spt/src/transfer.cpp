// The definitions of <mcmotion/spt/transfer.hpp> (the SPT study's library; the contracts are in the header).
#include <mcmotion/spt/transfer.hpp>

namespace mcmotion::spt {
namespace {

mcmotion::SE3 seat_frame_at(const mcmotion::Model& m, const Eigen::VectorXd& q) {
  mcmotion::Data d(m);
  mcmotion::forward_kinematics(m, d, q);
  mcmotion::update_frame_placements(m, d);
  return d.oMf[m.frame_id("seat")];
}

// Postures from `from` to `to` with the contacts `targets` held (and the back frame on `back`, if given),
// along a smooth blend of the two, fitted by phase `ph`'s spline under its end conditions.
Eigen::MatrixXd blended_path(const mcmotion::Model& m, const std::vector<mcmotion::Contact>& targets,
                             const Eigen::VectorXd& from, const Eigen::VectorXd& to, const mcmotion::nlp::Phase& ph) {
  const int n = 4 * ph.knots().n_ctrl();
  Eigen::VectorXd s(n + 1);
  Eigen::MatrixXd Y(m.nv(), n + 1);
  for (int i = 0; i <= n; ++i) {
    const double si = double(i) / n, w = 0.5 - 0.5 * std::cos(M_PI * si);
    const Eigen::VectorXd ref = (1 - w) * from + w * to;
    // From the blend itself (from the previous posture the solver would stop there: its pull towards the
    // reference fades once the chains are closed); even if not exact: the optimizer closes the chains.
    const Eigen::VectorXd q = mcmotion::nlp::solve_posture(m, targets, ref, ref).q;
    s[i] = si;
    Y.col(i) = q;
  }
  return ph.parameterization().control_points(
      mcmotion::fit_free_control_points(ph.parameterization(), ph.knots(), s, Y));
}

}  // namespace

SeatPlacements seats_from_lift(const ScenarioProblem& lift, const Eigen::VectorXd& x) {
  const mcmotion::nlp::MotionProblem& p = *lift.problem;
  const mcmotion::Model& m = lift.human.model;
  return {seat_frame_at(m, p.evaluate_at(x, 0.0).q), seat_frame_at(m, p.evaluate_at(x, 1.0).q), "lift solution"};
}

SeatPlacements seats_from_guess(const Config& c, const EndPostures& ends) {
  SeatPlacements s{placement_se3(c.initial_back), placement_se3(c.final_back), "initial guess"};
  s.initial.translation.x() -= ends.back_shift;
  s.final.translation.x() -= ends.back_shift;
  return s;
}

std::string seat_of_contact(const std::string& n) {
  for (const char* seat : {"initial_seat", "final_seat"})
    if (n.rfind(seat, 0) == 0) return seat;
  return "";
}

std::vector<mcmotion::Contact> seat_contacts(const mcmotion::human::HumanModel& h, const Config& c,
                                             const std::string& seat, const Eigen::VectorXd& seated) {
  using namespace mcmotion;
  const Model& m = h.model;
  Data d(m);
  forward_kinematics(m, d, seated);
  update_frame_placements(m, d);
  std::vector<Contact> out;
  for (const std::string side : {"r_", "l_"}) {
    auto add = [&](const std::string& frame, std::vector<ContactPoint> points) {
      out.push_back(make_contact(m, seat + "_" + frame, frame, std::move(points), d.oMf[m.frame_id(frame)],
                                 OrientationMatch::Yaw));
    };
    add(side + "buttock", human::buttock_corners(h, side, c.mu_seat, c.alpha_seat));
    if (c.transfer.seat_patches == "buttocks_and_thighs")
      add(side + "thigh_seat", human::thigh_seat_corners(h, side, c.mu_seat, c.alpha_seat));
  }
  return out;
}

Eigen::VectorXd seated_upright(const mcmotion::human::HumanModel& h, const Config& c, const mcmotion::SE3& seat,
                               const char* which, const Eigen::VectorXd* q0) {
  std::vector<mcmotion::Contact> targets = build_contacts(h, c);
  targets.push_back(back_target(h.model, which, seat));
  const Eigen::VectorXd ref = hands_on_handles(h, sitting_on(h, seat));
  const mcmotion::nlp::PostureResult r = mcmotion::nlp::solve_posture(h.model, targets, q0 ? *q0 : ref, ref);
  if (!r.converged)
    throw std::runtime_error(std::string("whole transfer: no seated upright posture on the ") +
                             (std::string(which) == "initial_back" ? "initial" : "final") +
                             " seat within the joint ranges (" + r.message + ")");
  return r.q;
}

std::unique_ptr<TransferProblem> build_transfer(const Config& c, const Scenario& sc, const SeatPlacements& seats) {
  using namespace mcmotion;
  auto out = std::make_unique<TransferProblem>();
  out->human = build_human(c);
  const human::HumanModel& h = out->human;
  const Model& m = h.model;
  out->seats = seats;
  out->start = seated_upright(h, c, seats.initial, "initial_back");
  const Eigen::VectorXd mirrored = human::mirror_configuration(m, out->start);
  out->end = seated_upright(h, c, seats.final, "final_back", &mirrored);
  const std::vector<Contact> limbs = build_contacts(h, c);
  const std::vector<Contact> initial_seat = seat_contacts(h, c, "initial_seat", out->start),
                             final_seat = seat_contacts(h, c, "final_seat", out->end);
  const auto& phases = c.transfer.phases;
  for (const PhaseConfig& ph : phases) {
    std::vector<Contact> cs;
    for (const std::string& name : ph.contacts) {
      if (name == "initial_seat") cs.insert(cs.end(), initial_seat.begin(), initial_seat.end());
      else if (name == "final_seat") cs.insert(cs.end(), final_seat.begin(), final_seat.end());
      else
        cs.push_back(*std::find_if(limbs.begin(), limbs.end(), [&](const Contact& l) { return l.name == name; }));
    }
    out->contacts.push_back(cs);
    out->phase_names.push_back(ph.name);
  }
  const int nv = m.nv(), K = static_cast<int>(phases.size());
  auto boundary = [&](int k) {  // fixed seated postures at rest at both ends; the pelvis at rest on a seat
    std::vector<CoordinateConditions> bc(nv);
    for (int j = 0; j < nv; ++j) {
      if (k == 0) bc[j].start = {out->start[j], true, true};
      if (k == K - 1) bc[j].end = {out->end[j], true, true};
    }
    for (int j = 0; j < 6; ++j) {  // the floating base (pelvis): at rest where the seat lets go or takes it
      if (k == 0 && K > 1) bc[j].end = {std::nullopt, true, false};
      if (k == K - 1 && K > 1) bc[j].start = {std::nullopt, true, false};
    }
    return bc;
  };
  auto settings = [&](const PhaseConfig& ph) {
    nlp::PaperProblemSettings s = c.problem;
    s.n_ctrl = ph.control_points;
    s.beta_control_points = ph.beta_control_points;
    s.duration_min = ph.duration_min, s.duration_max = ph.duration_max;
    s.placement_at_ends = false;  // the fixed postures and the junctions hold the contacts at the ends
    return s;
  };
  // Ω's rank is checked along the blend of the fixed end postures
  const std::vector<Eigen::VectorXd> path = blended_postures(out->start, out->end);
  const PassiveTorques passive_moments = study_passive_torques(m, c);
  for (int k = 0; k < K; ++k) {
    const PhaseConfig& ph = phases[k];
    out->splits.push_back(split_constant_torque(m, out->contacts[k],
                                                constant_torque_set(m, sc, scenario_index(c, sc), ph.knees), path, c,
                                                "scenario '" + sc.name + "', phase " + ph.name));
    const std::vector<std::string>& passive = out->splits.back().carried.names;
    const Eigen::VectorXd& targets = out->splits.back().carried.targets;
    const nlp::PaperProblemSettings s = settings(ph);
    nlp::Phase* phase = nullptr;
    if (k == 0) {
      out->problem = std::make_unique<nlp::MotionProblem>(m, out->contacts[0], passive, targets, s, boundary(0));
      phase = &out->problem->phase(0);
    } else {
      nlp::Junction j;
      j.continuity = c.transfer.continuity == "C1" ? nlp::Continuity::C1 : nlp::Continuity::C2;
      auto has = [](const std::vector<Contact>& cs, const std::string& n) {
        return std::any_of(cs.begin(), cs.end(), [&](const Contact& x) { return x.name == n; });
      };
      for (const Contact& x : out->contacts[k - 1])
        if (!has(out->contacts[k], x.name)) j.release.push_back(x.name);
      for (const Contact& x : out->contacts[k])
        if (!has(out->contacts[k - 1], x.name)) j.touch_down.push_back(x.name);
      j.touch_down_unloaded = true;
      j.release_tolerance = c.transfer.release_tolerance;
      phase = &out->problem->add_phase(j, m, out->contacts[k], passive, targets, s, boundary(k));
    }
    apply_injury(*phase, out->splits.back(), passive_moments, c);
    add_study_terms(*phase, s, c);
  }
  double min_sum = 0.0;
  for (const auto& ph : phases) min_sum += ph.duration_min;
  out->problem->set_total_duration_bounds(min_sum, c.transfer.total_duration_max);
  if (!c.environment.empty())
    throw std::invalid_argument("environment.parameters: the whole transfer starts and ends at rest in fixed "
                                "seated postures on the configured seats and handles; the placements are "
                                "unknowns of the lift study only");
  add_peak_hand_force(*out->problem, c);
  set_interval_terms(*out->problem, c);
  return out;
}

mcmotion::nlp::SolveResult transfer_guess(TransferProblem& tp, const Config& c, ScenarioProblem& lift,
                                          const mcmotion::nlp::SolveResult* lift_solution) {
  using namespace mcmotion;
  nlp::MotionProblem& mp = *tp.problem;
  const Model& m = tp.human.model;
  const Eigen::VectorXd lift_x = lift_solution ? lift_solution->x : initial_guess(lift, c);
  const nlp::MotionProblem& lp = *lift.problem;
  const Eigen::VectorXd qa = lp.evaluate_at(lift_x, 0.0).q, qb = lp.evaluate_at(lift_x, 1.0).q;
  const auto& phases = c.transfer.phases;
  std::vector<Eigen::VectorXd> xs;
  const int K = mp.n_phases();
  for (int k = 0; k < K; ++k) {
    const nlp::Phase& ph = mp.phase(k);
    Eigen::MatrixXd P;
    if (phases[k].name == "lift") {
      P = lp.control_points(lift_x);
    } else {
      const bool pre = phases[k].name == "pre_lift";
      std::vector<Contact> targets;
      for (const Contact& x : tp.contacts[k])
        if (!is_seat_contact(x.name)) targets.push_back(x);
      targets.push_back(back_target(m, "back", pre ? tp.seats.initial : tp.seats.final));
      P = pre ? blended_path(m, targets, tp.start, qa, ph) : blended_path(m, targets, qb, tp.end, ph);
    }
    const double T = phases[k].name == "lift" && lift_solution ? lp.duration(lift_x) : phases[k].duration_initial;
    xs.push_back(ph.pack(P, Eigen::VectorXd::Constant(ph.decision().n_contacts(), c.beta_initial),
                         std::clamp(T, ph.settings().duration_min, ph.settings().duration_max)));
  }
  nlp::SolveResult start;
  start.x = mp.join(xs);
  start_peak_bound(mp, start.x);
  return start;
}

}  // namespace mcmotion::spt
