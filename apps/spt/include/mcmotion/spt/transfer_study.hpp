#pragma once
// Running the whole transfer (transfer.hpp) for the study's scenarios: each seeded by its own lift
// solution (the lift study of the same run: its seats and its lift), solved by Ipopt, checked on the fine
// grid and by the whole-motion certificate, measured per phase (durations, each hand's peak and its
// time, the seat forces at both switches, the force jumps across them, the whole-body balance) and
// written beside the lift study (docs/spt.md, "The whole transfer"). A scenario that fails is reported in
// its result and the others go on.
#include <mcmotion/spt/scene.hpp>
#include <mcmotion/spt/study.hpp>
#include <mcmotion/spt/transfer.hpp>

namespace mcmotion::spt {

/// One phase of a solved transfer.
struct PhaseOutcome {
  std::string name;
  std::vector<std::string> contacts;  ///< the configuration's names (a seat stands for its patches)
  double start = 0.0, duration = 0.0, share = 0.0;  ///< s, s, fraction of the transfer
  /// N, largest resultant of each hand in the phase and s from the transfer's start (left leads, right trails)
  double peak_leading = 0.0, peak_trailing = 0.0, peak_leading_time = 0.0, peak_trailing_time = 0.0;
};

struct TransferResult {
  std::string name;
  std::optional<double> knee_torque;
  std::vector<std::string> passive;  ///< Scenario::passive
  nlohmann::json constant_torque = nlohmann::json::array();  ///< per phase: split_json
  nlohmann::json parameters = nlohmann::json::object();       ///< the static parameters at x (parameters_json)
  std::string status = "not run";
  std::string write_error;
  bool success = false;
  int iterations = 0;
  double solve_time = 0.0, duration = 0.0, cost = 0.0;
  std::vector<mcmotion::nlp::NamedValue> cost_terms;  ///< "phase k | term", weighted
  double max_violation = 0.0;                          ///< fine grid, every phase
  std::string worst_constraint, report;
  double whole_motion_excess = 0.0;
  std::string whole_motion_worst;
  std::vector<PhaseOutcome> phases;
  /// N: the largest resultant of a seat patch where it lets go (end of the pre-lift) and where the body lands
  /// (start of the post-lift); both are within the release tolerance per point and axis
  double seat_off_force = 0.0, seat_on_force = 0.0;
  /// N: the largest change of a contact's resultant across a switch, among the contacts on both sides
  double force_jump = 0.0;
  std::string force_jump_contact;
  /// N: the largest |Σ F − M (a_com − g)| over the samples, a_com by central differences of the centre of
  /// mass (independent of the force distribution's own balance)
  double balance_residual = 0.0;
  double peak_leading = 0.0, peak_trailing = 0.0, body_weight = 0.0;  ///< N, over the whole transfer
  std::string seats_from;  ///< where the seats' placements came from ("lift solution" or "initial guess")
  mcmotion::nlp::SolveProfile profile;
  Eigen::VectorXd x;
};

/// The transfer sampled phase by phase: `per_phase` + 1 evenly spaced points in each phase (a switch
/// appears twice, as the end of one phase and the start of the next, so jumps show), with every contact of
/// any phase ("contacts", in the order they first appear; zero force where a phase lacks it).
struct TransferSamples {
  std::vector<std::string> contacts;
  std::vector<std::string> points;  ///< every point of those contacts (point_name), contact by contact
  Eigen::VectorXd time, percent;
  Eigen::VectorXi phase, ok;
  Eigen::MatrixXd q, v, a, tau, resultants;  ///< rows: samples; resultants: contact c in columns 3c..3c+2 (world, N)
  Eigen::MatrixXd point_forces;  ///< rows: samples; point i's world force (environment on the body) in columns 3i..3i+2
  Eigen::MatrixXd isb;           ///< the ISB shoulder and elbow moments (isb_moment_names(), NaN where not ok)
};

/// Every contact of any phase of the transfer, once, in the order they first appear.
std::vector<mcmotion::Contact> transfer_contacts(const TransferProblem& tp);
TransferSamples sample_transfer(const TransferProblem& tp, const Eigen::VectorXd& x, int per_phase = 100);

/// Fills r's measurements of a solution (per phase, switches, balance, fine grid, certificate).
void measure_transfer(TransferProblem& tp, const Scenario& sc, const Eigen::VectorXd& x, TransferResult& r);

nlohmann::json transfer_result_json(const TransferResult& r);

/// time, percent, phase, q, q̇, q̈, every joint torque, every point's world force ("F_<point>_world_x/y/z",
/// as the lift's trajectory CSV), each contact's world resultant ("F_<contact>_x/y/z") and its norm
/// ("F_<contact>_resultant"), the ISB moments ("isb_<name>"), ok. A switch's time appears twice.
std::string transfer_trajectory_csv(const TransferProblem& tp, const Eigen::VectorXd& x, int per_phase = 100);

/// The skeleton table (skeleton_table, with the "phase" column) on `n` + 1 evenly spaced times of the whole
/// transfer, with the points of every contact of any phase (transfer_contacts); at a switch, the later phase
/// (positions are continuous there).
std::string transfer_skeleton_csv(const TransferProblem& tp, const Eigen::VectorXd& x, int n = 300);

/// The solution: X, each phase's columns, durations, contacts and control points.
nlohmann::json transfer_solution_json(const TransferProblem& tp, const Eigen::VectorXd& x);

/// The problem of a scenario's transfer as run_transfer builds it: the seats where the lift solution `lift_x`
/// puts the back frame (the lift's initial-guess seats when `lift_x` is not a solution of the lift problem).
/// With `lift`, the lift problem is kept there (its initial guess seeds the transfer).
std::unique_ptr<TransferProblem> transfer_problem(const Config& cfg, const Scenario& sc, const EndPostures& ends,
                                                  const Eigen::VectorXd& lift_x,
                                                  std::unique_ptr<ScenarioProblem>* lift = nullptr);

/// Solves one scenario's transfer, seeded by `lift_x` (its lift solution; empty: the lift's initial guess),
/// and writes its files (opt.write_files): <Sc>_trajectory.csv, _skeleton.csv, _solution.json, _motion.xml and
/// _summary.json. Every failure ends up in the result, never as an exception.
TransferResult run_transfer(const Config& cfg, const Scenario& sc, const RunOptions& opt, const EndPostures& ends,
                            const Eigen::VectorXd& lift_x);

void print_transfer_table(const std::vector<TransferResult>& rs);

/// Runs the whole transfer of `scenarios` into `opt.output` (a folder of its own), each seeded by the lift
/// solution of the same name in `lift` (the lift study's results; a scenario whose lift was not accepted
/// starts from the lift's initial guess), and writes transfer_summary.json/csv, config_used.json, model.urdf,
/// model.xml (with the seat patches as sites) and viewer_scene.json (make_viewer.py). Inputs are checked as run_study checks them.
std::vector<TransferResult> run_transfer_study(const Config& cfg, const std::vector<Scenario>& scenarios,
                                               const RunOptions& opt, const std::vector<ScenarioResult>& lift,
                                               std::vector<std::string>* write_errors = nullptr);

}  // namespace mcmotion::spt
