#pragma once
// Block shift-invert Lanczos eigensolver for K φ = λ M φ (the default of core::ModalSolver;
// METHODS.md §1). Grimes, Lewis, Simon (1994), "A shifted block Lanczos algorithm for solving
// sparse symmetric generalized eigenproblems", SIAM J. Matrix Anal. Appl. 15(1):228–272, with
// full M-reorthogonalization and, when the basis is full, a thick restart in Krylov–Schur form
// (Stewart 2001; Wu & Simon 2000 for the symmetric case, Zhou & Saad 2008 for blocks).
//
// The operator A = (K − σM)⁻¹ M is self-adjoint in the M inner product; its largest eigenvalues
// θ = 1/(λ − σ) are the wanted lowest λ. One step solves one block of b right-hand sides with
// the CHOLMOD factor (BLAS-3 in the supernodes) and extends an M-orthonormal basis
// Q = [Q₁ Q₂ … Q_j]: the block Lanczos relation
//     A Q_{1..j} = Q_{1..j} T_j + Q_{j+1} B_j E_jᵀ,   T_j = Qᵀ M A Q (block tridiagonal),
// holds with every new block M-orthogonalized against all of Q (block classical Gram–Schmidt,
// a second pass when the first cancelled). The Ritz pairs (θ, x = Q s) of T_j have the
// operator residual
//     ‖A x − θ x‖_M = ‖B_j s_j‖   (s_j: the last block of s),
// which costs nothing to evaluate, so the method stops at the first step where the n_eigen
// largest θ all meet the tolerance. With the block as wide as the number of wanted modes plus a
// few, 20 modes take a handful of block solves: the first filters a random block into the range
// of A (massless DOFs drop out), every further one is one Lanczos step.
// Returned vectors are purified, x ← A x / θ = x + Q_{j+1} B_j s_j / θ, from quantities already at
// hand (one inverse-iteration step without a solve): the residual of K φ = λ M φ drops from
// ‖(K − σM) r‖/θ to ‖M r‖/θ² (r = A x − θ x).
// Each step: one block solve, two or three products with M, one block classical Gram–Schmidt
// pass after the recurrence terms (a second one when the first cancelled): the inner products
// with all of Q, the subtraction only over the columns whose component is above 1e-14.
// Memory: Q, n × (basis + b) doubles by columns, and two work blocks of b × n doubles stored by
// rows (the layout of the supernodal solve and of the sweep over M, so that neither transposes),
// allocated once (a fresh allocation of this size is mapped and zero-filled page by page by the
// kernel on every use).
#include <Eigen/Dense>
#include <functional>
#include <string>

#include "flexrom/core/factorization.h"
#include "flexrom/core/structural_matrices.h"

namespace flexrom::core {

struct BlockKrylovOptions {
  int n_eigen = 10;
  int block_size = 0;   // 0: n_eigen + max(4, n_eigen / 5), at most 48 and within a 2 GB basis (block_krylov.cpp)
  int basis_size = 0;   // 0: max(10 b, 2 n_eigen + 2 b), rounded up to whole blocks
  int max_restarts = 50;
  double tolerance = 1e-12;  // ‖A x − θ x‖_M / |θ| of every wanted pair (x M-normalized)
  unsigned seed = 12345;
  // The start block is the best b of start_factor · b filtered random vectors (Rayleigh–Ritz on
  // their span, free). 2 or 3 lowered the final residual about 5× on a 50k-DOF plate grillage,
  // less than one step gains, for a wider first solve: default 1.
  int start_factor = 1;
  bool polish = true;   // purify the returned vectors with the last Lanczos block (no extra solve)
  // Called after every block step: (step, converged wanted pairs, worst residual).
  std::function<void(int, int, double)> progress;
  std::string validate() const;
};

struct BlockKrylovResult {
  bool converged = false;
  Eigen::VectorXd theta;     // descending
  Eigen::MatrixXd vectors;   // M-orthonormal Ritz vectors
  Eigen::VectorXd residuals; // operator residual estimates ‖A x − θ x‖_M / |θ|
  int restarts = 0;          // thick restarts
  int steps = 0;             // block Lanczos steps (block solves after the filtering one)
  int second_passes = 0;     // steps that needed a second Gram–Schmidt pass
  // Columns of Q in the Gram–Schmidt passes' inner products, and in their subtractions (only
  // the columns a new block leans on are subtracted; block_krylov.cpp), summed over the steps.
  long projected_columns = 0, subtracted_columns = 0;
  long block_solves = 0, vector_solves = 0;
  double solve_seconds = 0;  // inside the block solves
  double multiply_seconds = 0;  // products with M
  double basis_seconds = 0;     // Gram–Schmidt, normalization, restarts, Ritz vectors (dense BLAS-3)
  double ritz_seconds = 0;      // the small projected eigenproblems
  long block_size = 0, basis_size = 0;  // as used
};

// Y = A X for a symmetric sparse A in full or lower-triangle storage (the matrix its lower
// triangle defines), reading A once for all columns of X, on up to 4 threads.
class SymmetricProduct {
 public:
  explicit SymmetricProduct(const SparseMatrix& A);
  Eigen::MatrixXd operator()(const Eigen::MatrixXd& X) const;
  // Y (n × cols, column-major, not aliasing X) = A X, into storage the caller owns.
  void apply(const double* X, double* Y, long cols) const;
  // The same on blocks stored by rows: Yt = (A X)ᵀ for Xt = Xᵀ (cols × n, column-major, the
  // cols values of each row contiguous); one sweep over A with contiguous cols-vectors.
  void apply_rows(const double* Xt, double* Yt, long cols) const;

 private:
  const SparseMatrix* A_;
  SparseMatrix full_;  // used when A holds only its lower triangle
};

// Residuals of eigenpairs (columns of X, mass-normalized) on the true problem:
//   ‖Kφ − λMφ‖ / ‖Kφ‖ for elastic modes, and for near-zero ones (|λ| ≤ 10|σ|, rigid-body
//   modes, where ‖Kφ‖ is itself round-off) the normwise backward error
//   ‖Kφ − λMφ‖ / ((‖K‖₁ + |λ| ‖M‖₁) ‖φ‖).
// With mass_gram, also Xᵀ M X (from the same product with M).
Eigen::VectorXd eigen_residuals(const SparseMatrix& K, const SparseMatrix& M, const Eigen::MatrixXd& X,
                                const Eigen::VectorXd& lambda, double sigma, Eigen::MatrixXd* mass_gram = nullptr);

// `shifted` factorizes K − σM. The result holds n_eigen pairs when converged (fewer when the
// Krylov space of the start block is exhausted first: converged stays true if all it holds do).
BlockKrylovResult block_krylov_eigen(const Factorization& shifted, const SparseMatrix& M,
                                     const BlockKrylovOptions& options);

}  // namespace flexrom::core
