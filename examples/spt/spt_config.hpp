#pragma once
// The sitting pivot transfer study as data (paper §IV): subject, contact placements of Table IV-A,
// friction, α/β, cost weights, spline and grid, solver settings and the scenario list. Read from JSON
// (nlohmann-json); unknown keys are errors, so a typo never silently falls back to a default.
#include <nlohmann/json.hpp>

#include <Eigen/Core>
#include <algorithm>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace spt {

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
  double mu_feet = 0.8, mu_hands = 1.0;
  double alpha_feet = 1.0, alpha_hands = 1.0;
  // β: one weight per contact, optimized within bounds (paper §III-A).
  bool optimize_beta = true;
  double beta_min = 0.05, beta_max = 20.0, beta_initial = 1.0;
  int beta_control_points = 1;  ///< 1: constant β per contact; more: β_c(t) a B-spline (MotionProblemSettings)
  double unilateral_epsilon = 1.0;  ///< N, smallest normal force of a point
  /// the samples keep joint torques within (1 − margin) of their limits, so that they stay within the
  /// limits between the samples (checked on the fine grid)
  double torque_limit_margin = 0.1;
  // Cost (eq. 14)
  double a = 1e-2, b = 1e-5, c = 4.0;
  // Trajectory and samples
  int degree = 5, control_points = 11, nodes_per_span = 3;
  double duration_min = 0.3, duration_max = 6.0, duration_initial = 1.5;
  double lift_height = 0.05;        ///< m, rise of the back frame at mid-motion in the initial guess
  bool rest_acceleration = false;  ///< also q̈ = 0 at both ends (static seat-off and seat-on)
  // Solver
  int max_iterations = 800;
  double tolerance = 1e-6, acceptable_tolerance = 1e-4;
  /// largest violation on the fine grid (10x the samples) of any constraint, in its own unit (m or rad of
  /// contact placement, body-weight units of the friction rows, N·m of torque limits) for a scenario to be accepted
  double acceptable_violation = 0.02;
  /// further Ipopt options by name (JSON strings, integers and reals become string, integer and numeric
  /// options; an integer for a real option is that real); an option Ipopt rejects fails the scenario
  nlohmann::json ipopt_options = nlohmann::json::object();
  /// stalled-objective acceptance (nlp::SolverOptions): stop, accepted, at a feasible iterate (infeasibility
  /// <= stall_violation) once this many iterations have not lowered the best feasible cost by more than
  /// stall_relative_change (relative); 0: off (only Ipopt's own tests). The handle grip's optima are
  /// reached but not certified by Ipopt's tests (flapping multipliers, docs/spt.md)
  int stall_iterations = 30;
  double stall_relative_change = 1e-5, stall_violation = 1e-6;
  int threads = 2;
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
  // Constraints between the samples (issue 8): "grid" or "interval" evaluation of the listed terms.
  std::string evaluation = "grid";
  /// the placement band over pieces bounds the hands' and feet's drift between the exact rows everywhere
  std::vector<std::string> interval_terms = {"torque_limit", "contact_placement_band"};
  int interval_pieces = 1;                ///< pieces per knot span to start from
  /// how a piece's rows become polynomials: "taylor" (Taylor<Jet> series) or "chebyshev" (interpolation of
  /// the sample pipeline at Chebyshev nodes; nlp::IntervalPolynomial). Chebyshev: ~50x smaller truncation
  /// on the same pieces and no pieces left above the tolerance on Sc4-Sc6 where Taylor left some.
  std::string interval_polynomial = "chebyshev";
  double truncation_tolerance = 1e-2;     ///< in the rows' units (N·m for torques); pieces above are halved
  int max_refinements = 2;
  /// pieces only on the knot spans where an interval row comes within this of its bounds (rows' units, N·m
  /// for torques; re-checked after each solve); < 0: on every span
  double focus_margin = 2.0;
  /// per-term overrides of the two above for rows in other units (term name -> value): the placement band's
  /// rows are in m and rad; its focus margin equals the band, so every span gets pieces
  std::map<std::string, double> term_truncation_tolerance = {{"contact_placement_band", 1e-4}};
  std::map<std::string, double> term_focus_margin = {{"contact_placement_band", 0.01}};
  /// |residual| bound of an equality term (contact placement: m and rad) in interval mode
  double equality_tolerance = 0.01;
  /// m and rad: at the Gauss nodes without an exact placement row, hands and feet stay within this of their
  /// placements (0: off; see nlp::ContactPlacementBand)
  double placement_band = 0.01;
  std::vector<Scenario> scenarios = {{"Sc1", std::nullopt}, {"Sc2", 0.0},  {"Sc3", 10.0}, {"Sc4", 20.0},
                                     {"Sc5", 30.0},         {"Sc6", 40.0}, {"Sc7", 50.0}};

  void validate() const {
    auto need = [](bool ok, const std::string& what) {
      if (!ok) throw std::invalid_argument("spt config: " + what);
    };
    need(mass > 0 && height > 0, "subject mass and height must be positive");
    for (const auto& [name, limit] : effort_override) need(limit > 0, "subject.effort_override of '" + name + "' must be positive");
    need(sex == "male" || sex == "female", "subject sex must be \"male\" or \"female\"");
    need(seat_depth >= 0 && back_shift_guess >= 0 && back_shift_guess <= seat_depth, "contacts: need 0 <= back_shift_guess <= seat_depth");
    need(seat_tilt_deg >= 0 && seat_tilt_deg < 90, "contacts.seat_tilt_deg must be in [0, 90)");
    need(mu_feet > 0 && mu_hands > 0, "friction coefficients must be positive");
    need(alpha_feet > 0 && alpha_hands > 0, "alpha must be positive");
    need(hand_points == "corners" || hand_points == "centre", "contacts.hand_points must be \"corners\" or \"centre\", not \"" + hand_points + "\"");
    need(hand_grip == "palm" || hand_grip == "handle", "contacts.hand_grip must be \"palm\" or \"handle\", not \"" + hand_grip + "\"");
    need(beta_min > 0 && beta_max >= beta_min && beta_initial >= beta_min && beta_initial <= beta_max, "beta bounds/initial value");
    need(beta_control_points >= 1 && beta_control_points <= 20, "beta.control_points must be in 1..20");
    need(a >= 0 && b >= 0 && c >= 0, "cost weights must be non-negative");
    need(degree >= 3 && degree <= 7, "spline degree must be in 3..7 (jerk and zero end accelerations)");
    need(control_points >= degree + 5, "control_points must be at least degree + 5 (the ends tie 2 or 3 control points each)");
    need(nodes_per_span >= 1 && nodes_per_span <= 8, "nodes_per_span must be in 1..8");
    need(duration_min > 0 && duration_max >= duration_min && duration_initial >= duration_min && duration_initial <= duration_max,
         "duration bounds/initial value");
    need(threads >= 1, "threads must be >= 1");
    need(torque_limit_margin >= 0 && torque_limit_margin < 1, "solver.torque_limit_margin must be in [0, 1)");
    need(max_iterations >= 1, "max_iterations must be >= 1");
    need(stall_iterations >= 0 && stall_relative_change >= 0 && stall_violation >= 0,
         "solver.stall_iterations, stall_relative_change and stall_violation must be >= 0");
    need(retry_from_guess == "always" || retry_from_guess == "never" || retry_from_guess == "unless_infeasible",
         "solver.retry_from_guess must be \"always\", \"never\" or \"unless_infeasible\"");
    need(ipopt_options.is_object(), "solver.ipopt_options must be an object (name: value)");
    for (const auto& [k, v] : ipopt_options.items())
      need(v.is_string() || v.is_number(), "solver.ipopt_options." + k + " must be a string or a number");
    need(evaluation == "grid" || evaluation == "interval", "constraints.evaluation must be \"grid\" or \"interval\"");
    need(evaluation == "grid" || placement_band > 0 ||
             std::find(interval_terms.begin(), interval_terms.end(), "contact_placement_band") == interval_terms.end(),
         "constraints.interval_terms lists contact_placement_band but placement_band is 0 (no band to put over pieces)");
    need(interval_pieces >= 1 && interval_pieces <= 16, "constraints.interval_pieces must be in 1..16");
    need(interval_polynomial == "taylor" || interval_polynomial == "chebyshev", "constraints.interval_polynomial must be \"taylor\" or \"chebyshev\"");
    need(placement_band >= 0 && std::isfinite(placement_band), "constraints: placement_band must be >= 0");
    need(truncation_tolerance > 0 && max_refinements >= 0 && equality_tolerance >= 0,
         "constraints: truncation_tolerance > 0, max_refinements >= 0 and equality_tolerance >= 0");
    for (const auto& [k, v] : term_truncation_tolerance) need(v > 0 && std::isfinite(v), "constraints.term_truncation_tolerance." + k + " must be > 0");
    for (const auto& [k, v] : term_focus_margin) need(std::isfinite(v), "constraints.term_focus_margin." + k + " must be finite");
    need(!scenarios.empty(), "no scenario");
    std::set<std::string> names;
    for (const auto& s : scenarios) need(names.insert(s.name).second && !s.name.empty(), "scenario names must be unique and non-empty");
  }
};

namespace detail {
using json = nlohmann::json;

inline void reject_unknown(const json& j, const std::set<std::string>& known, const std::string& where) {
  if (!j.is_object()) throw std::invalid_argument("spt config: '" + where + "' must be an object");
  for (auto it = j.begin(); it != j.end(); ++it)
    if (!known.count(it.key())) throw std::invalid_argument("spt config: unknown key '" + where + "." + it.key() + "'");
}

template <typename T>
void get(const json& j, const char* key, T& value) {
  if (j.contains(key)) value = j.at(key).get<T>();
}
/// A name -> value object is merged into the defaults: a file that sets one term keeps the others.
inline void get(const json& j, const char* key, std::map<std::string, double>& value) {
  if (!j.contains(key)) return;
  if (!j.at(key).is_object()) throw std::invalid_argument(std::string("spt config: '") + key + "' must be an object (term: value)");
  for (const auto& [k, v] : j.at(key).items()) value[k] = v.get<double>();
}

inline void get_placement(const json& j, const char* key, Placement& p) {
  if (!j.contains(key)) return;
  const json& e = j.at(key);
  reject_unknown(e, {"position", "yaw_deg"}, std::string("contacts.") + key);
  if (e.contains("position")) {
    const auto v = e.at("position").get<std::vector<double>>();
    if (v.size() != 3) throw std::invalid_argument(std::string("spt config: contacts.") + key + ".position needs 3 numbers");
    p.position = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  get(e, "yaw_deg", p.yaw_deg);
}

inline json placement_json(const Placement& p) { return {{"position", {p.position.x(), p.position.y(), p.position.z()}}, {"yaw_deg", p.yaw_deg}}; }
}  // namespace detail

/// \brief Reads a configuration; keys that are absent keep the paper's defaults.
inline Config config_from_json(const nlohmann::json& j) {
  using detail::get;
  Config c;
  detail::reject_unknown(j, {"subject", "contacts", "friction", "alpha", "beta", "cost", "spline", "duration", "guess", "boundary", "solver", "constraints", "scenarios", "comment"}, "");
  if (j.contains("subject")) {
    const auto& s = j["subject"];
    detail::reject_unknown(s, {"mass", "height", "sex", "lock_head", "effort_override"}, "subject");
    get(s, "mass", c.mass), get(s, "height", c.height), get(s, "sex", c.sex), get(s, "lock_head", c.lock_head);
    get(s, "effort_override", c.effort_override);
  }
  if (j.contains("contacts")) {
    const auto& s = j["contacts"];
    detail::reject_unknown(s, {"right_foot", "left_foot", "right_hand", "left_hand", "initial_back", "final_back", "seat_depth", "back_shift_guess", "seat_tilt_deg", "hand_points", "hand_grip"}, "contacts");
    get(s, "seat_depth", c.seat_depth), get(s, "back_shift_guess", c.back_shift_guess), get(s, "hand_points", c.hand_points);
    get(s, "seat_tilt_deg", c.seat_tilt_deg), get(s, "hand_grip", c.hand_grip);
    detail::get_placement(s, "right_foot", c.right_foot), detail::get_placement(s, "left_foot", c.left_foot);
    detail::get_placement(s, "right_hand", c.right_hand), detail::get_placement(s, "left_hand", c.left_hand);
    detail::get_placement(s, "initial_back", c.initial_back), detail::get_placement(s, "final_back", c.final_back);
  }
  if (j.contains("friction")) {
    const auto& s = j["friction"];
    detail::reject_unknown(s, {"feet", "hands", "unilateral_epsilon"}, "friction");
    get(s, "feet", c.mu_feet), get(s, "hands", c.mu_hands), get(s, "unilateral_epsilon", c.unilateral_epsilon);
  }
  if (j.contains("alpha")) {
    const auto& s = j["alpha"];
    detail::reject_unknown(s, {"feet", "hands"}, "alpha");
    get(s, "feet", c.alpha_feet), get(s, "hands", c.alpha_hands);
  }
  if (j.contains("beta")) {
    const auto& s = j["beta"];
    detail::reject_unknown(s, {"optimize", "min", "max", "initial", "control_points"}, "beta");
    get(s, "optimize", c.optimize_beta), get(s, "min", c.beta_min), get(s, "max", c.beta_max), get(s, "initial", c.beta_initial);
    get(s, "control_points", c.beta_control_points);
  }
  if (j.contains("cost")) {
    const auto& s = j["cost"];
    detail::reject_unknown(s, {"a", "b", "c"}, "cost");
    get(s, "a", c.a), get(s, "b", c.b), get(s, "c", c.c);
  }
  if (j.contains("spline")) {
    const auto& s = j["spline"];
    detail::reject_unknown(s, {"degree", "control_points", "nodes_per_span"}, "spline");
    get(s, "degree", c.degree), get(s, "control_points", c.control_points), get(s, "nodes_per_span", c.nodes_per_span);
  }
  if (j.contains("duration")) {
    const auto& s = j["duration"];
    detail::reject_unknown(s, {"min", "max", "initial"}, "duration");
    get(s, "min", c.duration_min), get(s, "max", c.duration_max), get(s, "initial", c.duration_initial);
  }
  if (j.contains("guess")) {
    const auto& s = j["guess"];
    detail::reject_unknown(s, {"lift_height"}, "guess");
    get(s, "lift_height", c.lift_height);
  }
  if (j.contains("boundary")) {
    const auto& s = j["boundary"];
    detail::reject_unknown(s, {"rest_acceleration"}, "boundary");
    get(s, "rest_acceleration", c.rest_acceleration);
  }
  if (j.contains("solver")) {
    const auto& s = j["solver"];
    detail::reject_unknown(s, {"max_iterations", "tolerance", "acceptable_tolerance", "acceptable_violation", "threads", "warm_start", "torque_limit_margin", "retry_from_guess", "ipopt_options", "stall_iterations", "stall_relative_change", "stall_violation", "warm_start_multipliers"}, "solver");
    get(s, "retry_from_guess", c.retry_from_guess);
    if (s.contains("ipopt_options")) c.ipopt_options = s["ipopt_options"];
    get(s, "stall_iterations", c.stall_iterations), get(s, "stall_relative_change", c.stall_relative_change), get(s, "stall_violation", c.stall_violation);
    get(s, "warm_start_multipliers", c.warm_start_multipliers);
    get(s, "torque_limit_margin", c.torque_limit_margin);
    get(s, "max_iterations", c.max_iterations), get(s, "tolerance", c.tolerance), get(s, "acceptable_tolerance", c.acceptable_tolerance);
    get(s, "acceptable_violation", c.acceptable_violation), get(s, "threads", c.threads), get(s, "warm_start", c.warm_start);
  }
  if (j.contains("constraints")) {
    const auto& s = j["constraints"];
    detail::reject_unknown(s, {"evaluation", "interval_terms", "interval_pieces", "interval_polynomial", "truncation_tolerance", "max_refinements", "focus_margin", "equality_tolerance", "placement_band", "term_truncation_tolerance", "term_focus_margin"}, "constraints");
    get(s, "term_truncation_tolerance", c.term_truncation_tolerance), get(s, "term_focus_margin", c.term_focus_margin);
    get(s, "focus_margin", c.focus_margin), get(s, "equality_tolerance", c.equality_tolerance), get(s, "placement_band", c.placement_band);
    get(s, "evaluation", c.evaluation), get(s, "interval_terms", c.interval_terms), get(s, "interval_pieces", c.interval_pieces);
    get(s, "interval_polynomial", c.interval_polynomial);
    get(s, "truncation_tolerance", c.truncation_tolerance), get(s, "max_refinements", c.max_refinements);
  }
  if (j.contains("scenarios")) {
    c.scenarios.clear();
    for (const auto& e : j.at("scenarios")) {
      detail::reject_unknown(e, {"name", "knee_torque"}, "scenarios[]");
      Scenario s;
      s.name = e.at("name").get<std::string>();
      if (e.contains("knee_torque") && !e.at("knee_torque").is_null()) s.knee_torque = e.at("knee_torque").get<double>();
      c.scenarios.push_back(s);
    }
  }
  c.validate();
  return c;
}

/// \brief Parses a JSON file; `what` names it in the errors ("spt config", "solution").
inline nlohmann::json read_json_file(const std::string& path, const std::string& what) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(what + ": cannot open '" + path + "'");
  try {
    nlohmann::json j;
    in >> j;
    return j;
  } catch (const nlohmann::json::parse_error& e) {
    throw std::invalid_argument(what + ": '" + path + "' is not valid JSON: " + e.what());
  }
}

inline Config load_config(const std::string& path) {
  const nlohmann::json j = read_json_file(path, "spt config");
  try {
    return config_from_json(j);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument("spt config: '" + path + "': " + e.what());
  }
}

/// \brief The configuration as JSON (written next to the results, so every run records its settings).
inline nlohmann::json config_to_json(const Config& c) {
  using detail::placement_json;
  nlohmann::json sc = nlohmann::json::array();
  for (const auto& s : c.scenarios) sc.push_back({{"name", s.name}, {"knee_torque", s.knee_torque ? nlohmann::json(*s.knee_torque) : nlohmann::json(nullptr)}});
  return {{"subject", {{"mass", c.mass}, {"height", c.height}, {"sex", c.sex}, {"lock_head", c.lock_head}, {"effort_override", c.effort_override}}},
          {"contacts",
           {{"right_foot", placement_json(c.right_foot)},
            {"left_foot", placement_json(c.left_foot)},
            {"right_hand", placement_json(c.right_hand)},
            {"left_hand", placement_json(c.left_hand)},
            {"initial_back", placement_json(c.initial_back)},
            {"final_back", placement_json(c.final_back)},
            {"seat_depth", c.seat_depth},
            {"back_shift_guess", c.back_shift_guess},
            {"seat_tilt_deg", c.seat_tilt_deg},
            {"hand_points", c.hand_points},
            {"hand_grip", c.hand_grip}}},
          {"friction", {{"feet", c.mu_feet}, {"hands", c.mu_hands}, {"unilateral_epsilon", c.unilateral_epsilon}}},
          {"alpha", {{"feet", c.alpha_feet}, {"hands", c.alpha_hands}}},
          {"beta", {{"optimize", c.optimize_beta}, {"min", c.beta_min}, {"max", c.beta_max}, {"initial", c.beta_initial}, {"control_points", c.beta_control_points}}},
          {"cost", {{"a", c.a}, {"b", c.b}, {"c", c.c}}},
          {"spline", {{"degree", c.degree}, {"control_points", c.control_points}, {"nodes_per_span", c.nodes_per_span}}},
          {"duration", {{"min", c.duration_min}, {"max", c.duration_max}, {"initial", c.duration_initial}}},
          {"guess", {{"lift_height", c.lift_height}}},
          {"boundary", {{"rest_acceleration", c.rest_acceleration}}},
          {"solver",
           {{"max_iterations", c.max_iterations},
            {"tolerance", c.tolerance},
            {"acceptable_tolerance", c.acceptable_tolerance},
            {"acceptable_violation", c.acceptable_violation},
            {"threads", c.threads},
            {"warm_start", c.warm_start},
            {"warm_start_multipliers", c.warm_start_multipliers},
            {"retry_from_guess", c.retry_from_guess},
            {"torque_limit_margin", c.torque_limit_margin},
            {"ipopt_options", c.ipopt_options},
            {"stall_iterations", c.stall_iterations},
            {"stall_relative_change", c.stall_relative_change},
            {"stall_violation", c.stall_violation}}},
          {"constraints",
           {{"evaluation", c.evaluation},
            {"interval_terms", c.interval_terms},
            {"interval_pieces", c.interval_pieces},
            {"interval_polynomial", c.interval_polynomial},
            {"truncation_tolerance", c.truncation_tolerance},
            {"max_refinements", c.max_refinements},
            {"focus_margin", c.focus_margin},
            {"term_truncation_tolerance", c.term_truncation_tolerance},
            {"term_focus_margin", c.term_focus_margin},
            {"equality_tolerance", c.equality_tolerance},
            {"placement_band", c.placement_band}}},
          {"scenarios", sc}};
}

}  // namespace spt
