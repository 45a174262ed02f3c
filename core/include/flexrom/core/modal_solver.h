#pragma once
// core::ModalSolver: the lowest modes of K φ = λ M φ by block shift-invert Lanczos (block_krylov.h;
// Spectra's single-vector Lanczos on request) on one CHOLMOD factorization of K − σM
// (METHODS.md §1). A negative shift makes K − σM positive
// definite for free-free models; modes come out mass-normalized (φᵀ M φ = 1).
#include <Eigen/Dense>
#include <functional>
#include <optional>
#include <string>

#include "flexrom/core/factorization.h"
#include "flexrom/core/structural_matrices.h"

namespace flexrom::core {

struct ModalOptions {
  enum class Method {
    BlockKrylov,  // block shift-invert Lanczos, multi-RHS solves (block_krylov.h); the default
    Lanczos,      // Spectra's shift-invert Lanczos, one solve per step
    Dense         // dense generalized eigensolver (small models and tests)
  };
  Method method = Method::BlockKrylov;
  int n_modes = 10;                // number of lowest modes
  int block_size = 0;              // BlockKrylov: 0 = automatic (n_modes + max(4, n_modes/5), at most 48; narrower above ~700k DOFs)
  int basis_size = 0;              // BlockKrylov: 0 = automatic (max(10 blocks, 2 n_modes + 2 blocks))
  std::optional<double> shift;     // σ (rad²/s²); default: −1e-8 × median(K_ii / M_ii)
  int ncv = 0;                     // Lanczos basis size; 0: max(2n + 1, n + 20)
  int max_restarts = 1000;
  double tolerance = 1e-10;        // BlockKrylov: ‖A x − θ x‖_M / θ; Lanczos: Spectra's relative tolerance
  std::optional<double> f_min_hz, f_max_hz;  // EIGRL V1, V2: keep modes in range
  FactorizationOptions factorization;
  // Progress of the block solver: (block step, converged modes, worst residual); empty = quiet.
  std::function<void(int, int, double)> progress;
  std::string validate() const;
};

struct Modes {
  Eigen::VectorXd eigenvalues;     // λ = ω²
  Eigen::VectorXd frequencies_hz;  // sign(λ) √|λ| / 2π
  Eigen::MatrixXd shapes;          // a-set, columns mass-normalized
  Eigen::VectorXd residuals;       // ‖K φ − λ M φ‖ / ‖K φ‖; backward error for λ ≈ 0 (block_krylov.h)
  long size() const { return eigenvalues.size(); }
};

struct ModalSummary {
  bool converged = false;
  std::string message;               // why not, in words
  double shift = 0;
  long n_requested = 0, n_converged = 0;
  long iterations = 0, operator_solves = 0;  // block steps (Lanczos: restarts); right-hand sides solved
  long block_solves = 0;                     // solve calls (each a block of right-hand sides)
  long block_size = 0;                       // BlockKrylov: right-hand sides per block
  long second_passes = 0;                    // BlockKrylov: steps that reorthogonalized twice
  long projected_columns = 0;                // BlockKrylov: columns of Q in the Gram–Schmidt inner products
  long subtracted_columns = 0;               // and in the subtractions (block_krylov.h), over all steps
  std::string method;
  FactorizationSummary factorization;  // of K − σM: time, ordering, nnz(L), flops, analysis time
  double operator_seconds = 0; // inside the (block) solves with the factor
  double multiply_seconds = 0; // BlockKrylov: products with M
  double basis_seconds = 0;    // BlockKrylov: dense basis work (Gram–Schmidt, Rayleigh–Ritz, Ritz vectors)
  double check_seconds = 0;    // residuals and M-orthonormality of the result
  double solve_seconds = 0;    // everything after the factorization
  double total_seconds = 0;
  long failed_dof = -1;              // a-set index of a non-positive pivot
  double max_residual = 0, max_orthogonality_error = 0;  // ‖ΦᵀMΦ − I‖_max
};

class ModalSolver {
 public:
  explicit ModalSolver(ModalOptions options = {}) : options_(std::move(options)) {}
  ModalSummary solve(const SparseMatrix& K, const SparseMatrix& M, Modes& modes) const;

 private:
  ModalOptions options_;
};

}  // namespace flexrom::core
