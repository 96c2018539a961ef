#pragma once
// A planar transfer in three contact phases, solved in seconds: a sagittal "sitter" (trunk on a planar
// floating base, one leg, one arm) seated on seat A with its foot on the floor and its hand on an armrest
// (phase 0, seated), lifts off seat A at zero load (phase 1, lifted: foot and hand only) and lands on
// seat B (phase 2, seated again), the knee held at a constant extension torque throughout (FES).
// Shared by the example (planar_phases.cpp), the tests (test_phases*.cpp) and the benchmark.
//
// The planar floating base is three joints (base_x, base_z prismatic, pitch revolute) held at zero
// torque by the force distribution: eq. 7 with Γ = 0 is exactly the balance of a floating base in the
// sagittal plane. The contacts hold the x and z world axes (position_mask), so no row is identically zero.
#include <mcmotion/mcmotion.hpp>
#include <mcmotion/nlp/motion_problem.hpp>
#include <mcmotion/nlp/paper_terms.hpp>
#include <mcmotion/nlp/posture.hpp>

namespace planar_phases {

inline constexpr double kSeatHeight = 0.45, kThigh = 0.45, kShank = 0.45, kTrunk = 0.5, kUpperArm = 0.3,
                        kForearm = 0.3;
inline const Eigen::Vector3d kSeatA(0.0, 0.0, kSeatHeight), kSeatB(-0.15, 0.0, kSeatHeight), kFoot(0.45, 0.0, 0.0),
    kHand(-0.05, 0.0, 0.40);

/// \param trunk_mass kg (another value: another model with the same coordinates)
inline mcmotion::Model model(double trunk_mass = 40.0) {
  using namespace mcmotion;
  ModelBuilder b("planar_sitter");
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
  auto limits = [](double lo, double hi, double effort) {
    return JointLimits{Eigen::VectorXd::Constant(1, lo), Eigen::VectorXd::Constant(1, hi),
                       Eigen::VectorXd::Constant(1, 6.0), Eigen::VectorXd::Constant(1, effort)};
  };
  auto rod = [](double m, double length) {  // a slender segment along its local z (−z for length < 0)
    return Inertia(m, Eigen::Vector3d(0, 0, length / 2),
                   Eigen::Vector3d(m * length * length / 12, m * length * length / 12, 1e-3).asDiagonal());
  };
  const Inertia tiny(0.1, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity() * 1e-3);
  const SE3 at_origin = SE3::Identity();
  auto along = [](double length) { return SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, length)); };
  int base = b.add_joint(0, JointModel::prismatic(x), at_origin, "base_x", "base_x_link", tiny, limits(-1, 1, 1e4));
  base = b.add_joint(base, JointModel::prismatic(z), at_origin, "base_z", "base_z_link", tiny, limits(0, 1.5, 1e4));
  const int trunk = b.add_joint(base, JointModel::revolute(y), at_origin, "pitch", "trunk", rod(trunk_mass, 0.6),
                                limits(-0.6, 1.2, 1e4));
  const int thigh = b.add_joint(trunk, JointModel::revolute(y), at_origin, "hip", "thigh", rod(8.0, kThigh),
                                limits(0.0, 2.8, 250.0));
  const int shank = b.add_joint(thigh, JointModel::revolute(y), along(kThigh), "knee", "shank", rod(4.0, kShank),
                                limits(0.05, 2.6, 150.0));
  // The arm hangs along its local −z (shoulder and elbow at 0: straight down along the trunk).
  const int upper = b.add_joint(trunk, JointModel::revolute(y), along(kTrunk), "shoulder", "upper_arm",
                                rod(2.0, -kUpperArm), limits(-3.0, 3.0, 250.0));
  const int fore = b.add_joint(upper, JointModel::revolute(y), along(-kUpperArm), "elbow", "forearm",
                               rod(1.5, -kForearm), limits(-2.8, 0.1, 250.0));
  // Contact frames: z is the contact normal, up when the segment hangs down.
  b.add_frame("buttock", trunk, at_origin);
  b.add_frame("foot", shank, SE3(rotation_about_axis(y, M_PI), Eigen::Vector3d(0, 0, kShank)));
  b.add_frame("hand", fore, along(-kForearm));
  return b.build();
}

/// A contact of one point holding the x and z world axes (planar), any orientation.
inline mcmotion::Contact contact(const mcmotion::Model& m, const std::string& name, const std::string& frame,
                                 const Eigen::Vector3d& where, double mu) {
  using namespace mcmotion;
  Contact c = make_contact(m, name, frame, {ContactPoint{Eigen::Vector3d::Zero(), mu, 1.0}},
                           SE3(Eigen::Matrix3d::Identity(), where), OrientationMatch::None);
  c.position_mask << true, false, true;
  return c;
}

struct Contacts {
  mcmotion::Contact seat_a, seat_b, foot, hand;
};
inline Contacts contacts(const mcmotion::Model& m) {
  return {contact(m, "seat_a", "buttock", kSeatA, 0.8), contact(m, "seat_b", "buttock", kSeatB, 0.8),
          contact(m, "foot", "foot", kFoot, 0.8), contact(m, "hand", "hand", kHand, 1.0)};
}

inline std::vector<std::string> constant_torque() { return {"base_x", "base_z", "pitch", "knee"}; }
/// Γ of the constant-torque coordinates: the base free (0), the knee at `knee_torque` N·m of extension
/// (the knee coordinate is flexion-positive).
inline Eigen::VectorXd targets(double knee_torque) { return Eigen::Vector4d(0, 0, 0, -knee_torque); }

/// A posture on `seat` that the foot and the hand alone hold at rest (the seat touching, unloaded: where a
/// release at zero load or an unloaded landing can happen), found from a lean of `pitch`.
inline Eigen::VectorXd unloaded_posture(const mcmotion::Model& m, const Contacts& c, const mcmotion::Contact& seat,
                                        double pitch, double knee_torque) {
  Eigen::VectorXd ref(m.nv());
  ref << seat.world_T_environment.translation.x(), kSeatHeight, pitch, M_PI / 2 - pitch, M_PI / 2, -0.3, -0.2;
  mcmotion::nlp::PostureOptions o;
  o.regularization = 1e-3;
  mcmotion::nlp::StaticBalance b;
  b.contacts = {c.foot, c.hand};
  b.constant_torque = constant_torque();
  b.targets = targets(knee_torque);
  o.balance = b;
  const auto r = mcmotion::nlp::solve_posture(m, {seat, c.foot, c.hand}, ref, ref, o);
  if (!r.converged) throw std::runtime_error("planar_phases: no unloaded posture on " + seat.name + " (" + r.message + ")");
  return r.q;
}

/// A seated posture on `seat` (foot and hand on their placements), leaning forward by about `pitch`.
inline Eigen::VectorXd seated_posture(const mcmotion::Model& m, const Contacts& c, const mcmotion::Contact& seat,
                                      double pitch) {
  Eigen::VectorXd ref(m.nv());
  ref << seat.world_T_environment.translation.x(), kSeatHeight, pitch, M_PI / 2 - pitch, M_PI / 2, -0.3, -0.2;
  mcmotion::nlp::PostureOptions o;
  o.regularization = 1e-2;
  const auto r = mcmotion::nlp::solve_posture(m, {seat, c.foot, c.hand}, ref, ref, o);
  if (!r.converged) throw std::runtime_error("planar_phases: no seated posture (" + r.message + ")");
  return r.q;
}

struct Problem {
  std::unique_ptr<mcmotion::nlp::MotionProblem> problem;
  Eigen::VectorXd qa, qb;  ///< seated postures on seat A (start) and seat B (end)
};

/// The three-phase problem (`phases` = 3), or its first `phases` phases (1: seated only; 2: seated then
/// lifted, ending anywhere in the air). The start posture is fixed on seat A at rest, the end (with three
/// phases) on seat B at rest; junction 0 releases seat A at zero load, junction 1 lands on seat B, unloaded.
inline Problem problem(double knee_torque, mcmotion::nlp::PaperProblemSettings settings, int phases = 3,
                       mcmotion::nlp::Continuity continuity = mcmotion::nlp::Continuity::C2,
                       double release_tolerance = 2.0) {
  using namespace mcmotion;
  const Model m = model();
  const Contacts c = contacts(m);
  Problem out;
  out.qa = seated_posture(m, c, c.seat_a, 0.35);
  out.qb = seated_posture(m, c, c.seat_b, 0.35);
  const int nv = m.nv();
  std::vector<CoordinateConditions> first(nv), middle, last(nv);
  for (int j = 0; j < nv; ++j) {
    first[j].start = {out.qa[j], true, true};
    last[j].end = {out.qb[j], true, true};
  }
  settings.placement_at_ends = false;  // the fixed postures hold the ends; touch-downs hold their own start
  const std::vector<Contact> seated_a{c.seat_a, c.foot, c.hand}, lifted{c.foot, c.hand}, seated_b{c.seat_b, c.foot,
                                                                                                    c.hand};
  if (phases == 1) first = [&] {  // one seated phase from A to A at rest
      auto bc = first;
      for (int j = 0; j < nv; ++j) bc[j].end = {out.qa[j], true, true};
      return bc;
    }();
  out.problem = std::make_unique<nlp::MotionProblem>(m, seated_a, constant_torque(), targets(knee_torque), settings,
                                                     first);
  nlp::add_paper_terms(out.problem->phase(0), settings);
  if (phases >= 2) {
    nlp::Junction seat_off;
    seat_off.continuity = continuity;
    seat_off.release = {"seat_a"};
    seat_off.release_tolerance = release_tolerance;
    nlp::Phase& lift = out.problem->add_phase(seat_off, m, lifted, constant_torque(), targets(knee_torque), settings,
                                              phases == 2 ? std::vector<CoordinateConditions>() : middle);
    nlp::add_paper_terms(lift, settings);
  }
  if (phases >= 3) {
    nlp::Junction seat_on;
    seat_on.continuity = continuity;
    seat_on.touch_down = {"seat_b"};
    seat_on.touch_down_unloaded = true;
    seat_on.release_tolerance = release_tolerance;
    nlp::Phase& land =
        out.problem->add_phase(seat_on, m, seated_b, constant_torque(), targets(knee_torque), settings, last);
    nlp::add_paper_terms(land, settings);
  }
  return out;
}

/// Settings of the example: degree 5, 12 control points and 3 Gauss nodes per span in each phase, contacts
/// exact at the middle node of each span and within ±5 mm at the others; phase durations in [0.2, 3] s.
inline mcmotion::nlp::PaperProblemSettings default_settings() {
  mcmotion::nlp::PaperProblemSettings s;
  s.degree = 5;
  s.n_ctrl = 12;
  s.nodes_per_span = 3;
  s.duration_min = 0.2;
  s.duration_max = 3.0;
  s.beta_min = 0.05;
  s.beta_max = 20.0;
  s.beta_control_points = 3;  // β(s): the seat's weight can grow towards its release
  return s;
}

/// The pelvis from posture `from` to posture `to` along an arc `lift` m high (from seat A to seat B), foot
/// and hand on their placements: n control points by inverse kinematics.
inline Eigen::MatrixXd pelvis_path(const mcmotion::Model& m, const Contacts& c, const Eigen::VectorXd& from,
                                   const Eigen::VectorXd& to, const mcmotion::Contact& seat_from,
                                   const mcmotion::Contact& seat_to, double lift, int n) {
  Eigen::MatrixXd P(m.nv(), n);
  Eigen::VectorXd q = from;
  for (int i = 0; i < n; ++i) {
    const double w = double(i) / (n - 1);
    mcmotion::Contact pelvis = seat_from;
    pelvis.name = "pelvis";
    pelvis.world_T_environment.translation = (1 - w) * seat_from.world_T_environment.translation +
                                             w * seat_to.world_T_environment.translation +
                                             Eigen::Vector3d(0, 0, lift * std::sin(M_PI * w));
    q = mcmotion::nlp::solve_posture(m, {pelvis, c.foot, c.hand}, q, (1 - w) * from + w * to).q;
    P.col(i) = q;
  }
  return P;
}

/// The lift alone, as a one-phase problem: from a posture on seat A held by the foot and the hand at rest
/// to such a posture on seat B at rest. Its solution warm-starts the middle phase of the transfer.
struct Lift {
  std::unique_ptr<mcmotion::nlp::MotionProblem> problem;
  Eigen::VectorXd from, to, x0;
};
inline Lift lift_problem(double knee_torque, mcmotion::nlp::PaperProblemSettings settings) {
  using namespace mcmotion;
  const Model m = model();
  const Contacts c = contacts(m);
  Lift out;
  out.from = unloaded_posture(m, c, c.seat_a, 0.6, knee_torque);
  out.to = unloaded_posture(m, c, c.seat_b, 0.4, knee_torque);
  std::vector<CoordinateConditions> bc(m.nv());
  for (int j = 0; j < m.nv(); ++j) {
    bc[j].start = {out.from[j], true, true};
    bc[j].end = {out.to[j], true, true};
  }
  settings.placement_at_ends = false;
  out.problem = std::make_unique<nlp::MotionProblem>(m, std::vector<Contact>{c.foot, c.hand}, constant_torque(),
                                                     targets(knee_torque), settings, bc);
  nlp::add_paper_terms(*out.problem, settings);
  const Eigen::MatrixXd P = pelvis_path(m, c, out.from, out.to, c.seat_a, c.seat_b, 0.05, settings.n_ctrl);
  out.x0 = out.problem->pack(P, Eigen::VectorXd::Ones(2), 1.0);
  return out;
}

/// Initial guess of the transfer: phase 0 leans forward on seat A from the seated posture into the lift's
/// start, phase 1 the lift (from `lift`'s solution when given, else along the arc), phase 2 sits back from
/// the lift's end on seat B; β = 1; durations 0.6, 1.0 (or the lift's), 0.6 s. With a lift solution, the
/// multipliers of the middle phase's rows come from it (MotionProblem::place_phase_solution).
inline mcmotion::nlp::SolveResult initial_guess(const Problem& p, Lift& lift,
                                                const mcmotion::nlp::SolveResult* lift_solution = nullptr) {
  using namespace mcmotion;
  nlp::MotionProblem& mp = *p.problem;
  const Model& m = mp.model();
  const Contacts c = contacts(m);
  const Eigen::VectorXd from[3] = {p.qa, lift.from, lift.to}, to[3] = {lift.from, lift.to, p.qb};
  const Contact* seats[3][2] = {{&c.seat_a, &c.seat_a}, {&c.seat_a, &c.seat_b}, {&c.seat_b, &c.seat_b}};
  const double durations[3] = {0.6, 1.0, 0.6}, lifts[3] = {0.0, 0.05, 0.0};
  std::vector<Eigen::VectorXd> xs;
  for (int k = 0; k < mp.n_phases(); ++k) {
    const nlp::Phase& ph = mp.phase(k);
    const Eigen::MatrixXd P = pelvis_path(m, c, from[k], to[k], *seats[k][0], *seats[k][1], lifts[k], ph.knots().n_ctrl());
    xs.push_back(ph.pack(P, Eigen::VectorXd::Ones(ph.decision().n_contacts()), durations[k]));
  }
  nlp::SolveResult start;
  start.x = mp.join(xs);
  if (lift_solution && mp.n_phases() > 1) start = mp.place_phase_solution(start, 1, *lift.problem, *lift_solution);
  return start;
}

}  // namespace planar_phases
