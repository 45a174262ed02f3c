// ReducedModel HDF5 and DMIG round trips, and the assembly of reduced components.
#include <gtest/gtest.h>

#include <hdf5.h>

#include <map>

#include "flexrom/core/bdf_deck.h"
#include "flexrom/core/bdf_fields.h"
#include "flexrom/core/hdf5_io.h"
#include "flexrom/core/static_solver.h"
#include "flexrom/rom/component_assembly.h"
#include "flexrom/rom/craig_bampton.h"
#include "flexrom/rom/reduced_model.h"
#include "rom/cb_models.h"

namespace flexrom {
namespace {

using test::component_system;
using test::ComponentSystem;

rom::ReducedModel reduce(const ComponentSystem& c, const std::vector<int>& boundary, int n,
                         const std::vector<int>& resvec = {}, const std::vector<int>& outputs = {}, int first = 900001) {
  rom::CraigBamptonOptions o;
  o.boundary = rom::grid_dofs(c.a, c.g, boundary);
  o.n_modes = n;
  o.resvec = rom::loadable_dofs(c.a, c.g, resvec);
  o.output_grids = outputs;
  o.first_spoint = first;
  rom::CraigBamptonSummary s;
  rom::ReducedModel r = rom::craig_bampton(c.component(), o, s);
  EXPECT_TRUE(s.ok) << s.message;
  return r;
}

TEST(ReducedModelIo, Hdf5RoundTripKeepsEverything) {
  test::TempDir dir;
  ComponentSystem c = component_system(test::beam_component(16), std::nullopt);
  rom::ReducedModel r = reduce(c, {1, 17}, 5, {9}, {4, 9});
  r.provenance["created"] = "2026-12-12T00:00:00Z";
  std::string path = (dir.path() / "r.h5").string();
  rom::write_reduced_model(r, path);
  ASSERT_TRUE(rom::is_reduced_model_file(path));
  rom::ReducedModel b = rom::read_reduced_model(path);
  EXPECT_EQ(b.K, r.K);
  EXPECT_EQ(b.M, r.M);
  EXPECT_EQ(b.recovery, r.recovery);
  EXPECT_EQ(b.orthogonal_basis, r.orthogonal_basis);
  EXPECT_EQ(b.fixed_interface_hz, r.fixed_interface_hz);
  EXPECT_EQ(b.residual_hz, r.residual_hz);
  EXPECT_EQ(b.orthogonal_hz, r.orthogonal_hz);
  ASSERT_EQ(b.coordinates.size(), r.coordinates.size());
  for (size_t k = 0; k < r.coordinates.size(); ++k) {
    EXPECT_EQ(b.coordinates[k].kind, r.coordinates[k].kind);
    EXPECT_EQ(b.coordinates[k].dof, r.coordinates[k].dof);
  }
  EXPECT_EQ(b.output_dofs, r.output_dofs);
  ASSERT_EQ(b.grids.size(), r.grids.size());
  for (const auto& [id, g] : r.grids) {
    EXPECT_EQ(b.grids.at(id).x, g.x);
    EXPECT_EQ(b.grids.at(id).cd, g.cd);
  }
  EXPECT_EQ(b.provenance.at("created"), "2026-12-12T00:00:00Z");
  EXPECT_EQ(b.provenance.at("source"), "component.bdf");
}

TEST(ReducedModelIo, AnHdf5FileThatIsNotAReducedModelIsAnInputError) {
  test::TempDir dir;
  std::string path = (dir.path() / "other.h5").string();
  {
    core::H5Writer h5(path);
    h5.write("/x", Eigen::VectorXd(Eigen::VectorXd::Ones(3)));
    h5.commit();
  }
  EXPECT_FALSE(rom::is_reduced_model_file(path));
  try {
    rom::read_reduced_model(path);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(ReducedModelIo, DmigPunchReadsBackThroughTheDeckLexer) {
  // The punch is read by flexrom's own Nastran lexer (large-field cards, implicit continuations)
  // and the matrices rebuilt from the upper triangles.
  test::TempDir dir;
  ComponentSystem c = component_system(test::beam_component(10), std::nullopt);
  rom::ReducedModel r = reduce(c, {1, 11}, 4, {6});
  std::string path = (dir.path() / "r.pch").string();
  rom::write_dmig(r, path);
  core::Deck deck = core::read_deck(path);
  std::map<rom::DofRef, long> index;
  for (long k = 0; k < r.size(); ++k) index[r.coordinates[size_t(k)].dof] = k;
  std::map<std::string, Eigen::MatrixXd> mats;
  long spoints = 0;
  for (const auto& card : deck.cards) {
    if (card.name == "SPOINT") ++spoints;
    if (card.name != "DMIG") continue;
    const std::string& name = card.field(1);
    if (card.field(2) == "0") {  // header: IFO = 6 (symmetric), TIN = 2 (real, double)
      EXPECT_EQ(card.field(3), "6");
      EXPECT_EQ(card.field(4), "2");
      mats[name] = Eigen::MatrixXd::Zero(r.size(), r.size());
      continue;
    }
    long j = index.at({std::stoi(card.field(2)), std::stoi(card.field(3))});
    for (size_t f = 5; f + 2 < card.fields.size() + 1 && !card.blank(f); f += 4) {
      long i = index.at({std::stoi(card.field(f)), std::stoi(card.field(f + 1))});
      double v = core::parse_nastran_real(card.field(f + 2)).value();
      mats[name](i, j) = mats[name](j, i) = v;
    }
  }
  EXPECT_EQ(spoints, r.count(rom::ReducedModel::Kind::Modal) + r.count(rom::ReducedModel::Kind::Residual));
  ASSERT_TRUE(mats.count("KAAX") && mats.count("MAAX"));
  EXPECT_LT((mats["KAAX"] - r.K).cwiseAbs().maxCoeff(), 1e-9 * r.K.cwiseAbs().maxCoeff());
  EXPECT_LT((mats["MAAX"] - r.M).cwiseAbs().maxCoeff(), 1e-9 * r.M.cwiseAbs().maxCoeff());
}

// Two halves of a clamped beam (grid 1 clamped in the left half), reduced to their shared grid
// 11 (and the tip 21), assembled: the static response to boundary loads is the whole beam's,
// exactly (constraint modes are the static condensation of each half).
std::string half(int first, int last, bool clamp) {
  std::string s = "PARAM,COUPMASS,1\nMAT1,1,7.0E10,,0.33,2700.\nPBEAM,1,1,1.2E-3,8.0E-7,3.0E-7,0.,5.0E-7\n";
  for (int i = first; i <= last; ++i) s += test::grid(i, {0.1 * (i - 1), 0.003 * (i - 1), 0.0});
  for (int e = first; e < last; ++e)
    s += test::card({"CBEAM", std::to_string(e), "1", std::to_string(e), std::to_string(e + 1), "0.", "1.", "1."});
  if (clamp) s += "SPC1,1,123456,1\n";
  return s;
}

TEST(ComponentAssembly, SplitBeamStaticResponseToBoundaryLoadsIsExact) {
  ComponentSystem whole = component_system(half(1, 21, true), 1);
  ComponentSystem left = component_system(half(1, 11, true), 1);
  ComponentSystem right = component_system(half(11, 21, false), std::nullopt);
  rom::ReducedModel rl = reduce(left, {11}, 3, {}, {}, 900001);
  rom::ReducedModel rr = reduce(right, {11, 21}, 3, {}, {}, 910001);
  rom::AssembledModel am = rom::assemble_components(core::Model{}, {rl, rr});
  core::ReducedSystem rs = core::apply_constraints(am.model, am.g, am.constraint_options);
  EXPECT_EQ(rs.aset.size(), 12 + 6);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(am.g.gset.size()), fw = Eigen::VectorXd::Zero(whole.g.gset.size());
  Eigen::Vector3d load(300, -200, 500);
  for (int k = 0; k < 3; ++k) {
    f[am.g.gset.index(21, k + 1)] = load[k];
    fw[whole.g.gset.index(21, k + 1)] = load[k];
    f[am.g.gset.index(11, k + 4)] = 0.5 * load[k];  // a moment at the joint
    fw[whole.g.gset.index(11, k + 4)] = 0.5 * load[k];
  }
  Eigen::MatrixXd U, Uw;
  ASSERT_TRUE(core::solve_static(am.g, rs, f, U).ok);
  ASSERT_TRUE(core::solve_static(whole.g, whole.a, fw, Uw).ok);
  for (int grid : {11, 21})
    for (int k = 1; k <= 6; ++k) {
      double a = U(am.g.gset.index(grid, k), 0), b = Uw(whole.g.gset.index(grid, k), 0);
      EXPECT_NEAR(a, b, 1e-9 * Uw.cwiseAbs().maxCoeff()) << "GRID " << grid << " component " << k;
    }
  // Interface forces: at the joint (grid 11) the two halves' forces balance the moment applied
  // there; at the tip (grid 21, the right half only) they equal the applied force.
  std::vector<Eigen::VectorXd> Fb;
  for (size_t c = 0; c < 2; ++c) {
    const rom::ReducedModel& r = c == 0 ? rl : rr;
    Eigen::VectorXd q(r.size());
    for (long k = 0; k < r.size(); ++k) q[k] = U(am.coordinate_index[c][size_t(k)], 0);
    Fb.push_back(r.interface_forces(q));
  }
  Eigen::VectorXd joint = Fb[0].head(6) + Fb[1].head(6), tip = Fb[1].tail(6);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(joint[k], 0.0, 1e-8 * load.norm());
    EXPECT_NEAR(joint[k + 3], 0.5 * load[k], 1e-8 * load.norm());
    EXPECT_NEAR(tip[k], load[k], 1e-8 * load.norm());
  }
}

TEST(ComponentAssembly, AMismatchedSharedGridIsAnInputError) {
  ComponentSystem left = component_system(half(1, 11, true), 1);
  rom::ReducedModel rl = reduce(left, {11}, 2, {}, {}, 900001);
  core::Model fe = core::read_model_text(test::grid(11, {5.0, 0.0, 0.0}), "fe.bdf");  // grid 11 is at x = 1.0
  EXPECT_THROW(rom::assemble_components(fe, {rl}), InputError);
  rom::ReducedModel moved = rl;
  moved.grids.at(11).x.x() += 0.5;
  try {
    rom::assemble_components(core::Model{}, {rl, moved}, {"a.h5", "b.h5"});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    std::string m = e.what();
    EXPECT_NE(m.find("a.h5"), std::string::npos) << m;
    EXPECT_NE(m.find("b.h5"), std::string::npos) << m;
  }
}

// What the reduction did with each component of its boundary and output grids is written and
// read back; a file without /grids/dof_status (written before it existed) gets it inferred from
// its coordinates and recovery rows, the same for every boundary and output grid.
TEST(ReducedModelIo, DofStatusRoundTripsAndIsInferredForOlderFiles) {
  test::TempDir dir;
  // grid 1 clamped (held), boundary grids 6 (123 only: 456 condensed) and 11 (all six)
  ComponentSystem c = component_system(test::beam_component(10), 1);
  rom::CraigBamptonOptions o;
  o.boundary = {{6, 1}, {6, 2}, {6, 3}};
  for (int k = 1; k <= 6; ++k) o.boundary.push_back({11, k});
  o.n_modes = 3;
  o.output_grids = {1, 6, 11};
  rom::CraigBamptonSummary s;
  rom::ReducedModel r = rom::craig_bampton(c.component(), o, s);
  ASSERT_TRUE(s.ok) << s.message;
  using S = rom::ReducedModel::DofStatus;
  EXPECT_EQ(r.grids.at(1).status, (std::array<S, 6>{S::Held, S::Held, S::Held, S::Held, S::Held, S::Held}));
  EXPECT_EQ(r.grids.at(6).status,
            (std::array<S, 6>{S::Boundary, S::Boundary, S::Boundary, S::Condensed, S::Condensed, S::Condensed}));
  EXPECT_EQ(r.grids.at(11).status[5], S::Boundary);
  std::string path = (dir.path() / "r.h5").string();
  rom::write_reduced_model(r, path);
  rom::ReducedModel b = rom::read_reduced_model(path);
  for (const auto& [id, g] : r.grids) EXPECT_EQ(b.grids.at(id).status, g.status) << "GRID " << id;
  // the same file without the dataset, as written before it existed
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  ASSERT_GE(H5Ldelete(f, "/grids/dof_status", H5P_DEFAULT), 0);
  H5Fclose(f);
  core::H5Reader check(path);
  ASSERT_FALSE(check.exists("/grids/dof_status"));
  rom::ReducedModel old = rom::read_reduced_model(path);
  // every grid is recorded; an older file knows the boundary and output grids (recovery rows)
  EXPECT_EQ(r.grids.size(), 11u);
  for (int id : {1, 6, 11}) EXPECT_EQ(old.grids.at(id).status, r.grids.at(id).status) << "GRID " << id;
  EXPECT_EQ(r.grids.at(3).status[0], S::Condensed);
}

}  // namespace
}  // namespace flexrom
