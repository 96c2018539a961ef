#pragma once
/// \file
/// \brief CondensedKkt (condensed_kkt.hpp) as Ipopt's augmented-system solver (`linear_solver custom`):
/// Ipopt hands the W, J_c, J_d and diagonal blocks separately, this solver condenses the inequality block
/// into the primal one, factors the n + m_c system dense and reports the inertia. Selected by
/// SolverOptions::kkt_solver = KktSolver::Condensed (ipopt_solver.hpp).
///
/// Needs Ipopt's internal headers (IpAugSystemSolver.hpp, IpAlgBuilder.hpp, IpTripletHelper.hpp), which
/// Debian does not install: scripts/install_deps.sh unpacks them from Debian's source package of the same
/// version, and cmake/mcmotionIpopt.cmake puts them on the include path with BLAS and LAPACK.
/// MCMOTION_HAVE_CONDENSED_KKT (kkt_solver.hpp) is 1 when they are there, 0 otherwise.

#include "mcmotion/nlp/kkt_solver.hpp"

#if MCMOTION_HAVE_CONDENSED_KKT

#include <IpAlgBuilder.hpp>
#include <IpAugSystemSolver.hpp>
#include <IpTNLPAdapter.hpp>
#include <IpTripletHelper.hpp>

#include <Eigen/Core>

#include <string>
#include <vector>

#include "mcmotion/nlp/condensed_kkt.hpp"

namespace mcmotion {
namespace nlp {
namespace detail {

class CondensedAugSystemSolver : public Ipopt::AugSystemSolver {
 public:
  bool InitializeImpl(const Ipopt::OptionsList&, const std::string&) override {
    tags_valid_ = false;  // a new solve (or re-solve): factor on the first call
    return true;
  }

  Ipopt::ESymSolverStatus MultiSolve(const Ipopt::SymMatrix* W, double W_factor, const Ipopt::Vector* D_x,
                                     double delta_x, const Ipopt::Vector* D_s, double delta_s,
                                     const Ipopt::Matrix* J_c, const Ipopt::Vector* D_c, double delta_c,
                                     const Ipopt::Matrix* J_d, const Ipopt::Vector* D_d, double delta_d,
                                     std::vector<Ipopt::SmartPtr<const Ipopt::Vector>>& rhs_xV,
                                     std::vector<Ipopt::SmartPtr<const Ipopt::Vector>>& rhs_sV,
                                     std::vector<Ipopt::SmartPtr<const Ipopt::Vector>>& rhs_cV,
                                     std::vector<Ipopt::SmartPtr<const Ipopt::Vector>>& rhs_dV,
                                     std::vector<Ipopt::SmartPtr<Ipopt::Vector>>& sol_xV,
                                     std::vector<Ipopt::SmartPtr<Ipopt::Vector>>& sol_sV,
                                     std::vector<Ipopt::SmartPtr<Ipopt::Vector>>& sol_cV,
                                     std::vector<Ipopt::SmartPtr<Ipopt::Vector>>& sol_dV, bool check_NegEVals,
                                     Ipopt::Index numberOfNegEVals) override {
    using Ipopt::TripletHelper;
    if (W == nullptr) W_factor = 0.0;
    if (!same_structure(W, *J_c, *J_d)) set_structure(W, *J_c, *J_d);
    if (!tags_valid_ || changed(W, W_factor, D_x, delta_x, D_s, delta_s, *J_c, D_c, delta_c, *J_d, D_d, delta_d)) {
      auto& ts = IpData().TimingStats();
      ts.LinearSystemFactorization().Start();
      if (W != nullptr && W_factor != 0.0) TripletHelper::FillValues(w_values_.size(), *W, w_values_.data());
      TripletHelper::FillValues(jc_values_.size(), *J_c, jc_values_.data());
      TripletHelper::FillValues(jd_values_.size(), *J_d, jd_values_.data());
      diagonal(D_x, delta_x, dx_);
      diagonal(D_s, delta_s, sigma_s_);
      diagonal(D_c, -delta_c, c_);
      diagonal(D_d, -delta_d, g_);
      status_ = kkt_.factor(w_values_.data(), W_factor, dx_, sigma_s_, c_, g_, jc_values_.data(), jd_values_.data());
      ts.LinearSystemFactorization().End();
      remember(W, W_factor, D_x, delta_x, D_s, delta_s, *J_c, D_c, delta_c, *J_d, D_d, delta_d);
      if (status_ == KktStatus::Success && check_NegEVals && kkt_.negative_eigenvalues() != numberOfNegEVals)
        return Ipopt::SYMSOLVER_WRONG_INERTIA;  // checked on a new factorization only, as Ipopt's own solvers do
    }
    if (status_ == KktStatus::Singular) return Ipopt::SYMSOLVER_SINGULAR;
    auto& ts = IpData().TimingStats();
    ts.LinearSystemBackSolve().Start();
    for (std::size_t k = 0; k < rhs_xV.size(); ++k) {
      to_eigen(*rhs_xV[k], rx_), to_eigen(*rhs_sV[k], rs_), to_eigen(*rhs_cV[k], rc_), to_eigen(*rhs_dV[k], rd_);
      kkt_.solve(rx_, rs_, rc_, rd_, x_, s_, yc_, yd_);
      TripletHelper::PutValuesInVector(static_cast<int>(x_.size()), x_.data(), *sol_xV[k]);
      TripletHelper::PutValuesInVector(static_cast<int>(s_.size()), s_.data(), *sol_sV[k]);
      TripletHelper::PutValuesInVector(static_cast<int>(yc_.size()), yc_.data(), *sol_cV[k]);
      TripletHelper::PutValuesInVector(static_cast<int>(yd_.size()), yd_.data(), *sol_dV[k]);
    }
    ts.LinearSystemBackSolve().End();
    return Ipopt::SYMSOLVER_SUCCESS;
  }

  Ipopt::Index NumberOfNegEVals() const override { return kkt_.negative_eigenvalues(); }
  bool ProvidesInertia() const override { return true; }
  /// A dense Bunch–Kaufman factorization has no pivot tolerance to raise.
  bool IncreaseQuality() override { return false; }

  /// Factorizations of the condensed system so far.
  long long factorizations() const { return kkt_.factorizations(); }

 private:
  static void to_eigen(const Ipopt::Vector& v, Eigen::VectorXd& out) {
    out.resize(v.Dim());
    if (v.Dim() > 0) Ipopt::TripletHelper::FillValuesFromVector(v.Dim(), v, out.data());
  }
  /// out = D + shift (D null: zero), of dimension dim.
  static void diagonal(const Ipopt::Vector* d, double shift, Eigen::VectorXd& out) {
    if (d != nullptr) to_eigen(*d, out), out.array() += shift;
    else out.setConstant(out.size(), shift);
  }

  bool same_structure(const Ipopt::SymMatrix* W, const Ipopt::Matrix& J_c, const Ipopt::Matrix& J_d) const {
    using Ipopt::GetRawPtr;
    return structured_ && GetRawPtr(J_c.OwnerSpace()) == GetRawPtr(jc_space_) &&
           GetRawPtr(J_d.OwnerSpace()) == GetRawPtr(jd_space_) &&
           (W == nullptr || GetRawPtr(W->OwnerSpace()) == GetRawPtr(w_space_));
  }
  static TripletPattern pattern(const Ipopt::Matrix& m) {
    TripletPattern p;
    p.rows = m.NRows(), p.cols = m.NCols();
    const int nnz = Ipopt::TripletHelper::GetNumberEntries(m);
    p.row.resize(nnz), p.col.resize(nnz);
    if (nnz > 0) Ipopt::TripletHelper::FillRowCol(nnz, m, p.row.data(), p.col.data());
    for (int k = 0; k < nnz; ++k) --p.row[k], --p.col[k];  // Ipopt's triplets are 1-based
    return p;
  }
  void set_structure(const Ipopt::SymMatrix* W, const Ipopt::Matrix& J_c, const Ipopt::Matrix& J_d) {
    TripletPattern w;
    if (W != nullptr) w = pattern(*W);
    else w.rows = w.cols = J_c.NCols();
    const TripletPattern jc = pattern(J_c), jd = pattern(J_d);
    kkt_.set_structure(w, jc, jd);
    w_values_.assign(w.size(), 0.0), jc_values_.assign(jc.size(), 0.0), jd_values_.assign(jd.size(), 0.0);
    dx_.resize(kkt_.n()), sigma_s_.resize(kkt_.inequality_rows()), c_.resize(kkt_.equality_rows()),
        g_.resize(kkt_.inequality_rows());
    w_space_ = W != nullptr ? W->OwnerSpace() : Ipopt::SmartPtr<const Ipopt::MatrixSpace>();
    jc_space_ = J_c.OwnerSpace(), jd_space_ = J_d.OwnerSpace();
    structured_ = true, tags_valid_ = false;
  }

  // What the last factorization was made of (Ipopt's tags change with every new value).
  struct Tags {
    Ipopt::TaggedObject::Tag w = 0, dx = 0, ds = 0, jc = 0, dc = 0, jd = 0, dd = 0;
    double w_factor = 0, delta_x = 0, delta_s = 0, delta_c = 0, delta_d = 0;
    bool operator==(const Tags& o) const {
      return w == o.w && dx == o.dx && ds == o.ds && jc == o.jc && dc == o.dc && jd == o.jd && dd == o.dd &&
             w_factor == o.w_factor && delta_x == o.delta_x && delta_s == o.delta_s && delta_c == o.delta_c &&
             delta_d == o.delta_d;
    }
  };
  static Tags tags(const Ipopt::SymMatrix* W, double W_factor, const Ipopt::Vector* D_x, double delta_x,
                   const Ipopt::Vector* D_s, double delta_s, const Ipopt::Matrix& J_c, const Ipopt::Vector* D_c,
                   double delta_c, const Ipopt::Matrix& J_d, const Ipopt::Vector* D_d, double delta_d) {
    auto tag = [](const Ipopt::TaggedObject* o) { return o != nullptr ? o->GetTag() : Ipopt::TaggedObject::Tag(0); };
    return {W_factor != 0.0 ? tag(W) : 0, tag(D_x), tag(D_s), J_c.GetTag(), tag(D_c), J_d.GetTag(), tag(D_d),
            W_factor, delta_x, delta_s, delta_c, delta_d};
  }
  template <class... A>
  bool changed(const A&... a) const {
    return !(tags(a...) == last_);
  }
  template <class... A>
  void remember(const A&... a) {
    last_ = tags(a...), tags_valid_ = true;
  }

  CondensedKkt kkt_;
  KktStatus status_ = KktStatus::Singular;
  bool structured_ = false, tags_valid_ = false;
  Ipopt::SmartPtr<const Ipopt::MatrixSpace> w_space_, jc_space_, jd_space_;  // of the structure in kkt_
  Tags last_;
  std::vector<double> w_values_, jc_values_, jd_values_;
  Eigen::VectorXd dx_, sigma_s_, c_, g_, rx_, rs_, rc_, rd_, x_, s_, yc_, yd_;
};

}  // namespace detail
}  // namespace nlp
}  // namespace mcmotion

#endif
