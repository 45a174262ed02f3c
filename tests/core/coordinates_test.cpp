// Coordinate systems (coordinates.cpp, resolved by bdf_reader.cpp) and displacement systems
// (CD) in assembly and loads. Oracles: the polar/spherical formulas and the CORD2x definition
// (A origin, B on z, C in the xz plane) evaluated by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "flexrom/core/bdf_reader.h"
#include "flexrom/core/coordinates.h"
#include "flexrom/core/structural_matrices.h"
#include "test_support.h"

using namespace flexrom;
using flexrom::test::real;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

constexpr double kDeg = std::numbers::pi / 180;

void expect_vec(const Vector3d& got, const Vector3d& want, double tol, const std::string& what) {
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(got[i], want[i], tol) << what << "[" << i + 1 << "]: flexrom " << got[i] << ", expected " << want[i];
}

// Axes (columns) of a CORD2x from its points, by its definition.
Matrix3d axes_from(const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  Vector3d ez = (b - a).normalized(), ey = ez.cross(c - a).normalized(), ex = ey.cross(ez);
  Matrix3d R;
  R << ex, ey, ez;
  return R;
}

std::string cord2(const std::string& type, int id, int rid, const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  return test::card({type, std::to_string(id), rid ? std::to_string(rid) : "", real(a[0]), real(a[1]), real(a[2]),
                     real(b[0]), real(b[1]), real(b[2]), "+C" + std::to_string(id)}) +
         test::card({"+C" + std::to_string(id), real(c[0]), real(c[1]), real(c[2])});
}

}  // namespace

TEST(Coordinates, CylindricalGridAtOriginSystem) {
  std::string s = cord2("CORD2C", 1, 0, {0, 0, 0}, {0, 0, 1}, {1, 0, 0}) + test::grid(10, {2, 90, 1}, 1);
  auto m = core::read_model_text(s, "c.bdf");
  expect_vec(m.grids.at(10).x, {0, 2, 1}, 1e-15, "r=2, θ=90°, z=1");
  EXPECT_EQ(m.grids.at(10).cp, 1);
}

TEST(Coordinates, Cord2rTranslatedAndRotated) {
  Vector3d a(1, -2, 0.5), b(1.3, -1.4, 1.6), c(2.5, -2.2, 0.1);
  Vector3d local(0.7, -1.1, 2.3);
  std::string s = cord2("CORD2R", 3, 0, a, b, c) + test::grid(1, local, 3);
  auto m = core::read_model_text(s, "c.bdf");
  Matrix3d R = axes_from(a, b, c);
  expect_vec(m.grids.at(1).x, a + R * local, 1e-14, "CORD2R point");
  const auto& cs = m.coords.at(3);
  EXPECT_EQ(cs.type, core::CoordSystem::Type::Rectangular);
  expect_vec(cs.origin, a, 0.0, "origin");
  for (int k = 0; k < 3; ++k) expect_vec(cs.axes.col(k), R.col(k), 1e-15, "axis " + std::to_string(k + 1));
  EXPECT_NEAR((cs.axes.transpose() * cs.axes - Matrix3d::Identity()).cwiseAbs().maxCoeff(), 0.0, 1e-15)
      << "axes are orthonormal";
  EXPECT_NEAR(cs.axes.determinant(), 1.0, 1e-15) << "right-handed";
}

TEST(Coordinates, Cord2cGeneralPosition) {
  Vector3d a(0.5, 0.2, -1), b(0.5, 1.2, -1), c(2, 0.2, -1);  // z along basic y
  double r = 1.7, th = 35, z = -0.4;
  std::string s = cord2("CORD2C", 4, 0, a, b, c) + test::grid(1, {r, th, z}, 4);
  auto m = core::read_model_text(s, "c.bdf");
  Matrix3d R = axes_from(a, b, c);
  Vector3d want = a + R * Vector3d(r * std::cos(th * kDeg), r * std::sin(th * kDeg), z);
  expect_vec(m.grids.at(1).x, want, 1e-14, "CORD2C point");
}

TEST(Coordinates, Cord2sSphericalPoint) {
  Vector3d a(1, 1, 1), b(1, 1, 2), c(2, 1, 1);  // axes parallel to basic, origin (1,1,1)
  double r = 2.0, th = 60, ph = 30;               // θ from z, φ about z from x
  std::string s = cord2("CORD2S", 5, 0, a, b, c) + test::grid(1, {r, th, ph}, 5, 5);
  auto m = core::read_model_text(s, "c.bdf");
  Vector3d want = a + r * Vector3d(std::sin(th * kDeg) * std::cos(ph * kDeg), std::sin(th * kDeg) * std::sin(ph * kDeg),
                                   std::cos(th * kDeg));
  expect_vec(m.grids.at(1).x, want, 1e-14, "CORD2S point");
  // Spherical displacement axes at that point: e_r, e_θ, e_φ.
  Matrix3d D = core::grid_axes(m, m.grids.at(1));
  Vector3d er = (want - a).normalized();
  Vector3d ephi(-std::sin(ph * kDeg), std::cos(ph * kDeg), 0);
  Vector3d eth = ephi.cross(er);
  expect_vec(D.col(0), er, 1e-15, "e_r");
  expect_vec(D.col(1), eth, 1e-15, "e_θ");
  expect_vec(D.col(2), ephi, 1e-15, "e_φ");
}

TEST(Coordinates, Cord2rDefinedInACylindricalReferenceSystem) {
  // CORD2R 6's points are given in CORD2C 1 (RID = 1): A at (r=1, θ=90°, z=0) = basic (0, 1, 0),
  // B at (1, 90°, 1) = (0, 1, 1), C at (2, 90°, 0) = (0, 2, 0).
  std::string s = cord2("CORD2C", 1, 0, {0, 0, 0}, {0, 0, 1}, {1, 0, 0}) +
                  cord2("CORD2R", 6, 1, {1, 90, 0}, {1, 90, 1}, {2, 90, 0}) + test::grid(1, {0.5, 0.25, 0.75}, 6);
  auto m = core::read_model_text(s, "c.bdf");
  Vector3d A(0, 1, 0), B(0, 1, 1), C(0, 2, 0);
  Matrix3d R = axes_from(A, B, C);  // x along basic y, z along basic z
  expect_vec(m.coords.at(6).origin, A, 1e-15, "origin of CORD2R 6");
  expect_vec(m.grids.at(1).x, A + R * Vector3d(0.5, 0.25, 0.75), 1e-15, "grid in CORD2R 6");
}

TEST(Coordinates, Cord1rFromThreeGrids) {
  Vector3d g1(1, 0, 0), g2(1, 0, 2), g3(1, 3, 0);
  std::string s = test::grid(1, g1) + test::grid(2, g2) + test::grid(3, g3) + "CORD1R,8,1,2,3\n" +
                  test::grid(4, {0.5, -0.5, 1.5}, 8);
  auto m = core::read_model_text(s, "c.bdf");
  Matrix3d R = axes_from(g1, g2, g3);  // z = basic z, x toward basic y
  expect_vec(m.coords.at(8).origin, g1, 0.0, "CORD1R origin = G1");
  for (int k = 0; k < 3; ++k) expect_vec(m.coords.at(8).axes.col(k), R.col(k), 1e-15, "CORD1R axis " + std::to_string(k + 1));
  expect_vec(m.grids.at(4).x, g1 + R * Vector3d(0.5, -0.5, 1.5), 1e-15, "grid in CORD1R");
}

TEST(Coordinates, CylindricalDisplacementAxesAtAGrid) {
  std::string s = cord2("CORD2C", 1, 0, {0, 0, 0}, {0, 0, 1}, {1, 0, 0}) + test::grid(10, {2, 90, 1}, 1, 1) +
                  test::grid(11, {3, 0, 0}, 0, 1) + test::grid(12, {1, 1, 0}, 0, 1);
  auto m = core::read_model_text(s, "c.bdf");
  struct Case {
    int grid;
    double theta;
  } cases[] = {{10, 90}, {11, 0}, {12, 45}};
  for (auto [gid, th] : cases) {
    Matrix3d D = core::grid_axes(m, m.grids.at(gid));
    expect_vec(D.col(0), {std::cos(th * kDeg), std::sin(th * kDeg), 0}, 1e-15, "radial at GRID " + std::to_string(gid));
    expect_vec(D.col(1), {-std::sin(th * kDeg), std::cos(th * kDeg), 0}, 1e-15, "tangential at GRID " + std::to_string(gid));
    expect_vec(D.col(2), {0, 0, 1}, 1e-15, "axial at GRID " + std::to_string(gid));
  }
}

// GRID 10 at θ = 90° with CD = cylindrical: its components are (radial, tangential, axial) =
// (basic y, −basic x, basic z). Springs to ground act on those components (k_r, k_θ, k_z).
TEST(Coordinates, ForceInBasicXOnCylindricalCdGridMovesItTangentially) {
  const double kr = 1e5, kt = 2e5, kz = 4e5, F = 300;
  std::string s = cord2("CORD2C", 1, 0, {0, 0, 0}, {0, 0, 1}, {1, 0, 0}) + test::grid(10, {2, 90, 1}, 1, 1, "456") +
                  "CELAS2,1," + real(kr) + ",10,1\nCELAS2,2," + real(kt) + ",10,2\nCELAS2,3," + real(kz) + ",10,3\n" +
                  test::force(1, 10, F, {1, 0, 0}) +   // basic x
                  test::force(2, 10, F, {0, 1, 0}) +   // basic y
                  test::force(3, 10, F, {1, 0, 0}, 1);  // CID 1: the radial direction at the grid
  auto r = test::solve_static(s, std::nullopt, {1, 2, 3});
  ASSERT_TRUE(r.summary.ok) << r.summary.message;
  // basic x = −e_θ at θ = 90°
  EXPECT_NEAR(r.u(10, 1, 0), 0.0, 1e-12 * F / kt) << "radial under basic Fx";
  EXPECT_NEAR(r.u(10, 2, 0), -F / kt, 1e-12 * F / kt) << "tangential under basic Fx: " << r.u(10, 2, 0) << " vs −F/k_θ";
  EXPECT_NEAR(r.u(10, 3, 0), 0.0, 1e-12 * F / kt) << "axial under basic Fx";
  // basic y = e_r
  EXPECT_NEAR(r.u(10, 1, 1), F / kr, 1e-12 * F / kr) << "radial under basic Fy: " << r.u(10, 1, 1) << " vs F/k_r";
  EXPECT_NEAR(r.u(10, 2, 1), 0.0, 1e-12 * F / kr) << "tangential under basic Fy";
  // FORCE in CID 1 with N = (1, 0, 0): radial at the grid
  EXPECT_NEAR(r.u(10, 1, 2), F / kr, 1e-12 * F / kr) << "radial under a CID-1 radial force: " << r.u(10, 1, 2);
  EXPECT_NEAR(r.u(10, 2, 2), 0.0, 1e-12 * F / kr) << "tangential under a CID-1 radial force";
}

// The same bar in basic and with a rotated CD at its tip: the physical motion is the same, only
// its components change (u_cd = Rᵀ u_basic).
TEST(Coordinates, RotatedCdChangesComponentsNotMotion) {
  Vector3d a(0, 0, 0), b(0.2, 0.3, 1), c(1, -0.4, 0.1);
  auto deck = [&](int cd) {
    std::string s = cord2("CORD2R", 9, 0, a, b, c);
    s += test::grid(1, {0, 0, 0}, 0, 0, "123456") + test::grid(2, {1, 0, 0}, 0, cd);
    s += "MAT1,1,7.E10,,.3,2700.\nPBAR,1,1,1.E-3,2.E-6,1.E-6,3.E-6\nCBAR,1,1,1,2,0.,1.,0.\n";
    s += test::force(1, 2, 100.0, {0.3, -0.7, 0.5}) + test::force(1, 2, 40.0, {-0.2, 0.1, 0.9}, 0, true);
    return s;
  };
  auto r0 = test::solve_static(deck(0), std::nullopt, {1});
  auto r9 = test::solve_static(deck(9), std::nullopt, {1});
  ASSERT_TRUE(r0.summary.ok && r9.summary.ok);
  Matrix3d R = axes_from(a, b, c);
  Vector3d u = r0.translation(2), th = r0.rotation(2);
  expect_vec(r9.translation(2), R.transpose() * u, 1e-12 * u.norm(), "translation in CD 9");
  expect_vec(r9.rotation(2), R.transpose() * th, 1e-12 * th.norm(), "rotation in CD 9");
}
