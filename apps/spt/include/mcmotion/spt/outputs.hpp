#pragma once
// Results of SPT scenarios: the per-scenario trajectory CSV, solution JSON (warm starts, re-evaluation)
// and summary JSON, and the study summary (JSON and CSV). Every file is written atomically.
#include <iomanip>
#include <map>
#include <sstream>

#include <mcmotion/io/atomic_file.hpp>
#include <mcmotion/nlp/certify.hpp>
#include <mcmotion/nlp/report.hpp>
#include <mcmotion/nlp/solve_result.hpp>

#include <mcmotion/spt/files.hpp>
#include <mcmotion/spt/problem.hpp>
#include <mcmotion/spt/solution_file.hpp>

namespace mcmotion::spt {

struct ScenarioResult {
  std::string name;
  std::optional<double> knee_torque;
  std::vector<std::string> passive;  ///< the scenario's passive joints besides the knees (Scenario::passive)
  nlohmann::json constant_torque;    ///< the constant-torque rows carried and held (split_json), once built
  nlohmann::json parameters = nlohmann::json::object();  ///< the static parameters at x (parameters_json)
  std::string status = "not run";  ///< "converged", "acceptable", or the reason it did not
  std::string write_error;         ///< the scenario's files that could not be written, and why (also in status)
  Eigen::VectorXd x;               ///< the solution X (MotionProblem layout), the last attempt's
  bool success = false;
  int iterations = 0;
  double solve_time = 0.0, duration = 0.0, cost = 0.0;
  std::vector<mcmotion::nlp::NamedValue> cost_terms;  ///< (name, weighted value), nlp::MotionProblem::cost_terms
  double max_violation = 0.0;                         ///< worst constraint violation on the fine grid
  std::string worst_constraint;                       ///< where it is
  double placement_violation = 0.0, friction_violation = 0.0;  ///< fine grid, m and body-weight units
  double knee_torque_error = 0.0;  ///< N·m, largest |Γ_knee − prescribed| on the fine grid (Sc2–Sc7)
  double peak_leading = 0.0, peak_trailing = 0.0;  ///< N, resultant hand forces (left leads, right trails)
  double body_weight = 0.0;                        ///< N
  double back_shift = 0.0;                         ///< m (see solve_end_postures)
  std::string warm_start_from;                     ///< scenario whose solution started this one, if any
  Eigen::VectorXd beta;
  std::string report;                             ///< the fine-grid constraint report
  double max_truncation = 0.0;                    ///< interval mode: largest Taylor truncation of the interval rows
  std::map<std::string, double> term_truncation;  ///< the same per interval term, in its rows' units
  int interval_pieces = 0;                        ///< interval mode: pieces after refinement (0 in grid mode)
  std::string interval_gaps;                      ///< interval mode: what the pieces leave uncovered (nlp::SolveResult)
  /// whole-motion certificate (nlp::certify_constraints): largest excess over the limits at any instant
  /// (an equality's |residual|), its row, each term's, the interpolation error included, and the text
  double whole_motion_excess = 0.0, whole_motion_error = 0.0;
  std::string whole_motion_worst, certificate;
  std::map<std::string, double> whole_motion_terms;
  mcmotion::nlp::SolveProfile profile;  ///< where the solve time went (every attempt), the problem's size
};

nlohmann::json optional_json(const std::optional<double>& v);

/// The eq. 14 terms of a result (paper_terms.hpp names them).
inline double cost_torque(const ScenarioResult& r) { return mcmotion::nlp::cost_term(r.cost_terms, "torque_squared"); }
inline double cost_jerk(const ScenarioResult& r) { return mcmotion::nlp::cost_term(r.cost_terms, "jerk"); }
inline double cost_duration(const ScenarioResult& r) { return mcmotion::nlp::cost_term(r.cost_terms, "duration"); }

/// A solve profile as JSON: sizes, our evaluations per callback (calls, s), Ipopt's work (s).
nlohmann::json profile_json(const mcmotion::nlp::SolveProfile& p);

/// Every cost term by name (the paper's three, and any other term a formulation adds).
nlohmann::json cost_terms_json(const ScenarioResult& r);

nlohmann::json result_json(const ScenarioResult& r);

/// Index of the contact called `name` (build_contacts names them); throws if there is none.
int contact_index(const mcmotion::nlp::MotionProblem& p, const std::string& name);

/// Fine-grid quantities of a solution: peak hand forces, knee torque error, placement and friction
/// violations (the report is the library's check_constraints); and the whole-motion certificate.
void measure_solution(ScenarioProblem& sp, const Scenario& sc, const Eigen::VectorXd& x, ScenarioResult& r);

/// The motion of a solution at normalized times `s` (rows: times): q, q̇, q̈, every joint torque, every
/// point force in world and in contact frame (F = environment on the body; point i in columns 3i..3i+2)
/// and each contact's world resultant (contact c in columns 3c..3c+2). Where the force distribution
/// fails (`ok` 0) the torques and forces are NaN.
struct SampledMotion {
  Eigen::VectorXd time, percent;
  Eigen::MatrixXd q, v, a, tau;
  Eigen::MatrixXd world_forces, forces, resultants;
  /// n × 14: per side the shoulder and elbow moments in the ISB joint coordinate systems, N·m, and how far
  /// the shoulder's JCS is from its singularity (|e3 × e1|; its adduction axis is ill-defined near 0)
  /// (isb_moment_names(), human/isb_moments.hpp), contacts included; NaN where the sample failed.
  Eigen::MatrixXd isb;
  Eigen::VectorXi ok;
};

/// Names of SampledMotion::isb's columns (the trajectory CSV's "isb_<name>"): per side (l_, r_) the shoulder's
/// flexion, adduction and internal rotation and the elbow's flexion, varus and pronation moments, then
/// "shoulder_jcs_sine".
const std::vector<std::string>& isb_moment_names();

SampledMotion sample_motion(const ScenarioProblem& sp, const Eigen::VectorXd& x, const Eigen::VectorXd& s);

/// One row of SampledMotion::isb (isb_moment_names()) for an evaluated sample `v` (v.ok) of a phase whose
/// contacts are `fd`'s: the joints' transmitted wrenches by rnea with the contact forces as external forces.
/// \param d work data of h.model (overwritten)
Eigen::RowVectorXd isb_moments_at(const mcmotion::human::HumanModel& h, mcmotion::Data& d,
                                  const mcmotion::ForceDistribution& fd, const mcmotion::nlp::PointValues& v);

/// Name of force-distribution point i: "<contact>_p<k>" (k: its index in the contact).
std::string point_name(const mcmotion::ForceDistribution& fd, int i);

/// Offset of force-distribution point i in its contact's frame.
const Eigen::Vector3d& point_offset(const mcmotion::ForceDistribution& fd, int i);

/// Trajectory table on `n` + 1 evenly spaced times (sample_motion): time, % of T_f, q, q̇, q̈, every
/// joint torque, every point force in world and in contact frame, the norm of each contact's resultant, the
/// ISB moments ("isb_<name>", isb_moment_names()) and ok.
std::string trajectory_csv(const ScenarioProblem& sp, const Eigen::VectorXd& x, int n = 200);

/// The solution file: X, its control points (coordinate x control point), β, T_f, knots and names; with `solved`
/// (its solve, X = solved->x) also the multipliers and the rows' names, so `--initial` warm-starts
/// Ipopt as the study's neighbours do.
nlohmann::json solution_json(const ScenarioProblem& sp, const Eigen::VectorXd& x,
                             const mcmotion::nlp::SolveResult* solved = nullptr);

/// X of a solution file for problem `p`, checked against its size (a file with one β per contact also
/// starts a problem whose β varies in time: constant β(t)). Throws std::invalid_argument.
Eigen::VectorXd solution_x(const SolutionFile& f, const mcmotion::nlp::MotionProblem& p);

/// X from a solution file written by solution_json, checked against the problem's size.
Eigen::VectorXd read_solution(const std::string& path, const mcmotion::nlp::MotionProblem& p);

/// \brief Checks a start X against the problem's variable bounds: the duration must lie within its
/// bounds (std::invalid_argument naming the file); any other entry outside is clipped into them.
/// \return the number of entries clipped
int bound_start(const mcmotion::nlp::MotionProblem& p, Eigen::VectorXd& x, const std::string& path);

/// The multipliers of a solution file (solution_json with its solve) for X = `x` (solution_multipliers).
bool read_multipliers(const std::string& path, const Eigen::VectorXd& x, mcmotion::nlp::SolveResult& out,
                      std::vector<std::string>& row_keys);

std::string study_csv(const std::vector<ScenarioResult>& results);

}  // namespace mcmotion::spt
