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
/// The points of a contact share its frame (rotation A, origin t) and differ by constant offsets o_i, so the
/// work runs per contact: with y_r = (a_r, w_r), the effects on row r of a unit force and a unit moment at
/// the frame's origin in contact axes (a_r = Aᵀ(J_v + J_ω × t), w_r = Aᵀ J_ω),
///   C_i row r = G_i y_r,   G_i = [I, −[o_i]×],   W_i⁻¹ = Dα_i / β,   Dα_i = diag(1/α_i, 1/α_i, 1),
///   Ω = Σ_c (1/β_c) Y_c M_c Y_cᵀ = Σ_c (1/β_c) Z_c Z_cᵀ,   M_c = Σ_{i∈c} G_iᵀ Dα_i G_i = S_c S_cᵀ
///   (6 x 6, constant; S_c from its pivoted LDLᵀ, one column per positive pivot),  Z_c = Y_c S_c,
///   F_i = Dα_i G_i ũ_c,   ũ_c = (1/β_c) Y_cᵀ λ,
/// so the products with the scalar's derivative parts are per contact, and the points' are with constants.
/// The solve reads Y (not C); compute_frame_effects skips C for derivative passes. The points' offsets, α
/// and the contact frames' placements in their bodies are constants of the model: their plain values (as
/// given to the constructor) are used.
///
/// In Euler-angle base coordinates the base rows are the paper's [P̂_i A_i; A_i] rows premultiplied by
/// the (invertible) transpose of the base motion subspace: the same constraint set, hence the same forces.

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <set>
#include <stdexcept>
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
  std::vector<Vector3> frame_origins;         ///< per contact: world position of its frame's origin
  MatrixX C;          ///< (n_rows x 3 n_points): the effects η (rows: base, then constant torques)
  MatrixX Y;          ///< (n_rows x 6 n_contacts): per contact, the effects y_r of a unit force (3), then a
                      ///< unit moment (3), at its frame's origin in contact axes (file comment)
  MatrixX Z;          ///< (n_rows x 6 n_contacts): Z_c = Y_c S_c per contact (file comment), a buffer of the solve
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

  /// \brief The effects and contact geometry (Y, rotations, positions, frame origins, and C unless
  /// `with_points` is false) of `o`, cast to this scalar (constants): for passes that do not move q, after
  /// compute_effects at the same q. The solve reads Y, not C.
  template <typename S>
  void set_effects(const ForceDistributionDataTpl<S>& o, bool with_points = true) {
    if (with_points) C = o.C.template cast<Scalar>();
    Y = o.Y.template cast<Scalar>();
    for (std::size_t i = 0; i < rotations.size(); ++i) {
      rotations[i] = o.rotations[i].template cast<Scalar>();
      positions[i] = o.positions[i].template cast<Scalar>();
    }
    for (std::size_t c = 0; c < frame_origins.size(); ++c) frame_origins[c] = o.frame_origins[c].template cast<Scalar>();
  }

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
        Eigen::Vector3d o;
        for (int k = 0; k < 3; ++k) o[k] = scalar_value(p.offset[k]);
        point_offset_.push_back(o);
        point_dalpha_.push_back(1.0 / scalar_value(p.alpha));
      }
      contact_body_.push_back(model.frame(c.frame).body);
    }
    for (std::size_t c = 0, i = 0; c < contacts_.size(); ++c) {  // M_c = Σ_i G_iᵀ Dα_i G_i
      contact_first_.push_back(static_cast<int>(i));
      const auto& fr = model.frame(contacts_[c].frame);
      SE3 f;
      for (int a = 0; a < 3; ++a) {
        f.translation[a] = scalar_value(fr.body_T_frame.translation[a]);
        for (int b = 0; b < 3; ++b) f.rotation(a, b) = scalar_value(fr.body_T_frame.rotation(a, b));
      }
      contact_frame_.push_back(f);
      Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Zero();
      for (std::size_t k = 0; k < contacts_[c].points.size(); ++k, ++i) {
        Eigen::Matrix<double, 3, 6> G;
        G << Eigen::Matrix3d::Identity(), -skew(point_offset_[i]);
        const Eigen::Vector3d d(point_dalpha_[i], point_dalpha_[i], 1.0);
        M += G.transpose() * d.asDiagonal() * G;
      }
      // S_c with S_c S_cᵀ = M_c (PSD; rank 3 for one point, 6 from three points off a line): pivoted LDLᵀ,
      // the columns of the zero pivots dropped. Pᵀ L √D is lower triangular up to the permutation.
      const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(M);
      const Eigen::Matrix<double, 6, 1> d = ldlt.vectorD();
      Eigen::Matrix<double, 6, 6> L = ldlt.matrixL();
      const Eigen::Matrix<double, 6, 6> PL = ldlt.transpositionsP().transpose() * L;
      std::vector<int> keep;
      for (int k = 0; k < 6; ++k)
        if (d[k] > 1e-12 * d.cwiseAbs().maxCoeff()) keep.push_back(k);
      Eigen::Matrix<double, 6, Eigen::Dynamic> S(6, static_cast<int>(keep.size()));
      for (std::size_t k = 0; k < keep.size(); ++k) S.col(static_cast<int>(k)) = PL.col(keep[k]) * std::sqrt(d[keep[k]]);
      contact_S_.push_back(S);
    }
    contact_first_.push_back(static_cast<int>(point_body_.size()));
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
      for (int b : contact_body_) (model.in_subtree(body, b) ? inside : outside) = true;
      if (!inside || !outside)
        throw std::invalid_argument(
            "force distribution: constant-torque joint '" + name + "' is not in a closed kinematic chain (" +
            (inside ? "every contact is below it" : "no contact below it") + "): eq. 7 cannot be satisfied");
      rows_.push_back(k);
      row_names_.push_back(name);
    }
    row_body_.clear();
    for (int k : rows_) row_body_.push_back(model.coordinate_body(k));
    contact_rows_.assign(contacts_.size(), {});
    for (std::size_t c = 0; c < contacts_.size(); ++c)
      for (int r = 0; r < n_rows(); ++r)
        if (model.in_subtree(row_body_[r], contact_body_[c])) contact_rows_[c].push_back(r);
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
    if (c < 0 || c >= n_contacts()) throw std::out_of_range("force distribution: no contact " + std::to_string(c));
    return contact_first_[c];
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
    for (int i = contact_first_point(c); i < contact_first_[c + 1]; ++i) sum += world_forces.at(i);
    return sum;
  }

  /// \brief Effects η (the rows of C, and Y) and contact geometry, from data.oMi and data.J (after
  /// compute_joint_jacobians for the current q).
  void compute_effects(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data, Data& fd) const {
    compute_frame_effects(model, data, fd);
    for (int c = 0; c < n_contacts(); ++c)
      for (int r = 0; r < n_rows(); ++r)
        for (int i = contact_first_[c]; i < contact_first_[c + 1]; ++i)  // G_i y_r = a + w × o_i
          fd.C.template block<1, 3>(r, 3 * i) =
              (fd.Y.template block<1, 3>(r, 6 * c).transpose() +
               cross_constant(fd.Y.template block<1, 3>(r, 6 * c + 3).transpose(), point_offset_[i]))
                  .transpose();
  }
  /// \brief compute_effects without C (the points' effects, which the solve does not read): Y, the rotations,
  /// positions and frame origins. For derivative passes; C is left as it was.
  void compute_frame_effects(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data, Data& fd) const {
    (void)model;
    for (int c = 0; c < n_contacts(); ++c) {
      // the contact frame: oMi ∘ body_T_frame, the latter a constant (products with doubles)
      const Matrix3Tpl<Scalar>& Rb = data.oMi[contact_body_[c]].rotation;
      const Eigen::Matrix3d& Rf = contact_frame_[c].rotation;
      Matrix3Tpl<Scalar> R;
      for (int k = 0; k < 3; ++k) R.col(k) = times_constant(Rb, Rf.col(k));
      const Vector3Tpl<Scalar> t = data.oMi[contact_body_[c]].translation + times_constant(Rb, contact_frame_[c].translation);
      fd.frame_origins[c] = t;
      for (int i = contact_first_[c]; i < contact_first_[c + 1]; ++i) {
        fd.rotations[i] = R;
        fd.positions[i] = t + times_constant(R, point_offset_[i]);
      }
      fd.Y.middleCols(6 * c, 6).setZero();
      for (const int r : contact_rows_[c]) {
        const auto col = data.J.col(rows_[r]);
        const Vector3Tpl<Scalar> w = col.template tail<3>();
        fd.Y.template block<1, 3>(r, 6 * c) = (R.transpose() * (col.template head<3>() + w.cross(t))).transpose();
        fd.Y.template block<1, 3>(r, 6 * c + 3) = (R.transpose() * w).transpose();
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
      const double ib = 1.0 / scalar_value(beta[point_contact_[i]]);
      const Eigen::Vector3d winv(ib * point_dalpha_[i], ib * point_dalpha_[i], ib);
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
  /// v × o with a constant o (products of the scalar with doubles only).
  static MCMOTION_INLINE Vector3Tpl<Scalar> cross_constant(const Vector3Tpl<Scalar>& v, const Eigen::Vector3d& o) {
    return Vector3Tpl<Scalar>(v[1] * o[2] - v[2] * o[1], v[2] * o[0] - v[0] * o[2], v[0] * o[1] - v[1] * o[0]);
  }
  /// R o with a constant o.
  static MCMOTION_INLINE Vector3Tpl<Scalar> times_constant(const Matrix3Tpl<Scalar>& R, const Eigen::Vector3d& o) {
    return Vector3Tpl<Scalar>(R(0, 0) * o[0] + R(0, 1) * o[1] + R(0, 2) * o[2], R(1, 0) * o[0] + R(1, 1) * o[1] + R(1, 2) * o[2],
                              R(2, 0) * o[0] + R(2, 1) * o[1] + R(2, 2) * o[2]);
  }
  bool solve_impl(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data, const VectorX& D, const VectorX& beta,
                  const VectorX& targets, Data& fd, bool check_condition) const {
    // Ω = Σ_c (1/β_c) Z_c Z_cᵀ over the rows each contact moves (contact_rows_, ascending), lower
    // triangle, then mirrored: explicit products (on Jet and Taylor scalars Eigen's dense product went through
    // its GEMM kernels, packing included, for these small blocks; benchmarks/README.md, "KKT solver")
    fd.Omega.setZero();
    for (int c = 0; c < n_contacts(); ++c) {  // Ω += (1/β_c) Z_c Z_cᵀ, Z_c = Y_c S_c, over the contact's rows
      const Scalar ib = Scalar(1) / beta[c];
      const std::vector<int>& rs = contact_rows_[c];
      const Eigen::Matrix<double, 6, Eigen::Dynamic>& S = contact_S_[c];
      const int rank = static_cast<int>(S.cols());
      for (const int r : rs)
        for (int k = 0; k < rank; ++k) {
          Scalar z(0);
          for (int l = 0; l < 6; ++l)
            if (S(l, k) != 0.0) z += fd.Y(r, 6 * c + l) * S(l, k);
          fd.Z(r, 6 * c + k) = z;
        }
      for (std::size_t a = 0; a < rs.size(); ++a)
        for (std::size_t b = 0; b <= a; ++b) {
          Scalar o = fd.Z(rs[a], 6 * c) * fd.Z(rs[b], 6 * c);
          for (int k = 1; k < rank; ++k) o += fd.Z(rs[a], 6 * c + k) * fd.Z(rs[b], 6 * c + k);
          fd.Omega(rs[a], rs[b]) += ib * o;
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
    for (int c = 0; c < n_contacts(); ++c) {  // F_i = Dα_i G_i ũ_c, ũ_c = (1/β_c) Y_cᵀ λ over its rows
      Eigen::Matrix<Scalar, 6, 1> u = Eigen::Matrix<Scalar, 6, 1>::Zero();
      for (const int r : contact_rows_[c])
        for (int k = 0; k < 6; ++k) u[k] += fd.Y(r, 6 * c + k) * fd.lambda[r];
      u *= Scalar(1) / beta[c];
      const Vector3Tpl<Scalar> ua = u.template head<3>(), uw = u.template tail<3>();
      for (int i = contact_first_[c]; i < contact_first_[c + 1]; ++i) {
        const Vector3Tpl<Scalar> g = ua + cross_constant(uw, point_offset_[i]);
        fd.forces[i] = Vector3Tpl<Scalar>(g[0] * point_dalpha_[i], g[1] * point_dalpha_[i], g[2]);
        fd.world_forces[i] = fd.rotations[i] * fd.forces[i];
      }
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
    for (int c = 0; c < n_contacts(); ++c) {  // about the origin: t × Σ A F_i + A Σ o_i × F_i
      Vector3Tpl<Scalar> f = Vector3Tpl<Scalar>::Zero(), m = Vector3Tpl<Scalar>::Zero();
      for (int i = contact_first_[c]; i < contact_first_[c + 1]; ++i) {
        f += fd.world_forces[i];
        m -= cross_constant(fd.forces[i], point_offset_[i]);
      }
      auto& w = fd.subtree_wrench[contact_body_[c]];
      w.linear += f;
      w.angular += fd.frame_origins[c].cross(f) + fd.rotations[contact_first_[c]] * m;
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
  std::vector<int> contact_first_;               ///< first point of each contact, then n_points()
  std::vector<int> contact_body_;                ///< the body of each contact's frame
  std::vector<SE3> contact_frame_;               ///< each contact frame in its body (constants)
  std::vector<std::vector<int>> contact_rows_;   ///< per contact: the rows it moves (its body in the row's subtree)
  std::vector<Eigen::Vector3d> point_offset_;    ///< o_i (constants)
  std::vector<double> point_dalpha_;             ///< 1 / α_i (constants)
  std::vector<Eigen::Matrix<double, 6, Eigen::Dynamic>> contact_S_;  ///< S_c S_cᵀ = M_c = Σ_i G_iᵀ Dα_i G_i (6 x rank)
};

template <typename Scalar>
ForceDistributionDataTpl<Scalar>::ForceDistributionDataTpl(const ForceDistributionTpl<Scalar>& fd)
    : forces(fd.n_points(), Vector3::Zero()), world_forces(fd.n_points(), Vector3::Zero()),
      positions(fd.n_points(), Vector3::Zero()), rotations(fd.n_points(), Matrix3Tpl<Scalar>::Identity()),
      frame_origins(fd.n_contacts(), Vector3::Zero()), C(MatrixX::Zero(fd.n_rows(), 3 * fd.n_points())),
      Y(MatrixX::Zero(fd.n_rows(), 6 * fd.n_contacts())), Z(MatrixX::Zero(fd.n_rows(), 6 * fd.n_contacts())), Omega(MatrixX::Zero(fd.n_rows(), fd.n_rows())),
      b(VectorX::Zero(fd.n_rows())), lambda(VectorX::Zero(fd.n_rows())), tau(VectorX::Zero(fd.nv_)),
      subtree_wrench(fd.nbodies_, ForceTpl<Scalar>::Zero()), ldlt(fd.n_rows()),
      Omega_values(Eigen::MatrixXd::Zero(fd.n_rows(), fd.n_rows())), ldlt_values(fd.n_rows()) {}

using ForceDistribution = ForceDistributionTpl<double>;
using ForceDistributionData = ForceDistributionDataTpl<double>;

}  // namespace mcmotion
