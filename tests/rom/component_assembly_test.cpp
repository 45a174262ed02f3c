// Assembly of reduced components whose boundary grids have held and condensed components, and
// the renumbering of modal coordinates (component_assembly.h; issue 14 items 3 and 4).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <iostream>

#include "flexrom/core/modal_solver.h"
#include "flexrom/rom/component_assembly.h"
#include "flexrom/rom/craig_bampton.h"
#include "rom/cb_models.h"
#include "rom/cb_plate_models.h"

namespace flexrom {
namespace {

using test::component_system;
using test::ComponentSystem;
using test::PlateMesh;

rom::ReducedModel reduce(const ComponentSystem& c, int n_modes, int first_spoint = 900001,
                         const std::vector<int>& outputs = {}) {
  rom::CraigBamptonOptions o;
  o.boundary = rom::deck_boundary(c.model);
  o.n_modes = n_modes;
  o.first_spoint = first_spoint;
  o.output_grids = outputs;
  rom::CraigBamptonSummary s;
  rom::ReducedModel r = rom::craig_bampton(c.component(), o, s);
  EXPECT_TRUE(s.ok) << s.message;
  return r;
}

core::Modes dense_modes(const core::SparseMatrix& K, const core::SparseMatrix& M, int n) {
  core::ModalOptions mo;
  mo.n_modes = n;
  mo.method = core::ModalOptions::Method::Dense;
  core::Modes m;
  core::ModalSummary s = core::ModalSolver(mo).solve(K, M, m);
  EXPECT_TRUE(s.converged) << s.message;
  return m;
}

std::vector<int> all_grids(const ComponentSystem& c) {
  std::vector<int> out;
  for (const auto& [id, g] : c.model.grids) out.push_back(id);
  return out;
}

// With every fixed-interface mode kept, Craig–Bampton is exact for every finite eigenvalue: the
// interior motion of an exact mode is Ψ u_b plus fixed-interface modes, with no part along the
// massless interior directions z (M_ii z = 0 implies M_bi z = 0 for a semidefinite M, so the
// inertia load has no component there). The plate's rotations carry no mass, so "every mode" is
// the finite ones. The assembled plate then has the whole plate's eigenvalues to round-off.
// Before the boundary grids' held components were held in the assembly they were free massless
// DOFs there (a mechanism: 17 of them, 126 at three inner grids and 1236 at the two ends).
TEST(ComponentAssembly, PlateHalvesWithHeldBoundaryComponentsReassembleExactly) {
  PlateMesh p;
  ComponentSystem whole = component_system(test::plate_deck(p, 0, p.nx), 1);
  ComponentSystem left = component_system(test::plate_deck(p, 0, p.nx / 2, p.nx / 2), 1);
  ComponentSystem right = component_system(test::plate_deck(p, p.nx / 2, p.nx, p.nx / 2), 1);
  rom::ReducedModel rl = reduce(left, 10000), rr = reduce(right, 10000);
  const int line_end = p.gid(p.nx / 2, 0), line_inner = p.gid(p.nx / 2, 1);
  EXPECT_EQ(rl.grids.at(line_end).status[2], rom::ReducedModel::DofStatus::Held);   // w on the edge: SPC1
  EXPECT_EQ(rl.grids.at(line_inner).status[0], rom::ReducedModel::DofStatus::Held); // PS=126
  EXPECT_EQ(rl.grids.at(line_inner).status[2], rom::ReducedModel::DofStatus::Boundary);
  rom::AssembledModel am = rom::assemble_components(core::Model{}, {rl, rr}, {"left", "right"});
  EXPECT_EQ(am.removed.size(), 17u);
  for (const auto& d : am.removed) EXPECT_EQ(d.why, rom::ReducedModel::DofStatus::Held);
  core::ReducedSystem rs = core::apply_constraints(am.model, am.g, am.constraint_options);
  // the line's 3 × 345 + 2 × 45 boundary DOFs and the halves' modal coordinates, nothing else
  EXPECT_EQ(rs.aset.size(), 13 + rl.count(rom::ReducedModel::Kind::Modal) + rr.count(rom::ReducedModel::Kind::Modal));
  core::Modes ma = dense_modes(rs.K, rs.M, 12), mw = dense_modes(whole.a.K, whole.a.M, 12);
  ASSERT_EQ(ma.size(), 12);
  // Round-off of the change of basis (K_ii solves, orthogonalization): the existing exactness
  // tests hold the same reduction to 1e-9; two of them joined stay within 1e-8.
  for (long k = 0; k < 12; ++k)
    EXPECT_NEAR(ma.eigenvalues[k] / mw.eigenvalues[k], 1.0, 1e-8) << "mode " << k + 1;
}

// With 20 modes per half (the case) the assembly is a Rayleigh–Ritz approximation of the
// whole plate: every frequency is an upper bound, and each assembled mode x, recovered on the
// whole plate, has a residual r = K x − θ M x that bounds the distance to the nearest whole-plate
// eigenvalue (for A = K^{-1/2} M K^{-1/2}, symmetric: |1/λ − 1/θ| ≤ ‖r‖_{K⁻¹} / (θ ‖x‖_K)).
TEST(ComponentAssembly, PlateHalvesWithTwentyModesAreUpperBoundsWithinTheirResidualBound) {
  PlateMesh p;
  p.nx = 16;
  p.ny = 8;
  ComponentSystem whole = component_system(test::plate_deck(p, 0, p.nx), 1);
  ComponentSystem left = component_system(test::plate_deck(p, 0, p.nx / 2, p.nx / 2), 1);
  ComponentSystem right = component_system(test::plate_deck(p, p.nx / 2, p.nx, p.nx / 2), 1);
  rom::ReducedModel rl = reduce(left, 20, 900001, all_grids(left)), rr = reduce(right, 20, 900001, all_grids(right));
  rom::AssembledModel am = rom::assemble_components(core::Model{}, {rl, rr}, {"left", "right"});
  core::ReducedSystem rs = core::apply_constraints(am.model, am.g, am.constraint_options);
  const int n = 10;
  core::Modes ma = dense_modes(rs.K, rs.M, n), mw = dense_modes(whole.a.K, whole.a.M, 3 * n);
  ASSERT_EQ(ma.size(), n);
  Eigen::MatrixXd ug = rs.expand(ma.shapes, false);
  Eigen::LLT<Eigen::MatrixXd> K_whole{Eigen::MatrixXd(whole.a.K)};
  ASSERT_EQ(K_whole.info(), Eigen::Success);
  std::cout << "  mode   whole [Hz]   assembled [Hz]   error       residual bound\n";
  for (long j = 0; j < n; ++j) {
    // the mode on the whole plate's a-set, from each half's recovery rows
    Eigen::VectorXd x = Eigen::VectorXd::Zero(whole.a.aset.size());
    for (size_t c = 0; c < 2; ++c) {
      const rom::ReducedModel& r = c == 0 ? rl : rr;
      Eigen::VectorXd u = am.recover(c, r, ug.col(j));
      for (size_t row = 0; row < r.output_dofs.size(); ++row)
        if (long a = whole.a.aset.index(r.output_dofs[row]); a >= 0) x[a] = u[long(row)];
    }
    const double theta = ma.eigenvalues[j];
    Eigen::VectorXd res = whole.a.K * x - theta * (whole.a.M * x);
    double bound = std::sqrt(res.dot(K_whole.solve(res))) / std::sqrt(x.dot(whole.a.K * x));  // θ·ε
    double nearest = 1e300;
    for (long i = 0; i < mw.size(); ++i) nearest = std::min(nearest, std::abs(theta / mw.eigenvalues[i] - 1));
    double err = ma.frequencies_hz[j] / mw.frequencies_hz[j] - 1;
    std::cout << "  " << j + 1 << "   " << mw.frequencies_hz[j] << "   " << ma.frequencies_hz[j] << "   " << err
              << "   " << bound << "\n";
    EXPECT_GE(ma.eigenvalues[j], mw.eigenvalues[j] * (1 - 1e-9)) << "Rayleigh–Ritz upper bound, mode " << j + 1;
    // |θ/λ − 1| ≤ θε / (1 − θε); 1e-9 for the round-off of the two eigensolutions
    EXPECT_LE(nearest, bound / (1 - bound) + 1e-9) << "mode " << j + 1;
  }
}

// A shared DOF that one component joins (boundary) and the other condensed (interior) cannot be
// joined: the message names both components and the DOF.
TEST(ComponentAssembly, BoundaryInOneComponentAndInteriorInTheOtherIsAnInputErrorNamingBoth) {
  PlateMesh p;
  ComponentSystem left = component_system(test::plate_deck(p, 0, p.nx / 2, p.nx / 2), 1);
  std::string right_deck = test::plate_deck(p, p.nx / 2, p.nx, p.nx / 2);
  right_deck.replace(right_deck.find("ASET1,345"), 9, "ASET1,34");  // θy of the line interior
  ComponentSystem right = component_system(right_deck, 1);
  rom::ReducedModel rl = reduce(left, 5), rr = reduce(right, 5, 900001, {p.gid(p.nx / 2, 1)});
  try {
    rom::assemble_components(core::Model{}, {rl, rr}, {"left.h5", "right.h5"});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    std::string m = e.what();
    std::cout << "  " << m << "\n";
    EXPECT_NE(m.find("left.h5"), std::string::npos) << m;
    EXPECT_NE(m.find("right.h5"), std::string::npos) << m;
    EXPECT_NE(m.find("component 5"), std::string::npos) << m;
  }
  // A line grid without ASET1 in the right half (all of it interior there, no output grid): the
  // reduced model records every grid of its component, so this is caught the same way.
  std::string whole_interior = test::plate_deck(p, p.nx / 2, p.nx, p.nx / 2);
  const std::string inner = fmt::format(",{}", p.gid(p.nx / 2, 1));
  whole_interior.erase(whole_interior.find(inner, whole_interior.find("ASET1,345")), inner.size());
  rom::ReducedModel rw = reduce(component_system(whole_interior, 1), 5);
  try {
    rom::assemble_components(core::Model{}, {rl, rw}, {"left.h5", "right.h5"});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    std::string m = e.what();
    std::cout << "  " << m << "\n";
    EXPECT_NE(m.find(fmt::format("GRID {} component 3 is a boundary DOF of left.h5", p.gid(p.nx / 2, 1))),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("right.h5"), std::string::npos) << m;
  }
}

// Condensed on both sides (a hinge line in θy): not an assembly DOF; the assembled mode shapes
// there are the condensing component's recovery. An FE part that connects to such a DOF is an
// error; one that connects to a held DOF is not (the DOF stays held).
TEST(ComponentAssembly, CondensedOnBothSidesIsNoAssemblyDofAndTheFePartCannotConnectToIt) {
  PlateMesh p;
  std::string ld = test::plate_deck(p, 0, p.nx / 2, p.nx / 2), rd = test::plate_deck(p, p.nx / 2, p.nx, p.nx / 2);
  for (std::string* d : {&ld, &rd}) d->replace(d->find("ASET1,345"), 9, "ASET1,34");
  ComponentSystem left = component_system(ld, 1), right = component_system(rd, 1);
  const int g = p.gid(p.nx / 2, 1);
  rom::ReducedModel rl = reduce(left, 8, 900001, {g}), rr = reduce(right, 8, 900001, {g});
  std::vector<rom::ReducedModel> parts = {rl, rr};
  rom::AssembledModel am = rom::assemble_components(core::Model{}, parts, {"left", "right"});
  long condensed = 0;
  for (const auto& d : am.removed) condensed += d.why == rom::ReducedModel::DofStatus::Condensed;
  EXPECT_EQ(condensed, 3);  // θy at the line's three inner grids
  core::ReducedSystem rs = core::apply_constraints(am.model, am.g, am.constraint_options);
  EXPECT_LT(rs.aset.index(g, 5), 0);
  core::Modes ma = dense_modes(rs.K, rs.M, 4);
  Eigen::MatrixXd ug = rs.expand(ma.shapes, false);
  am.fill_condensed(parts, ug);
  Eigen::MatrixXd u_left = am.recover(0, rl, ug);
  long row = rl.output_row({g, 5});
  ASSERT_GE(row, 0);
  EXPECT_NEAR((ug.row(am.g.gset.index(g, 5)) - u_left.row(row)).norm(), 0.0, 1e-12 * u_left.norm());
  EXPECT_GT(u_left.row(row).norm(), 1e-6 * u_left.norm());  // it does move: the fill is not a zero

  core::Model fe = core::read_model_text(
      test::grid(g, {p.a / 2, p.b / p.ny, 0.0}) + fmt::format("CELAS2,1,1.0E4,{},5\n", g), "fe.bdf");
  EXPECT_THROW(rom::assemble_components(fe, parts, {"left", "right"}), InputError);
  core::Model fe_held = core::read_model_text(
      test::grid(g, {p.a / 2, p.b / p.ny, 0.0}) + fmt::format("CELAS2,1,1.0E4,{},1\n", g), "fe.bdf");
  rom::AssembledModel ah = rom::assemble_components(fe_held, parts, {"left", "right"});
  core::ReducedSystem rh = core::apply_constraints(ah.model, ah.g, ah.constraint_options);
  EXPECT_LT(rh.aset.index(g, 1), 0);  // PS=126 in both components: held, the spring grounds nothing
}

// Two components reduced with the default first SPOINT assemble (issue 14 item 4): the second's
// modal coordinates are renumbered to the next free block, the mapping says which is which, and
// the assembly is the one with distinct SPOINTs given at reduction (same eigenvalues).
TEST(ComponentAssembly, ComponentsReducedWithTheSameFirstSpointAreRenumbered) {
  PlateMesh p;
  ComponentSystem left = component_system(test::plate_deck(p, 0, p.nx / 2, p.nx / 2), 1);
  ComponentSystem right = component_system(test::plate_deck(p, p.nx / 2, p.nx, p.nx / 2), 1);
  rom::ReducedModel rl = reduce(left, 6), rr = reduce(right, 6), rr2 = reduce(right, 6, 910001);
  rom::AssembledModel am = rom::assemble_components(core::Model{}, {rl, rr});
  ASSERT_EQ(am.modal_coordinates.size(), 12u);
  EXPECT_EQ(am.renumbered, (std::vector<char>{0, 1}));
  for (int k = 0; k < 6; ++k) {
    const auto& l = am.modal_coordinates[size_t(k)];
    const auto& r = am.modal_coordinates[size_t(6 + k)];
    EXPECT_EQ(l.spoint, 900001 + k);
    EXPECT_EQ(l.component, 0u);
    EXPECT_EQ(r.spoint, 901001 + k);  // the next block above every id in use (900006)
    EXPECT_EQ(r.component, 1u);
    EXPECT_EQ(r.original, 900001 + k);
    EXPECT_GE(am.g.gset.index(r.spoint, 0), 0);
  }
  rom::AssembledModel distinct = rom::assemble_components(core::Model{}, {rl, rr2});
  EXPECT_EQ(distinct.renumbered, (std::vector<char>{0, 0}));
  core::ReducedSystem ra = core::apply_constraints(am.model, am.g, am.constraint_options);
  core::ReducedSystem rd = core::apply_constraints(distinct.model, distinct.g, distinct.constraint_options);
  core::Modes ma = dense_modes(ra.K, ra.M, 8), md = dense_modes(rd.K, rd.M, 8);
  ASSERT_EQ(ma.size(), 8);
  // the same matrices in another DOF order: eigenvalues to the dense solver's round-off
  for (long k = 0; k < 8; ++k) EXPECT_NEAR(ma.eigenvalues[k] / md.eigenvalues[k], 1.0, 1e-10) << "mode " << k + 1;

  // An SPOINT id that is a grid id of the FE part is renumbered too.
  core::Model fe = core::read_model_text(test::grid(900003, {5.0, 5.0, 0.0}), "fe.bdf");
  rom::AssembledModel af = rom::assemble_components(fe, {rl});
  EXPECT_EQ(af.renumbered, (std::vector<char>{1}));
  EXPECT_EQ(af.modal_coordinates.front().spoint, 901001);
}

}  // namespace
}  // namespace flexrom
