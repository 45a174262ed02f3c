#pragma once
// core::Factorization: one sparse Cholesky factorization (CHOLMOD, supernodal with BLAS),
// reused for any number of block solves. Eigen's SimplicialLLT is the fallback backend.
#include <Eigen/Dense>
#include <memory>
#include <string>

#include "flexrom/core/structural_matrices.h"

namespace flexrom::core {

struct FactorizationOptions {
  enum class Backend { Cholmod, Eigen };
  Backend backend = Backend::Cholmod;
  bool supernodal = true;  // CHOLMOD_SUPERNODAL (else simplicial)
  // Fill-reducing ordering: CHOLMOD's default tries AMD and, when AMD's fill is high, METIS,
  // keeping the better; the others force one method.
  enum class Ordering { Default, AMD, METIS, NESDIS };
  Ordering ordering = Ordering::Default;
};

struct FactorizationSummary {
  bool ok = false;
  long failed_column = -1;  // first non-positive pivot (a-set index) when !ok
  double seconds = 0;
  long factor_nonzeros = 0;
  std::string message;
};

class Factorization {
 public:
  Factorization();
  ~Factorization();
  Factorization(const Factorization&) = delete;
  Factorization& operator=(const Factorization&) = delete;

  // Factorizes A (symmetric positive definite; full or lower storage accepted).
  FactorizationSummary factorize(const SparseMatrix& A, const FactorizationOptions& options = {});
  // X = A⁻¹ B for a block of right-hand sides.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;
  void solve_inplace(const double* b, double* x, long ncols) const;
  long rows() const { return n_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  long n_ = 0;
};

}  // namespace flexrom::core
