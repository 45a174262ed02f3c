#pragma once
// core::Factorization: one sparse Cholesky factorization (CHOLMOD, supernodal with BLAS),
// reused for any number of block solves. Eigen's SimplicialLLT is the fallback backend.
#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "flexrom/core/structural_matrices.h"

namespace flexrom::core {

struct FactorizationOptions {
  enum class Backend { Cholmod, Eigen };
  Backend backend = Backend::Cholmod;
  bool supernodal = true;  // CHOLMOD_SUPERNODAL (else simplicial)
  // Fill-reducing ordering. Default: AMD, and METIS nested dissection on the grid graph as well
  // when AMD's factor is costly and the DOFs compress into whole grids, keeping the factor with
  // fewer nonzeros (factorization.cpp). The others force one of CHOLMOD's own methods.
  enum class Ordering { Default, AMD, METIS, NESDIS };
  Ordering ordering = Ordering::Default;
  // Solves with the supernodal factor: split over the elimination tree on this many threads
  // (0: the machine's cores; supernodal_solve.h), or 1 for CHOLMOD's own solve, whose
  // parallelism is that of the BLAS inside each supernode.
  int solve_threads = 0;
  // The numeric supernodal factorization split over the elimination tree on this many threads
  // (0: the machine's cores; supernodal_numeric.h), or 1 for CHOLMOD's own cholmod_l_factorize,
  // whose parallelism is that of the BLAS inside each supernode.
  int factor_threads = 0;
};

struct FactorizationSummary {
  bool ok = false;
  long failed_column = -1;  // first non-positive pivot (a-set index) when !ok
  double seconds = 0;          // in all
  double analyze_seconds = 0;  // of which ordering and symbolic analysis
  long factor_nonzeros = 0;  // nonzeros of L
  long supernodes = 0;       // supernodal factor: supernodes, and the values stored (with the
  long stored_values = 0;    // explicit zeros that amalgamation adds)
  double factor_flops = 0;   // floating-point operations of the numeric factorization (CHOLMOD's count)
  std::string ordering;      // the fill-reducing ordering used: "AMD", "METIS", "NESDIS", ...
  std::string numeric;       // who factored: "subtrees on N threads", "one thread", "CHOLMOD" or "Eigen SimplicialLLT"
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
  void solve_inplace(const double* b, double* x, long ncols) const;  // b and x may alias
  long rows() const { return n_; }

  // The fill-reducing permutation, new → old (row k of the factor is DOF permutation()[k]), or
  // empty when the factor has none (Eigen backend, CHOLMOD's simplicial path).
  const std::vector<long>& permutation() const { return permutation_; }
  // X = A⁻¹ B with B and X in the factor's order: row k is DOF permutation()[k]. An eigensolver
  // that keeps its vectors in that order saves the two scattered permutations of every solve.
  void solve_permuted_inplace(const double* b, double* x, long ncols) const;
  // The same with the right-hand sides stored by rows, in place: xt is ncols × n, column-major
  // (the ncols values of each row of the factor's order contiguous), as the supernodal sweeps
  // use them, so the solve neither gathers, scatters nor copies them. Without the supernodal
  // solver the block is transposed to columns and back.
  void solve_permuted_rows_inplace(double* xt, long ncols) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  long n_ = 0;
  std::vector<long> permutation_;
};

}  // namespace flexrom::core
