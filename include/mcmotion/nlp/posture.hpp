#pragma once
/// \file
/// \brief Static posture solver: inverse kinematics with contact-frame targets and joint limits, for the
/// initial and final postures of a motion and for initial guesses. Levenberg–Marquardt on the placement
/// residuals (contact_placement_residual, the same equations the motion problem imposes) with an optional
/// pull towards a reference posture; exact Jacobians from chunked Jets; steps projected onto the joint
/// limits. (Static balance is checked separately with the force distribution: see docs/nlp.md.)

#include "mcmotion/nlp/terms.hpp"

namespace mcmotion {
namespace nlp {

struct PostureOptions {
  int max_iterations = 200;
  double tolerance = 1e-10;        ///< on the largest residual
  double regularization = 1e-3;    ///< weight of |q - q_reference|^2 (scaled by min(1, |r|^2))
  bool respect_limits = true;
  std::vector<std::string> fixed;  ///< coordinates that must not move
};

struct PostureResult {
  Eigen::VectorXd q;
  bool converged = false;
  double max_residual = 0.0;
  int iterations = 0;
  std::string message;
};

/// \brief q with every target frame on its placement (targets are contacts: frame, world_T_environment,
/// orientation match and position mask; their points are ignored).
inline PostureResult solve_posture(const Model& model, const std::vector<Contact>& targets, const Eigen::VectorXd& q0,
                                   const Eigen::VectorXd& q_reference, const PostureOptions& opt = {}) {
  const int nv = model.nv();
  if (q0.size() != nv || q_reference.size() != nv) throw std::invalid_argument("solve_posture: q0 or q_reference has the wrong size");
  if (targets.empty()) throw std::invalid_argument("solve_posture: no target");
  std::vector<bool> movable(nv, true);
  for (const auto& f : opt.fixed) movable[model.idx_v(f)] = false;
  int nr = 0;
  for (const auto& t : targets) nr += contact_placement_dim(t);
  const ModelTpl<Jet> mj = model.cast<Jet>();
  DataTpl<Jet> dj(mj);
  Data d(model);
  std::vector<ContactTpl<Jet>> tj;
  for (const auto& t : targets) tj.push_back(t.cast<Jet>());
  // Stacked placement residuals of every target, for any scalar (one code for values and Jacobians).
  auto stack = [](const auto& m, auto& data, const auto& q, const auto& tgts, auto& r) {
    forward_kinematics(m, data, q);
    int k = 0;
    for (const auto& t : tgts) {
      const int n = contact_placement_dim(t);
      contact_placement_residual(m, data, t, r.segment(k, n));
      k += n;
    }
  };
  auto residual = [&](const Eigen::VectorXd& q, Eigen::VectorXd& r) { stack(model, d, q, targets, r); };
  auto jacobian = [&](const Eigen::VectorXd& q, Eigen::MatrixXd& J) {
    Eigen::Matrix<Jet, Eigen::Dynamic, 1> qj(nv), rj(nr);
    for (int c0 = 0; c0 < nv; c0 += kJetWidth) {
      qj = q.cast<Jet>();
      for (int k = 0; k < kJetWidth && c0 + k < nv; ++k) qj[c0 + k].v[k] = 1.0;
      stack(mj, dj, qj, tj, rj);
      for (int k = 0; k < kJetWidth && c0 + k < nv; ++k)
        for (int i = 0; i < nr; ++i) J(i, c0 + k) = movable[c0 + k] ? rj[i].v[k] : 0.0;
    }
  };
  auto clamp = [&](Eigen::VectorXd& q) {
    if (!opt.respect_limits) return;
    q = q.cwiseMax(model.lower_position_limit()).cwiseMin(model.upper_position_limit());
  };
  PostureResult res;
  res.q = q0;
  clamp(res.q);
  Eigen::VectorXd r(nr), r_new(nr);
  Eigen::MatrixXd J(nr, nv);
  // The pull towards q_reference fades with the residual, so that the targets are met exactly.
  double w = opt.regularization;
  auto merit = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& rr) { return rr.squaredNorm() + w * (q - q_reference).squaredNorm(); };
  residual(res.q, r);
  double lambda = 1e-3;
  for (res.iterations = 0; res.iterations < opt.max_iterations; ++res.iterations) {
    res.max_residual = r.cwiseAbs().maxCoeff();
    if (res.max_residual < opt.tolerance) break;
    w = opt.regularization * std::min(1.0, r.squaredNorm());
    jacobian(res.q, J);
    const Eigen::MatrixXd H = J.transpose() * J + w * Eigen::MatrixXd::Identity(nv, nv);
    const Eigen::VectorXd g = J.transpose() * r + w * (res.q - q_reference);
    // Active set: coordinates fixed by the caller, or on a limit that the gradient pushes against, do not move.
    std::vector<bool> frozen(nv, false);
    for (int k = 0; k < nv; ++k) {
      frozen[k] = !movable[k];
      if (opt.respect_limits && ((res.q[k] <= model.lower_position_limit()[k] && g[k] > 0) ||
                                 (res.q[k] >= model.upper_position_limit()[k] && g[k] < 0)))
        frozen[k] = true;
    }
    bool improved = false;
    for (int tries = 0; tries < 20 && !improved; ++tries) {
      Eigen::MatrixXd A = H;
      Eigen::VectorXd gg = g;
      A.diagonal() += lambda * (H.diagonal().array() + 1e-9).matrix();
      for (int k = 0; k < nv; ++k)
        if (frozen[k]) {
          A.row(k).setZero();
          A.col(k).setZero();
          A(k, k) = 1.0;
          gg[k] = 0.0;
        }
      Eigen::VectorXd q_new = res.q - A.ldlt().solve(gg);
      for (int k = 0; k < nv; ++k)
        if (!movable[k]) q_new[k] = res.q[k];
      clamp(q_new);
      residual(q_new, r_new);
      if (merit(q_new, r_new) < merit(res.q, r)) {
        res.q = q_new;
        r = r_new;
        lambda = std::max(lambda / 3, 1e-12);
        improved = true;
      } else {
        lambda *= 4;
      }
    }
    if (!improved) break;
  }
  res.max_residual = r.cwiseAbs().maxCoeff();
  res.converged = res.max_residual < std::max(opt.tolerance, 1e-8);
  if (!res.converged)
    res.message = "targets not reached: largest residual " + std::to_string(res.max_residual) + " after " + std::to_string(res.iterations) +
                  " iterations (limits or unreachable targets)";
  return res;
}

}  // namespace nlp
}  // namespace mcmotion
