#pragma once
/// \file
/// \brief The few BLAS/LAPACK routines the condensed KKT solver calls (condensed_kkt.hpp), declared here:
/// Debian ships no C header for its Fortran BLAS/LAPACK, and Eigen has no symmetric-indefinite
/// (Bunch–Kaufman) factorization. They resolve to the system's libblas.so.3 / liblapack.so.3 (ATLAS or
/// OpenBLAS, Debian's alternatives), linked by the target mcmotion::kkt (cmake/mcmotionIpopt.cmake).

extern "C" {
// C := alpha·Aᵀ·A + beta·C (trans "T") on the uplo triangle of the n×n C; A is k×n.
void dsyrk_(const char* uplo, const char* trans, const int* n, const int* k, const double* alpha, const double* a,
            const int* lda, const double* beta, double* c, const int* ldc);
// Bunch–Kaufman: A = L·D·Lᵀ (uplo "L"), D block diagonal with 1×1 and 2×2 blocks; ipiv describes them.
void dsytrf_(const char* uplo, const int* n, double* a, const int* lda, int* ipiv, double* work, const int* lwork,
             int* info);
// Solves with the factors of dsytrf_ for nrhs right-hand sides (column-major n×nrhs).
void dsytrs_(const char* uplo, const int* n, const int* nrhs, const double* a, const int* lda, const int* ipiv,
             double* b, const int* ldb, int* info);
}
