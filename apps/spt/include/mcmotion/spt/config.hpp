#pragma once
// The sitting pivot transfer study as data (paper §IV): subject, contact placements of Table IV-A,
// friction, α/β, the motion problem, solver and refinement settings (the library's own structs) and the
// scenario list. Read from and written to JSON (nlohmann-json) through one table of keys (visit_keys);
// unknown keys are errors, so a typo never silently falls back to a default.
#include <mcmotion/human/human_model.hpp>
#include <mcmotion/io/read_file.hpp>
#include <mcmotion/nlp/paper_terms.hpp>
#include <mcmotion/nlp/refine_options.hpp>
#include <mcmotion/nlp/solve_result.hpp>
#include <nlohmann/json.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace mcmotion::spt {

struct Placement {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< m, world (x forward, y left, z up)
  double yaw_deg = 0.0;                                ///< rotation about the vertical (Table IV-A θ_Z)
};

struct Scenario {
  std::string name;
  /// Constant knee torque, N·m, extension positive (both knees passive at this value); empty: healthy,
  /// knees actuated like every other joint. The model's knee coordinate is flexion-positive, so the
  /// prescribed Γ_knee is −knee_torque.
  std::optional<double> knee_torque;
  /// Joints without voluntary control besides the knees, at zero actuator torque: groups "ankles",
  /// "hips", "trunk", "knees" (then passive at 0 even without knee_torque) or coordinate names
  /// (docs/injury.md). Empty: the paper's scenarios.
  std::vector<std::string> passive;
};

/// The injury settings shared by the scenarios (the `injury` section, docs/injury.md).
struct InjuryConfig {
  /// Joint groups or coordinates with the published passive moments (human/passive_moments.hpp:
  /// Anderson & Pandy 1999 with Falisse et al. 2019's values), whether actuated, stimulated or passive.
  std::vector<std::string> passive_moments;
  double damping = 0.1;  ///< N·m·s/rad, of every passive moment (Falisse et al. 2019)
  /// Constant-torque rows the contacts cannot carry in the closed form (contact/constant_torque_rank.hpp):
  /// "hold" makes them trajectory constraints Γ_k = 0 (the limb moves as the underactuated mechanism it
  /// is), "refuse" rejects the scenario naming the joints.
  std::string uncarried = "hold";
  double held_tolerance = 0.0;  ///< N·m, |Γ_k − target| allowed at the samples for the held rows
};

/// One placement of the environment left to the optimizer (the `environment.parameters` section,
/// docs/injury.md): an offset θ in m from the configured placement, within [lower, upper] (which holds 0:
/// the initial guess sits on the configured placements), with the cost regularization · θ² (per m²).
struct EnvironmentParameter {
  double lower = 0.0, upper = 0.0;
  double regularization = 0.0;
};

/// One phase of the whole transfer (the `phases` section, docs/spt.md "The whole transfer").
struct PhaseConfig {
  std::string name;  ///< "pre_lift", "lift" or "post_lift", in this order
  /// Its contacts: of "right_foot", "left_foot", "right_hand", "left_hand", "initial_seat", "final_seat".
  /// A contact the next phase lacks is released at zero load where they meet; one it adds touches down.
  std::vector<std::string> contacts;
  double duration_min = 0.2, duration_max = 3.0, duration_initial = 0.6;  ///< s
  int control_points = 10;       ///< of its B-spline (degree spline.degree)
  int beta_control_points = 3;   ///< β_c(s) per contact (1: constant, as in the paper's lift)
  std::string knees = "fes";     ///< "fes": the scenario's knee torque; "passive": zero knee torque
};

/// The whole transfer: its phases and their switches.
struct TransferConfig {
  std::vector<PhaseConfig> phases = default_phases();
  /// N: a released (or landing) seat point's force within ±this along each world axis at the switch
  /// (nlp::Junction::release_tolerance; an exact zero does not exist under eqs. 8–13, docs/nlp.md "Phases")
  double release_tolerance = 2.0;
  /// "buttocks": each buttock's four corners on the seat; "buttocks_and_thighs": also each posterior thigh's
  std::string seat_patches = "buttocks";
  std::string continuity = "C2";  ///< "C2" (q̈, hence forces, continuous) or "C1" across the switches
  double total_duration_max = 10.0;  ///< s, bound on the sum of the durations

  static std::vector<PhaseConfig> default_phases() {
    const std::vector<std::string> limbs = {"right_foot", "left_foot", "right_hand", "left_hand"};
    auto with = [&](const char* seat) {
      std::vector<std::string> v = limbs;
      v.push_back(seat);
      return v;
    };
    PhaseConfig pre{"pre_lift", with("initial_seat"), 0.2, 3.0, 0.6, 10, 3, "fes"};
    PhaseConfig lift{"lift", limbs, 0.3, 6.0, 0.7, 11, 1, "fes"};
    PhaseConfig post{"post_lift", with("final_seat"), 0.2, 3.0, 0.6, 10, 3, "fes"};
    return {pre, lift, post};
  }
  static const std::vector<std::string>& contact_names() {
    static const std::vector<std::string> n = {"right_foot", "left_foot",    "right_hand",
                                               "left_hand",  "initial_seat", "final_seat"};
    return n;
  }
};

struct Config {
  // Subject
  double mass = 75.0, height = 1.75;
  std::string sex = "male";
  bool lock_head = true;  // the head moves with the torso (its 3 dof only carry their own torques)
  /// coordinate name -> torque limit (N·m) replacing the model's table strength (human::Subject)
  std::map<std::string, double> effort_override;
  // Table IV-A
  Placement right_foot{{0.0, -0.05, 0.0}, 0.0}, left_foot{{0.0, 0.05, 0.0}, 0.0};
  Placement right_hand{{-0.05, -0.35, 0.5}, 20.0}, left_hand{{-0.05, 0.35, 0.5}, -20.0};
  Placement initial_back{{-0.2, -0.2, 0.4}, 35.0}, final_back{{-0.2, 0.2, 0.4}, -35.0};
  /// m: the back may sit up to this far behind the back points when they are out of reach (a seat is a surface).
  double seat_depth = 0.3;
  /// m: where the initial guess puts the back behind those points (a comfortable knee angle for the subject).
  double back_shift_guess = 0.15;
  /// deg: how far the back frame may tilt (pitch or roll) on a seat. Table IV-A gives the back frames'
  /// position and heading only; a pelvis on a seat rocks (0: held level).
  double seat_tilt_deg = 0.0;
  /// "corners": each hand on the four corners of its palm patch (carries a couple, as a grip on a handle
  /// does); "centre": one point at the palm centre (no couple: the whole hand load acts 4.3 cm from the
  /// wrist centre, so the wrist and forearm torques carry its moment).
  std::string hand_points = "corners";
  /// "palm": the hand frame held with its full orientation (a palm flat on a support); "handle": the hand
  /// may turn about the handle, the palm's y axis (across the knuckles) along the Table IV-A heading: a
  /// grip on a bar fixes the hand's position and the bar's direction, not the wrist's pitch about it.
  /// The paper's subject holds handles (§IV-A); with "palm" both wrists sit at their extension limit all
  /// motion and Sc2/Sc3 are locally infeasible (docs/spt.md).
  std::string hand_grip = "handle";
  // Contacts: friction coefficients and α (eq. 10 weights) per point.
  double mu_feet = 0.8, mu_hands = 1.0, mu_seat = 0.5;
  double alpha_feet = 1.0, alpha_hands = 1.0, alpha_seat = 1.0;
  // Initial guess
  double beta_initial = 1.0, duration_initial = 1.5;
  double lift_height = 0.05;       ///< m, rise of the back frame at mid-motion in the initial guess
  bool rest_acceleration = false;  ///< also q̈ = 0 at both ends (static seat-off and seat-on)

  /// The motion problem with the paper's terms (nlp/paper_terms.hpp): spline and samples, β and T, cost
  /// weights (eq. 14), friction ε, torque-limit margin (the samples keep joint torques within (1 − margin)
  /// of their limits, so that they stay within them between the samples), placement band, threads and
  /// the interval pieces. Defaults: study_problem().
  mcmotion::nlp::PaperProblemSettings problem = study_problem();
  /// Ipopt: the Hessian ("auto", "exact", "limited-memory"), iterations, tolerances, further options by name
  /// (JSON strings, integers and reals; an integer for a real option is that real; an option Ipopt rejects
  /// fails the scenario) and the stalled-objective acceptance (nlp/stall_rule.hpp; 0 iterations: off, the
  /// default: with the exact Hessian every scenario meets Ipopt's own tests, docs/spt.md). Defaults:
  /// study_solver().
  mcmotion::nlp::SolverOptions solver = study_solver();
  /// Interval-mode refinement (nlp/refine_options.hpp): truncation tolerance, rounds, focus margin and
  /// per-term overrides for rows in other units (the placement band's are m and rad). Defaults: study_refine().
  mcmotion::nlp::RefineOptions refine = study_refine();

  /// largest violation on the fine grid (10x the samples) of any constraint, in its own unit (m or rad of
  /// contact placement, body-weight units of the friction rows, N·m of torque limits) for a scenario to be accepted
  double acceptable_violation = 0.02;
  bool warm_start = true;
  /// a warm start also takes the neighbour's (or the --initial file's) multipliers, carried row by row by
  /// name (nlp::carry_multipliers; also from the healthy case, whose knee torque-limit rows the passive
  /// cases lack), with Ipopt's warm_start_init_point and barrier 1e-6; without them, Sc6 from Sc7 ran into
  /// the 800-iteration limit twice, with them 586 iterations
  bool warm_start_multipliers = true;
  /// when a warm-started scenario fails, solve it again from the initial guess: "always", "never", or
  /// "unless_infeasible" (a locally infeasible warm start was never rescued by the guess in our runs, and
  /// the retries cost 380 s of a 668 s study)
  std::string retry_from_guess = "unless_infeasible";
  // Constraints between the samples (docs/interval.md): "grid" or "interval" evaluation of the listed terms.
  std::string evaluation = "grid";
  /// the placement band over pieces bounds the hands' and feet's drift between the exact rows everywhere
  std::vector<std::string> interval_terms = {"torque_limit", "contact_placement_band"};
  /// The whole transfer (pre-lift, lift, post-lift): run by `mcmotion-spt --transfer` (scripts/main.sh).
  TransferConfig transfer;
  InjuryConfig injury;
  /// Weight of ∫ Σ_hands |F_hand / BW|² dt (the hands' resultant forces in body weights; BW²·s): beside
  /// eq. 14, 0 by default.
  double hand_force_weight = 0.0;
  /// Weight w of the peak-hand-force epigraph: a parameter z >= |F_hand(t) / BW|² for both hands at every
  /// sample (the rows checked everywhere), with the cost w z beside eq. 14 (0: off, the default).
  double peak_hand_force_weight = 0.0;
  /// The placements the optimizer chooses in the lift study (spt/objectives.hpp): "handles_x", "handles_z"
  /// (both handles forward, up), "handles_y" (the handles apart, symmetrically), "final_seat_y",
  /// "final_seat_z" (the target seat sideways, up). Empty: the placements are fixed (the paper).
  std::map<std::string, EnvironmentParameter> environment;
  /// The names `environment` accepts.
  static const std::vector<std::string>& environment_parameter_names() {
    static const std::vector<std::string> n = {"handles_x", "handles_y", "handles_z", "final_seat_y", "final_seat_z"};
    return n;
  }
  std::vector<Scenario> scenarios = {{"Sc1", std::nullopt, {}}, {"Sc2", 0.0, {}},  {"Sc3", 10.0, {}},
                                     {"Sc4", 20.0, {}},         {"Sc5", 30.0, {}}, {"Sc6", 40.0, {}},
                                     {"Sc7", 50.0, {}}};

  static mcmotion::nlp::PaperProblemSettings study_problem() {
    mcmotion::nlp::PaperProblemSettings s;
    s.degree = 5, s.n_ctrl = 11, s.nodes_per_span = 3;
    s.duration_min = 0.3, s.duration_max = 6.0;
    s.threads = 2;
    s.torque_limit_margin = 0.1;
    s.placement_band = 0.01;     // m and rad: hands and feet within this of their placements at the other Gauss nodes
    s.placement_at_ends = true;  // the end postures are unknowns: hands and feet on their placements there too
    /// Chebyshev pieces: ~50x smaller truncation on the same pieces than Taylor, and none left above the
    /// tolerance on Sc4-Sc6 where Taylor left some
    s.interval_polynomial = mcmotion::nlp::IntervalPolynomial::Chebyshev;
    s.interval_equality_tolerance = 0.01;
    return s;
  }
  static mcmotion::nlp::SolverOptions study_solver() {
    mcmotion::nlp::SolverOptions s;
    s.max_iterations = 800;
    s.stall_iterations = 0, s.stall_relative_change = 1e-5, s.stall_violation = 1e-6;  // Ipopt's own tests
    // The condensed KKT solver where it is built: the same iterations, 4.7x less KKT time on the study
    // (benchmarks/README.md, "KKT solver")
    s.kkt_solver = mcmotion::nlp::best_available_kkt_solver();
    return s;
  }
  static mcmotion::nlp::RefineOptions study_refine() {
    mcmotion::nlp::RefineOptions r;
    r.truncation_tolerance = 1e-2;  // N·m for torques
    r.max_rounds = 2;
    r.focus_margin = 2.0;  // N·m; the placement band's margin equals the band, so every span gets pieces
    r.term_truncation_tolerance = {{"contact_placement_band", 1e-4}};
    r.term_focus_margin = {{"contact_placement_band", 0.01}};
    return r;
  }

  /// Largest values accepted for sizes, counts and lengths: beyond them a run would allocate without
  /// bound or overflow (docs/reliability.md); every real must also be finite.
  static constexpr double kMaxKneeTorque = 1000.0;  ///< N·m
  static constexpr double kMaxDistance = 100.0;     ///< m: contact positions from the origin
  static constexpr double kMaxSeatDepth = 2.0;      ///< m
  static constexpr double kMaxFriction = 100.0;
  static constexpr int kMaxControlPoints = 200, kMaxThreads = 256, kMaxIterations = 1000000, kMaxRefinements = 20;

  void validate() const {
    auto need = [](bool ok, const std::string& what) {
      if (!ok) throw std::invalid_argument("spt config: " + what);
    };
    auto finite = [](double x) { return std::isfinite(x); };
    const auto& p = problem;
    mcmotion::human::Subject subject;
    subject.mass = mass, subject.height = height;
    try {
      mcmotion::human::check_subject(subject);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("spt config: subject.mass/height: ") + e.what());
    }
    for (const auto& [name, limit] : effort_override)
      need(limit > 0 && finite(limit), "subject.effort_override of '" + name + "' must be positive and finite");
    need(sex == "male" || sex == "female", "subject sex must be \"male\" or \"female\"");
    const std::pair<const char*, const Placement*> placements[] = {
        {"right_foot", &right_foot}, {"left_foot", &left_foot},       {"right_hand", &right_hand},
        {"left_hand", &left_hand},   {"initial_back", &initial_back}, {"final_back", &final_back}};
    for (const auto& [key, pl] : placements)
      need(pl->position.allFinite() && pl->position.norm() <= kMaxDistance && finite(pl->yaw_deg) &&
               std::abs(pl->yaw_deg) <= 360.0,
           std::string("contacts.") + key + ": position within 100 m of the origin and yaw_deg in [-360, 360]");
    need(seat_depth >= 0 && seat_depth <= kMaxSeatDepth && back_shift_guess >= 0 && back_shift_guess <= seat_depth,
         "contacts: need 0 <= back_shift_guess <= seat_depth <= 2 m");
    need(seat_tilt_deg >= 0 && seat_tilt_deg < 90, "contacts.seat_tilt_deg must be in [0, 90)");
    need(mu_feet > 0 && mu_hands > 0 && mu_seat > 0 && mu_feet <= kMaxFriction && mu_hands <= kMaxFriction &&
             mu_seat <= kMaxFriction,
         "friction coefficients must be in (0, 100]");
    need(alpha_feet > 0 && alpha_hands > 0 && alpha_seat > 0 && finite(alpha_feet) && finite(alpha_hands) &&
             finite(alpha_seat),
         "alpha must be positive and finite");
    for (const auto& [key, pl] : {std::pair<const char*, const Placement*>{"initial_back", &initial_back},
                                  {"final_back", &final_back}})
      need(pl->position.z() > 0.0, std::string("contacts.") + key + ": the seat's height z = " +
                                       std::to_string(pl->position.z()) + " m is not above the floor (z = 0)");
    validate_transfer();
    need(std::isfinite(injury.damping) && injury.damping >= 0.0 && injury.damping <= 100.0,
         "injury.damping must be in [0, 100] N.m.s/rad");
    need(injury.uncarried == "hold" || injury.uncarried == "refuse",
         "injury.uncarried must be \"hold\" or \"refuse\", not \"" + printable(injury.uncarried) + "\"");
    need(std::isfinite(injury.held_tolerance) && injury.held_tolerance >= 0.0 && injury.held_tolerance <= 1000.0,
         "injury.held_tolerance must be in [0, 1000] N.m");
    need(std::isfinite(hand_force_weight) && hand_force_weight >= 0.0,
         "cost.hand_force must be >= 0 and finite, not " + std::to_string(hand_force_weight));
    need(std::isfinite(peak_hand_force_weight) && peak_hand_force_weight >= 0.0,
         "cost.peak_hand_force must be >= 0 and finite, not " + std::to_string(peak_hand_force_weight));
    validate_environment();
    for (const auto& n : injury.passive_moments)
      need(safe_key(n), "injury.passive_moments: '" + printable(n) + "' is not a joint group or coordinate name");
    need(hand_points == "corners" || hand_points == "centre",
         "contacts.hand_points must be \"corners\" or \"centre\", not \"" + hand_points + "\"");
    need(hand_grip == "palm" || hand_grip == "handle",
         "contacts.hand_grip must be \"palm\" or \"handle\", not \"" + hand_grip + "\"");
    need(p.beta_min > 0 && p.beta_max >= p.beta_min && finite(p.beta_max) && beta_initial >= p.beta_min &&
             beta_initial <= p.beta_max,
         "beta bounds/initial value");
    need(p.beta_control_points >= 1 && p.beta_control_points <= 20, "beta.control_points must be in 1..20");
    try {
      mcmotion::nlp::check_paper_terms(p);  // cost weights, friction ε, torque margin, band
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("spt config: ") + e.what());
    }
    need(p.degree >= 3 && p.degree <= 7, "spline degree must be in 3..7 (jerk and zero end accelerations)");
    need(p.n_ctrl >= p.degree + 5 && p.n_ctrl <= kMaxControlPoints,
         "spline.control_points must be in degree + 5 (the ends tie 2 or 3 control points each) .. 200");
    need(p.nodes_per_span >= 1 && p.nodes_per_span <= 8, "nodes_per_span must be in 1..8");
    need(p.duration_min > 0 && p.duration_max >= p.duration_min && finite(p.duration_max) &&
             duration_initial >= p.duration_min && duration_initial <= p.duration_max,
         "duration bounds/initial value");
    need(lift_height >= 0 && lift_height <= 1.0, "guess.lift_height must be in [0, 1] m");
    need(p.threads >= 1 && p.threads <= kMaxThreads, "solver.threads must be in 1..256");
    need(solver.max_iterations >= 1 && solver.max_iterations <= kMaxIterations,
         "solver.max_iterations must be in 1..1000000");
    need(solver.tolerance > 0 && finite(solver.tolerance) && solver.acceptable_tolerance > 0 &&
             finite(solver.acceptable_tolerance),
         "solver.tolerance and acceptable_tolerance must be positive and finite");
    need(solver.stall_iterations >= 0 && solver.stall_relative_change >= 0 && solver.stall_violation >= 0,
         "solver.stall_iterations, stall_relative_change and stall_violation must be >= 0");
    need(acceptable_violation >= 0 && finite(acceptable_violation), "solver.acceptable_violation must be >= 0");
    need(retry_from_guess == "always" || retry_from_guess == "never" || retry_from_guess == "unless_infeasible",
         "solver.retry_from_guess must be \"always\", \"never\" or \"unless_infeasible\"");
    need(evaluation == "grid" || evaluation == "interval", "constraints.evaluation must be \"grid\" or \"interval\"");
    const auto& terms = constraint_terms();
    std::string known;
    for (const auto& t : terms) known += (known.empty() ? "" : ", ") + t;
    auto is_term = [&](const std::string& t) { return std::find(terms.begin(), terms.end(), t) != terms.end(); };
    for (const auto& t : interval_terms)
      need(is_term(t), "constraints.interval_terms: no constraint term called '" + printable(t) + "' (" + known + ")");
    try {  // the library's own check (solve_refined makes it too), named by the configuration's keys
      refine.check_term_names(terms);
    } catch (const std::invalid_argument& e) {
      static const std::string library = "refine options: ";
      std::string m = e.what();
      if (m.rfind(library, 0) == 0) m.replace(0, library.size(), "constraints.");
      need(false, printable(m));
    }
    for (const auto& [name, limit] : effort_override)
      need(safe_key(name), "subject.effort_override: '" + printable(name) +
                               "' is not a coordinate name (1 to 64 letters, digits, '_' or '-')");
    auto option_names = [&](const auto& options) {
      for (const auto& [k, v] : options)
        need(safe_key(k), "solver.ipopt_options: '" + printable(k) +
                              "' is not an Ipopt option name (1 to 64 letters, digits, '_' or '-')");
    };
    option_names(solver.string_options), option_names(solver.integer_options), option_names(solver.numeric_options);
    need(
        evaluation == "grid" || p.placement_band > 0 ||
            std::find(interval_terms.begin(), interval_terms.end(), "contact_placement_band") == interval_terms.end(),
        "constraints.interval_terms lists contact_placement_band but placement_band is 0 (no band to put over pieces)");
    need(p.interval_pieces >= 1 && p.interval_pieces <= 16, "constraints.interval_pieces must be in 1..16");
    need(refine.truncation_tolerance > 0 && finite(refine.truncation_tolerance) && refine.max_rounds >= 0 &&
             refine.max_rounds <= kMaxRefinements && p.interval_equality_tolerance >= 0 &&
             finite(p.interval_equality_tolerance) && finite(refine.focus_margin),
         "constraints: truncation_tolerance > 0, max_refinements in 0..20 and equality_tolerance >= 0");
    for (const auto& [k, v] : refine.term_truncation_tolerance)
      need(v > 0 && std::isfinite(v), "constraints.term_truncation_tolerance." + k + " must be > 0");
    for (const auto& [k, v] : refine.term_focus_margin)
      need(std::isfinite(v), "constraints.term_focus_margin." + k + " must be finite");
    need(!scenarios.empty(), "no scenario");
    std::set<std::string> names;
    for (std::size_t i = 0; i < scenarios.size(); ++i) {
      const Scenario& sc = scenarios[i];
      const std::string where = "scenarios[" + std::to_string(i) + "]";
      need(safe_file_name(sc.name), where + ".name '" + printable(sc.name) +
                                        "': 1 to 64 letters, digits, '_', '-' or '.' (not first), since it names "
                                        "the scenario's files");
      need(names.insert(sc.name).second, where + ".name '" + sc.name + "' is used twice");
      need(!sc.knee_torque || (std::isfinite(*sc.knee_torque) && std::abs(*sc.knee_torque) <= kMaxKneeTorque),
           where + " (" + sc.name + ").knee_torque must be finite and within ±1000 N·m");
      for (const auto& n : sc.passive)
        need(safe_key(n), where + " (" + sc.name + ").passive: '" + printable(n) +
                              "' is not a joint group or coordinate name");
    }
  }

  /// The `environment.parameters` section: known names, bounds [lower, upper] within ±1 m that hold 0,
  /// regularization >= 0 and finite.
  void validate_environment() const {
    const auto& names = environment_parameter_names();
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    for (const auto& [name, e] : environment) {
      const std::string where = "spt config: environment.parameters." + printable(name);
      if (std::find(names.begin(), names.end(), name) == names.end())
        throw std::invalid_argument("spt config: environment.parameters: no parameter called '" + printable(name) +
                                    "' (" + known + ")");
      if (!(e.lower <= e.upper) || std::isnan(e.lower) || std::isnan(e.upper))
        throw std::invalid_argument(where + ": empty bounds [" + std::to_string(e.lower) + ", " +
                                    std::to_string(e.upper) + "]: need lower <= upper");
      if (!(e.lower <= 0.0 && e.upper >= 0.0 && e.lower >= -1.0 && e.upper <= 1.0))
        throw std::invalid_argument(where + ": bounds [" + std::to_string(e.lower) + ", " + std::to_string(e.upper) +
                                    "] m must hold 0 (the configured placement) and lie within [-1, 1] m");
      if (!(std::isfinite(e.regularization) && e.regularization >= 0.0))
        throw std::invalid_argument(where + ".regularization must be >= 0 and finite");
    }
  }

  /// The `phases` section (TransferConfig): the three phases by name and in order, their contacts (known,
  /// once each, a seat only in its own phases, none empty), durations that can hold a motion, sizes.
  void validate_transfer() const {
    auto need = [](bool ok, const std::string& what) {
      if (!ok) throw std::invalid_argument("spt config: phases." + what);
    };
    const auto& t = transfer;
    static const char* order[3] = {"pre_lift", "lift", "post_lift"};
    need(t.phases.size() == 3, "list: the whole transfer has 3 phases (pre_lift, lift, post_lift), not " +
                                   std::to_string(t.phases.size()));
    double min_sum = 0.0;
    for (std::size_t k = 0; k < t.phases.size(); ++k) {
      const PhaseConfig& ph = t.phases[k];
      const std::string where = "list[" + std::to_string(k) + "]";
      need(ph.name == order[k], where + ".name: '" + printable(ph.name) + "' out of order: phase " +
                                    std::to_string(k) + " is '" + order[k] +
                                    "' (the transfer is pre_lift, lift, post_lift)");
      need(!ph.contacts.empty(), where + ".contacts: the phase '" + ph.name + "' has no contacts");
      std::set<std::string> seen;
      for (const auto& n : ph.contacts) {
        const auto& known = TransferConfig::contact_names();
        need(std::find(known.begin(), known.end(), n) != known.end(),
             where + ".contacts: no contact called '" + printable(n) +
                 "' (right_foot, left_foot, right_hand, left_hand, initial_seat, final_seat)");
        need(seen.insert(n).second, where + ".contacts: '" + n + "' is listed twice");
      }
      const bool has_initial = seen.count("initial_seat"), has_final = seen.count("final_seat");
      need(!(k == 0 && !has_initial), where + ".contacts: the pre-lift starts seated: it needs 'initial_seat'");
      need(!(k == 2 && !has_final), where + ".contacts: the post-lift ends seated: it needs 'final_seat'");
      need(!(k > 0 && has_initial), where + ".contacts: 'initial_seat' is left at seat-off (pre_lift only)");
      need(!(k < 2 && has_final), where + ".contacts: 'final_seat' is reached at seat-on (post_lift only)");
      need(std::isfinite(ph.duration_min) && std::isfinite(ph.duration_max) && ph.duration_min >= 0.05 &&
               ph.duration_max >= ph.duration_min && ph.duration_max <= 60.0,
           where + ".duration: need 0.05 s <= min <= max <= 60 s (a phase shorter than 0.05 s cannot hold a "
                   "motion of the body), not [" +
               std::to_string(ph.duration_min) + ", " + std::to_string(ph.duration_max) + "]");
      need(std::isfinite(ph.duration_initial) && ph.duration_initial >= ph.duration_min &&
               ph.duration_initial <= ph.duration_max,
           where + ".duration.initial must lie within [min, max]");
      need(ph.control_points >= problem.degree + 5 && ph.control_points <= kMaxControlPoints,
           where + ".control_points must be in spline.degree + 5 .. 200");
      need(ph.beta_control_points >= 1 && ph.beta_control_points <= 20, where + ".beta_control_points must be in 1..20");
      need(ph.knees == "fes" || ph.knees == "passive",
           where + ".knees must be \"fes\" or \"passive\", not \"" + printable(ph.knees) + "\"");
      min_sum += ph.duration_min;
    }
    need(std::isfinite(t.release_tolerance) && t.release_tolerance >= 0.0 && t.release_tolerance <= 1000.0,
         "release_tolerance must be in [0, 1000] N");
    need(t.seat_patches == "buttocks" || t.seat_patches == "buttocks_and_thighs",
         "seat_patches must be \"buttocks\" or \"buttocks_and_thighs\", not \"" + printable(t.seat_patches) + "\"");
    need(t.continuity == "C1" || t.continuity == "C2",
         "continuity must be \"C1\" or \"C2\", not \"" + printable(t.continuity) + "\"");
    need(std::isfinite(t.total_duration_max) && t.total_duration_max >= min_sum && t.total_duration_max <= 180.0,
         "total_duration_max: " + std::to_string(t.total_duration_max) +
             " s cannot hold the phases' shortest durations (their sum: " + std::to_string(min_sum) +
             " s) or exceeds 180 s");
  }

  /// The study's constraint terms (MotionProblem term names): what interval_terms and the term_* maps name.
  /// The last two are conditional: held_torque where a scenario holds rows the contacts cannot carry,
  /// hand_peak with cost.peak_hand_force.
  static const std::vector<std::string>& constraint_terms() {
    static const std::vector<std::string> t = {"torque_limit", "contact_placement_band", "friction",
                                               "contact_placement", "held_torque", "hand_peak"};
    return t;
  }
  /// A key of an open map (Ipopt option, coordinate): 1 to 64 of [A-Za-z0-9_-]; it ends up in case
  /// names, file names and scripts.
  static bool safe_key(const std::string& n) {
    return !n.empty() && n.size() <= 64 && std::all_of(n.begin(), n.end(), [](char c) {
      return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    });
  }
  /// A name usable as a file-name prefix in any folder: no path separator, no "..", nothing hidden.
  static bool safe_file_name(const std::string& n) {
    if (n.empty() || n.size() > 64 || n.front() == '.' || n.front() == '-') return false;
    return std::all_of(n.begin(), n.end(), [](char c) {
      return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
             c == '.';
    });
  }
  /// Bytes outside printable ASCII as \xNN, for messages about untrusted names.
  static std::string printable(const std::string& n) {
    std::string out;
    for (const unsigned char c : n) {
      if (c >= 0x20 && c < 0x7f) {
        out += static_cast<char>(c);
      } else {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\x%02x", c);
        out += buf;
      }
    }
    return out;
  }
};

/// "taylor" or "chebyshev" (constraints.interval_polynomial, --interval-polynomial).
mcmotion::nlp::IntervalPolynomial interval_polynomial_from(const std::string& name);

/// "auto", "exact" or "limited-memory" (solver.hessian, --hessian; nlp::HessianMode).
mcmotion::nlp::HessianMode hessian_mode_from(const std::string& name);

/// "mumps" or "condensed" (solver.kkt_solver, --kkt-solver; nlp::KktSolver).
mcmotion::nlp::KktSolver kkt_solver_from(const std::string& name);

namespace detail {
using json = nlohmann::json;

/// \brief Every configuration key once, as (section, key, field): the one table the reader, the writer and
/// the unknown-key check use (a new setting is its field and one line here).
template <class C, class F>
void visit_keys(C& c, F&& f) {
  auto& p = c.problem;
  f("subject", "mass", c.mass), f("subject", "height", c.height), f("subject", "sex", c.sex),
      f("subject", "lock_head", c.lock_head);
  f("subject", "effort_override", c.effort_override);
  f("contacts", "right_foot", c.right_foot), f("contacts", "left_foot", c.left_foot);
  f("contacts", "right_hand", c.right_hand), f("contacts", "left_hand", c.left_hand);
  f("contacts", "initial_back", c.initial_back), f("contacts", "final_back", c.final_back);
  f("contacts", "seat_depth", c.seat_depth), f("contacts", "back_shift_guess", c.back_shift_guess);
  f("contacts", "seat_tilt_deg", c.seat_tilt_deg), f("contacts", "hand_points", c.hand_points),
      f("contacts", "hand_grip", c.hand_grip);
  f("friction", "feet", c.mu_feet), f("friction", "hands", c.mu_hands), f("friction", "seat", c.mu_seat),
      f("friction", "unilateral_epsilon", p.unilateral_epsilon);
  f("alpha", "feet", c.alpha_feet), f("alpha", "hands", c.alpha_hands), f("alpha", "seat", c.alpha_seat);
  f("phases", "list", c.transfer.phases), f("phases", "release_tolerance", c.transfer.release_tolerance);
  f("phases", "seat_patches", c.transfer.seat_patches), f("phases", "continuity", c.transfer.continuity);
  f("phases", "total_duration_max", c.transfer.total_duration_max);
  f("beta", "optimize", p.optimize_beta), f("beta", "min", p.beta_min), f("beta", "max", p.beta_max);
  f("beta", "initial", c.beta_initial), f("beta", "control_points", p.beta_control_points);
  f("cost", "a", p.torque_weight), f("cost", "b", p.jerk_weight), f("cost", "c", p.duration_weight);
  f("cost", "hand_force", c.hand_force_weight), f("cost", "peak_hand_force", c.peak_hand_force_weight);
  f("environment", "parameters", c.environment);
  f("injury", "passive_moments", c.injury.passive_moments), f("injury", "damping", c.injury.damping);
  f("injury", "uncarried", c.injury.uncarried), f("injury", "held_tolerance", c.injury.held_tolerance);
  f("spline", "degree", p.degree), f("spline", "control_points", p.n_ctrl),
      f("spline", "nodes_per_span", p.nodes_per_span);
  f("duration", "min", p.duration_min), f("duration", "max", p.duration_max),
      f("duration", "initial", c.duration_initial);
  f("guess", "lift_height", c.lift_height);
  f("boundary", "rest_acceleration", c.rest_acceleration);
  f("solver", "max_iterations", c.solver.max_iterations), f("solver", "tolerance", c.solver.tolerance);
  f("solver", "hessian", c.solver.hessian), f("solver", "kkt_solver", c.solver.kkt_solver);
  f("solver", "acceptable_tolerance", c.solver.acceptable_tolerance), f("solver", "ipopt_options", c.solver);
  f("solver", "stall_iterations", c.solver.stall_iterations),
      f("solver", "stall_relative_change", c.solver.stall_relative_change);
  f("solver", "stall_violation", c.solver.stall_violation);
  f("solver", "acceptable_violation", c.acceptable_violation), f("solver", "threads", p.threads);
  f("solver", "warm_start", c.warm_start), f("solver", "warm_start_multipliers", c.warm_start_multipliers);
  f("solver", "retry_from_guess", c.retry_from_guess), f("solver", "torque_limit_margin", p.torque_limit_margin);
  f("constraints", "evaluation", c.evaluation), f("constraints", "interval_terms", c.interval_terms);
  f("constraints", "interval_pieces", p.interval_pieces),
      f("constraints", "interval_polynomial", p.interval_polynomial);
  f("constraints", "equality_tolerance", p.interval_equality_tolerance),
      f("constraints", "placement_band", p.placement_band);
  f("constraints", "truncation_tolerance", c.refine.truncation_tolerance),
      f("constraints", "max_refinements", c.refine.max_rounds);
  f("constraints", "focus_margin", c.refine.focus_margin);
  f("constraints", "term_truncation_tolerance", c.refine.term_truncation_tolerance);
  f("constraints", "term_focus_margin", c.refine.term_focus_margin);
}

void reject_unknown(const json& j, const std::set<std::string>& known, const std::string& where);

// Reading one value (`where` names it in errors; nlohmann's own errors are rethrown with it).
[[noreturn]] void bad_value(const std::string& where, const std::string& why);
template <typename T>
void read(const json& j, const std::string& where, T& value) {
  try {
    value = j.get<T>();
  } catch (const json::exception& e) {
    bad_value(where, std::string("wrong type (") + j.type_name() + "): " + e.what());
  }
}
/// A real must be a JSON number (not a bool, which nlohmann would convert).
void read(const json& j, const std::string& where, double& value);
/// An integer must be a JSON integer or an integral real within int's range: "degree": 5.9 was read
/// as 5 and "control_points": 4294967307 as 11.
void read(const json& j, const std::string& where, int& value);
void read(const json& j, const std::string& where, bool& value);
void read(const json& j, const std::string& where, std::string& value);
void read(const json& j, const std::string& where, std::vector<std::string>& value);
/// A name -> value object is merged into the defaults: a file that sets one term keeps the others.
void read(const json& j, const std::string& where, std::map<std::string, double>& value);
void read(const json& e, const std::string& where, Placement& p);
/// environment.parameters: name -> {"lower", "upper", "regularization"} (lower and upper required).
void read(const json& j, const std::string& where, std::map<std::string, EnvironmentParameter>& value);
/// phases.list: an array of {"name", "contacts", "duration": {"min", "max", "initial"}, "control_points",
/// "beta_control_points", "knees"}; absent keys of a phase keep the default phase of that name (or of
/// that position).
void read(const json& j, const std::string& where, std::vector<PhaseConfig>& phases);
void read(const json& j, const std::string& where, mcmotion::nlp::IntervalPolynomial& value);
void read(const json& j, const std::string& where, mcmotion::nlp::HessianMode& value);
void read(const json& j, const std::string& where, mcmotion::nlp::KktSolver& value);
/// solver.ipopt_options: JSON strings, integers and reals into the solver's typed option maps (checked
/// against Ipopt's registered options by check_config).
void read(const json& j, const std::string& where, mcmotion::nlp::SolverOptions& so);

// Writing one value.
template <typename T>
json write(const T& value) {
  return json(value);
}
json write(const Placement& p);
json write(const std::map<std::string, EnvironmentParameter>& value);
json write(const std::vector<PhaseConfig>& phases);
json write(const mcmotion::nlp::IntervalPolynomial& v);
json write(const mcmotion::nlp::HessianMode& v);
json write(const mcmotion::nlp::KktSolver& v);
json write(const mcmotion::nlp::SolverOptions& so);
}  // namespace detail

/// \brief Reads a configuration; keys that are absent keep the paper's defaults.
Config config_from_json(const nlohmann::json& j);

/// \brief Parses JSON text strictly: nothing but blanks after the value, no key twice in an object
/// (nlohmann keeps the last), valid UTF-8. `source` names the text in the errors.
nlohmann::json parse_json_text(const std::string& text, const std::string& source);

/// \brief The text of a file; `what` names it in the errors ("spt config", "solution"). Only a regular
/// file of at most `max_bytes` is read (io::read_regular_file): a FIFO, /dev/zero or a path with a NUL
/// byte is refused before any read.
std::string read_text_file(const std::string& path, const std::string& what,
                           std::int64_t max_bytes = mcmotion::io::kMaxInputBytes);

/// \brief Parses a JSON file strictly (parse_json_text); `what` names it in the errors.
nlohmann::json read_json_file(const std::string& path, const std::string& what);

/// \brief A configuration from JSON text (`source` names it in the errors): parse, read, validate.
Config config_from_text(const std::string& text, const std::string& source);

Config load_config(const std::string& path);

/// \brief The configuration as JSON (written next to the results, so every run records its settings).
nlohmann::json config_to_json(const Config& c);

}  // namespace mcmotion::spt
