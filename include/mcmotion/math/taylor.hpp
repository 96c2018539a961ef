#pragma once
/// \file
/// \brief Truncated Taylor series scalar `Taylor<T, K>`: the coefficients c_0..c_K of a function of a local
/// variable τ about τ = 0, f(τ) = Σ c_m τ^m + O(τ^{K+1}). Arithmetic and the elementary functions use the
/// standard coefficient recurrences (Griewank & Walther, "Evaluating Derivatives", ch. 13), truncated at
/// order K. Running a templated pipeline on Taylor scalars whose inputs are polynomials in τ gives every
/// output as its Taylor polynomial (docs/interval.md: constraints over a whole knot span). T may itself be a
/// ceres::Jet, so the coefficients carry exact derivatives. Branches and comparisons use the constant term
/// (the value at τ = 0), like Jets use their value part.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <type_traits>

#include "mcmotion/math/scalar.hpp"

namespace mcmotion {

template <typename T, int K>
struct Taylor {
  static_assert(K >= 0, "Taylor order must be >= 0");
  static constexpr int order = K;
  using Coefficient = T;
  std::array<T, K + 1> c;  ///< c[m] multiplies τ^m

  // Every operation is forced inline (MCMOTION_INLINE): on Taylor<Jet<double, 8>, 1>, the exact Hessian's
  // scalar, GCC outlined products and sums and copied their 256-byte operands (benchmarks/README.md).
  MCMOTION_INLINE Taylor() { c.fill(T(0)); }
  MCMOTION_INLINE explicit Taylor(const T& value) {
    c.fill(T(0));
    c[0] = value;
  }
  template <typename U, typename = std::enable_if_t<std::is_arithmetic<U>::value && !std::is_same<U, T>::value>>
  MCMOTION_INLINE explicit Taylor(U value) : Taylor(T(static_cast<double>(value))) {}
  /// value + slope τ (the independent variable when value = 0, slope = 1)
  MCMOTION_INLINE Taylor(const T& value, const T& slope) : Taylor(value) {
    if (K >= 1) c[1] = slope;
  }

  /// f(τ) by Horner's rule.
  T operator()(const T& tau) const {
    T r = c[K];
    for (int m = K - 1; m >= 0; --m) r = r * tau + c[m];
    return r;
  }

  MCMOTION_INLINE Taylor& operator+=(const Taylor& o) {
    for (int m = 0; m <= K; ++m) c[m] += o.c[m];
    return *this;
  }
  MCMOTION_INLINE Taylor& operator-=(const Taylor& o) {
    for (int m = 0; m <= K; ++m) c[m] -= o.c[m];
    return *this;
  }
  MCMOTION_INLINE Taylor& operator*=(const Taylor& o) { return *this = *this * o; }
  MCMOTION_INLINE Taylor& operator/=(const Taylor& o) { return *this = *this / o; }
  MCMOTION_INLINE Taylor& operator+=(double d) {
    c[0] += T(d);
    return *this;
  }
  MCMOTION_INLINE Taylor& operator-=(double d) {
    c[0] -= T(d);
    return *this;
  }
  MCMOTION_INLINE Taylor& operator*=(double d) {
    for (auto& x : c) x *= d;
    return *this;
  }
  MCMOTION_INLINE Taylor& operator/=(double d) { return *this *= 1.0 / d; }

  friend MCMOTION_INLINE Taylor operator+(const Taylor& a) { return a; }
  friend MCMOTION_INLINE Taylor operator-(const Taylor& a) {
    Taylor r;
    for (int m = 0; m <= K; ++m) r.c[m] = -a.c[m];
    return r;
  }
  friend MCMOTION_INLINE Taylor operator+(Taylor a, const Taylor& b) { return a += b; }
  friend MCMOTION_INLINE Taylor operator-(Taylor a, const Taylor& b) { return a -= b; }
  friend MCMOTION_INLINE Taylor operator+(Taylor a, double d) { return a += d; }
  friend MCMOTION_INLINE Taylor operator+(double d, Taylor a) { return a += d; }
  friend MCMOTION_INLINE Taylor operator-(Taylor a, double d) { return a -= d; }
  friend MCMOTION_INLINE Taylor operator-(double d, const Taylor& a) { return (-a) += d; }
  friend MCMOTION_INLINE Taylor operator*(Taylor a, double d) { return a *= d; }
  friend MCMOTION_INLINE Taylor operator*(double d, Taylor a) { return a *= d; }
  friend MCMOTION_INLINE Taylor operator/(Taylor a, double d) { return a /= d; }
  friend MCMOTION_INLINE Taylor operator/(double d, const Taylor& a) { return Taylor(T(d)) / a; }

  /// Cauchy product, truncated: r_m = Σ_{i≤m} a_i b_{m−i}.
  friend MCMOTION_INLINE Taylor operator*(const Taylor& a, const Taylor& b) {
    if constexpr (K == 1) {  // the result's coefficients built in place (no zero fill first); same operations
      return Taylor(Coefficients{}, a.c[0] * b.c[0], a.c[0] * b.c[1] + a.c[1] * b.c[0]);
    }
    Taylor r;
    for (int m = 0; m <= K; ++m) {
      T s = a.c[0] * b.c[m];
      for (int i = 1; i <= m; ++i) s += a.c[i] * b.c[m - i];
      r.c[m] = s;
    }
    return r;
  }
  /// q = a / b: q_m = (a_m − Σ_{i<m} q_i b_{m−i}) / b_0.
  friend MCMOTION_INLINE Taylor operator/(const Taylor& a, const Taylor& b) {
    Taylor r;
    const T inv = T(1) / b.c[0];
    for (int m = 0; m <= K; ++m) {
      T s = a.c[m];
      for (int i = 0; i < m; ++i) s -= r.c[i] * b.c[m - i];
      r.c[m] = s * inv;
    }
    return r;
  }

  // Comparisons on the constant term.
  friend bool operator<(const Taylor& a, const Taylor& b) { return a.c[0] < b.c[0]; }
  friend bool operator>(const Taylor& a, const Taylor& b) { return a.c[0] > b.c[0]; }
  friend bool operator<=(const Taylor& a, const Taylor& b) { return a.c[0] <= b.c[0]; }
  friend bool operator>=(const Taylor& a, const Taylor& b) { return a.c[0] >= b.c[0]; }
  friend bool operator==(const Taylor& a, const Taylor& b) { return a.c[0] == b.c[0]; }
  friend bool operator!=(const Taylor& a, const Taylor& b) { return a.c[0] != b.c[0]; }
  friend bool operator<(const Taylor& a, double d) { return a.c[0] < T(d); }
  friend bool operator>(const Taylor& a, double d) { return a.c[0] > T(d); }
  friend bool operator<=(const Taylor& a, double d) { return a.c[0] <= T(d); }
  friend bool operator>=(const Taylor& a, double d) { return a.c[0] >= T(d); }
  friend bool operator<(double d, const Taylor& a) { return T(d) < a.c[0]; }
  friend bool operator>(double d, const Taylor& a) { return T(d) > a.c[0]; }

 private:
  struct Coefficients {};
  MCMOTION_INLINE Taylor(Coefficients, const T& c0, const T& c1) : c{{c0, c1}} {}
};

namespace taylor_detail {
/// Coefficients of f' (order K−1, padded with 0): (f')_m = (m + 1) f_{m+1}.
template <typename T, int K>
inline Taylor<T, K> derivative(const Taylor<T, K>& f) {
  Taylor<T, K> d;
  for (int m = 0; m < K; ++m) d.c[m] = f.c[m + 1] * double(m + 1);
  return d;
}
/// F with F' = f and F(0) = value.
template <typename T, int K>
inline Taylor<T, K> integral(const Taylor<T, K>& f, const T& value) {
  Taylor<T, K> r(value);
  for (int m = 1; m <= K; ++m) r.c[m] = f.c[m - 1] / double(m);
  return r;
}
}  // namespace taylor_detail

/// e_m = (1/m) Σ_{i=1}^{m} i a_i e_{m−i}  (from e' = a' e).
template <typename T, int K>
inline Taylor<T, K> exp(const Taylor<T, K>& a) {
  using std::exp;
  Taylor<T, K> r(exp(a.c[0]));
  for (int m = 1; m <= K; ++m) {
    T s = a.c[1] * r.c[m - 1];
    for (int i = 2; i <= m; ++i) s += double(i) * a.c[i] * r.c[m - i];
    r.c[m] = s / double(m);
  }
  return r;
}

/// l_m = (a_m − (1/m) Σ_{i=1}^{m−1} i l_i a_{m−i}) / a_0  (from a l' = a').
template <typename T, int K>
inline Taylor<T, K> log(const Taylor<T, K>& a) {
  using std::log;
  Taylor<T, K> r(log(a.c[0]));
  const T inv = T(1) / a.c[0];
  for (int m = 1; m <= K; ++m) {
    T s = a.c[m];
    for (int i = 1; i < m; ++i) s -= (double(i) / m) * r.c[i] * a.c[m - i];
    r.c[m] = s * inv;
  }
  return r;
}

/// s_m = (a_m − Σ_{i=1}^{m−1} s_i s_{m−i}) / (2 s_0).
template <typename T, int K>
inline Taylor<T, K> sqrt(const Taylor<T, K>& a) {
  using std::sqrt;
  Taylor<T, K> r(sqrt(a.c[0]));
  const T inv = T(0.5) / r.c[0];
  for (int m = 1; m <= K; ++m) {
    T s = a.c[m];
    for (int i = 1; i < m; ++i) s -= r.c[i] * r.c[m - i];
    r.c[m] = s * inv;
  }
  return r;
}

/// sin and cos together: m s_m = Σ i a_i c_{m−i}, m c_m = −Σ i a_i s_{m−i}.
template <typename T, int K>
inline void sincos(const Taylor<T, K>& a, Taylor<T, K>& s, Taylor<T, K>& co) {
  using std::cos;
  using std::sin;
  s = Taylor<T, K>(sin(a.c[0]));
  co = Taylor<T, K>(cos(a.c[0]));
  for (int m = 1; m <= K; ++m) {
    T ss = a.c[1] * co.c[m - 1], cc = a.c[1] * s.c[m - 1];
    for (int i = 2; i <= m; ++i) {
      ss += double(i) * a.c[i] * co.c[m - i];
      cc += double(i) * a.c[i] * s.c[m - i];
    }
    s.c[m] = ss / double(m);
    co.c[m] = -cc / double(m);
  }
}
template <typename T, int K>
inline Taylor<T, K> sin(const Taylor<T, K>& a) {
  Taylor<T, K> s, c;
  sincos(a, s, c);
  return s;
}
template <typename T, int K>
inline Taylor<T, K> cos(const Taylor<T, K>& a) {
  Taylor<T, K> s, c;
  sincos(a, s, c);
  return c;
}
template <typename T, int K>
inline Taylor<T, K> tan(const Taylor<T, K>& a) {
  Taylor<T, K> s, c;
  sincos(a, s, c);
  return s / c;
}

/// θ = atan2(y, x): θ' = (x y' − y x') / (x² + y²), integrated from atan2(y_0, x_0).
template <typename T, int K>
inline Taylor<T, K> atan2(const Taylor<T, K>& y, const Taylor<T, K>& x) {
  using std::atan2;
  using taylor_detail::derivative;
  const Taylor<T, K> d = (x * derivative(y) - y * derivative(x)) / (x * x + y * y);
  return taylor_detail::integral(d, T(atan2(y.c[0], x.c[0])));
}
template <typename T, int K>
inline Taylor<T, K> atan(const Taylor<T, K>& a) {
  using std::atan;
  return taylor_detail::integral(taylor_detail::derivative(a) / (1.0 + a * a), T(atan(a.c[0])));
}
/// asin' = a' / sqrt(1 − a²) (|a_0| < 1).
template <typename T, int K>
inline Taylor<T, K> asin(const Taylor<T, K>& a) {
  using std::asin;
  return taylor_detail::integral(taylor_detail::derivative(a) / sqrt(1.0 - a * a), T(asin(a.c[0])));
}
template <typename T, int K>
inline Taylor<T, K> acos(const Taylor<T, K>& a) {
  using std::acos;
  return taylor_detail::integral(-taylor_detail::derivative(a) / sqrt(1.0 - a * a), T(acos(a.c[0])));
}

/// a^p for a_0 > 0: P_m = (1 / (m a_0)) Σ_{i=1}^{m} (p i − (m − i)) a_i P_{m−i}  (from a P' = p a' P).
template <typename T, int K>
inline Taylor<T, K> pow(const Taylor<T, K>& a, double p) {
  using std::pow;
  Taylor<T, K> r(pow(a.c[0], p));
  const T inv = T(1) / a.c[0];
  for (int m = 1; m <= K; ++m) {
    T s = (p - (m - 1)) * a.c[1] * r.c[m - 1];
    for (int i = 2; i <= m; ++i) s += (p * i - (m - i)) * a.c[i] * r.c[m - i];
    r.c[m] = s * inv / double(m);
  }
  return r;
}

/// |a| with the sign of the constant term (not smooth where a_0 = 0, like |x| itself).
template <typename T, int K>
inline Taylor<T, K> abs(const Taylor<T, K>& a) {
  return a.c[0] < T(0) ? -a : a;
}
template <typename T, int K>
inline Taylor<T, K> fabs(const Taylor<T, K>& a) {
  return abs(a);
}

template <typename T, int K>
inline bool isfinite(const Taylor<T, K>& a) {
  using std::isfinite;
  for (const auto& x : a.c)
    if (!isfinite(x)) return false;
  return true;
}
template <typename T, int K>
inline bool isnan(const Taylor<T, K>& a) {
  using std::isnan;
  for (const auto& x : a.c)
    if (isnan(x)) return true;
  return false;
}
template <typename T, int K>
inline bool isinf(const Taylor<T, K>& a) {
  using std::isinf;
  for (const auto& x : a.c)
    if (isinf(x)) return true;
  return false;
}

template <typename T, int K>
struct ScalarTraits<Taylor<T, K>> {
  static double value(const Taylor<T, K>& x) { return ScalarTraits<T>::value(x.c[0]); }
};

}  // namespace mcmotion

namespace Eigen {
template <typename T, int K>
struct NumTraits<mcmotion::Taylor<T, K>> : NumTraits<double> {
  using Real = mcmotion::Taylor<T, K>;
  using NonInteger = Real;
  using Nested = Real;
  using Literal = Real;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = (K + 1) * NumTraits<T>::ReadCost,
    AddCost = (K + 1) * NumTraits<T>::AddCost,
    MulCost = (K + 1) * (K + 2) / 2 * NumTraits<T>::MulCost
  };
  static inline Real epsilon() { return Real(NumTraits<T>::epsilon()); }
  static inline Real dummy_precision() { return Real(NumTraits<T>::dummy_precision()); }
  static inline Real highest() { return Real(NumTraits<T>::highest()); }
  static inline Real lowest() { return Real(NumTraits<T>::lowest()); }
  static inline int digits10() { return NumTraits<T>::digits10(); }
};
}  // namespace Eigen
