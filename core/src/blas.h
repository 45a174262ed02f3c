#pragma once
// The Fortran BLAS and LAPACK calls the supernodal factorization and solve make (private to
// core), and sequential BLAS for their subtree phases.
extern "C" {
void dtrsm_(const char* side, const char* uplo, const char* transa, const char* diag, const int* m, const int* n,
            const double* alpha, const double* a, const int* lda, double* b, const int* ldb);
void dgemm_(const char* transa, const char* transb, const int* m, const int* n, const int* k, const double* alpha,
            const double* a, const int* lda, const double* b, const int* ldb, const double* beta, double* c,
            const int* ldc);
void dsyrk_(const char* uplo, const char* trans, const int* n, const int* k, const double* alpha, const double* a,
            const int* lda, const double* beta, double* c, const int* ldc);
void dpotrf_(const char* uplo, const int* n, double* a, const int* lda, int* info);
}

namespace flexrom::core::detail {

// One BLAS thread while it lives (OpenBLAS's thread count, looked up at run time: other BLAS
// libraries have no such call and are left alone), restored afterwards. The subtree phases run
// one subtree per thread, each calling the BLAS on small blocks.
class SequentialBlas {
 public:
  SequentialBlas();
  ~SequentialBlas();
  SequentialBlas(const SequentialBlas&) = delete;
  SequentialBlas& operator=(const SequentialBlas&) = delete;

 private:
  int saved_ = 0;
};

}  // namespace flexrom::core::detail
