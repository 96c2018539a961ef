#pragma once
// The human model seated, feet (4 sole corners) and palms held where the sitting posture puts them, both
// knees at a constant torque: an SPT-sized motion problem (35 dof, 10 point forces, N_e = 2). Shared by
// the tests and the benchmarks.
#include <mcmotion/mcmotion.hpp>
#include <mcmotion/nlp/paper_terms.hpp>

namespace seated {

inline std::vector<mcmotion::Contact> contacts(const mcmotion::human::HumanModel& h) {
  using namespace mcmotion;
  Data d(h.model);
  forward_kinematics(h.model, d, h.sitting);
  update_frame_placements(h.model, d);
  std::vector<Contact> c;
  for (const char* side : {"l_", "r_"}) {
    const std::string s(side);
    c.push_back(make_contact(h.model, s + "foot", s + "sole", human::sole_corners(h, s, 0.8, 1.0),
                             d.oMf[h.model.frame_id(s + "sole")]));
    c.push_back(make_contact(h.model, s + "hand", s + "palm", {ContactPoint{Eigen::Vector3d::Zero(), 0.7, 1.0}},
                             d.oMf[h.model.frame_id(s + "palm")]));
  }
  return c;
}

inline mcmotion::nlp::MotionProblem problem(const mcmotion::human::HumanModel& h,
                                            const mcmotion::nlp::PaperProblemSettings& s) {
  return mcmotion::nlp::make_paper_problem(h.model, contacts(h), {"l_knee", "r_knee"}, Eigen::Vector2d(-10.0, -10.0),
                                           s);
}

/// Control points near the sitting posture (a fixed pseudo-random perturbation), beta, T = 1.4 s.
inline Eigen::VectorXd perturbed_sitting(const mcmotion::human::HumanModel& h, const mcmotion::nlp::MotionProblem& p,
                                         double amplitude = 0.02) {
  Eigen::MatrixXd P = h.sitting.replicate(1, p.knots().n_ctrl());
  std::srand(3);
  P += amplitude * Eigen::MatrixXd::Random(P.rows(), P.cols());
  return p.pack(P, Eigen::Vector4d(1.0, 1.3, 0.8, 1.1), 1.4);
}

inline mcmotion::human::HumanModel model() {
  mcmotion::human::BuildOptions o;
  o.lock_head = true;
  return mcmotion::human::build_model(mcmotion::human::Subject{}, o);
}

}  // namespace seated
