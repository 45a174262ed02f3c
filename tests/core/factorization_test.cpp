// core::Factorization: the default ordering (AMD, or METIS on the grid graph when AMD's factor is
// costly) and the parallel supernodal solve (supernodal_solve.h), against CHOLMOD's own
// orderings and solve and against the residual of A x = b.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "flexrom/core/factorization.h"
#include "test_support.h"

namespace core = flexrom::core;
using flexrom::test::grid_matrix;

namespace {

double relative_residual(const core::SparseMatrix& A, const Eigen::MatrixXd& X, const Eigen::MatrixXd& B) {
  return (A * X - B).norm() / B.norm();
}

}  // namespace

TEST(Factorization, ParallelSupernodalSolveMatchesCholmodsSolve) {
  const core::SparseMatrix A = grid_matrix(60, 60, 1, 6, 7);  // a shell-like plate, 21,600 DOFs
  core::FactorizationOptions own, cholmod;
  cholmod.solve_threads = 1;
  core::Factorization reference;
  ASSERT_TRUE(reference.factorize(A, cholmod).ok);
  for (int threads : {2, 3}) {
    own.solve_threads = threads;
    core::Factorization f;
    ASSERT_TRUE(f.factorize(A, own).ok);
    for (long nrhs : {1L, 5L, 24L}) {
      Eigen::MatrixXd B = Eigen::MatrixXd::Random(A.rows(), nrhs);
      Eigen::MatrixXd X = f.solve(B), Xr = reference.solve(B);
      const double diff = (X - Xr).norm() / Xr.norm();
      std::printf("threads %d, %ld right-hand sides: |x - x_cholmod|/|x| = %.2e, residual %.2e\n", threads, nrhs,
                  diff, relative_residual(A, X, B));
      EXPECT_LT(diff, 1e-11);
      EXPECT_LT(relative_residual(A, X, B), 1e-10);
    }
  }
  // In place (b and x the same array).
  own.solve_threads = 2;
  core::Factorization f;
  ASSERT_TRUE(f.factorize(A, own).ok);
  Eigen::MatrixXd B = Eigen::MatrixXd::Random(A.rows(), 3), X = B;
  f.solve_inplace(X.data(), X.data(), 3);
  EXPECT_LT(relative_residual(A, X, B), 1e-10);
}

namespace {
struct OrderingComparison {
  core::FactorizationSummary default_, amd, metis;
};
OrderingComparison compare_orderings(const core::SparseMatrix& A) {
  auto analyse = [&](core::FactorizationOptions::Ordering o) {
    core::FactorizationOptions opt;
    opt.ordering = o;
    core::Factorization f;
    core::FactorizationSummary s = f.factorize(A, opt);
    EXPECT_TRUE(s.ok);
    Eigen::MatrixXd B = Eigen::MatrixXd::Random(A.rows(), 2);
    EXPECT_LT(relative_residual(A, f.solve(B), B), 1e-10);
    return s;
  };
  using O = core::FactorizationOptions::Ordering;
  core::FactorizationSummary d = analyse(O::Default), amd = analyse(O::AMD), metis = analyse(O::METIS);
  std::printf("%ld DOFs, ", A.rows());
  std::printf("nnz(L): default (%s) %ld, AMD %ld, METIS on the DOF graph %ld; GFLOP %.2f, %.2f, %.2f\n",
              d.ordering.c_str(), d.factor_nonzeros, amd.factor_nonzeros, metis.factor_nonzeros,
              d.factor_flops * 1e-9, amd.factor_flops * 1e-9, metis.factor_flops * 1e-9);
  EXPECT_EQ(amd.ordering, "AMD");
  EXPECT_EQ(metis.ordering, "METIS");
  return {d, amd, metis};
}
}  // namespace

// A plate: AMD's factor is cheap enough (flops / nnz(L) < 500) that METIS is not tried.
TEST(Factorization, DefaultOrderingKeepsAmdOnAPlate) {
  OrderingComparison c = compare_orderings(grid_matrix(90, 90, 1, 6, 11));  // 48,600 DOFs
  EXPECT_EQ(c.default_.ordering, "AMD");
  EXPECT_EQ(c.default_.factor_nonzeros, c.amd.factor_nonzeros);
}

// A solid block: nested dissection wins clearly; METIS on the grid graph (one vertex per node,
// three DOFs each) finds separators as good as CHOLMOD's METIS on the DOF graph.
TEST(Factorization, DefaultOrderingTakesGridGraphMetisOnASolid) {
  OrderingComparison c = compare_orderings(grid_matrix(20, 20, 20, 3, 13));  // 24,000 DOFs
  EXPECT_EQ(c.default_.ordering, "METIS");
  EXPECT_LT(c.default_.factor_nonzeros, c.amd.factor_nonzeros);
  EXPECT_LE(double(c.default_.factor_nonzeros), 1.1 * double(c.metis.factor_nonzeros));
}

// Solves in the factor's order (Factorization::permutation()): the same as permuting the
// right-hand sides, solving, and permuting back.
TEST(Factorization, SolveInTheFactorsOrder) {
  const core::SparseMatrix A = grid_matrix(30, 20, 1, 6, 4);
  core::Factorization f;
  ASSERT_TRUE(f.factorize(A).ok);
  const std::vector<long>& p = f.permutation();
  ASSERT_EQ(long(p.size()), A.rows());
  std::vector<char> seen(p.size(), 0);
  for (long k : p) seen[size_t(k)] = 1;
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), A.rows());  // a permutation
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(A.rows(), 7);
  const Eigen::MatrixXd X = f.solve(B);
  Eigen::MatrixXd Bp(A.rows(), 7), Xp(A.rows(), 7);
  for (long k = 0; k < A.rows(); ++k) Bp.row(k) = B.row(p[size_t(k)]);
  f.solve_permuted_inplace(Bp.data(), Xp.data(), 7);
  double diff = 0;
  for (long k = 0; k < A.rows(); ++k) diff = std::max(diff, (Xp.row(k) - X.row(p[size_t(k)])).cwiseAbs().maxCoeff());
  std::printf("|x_permuted - P x| = %.2e (|x| max %.2e)\n", diff, X.cwiseAbs().maxCoeff());
  EXPECT_LT(diff, 1e-13 * X.cwiseAbs().maxCoeff());
  // The same right-hand sides stored by rows (7 × n), solved in place.
  Eigen::MatrixXd Xt = Bp.transpose();
  f.solve_permuted_rows_inplace(Xt.data(), 7);
  EXPECT_LT((Xt.transpose() - Xp).cwiseAbs().maxCoeff(), 1e-13 * X.cwiseAbs().maxCoeff());
  // And without the supernodal solver (CHOLMOD's own solve, transposed to columns and back).
  core::FactorizationOptions one;
  one.solve_threads = 1;
  core::Factorization g;
  ASSERT_TRUE(g.factorize(A, one).ok);
  ASSERT_TRUE(g.permutation().empty());
  Eigen::MatrixXd Yt = B.transpose();
  g.solve_permuted_rows_inplace(Yt.data(), 7);
  EXPECT_LT((Yt.transpose() - X).cwiseAbs().maxCoeff(), 1e-12 * X.cwiseAbs().maxCoeff());
}
