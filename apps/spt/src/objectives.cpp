// The definitions of <mcmotion/spt/objectives.hpp> (the contracts are in the header).
#include <mcmotion/spt/objectives.hpp>

#include <algorithm>
#include <cmath>

namespace mcmotion::spt {
namespace {

std::vector<std::string> hands_of(const mcmotion::nlp::Phase& ph) {
  std::vector<std::string> out;
  for (const char* h : {"right_hand", "left_hand"})
    for (const auto& c : ph.contacts())
      if (c.name == h) out.push_back(h);
  return out;
}

}  // namespace

void add_peak_hand_force(mcmotion::nlp::MotionProblem& p, const Config& c) {
  if (!(c.peak_hand_force_weight > 0.0)) return;
  mcmotion::nlp::Parameter z{kPeakParameter, 0.0, kMaxPeakBodyWeights * kMaxPeakBodyWeights, 1.0};
  z.weight = c.peak_hand_force_weight;
  p.add_parameter(z);
  for (int k = 0; k < p.n_phases(); ++k) {
    mcmotion::nlp::Phase& ph = p.phase(k);
    const std::vector<std::string> hands = hands_of(ph);
    if (hands.empty()) continue;
    ph.add_constraint(std::make_shared<mcmotion::nlp::ContactResultantConstraint>(
        ph.distribution(), hands, ph.model().weight(), 0.0, kPeakTerm));
    for (const auto& h : hands) p.couple_parameter(k, kPeakTerm, h, kPeakParameter, -1.0);
  }
}

void add_environment_parameters(mcmotion::nlp::MotionProblem& p, const Config& c) {
  if (c.environment.empty()) return;
  if (p.n_phases() != 1)
    throw std::invalid_argument("environment.parameters: placements are unknowns of the one-phase lift only");
  // (row owner, axis, sign of the placement's move) of each parameter
  struct Move {
    const char* contact;
    int axis;
    double sign;
  };
  const std::map<std::string, std::vector<Move>> moves = {
      {"handles_x", {{"right_hand", 0, 1.0}, {"left_hand", 0, 1.0}}},
      {"handles_y", {{"right_hand", 1, -1.0}, {"left_hand", 1, 1.0}}},
      {"handles_z", {{"right_hand", 2, 1.0}, {"left_hand", 2, 1.0}}},
      {"final_seat_y", {{"final_back", 1, 1.0}}},
      {"final_seat_z", {{"final_back", 2, 1.0}}}};
  const mcmotion::nlp::Phase& ph = p.phase(0);
  for (const auto& [name, e] : c.environment) {
    mcmotion::nlp::Parameter par{name, e.lower, e.upper, 0.0};
    par.regularization = e.regularization;
    p.add_parameter(par);
    for (const Move& mv : moves.at(name)) {
      // A placement row is p_frame(q) − p_target (world axes): the target moved by sign·θ is −sign·θ.
      const std::string axis(1, "xyz"[mv.axis]);
      if (std::string(mv.contact) == "final_back") {
        p.couple_parameter(0, "final_back", axis, name, -mv.sign);
        continue;
      }
      for (const auto& cn : ph.contacts())
        if (cn.name == mv.contact && !cn.position_mask[mv.axis])
          throw std::invalid_argument("environment.parameters." + name + ": the " + mv.contact + "'s " + axis +
                                      " row is not imposed");
      const std::string label = std::string(mv.contact) + " row " + std::to_string(mv.axis);
      for (const char* term : {"contact_placement", "contact_placement_band"})
        if (ph.term_index(term) >= 0) p.couple_parameter(0, term, label, name, -mv.sign);
    }
  }
}

void start_peak_bound(const mcmotion::nlp::MotionProblem& p, Eigen::VectorXd& x) {
  const int iz = p.parameter_index(kPeakParameter);
  if (iz < 0) return;
  double peak = 0.0;
  for (int k = 0; k < p.n_phases(); ++k) {
    const mcmotion::nlp::Phase& ph = p.phase(k);
    const int term = ph.term_index(kPeakTerm);
    if (term < 0) continue;
    const Eigen::VectorXd xk = p.phase_point(x, k);
    const double z = x[p.parameter_column(iz)];
    const int n = 10 * ph.n_samples();
    for (int i = 0; i <= n; ++i) {
      const mcmotion::nlp::PointValues v = ph.evaluate_at(xk, double(i) / n);
      if (!v.ok || v.terms[term].size() == 0) continue;
      peak = std::max(peak, v.terms[term].maxCoeff() + z);  // the rows are |F/BW|² − z
    }
  }
  const mcmotion::nlp::Parameter& par = p.parameters()[iz];
  x[p.parameter_column(iz)] = std::clamp(1.05 * peak, par.lower, par.upper);
}

nlohmann::json parameters_json(const mcmotion::nlp::MotionProblem& p, const Eigen::VectorXd& x) {
  nlohmann::json j = nlohmann::json::object();
  if (p.n_parameters() == 0 || x.size() != p.n_variables()) return j;
  const Eigen::VectorXd theta = p.parameter_values(x);
  for (int i = 0; i < p.n_parameters(); ++i) j[p.parameters()[i].name] = theta[i];
  const int iz = p.parameter_index(kPeakParameter);
  if (iz >= 0) j["peak_hand_force_bound_N"] = p.model().weight() * std::sqrt(std::max(0.0, theta[iz]));
  return j;
}

}  // namespace mcmotion::spt
