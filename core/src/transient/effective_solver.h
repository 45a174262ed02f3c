#pragma once
// The gap-free effective matrix of an implicit step, A = c_m M + c_c C + c_k K, in one of three
// forms (transient_integrator.h, "Linear algebra"), and its solves. The damping is written as
//   C v = M w(v) + β_K K v,   w(v) = α_M v + Φ D Φᵀ M v
// (Rayleigh α_M, β_K; modal damping D = diag(2ζω) on the modes Φ), so that constraint forces can
// take R_C v = R_M w + β_K R_K v without forming C.
#include <Eigen/Dense>
#include <memory>
#include <string>

#include "flexrom/core/factorization.h"
#include "flexrom/core/structural_matrices.h"

namespace flexrom::core::detail {

// K, M and the damping on n coordinates, stored as the chosen form needs.
struct StepMatrices {
  enum class Form { Modal, Dense, Sparse };
  Form form = Form::Sparse;
  long n = 0;
  // Modal: K = diag(lambda), M = I, w(v) = w_diag ∘ v (w_diag = α_M + 2ζω on the damped modes).
  Eigen::VectorXd lambda, w_diag;
  // Dense and sparse: the matrices, Rayleigh α_M, and modal damping on the columns of Phi.
  Eigen::MatrixXd Kd, Md;
  SparseMatrix Ks, Ms;
  double alpha_m = 0, beta_k = 0;
  Eigen::MatrixXd Phi, MPhi;  // n × m (MPhi = M Φ)
  Eigen::VectorXd D;          // m: 2ζω
  // Products (y = A x) in whichever form is stored.
  void K_times(const Eigen::VectorXd& x, Eigen::VectorXd& y) const;
  void M_times(const Eigen::VectorXd& x, Eigen::VectorXd& y) const;
  void w_of(const Eigen::VectorXd& v, Eigen::VectorXd& w) const;  // w(v) above
};

// One factorization of A for given (c_m, c_c, c_k), with the modal-damping low-rank part applied
// by Woodbury inside solve() in the sparse form.
class EffectiveSolver {
 public:
  EffectiveSolver(const StepMatrices& m, double cm, double cc, double ck, const FactorizationOptions& fo);
  bool ok() const { return ok_; }
  const std::string& message() const { return message_; }
  void solve(Eigen::VectorXd& x) const;      // x <- A⁻¹ x
  void solve(Eigen::MatrixXd& X) const;      // columns
  double seconds() const { return seconds_; }

 private:
  const StepMatrices& m_;
  double cm_, cc_, ck_;
  bool ok_ = false;
  std::string message_;
  double seconds_ = 0;
  Eigen::VectorXd diag_;                 // modal
  Eigen::LLT<Eigen::MatrixXd> dense_;    // dense
  std::unique_ptr<Factorization> sparse_;
  Eigen::MatrixXd ZU_;                   // sparse with modal damping: A_s⁻¹ (M Φ)
  Eigen::LLT<Eigen::MatrixXd> capacitance_;
};

}  // namespace flexrom::core::detail
