// Craig–Bampton reduction (METHODS.md §2): exactness, convergence, residual vectors, recovery,
// orthogonalization and errors, against the full model solved by the core solvers.
#include "flexrom/rom/craig_bampton.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <iostream>

#include "flexrom/core/modal_solver.h"
#include "rom/cb_models.h"

namespace flexrom {
namespace {

using test::component_system;
using test::ComponentSystem;

// All eigenvalues of a dense symmetric pencil (K, M), ascending (M positive definite).
Eigen::VectorXd pencil_eigenvalues(const Eigen::MatrixXd& K, const Eigen::MatrixXd& M) {
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(K, M, Eigen::EigenvaluesOnly);
  return es.eigenvalues();
}

Eigen::MatrixXd dense(const core::SparseMatrix& A) { return Eigen::MatrixXd(A); }

rom::ReducedModel reduce(const ComponentSystem& c, rom::CraigBamptonOptions o) {
  rom::CraigBamptonSummary s;
  rom::ReducedModel r = rom::craig_bampton(c.component(), o, s);
  EXPECT_TRUE(s.ok) << s.message;
  return r;
}

// Static response of the reduced model to g-set loads with its boundary DOFs listed in `fixed`
// held: K_r q = Tᵀ f on the free coordinates; returns u at the output DOFs.
Eigen::VectorXd reduced_static(const ComponentSystem& c, const rom::ReducedModel& r, const Eigen::VectorXd& f_g,
                               const std::vector<rom::DofRef>& fixed) {
  // reduced load: f_r = Rᵀ-like projection needs the full T; use the recovery of every g DOF
  // that carries load (the test loads only output grids).
  Eigen::VectorXd f_r = Eigen::VectorXd::Zero(r.size());
  for (long gi = 0; gi < f_g.size(); ++gi) {
    if (f_g[gi] == 0) continue;
    long row = r.output_row(c.g.gset.dof(gi));
    if (row < 0) throw std::logic_error("load on a DOF without a recovery row");
    f_r += f_g[gi] * r.recovery.row(row).transpose();
  }
  std::vector<long> free;
  for (long k = 0; k < r.size(); ++k)
    if (std::find(fixed.begin(), fixed.end(), r.coordinates[size_t(k)].dof) == fixed.end() ||
        r.coordinates[size_t(k)].kind != rom::ReducedModel::Kind::Boundary)
      free.push_back(k);
  Eigen::MatrixXd Kf(long(free.size()), long(free.size()));
  Eigen::VectorXd ff(long(free.size()));
  for (size_t i = 0; i < free.size(); ++i) {
    ff[long(i)] = f_r[free[i]];
    for (size_t j = 0; j < free.size(); ++j) Kf(long(i), long(j)) = r.K(free[i], free[j]);
  }
  Eigen::VectorXd qf = Kf.ldlt().solve(ff);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(r.size());
  for (size_t i = 0; i < free.size(); ++i) q[free[i]] = qf[long(i)];
  return r.recovery * q;
}

// Full static response (dense; the components are small) at the output DOFs of `r`, with the
// a-set DOFs in `fixed` held.
Eigen::VectorXd full_static(const ComponentSystem& c, const rom::ReducedModel& r, const Eigen::VectorXd& f_g,
                            const std::vector<rom::DofRef>& fixed = {}) {
  Eigen::MatrixXd K = dense(c.a.K);
  Eigen::VectorXd fa = c.a.T.transpose() * f_g;
  for (const auto& d : fixed) {
    long i = c.a.aset.index(d);
    K.row(i).setZero();
    K.col(i).setZero();
    K(i, i) = 1;
    fa[i] = 0;
  }
  Eigen::VectorXd ug = c.a.T * Eigen::VectorXd(K.ldlt().solve(fa));
  Eigen::VectorXd out(long(r.output_dofs.size()));
  for (size_t k = 0; k < r.output_dofs.size(); ++k) out[long(k)] = ug[c.g.gset.index(r.output_dofs[k])];
  return out;
}

Eigen::VectorXd unit_load(const ComponentSystem& c, int grid, const Eigen::Vector3d& dir) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(c.g.gset.size());
  for (int k = 0; k < 3; ++k) f[c.g.gset.index(grid, k + 1)] = dir[k];
  return f;
}

TEST(CraigBampton, AllInteriorModesReproduceTheFullModelToRoundOff) {
  // Free-free beam, boundary = both end grids: with every fixed-interface mode kept the basis
  // spans the whole a-set, so (K_r, M_r) has the full model's eigenvalues.
  ComponentSystem c = component_system(test::beam_component(12), std::nullopt);
  rom::CraigBamptonOptions o;
  o.boundary = rom::grid_dofs(c.a, c.g, {1, 13});
  o.n_modes = int(c.a.aset.size() - o.boundary.size());
  rom::ReducedModel r = reduce(c, o);
  ASSERT_EQ(r.size(), c.a.aset.size());
  Eigen::VectorXd full = pencil_eigenvalues(dense(c.a.K), dense(c.a.M));
  Eigen::VectorXd red = pencil_eigenvalues(r.K, r.M);
  double scale = full.cwiseAbs().maxCoeff();
  for (long k = 0; k < full.size(); ++k)
    EXPECT_NEAR(red[k], full[k], 1e-9 * std::max(std::abs(full[k]), 1e-6 * scale)) << "mode " << k + 1;
}

TEST(CraigBampton, StaticResponseToBoundaryLoadsIsExactAtAnyModeCount) {
  // Clamped at grid 1 (SPC); boundary = grids 11 and 21; loads at the boundary: the constraint
  // modes are the exact static response, whatever the number of kept modes.
  ComponentSystem c = component_system(test::beam_component(20), 1);
  for (int n : {0, 2, 7}) {
    rom::CraigBamptonOptions o;
    o.boundary = rom::grid_dofs(c.a, c.g, {11, 21});
    o.n_modes = n;
    o.output_grids = {5, 11, 16, 21};
    rom::ReducedModel r = reduce(c, o);
    Eigen::VectorXd f = unit_load(c, 21, Eigen::Vector3d(1, 1, 1).normalized() * 1000.0) +
                        unit_load(c, 11, Eigen::Vector3d(0.3, -1, 0.2) * 400.0);
    Eigen::VectorXd ur = reduced_static(c, r, f, {}), uf = full_static(c, r, f);
    EXPECT_LT((ur - uf).norm(), 1e-10 * uf.norm()) << "n = " << n;
  }
}

TEST(CraigBampton, ResidualVectorsMakeInteriorLoadsExactAndWithoutThemTheyAreNot) {
  // Fixed at its attachments (boundary grids 1 and 21 held), 1000 N along (1,1,1)/√3 at grid 14
  // ([CB] §4.1). Δd% = (|d_full| − |d_red|)/|d_full| × 100 (Eq. 3).
  ComponentSystem c = component_system(test::beam_component(20), std::nullopt);
  auto bnd = rom::grid_dofs(c.a, c.g, {1, 21});
  Eigen::VectorXd f = unit_load(c, 14, Eigen::Vector3d(1, 1, 1).normalized() * 1000.0);
  auto delta_d = [&](const rom::ReducedModel& r) {
    Eigen::VectorXd ur = reduced_static(c, r, f, bnd), uf = full_static(c, r, f, bnd);
    long row = r.output_row({14, 1});
    double df = uf.segment(row, 3).norm(), dr = ur.segment(row, 3).norm();
    return (df - dr) / df * 100;
  };
  rom::CraigBamptonOptions o;
  o.boundary = bnd;
  o.n_modes = 4;
  o.output_grids = {14};
  double without = delta_d(reduce(c, o));
  o.resvec = rom::grid_dofs(c.a, c.g, {14});
  rom::ReducedModel rr = reduce(c, o);
  double with = delta_d(rr);
  std::cout << "  Δd% at grid 14, 4 modes: without residual vectors " << without << ", with " << with << "\n";
  EXPECT_GT(std::abs(without), 1e-3);  // the truncated modal basis misses part of the static shape
  EXPECT_LT(std::abs(with), 1e-8);
  EXPECT_EQ(rr.count(rom::ReducedModel::Kind::Residual), 6);
}

TEST(CraigBampton, FreeInterfaceFrequenciesConvergeWithTheNumberOfModes) {
  // Free-free beam reduced to its two end grids: the reduced model's elastic frequencies approach
  // the full model's from above as modes are added (Rayleigh–Ritz bounds).
  ComponentSystem c = component_system(test::beam_component(40), std::nullopt);
  Eigen::VectorXd full = pencil_eigenvalues(dense(c.a.K), dense(c.a.M));
  std::cout << "  n_modes   worst error of the first 10 elastic frequencies\n";
  double previous = 1e300, last = 0;
  for (int n : {5, 10, 20, 40}) {
    rom::CraigBamptonOptions o;
    o.boundary = rom::grid_dofs(c.a, c.g, {1, 41});
    o.n_modes = n;
    rom::ReducedModel r = reduce(c, o);
    Eigen::VectorXd red = pencil_eigenvalues(r.K, r.M);
    double worst = 0;
    for (long k = 6; k < 16; ++k) {
      EXPECT_GE(red[k], full[k] * (1 - 1e-10)) << "Rayleigh–Ritz upper bound, mode " << k + 1;
      worst = std::max(worst, std::sqrt(red[k] / full[k]) - 1);
    }
    std::cout << "  " << n << "        " << worst * 100 << " %\n";
    EXPECT_LE(worst, previous * (1 + 1e-9));
    previous = worst;
    last = worst;
  }
  EXPECT_LT(last, 1e-3);  // below 0.1 % for the first ten elastic modes
}

TEST(CraigBampton, RigidBodyContentIsCarriedByTheBoundary) {
  ComponentSystem c = component_system(test::beam_component(20), std::nullopt);
  rom::CraigBamptonOptions o;
  o.boundary = rom::grid_dofs(c.a, c.g, {1});
  o.n_modes = 10;
  rom::ReducedModel r = reduce(c, o);
  ASSERT_GE(r.orthogonal_hz.size(), 7);
  double first_elastic = r.orthogonal_hz[6];
  for (int k = 0; k < 6; ++k) EXPECT_LT(std::abs(r.orthogonal_hz[k]), 1e-4 * first_elastic) << "rigid mode " << k + 1;
  // Rigid-body mass of the reduced model = the full model's (constraint modes are exact statics).
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(c.a.aset.size(), 3);
  for (long i = 0; i < c.a.aset.size(); ++i)
    if (c.a.aset.dof(i).component <= 3) D(i, c.a.aset.dof(i).component - 1) = 1;
  Eigen::Matrix3d m_full = D.transpose() * dense(c.a.M) * D;
  Eigen::MatrixXd Dr = Eigen::MatrixXd::Zero(r.size(), 3);
  for (long k = 0; k < 6; ++k) Dr(k, k < 3 ? k : 0) = k < 3 ? 1 : 0;  // boundary grid 1 translations
  Eigen::Matrix3d m_red = Dr.transpose() * r.M * Dr;
  EXPECT_LT((m_red - m_full).norm(), 1e-10 * m_full.norm());
}

TEST(CraigBampton, OrthogonalizedBasisDiagonalizesBothMatrices) {
  ComponentSystem c = component_system(test::beam_component(20), 1);
  rom::CraigBamptonOptions o;
  o.boundary = rom::grid_dofs(c.a, c.g, {21});
  o.n_modes = 8;
  o.resvec = rom::grid_dofs(c.a, c.g, {10});
  rom::ReducedModel r = reduce(c, o);
  const Eigen::MatrixXd& Z = r.orthogonal_basis;
  Eigen::MatrixXd I = Z.transpose() * r.M * Z, L = Z.transpose() * r.K * Z;
  EXPECT_LT((I - Eigen::MatrixXd::Identity(r.size(), r.size())).cwiseAbs().maxCoeff(), 1e-10);
  Eigen::VectorXd lam = (2 * M_PI * r.orthogonal_hz.array()).square();
  EXPECT_LT((L - Eigen::MatrixXd(lam.asDiagonal())).cwiseAbs().maxCoeff(), 1e-9 * lam.maxCoeff());
  // K_r is block diagonal: the residual vectors are K-orthogonal to the modes and to each other.
  long nb = r.count(rom::ReducedModel::Kind::Boundary);
  Eigen::MatrixXd Kmm = r.K.bottomRightCorner(r.size() - nb, r.size() - nb);
  EXPECT_LT((Kmm - Eigen::MatrixXd(Kmm.diagonal().asDiagonal())).cwiseAbs().maxCoeff(), 1e-8 * Kmm.diagonal().maxCoeff());
  EXPECT_LT(r.K.topRightCorner(nb, r.size() - nb).cwiseAbs().maxCoeff(), 1e-300);
}

TEST(CraigBampton, FixedInterfaceModesMatchTheDenseSolutionOfTheInterior) {
  // Large enough for the block Krylov path (more than 400 interior DOFs).
  ComponentSystem c = component_system(test::beam_component(80), std::nullopt);
  rom::CraigBamptonOptions o;
  o.boundary = rom::grid_dofs(c.a, c.g, {1, 81});
  o.n_modes = 12;
  rom::CraigBamptonSummary s;
  rom::ReducedModel r = rom::craig_bampton(c.component(), o, s);
  ASSERT_TRUE(s.ok) << s.message;
  EXPECT_GT(s.block_solves, 0);  // the iterative path ran on the K_ii factor
  // Reference: the full model with both end grids clamped, dense.
  std::string bulk = test::beam_component(80) + "SPC1,2,123456,1,81\n";
  ComponentSystem fixed = component_system(bulk, 2);
  Eigen::VectorXd ref = pencil_eigenvalues(dense(fixed.a.K), dense(fixed.a.M));
  for (long k = 0; k < 12; ++k) {
    double f_ref = std::sqrt(ref[k]) / (2 * M_PI);
    EXPECT_NEAR(r.fixed_interface_hz[k], f_ref, 1e-8 * f_ref) << "mode " << k + 1;
  }
  EXPECT_LT(s.max_mode_residual, 1e-8);
}

TEST(CraigBampton, CutOffFrequencyKeepsEveryModeBelowIt) {
  ComponentSystem c = component_system(test::beam_component(30), 1);
  rom::CraigBamptonOptions o;
  o.boundary = rom::grid_dofs(c.a, c.g, {31});
  o.n_modes = 0;
  o.f_cut_hz = 2000.0;
  rom::ReducedModel r = reduce(c, o);
  std::string bulk = test::beam_component(30) + "SPC1,2,123456,1,31\n";
  ComponentSystem fixed = component_system(bulk, 2);
  Eigen::VectorXd ref = pencil_eigenvalues(dense(fixed.a.K), dense(fixed.a.M));
  long below = 0;
  while (below < ref.size() && std::sqrt(ref[below]) / (2 * M_PI) <= 2000.0) ++below;
  EXPECT_GT(below, 3);
  EXPECT_EQ(r.fixed_interface_hz.size(), below);
}

TEST(CraigBampton, RecoveryRowsGiveTheBoundaryMotionAtBoundaryGrids) {
  ComponentSystem c = component_system(test::beam_component(10), std::nullopt);
  rom::CraigBamptonOptions o;
  o.boundary = rom::grid_dofs(c.a, c.g, {1, 11});
  o.n_modes = 3;
  o.output_grids = {11, 6};
  rom::ReducedModel r = reduce(c, o);
  long row = r.output_row({11, 2});
  ASSERT_GE(row, 0);
  // boundary order: grid 1 (6), grid 11 (6), then modes: row of (11, T2) is e_8
  Eigen::VectorXd expect = Eigen::VectorXd::Zero(r.size());
  expect[7] = 1;
  EXPECT_LT((r.recovery.row(row).transpose() - expect).norm(), 1e-14);
  EXPECT_EQ(r.output_dofs.size(), 12u);
}

TEST(CraigBampton, BoundaryThatDoesNotHoldTheComponentIsReportedWithTheDof) {
  ComponentSystem c = component_system(test::beam_component(10), std::nullopt);
  rom::CraigBamptonOptions o;
  o.boundary = {{1, 1}, {1, 2}, {1, 3}};  // translations only: the beam can still rotate about grid 1
  rom::CraigBamptonSummary s;
  rom::ReducedModel r = rom::craig_bampton(c.component(), o, s);
  EXPECT_FALSE(s.ok);
  EXPECT_NE(s.message.find("singular"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("GRID"), std::string::npos) << s.message;
  std::cout << "  " << s.message << "\n";
  EXPECT_EQ(r.size(), 0);
}

TEST(CraigBampton, ConstrainedBoundaryDofIsAnInputError) {
  ComponentSystem c = component_system(test::beam_component(10), 1);
  rom::CraigBamptonOptions o;
  o.boundary = {{1, 1}};
  rom::CraigBamptonSummary s;
  try {
    rom::craig_bampton(c.component(), o, s);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("GRID 1 component 1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace flexrom
