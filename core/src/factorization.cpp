#include "flexrom/core/factorization.h"

#include <cholmod.h>

#include <Eigen/SparseCholesky>
#include <chrono>
#include <cstring>

namespace flexrom::core {

struct Factorization::Impl {
  FactorizationOptions::Backend backend = FactorizationOptions::Backend::Cholmod;
  cholmod_common common;
  cholmod_factor* L = nullptr;
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double, Eigen::ColMajor, long>> eigen;
  Impl() {
    cholmod_l_start(&common);
    common.print = 0;  // failures are reported through FactorizationSummary, not stderr
    common.error_handler = nullptr;
  }
  ~Impl() {
    if (L) cholmod_l_free_factor(&L, &common);
    cholmod_l_finish(&common);
  }
};

Factorization::Factorization() : impl_(std::make_unique<Impl>()) {}
Factorization::~Factorization() = default;

FactorizationSummary Factorization::factorize(const SparseMatrix& A, const FactorizationOptions& o) {
  auto t0 = std::chrono::steady_clock::now();
  FactorizationSummary s;
  n_ = A.rows();
  impl_->backend = o.backend;
  if (o.backend == FactorizationOptions::Backend::Eigen) {
    impl_->eigen.compute(A);
    s.ok = impl_->eigen.info() == Eigen::Success;
    if (!s.ok) s.message = "Eigen SimplicialLLT: matrix is not positive definite";
  } else {
    // Lower triangle, compressed, as a CHOLMOD view (stype = -1).
    SparseMatrix lower = A.triangularView<Eigen::Lower>();
    lower.makeCompressed();
    cholmod_sparse cs;
    std::memset(&cs, 0, sizeof(cs));
    cs.nrow = static_cast<size_t>(lower.rows());
    cs.ncol = static_cast<size_t>(lower.cols());
    cs.nzmax = static_cast<size_t>(lower.nonZeros());
    cs.p = lower.outerIndexPtr();
    cs.i = lower.innerIndexPtr();
    cs.x = lower.valuePtr();
    cs.stype = -1;
    cs.itype = CHOLMOD_LONG;
    cs.xtype = CHOLMOD_REAL;
    cs.dtype = CHOLMOD_DOUBLE;
    cs.sorted = 1;
    cs.packed = 1;
    cholmod_common& c = impl_->common;
    c.supernodal = o.supernodal ? CHOLMOD_SUPERNODAL : CHOLMOD_SIMPLICIAL;
    c.final_ll = 1;
    c.quick_return_if_not_posdef = 1;
    using O = FactorizationOptions::Ordering;
    if (o.ordering != O::Default) {
      c.nmethods = 1;
      c.method[0].ordering = o.ordering == O::AMD ? CHOLMOD_AMD : o.ordering == O::METIS ? CHOLMOD_METIS : CHOLMOD_NESDIS;
      c.postorder = 1;
    }
    if (impl_->L) cholmod_l_free_factor(&impl_->L, &c);
    impl_->L = cholmod_l_analyze(&cs, &c);
    if (!impl_->L) {
      s.message = "CHOLMOD analyze failed (out of memory?)";
    } else {
      cholmod_l_factorize(&cs, impl_->L, &c);
      s.ok = c.status == CHOLMOD_OK && impl_->L->minor == impl_->L->n;
      if (!s.ok) {
        s.failed_column = static_cast<long>(impl_->L->minor);
        if (s.failed_column >= 0 && s.failed_column < n_ && impl_->L->Perm)
          s.failed_column = static_cast<long*>(impl_->L->Perm)[s.failed_column];
        s.message = c.status == CHOLMOD_NOT_POSDEF ? "matrix is not positive definite" : "CHOLMOD factorization failed";
      }
      s.factor_nonzeros = static_cast<long>(c.lnz);
    }
  }
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

void Factorization::solve_inplace(const double* b, double* x, long ncols) const {
  if (impl_->backend == FactorizationOptions::Backend::Eigen) {
    Eigen::Map<const Eigen::MatrixXd> B(b, n_, ncols);
    Eigen::Map<Eigen::MatrixXd> X(x, n_, ncols);
    X = impl_->eigen.solve(B);
    return;
  }
  cholmod_dense bd;
  std::memset(&bd, 0, sizeof(bd));
  bd.nrow = static_cast<size_t>(n_);
  bd.ncol = static_cast<size_t>(ncols);
  bd.nzmax = bd.nrow * bd.ncol;
  bd.d = bd.nrow;
  bd.x = const_cast<double*>(b);
  bd.xtype = CHOLMOD_REAL;
  bd.dtype = CHOLMOD_DOUBLE;
  cholmod_common& c = impl_->common;
  cholmod_dense* xd = cholmod_l_solve(CHOLMOD_A, impl_->L, &bd, &c);
  std::memcpy(x, xd->x, sizeof(double) * bd.nzmax);
  cholmod_l_free_dense(&xd, &c);
}

Eigen::MatrixXd Factorization::solve(const Eigen::MatrixXd& B) const {
  Eigen::MatrixXd X(B.rows(), B.cols());
  solve_inplace(B.data(), X.data(), B.cols());
  return X;
}

}  // namespace flexrom::core
