#pragma once
// Block shift-invert Krylov eigensolver for K φ = λ M φ (the default of core::ModalSolver).
//
// The operator A = (K − σM)⁻¹ M is self-adjoint in the M inner product; its largest
// eigenvalues θ = 1/(λ − σ) are the wanted lowest λ. A block Krylov basis
// Q = [V₀, A V₀, A² V₀, ...] is built b vectors at a time (one multi-right-hand-side CHOLMOD
// solve per block, BLAS-3 in the supernodal factor), kept M-orthonormal by block Gram–Schmidt
// with re-orthogonalization; the Rayleigh–Ritz step solves the small projected problem
// H = (MQ)ᵀ(AQ). Unconverged runs restart from the best Ritz vectors (thick restart), expanding
// with the residual block. Block solves, not single-vector ones, dominate on large models:
// CHOLMOD solves b right-hand sides at once at a fraction of b single solves' cost.
#include <Eigen/Dense>
#include <functional>

#include "flexrom/core/factorization.h"
#include "flexrom/core/structural_matrices.h"

namespace flexrom::core {

struct BlockKrylovOptions {
  int n_eigen = 10;
  int block_size = 0;   // 0: n_eigen / 4 clamped to [4, 12]
  int basis_size = 0;   // 0: max(4 n_eigen, 3 n_eigen + 2 b), rounded to whole blocks
  int max_restarts = 50;
  double tolerance = 1e-12;  // ‖A x − θ x‖ / ‖θ x‖ of every wanted pair
  unsigned seed = 12345;
  bool polish = true;   // a final block step from the Ritz vectors (one more solve)
  // Called after every Rayleigh–Ritz step: (restart, converged wanted pairs, worst residual).
  std::function<void(int, int, double)> progress;
};

struct BlockKrylovResult {
  bool converged = false;
  Eigen::VectorXd theta;     // descending
  Eigen::MatrixXd vectors;   // M-orthonormal Ritz vectors
  Eigen::VectorXd residuals;
  int restarts = 0;
  long block_solves = 0, vector_solves = 0;
  double solve_seconds = 0;
};

// Residuals of eigenpairs (columns of X, mass-normalized) on the true problem:
//   ‖Kφ − λMφ‖ / ‖Kφ‖ for elastic modes, and for near-zero ones (|λ| ≤ 10|σ|, rigid-body
//   modes, where ‖Kφ‖ is itself round-off) the normwise backward error
//   ‖Kφ − λMφ‖ / ((‖K‖₁ + |λ| ‖M‖₁) ‖φ‖).
Eigen::VectorXd eigen_residuals(const SparseMatrix& K, const SparseMatrix& M, const Eigen::MatrixXd& X,
                                const Eigen::VectorXd& lambda, double sigma);

// `shifted` factorizes K − σM. The result holds n_eigen pairs when converged.
BlockKrylovResult block_krylov_eigen(const Factorization& shifted, const SparseMatrix& M,
                                     const BlockKrylovOptions& options);

}  // namespace flexrom::core
