// Shell elements (shell_element.cpp) through the reader, assembly and solvers: the MacNeal–Harder
// membrane and bending patch tests on an irregular mesh (exact to round-off) for CQUAD4, CTRIA3,
// CQUAD8 and CTRIA6; rigid-body modes of a warped quad; drilling stiffness and K6ROT; reader
// errors. Benchmarks (Scordelis–Lo, pinched cylinder, plates' frequencies) are in
// shell_benchmarks_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "flexrom/core/analysis.h"
#include "flexrom/core/bdf_reader.h"
#include "flexrom/core/element_matrices.h"
#include "test_support.h"

using namespace flexrom;
using flexrom::test::real;
using Eigen::Vector3d;

namespace {

// MacNeal & Harder (1985), Fig. 2: a 0.24 × 0.12 rectangle with four interior grids, t = 0.001,
// E = 1e6, ν = 0.25.
const std::vector<std::pair<double, double>> kPatchXY = {{0, 0},       {0.24, 0},    {0.24, 0.12}, {0, 0.12},
                                                         {0.04, 0.02}, {0.18, 0.03}, {0.16, 0.08}, {0.08, 0.08}};
const std::vector<std::vector<int>> kPatchQuads = {
    {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 4, 8, 7}, {4, 1, 5, 8}, {5, 6, 7, 8}};

struct PatchMesh {
  std::map<int, Vector3d> x;      // grid positions
  std::vector<std::string> cards;  // element cards
  std::vector<int> boundary, interior;
};

using test::id;
using test::long_card;

// The patch with CQUAD4, CTRIA3 (each quad split along its 1-3 diagonal), CQUAD8 or CTRIA6
// (mid-side grids at the straight edges' mid-points, numbered from 101 on).
// irregular = false: a 3 × 2 mesh of equal parallelograms on the same 0.24 × 0.12 frame (skewed by
// 0.3 in x per unit y) instead of the irregular patch.
PatchMesh patch_mesh(const std::string& card, bool irregular = true) {
  PatchMesh p;
  std::vector<std::vector<int>> quads = kPatchQuads;
  if (irregular) {
    for (size_t i = 0; i < kPatchXY.size(); ++i) p.x[int(i) + 1] = Vector3d(kPatchXY[i].first, kPatchXY[i].second, 0);
  } else {
    quads.clear();
    for (int j = 0; j <= 2; ++j)
      for (int i = 0; i <= 3; ++i) p.x[1 + i + 4 * j] = Vector3d(0.08 * i + 0.3 * 0.06 * j, 0.06 * j, 0);
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 3; ++i) quads.push_back({1 + i + 4 * j, 2 + i + 4 * j, 6 + i + 4 * j, 5 + i + 4 * j});
  }
  std::set<int> corner_grids;
  for (const auto& [g, x] : p.x) corner_grids.insert(g);
  std::map<std::pair<int, int>, int> mids;
  auto mid = [&](int a, int b) {
    auto key = std::minmax(a, b);
    auto it = mids.find(key);
    if (it != mids.end()) return it->second;
    int g = 101 + static_cast<int>(mids.size());
    mids[key] = g;
    p.x[g] = 0.5 * (p.x[a] + p.x[b]);
    return g;
  };
  int eid = 1;
  for (const auto& q : quads) {
    if (card == "CQUAD4") {
      p.cards.push_back(test::card({"CQUAD4", id(eid++), "1", id(q[0]), id(q[1]), id(q[2]), id(q[3])}));
    } else if (card == "CQUAD8") {
      p.cards.push_back(long_card({"CQUAD8", id(eid++), "1", id(q[0]), id(q[1]), id(q[2]), id(q[3]),
                                   id(mid(q[0], q[1])), id(mid(q[1], q[2])), id(mid(q[2], q[3])),
                                   id(mid(q[3], q[0]))}));
    } else {
      for (auto t : {std::vector<int>{q[0], q[1], q[2]}, std::vector<int>{q[0], q[2], q[3]}}) {
        if (card == "CTRIA3") {
          p.cards.push_back(test::card({"CTRIA3", id(eid++), "1", id(t[0]), id(t[1]), id(t[2])}));
        } else {
          p.cards.push_back(long_card({"CTRIA6", id(eid++), "1", id(t[0]), id(t[1]), id(t[2]), id(mid(t[0], t[1])),
                                        id(mid(t[1], t[2])), id(mid(t[2], t[0]))}));
        }
      }
    }
  }
  // Boundary: the edges used by one element only (their end and mid-side grids).
  std::map<std::pair<int, int>, int> uses;
  for (const auto& q : quads)
    for (size_t k = 0; k < q.size(); ++k) uses[std::minmax(q[k], q[(k + 1) % q.size()])]++;
  std::set<int> boundary;
  for (const auto& [edge, count] : uses)
    if (count == 1) {
      boundary.insert(edge.first);
      boundary.insert(edge.second);
      if (auto it = mids.find(edge); it != mids.end()) boundary.insert(it->second);
    }
  for (const auto& [g, x] : p.x) (boundary.count(g) ? p.boundary : p.interior).push_back(g);
  return p;
}

using Field = std::function<std::array<double, 6>(const Vector3d&)>;

// Solves the patch with the exact field enforced on the boundary grids; returns the largest error
// of the interior grids' six DOFs relative to the largest value of the field there.
double patch_error(const std::string& card, const Field& exact, const std::string& fixed_everywhere,
                   bool irregular = true) {
  PatchMesh p = patch_mesh(card, irregular);
  std::string s = "MAT1,1,1.+6,,0.25\nPSHELL,1,1,0.001,1,,1\n";
  for (const auto& [g, x] : p.x) s += test::grid(g, x, 0, 0, fixed_everywhere);
  for (const auto& c : p.cards) s += c;
  for (int g : p.boundary) {
    auto u = exact(p.x[g]);
    for (int c = 1; c <= 6; ++c)
      if (fixed_everywhere.find(char('0' + c)) == std::string::npos)
        s += test::card({"SPC", "1", id(g), id(c), real(u[size_t(c - 1)])});
  }
  s += "FORCE,9,1,,0.,1.,0.,0.\n";
  test::StaticRun r = test::solve_static(s, 1, {9});
  EXPECT_TRUE(r.summary.ok) << r.summary.message;
  double err = 0, scale = 0;
  for (int g : p.interior) {
    auto u = exact(p.x[g]);
    for (int c = 1; c <= 6; ++c) {
      if (fixed_everywhere.find(char('0' + c)) != std::string::npos) continue;
      err = std::max(err, std::abs(r.u(g, c) - u[size_t(c - 1)]));
      scale = std::max(scale, std::abs(u[size_t(c - 1)]));
    }
  }
  return err / scale;
}

// Membrane: u = 1e-3 (x + y/2), v = 1e-3 (y + x/2) (constant strain, no rotation: θz = 0).
std::array<double, 6> membrane_field(const Vector3d& x) {
  return {1e-3 * (x.x() + x.y() / 2), 1e-3 * (x.y() + x.x() / 2), 0, 0, 0, 0};
}

// Bending: w = 1e-3 (1 + x + y + x² + xy + y²)/2, θx = ∂w/∂y, θy = −∂w/∂x (constant curvature,
// no transverse shear).
std::array<double, 6> bending_field(const Vector3d& x) {
  double X = x.x(), Y = x.y();
  double w = 1e-3 * (1 + X + Y + X * X + X * Y + Y * Y) / 2;
  double wx = 1e-3 * (1 + 2 * X + Y) / 2, wy = 1e-3 * (1 + X + 2 * Y) / 2;
  return {0, 0, w, wy, -wx, 0};
}

}  // namespace

// CQUAD8 (serendipity) cannot represent the quadratic w of the bending patch on elements that are
// not parallelograms (x² needs ξ²η² under a bilinear map): its bending patch is checked on
// parallelograms, and its error on the irregular patch is printed.
TEST(ShellPatch, MembraneAndBendingPatchTestsAreExact) {
  for (const std::string card : {"CQUAD4", "CTRIA3", "CQUAD8", "CTRIA6"}) {
    double em = patch_error(card, membrane_field, "345");
    double eb = patch_error(card, bending_field, "126", card != "CQUAD8");
    if (card == "CQUAD8")
      std::cout << "[patch] CQUAD8 bending on the irregular patch (not exact, serendipity): error "
                << patch_error(card, bending_field, "126") << "\n";
    std::cout << "[patch] " << card << ": membrane error " << em << ", bending error " << eb
              << " (reference: exact field, MacNeal-Harder 1985)\n";
    EXPECT_LT(em, 1e-9) << card << " membrane patch: interior error relative to the field " << em;
    EXPECT_LT(eb, 1e-9) << card << " bending patch: interior error relative to the field " << eb;
  }
}

// A warped quad (corners ±h off the mean plane) must have exactly six zero-energy modes, the
// rigid-body motions: the rigid links from the mean plane and the drilling stiffness give no
// spurious mechanism and no stiffness against rigid rotation.
TEST(ShellElement, WarpedQuadHasExactlySixRigidBodyModes) {
  std::string s = "MAT1,1,7.+10,,0.3,2700.\nPSHELL,1,1,0.01,1,,1\n";
  s += test::grid(1, {0, 0, 0.02}) + test::grid(2, {1.1, 0, -0.02}) + test::grid(3, {1.0, 0.9, 0.02}) +
       test::grid(4, {-0.1, 1.0, -0.02});
  s += "CQUAD4,1,1,1,2,3,4\n";
  auto model = core::read_model_text(s, "warped.bdf");
  auto em = core::shell_matrices(model, model.shells.at(1), core::MassOptions::from(model));
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(em.K);
  const auto& ev = es.eigenvalues();
  double top = ev.maxCoeff();
  int zero = 0;
  for (long i = 0; i < ev.size(); ++i) zero += std::abs(ev[i]) < 1e-9 * top;
  EXPECT_EQ(zero, 6) << "zero eigenvalues of a warped CQUAD4 (smallest non-zero " << ev[6] / top << " of the largest)";
  // The rigid-body motions themselves: translation and rotation about an arbitrary point.
  Eigen::VectorXd u(24);
  Vector3d omega(0.3, -0.2, 0.5), t(0.1, 0.2, -0.3), c(0.4, 0.1, 0.0);
  for (int a = 0; a < 4; ++a) {
    Vector3d x = model.grids.at(a + 1).x;
    u.segment<3>(6 * a) = t + omega.cross(x - c);
    u.segment<3>(6 * a + 3) = omega;
  }
  EXPECT_LT((em.K * u).norm(), 1e-9 * top * u.norm()) << "rigid-body motion strains the element";
  // Positive semidefinite and symmetric.
  EXPECT_GT(ev.minCoeff(), -1e-9 * top);
  EXPECT_LT((em.K - em.K.transpose()).norm(), 1e-12 * em.K.norm());
}

// Drilling: with K6ROT = 0 a flat plate's normal rotations have no stiffness (AUTOSPC removes
// them); the default (100) holds them with a small stiffness that does not change the bending.
TEST(ShellElement, DrillingStiffnessFollowsK6rot) {
  auto bulk = [](const std::string& param) {
    std::string s = param + "MAT1,1,7.+10,,0.3\nPSHELL,1,1,0.01,1,,1\n";
    for (int j = 0; j <= 2; ++j)
      for (int i = 0; i <= 4; ++i) s += test::grid(1 + i + 5 * j, {0.25 * i, 0.25 * j, 0});
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 4; ++i) {
        int a = 1 + i + 5 * j;
        s += test::card({"CQUAD4", id(1 + i + 4 * j), "1", id(a), id(a + 1), id(a + 6), id(a + 5)});
      }
    s += "SPC1,1,123456,1,6,11\nFORCE,2,5,,1.,0.,0.,1.\nFORCE,2,15,,1.,0.,0.,1.\n";
    return s;
  };
  test::StaticRun with = test::solve_static(bulk(""), 1, {2});
  test::StaticRun without = test::solve_static(bulk("PARAM,K6ROT,0.\n"), 1, {2});
  ASSERT_TRUE(with.summary.ok && without.summary.ok) << with.summary.message << without.summary.message;
  EXPECT_TRUE(with.rs.summary.autospc.empty()) << with.rs.summary.report();
  EXPECT_FALSE(without.rs.summary.autospc.empty()) << "K6ROT = 0: normal rotations are singular";
  double w1 = with.u(5, 3), w0 = without.u(5, 3);
  EXPECT_NEAR(w1, w0, 1e-9 * std::abs(w0)) << "drilling must not stiffen bending: " << w1 << " vs " << w0;
}

TEST(ShellReader, ErrorsNameTheElement) {
  std::string base = "MAT1,1,7.+10,,0.3\nPSHELL,1,1,0.01,1,,1\nGRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\n"
                     "GRID,3,,1.,1.,0.\nGRID,4,,0.,1.,0.\n";
  auto error_of = [](const std::string& s) { return test::message_of(s, "bad.bdf"); };
  EXPECT_NE(error_of(base + "CQUAD4,7,1,1,2,3,9\n").find("CQUAD4 7: GRID 9 is not defined"), std::string::npos)
      << error_of(base + "CQUAD4,7,1,1,2,3,9\n");
  EXPECT_NE(error_of(base + "CQUAD4,7,2,1,2,3,4\n").find("CQUAD4 7: property 2 is not defined"), std::string::npos);
  // Concave quad: G3 inside the triangle of the others.
  std::string crossed = error_of(base + "GRID,5,,0.2,0.2,0.\nCQUAD4,7,1,1,2,5,4\n");
  EXPECT_NE(crossed.find("CQUAD4 7"), std::string::npos) << crossed;
  EXPECT_NE(crossed.find("Jacobian"), std::string::npos) << crossed;
  EXPECT_NE(error_of(base + "PSHELL,2,1,0.01,-1\nCQUAD4,7,2,1,2,3,4\n").find("plane strain"), std::string::npos);
  EXPECT_NE(error_of(base + "PCOMP,3,,,,,,,SMEAR\n,1,0.1,0.\n").find("LAM"), std::string::npos);
}

// THETA/MCID and ZOFFS are read from their fields; corner thicknesses with TFLAG.
TEST(ShellReader, ReadsOrientationOffsetAndCornerThicknesses) {
  std::string s = "MAT1,1,7.+10,,0.3\nPSHELL,1,1,0.01,1,,1\nGRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\n"
                  "GRID,3,,1.,1.,0.\nGRID,4,,0.,1.,0.\nCORD2R,5,,0.,0.,0.,0.,0.,1.\n,0.,1.,0.\n"
                  "CQUAD4,1,1,1,2,3,4,30.,0.002\n,,1,0.5,0.5,1.,1.\nCTRIA3,2,1,1,2,3,5,-0.001\n,,,0.02,0.02,0.01\n";
  auto m = core::read_model_text(s, "orient.bdf");
  const auto& q = m.shells.at(1);
  EXPECT_EQ(q.theta, 30.0);
  EXPECT_EQ(q.mcid, -1);
  EXPECT_EQ(q.zoffs, 0.002);
  EXPECT_EQ(q.tflag, 1);
  ASSERT_EQ(q.corner_t.size(), 4u);
  EXPECT_EQ(*q.corner_t[0], 0.5);
  const auto& t = m.shells.at(2);
  EXPECT_EQ(t.mcid, 5);
  EXPECT_EQ(t.zoffs, -0.001);
  EXPECT_EQ(*t.corner_t[2], 0.01);
  // Material axis: MCID 5 has its x axis along basic y, 90° from the element's x (G1→G2).
  EXPECT_NEAR(core::shell_geometry(m, t).material_angle, std::acos(0.0), 1e-12);
  EXPECT_NEAR(core::shell_geometry(m, q).material_angle, 30.0 * std::acos(-1.0) / 180, 1e-12);
}

// Corner thicknesses: equal corners are the PSHELL of that thickness (TFLAG = 0 values, TFLAG = 1
// fractions of T); a cantilever strip (ν = 0) tapering linearly from t₀ to t₁ against
// w_tip = ∫₀ᴸ P (L − x)² / (E b t(x)³/12) dx.
TEST(ShellElement, CornerThicknesses) {
  std::string g = "GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nGRID,3,,1.1,0.9,0.\nGRID,4,,0.,1.,0.\n";
  auto K = [&](const std::string& s) {
    auto m = core::read_model_text("MAT1,1,7.+10,,0.3,2700.\n" + s + g, "t.bdf");
    return core::shell_matrices(m, m.shells.at(1), core::MassOptions::from(m));
  };
  auto ref = K("PSHELL,1,1,0.02,1,,1\nCQUAD4,1,1,1,2,3,4\n");
  auto values = K("PSHELL,1,1,0.01,1,,1\nCQUAD4,1,1,1,2,3,4\n,,0,0.02,0.02,0.02,0.02\n");
  auto fractions = K("PSHELL,1,1,0.01,1,,1\nCQUAD4,1,1,1,2,3,4\n,,1,2.,2.,2.,2.\n");
  EXPECT_LT((values.K - ref.K).norm(), 1e-12 * ref.K.norm()) << "TFLAG = 0";
  EXPECT_LT((fractions.K - ref.K).norm(), 1e-12 * ref.K.norm()) << "TFLAG = 1";
  EXPECT_LT((fractions.M - ref.M).norm(), 1e-12 * ref.M.norm()) << "mass with corner thicknesses";

  const double L = 1, b = 0.1, t0 = 0.02, t1 = 0.01, E = 7e10;
  const int n = 40;
  std::string s = "MAT1,1,7.+10,,0.\nPSHELL,1,1,0.015,1,,1\n";
  for (int i = 0; i <= n; ++i) {
    s += test::grid(1 + i, {L * i / n, 0, 0}, 0, 0, i == 0 ? "123456" : "");
    s += test::grid(101 + i, {L * i / n, b, 0}, 0, 0, i == 0 ? "123456" : "");
  }
  auto t_at = [&](int i) { return t0 + (t1 - t0) * i / n; };
  for (int i = 0; i < n; ++i)
    s += test::card({"CQUAD4", id(i + 1), "1", id(1 + i), id(2 + i), id(102 + i), id(101 + i)}) +
         ",,," + real(t_at(i)) + "," + real(t_at(i + 1)) + "," + real(t_at(i + 1)) + "," + real(t_at(i)) + "\n";
  s += test::force(1, 1 + n, 0.5, {0, 0, 1}) + test::force(1, 101 + n, 0.5, {0, 0, 1});
  test::StaticRun r = test::solve_static(s, std::nullopt, {1}, "taper.bdf");
  ASSERT_TRUE(r.summary.ok) << r.summary.message;
  double w = 0.5 * (r.u(1 + n, 3) + r.u(101 + n, 3)), w_ref = 0;
  const int m = 100000;
  for (int k = 0; k < m; ++k) {
    double x = (k + 0.5) * L / m, t = t0 + (t1 - t0) * x / L;
    w_ref += (L - x) * (L - x) / (E * b * t * t * t / 12) * L / m;
  }
  std::cout << "[corner thicknesses] tapered strip: flexrom " << w << ", reference " << w_ref << ", error "
            << 100 * (w - w_ref) / w_ref << "%\n";
  EXPECT_NEAR(w, w_ref, 0.01 * w_ref) << "tapered strip tip deflection";
}

// Total mass (ρt + NSM) × area × WTMASS of every shell type, lumped and coupled, by the
// translational rigid-body mass uᵀ M u.
TEST(ShellElement, TotalMassOfEveryShellType) {
  for (const std::string card : {"CQUAD4", "CTRIA3", "CQUAD8", "CTRIA6"}) {
    PatchMesh p = patch_mesh(card);
    std::string s = "MAT1,1,1.+6,,0.25,7.\nPSHELL,1,1,0.001,1,,1,,0.5\nPARAM,WTMASS,0.1\n";
    for (const auto& [g, x] : p.x) s += test::grid(g, x);
    for (const auto& c : p.cards) s += c;
    for (const std::string coup : {"", "PARAM,COUPMASS,1\n"}) {
      auto model = core::read_model_text(coup + s, "mass.bdf");
      auto g = core::assemble(model);
      Eigen::VectorXd uz = Eigen::VectorXd::Zero(g.gset.size());
      for (const auto& [gid, gr] : model.grids) uz[g.gset.index(gid, 3)] = 1;
      double m = uz.dot(g.M * uz), ref = 0.1 * (7 * 0.001 + 0.5) * 0.24 * 0.12;
      EXPECT_NEAR(m, ref, 1e-12 * ref) << card << (coup.empty() ? " lumped" : " coupled") << ": " << m << " vs " << ref;
      if (coup.empty()) {
        Eigen::MatrixXd dense(g.M);
        Eigen::MatrixXd diag = dense.diagonal().asDiagonal();
        EXPECT_LT((dense - diag).norm(), 1e-15) << card << " lumped is diagonal";
      }
    }
  }
}

// A free-free curved panel (flat facets, drilling DOFs) has six rigid-body modes well below the
// first elastic one (METHODS.md §1: |f| < 1e-4 f_first_elastic).
TEST(ShellElement, FreeFreeCurvedPanelHasSixRigidBodyModes) {
  const int n = 8;
  std::string s = "PARAM,COUPMASS,1\nMAT1,1,7.+10,,0.3,2700.\nPSHELL,1,1,0.002,1,,1\n";
  auto gid = [&](int i, int j) { return 1 + i + (n + 1) * j; };
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      double phi = 0.8 * j / n;
      s += test::grid(gid(i, j), {1.0 * i / n, std::sin(phi), std::cos(phi)});
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      s += test::card({"CQUAD4", id(1 + i + n * j), "1", id(gid(i, j)), id(gid(i + 1, j)), id(gid(i + 1, j + 1)),
                       id(gid(i, j + 1))});
  auto model = core::read_model_text(s, "panel.bdf");
  core::ModalAnalysisOptions opt;
  opt.n_modes = 8;
  auto a = core::run_modes(model, opt);
  ASSERT_TRUE(a.summary.converged) << a.summary.message;
  EXPECT_TRUE(a.reduced.summary.autospc.empty()) << "no singular DOF: " << a.reduced.summary.report();
  double f7 = a.modes.frequencies_hz[6];
  for (int k = 0; k < 6; ++k)
    EXPECT_LT(std::abs(a.modes.frequencies_hz[k]), 1e-4 * f7)
        << "rigid-body mode " << k + 1 << ": " << a.modes.frequencies_hz[k] << " Hz, first elastic " << f7 << " Hz";
}

// Skin and stringer, as in a GFEM: a cantilever skin strip (ν = 0) with a CBAR along its centre
// line, offset below the skin by WA = WB = (0, 0, −e). Reference: beam theory on the combined
// section, EI about its neutral axis (parallel-axis theorem), δ = PL³/(3EI). Shear lag in the
// skin makes the shell model more flexible by about (b/L)²: 1.6% at L = 10 b, 0.4% at L = 20 b
// (it vanishes when the skin's G is made large), so the strip is 20 widths long.
TEST(ShellElement, SkinWithOffsetStringerAgainstBeamTheory) {
  const double L = 2, b = 0.1, t = 0.002, w = 0.01, h = 0.02, E = 7e10, e = t / 2 + h / 2;
  const double As = b * t, Ab = w * h, zna = -Ab * e / (As + Ab);
  const double I = b * t * t * t / 12 + As * zna * zna + w * h * h * h / 12 + Ab * (-e - zna) * (-e - zna);
  const double ref = L * L * L / (3 * E * I);
  const int n = 40;
  std::string s = "MAT1,1,7.+10,,0.\nPSHELL,1,1," + real(t) + ",1,,1\n";
  s += test::card({"PBAR", "2", "1", real(Ab), real(h * w * w * w / 12), real(w * h * h * h / 12), "1.-9"});
  auto gid = [&](int i, int j) { return 1 + i + (n + 1) * j; };
  for (int j = 0; j <= 2; ++j)
    for (int i = 0; i <= n; ++i) s += test::grid(gid(i, j), {L * i / n, b * j / 2, 0}, 0, 0, i == 0 ? "123456" : "");
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < n; ++i)
      s += test::card({"CQUAD4", id(1 + i + n * j), "1", id(gid(i, j)), id(gid(i + 1, j)), id(gid(i + 1, j + 1)),
                       id(gid(i, j + 1))});
  for (int i = 0; i < n; ++i)
    s += test::card({"CBAR", id(1001 + i), "2", id(gid(i, 1)), id(gid(i + 1, 1)), "0.", "1.", "0."}) + ",,," +
         real(0) + "," + real(0) + "," + real(-e) + "," + real(0) + "," + real(0) + "," + real(-e) + "\n";
  for (int j = 0; j <= 2; ++j) s += test::force(1, gid(n, j), 1.0 / 3, {0, 0, 1});
  test::StaticRun r = test::solve_static(s, std::nullopt, {1}, "stiffened.bdf");
  ASSERT_TRUE(r.summary.ok) << r.summary.message;
  double d = (r.u(gid(n, 0), 3) + r.u(gid(n, 1), 3) + r.u(gid(n, 2), 3)) / 3;
  std::cout << "[skin + offset stringer] tip deflection: flexrom " << d << ", beam theory " << ref << ", error "
            << 100 * (d - ref) / ref << "%\n";
  EXPECT_NEAR(d, ref, 0.01 * ref) << "flexrom " << d << ", beam theory " << ref;
}

// Grids with a displacement system (CD) other than basic: the same cantilever plate, loaded in
// basic, deflects the same once its CD results are turned back to basic.
TEST(ShellElement, DisplacementSystemsOfTheGrids) {
  auto run = [](int cd) {
    std::string s = "MAT1,1,7.+10,,0.3\nPSHELL,1,1,0.01,1,,1\nCORD2R,5,,0.,0.,0.,0.3,0.2,1.\n,1.,0.5,0.1\n";
    for (int j = 0; j <= 2; ++j)
      for (int i = 0; i <= 4; ++i) s += test::grid(1 + i + 5 * j, {0.25 * i, 0.25 * j, 0.02 * i * j}, 0, cd);
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 4; ++i) {
        int a = 1 + i + 5 * j;
        s += test::card({"CQUAD4", id(1 + i + 4 * j), "1", id(a), id(a + 1), id(a + 6), id(a + 5)});
      }
    s += "SPC1,1,123456,1,6,11\nFORCE,2,5,,1.,0.3,-0.2,1.\nMOMENT,2,15,,0.1,1.,0.,0.\n";
    return test::solve_static(s, 1, {2});
  };
  test::StaticRun basic = run(0), turned = run(5);
  ASSERT_TRUE(basic.summary.ok && turned.summary.ok);
  const auto& cs = turned.model.coords.at(5);
  for (int g : {5, 10, 15, 8}) {
    Vector3d u = cs.axes * turned.translation(g), r = cs.axes * turned.rotation(g);
    EXPECT_LT((u - basic.translation(g)).norm(), 1e-9 * basic.translation(g).norm()) << "grid " << g;
    EXPECT_LT((r - basic.rotation(g)).norm(), 1e-9 * basic.rotation(g).norm()) << "grid " << g;
  }
}
