#pragma once
/// \file
/// \brief Gauss-Legendre quadrature on [0, 1]: n nodes integrate polynomials of degree 2n - 1 exactly.

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>

namespace mcmotion {

struct GaussLegendre {
  Eigen::VectorXd nodes, weights;  ///< on [0, 1]

  explicit GaussLegendre(int n) : nodes(n), weights(n) {
    if (n < 1 || n > 64) throw std::invalid_argument("gauss_legendre: number of nodes must be in [1, 64]");
    for (int i = 0; i < n; ++i) {
      // Newton on the Legendre polynomial P_n from the Chebyshev-like initial guess.
      double x = std::cos(M_PI * (i + 0.75) / (n + 0.5)), dp = 1.0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1.0, p1 = x;
        for (int k = 2; k <= n; ++k) {
          const double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        if (n == 1) p1 = x, p0 = 1.0;
        dp = n * (x * p1 - p0) / (x * x - 1.0);
        const double dx = p1 / dp;
        x -= dx;
        if (std::abs(dx) < 1e-16) break;
      }
      nodes[i] = 0.5 * (1.0 - x);
      weights[i] = 1.0 / ((1.0 - x * x) * dp * dp);  // 2 / ((1 - x^2) P_n'^2), halved for [0, 1]
    }
  }
};

}  // namespace mcmotion
