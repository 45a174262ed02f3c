// RBE2 / RBE3 by constraint transformation (constraints.cpp) and the scalar spring / CBUSH
// elements (point_elements.cpp). Oracles: statics (load path through a rigid link, equilibrium
// of reaction forces), rigid-body kinematics, the least-squares fit of an RBE3 written out by
// hand for a rectangle, and F/k for springs.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "flexrom/core/bdf_reader.h"
#include "flexrom/core/element_matrices.h"
#include "test_support.h"

using namespace flexrom;
using flexrom::test::real;

namespace {

// Cantilever along x (5 grids, 4 CBARs), clamped at grid 1 by SPC set 1; tip grid 5 at x = 2.
std::string cantilever() {
  std::string s;
  for (int i = 0; i <= 4; ++i) s += test::grid(i + 1, Eigen::Vector3d(0.5 * i, 0, 0));
  s += "MAT1,1,7.E10,,.3,2700.\n";
  s += "PBAR,1,1,1.E-3,2.E-6,1.E-6,3.E-6\n";
  for (int i = 1; i <= 4; ++i)
    s += test::card({"CBAR", std::to_string(i), "1", std::to_string(i), std::to_string(i + 1), "0.", "1.", "0."});
  s += "SPC1,1,123456,1\n";
  return s;
}

}  // namespace

TEST(Rbe2, ForceAtDependentPointEqualsForcePlusTransferredMomentAtIndependentGrid) {
  const Eigen::Vector3d tip(2, 0, 0), d(0.3, 0.4, -0.2);
  const Eigen::Vector3d F(100, -200, 300), Mo(-50, 20, 10);
  std::string s = cantilever() + test::grid(100, tip + d) + "RBE2,1,5,123456,100\n";
  // Load set 1: F and Mo at the dependent grid 100. Load set 2: the same resultant at grid 5.
  s += test::force(1, 100, 1.0, F) + test::force(1, 100, 1.0, Mo, 0, true);
  s += test::force(2, 5, 1.0, F) + test::force(2, 5, 1.0, Mo + d.cross(F), 0, true);
  auto r = test::solve_static(s, 1, {1, 2});
  ASSERT_TRUE(r.summary.ok) << r.summary.message;
  EXPECT_EQ(r.rs.summary.n_dependent, 6) << "RBE2 CM=123456 makes the 6 DOFs of grid 100 dependent";
  double scale = r.U.col(1).cwiseAbs().maxCoeff();
  ASSERT_GT(scale, 0);
  for (int g = 2; g <= 5; ++g)
    for (int c = 1; c <= 6; ++c)
      EXPECT_NEAR(r.u(g, c, 0), r.u(g, c, 1), 1e-12 * scale)
          << "GRID " << g << " component " << c << ": load at the dependent point " << r.u(g, c, 0)
          << ", equivalent load at GN " << r.u(g, c, 1);
  // The dependent grid follows the rigid motion of grid 5: u_100 = u_5 + θ_5 × d, θ_100 = θ_5.
  Eigen::Vector3d u5 = r.translation(5, 0), t5 = r.rotation(5, 0);
  Eigen::Vector3d u100 = r.translation(100, 0), t100 = r.rotation(100, 0);
  Eigen::Vector3d rigid = u5 + t5.cross(d);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(u100[c], rigid[c], 1e-12 * scale) << "u_100[" << c << "] = " << u100[c] << ", u_5 + θ_5 × d = " << rigid[c];
    EXPECT_NEAR(t100[c], t5[c], 1e-12 * scale) << "θ_100[" << c << "] = " << t100[c] << ", θ_5 = " << t5[c];
  }
}

TEST(Rbe2, TranslationsOnlyLeaveRotationsIndependent) {
  // CM = 123: grid 100 follows grid 5's translation field but keeps its own rotations; with
  // nothing attached to them they are singular and AUTOSPC removes them.
  const Eigen::Vector3d d(0.0, 0.5, 0.0);
  std::string s = cantilever() + test::grid(100, Eigen::Vector3d(2, 0, 0) + d) + "RBE2,1,5,123,100\n" +
                  test::force(1, 100, 1.0, Eigen::Vector3d(0, 0, 250));
  auto r = test::solve_static(s, 1, {1});
  ASSERT_TRUE(r.summary.ok) << r.summary.message;
  EXPECT_EQ(r.rs.summary.n_dependent, 3);
  EXPECT_EQ(r.rs.summary.autospc.size(), 3u) << r.rs.summary.report();
  Eigen::Vector3d rigid = r.translation(5) + r.rotation(5).cross(d);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(r.translation(100)[c], rigid[c], 1e-12 * rigid.norm())
        << "component " << c + 1 << ": " << r.translation(100)[c] << " vs " << rigid[c];
  // Fz at y offset 0.5 twists the tip: θx = Fz·0.5·L/(GJ).
  double G = 7e10 / 2.6, theta = 250 * 0.5 * 2.0 / (G * 3e-6);
  EXPECT_NEAR(r.rotation(5)[0], theta, 1e-9 * theta) << "tip twist " << r.rotation(5)[0] << ", T L/(G J) = " << theta;
}

namespace {

// Four corner grids 1-4 of a rectangle (half sides a, b) around the reference grid 5 at c, one
// RBE3 (REFC 123456, equal weights, corners C = 123); CELAS2 springs k to ground at every corner.
struct Rbe3Setup {
  Eigen::Vector3d c{1.0, 2.0, 3.0};
  double a = 0.6, b = 0.4, k = 2.5e6;
  Eigen::Vector3d corner(int i) const {  // i = 0..3
    static const double sx[4] = {1, -1, -1, 1}, sy[4] = {1, 1, -1, -1};
    return {sx[i] * a, sy[i] * b, 0.0};
  }
  std::string bulk(const std::string& weight = "1.0") const {
    std::string s;
    for (int i = 0; i < 4; ++i) s += test::grid(i + 1, c + corner(i), 0, 0, "456");
    s += test::grid(5, c);
    s += test::card({"RBE3", "10", "", "5", "123456", weight, "123", "1", "2", "+R"});
    s += test::card({"+R", "3", "4"});
    int eid = 100;
    for (int i = 1; i <= 4; ++i)
      for (int comp = 1; comp <= 3; ++comp)
        s += test::card({"CELAS2", std::to_string(eid++), real(k), std::to_string(i), std::to_string(comp)});
    return s;
  }
};

}  // namespace

TEST(Rbe3, ReferenceMotionIsTheLeastSquaresFitOfCornerTranslations) {
  Rbe3Setup su;
  auto m = core::read_model_text(su.bulk(), "rbe3.bdf");
  auto g = core::assemble(m);
  auto rs = core::apply_constraints(m, g, core::ConstraintOptions{});
  ASSERT_EQ(rs.aset.size(), 12) << "the a-set is the 12 corner translations";
  EXPECT_EQ(rs.summary.n_dependent, 6);
  // Arbitrary (non-rigid) corner translations.
  const double U[4][3] = {{1.0, -0.5, 0.25}, {0.3, 0.8, -1.1}, {-0.7, 0.2, 0.4}, {0.5, -0.1, 0.9}};
  Eigen::VectorXd ua = Eigen::VectorXd::Zero(rs.aset.size());
  for (int i = 0; i < 4; ++i)
    for (int comp = 1; comp <= 3; ++comp) ua[rs.aset.index(i + 1, comp)] = U[i][comp - 1];
  Eigen::VectorXd ug = rs.expand(ua);
  auto at = [&](int grid, int comp) { return ug[g.gset.index(grid, comp)]; };
  // Hand calculation (corners centred on the reference: Σx = Σy = Σxy = 0): translation is the
  // average; θx = Σ y uz / Σ y², θy = −Σ x uz / Σ x², θz = Σ (x uy − y ux) / Σ (x² + y²).
  Eigen::Vector3d avg(0, 0, 0);
  double sxz = 0, syz = 0, sz = 0, sx2 = 0, sy2 = 0;
  for (int i = 0; i < 4; ++i) {
    Eigen::Vector3d r = su.corner(i), u(U[i][0], U[i][1], U[i][2]);
    avg += u / 4;
    syz += r.y() * u.z();
    sxz += r.x() * u.z();
    sz += r.x() * u.y() - r.y() * u.x();
    sx2 += r.x() * r.x();
    sy2 += r.y() * r.y();
  }
  Eigen::Vector3d theta(syz / sy2, -sxz / sx2, sz / (sx2 + sy2));
  for (int comp = 0; comp < 3; ++comp) {
    EXPECT_NEAR(at(5, comp + 1), avg[comp], 1e-14) << "reference translation " << comp + 1 << ": " << at(5, comp + 1)
                                                   << ", average of corners " << avg[comp];
    EXPECT_NEAR(at(5, comp + 4), theta[comp], 1e-13) << "reference rotation " << comp + 4 << ": " << at(5, comp + 4)
                                                     << ", least-squares fit " << theta[comp];
  }
}

TEST(Rbe3, RigidCornerMotionIsReproducedExactly) {
  Rbe3Setup su;
  su.a = 0.9;  // any rectangle
  auto m = core::read_model_text(su.bulk("2.5"), "rbe3.bdf");
  auto g = core::assemble(m);
  auto rs = core::apply_constraints(m, g, core::ConstraintOptions{});
  const Eigen::Vector3d t(0.2, -0.3, 0.7), th(0.05, -0.02, 0.03);
  Eigen::VectorXd ua = Eigen::VectorXd::Zero(rs.aset.size());
  for (int i = 0; i < 4; ++i) {
    Eigen::Vector3d u = t + th.cross(su.corner(i));
    for (int comp = 1; comp <= 3; ++comp) ua[rs.aset.index(i + 1, comp)] = u[comp - 1];
  }
  Eigen::VectorXd ug = rs.expand(ua);
  for (int comp = 0; comp < 3; ++comp) {
    EXPECT_NEAR(ug[g.gset.index(5, comp + 1)], t[comp], 1e-14) << "translation " << comp + 1;
    EXPECT_NEAR(ug[g.gset.index(5, comp + 4)], th[comp], 1e-14) << "rotation " << comp + 4;
  }
}

TEST(Rbe3, ForceAtReferenceIsSharedEquallyAndBalanced) {
  Rbe3Setup su;
  const Eigen::Vector3d F(1200, -800, 400);
  std::string s = su.bulk() + test::force(1, 5, 1.0, F);
  auto r = test::solve_static(s, std::nullopt, {1});
  ASSERT_TRUE(r.summary.ok) << r.summary.message;
  Eigen::Vector3d sum(0, 0, 0);
  for (int i = 1; i <= 4; ++i) {
    Eigen::Vector3d f = su.k * r.translation(i);  // spring force k·u
    sum += f;
    for (int comp = 0; comp < 3; ++comp)
      EXPECT_NEAR(f[comp], F[comp] / 4, 1e-10 * F.norm())
          << "corner " << i << " spring force " << comp + 1 << ": k·u = " << f[comp] << ", F/4 = " << F[comp] / 4;
  }
  for (int comp = 0; comp < 3; ++comp)
    EXPECT_NEAR(sum[comp], F[comp], 1e-10 * F.norm()) << "Σ spring forces " << sum[comp] << " vs applied " << F[comp];
}

TEST(Rbe3, MomentAtReferenceIsCarriedByForceCouples) {
  Rbe3Setup su;
  const Eigen::Vector3d F(300, 0, -500), Mo(150, -90, 240);
  std::string s = su.bulk() + test::force(1, 5, 1.0, F) + test::force(1, 5, 1.0, Mo, 0, true);
  auto r = test::solve_static(s, std::nullopt, {1});
  ASSERT_TRUE(r.summary.ok) << r.summary.message;
  Eigen::Vector3d sum(0, 0, 0), moment(0, 0, 0);
  for (int i = 1; i <= 4; ++i) {
    Eigen::Vector3d f = su.k * r.translation(i);
    sum += f;
    moment += su.corner(i - 1).cross(f);
  }
  double tol = 1e-10 * (F.norm() + Mo.norm());
  for (int comp = 0; comp < 3; ++comp) {
    EXPECT_NEAR(sum[comp], F[comp], tol) << "Σ f[" << comp << "] = " << sum[comp] << ", applied " << F[comp];
    EXPECT_NEAR(moment[comp], Mo[comp], tol) << "Σ r × f [" << comp << "] = " << moment[comp] << ", applied " << Mo[comp];
  }
  // Corner 1 (a, b): fz = F_z/4 + Mx b/(4b²) − My a/(4a²); fx = F_x/4 − Mz b/(4(a²+b²)).
  Eigen::Vector3d f1 = su.k * r.translation(1);
  double a = su.a, b = su.b;
  double fz = F.z() / 4 + Mo.x() / (4 * b) - Mo.y() / (4 * a);
  double fx = F.x() / 4 - Mo.z() * b / (4 * (a * a + b * b));
  EXPECT_NEAR(f1.z(), fz, tol) << "corner 1 fz " << f1.z() << " vs hand " << fz;
  EXPECT_NEAR(f1.x(), fx, tol) << "corner 1 fx " << f1.x() << " vs hand " << fx;
}

TEST(Springs, Celas1WithPelasBetweenTwoGrids) {
  const double k = 3.7e5, F = 125.0;
  std::string s = test::grid(1, {0, 0, 0}, 0, 0, "123456") + test::grid(2, {0.5, 0, 0}, 0, 0, "13456") +
                  "PELAS,7," + real(k) + "\nCELAS1,1,7,1,2,2,2\n" + test::force(1, 2, F, {0, 1, 0});
  auto r = test::solve_static(s, std::nullopt, {1});
  ASSERT_TRUE(r.summary.ok) << r.summary.message;
  EXPECT_NEAR(r.u(2, 2), F / k, 1e-12 * F / k) << "u = " << r.u(2, 2) << ", F/k = " << F / k;
}

TEST(Springs, PelasWithTwoPropertiesOnOneCard) {
  // PELAS PID1 K1 GE1 S1 PID2 K2 GE2 S2: two springs in parallel on grid 2 component 3.
  const double k1 = 1.5e4, k2 = 4.5e4, F = 30.0;
  std::string s = test::grid(1, {0, 0, 0}, 0, 0, "123456") + test::grid(2, {1, 0, 0}, 0, 0, "12456") +
                  "PELAS,7," + real(k1) + ",,,8," + real(k2) + "\nCELAS1,1,7,1,3,2,3\nCELAS1,2,8,2,3\n" +
                  test::force(1, 2, F, {0, 0, 1});
  auto r = test::solve_static(s, std::nullopt, {1});
  ASSERT_TRUE(r.summary.ok) << r.summary.message;
  EXPECT_NEAR(r.u(2, 3), F / (k1 + k2), 1e-12 * F / k1) << "u = " << r.u(2, 3) << ", F/(k1 + k2) = " << F / (k1 + k2);
}

TEST(Springs, Celas2GroundedAndInSeries) {
  // Two springs in series from ground: u2 = F/k1, u3 = F/k1 + F/k2.
  const double k1 = 2e4, k2 = 5e4, F = 10.0;
  std::string s = test::grid(2, {0, 0, 0}, 0, 0, "23456") + test::grid(3, {1, 0, 0}, 0, 0, "23456") +
                  "CELAS2,1," + real(k1) + ",2,1\nCELAS2,2," + real(k2) + ",2,1,3,1\n" +
                  test::force(1, 3, F, {1, 0, 0});
  auto r = test::solve_static(s, std::nullopt, {1});
  ASSERT_TRUE(r.summary.ok) << r.summary.message;
  EXPECT_NEAR(r.u(2, 1), F / k1, 1e-12 * F / k1) << "u2 " << r.u(2, 1) << " vs F/k1 " << F / k1;
  EXPECT_NEAR(r.u(3, 1), F / k1 + F / k2, 1e-12 * F / k1) << "u3 " << r.u(3, 1) << " vs F/k1 + F/k2";
}

TEST(Springs, CbushBetweenCoincidentGridsActsInBasicAxes) {
  const double kk[6] = {1e5, 2e5, 3e5, 4e4, 5e4, 6e4};
  std::string s = test::grid(3, {1, 2, 3}, 0, 0, "123456");
  s += test::grid(4, {1, 2, 3});
  s += "PBUSH,8,K";
  for (double v : kk) {
    s += ',';
    s += real(v);
  }
  s += "\nCBUSH,9,8,3,4\n";
  for (int c = 0; c < 6; ++c) {
    Eigen::Vector3d n = Eigen::Vector3d::Unit(c % 3);
    s += test::force(c + 1, 4, 10.0 * (c + 1), n, 0, c >= 3);
  }
  auto r = test::solve_static(s, std::nullopt, {1, 2, 3, 4, 5, 6});
  ASSERT_TRUE(r.summary.ok) << r.summary.message;
  for (int c = 0; c < 6; ++c) {
    double want = 10.0 * (c + 1) / kk[c];
    for (int i = 1; i <= 6; ++i) {
      double expected = (i == c + 1) ? want : 0.0;
      EXPECT_NEAR(r.u(4, i, c), expected, 1e-12 * want)
          << "load " << c + 1 << ", component " << i << ": u = " << r.u(4, i, c) << ", F/k = " << expected;
    }
  }
}

TEST(Springs, CbushWithElementSystemCid) {
  // Element axes from a rotated CORD2R: u = R diag(1/k) Rᵀ F for a translation load.
  const double kk[3] = {1e5, 4e5, 9e5};
  std::string s = "CORD2R,5,,0.,0.,0.,1.,1.,1.,+C\n+C,1.,-1.,0.\n" + test::grid(3, {0, 0, 0}, 0, 0, "123456") +
                  test::grid(4, {0, 0, 0}) + "PBUSH,8,K," + real(kk[0]) + "," + real(kk[1]) + "," + real(kk[2]) +
                  ",1.E6,1.E6,1.E6\nCBUSH,9,8,3,4,,,,5\n" + test::force(1, 4, 1000.0, {0.2, -0.4, 0.9});
  auto r = test::solve_static(s, std::nullopt, {1});
  ASSERT_TRUE(r.summary.ok) << r.summary.message;
  // Axes of CORD2R 5 by its definition (z toward B, x in the plane of C).
  Eigen::Vector3d ez = Eigen::Vector3d(1, 1, 1).normalized();
  Eigen::Vector3d ey = ez.cross(Eigen::Vector3d(1, -1, 0)).normalized(), ex = ey.cross(ez);
  Eigen::Matrix3d R;
  R << ex, ey, ez;
  Eigen::Vector3d F = 1000.0 * Eigen::Vector3d(0.2, -0.4, 0.9);
  Eigen::Vector3d want = R * (Eigen::Vector3d(1 / kk[0], 1 / kk[1], 1 / kk[2]).asDiagonal() * (R.transpose() * F));
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(r.translation(4)[c], want[c], 1e-12 * want.norm())
        << "u" << c + 1 << " = " << r.translation(4)[c] << ", R K⁻¹ Rᵀ F = " << want[c];
}

// Rigid elements between grids whose displacement systems differ from basic: the physical
// (basic) motion must not depend on the CD systems, only its components do.
TEST(Rbe2, DisplacementSystemsDoNotChangeThePhysicalMotion) {
  const Eigen::Vector3d tip(2, 0, 0), d(0.3, 0.4, -0.2);
  const Eigen::Vector3d F(100, -200, 300);
  auto deck = [&](bool rotated) {
    std::string s;
    if (rotated) {
      s += "CORD2R,7,,0.,0.,0.,.2,.3,1.,+A\n+A,1.,-.4,.1\n";
      s += "CORD2C,8,,1.,1.,0.,1.,1.,1.,+B\n+B,2.,1.,0.\n";
    }
    for (int i = 0; i <= 4; ++i) s += test::grid(i + 1, Eigen::Vector3d(0.5 * i, 0, 0), 0, rotated && i == 4 ? 7 : 0);
    s += "MAT1,1,7.E10,,.3,2700.\nPBAR,1,1,1.E-3,2.E-6,1.E-6,3.E-6\n";
    for (int i = 1; i <= 4; ++i)
      s += test::card({"CBAR", std::to_string(i), "1", std::to_string(i), std::to_string(i + 1), "0.", "1.", "0."});
    s += "SPC1,1,123456,1\n" + test::grid(100, tip + d, 0, rotated ? 8 : 0) + "RBE2,1,5,123456,100\n";
    s += test::force(1, 100, 1.0, F);  // FORCE CID 0: basic components whatever the CD
    return s;
  };
  auto r0 = test::solve_static(deck(false), 1, {1});
  auto r1 = test::solve_static(deck(true), 1, {1});
  ASSERT_TRUE(r0.summary.ok && r1.summary.ok);
  for (int gid : {5, 100}) {
    Eigen::Matrix3d R = core::grid_axes(r1.model, r1.model.grids.at(gid));
    Eigen::Vector3d u0 = r0.translation(gid), u1 = R * r1.translation(gid);
    Eigen::Vector3d t0 = r0.rotation(gid), t1 = R * r1.rotation(gid);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(u1[c], u0[c], 1e-12 * u0.norm()) << "GRID " << gid << " basic u" << c + 1 << ": " << u1[c] << " vs " << u0[c];
      EXPECT_NEAR(t1[c], t0[c], 1e-12 * t0.norm()) << "GRID " << gid << " basic θ" << c + 1 << ": " << t1[c] << " vs " << t0[c];
    }
  }
}

TEST(Rbe3, CornerDisplacementSystemsDoNotChangeTheLoadShare) {
  // Isotropic corner springs (k in all three CD components) are k·I in any frame, so rotating
  // the corners' CD must leave each corner's physical force at F/4.
  Rbe3Setup su;
  std::string s = "CORD2R,7,,0.,0.,0.,.2,.3,1.,+A\n+A,1.,-.4,.1\n";
  std::string bulk = su.bulk();
  // Give corners 2 and 4 CD = 7 (field 7 of their GRID lines).
  for (int gid : {2, 4}) {
    std::string key = "GRID," + std::to_string(gid) + ",";
    size_t p = bulk.find(key);
    size_t e = bulk.find('\n', p);
    std::string line = bulk.substr(p, e - p);
    size_t last = line.rfind(',');  // before PS
    line = line.substr(0, line.rfind(',', last - 1) + 1) + "7" + line.substr(last);
    bulk.replace(p, e - p, line);
  }
  const Eigen::Vector3d F(1200, -800, 400);
  auto r = test::solve_static(s + bulk + test::force(1, 5, 1.0, F), std::nullopt, {1});
  ASSERT_TRUE(r.summary.ok) << r.summary.message;
  ASSERT_EQ(r.model.grids.at(2).cd, 7) << "test set-up";
  ASSERT_EQ(r.model.grids.at(4).cd, 7) << "test set-up";
  for (int i = 1; i <= 4; ++i) {
    Eigen::Matrix3d R = core::grid_axes(r.model, r.model.grids.at(i));
    Eigen::Vector3d f = su.k * (R * r.translation(i));  // basic spring force
    for (int comp = 0; comp < 3; ++comp)
      EXPECT_NEAR(f[comp], F[comp] / 4, 1e-10 * F.norm())
          << "corner " << i << " basic force " << comp + 1 << ": " << f[comp] << ", F/4 = " << F[comp] / 4;
  }
}

// Without rigid elements T only selects DOFs, and K_aa, M_aa are extracted directly
// (constraints.cpp select_rows_and_columns) instead of formed as Tᵀ K T: the same matrices,
// entry for entry. SPC set 1 clamps the root; grid 6 (PS = 4, no element) and grid 200 (a
// grounded z spring and a mass, nothing else) leave 5 + 5 singular DOFs to AUTOSPC, so the
// second build runs too.
TEST(Constraints, SelectionWithoutRigidElementsEqualsTheTransformation) {
  std::string s = cantilever();
  s += "GRID,6,,0.5,0.,1.,,4\n";
  s += test::grid(200, Eigen::Vector3d(3, 0, 0));
  s += "CELAS2,90,1.E5,200,3\n";
  s += "CONM2,91,200,,2.\n";
  auto m = core::read_model_text(s, "select.bdf");
  auto g = core::assemble(m);
  core::ConstraintOptions co;
  co.spc_set = 1;
  auto rs = core::apply_constraints(m, g, co);
  EXPECT_EQ(rs.summary.n_dependent, 0);
  EXPECT_EQ(long(rs.summary.autospc.size()), 10) << "grid 6: components 1235 and 6; grid 200: all but 3";
  const core::SparseMatrix Tt = rs.T.transpose();
  const Eigen::MatrixXd K = Eigen::MatrixXd(Tt * g.K * rs.T), M = Eigen::MatrixXd(Tt * g.M * rs.T);
  ASSERT_EQ(rs.K.rows(), K.rows());
  EXPECT_EQ((Eigen::MatrixXd(rs.K) - K).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((Eigen::MatrixXd(rs.M) - M).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(K.norm(), 0.0);
  EXPECT_GT(M.norm(), 0.0);
}
