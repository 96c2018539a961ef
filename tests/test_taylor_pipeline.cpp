// Kinematics, RNEA and the force distribution of human38 run on Taylor scalars: the result is the Taylor
// polynomial of the double pipeline along a polynomial path (checked at several times), and Taylor<Jet>
// coefficients carry the gradients of that polynomial (checked by central differences).
#include <mcmotion/math/taylor.hpp>

#include "contact_fixtures.hpp"

using namespace mcmotion;
constexpr int K = 6;
using TD = Taylor<double, K>;
using TJ = Taylor<test::Jet8, K>;

namespace {
struct Path {  // q(τ), v(τ), a(τ): cubic polynomials with random coefficients
  std::vector<Eigen::VectorXd> q, v, a;
  template <typename S>
  static Eigen::Matrix<S, Eigen::Dynamic, 1> poly(const std::vector<Eigen::VectorXd>& c, const S& t) {
    Eigen::Matrix<S, Eigen::Dynamic, 1> r = c.back().cast<S>();
    for (int m = static_cast<int>(c.size()) - 2; m >= 0; --m) r = (r * t).eval() + c[m].cast<S>();
    return r;
  }
};
Path random_path(int nv, std::mt19937& rng) {
  Path p;
  for (int m = 0; m < 4; ++m) {
    const double s = m == 0 ? 1.0 : 0.3;
    p.q.push_back(test::random_vector(nv, rng, s));
    p.v.push_back(test::random_vector(nv, rng, s));
    p.a.push_back(test::random_vector(nv, rng, s));
  }
  return p;
}
Eigen::VectorXd outputs(const ForceDistributionData& out) {
  Eigen::VectorXd r(3 * out.forces.size() + out.tau.size());
  for (std::size_t i = 0; i < out.forces.size(); ++i) r.segment<3>(3 * i) = out.forces[i];
  r.tail(out.tau.size()) = out.tau;
  return r;
}
}  // namespace

TEST(TaylorPipeline, ForceDistributionIsTheTaylorPolynomialOfTheDoublePipeline) {
  const Model model = test::human38();
  const auto contacts = test::humanoid_contacts(model);
  const std::vector<std::string> passive{"l_knee", "r_knee"};
  const ForceDistribution fd(model, contacts, passive);
  const auto mt = model.cast<TD>();
  std::vector<ContactTpl<TD>> ct;
  for (const auto& c : contacts) ct.push_back(c.cast<TD>());
  const ForceDistributionTpl<TD> fdt(mt, ct, passive);
  Data data(model);
  DataTpl<TD> dt(mt);
  ForceDistributionData out(fd);
  ForceDistributionDataTpl<TD> outt(fdt);
  std::mt19937 rng(11);
  const Path p = random_path(model.nv(), rng);
  const Eigen::VectorXd beta = (test::random_vector(4, rng).array() + 2.0).matrix();
  const Eigen::Vector2d targets(15.0, 25.0);
  const TD tau(0.0, 1.0);
  ASSERT_TRUE(fdt.compute(mt, dt, Path::poly(p.q, tau), Path::poly(p.v, tau), Path::poly(p.a, tau), beta.cast<TD>(),
                          targets.cast<TD>(), outt));
  auto at = [&](double t) {
    EXPECT_TRUE(
        fd.compute(model, data, Path::poly(p.q, t), Path::poly(p.v, t), Path::poly(p.a, t), beta, targets, out));
    return outputs(out);
  };
  auto series_at = [&](double t) {
    Eigen::VectorXd r(3 * outt.forces.size() + outt.tau.size());
    for (std::size_t i = 0; i < outt.forces.size(); ++i)
      for (int k = 0; k < 3; ++k) r[3 * i + k] = outt.forces[i][k](t);
    for (int j = 0; j < outt.tau.size(); ++j) r[3 * outt.forces.size() + j] = outt.tau[j](t);
    return r;
  };
  const Eigen::VectorXd y0 = at(0.0);
  EXPECT_LT((series_at(0.0) - y0).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + y0.cwiseAbs().maxCoeff()));
  double prev = 0.0;
  for (double h : {0.04, 0.02, 0.01}) {
    const double err = (series_at(h) - at(h)).cwiseAbs().maxCoeff();
    if (prev > 0.0) {
      EXPECT_GT(prev / err, 0.5 * std::pow(2.0, K + 1)) << "h " << h << " err " << err;
    }
    prev = err;
  }
  // The constant-torque rows hold as polynomials: every coefficient of Γ_knee beyond the constant is 0.
  const int kn = model.idx_v("l_knee");
  EXPECT_NEAR(outt.tau[kn].c[0], 15.0, 1e-9);
  for (int m = 1; m <= K; ++m) EXPECT_NEAR(outt.tau[kn].c[m], 0.0, 1e-8);
}

TEST(TaylorPipeline, NestedJetCoefficientGradientsMatchCentralDifferences) {
  const Model model = test::human38();
  const auto contacts = test::humanoid_contacts(model);
  const std::vector<std::string> passive{"l_knee", "r_knee"};
  const auto mt = model.cast<TD>();
  const auto mj = model.cast<TJ>();
  std::vector<ContactTpl<TD>> ct;
  std::vector<ContactTpl<TJ>> cj;
  for (const auto& c : contacts) ct.push_back(c.cast<TD>()), cj.push_back(c.cast<TJ>());
  const ForceDistributionTpl<TD> fdt(mt, ct, passive);
  const ForceDistributionTpl<TJ> fdj(mj, cj, passive);
  DataTpl<TD> dt(mt);
  DataTpl<TJ> dj(mj);
  ForceDistributionDataTpl<TD> outt(fdt);
  ForceDistributionDataTpl<TJ> outj(fdj);
  std::mt19937 rng(12);
  const Path p = random_path(model.nv(), rng);
  const int nv = model.nv();
  const Eigen::VectorXd beta = (test::random_vector(4, rng).array() + 2.0).matrix();
  const Eigen::Vector2d targets(15.0, 25.0);
  // Directions: the constant coefficients of a few q, v, a entries and one β.
  const std::vector<int> dirs{0, 5, 9, 20, nv + 3, nv + 30, 2 * nv + 7, 3 * nv + 2};
  auto eval = [&](const Eigen::VectorXd& dq, const Eigen::VectorXd& dv, const Eigen::VectorXd& da,
                  const Eigen::VectorXd& db) {
    const TD tau(0.0, 1.0);
    EXPECT_TRUE(fdt.compute(
        mt, dt, (Path::poly(p.q, tau) + dq.cast<TD>()).eval(), (Path::poly(p.v, tau) + dv.cast<TD>()).eval(),
        (Path::poly(p.a, tau) + da.cast<TD>()).eval(), (beta + db).cast<TD>(), targets.cast<TD>(), outt));
    std::vector<double> r;
    for (const auto& f : outt.forces)
      for (int k = 0; k < 3; ++k)
        for (int m = 0; m <= K; ++m) r.push_back(f[k].c[m]);
    for (int j = 0; j < nv; ++j)
      for (int m = 0; m <= K; ++m) r.push_back(outt.tau[j].c[m]);
    return Eigen::VectorXd(Eigen::Map<Eigen::VectorXd>(r.data(), r.size()));
  };
  // Jet pass: seed the directions.
  Eigen::Matrix<TJ, Eigen::Dynamic, 1> qj(nv), vj(nv), aj(nv), bj = beta.cast<TJ>();
  const TJ tj(test::Jet8(0.0), test::Jet8(1.0));
  {
    const Eigen::Matrix<TD, Eigen::Dynamic, 1> q = Path::poly(p.q, TD(0.0, 1.0)), v = Path::poly(p.v, TD(0.0, 1.0)),
                                               a = Path::poly(p.a, TD(0.0, 1.0));
    for (int j = 0; j < nv; ++j)
      for (int m = 0; m <= K; ++m)
        qj[j].c[m] = test::Jet8(q[j].c[m]), vj[j].c[m] = test::Jet8(v[j].c[m]), aj[j].c[m] = test::Jet8(a[j].c[m]);
  }
  for (std::size_t d = 0; d < dirs.size(); ++d) {
    const int z = dirs[d];
    auto& x = z < nv ? qj[z] : z < 2 * nv ? vj[z - nv] : z < 3 * nv ? aj[z - 2 * nv] : bj[z - 3 * nv];
    x.c[0].v[d] = 1.0;
  }
  ASSERT_TRUE(fdj.compute(mj, dj, qj, vj, aj, bj, targets.cast<TJ>(), outj));
  std::vector<test::Jet8> jets;
  for (const auto& f : outj.forces)
    for (int k = 0; k < 3; ++k)
      for (int m = 0; m <= K; ++m) jets.push_back(f[k].c[m]);
  for (int j = 0; j < nv; ++j)
    for (int m = 0; m <= K; ++m) jets.push_back(outj.tau[j].c[m]);
  const double h = 1e-6;
  double worst = 0.0, scale = 1.0;
  for (std::size_t d = 0; d < dirs.size(); ++d) {
    const int z = dirs[d];
    Eigen::VectorXd e = Eigen::VectorXd::Zero(3 * nv + 4);
    e[z] = h;
    const Eigen::VectorXd yp = eval(e.segment(0, nv), e.segment(nv, nv), e.segment(2 * nv, nv), e.tail(4));
    const Eigen::VectorXd ym = eval(-e.segment(0, nv), -e.segment(nv, nv), -e.segment(2 * nv, nv), -e.tail(4));
    const Eigen::VectorXd fdiff = (yp - ym) / (2 * h);
    ASSERT_EQ(static_cast<std::size_t>(fdiff.size()), jets.size());
    for (int i = 0; i < fdiff.size(); ++i) {
      worst = std::max(worst, std::abs(jets[i].v[d] - fdiff[i]));
      scale = std::max(scale, std::abs(fdiff[i]));
    }
  }
  EXPECT_LT(worst, 1e-5 * scale);
}
