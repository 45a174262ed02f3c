#include "flexrom/core/modal_solver.h"

#include "flexrom/core/block_krylov.h"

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

// (K − σM)⁻¹ x through the project's CHOLMOD factorization (Spectra's shift-invert operator);
// the factorization is done once before, at the same σ.
class ShiftInvertOperator {
 public:
  using Scalar = double;
  ShiftInvertOperator(const Factorization& f, long n) : factor_(f), n_(n) {}
  Eigen::Index rows() const { return n_; }
  Eigen::Index cols() const { return n_; }
  void set_shift(double) {}
  void perform_op(const double* x, double* y) const {
    factor_.solve_inplace(x, y, 1);
    ++solves_;
  }
  long solves() const { return solves_; }

 private:
  const Factorization& factor_;
  long n_;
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
  ModalOptions::Method method = options_.method;
  if (n <= std::max<long>(60, 3 * nev)) method = ModalOptions::Method::Dense;
  if (method == ModalOptions::Method::Dense) {
    s.method = "dense";
    Eigen::MatrixXd Kd(K), Md(M);
    Kd = Kd.selfadjointView<Eigen::Lower>();
    Md = Md.selfadjointView<Eigen::Lower>();
    s.shift = options_.shift ? *options_.shift : default_shift(K, M);
    // (K − σM) x = (λ − σ) M x, solved as a standard problem through the Cholesky factor of
    // K − σM (positive definite for σ below the spectrum), which also admits a singular M.
    Eigen::LLT<Eigen::MatrixXd> llt(Kd - s.shift * Md);
    if (llt.info() != Eigen::Success) {
      s.message = fmt::format("K - sigma*M (sigma = {:.6g}) is not positive definite: mechanism or massless singular DOF", s.shift);
      return s;
    }
    Eigen::MatrixXd L = llt.matrixL();
    Eigen::MatrixXd Li = L.triangularView<Eigen::Lower>().solve(Eigen::MatrixXd::Identity(n, n));
    Eigen::MatrixXd C = Li * Md * Li.transpose();  // eigenvalues θ = 1/(λ − σ)
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (C + C.transpose()));
    long take = std::min<long>(options_.n_modes, n);
    modes.eigenvalues.resize(take);
    modes.shapes.resize(n, take);
    long got = 0;
    for (long i = n - 1; i >= 0 && got < take; --i) {
      double th = es.eigenvalues()[i];
      if (th <= 1e-14 * es.eigenvalues().cwiseAbs().maxCoeff()) break;  // infinite λ (massless)
      modes.eigenvalues[got] = s.shift + 1.0 / th;
      Eigen::VectorXd x = Li.transpose() * es.eigenvectors().col(i);
      modes.shapes.col(got) = x / std::sqrt(x.dot(Md * x));
      ++got;
    }
    modes.eigenvalues.conservativeResize(got);
    modes.shapes.conservativeResize(n, got);
  } else {
    long ncv = options_.ncv ? options_.ncv : std::max(2 * nev + 1, nev + 20);
    ncv = std::min(ncv, n);
    s.shift = options_.shift ? *options_.shift : default_shift(K, M);
    Factorization factor;
    FactorizationSummary fs = factor.factorize(SparseMatrix(K - s.shift * M), options_.factorization);
    s.factor_seconds = fs.seconds;
    if (!fs.ok) {
      s.failed_dof = fs.failed_column;
      s.message = fmt::format("K - sigma*M (sigma = {:.6g}) is not positive definite: mechanism or "
                              "massless singular DOF", s.shift);
      return s;
    }
    if (method == ModalOptions::Method::BlockKrylov) {
      s.method = "block Krylov";
      BlockKrylovOptions bo;
      bo.n_eigen = int(nev);
      bo.block_size = options_.block_size;
      bo.progress = options_.progress;
      bo.tolerance = options_.tolerance;  // on the operator residual: see block_krylov.cpp
      BlockKrylovResult br = block_krylov_eigen(factor, M, bo);
      s.iterations = br.restarts;
      s.operator_solves = br.vector_solves;
      s.block_solves = br.block_solves;
      s.operator_seconds = br.solve_seconds;
      if (!br.converged)
        s.message = fmt::format("block Krylov did not converge in {} restarts (largest residual {:.2e})",
                                br.restarts, br.residuals.size() ? br.residuals.maxCoeff() : 0.0);
      modes.eigenvalues = (s.shift + br.theta.array().inverse()).matrix();
      modes.shapes = br.vectors;
    } else {
      s.method = "Lanczos (Spectra)";
      ShiftInvertOperator op(factor, n);
      Spectra::SparseSymMatProd<double, Eigen::Lower, Eigen::ColMajor, long> bop(M);
      Spectra::SymGEigsShiftSolver<ShiftInvertOperator, decltype(bop), Spectra::GEigsMode::ShiftInvert>
          eigs(op, bop, nev, ncv, s.shift);
      eigs.init();
      eigs.compute(Spectra::SortRule::LargestMagn, options_.max_restarts, options_.tolerance,
                   Spectra::SortRule::SmallestAlge);
      s.iterations = eigs.num_iterations();
      s.operator_solves = op.solves();
      if (eigs.info() != Spectra::CompInfo::Successful) {
        s.message = fmt::format("Lanczos did not converge in {} restarts", options_.max_restarts);
        return s;
      }
      modes.eigenvalues = eigs.eigenvalues();
      modes.shapes = eigs.eigenvectors();
    }
    // ascending order
    std::vector<long> idx(size_t(modes.eigenvalues.size()));
    for (size_t i = 0; i < idx.size(); ++i) idx[i] = long(i);
    std::sort(idx.begin(), idx.end(), [&](long a, long c) { return modes.eigenvalues[a] < modes.eigenvalues[c]; });
    Eigen::VectorXd ev(modes.eigenvalues.size());
    Eigen::MatrixXd sh(n, modes.eigenvalues.size());
    for (size_t i = 0; i < idx.size(); ++i) {
      ev[long(i)] = modes.eigenvalues[idx[i]];
      sh.col(long(i)) = modes.shapes.col(idx[i]);
    }
    modes.eigenvalues = ev;
    modes.shapes = sh;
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
  // Residuals (block_krylov.h: eigen_residuals) and M-orthonormality.
  modes.residuals = eigen_residuals(K, M, modes.shapes, modes.eigenvalues, s.shift);
  Eigen::MatrixXd MP = M.selfadjointView<Eigen::Lower>() * modes.shapes;
  s.max_residual = modes.size() ? modes.residuals.maxCoeff() : 0;
  Eigen::MatrixXd G = modes.shapes.transpose() * MP;
  s.max_orthogonality_error = modes.size() ? (G - Eigen::MatrixXd::Identity(G.rows(), G.cols())).cwiseAbs().maxCoeff() : 0;
  s.n_converged = modes.size();
  s.converged = s.message.empty() && modes.size() > 0;
  if (modes.size() == 0 && s.message.empty()) s.message = "no modes found";
  s.total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  s.solve_seconds = s.total_seconds - s.factor_seconds;
  return s;
}

}  // namespace flexrom::core
