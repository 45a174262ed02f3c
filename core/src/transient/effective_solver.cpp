// Effective matrix of an implicit step and its solves (effective_solver.h).
#include "transient/effective_solver.h"

#include <chrono>

namespace flexrom::core::detail {

void StepMatrices::K_times(const Eigen::VectorXd& x, Eigen::VectorXd& y) const {
  switch (form) {
    case Form::Modal: y = lambda.cwiseProduct(x); break;
    case Form::Dense: y.noalias() = Kd * x; break;
    case Form::Sparse: y = Ks * x; break;
  }
}

void StepMatrices::M_times(const Eigen::VectorXd& x, Eigen::VectorXd& y) const {
  switch (form) {
    case Form::Modal: y = x; break;
    case Form::Dense: y.noalias() = Md * x; break;
    case Form::Sparse: y = Ms * x; break;
  }
}

void StepMatrices::w_of(const Eigen::VectorXd& v, Eigen::VectorXd& w) const {
  if (form == Form::Modal) {
    w = w_diag.cwiseProduct(v);
    return;
  }
  w = alpha_m * v;
  if (D.size()) {
    const Eigen::VectorXd c = MPhi.transpose() * v;  // Φᵀ M v
    w.noalias() += Phi * D.cwiseProduct(c);
  }
}

EffectiveSolver::EffectiveSolver(const StepMatrices& m, double cm, double cc, double ck,
                                 const FactorizationOptions& fo)
    : m_(m), cm_(cm), cc_(cc), ck_(ck) {
  auto t0 = std::chrono::steady_clock::now();
  switch (m.form) {
    case StepMatrices::Form::Modal: {
      // M = I, K = diag(λ), C = diag(w + β_K λ): A = diag(cm + cc (w + β_K λ) + ck λ).
      diag_ = Eigen::VectorXd::Constant(m.n, cm) + cc * (m.w_diag + m.beta_k * m.lambda) + ck * m.lambda;
      ok_ = (diag_.array() > 0).all();
      if (!ok_) message_ = "effective matrix has a non-positive diagonal (a negative eigenvalue of K?)";
      break;
    }
    case StepMatrices::Form::Dense: {
      Eigen::MatrixXd A = (cm + cc * m.alpha_m) * m.Md + (ck + cc * m.beta_k) * m.Kd;
      if (m.D.size() && cc != 0) A.noalias() += cc * m.MPhi * m.D.asDiagonal() * m.MPhi.transpose();
      dense_.compute(A);
      ok_ = dense_.info() == Eigen::Success;
      if (!ok_) message_ = "effective matrix is not positive definite (mechanism, or no mass where K is singular)";
      break;
    }
    case StepMatrices::Form::Sparse: {
      SparseMatrix A = (cm + cc * m.alpha_m) * m.Ms + (ck + cc * m.beta_k) * m.Ks;
      sparse_ = std::make_unique<Factorization>();
      FactorizationSummary fs = sparse_->factorize(A, fo);
      ok_ = fs.ok;
      if (!ok_) {
        message_ = "effective matrix is not positive definite (mechanism, or no mass where K is singular): " + fs.message;
        break;
      }
      // Modal damping: A = A_s + U D' Uᵀ, U = M Φ (modes with ω > 0), D' = cc D.
      if (m.D.size() && cc != 0) {
        ZU_ = sparse_->solve(m.MPhi);
        Eigen::MatrixXd cap = m.MPhi.transpose() * ZU_;
        for (long j = 0; j < m.D.size(); ++j) cap(j, j) += 1.0 / (cc * m.D[j]);
        capacitance_.compute(cap);
        ok_ = capacitance_.info() == Eigen::Success;
        if (!ok_) message_ = "modal damping update of the effective matrix is singular";
      }
      break;
    }
  }
  seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void EffectiveSolver::solve(Eigen::VectorXd& x) const {
  switch (m_.form) {
    case StepMatrices::Form::Modal: x = x.cwiseQuotient(diag_); break;
    case StepMatrices::Form::Dense: dense_.solveInPlace(x); break;
    case StepMatrices::Form::Sparse: {
      Eigen::VectorXd y(x.size());
      sparse_->solve_inplace(x.data(), y.data(), 1);
      if (ZU_.size()) y.noalias() -= ZU_ * capacitance_.solve(m_.MPhi.transpose() * y);
      x.swap(y);
      break;
    }
  }
}

void EffectiveSolver::solve(Eigen::MatrixXd& X) const {
  switch (m_.form) {
    case StepMatrices::Form::Modal: X = diag_.cwiseInverse().asDiagonal() * X; break;
    case StepMatrices::Form::Dense: dense_.solveInPlace(X); break;
    case StepMatrices::Form::Sparse: {
      Eigen::MatrixXd Y(X.rows(), X.cols());
      sparse_->solve_inplace(X.data(), Y.data(), X.cols());
      if (ZU_.size()) Y.noalias() -= ZU_ * capacitance_.solve(m_.MPhi.transpose() * Y);
      X.swap(Y);
      break;
    }
  }
}

}  // namespace flexrom::core::detail
