#pragma once
// core::ModalSolver: the lowest modes of K φ = λ M φ by shift-invert Lanczos (Spectra) on one
// CHOLMOD factorization of K − σM (METHODS.md §1). A negative shift makes K − σM positive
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
    BlockKrylov,  // block shift-invert Krylov, multi-RHS solves (block_krylov.h); the default
    Lanczos,      // Spectra's shift-invert Lanczos, one solve per step
    Dense         // dense generalized eigensolver (small models and tests)
  };
  Method method = Method::BlockKrylov;
  int n_modes = 10;                // number of lowest modes
  int block_size = 0;              // BlockKrylov: 0 = automatic
  int basis_size = 0;              // BlockKrylov: 0 = automatic
  std::optional<double> shift;     // σ (rad²/s²); default: −1e-8 × median(K_ii / M_ii)
  int ncv = 0;                     // Lanczos basis size; 0: max(2n + 1, n + 20)
  int max_restarts = 1000;
  double tolerance = 1e-10;        // Spectra's relative eigenvalue tolerance
  std::optional<double> f_min_hz, f_max_hz;  // EIGRL V1, V2: keep modes in range
  FactorizationOptions factorization;
  // Progress of the block solver: (restart, converged modes, worst residual); empty = quiet.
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
  long iterations = 0, operator_solves = 0;  // restarts; right-hand sides solved
  long block_solves = 0;                     // solve calls (each a block of right-hand sides)
  std::string method;
  double factor_seconds = 0;   // factorization of K − σM
  double operator_seconds = 0; // inside the (block) solves with the factor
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
