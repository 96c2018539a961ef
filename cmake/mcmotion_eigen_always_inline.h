/* Force-included first into the project's own binaries (CMakeLists.txt, MCMOTION_EIGEN_ALWAYS_INLINE).
 * Eigen's EIGEN_STRONG_INLINE is plain `inline` on GCC and Clang. In builds without AVX-512, GCC then kept
 * Eigen's fixed-size assignment kernels on the Jets' 8 derivative parts out of line: about half of an
 * exact-Hessian solve's samples were calls to them (benchmarks/README.md, "The portable build"). Made
 * always_inline, the portable build's Hessian is 3x cheaper. Users of the header-only library may put
 * the same definition before their first Eigen include. */
#ifndef MCMOTION_EIGEN_ALWAYS_INLINE_H
#define MCMOTION_EIGEN_ALWAYS_INLINE_H
#define EIGEN_STRONG_INLINE __attribute__((always_inline)) inline
#endif
