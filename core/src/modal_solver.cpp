#include "flexrom/core/modal_solver.h"

#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymGEigsShiftSolver.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

namespace flexrom::core {

std::string ModalOptions::validate() const {
  if (n_modes < 1) return "n_modes must be at least 1";
  if (ncv != 0 && ncv <= n_modes) return "ncv must exceed n_modes";
  if (!(tolerance > 0 && tolerance < 1)) return "tolerance must lie in (0, 1)";
  return {};
}

namespace {

// (K − σM)⁻¹ x through the project's CHOLMOD factorization (Spectra's shift-invert operator).
class ShiftInvertOperator {
 public:
  using Scalar = double;
  ShiftInvertOperator(const SparseMatrix& K, const SparseMatrix& M, const FactorizationOptions& fo)
      : K_(K), M_(M), fo_(fo) {}
  Eigen::Index rows() const { return K_.rows(); }
  Eigen::Index cols() const { return K_.cols(); }
  void set_shift(double sigma) {
    SparseMatrix A = K_ - sigma * M_;
    summary_ = factor_.factorize(A, fo_);
    if (!summary_.ok) throw NumericalError("factorization of K - sigma M failed");
  }
  void perform_op(const double* x, double* y) const {
    factor_.solve_inplace(x, y, 1);
    ++solves_;
  }
  const FactorizationSummary& summary() const { return summary_; }
  long solves() const { return solves_; }

 private:
  const SparseMatrix& K_;
  const SparseMatrix& M_;
  FactorizationOptions fo_;
  Factorization factor_;
  FactorizationSummary summary_;
  mutable long solves_ = 0;
};

double default_shift(const SparseMatrix& K, const SparseMatrix& M) {
  std::vector<double> ratio;
  Eigen::VectorXd kd = K.diagonal(), md = M.diagonal();
  for (long i = 0; i < kd.size(); ++i)
    if (md[i] > 0 && kd[i] > 0) ratio.push_back(kd[i] / md[i]);
  if (ratio.empty()) return -1.0;
  std::nth_element(ratio.begin(), ratio.begin() + long(ratio.size() / 2), ratio.end());
  return -1e-8 * ratio[ratio.size() / 2];
}

}  // namespace

ModalSummary ModalSolver::solve(const SparseMatrix& K, const SparseMatrix& M, Modes& modes) const {
  auto t0 = std::chrono::steady_clock::now();
  ModalSummary s;
  if (auto msg = options_.validate(); !msg.empty()) throw std::invalid_argument(msg);
  long n = K.rows();
  long nev = std::min<long>(options_.n_modes, n - 1);
  s.n_requested = options_.n_modes;
  if (n < 2 || nev < 1) {
    // Tiny systems: dense solution.
    Eigen::MatrixXd Kd(K), Md(M);
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Kd, Md);
    modes.eigenvalues = es.eigenvalues().head(std::min<long>(n, options_.n_modes));
    modes.shapes = es.eigenvectors().leftCols(modes.eigenvalues.size());
  } else {
    long ncv = options_.ncv ? options_.ncv : std::max(2 * nev + 1, nev + 20);
    ncv = std::min(ncv, n);
    s.shift = options_.shift ? *options_.shift : default_shift(K, M);
    ShiftInvertOperator op(K, M, options_.factorization);
    Spectra::SparseSymMatProd<double, Eigen::Lower, Eigen::ColMajor, long> bop(M);
    try {
      Spectra::SymGEigsShiftSolver<ShiftInvertOperator, decltype(bop), Spectra::GEigsMode::ShiftInvert>
          eigs(op, bop, nev, ncv, s.shift);
      eigs.init();
      eigs.compute(Spectra::SortRule::LargestMagn, options_.max_restarts, options_.tolerance,
                   Spectra::SortRule::SmallestAlge);
      s.iterations = eigs.num_iterations();
      if (eigs.info() != Spectra::CompInfo::Successful) {
        s.message = fmt::format("Lanczos did not converge in {} restarts ({} of {} modes)", options_.max_restarts,
                                eigs.eigenvalues().size(), nev);
        s.n_converged = eigs.eigenvalues().size();
        if (s.n_converged == 0) return s;
      }
      modes.eigenvalues = eigs.eigenvalues();
      modes.shapes = eigs.eigenvectors();
    } catch (const NumericalError&) {
      s.failed_dof = op.summary().failed_column;
      s.message = fmt::format("K - sigma*M (sigma = {:.6g}) is not positive definite: mechanism or "
                              "massless singular DOF", s.shift);
      s.factor_seconds = op.summary().seconds;
      return s;
    }
    s.factor_seconds = op.summary().seconds;
    s.operator_solves = op.solves();
  }
  modes.frequencies_hz.resize(modes.eigenvalues.size());
  for (long i = 0; i < modes.eigenvalues.size(); ++i) {
    double l = modes.eigenvalues[i];
    modes.frequencies_hz[i] = std::copysign(std::sqrt(std::abs(l)), l) / (2 * std::numbers::pi);
  }
  // Filter by frequency range (EIGRL V1, V2).
  if (options_.f_min_hz || options_.f_max_hz) {
    std::vector<long> keep;
    for (long i = 0; i < modes.size(); ++i) {
      double f = modes.frequencies_hz[i];
      if (options_.f_min_hz && f < *options_.f_min_hz) continue;
      if (options_.f_max_hz && f > *options_.f_max_hz) continue;
      keep.push_back(i);
    }
    Modes kept;
    kept.eigenvalues.resize(long(keep.size()));
    kept.frequencies_hz.resize(long(keep.size()));
    kept.shapes.resize(n, long(keep.size()));
    for (size_t k = 0; k < keep.size(); ++k) {
      kept.eigenvalues[long(k)] = modes.eigenvalues[keep[k]];
      kept.frequencies_hz[long(k)] = modes.frequencies_hz[keep[k]];
      kept.shapes.col(long(k)) = modes.shapes.col(keep[k]);
    }
    modes = std::move(kept);
  }
  // Residuals and M-orthonormality.
  Eigen::MatrixXd KP = K.selfadjointView<Eigen::Lower>() * modes.shapes;
  Eigen::MatrixXd MP = M.selfadjointView<Eigen::Lower>() * modes.shapes;
  modes.residuals.resize(modes.size());
  for (long i = 0; i < modes.size(); ++i) {
    double denom = std::max(KP.col(i).norm(), std::abs(s.shift) * MP.col(i).norm());
    modes.residuals[i] = (KP.col(i) - modes.eigenvalues[i] * MP.col(i)).norm() / (denom > 0 ? denom : 1);
  }
  s.max_residual = modes.size() ? modes.residuals.maxCoeff() : 0;
  Eigen::MatrixXd G = modes.shapes.transpose() * MP;
  s.max_orthogonality_error = modes.size() ? (G - Eigen::MatrixXd::Identity(G.rows(), G.cols())).cwiseAbs().maxCoeff() : 0;
  s.n_converged = modes.size();
  s.converged = s.message.empty();
  s.total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  s.solve_seconds = s.total_seconds - s.factor_seconds;
  return s;
}

}  // namespace flexrom::core
