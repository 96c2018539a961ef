#pragma once
/// \file
/// \brief The interior-point KKT system condensed onto the primal and equality blocks, factored dense
/// (LAPACK's Bunch–Kaufman), with its inertia. Ipopt-free: the Ipopt adapter is ipopt_condensed_solver.hpp.
///
/// Ipopt's augmented system (IpAugSystemSolver.hpp) in x (n), s (m_d), y_c (m_c), y_d (m_d):
///
///     [ W + D_x      0      J_cᵀ    J_dᵀ ] [x  ]   [r_x]
///     [ 0            Σ_s    0       −I   ] [s  ] = [r_s]      Σ_s = D_s + δ_s I
///     [ J_c          0      C       0    ] [y_c]   [r_c]      C   = D_c − δ_c I
///     [ J_d          −I     0       G    ] [y_d]   [r_d]      G   = D_d − δ_d I
///
/// s = Σ_s⁻¹(r_s + y_d) and y_d = E⁻¹(J_d x − r_d − Σ_s⁻¹ r_s), with E = Σ_s⁻¹ − G (diagonal), leave
///
///     [ W + D_x + J_dᵀ E⁻¹ J_d   J_cᵀ ] [x  ]   [r_x + J_dᵀ E⁻¹ (r_d + Σ_s⁻¹ r_s)]
///     [ J_c                      C    ] [y_c] = [r_c                              ]
///
/// of size n + m_c, whatever the number of inequality rows (the SPT lift: 506 instead of 4 558). The two
/// eliminations are congruences, so by Sylvester's law the augmented system has the condensed system's
/// negative eigenvalues plus m_d (each eliminated pair [Σ_s −1; −1 G] has determinant −Σ_s·E < 0). E > 0
/// is required (Ipopt passes D_d = 0, so E = Σ_s⁻¹ + δ_d > 0); otherwise factor() reports Singular and
/// Ipopt raises δ_d.
///
/// J_dᵀ E⁻¹ J_d = Σ_rows b_r b_rᵀ with b_r = E_r^{-1/2} (row r of J_d) follows the rows' sparsity: rows with
/// few nonzeros (≤ kSparseRow: joint limits, a coordinate's bounds) are added as scalar outer products;
/// the others are grouped by identical column support (an SPT sample's friction and torque rows share the
/// control points that move that sample) and each group is one BLAS SYRK on its gathered dense block.
/// Each row thus costs (its nonzeros)² instead of n² (the three-phase transfer's rows touch one phase).
///
/// Deterministic: every buffer is owned here (Eigen's aligned storage), and the sums run in a fixed order
/// (the triplets in their given order, then BLAS on fixed shapes).

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "mcmotion/nlp/lapack.hpp"

namespace mcmotion {
namespace nlp {

/// A sparse block's structure: 0-based (row, column) of each value, duplicates summed. For the symmetric
/// W, either triangle (an entry and its mirror are one entry).
struct TripletPattern {
  int rows = 0, cols = 0;
  std::vector<int> row, col;
  int size() const { return static_cast<int>(row.size()); }
};

enum class KktStatus { Success, Singular };

class CondensedKkt {
 public:
  /// Rows of J_d with at most this many nonzero columns are added as scalar outer products.
  static constexpr int kSparseRow = 32;

  /// \brief The blocks' structures. \param w n × n (either triangle) \param jc m_c × n \param jd m_d × n
  void set_structure(const TripletPattern& w, const TripletPattern& jc, const TripletPattern& jd) {
    const int n = w.rows;
    if (w.cols != n || jc.cols != n || jd.cols != n || w.size() != static_cast<int>(w.col.size()) ||
        jc.size() != static_cast<int>(jc.col.size()) || jd.size() != static_cast<int>(jd.col.size()))
      throw std::invalid_argument("CondensedKkt: inconsistent block sizes");
    auto check = [](const TripletPattern& p, const char* name) {
      for (int k = 0; k < p.size(); ++k)
        if (p.row[k] < 0 || p.row[k] >= p.rows || p.col[k] < 0 || p.col[k] >= p.cols)
          throw std::invalid_argument(std::string("CondensedKkt: entry out of range in ") + name);
    };
    check(w, "W"), check(jc, "J_c"), check(jd, "J_d");
    w_ = w, jc_ = jc, jd_ = jd;
    n_ = n, mc_ = jc.rows, md_ = jd.rows;
    group_rows(jd);
    a_.resize(n_ + mc_, n_ + mc_);
    b_.resize(md_, n_);
    ipiv_.assign(n_ + mc_, 0);
    inv_sigma_.resize(md_), inv_e_.resize(md_), sqrt_inv_e_.resize(md_);
    factored_ = false;
  }

  int n() const { return n_; }
  int equality_rows() const { return mc_; }
  int inequality_rows() const { return md_; }

  /// \brief Forms and factors the condensed system.
  /// \param w_values W's values in its pattern's order (may be null when w_factor is 0)
  /// \param w_factor the factor on W (Ipopt: 0 or 1)
  /// \param dx D_x + δ_x (n) \param sigma_s Σ_s = D_s + δ_s (m_d, positive)
  /// \param c C = D_c − δ_c (m_c) \param g G = D_d − δ_d (m_d)
  /// \param jc_values, jd_values the Jacobian blocks' values in their patterns' order
  /// \return Singular when a pivot is exactly zero, a value is not finite or E ≤ 0 somewhere
  KktStatus factor(const double* w_values, double w_factor, const Eigen::VectorXd& dx, const Eigen::VectorXd& sigma_s,
                   const Eigen::VectorXd& c, const Eigen::VectorXd& g, const double* jc_values,
                   const double* jd_values) {
    if (dx.size() != n_ || sigma_s.size() != md_ || c.size() != mc_ || g.size() != md_)
      throw std::invalid_argument("CondensedKkt::factor: diagonal of the wrong size");
    factored_ = false;
    ++factorizations_;
    for (int i = 0; i < md_; ++i) {
      inv_sigma_[i] = 1.0 / sigma_s[i];
      const double e = inv_sigma_[i] - g[i];
      if (!(sigma_s[i] > 0.0) || !(e > 0.0) || !std::isfinite(e)) return KktStatus::Singular;
      inv_e_[i] = 1.0 / e;
    }
    // B = E^{-1/2} J_d, dense
    b_.setZero();
    for (int k = 0; k < jd_.size(); ++k) b_(jd_.row[k], jd_.col[k]) += jd_values[k];
    for (int i = 0; i < md_; ++i) b_.row(i) *= sqrt_inv_e_[i] = std::sqrt(inv_e_[i]);
    // lower triangle of A: W + D_x (+ BᵀB by SYRK), then J_c below and C on the diagonal
    a_.setZero();
    if (w_factor != 0.0)
      for (int k = 0; k < w_.size(); ++k) {
        const int i = std::max(w_.row[k], w_.col[k]), j = std::min(w_.row[k], w_.col[k]);
        a_(i, j) += w_factor * w_values[k];
      }
    for (int i = 0; i < n_; ++i) a_(i, i) += dx[i];
    add_jd_gram();
    for (int k = 0; k < jc_.size(); ++k) a_(n_ + jc_.row[k], jc_.col[k]) += jc_values[k];
    for (int i = 0; i < mc_; ++i) a_(n_ + i, n_ + i) += c[i];
    for (int j = 0; j < a_.cols(); ++j)
      for (int i = j; i < a_.rows(); ++i)
        if (!std::isfinite(a_(i, j))) return KktStatus::Singular;
    // Bunch–Kaufman
    const int m = static_cast<int>(a_.rows());
    if (m == 0) {
      negative_ = md_, factored_ = true;
      return KktStatus::Success;
    }
    const char uplo = 'L';
    int info = 0, lwork = -1;
    double query = 0.0;
    dsytrf_(&uplo, &m, a_.data(), &m, ipiv_.data(), &query, &lwork, &info);
    lwork = std::max(1, static_cast<int>(query));
    if (static_cast<int>(work_.size()) < lwork) work_.resize(lwork);
    dsytrf_(&uplo, &m, a_.data(), &m, ipiv_.data(), work_.data(), &lwork, &info);
    if (info < 0) throw std::logic_error("CondensedKkt: dsytrf rejected argument " + std::to_string(-info));
    if (info > 0) return KktStatus::Singular;
    negative_ = md_ + negative_pivots();
    factored_ = true;
    return KktStatus::Success;
  }

  /// Negative eigenvalues of the whole augmented system (n + 2 m_d + m_c), after a successful factor().
  int negative_eigenvalues() const { return negative_; }
  /// factor() calls so far (each forms and factors the condensed system once).
  long long factorizations() const { return factorizations_; }
  /// How J_dᵀ E⁻¹ J_d is formed: rows added as outer products, row groups (one SYRK each), and whether
  /// one dense SYRK over all rows was cheaper than both.
  int sparse_row_count() const { return static_cast<int>(sparse_rows_.size()); }
  int row_group_count() const { return static_cast<int>(groups_.size()); }
  bool dense_gram() const { return dense_gram_; }

  /// \brief Solves the augmented system with the last factors. \param rx (n) \param rs (m_d) \param rc (m_c)
  /// \param rd (m_d) right-hand sides \param x, s, yc, yd the solution (resized)
  void solve(const Eigen::VectorXd& rx, const Eigen::VectorXd& rs, const Eigen::VectorXd& rc,
             const Eigen::VectorXd& rd, Eigen::VectorXd& x, Eigen::VectorXd& s, Eigen::VectorXd& yc,
             Eigen::VectorXd& yd) const {
    if (!factored_) throw std::logic_error("CondensedKkt::solve: no factorization");
    if (rx.size() != n_ || rs.size() != md_ || rc.size() != mc_ || rd.size() != md_)
      throw std::invalid_argument("CondensedKkt::solve: right-hand side of the wrong size");
    // t = E⁻¹ (r_d + Σ_s⁻¹ r_s); rhs = [r_x + J_dᵀ t; r_c] with J_dᵀ t = Bᵀ E^{1/2} t
    Eigen::VectorXd u(md_);
    for (int i = 0; i < md_; ++i) u[i] = sqrt_inv_e_[i] * (rd[i] + inv_sigma_[i] * rs[i]);
    rhs_.resize(n_ + mc_);
    rhs_.head(n_) = rx;
    rhs_.head(n_).noalias() += b_.transpose() * u;
    rhs_.tail(mc_) = rc;
    const int m = n_ + mc_, one = 1;
    if (m > 0) {
      const char uplo = 'L';
      int info = 0;
      dsytrs_(&uplo, &m, &one, a_.data(), &m, ipiv_.data(), rhs_.data(), &m, &info);
      if (info != 0) throw std::logic_error("CondensedKkt: dsytrs failed");
    }
    x = rhs_.head(n_);
    yc = rhs_.tail(mc_);
    // y_d = E⁻¹ (J_d x − r_d − Σ_s⁻¹ r_s) = E^{-1/2} (B x) − E⁻¹ (r_d + Σ_s⁻¹ r_s)
    yd.resize(md_);
    yd.noalias() = b_ * x;
    s.resize(md_);
    for (int i = 0; i < md_; ++i) {
      yd[i] = sqrt_inv_e_[i] * yd[i] - inv_e_[i] * (rd[i] + inv_sigma_[i] * rs[i]);
      s[i] = inv_sigma_[i] * (rs[i] + yd[i]);
    }
  }

 private:
  /// Sorts J_d's rows into the sparse ones and groups of identical column support (set_structure).
  void group_rows(const TripletPattern& jd) {
    std::vector<std::vector<int>> cols(jd.rows);
    for (int k = 0; k < jd.size(); ++k) cols[jd.row[k]].push_back(jd.col[k]);
    sparse_rows_.clear(), groups_.clear();
    std::map<std::vector<int>, int> group_of;
    for (int r = 0; r < jd.rows; ++r) {
      std::vector<int>& c = cols[r];
      std::sort(c.begin(), c.end());
      c.erase(std::unique(c.begin(), c.end()), c.end());
      if (c.empty()) continue;
      if (static_cast<int>(c.size()) <= kSparseRow) {
        sparse_rows_.push_back({r, c});
        continue;
      }
      const auto [it, added] = group_of.emplace(c, static_cast<int>(groups_.size()));
      if (added) groups_.push_back({{}, c});
      groups_[it->second].rows.push_back(r);
    }
    // Grouping pays when its work (scalar outer products ~4× a BLAS flop, the gathers and scatters) is
    // below one dense SYRK over all rows; a J_d without shared supports (every row its own) gets the latter.
    double grouped = 0.0;
    for (const SparseRow& sr : sparse_rows_) grouped += 4.0 * sr.cols.size() * sr.cols.size();
    for (const RowGroup& g : groups_) {
      const double nr = g.rows.size(), nc = g.cols.size();
      grouped += nr * nc * nc + 4.0 * (nc * nc + nr * nc) + 2000.0;  // + a BLAS call's overhead
    }
    dense_gram_ = grouped >= static_cast<double>(jd.rows) * n_ * n_;
  }

  /// The lower triangle of a_ += Bᵀ B (B = E^{-1/2} J_d in b_), row group by row group.
  void add_jd_gram() {
    if (dense_gram_) {
      if (md_ > 0 && n_ > 0) {
        const char uplo = 'L', trans = 'T';
        const double one = 1.0;
        const int lda = md_, ldc = static_cast<int>(a_.rows());
        dsyrk_(&uplo, &trans, &n_, &md_, &one, b_.data(), &lda, &one, a_.data(), &ldc);
      }
      return;
    }
    for (const SparseRow& sr : sparse_rows_) {
      const int nc = static_cast<int>(sr.cols.size());
      for (int jj = 0; jj < nc; ++jj) {
        const double bj = b_(sr.row, sr.cols[jj]);
        for (int ii = jj; ii < nc; ++ii) a_(sr.cols[ii], sr.cols[jj]) += b_(sr.row, sr.cols[ii]) * bj;
      }
    }
    for (const RowGroup& g : groups_) {
      const int nr = static_cast<int>(g.rows.size()), nc = static_cast<int>(g.cols.size());
      gather_.resize(nr, nc);
      for (int jj = 0; jj < nc; ++jj)
        for (int ii = 0; ii < nr; ++ii) gather_(ii, jj) = b_(g.rows[ii], g.cols[jj]);
      gram_.resize(nc, nc);
      const char uplo = 'L', trans = 'T';
      const double one = 1.0, zero = 0.0;
      dsyrk_(&uplo, &trans, &nc, &nr, &one, gather_.data(), &nr, &zero, gram_.data(), &nc);
      for (int jj = 0; jj < nc; ++jj)
        for (int ii = jj; ii < nc; ++ii) a_(g.cols[ii], g.cols[jj]) += gram_(ii, jj);
    }
  }

  /// Negative eigenvalues of D (dsytrf's block diagonal; lower storage): a 2×2 block (ipiv < 0 on both of
  /// its rows) has one of each sign when its determinant is negative, two of its trace's sign otherwise.
  int negative_pivots() const {
    int neg = 0;
    const int m = static_cast<int>(a_.rows());
    for (int k = 0; k < m;) {
      if (ipiv_[k] > 0) {
        neg += a_(k, k) < 0.0;
        ++k;
      } else {
        const double a = a_(k, k), b = a_(k + 1, k), d = a_(k + 1, k + 1);
        const double det = a * d - b * b;
        neg += det < 0.0 ? 1 : (a + d < 0.0 ? 2 : 0);
        k += 2;
      }
    }
    return neg;
  }

  TripletPattern w_, jc_, jd_;
  int n_ = 0, mc_ = 0, md_ = 0;
  Eigen::MatrixXd a_, b_;
  std::vector<int> ipiv_;
  std::vector<double> work_;
  Eigen::VectorXd inv_sigma_, inv_e_, sqrt_inv_e_;
  /// J_d's rows by sparsity (group_rows): the sparse ones with their columns, the others grouped by support.
  struct SparseRow {
    int row;
    std::vector<int> cols;
  };
  struct RowGroup {
    std::vector<int> rows, cols;
  };
  std::vector<SparseRow> sparse_rows_;
  std::vector<RowGroup> groups_;
  bool dense_gram_ = true;  ///< one SYRK over all of B instead of the groups
  Eigen::MatrixXd gather_, gram_;
  mutable Eigen::VectorXd rhs_;
  int negative_ = 0;
  long long factorizations_ = 0;
  bool factored_ = false;
};

}  // namespace nlp
}  // namespace mcmotion
