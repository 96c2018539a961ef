#pragma once
// One SPT scenario as a motion problem (paper §IV): the human model of the subject, both feet (four sole
// corners each) and both palms held on their Table IV-A placements during the lift phase, the back
// frame on the initial seat at t = 0 and on the final seat at t = T_f (rest to rest), knees passive at a
// constant torque (Sc2–Sc7) or actuated (Sc1). End postures come from the static posture solver; the
// initial guess from postures along a lifted path of the back frame, fitted by the spline.
#include <memory>
#include <tuple>

#include <mcmotion/mcmotion.hpp>
#include <mcmotion/nlp/paper_terms.hpp>
#include <mcmotion/nlp/posture.hpp>
#include <mcmotion/trajectory/fit.hpp>

#include "spt_config.hpp"

namespace spt {

inline mcmotion::SE3 placement_se3(const Placement& p) {
  return mcmotion::SE3(
      mcmotion::rotation_about_axis(Eigen::Vector3d(Eigen::Vector3d::UnitZ()), p.yaw_deg * M_PI / 180.0), p.position);
}

inline mcmotion::human::HumanModel build_human(const Config& c) {
  mcmotion::human::Subject s;
  s.mass = c.mass;
  s.height = c.height;
  s.sex = c.sex == "female" ? mcmotion::human::Sex::Female : mcmotion::human::Sex::Male;
  s.effort_override = c.effort_override;
  mcmotion::human::BuildOptions o;
  o.lock_head = c.lock_head;
  return mcmotion::human::build_model(s, o);
}

/// Names of the contacts, in the order of the problem (also the order of β).
inline const std::vector<std::string>& contact_names() {
  static const std::vector<std::string> n = {"right_foot", "left_foot", "right_hand", "left_hand"};
  return n;
}

/// Feet: the four sole corners; hands: the four palm-patch corners or one point at the palm centre
/// (`hand_points`). Palms face down on the handles: the handle pushes up along the palm's z axis; with
/// `hand_grip` = "handle" the hand may turn about the handle (the palm's y axis).
inline std::vector<mcmotion::Contact> build_contacts(const mcmotion::human::HumanModel& h, const Config& c) {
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

/// The back ("seat") frame on a placement, as a posture target (full orientation: the pelvis level).
inline mcmotion::Contact back_target(const mcmotion::Model& m, const std::string& name, const mcmotion::SE3& where) {
  return mcmotion::make_contact(m, name, "seat", {mcmotion::ContactPoint{}}, where, mcmotion::OrientationMatch::Yaw);
}

/// The sitting posture moved rigidly so that the back frame lands on `where` (the posture solver's start).
inline Eigen::VectorXd sitting_on(const mcmotion::human::HumanModel& h, const mcmotion::SE3& where) {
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

/// Arms set for palms down on handles beside the hips (upper arm down, elbow slightly bent, forearm
/// pronated, wrist extended): the posture solver's reference, so it picks this branch of the arm IK.
inline Eigen::VectorXd hands_on_handles(const mcmotion::human::HumanModel& h, Eigen::VectorXd q) {
  for (const std::string s : {"l_", "r_"}) {
    q[h.model.idx_v(s + "shoulder_abduction")] = 0.2;
    q[h.model.idx_v(s + "elbow")] = 0.5;
    q[h.model.idx_v(s + "pronation")] = 1.3;
    q[h.model.idx_v(s + "wrist")] = -1.0;
  }
  return q;
}

struct EndPostures {
  Eigen::VectorXd start, end;
  double back_shift = 0.0;  ///< m, how far behind the Table IV-A point the back sits (see solve_end_postures)
};

/// Static postures with hands and feet on their placements and the back on each seat, within the joint
/// ranges: the initial guess's end postures (the optimizer moves them). A seat is a surface: the back sits
/// `back_shift_guess` behind the configured back points (world −x), or at the nearest multiple of 5 mm
/// within [0, seat_depth] where both postures are reachable; the shift is reported. The final posture
/// starts from the mirror image of the initial one (Table IV-A is symmetric).
inline EndPostures solve_end_postures(const mcmotion::human::HumanModel& h,
                                      const std::vector<mcmotion::Contact>& contacts, const Config& c) {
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

/// Everything one scenario needs; the problem refers to `human.model`, so this is not copyable.
struct ScenarioProblem {
  mcmotion::human::HumanModel human;
  std::vector<mcmotion::Contact> contacts;
  EndPostures ends;
  std::unique_ptr<mcmotion::nlp::MotionProblem> problem;
  ScenarioProblem() = default;
  ScenarioProblem(const ScenarioProblem&) = delete;
  ScenarioProblem& operator=(const ScenarioProblem&) = delete;
};

/// Builds the scenario's problem. `ends` may be passed in (they do not depend on the knee torque).
inline std::unique_ptr<ScenarioProblem> build_scenario(const Config& c, const Scenario& sc,
                                                       const EndPostures* ends = nullptr) {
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
  std::vector<std::string> passive;
  Eigen::VectorXd targets(0);
  if (sc.knee_torque) {
    passive = {"l_knee", "r_knee"};
    targets = Eigen::Vector2d::Constant(-*sc.knee_torque);  // extension positive -> flexion-positive coordinate
  }
  out->problem = std::make_unique<mcmotion::nlp::MotionProblem>(m, out->contacts, passive, targets, c.problem, bc);
  mcmotion::nlp::add_paper_terms(*out->problem, c.problem);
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
  if (c.evaluation == "interval")
    for (const auto& name : c.interval_terms) out->problem->set_evaluation(name, mcmotion::nlp::Evaluation::Interval);
  return out;
}

/// Initial guess: postures with hands and feet on their placements along a path of the back frame from
/// the initial to the final seat (straight line lifted by `lift_height`·sin(πs), yaw interpolated),
/// fitted by the spline under the boundary conditions; β = beta_initial; T = duration_initial.
inline Eigen::VectorXd initial_guess(const ScenarioProblem& sp, const Config& c) {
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
  return x;
}

}  // namespace spt
