#pragma once
/// \file
/// \brief Static posture solver: inverse kinematics with contact-frame targets and joint limits, for the
/// initial and final postures of a motion and for initial guesses. Levenberg–Marquardt on the placement
/// residuals (contact_placement_residual, the same equations the motion problem imposes) with an optional
/// pull towards a reference posture; exact Jacobians from chunked Jets; steps projected onto the joint
/// limits. Optionally the posture must also be held at rest (q̇ = q̈ = 0) by the force distribution of
/// eqs. 8–13: friction cones, unilaterality and torque limits as hinge residuals (zero where they hold).

#include <algorithm>
#include <memory>
#include <optional>

#include "mcmotion/nlp/terms.hpp"

namespace mcmotion {
namespace nlp {

/// \brief Static balance of a posture: at rest, the supports' forces from the force distribution (with
/// its constant-torque joints) stay in their friction cones with F_n ≥ epsilon, and the actuated joints
/// within their effort limits.
struct StaticBalance {
  std::vector<Contact> contacts;             ///< the supports (their points carry the forces)
  std::vector<std::string> constant_torque;  ///< constant-torque coordinates (eq. 7)
  Eigen::VectorXd beta;                      ///< one per contact (empty: all 1)
  Eigen::VectorXd targets;                   ///< their torques Γ_e (empty: 0)
  double epsilon = 1.0;                      ///< N, smallest normal force
  double force_scale = 0.0;                  ///< N, the force rows are divided by it (0: the model's weight)
  bool torque_limits = true;
};

struct PostureOptions {
  int max_iterations = 200;
  double tolerance = 1e-10;      ///< on the largest residual
  double regularization = 1e-3;  ///< weight of |q - q_reference|^2 (scaled by min(1, |r|^2))
  bool respect_limits = true;
  std::vector<std::string> fixed;        ///< coordinates that must not move
  std::optional<StaticBalance> balance;  ///< also held at rest by the supports (hinge rows, see StaticBalance)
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
  if (q0.size() != nv || q_reference.size() != nv)
    throw std::invalid_argument("solve_posture: q0 or q_reference has the wrong size");
  if (targets.empty()) throw std::invalid_argument("solve_posture: no target");
  std::vector<bool> movable(nv, true);
  for (const auto& f : opt.fixed) movable[model.idx_v(f)] = false;
  int nr = 0;
  for (const auto& t : targets) nr += contact_placement_dim(t);
  const ModelTpl<Jet> mj = model.cast<Jet>();
  DataTpl<Jet> dj(mj);
  Data d(model);
  const std::vector<ContactTpl<Jet>> tj = cast_contacts<Jet>(targets);
  // Static balance: the distribution for both scalars, its hinge rows after the placement rows.
  std::unique_ptr<ForceDistribution> fd;
  std::unique_ptr<ForceDistributionTpl<Jet>> fdj;
  std::unique_ptr<ForceDistributionData> fdd;
  std::unique_ptr<ForceDistributionDataTpl<Jet>> fddj;
  std::vector<int> limited;  // actuated coordinates with a finite effort limit
  Eigen::VectorXd beta, gamma_e;
  double scale = 1.0;
  const int n_place = nr;
  if (opt.balance) {
    const StaticBalance& b = *opt.balance;
    fd = std::make_unique<ForceDistribution>(model, b.contacts, b.constant_torque);
    fdj = std::make_unique<ForceDistributionTpl<Jet>>(mj, cast_contacts<Jet>(b.contacts), b.constant_torque);
    fdd = std::make_unique<ForceDistributionData>(*fd);
    fddj = std::make_unique<ForceDistributionDataTpl<Jet>>(*fdj);
    beta = b.beta.size() ? b.beta : Eigen::VectorXd::Ones(fd->n_contacts());
    gamma_e = b.targets.size() ? b.targets : Eigen::VectorXd::Zero(fd->n_constant_torque());
    if (beta.size() != fd->n_contacts() || gamma_e.size() != fd->n_constant_torque())
      throw std::invalid_argument(
          "solve_posture: balance needs one beta per contact and one target per constant-torque joint");
    scale = b.force_scale > 0.0 ? b.force_scale : model.weight();
    if (b.torque_limits) limited = fd->torque_limited_coordinates(model);
    nr += 2 * fd->n_points() + static_cast<int>(limited.size());
  }
  // Stacked residuals for any scalar (one code for values and Jacobians): placements, then the balance
  // hinges min(0, cone)/s, min(0, F_n − ε)/s, min(0, limit − |Γ|)/limit.
  auto stack = [&](const auto& m, auto& data, const auto& q, const auto& tgts, auto* dist, auto* dd, auto& r) {
    using S = typename std::decay_t<decltype(q)>::Scalar;
    forward_kinematics(m, data, q);
    int k = 0;
    for (const auto& t : tgts) {
      const int n = contact_placement_dim(t);
      contact_placement_residual(m, data, t, r.segment(k, n));
      k += n;
    }
    if (!dist) return;
    auto hinge = [](const S& x) { return x < S(0) ? x : S(0); };
    const Eigen::Matrix<S, Eigen::Dynamic, 1> zero = Eigen::Matrix<S, Eigen::Dynamic, 1>::Zero(nv);
    if (!dist->compute(m, data, q, zero, zero, beta.cast<S>(), gamma_e.cast<S>(), *dd)) {
      r.tail(nr - n_place).setConstant(S(1e3));  // Ω failed: a step there is rejected
      return;
    }
    for (int i = 0; i < dist->n_points(); ++i) {
      const auto& c = dist->contacts()[dist->point_contact(i)];
      const S mu = c.points[i - dist->contact_first_point(dist->point_contact(i))].mu;
      r[k++] = hinge(friction_cone_smooth<S>(dd->forces[i], mu, S(1e-3 * scale))) / scale;
      r[k++] = hinge(unilaterality<S>(dd->forces[i], S(opt.balance->epsilon))) / scale;
    }
    for (int j : limited) {
      const double lim = model.effort_limit()[j];
      r[k++] = hinge(S(lim) - (dd->tau[j] < S(0) ? S(-dd->tau[j]) : dd->tau[j])) / lim;
    }
  };
  auto residual = [&](const Eigen::VectorXd& q, Eigen::VectorXd& r) {
    stack(model, d, q, targets, fd.get(), fdd.get(), r);
  };
  auto jacobian = [&](const Eigen::VectorXd& q, Eigen::MatrixXd& J) {
    Eigen::Matrix<Jet, Eigen::Dynamic, 1> qj(nv), rj(nr);
    for (int c0 = 0; c0 < nv; c0 += kJetWidth) {
      qj = q.cast<Jet>();
      for (int k = 0; k < kJetWidth && c0 + k < nv; ++k) qj[c0 + k].v[k] = 1.0;
      stack(mj, dj, qj, tj, fdj.get(), fddj.get(), rj);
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
  auto merit = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& rr) {
    return rr.squaredNorm() + w * (q - q_reference).squaredNorm();
  };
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
    res.message = std::string(r.head(n_place).cwiseAbs().maxCoeff() >= std::max(opt.tolerance, 1e-8)
                                  ? "targets not reached"
                                  : "not statically balanced") +
                  ": largest residual " + std::to_string(res.max_residual) + " after " +
                  std::to_string(res.iterations) +
                  " iterations (limits, unreachable targets or no balanced posture nearby)";
  return res;
}

}  // namespace nlp
}  // namespace mcmotion
