#pragma once
// A small motion problem solved in seconds: a planar three-link arm pinned to the ground at one end,
// its tip held on a wall point (the other contact), the middle joint passive at a constant torque,
// moving between two postures of its self-motion. Shared by the example and the tests.
#include <mcmotion/mcmotion.hpp>
#include <mcmotion/nlp/paper_terms.hpp>

namespace planar {

inline constexpr double kLink = 0.6;

inline mcmotion::Model model() {
  using namespace mcmotion;
  ModelBuilder b("planar_three_link");
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY();
  const double masses[3] = {3.0, 2.0, 1.0};
  JointLimits lim{Eigen::VectorXd::Constant(1, -3.0), Eigen::VectorXd::Constant(1, 3.0),
                  Eigen::VectorXd::Constant(1, 8.0), Eigen::VectorXd::Constant(1, 150.0)};
  int parent = 0;
  for (int k = 0; k < 3; ++k) {
    const double m = masses[k];
    const Inertia I(m, Eigen::Vector3d(0, 0, kLink / 2),
                    Eigen::Vector3d(m * kLink * kLink / 12, m * kLink * kLink / 12, 1e-3).asDiagonal());
    parent = b.add_joint(parent, JointModel::revolute(y),
                         SE3(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, k == 0 ? 0.0 : kLink)),
                         "joint" + std::to_string(k + 1), "link" + std::to_string(k + 1), I, lim);
  }
  // Tip frame: contact normal (z) along -x of the link when it points up, i.e. into the arm from a wall at +x.
  Eigen::Matrix3d R;
  R << 0, 0, -1, 0, 1, 0, 1, 0, 0;
  b.add_frame("tip", parent, SE3(R, Eigen::Vector3d(0, 0, kLink)));
  return b.build();
}

/// Configuration with the tip at (px, pz) for a given first joint angle (elbow sign +-1).
inline Eigen::Vector3d inverse_kinematics(double q1, double px, double pz, double elbow) {
  // Joints about +y: a link at angle th points (sin th, cos th) in (x, z).
  const double ex = px - kLink * std::sin(q1), ez = pz - kLink * std::cos(q1);
  const double d2 = ex * ex + ez * ez;
  const double c3 = (d2 - 2 * kLink * kLink) / (2 * kLink * kLink);
  const double q3 = elbow * std::acos(std::max(-1.0, std::min(1.0, c3)));
  const double phi = std::atan2(ex, ez);  // absolute direction of the 2-link segment
  const double th2 = phi - std::atan2(kLink * std::sin(q3), kLink + kLink * std::cos(q3));
  return Eigen::Vector3d(q1, th2 - q1, q3);
}

inline const Eigen::Vector3d kTipTarget(0.75, 0.0, 0.95);

/// The problem: tip contact (x, z rows), middle joint at `passive_torque`, from posture A to posture B.
inline mcmotion::nlp::MotionProblem problem(double passive_torque, mcmotion::nlp::PaperProblemSettings settings,
                                            Eigen::Vector3d* qa = nullptr, Eigen::Vector3d* qb = nullptr) {
  using namespace mcmotion;
  const Model m = model();
  Contact tip =
      make_contact(m, "tip", "tip", {ContactPoint{Eigen::Vector3d::Zero(), 2.0, 1.0}},  // a gripping tip: mu = 2
                   SE3(Eigen::Matrix3d::Identity(), kTipTarget), OrientationMatch::None);
  tip.position_mask << true, false, true;  // planar: the y row is identically zero
  const Eigen::Vector3d a = inverse_kinematics(0.15, kTipTarget.x(), kTipTarget.z(), 1.0);
  const Eigen::Vector3d b = inverse_kinematics(0.55, kTipTarget.x(), kTipTarget.z(), 1.0);
  if (qa) *qa = a;
  if (qb) *qb = b;
  std::vector<CoordinateConditions> bc(3);
  for (int j = 0; j < 3; ++j) {
    bc[j].start = {a[j], true, true};
    bc[j].end = {b[j], true, true};
  }
  settings.optimize_beta = false;  // one contact: beta has no effect
  return nlp::make_paper_problem(m, {tip}, {"joint2"}, Eigen::VectorXd::Constant(1, passive_torque), settings, bc);
}

/// Initial guess: straight-line interpolation of the joints (tip roughly on the wall), T = 1.5 s.
inline Eigen::VectorXd initial_guess(const mcmotion::nlp::MotionProblem& p, const Eigen::Vector3d& qa,
                                     const Eigen::Vector3d& qb) {
  const int m = p.knots().n_ctrl();
  Eigen::MatrixXd P(3, m);
  for (int i = 0; i < m; ++i) {
    // Along the self-motion: IK at interpolated first-joint angles keeps the tip on the wall.
    const double w = double(i) / (m - 1);
    P.col(i) = inverse_kinematics(qa[0] + w * (qb[0] - qa[0]), kTipTarget.x(), kTipTarget.z(), 1.0);
  }
  return p.pack(P, Eigen::VectorXd::Ones(1), 1.5);
}

}  // namespace planar
