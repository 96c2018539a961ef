#pragma once
/// \file
/// \brief Contact forces that balance the floating base and give the constant-torque (passive or
/// stimulated) joints their prescribed torques: the closed form of paper eqs. 8–13.
///
/// With C_i the ((n_base + N_e) x 3) block of point i — rows: the floating-base coordinates and the
/// constant-torque coordinates; entry (r, i) = A_iᵀ J_i.col(k_r), the effect η of force i on row r
/// (nonzero only when the point's body is in the subtree of the row's joint) — and b_r = D_{k_r} − target_r
/// (target 0 for base rows, Γ_e for constant-torque rows), the forces solve
///   min ½ Σ_i F_iᵀ W_i F_i   s.t.   Σ_i C_i F_i = b,     W_i = diag(β α, β α, β)         (eq. 8)
/// whose solution is F_i = W_i⁻¹ C_iᵀ λ with Ω λ = b, Ω = Σ_i C_i W_i⁻¹ C_iᵀ            (eqs. 11–13)
/// (our sign of F is the opposite of the paper's, see contact.hpp). Ω is factorized (LDLT), never
/// inverted. The joint torques are Γ = D − Σ_i J_iᵀ A_i F_i, so Γ_{k_r} = target_r exactly.
///
/// In Euler-angle base coordinates the base rows are the paper's [P̂_i A_i; A_i] rows premultiplied by
/// the (invertible) transpose of the base motion subspace: the same constraint set, hence the same forces.

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include "mcmotion/algorithm/jacobian.hpp"
#include "mcmotion/algorithm/rnea.hpp"
#include "mcmotion/contact/contact.hpp"

namespace mcmotion {

template <typename Scalar>
class ForceDistributionTpl;

/// \brief Buffers and results of one force distribution (one per thread).
template <typename Scalar>
struct ForceDistributionDataTpl {
  using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using MatrixX = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Vector3 = Vector3Tpl<Scalar>;

  explicit ForceDistributionDataTpl(const ForceDistributionTpl<Scalar>& fd);

  std::vector<Vector3> forces;                ///< per point, contact frame (environment on body)
  std::vector<Vector3> world_forces;          ///< per point, world axes
  std::vector<Vector3> positions;             ///< per point, world position
  std::vector<Matrix3Tpl<Scalar>> rotations;  ///< per point: A_i, world rotation of its contact frame
  MatrixX C;          ///< (n_rows x 3 n_points): the effects η (rows: base, then constant torques)
  MatrixX Omega;      ///< eq. 13
  VectorX b, lambda;  ///< eq. 12 right-hand side and multipliers
  VectorX tau;        ///< Γ = D − Σ J_iᵀ A_i F_i (size nv)
  std::vector<ForceTpl<Scalar>> subtree_wrench;  ///< world wrenches (about the origin) of the forces per subtree
  Eigen::LDLT<MatrixX> ldlt;                     ///< factorization of Omega (Jet scalars)
  Eigen::MatrixXd Omega_values;                  ///< plain values of Omega
  Eigen::LDLT<Eigen::MatrixXd> ldlt_values;      ///< their factorization (conditioning; the solve for double)
  bool ok = false;
  std::string message;           ///< why the solve failed, if it did
  double omega_condition = 0.0;  ///< condition estimate of Ω: max of LDLT's 1-norm estimate and the pivot ratio

  /// \brief Exact 2-norm condition number of Ω (eigenvalue ratio), for diagnostics.
  double omega_condition_number() const {
    const Eigen::VectorXd ev =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Omega_values, Eigen::EigenvaluesOnly).eigenvalues();
    return ev[0] > 0.0 ? ev[ev.size() - 1] / ev[0] : std::numeric_limits<double>::infinity();
  }
  double residual_base = 0.0;      ///< max |Γ| over the base rows (eq. 6)
  double residual_constant = 0.0;  ///< max |Γ_e − target| (eq. 7)
};

template <typename Scalar_>
class ForceDistributionTpl {
 public:
  using Scalar = Scalar_;
  using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using Data = ForceDistributionDataTpl<Scalar>;

  /// \param constant_torque names of the constant-torque coordinates (1-dof joint names or coordinate names)
  /// \param max_condition Ω with a larger condition number is reported as singular
  ForceDistributionTpl(const ModelTpl<Scalar>& model, std::vector<ContactTpl<Scalar>> contacts,
                       const std::vector<std::string>& constant_torque = {}, double max_condition = 1e12)
      : contacts_(std::move(contacts)), max_condition_(max_condition), nv_(model.nv()), nbodies_(model.nbodies()) {
    if (contacts_.empty()) throw std::invalid_argument("force distribution: no contacts");
    for (int i = 1; i < model.nbodies(); ++i)
      if (model.joint(i).type == JointType::Floating)
        for (int k = 0; k < 6; ++k) rows_.push_back(model.joint(i).idx_v + k);
    n_base_ = static_cast<int>(rows_.size());
    std::vector<int> contact_bodies;
    for (const auto& c : contacts_) {
      if (c.frame < 0 || c.frame >= model.nframes())
        throw std::invalid_argument("force distribution: contact '" + c.name + "' has no valid frame");
      if (c.points.empty()) throw std::invalid_argument("force distribution: contact '" + c.name + "' has no point");
      for (const auto& p : c.points) {
        if (!(scalar_value(p.mu) >= 0.0))
          throw std::invalid_argument("force distribution: contact '" + c.name + "': negative friction coefficient");
        if (!(scalar_value(p.alpha) > 0.0))
          throw std::invalid_argument("force distribution: contact '" + c.name + "': alpha must be positive");
        point_contact_.push_back(static_cast<int>(&c - contacts_.data()));
        point_body_.push_back(model.frame(c.frame).body);
        point_offset_.push_back(p.offset);
        point_alpha_.push_back(p.alpha);
      }
      contact_bodies.push_back(model.frame(c.frame).body);
    }
    std::set<int> seen;
    for (const auto& name : constant_torque) {
      const int k = model.idx_v(name);
      if (!seen.insert(k).second)
        throw std::invalid_argument("force distribution: constant-torque coordinate '" + name + "' given twice");
      const int body = model.coordinate_body(k);
      if (model.joint(body).type == JointType::Floating)
        throw std::invalid_argument("force distribution: '" + name + "' is a floating-base coordinate, not a joint");
      // Eq. 7 can hold only if the joint is in a closed chain through the environment: some contact in
      // its subtree and the rest of the loop (another contact, or the world for a fixed base) outside.
      bool inside = false, outside = n_base_ == 0;
      for (int b : contact_bodies) (model.in_subtree(body, b) ? inside : outside) = true;
      if (!inside || !outside)
        throw std::invalid_argument(
            "force distribution: constant-torque joint '" + name + "' is not in a closed kinematic chain (" +
            (inside ? "every contact is below it" : "no contact below it") + "): eq. 7 cannot be satisfied");
      rows_.push_back(k);
      row_names_.push_back(name);
    }
    row_body_.clear();
    for (int k : rows_) row_body_.push_back(model.coordinate_body(k));
    point_rows_.assign(point_body_.size(), {});
    for (std::size_t i = 0; i < point_body_.size(); ++i)
      for (int r = 0; r < n_rows(); ++r)
        if (model.in_subtree(row_body_[r], point_body_[i])) point_rows_[i].push_back(r);
    if (n_base_ == 0 && rows_.empty())
      throw std::invalid_argument(
          "force distribution: no floating base and no constant-torque joint: nothing to distribute");
  }

  int n_contacts() const { return static_cast<int>(contacts_.size()); }
  int n_points() const { return static_cast<int>(point_body_.size()); }
  int n_base_rows() const { return n_base_; }
  int n_rows() const { return static_cast<int>(rows_.size()); }
  int n_constant_torque() const { return n_rows() - n_base_; }
  const std::vector<ContactTpl<Scalar>>& contacts() const { return contacts_; }
  /// Coordinate of each row of C (base rows first).
  const std::vector<int>& row_coordinates() const { return rows_; }
  int point_contact(int i) const { return point_contact_[i]; }
  /// Index of the first point of contact c (its points are consecutive).
  int contact_first_point(int c) const {
    int i = 0;
    for (int k = 0; k < c; ++k) i += static_cast<int>(contacts_.at(k).points.size());
    return i;
  }
  /// Actuated coordinates (neither floating base nor constant torque) with a finite effort limit.
  std::vector<int> torque_limited_coordinates(const ModelTpl<Scalar>& model) const {
    std::vector<int> out;
    for (int k = 0; k < model.nv(); ++k)
      if (std::find(rows_.begin(), rows_.end(), k) == rows_.end() &&
          std::isfinite(scalar_value(model.effort_limit()[k])))
        out.push_back(k);
    return out;
  }
  /// World resultant of contact c's point forces (`world_forces` as in Data::world_forces).
  Vector3Tpl<Scalar> resultant(const std::vector<Vector3Tpl<Scalar>>& world_forces, int c) const {
    Vector3Tpl<Scalar> sum = Vector3Tpl<Scalar>::Zero();
    const int i0 = contact_first_point(c), n = static_cast<int>(contacts_.at(c).points.size());
    for (int i = i0; i < i0 + n; ++i) sum += world_forces.at(i);
    return sum;
  }

  /// \brief Effects η (the rows of C) and contact geometry, from data.oMi and data.J (after
  /// compute_joint_jacobians for the current q).
  void compute_effects(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data, Data& fd) const {
    for (int i = 0; i < n_points(); ++i) {
      const auto& fr = model.frame(contacts_[point_contact_[i]].frame);
      const SE3Tpl<Scalar> oMc = data.oMi[fr.body] * fr.body_T_frame;
      fd.rotations[i] = oMc.rotation;
      fd.positions[i] = oMc.act(point_offset_[i]);
      fd.C.middleCols(3 * i, 3).setZero();
      for (const int r : point_rows_[i]) {
        const auto col = data.J.col(rows_[r]);
        const Vector3Tpl<Scalar> v = col.template head<3>() + col.template tail<3>().cross(fd.positions[i]);
        fd.C.template block<1, 3>(r, 3 * i) = (fd.rotations[i].transpose() * v).transpose();
      }
    }
  }

  /// \brief Forces, multipliers and torques (eqs. 11–13, then Γ).
  /// \param D contact-free inverse dynamics rnea(q, v, a) (size nv)
  /// \param beta repartition weight of each contact (> 0)
  /// \param targets prescribed torque of each constant-torque coordinate (size n_constant_torque())
  /// Needs data.oMi and data.J of the same q (compute_joint_jacobians). Returns fd.ok; on failure the
  /// forces are zero and fd.message says why (never NaN).
  bool solve(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data, const VectorX& D, const VectorX& beta,
             const VectorX& targets, Data& fd) const {
    check_inputs(model, D, beta, targets);
    compute_effects(model, data, fd);
    return solve_impl(model, data, D, beta, targets, fd, true);
  }

  /// \brief solve() with the effects (fd.C, fd.rotations, fd.positions) already in `fd`, e.g. cast from a
  /// double solve at the same q by a derivative pass along directions that do not move q. With
  /// `check_condition` false the conditioning test (and fd.omega_condition) is skipped: for passes that
  /// follow a double solve at the same point, which has passed it.
  bool solve_from_effects(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data, const VectorX& D,
                          const VectorX& beta, const VectorX& targets, Data& fd, bool check_condition) const {
    check_inputs(model, D, beta, targets);
    return solve_impl(model, data, D, beta, targets, fd, check_condition);
  }

  /// \brief The Jet solve along directions that move D only (q and β fixed), for Scalar = ceres::Jet.
  /// `base` is the double solve at the same q and β; fd.rotations, fd.positions and `data` hold its
  /// kinematics as constant Jets. Ω, the effects and the weights do not move, so λ, the forces and Γ are
  /// affine in D: their derivative parts come from base's factorization (one solve with N right-hand
  /// sides), with no Jet arithmetic on Ω.
  template <typename Base>
  bool solve_along_dynamics(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data, const VectorX& D,
                            const VectorX& beta, const Base& base, Data& fd) const {
    constexpr int N = Scalar::DIMENSION;
    using MatrixXN = Eigen::Matrix<double, Eigen::Dynamic, N>;
    if (D.size() != model.nv()) throw std::invalid_argument("force distribution: D has the wrong size");
    if (!base.ok) {
      fail(fd, base.message);
      return false;
    }
    MatrixXN bd(n_rows(), N);
    for (int r = 0; r < n_rows(); ++r) bd.row(r) = D[rows_[r]].v.transpose();
    const MatrixXN ld = base.ldlt_values.solve(bd);
    for (int r = 0; r < n_rows(); ++r) fd.lambda[r] = Scalar(base.lambda[r], ld.row(r).transpose());
    for (int i = 0; i < n_points(); ++i) {
      const Eigen::Vector3d winv =
          inverse_weights(scalar_value(beta[point_contact_[i]]), scalar_value(point_alpha_[i]));
      const Eigen::Matrix<double, 3, N> Fd = winv.asDiagonal() * (base.C.middleCols(3 * i, 3).transpose() * ld);
      const Eigen::Matrix<double, 3, N> Wd = base.rotations[i] * Fd;
      for (int c = 0; c < 3; ++c) {
        fd.forces[i][c] = Scalar(base.forces[i][c], Fd.row(c).transpose());
        fd.world_forces[i][c] = Scalar(base.world_forces[i][c], Wd.row(c).transpose());
      }
    }
    joint_torques(model, data, D, fd);
    fd.residual_base = base.residual_base;
    fd.residual_constant = base.residual_constant;
    fd.ok = true;
    fd.message.clear();
    return true;
  }

  /// \brief Convenience: rnea(q, v, a) with the joint Jacobians of q (one pass), then solve.
  bool compute(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data, const ConstVectorRef<Scalar>& q,
               const ConstVectorRef<Scalar>& v, const ConstVectorRef<Scalar>& a, const VectorX& beta,
               const VectorX& targets, Data& fd) const {
    rnea_and_jacobians(model, data, q, v, a);
    return solve(model, data, data.tau, beta, targets, fd);
  }

 private:
  /// W_i⁻¹ = diag(β α, β α, β)⁻¹ (eq. 8).
  template <typename T>
  static Eigen::Matrix<T, 3, 1> inverse_weights(const T& beta, const T& alpha) {
    const T t = T(1) / (beta * alpha);
    return Eigen::Matrix<T, 3, 1>(t, t, T(1) / beta);
  }
  bool solve_impl(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data, const VectorX& D, const VectorX& beta,
                  const VectorX& targets, Data& fd, bool check_condition) const {
    // Ω = Σ_i C_i W_i⁻¹ C_iᵀ over the rows each point moves (point_rows_, ascending), lower triangle, then
    // mirrored: explicit products (on Jet and Taylor scalars Eigen's dense product went through its GEMM
    // kernels, packing included, for these 8 × 3 blocks; benchmarks/README.md, "KKT solver")
    fd.Omega.setZero();
    for (int i = 0; i < n_points(); ++i) {
      const Eigen::Matrix<Scalar, 3, 1> winv = inverse_weights(beta[point_contact_[i]], point_alpha_[i]);
      const std::vector<int>& rs = point_rows_[i];
      for (std::size_t a = 0; a < rs.size(); ++a) {
        const int r = rs[a];
        const Scalar g0 = fd.C(r, 3 * i) * winv[0], g1 = fd.C(r, 3 * i + 1) * winv[1], g2 = fd.C(r, 3 * i + 2) * winv[2];
        for (std::size_t b = 0; b <= a; ++b) {
          const int t = rs[b];
          fd.Omega(r, t) += g0 * fd.C(t, 3 * i) + g1 * fd.C(t, 3 * i + 1) + g2 * fd.C(t, 3 * i + 2);
        }
      }
    }
    for (int r = 0; r < n_rows(); ++r)
      for (int t = 0; t < r; ++t) fd.Omega(t, r) = fd.Omega(r, t);
    for (int r = 0; r < n_rows(); ++r) fd.b[r] = D[rows_[r]] - (r < n_base_ ? Scalar(0) : targets[r - n_base_]);
    // Conditioning, on the plain values: LDLT's 1-norm reciprocal condition estimate (cheap; the exact
    // 2-norm figure is omega_condition_number()).
    if (check_condition && !condition_ok(fd)) return false;
    if constexpr (!std::is_same<Scalar, double>::value) fd.ldlt.compute(fd.Omega);
    if constexpr (std::is_same<Scalar, double>::value) {
      if (!check_condition) fd.ldlt_values.compute(fd.Omega);
      fd.lambda = fd.ldlt_values.solve(fd.b);
    } else {
      fd.lambda = fd.ldlt.solve(fd.b);
    }
    for (int i = 0; i < n_points(); ++i) {  // F_i = W_i⁻¹ C_iᵀ λ over the rows the point moves
      const Eigen::Matrix<Scalar, 3, 1> winv = inverse_weights(beta[point_contact_[i]], point_alpha_[i]);
      for (int c = 0; c < 3; ++c) {
        Scalar f(0);
        for (const int r : point_rows_[i]) f += fd.C(r, 3 * i + c) * fd.lambda[r];
        fd.forces[i][c] = winv[c] * f;
      }
      fd.world_forces[i] = fd.rotations[i] * fd.forces[i];
    }
    joint_torques(model, data, D, fd);
    fd.residual_base = 0.0;
    fd.residual_constant = 0.0;
    for (int r = 0; r < n_rows(); ++r) {
      const double e =
          std::abs(scalar_value(fd.tau[rows_[r]]) - (r < n_base_ ? 0.0 : scalar_value(targets[r - n_base_])));
      (r < n_base_ ? fd.residual_base : fd.residual_constant) =
          std::max(r < n_base_ ? fd.residual_base : fd.residual_constant, e);
    }
    fd.ok = true;
    fd.message.clear();
    return true;
  }
  void check_inputs(const ModelTpl<Scalar>& model, const VectorX& D, const VectorX& beta,
                    const VectorX& targets) const {
    if (D.size() != model.nv()) throw std::invalid_argument("force distribution: D has the wrong size");
    if (beta.size() != n_contacts())
      throw std::invalid_argument("force distribution: " + std::to_string(beta.size()) + " weights beta for " +
                                  std::to_string(n_contacts()) + " contacts");
    if (targets.size() != n_constant_torque())
      throw std::invalid_argument("force distribution: " + std::to_string(targets.size()) + " target torques for " +
                                  std::to_string(n_constant_torque()) + " constant-torque joints");
    for (int c = 0; c < n_contacts(); ++c)
      if (!(scalar_value(beta[c]) > 0.0) || !is_finite_value(beta[c]))
        throw std::invalid_argument("force distribution: beta of contact '" + contacts_[c].name + "' must be positive");
  }
  /// Ω's conditioning on its plain values (false, with the reason in fd, if too large).
  bool condition_ok(Data& fd) const {
    for (int i = 0; i < n_rows(); ++i)
      for (int j = 0; j < n_rows(); ++j) fd.Omega_values(i, j) = scalar_value(fd.Omega(i, j));
    fd.ldlt_values.compute(fd.Omega_values);
    // Zero pivots do not lower LDLT's rcond (its solve skips them), so the pivot ratio is checked as well.
    double rcond = 0.0;
    if (fd.Omega_values.allFinite() && fd.ldlt_values.info() == Eigen::Success && fd.ldlt_values.isPositive()) {
      const Eigen::VectorXd piv = fd.ldlt_values.vectorD().cwiseAbs();
      rcond = std::min(fd.ldlt_values.rcond(), piv.maxCoeff() > 0.0 ? piv.minCoeff() / piv.maxCoeff() : 0.0);
    }
    fd.omega_condition = rcond > 0.0 ? 1.0 / rcond : std::numeric_limits<double>::infinity();
    if (!(fd.omega_condition <= max_condition_)) {
      fail(fd, "Omega is singular or badly conditioned (condition estimate " + std::to_string(fd.omega_condition) +
                   "): the contacts cannot balance the base" +
                   (n_constant_torque() ? " and the constant-torque joints" : std::string()));
      return false;
    }
    return true;
  }
  /// Γ = D − Σ_i J_iᵀ f_i via subtree sums of the world wrenches (O(n), no contact Jacobian).
  void joint_torques(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data, const VectorX& D, Data& fd) const {
    for (auto& w : fd.subtree_wrench) w.setZero();
    for (int i = 0; i < n_points(); ++i) {
      auto& w = fd.subtree_wrench[point_body_[i]];
      w.linear += fd.world_forces[i];
      w.angular += fd.positions[i].cross(fd.world_forces[i]);
    }
    for (int b = model.nbodies() - 1; b > 0; --b)
      if (model.parent(b) > 0) fd.subtree_wrench[model.parent(b)] += fd.subtree_wrench[b];
    fd.tau = D;
    for (int b = 1; b < model.nbodies(); ++b) {
      const auto& jm = model.joint(b);
      const auto& w = fd.subtree_wrench[b];
      for (int k = jm.idx_v; k < jm.idx_v + jm.nv; ++k)
        fd.tau[k] -= data.J.col(k).template head<3>().dot(w.linear) + data.J.col(k).template tail<3>().dot(w.angular);
    }
  }

  void fail(Data& fd, const std::string& why) const {
    fd.ok = false;
    fd.message = why;
    for (auto& f : fd.forces) f.setZero();
    for (auto& f : fd.world_forces) f.setZero();
    fd.lambda.setZero();
  }

  template <typename>
  friend struct ForceDistributionDataTpl;
  std::vector<ContactTpl<Scalar>> contacts_;
  double max_condition_;
  int nv_, nbodies_;
  int n_base_ = 0;
  std::vector<int> rows_, row_body_;
  std::vector<std::string> row_names_;
  std::vector<int> point_contact_, point_body_;
  std::vector<std::vector<int>> point_rows_;  ///< per point: the rows of C it moves (its body in the row's subtree)
  std::vector<Vector3Tpl<Scalar>> point_offset_;
  std::vector<Scalar> point_alpha_;
};

template <typename Scalar>
ForceDistributionDataTpl<Scalar>::ForceDistributionDataTpl(const ForceDistributionTpl<Scalar>& fd)
    : forces(fd.n_points(), Vector3::Zero()), world_forces(fd.n_points(), Vector3::Zero()),
      positions(fd.n_points(), Vector3::Zero()), rotations(fd.n_points(), Matrix3Tpl<Scalar>::Identity()),
      C(MatrixX::Zero(fd.n_rows(), 3 * fd.n_points())), Omega(MatrixX::Zero(fd.n_rows(), fd.n_rows())),
      b(VectorX::Zero(fd.n_rows())), lambda(VectorX::Zero(fd.n_rows())), tau(VectorX::Zero(fd.nv_)),
      subtree_wrench(fd.nbodies_, ForceTpl<Scalar>::Zero()), ldlt(fd.n_rows()),
      Omega_values(Eigen::MatrixXd::Zero(fd.n_rows(), fd.n_rows())), ldlt_values(fd.n_rows()) {}

using ForceDistribution = ForceDistributionTpl<double>;
using ForceDistributionData = ForceDistributionDataTpl<double>;

}  // namespace mcmotion
