// mass_properties.cpp (Nastran's grid point weight generator, METHODS.md §1: M_rb = Dᵀ M D) with
// CONM2 (point_elements.cpp) and CBAR mass (beam_element.cpp). Oracles: total mass, centre of
// gravity and the parallel-axis theorem by hand; closed-form inertia of a uniform bar.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "flexrom/core/bdf_reader.h"
#include "flexrom/core/element_matrices.h"
#include "flexrom/core/mass_properties.h"
#include "test_support.h"

using namespace flexrom;
using flexrom::test::real;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

// Nastran's CONM2 inertia matrix from its six fields: I21, I31, I32 enter negated.
Matrix3d conm2_inertia(double i11, double i21, double i22, double i31, double i32, double i33) {
  Matrix3d J;
  J << i11, -i21, -i31, -i21, i22, -i32, -i31, -i32, i33;
  return J;
}

struct PointMass {
  double m;
  Vector3d cg;  // basic
  Matrix3d J;   // about its cg, basic axes
};

// Parallel-axis theorem: inertia of all masses about point p, basic axes.
Matrix3d inertia_about(const std::vector<PointMass>& pm, const Vector3d& p) {
  Matrix3d I = Matrix3d::Zero();
  for (const auto& q : pm) {
    Vector3d d = q.cg - p;
    I += q.J + q.m * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose());
  }
  return I;
}

void expect_matrix_near(const Matrix3d& got, const Matrix3d& want, double rel, const std::string& what) {
  double scale = want.cwiseAbs().maxCoeff();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(got(i, j), want(i, j), rel * scale)
          << what << "(" << i + 1 << "," << j + 1 << "): flexrom " << got(i, j) << ", hand " << want(i, j);
}

void expect_vector_near(const Vector3d& got, const Vector3d& want, double tol, const std::string& what) {
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(got[i], want[i], tol) << what << "[" << i + 1 << "]: flexrom " << got[i] << ", hand " << want[i];
}

// Four grids with CONM2s; CORD2R 7 is rotated and translated. Grid 3 has its displacement
// system CD = 7 (the mass matrix is then assembled in rotated axes; the properties must not change).
struct MassDeck {
  Vector3d x[4] = {{0, 0, 0}, {1.5, -0.5, 0.2}, {-0.4, 2.0, 1.0}, {0.7, 0.3, -1.2}};
  Vector3d A{0.1, 0.2, 0.3}, B{0.3, 0.5, 1.2}, C{1.1, -0.3, 0.4};  // CORD2R 7
  Matrix3d R7() const {  // axes of CORD2R 7 (columns), from its definition
    Vector3d ez = (B - A).normalized(), ey = ez.cross(C - A).normalized(), ex = ey.cross(ez);
    Matrix3d R;
    R << ex, ey, ez;
    return R;
  }
  std::string bulk(const std::string& extra = "") const {
    std::string s = test::card({"CORD2R", "7", "", real(A[0]), real(A[1]), real(A[2]), real(B[0]), real(B[1]),
                                real(B[2]), "+C7"}) +
                    test::card({"+C7", real(C[0]), real(C[1]), real(C[2])});
    for (int i = 0; i < 4; ++i) s += test::grid(i + 1, x[i], 0, i == 2 ? 7 : 0);
    // CONM2 EID G CID M X1 X2 X3 / I11 I21 I22 I31 I32 I33
    s += "CONM2,11,1,,5.,.1,.2,-.3,,+M1\n+M1,.5,.05,.6,-.02,.03,.7\n";
    s += "CONM2,12,2,7,2.5,.3,-.1,.2,,+M2\n+M2,.2,-.01,.25,.02,.015,.3\n";
    s += "CONM2,13,3,,1.2\n";
    s += "CONM2,14,4,-1,3.,.9,.1,-1.,,+M4\n+M4,.4,,.45,,.01,.5\n";
    return s + extra;
  }
  std::vector<PointMass> hand() const {
    Matrix3d R = R7();
    return {
        {5.0, x[0] + Vector3d(0.1, 0.2, -0.3), conm2_inertia(0.5, 0.05, 0.6, -0.02, 0.03, 0.7)},
        {2.5, x[1] + R * Vector3d(0.3, -0.1, 0.2), R * conm2_inertia(0.2, -0.01, 0.25, 0.02, 0.015, 0.3) * R.transpose()},
        {1.2, x[2], Matrix3d::Zero()},
        {3.0, Vector3d(0.9, 0.1, -1.0), conm2_inertia(0.4, 0, 0.45, 0, 0.01, 0.5)},
    };
  }
};

// Hand total mass and centre of gravity of the point masses.
template <class Points>
std::pair<double, Vector3d> total_mass_and_cg(const Points& pm) {
  double mass = 0;
  Vector3d mc(0, 0, 0);
  for (const auto& q : pm) {
    mass += q.m;
    mc += q.m * q.cg;
  }
  return {mass, mc / mass};
}

}  // namespace

TEST(MassProperties, Conm2TotalMassCgAndInertiaAboutCg) {
  MassDeck d;
  auto m = core::read_model_text(d.bulk(), "mass.bdf");
  auto g = core::assemble(m);
  auto p = core::mass_properties(m, g);
  auto pm = d.hand();
  auto [mass, cg] = total_mass_and_cg(pm);
  EXPECT_NEAR(p.mass, mass, 1e-12 * mass) << "total mass: flexrom " << p.mass << ", hand " << mass;
  expect_vector_near(p.cg, cg, 1e-12 * cg.norm(), "cg");
  expect_matrix_near(p.inertia_cg, inertia_about(pm, cg), 1e-12, "inertia about cg");
  EXPECT_EQ(p.reference_grid, 0);
  expect_vector_near(p.reference, Vector3d::Zero(), 0.0, "reference (basic origin)");
  expect_matrix_near(p.inertia_reference, inertia_about(pm, Vector3d::Zero()), 1e-12, "inertia about origin");
  // Rigid-body mass about the reference: [[m I, −m[c]×], [m[c]×, I_ref]], c = cg − reference.
  Matrix3d mI = p.rigid_mass.block<3, 3>(0, 0), mcx = p.rigid_mass.block<3, 3>(3, 0);
  expect_matrix_near(mI, mass * Matrix3d::Identity(), 1e-12, "M_rb translation block");
  expect_matrix_near(mcx, mass * core::skew(cg), 1e-12, "M_rb coupling block");
  expect_matrix_near(p.rigid_mass.block<3, 3>(0, 3), -mass * core::skew(cg), 1e-12, "M_rb coupling block (upper)");
}

TEST(MassProperties, GrdpntReferencePoint) {
  MassDeck d;
  auto m = core::read_model_text(d.bulk("PARAM,GRDPNT,2\n"), "mass.bdf");
  auto g = core::assemble(m);
  auto p = core::mass_properties(m, g);
  auto pm = d.hand();
  auto [mass, cg] = total_mass_and_cg(pm);
  EXPECT_EQ(p.reference_grid, 2);
  expect_vector_near(p.reference, d.x[1], 0.0, "reference = GRID 2");
  expect_vector_near(p.cg, cg, 1e-12 * cg.norm(), "cg (independent of the reference)");
  expect_matrix_near(p.inertia_reference, inertia_about(pm, d.x[1]), 1e-12, "inertia about GRID 2");
  expect_matrix_near(p.inertia_cg, inertia_about(pm, cg), 1e-12, "inertia about cg");
  Vector3d c = cg - d.x[1];
  expect_matrix_near(p.rigid_mass.block<3, 3>(3, 0), mass * core::skew(c), 1e-12, "M_rb coupling about GRID 2");
  // An explicit reference grid overrides the parameter.
  auto p4 = core::mass_properties(m, g, 4);
  EXPECT_EQ(p4.reference_grid, 4);
  expect_matrix_near(p4.inertia_reference, inertia_about(pm, d.x[3]), 1e-12, "inertia about GRID 4");
}

// WTMASS multiplies every mass term (METHODS.md §1 defines M_rb = Dᵀ M D on that mass matrix).
TEST(MassProperties, WtmassScalesMassAndInertiaNotCg) {
  MassDeck d;
  auto m1 = core::read_model_text(d.bulk(), "mass.bdf");
  auto mw = core::read_model_text(d.bulk("PARAM,WTMASS,.25\n"), "mass.bdf");
  EXPECT_EQ(mw.wtmass(), 0.25);
  auto p1 = core::mass_properties(m1, core::assemble(m1));
  auto pw = core::mass_properties(mw, core::assemble(mw));
  EXPECT_NEAR(pw.mass, 0.25 * p1.mass, 1e-12 * p1.mass) << "mass with WTMASS .25: " << pw.mass << ", unscaled " << p1.mass;
  expect_vector_near(pw.cg, p1.cg, 1e-12 * p1.cg.norm(), "cg with WTMASS");
  expect_matrix_near(pw.inertia_cg, 0.25 * p1.inertia_cg, 1e-12, "inertia with WTMASS");
}

TEST(MassProperties, RigidMassIsDtMD) {
  MassDeck d;
  auto m = core::read_model_text(d.bulk(), "mass.bdf");
  auto g = core::assemble(m);
  Vector3d r0(0.3, -0.2, 0.5);
  Eigen::MatrixXd D = core::rigid_body_vectors(m, g.gset, r0);
  // Column j of D is a rigid motion: every grid's basic translation is e_j (j < 3) or e × (x − r0).
  for (int gi = 0; gi < 4; ++gi) {
    Matrix3d Rg = core::grid_axes(m, m.grids.at(gi + 1));
    long base = g.gset.index(gi + 1, 1);
    for (int j = 0; j < 6; ++j) {
      Vector3d u = Rg * D.block(base, j, 3, 1), th = Rg * D.block(base + 3, j, 3, 1);
      Vector3d ut, tt;
      if (j < 3) {
        ut = Vector3d::Unit(j);
        tt = Vector3d::Zero();
      } else {
        tt = Vector3d::Unit(j - 3);
        ut = tt.cross(d.x[gi] - r0);
      }
      expect_vector_near(u, ut, 1e-14, "D translation grid " + std::to_string(gi + 1) + " col " + std::to_string(j));
      expect_vector_near(th, tt, 1e-14, "D rotation grid " + std::to_string(gi + 1) + " col " + std::to_string(j));
    }
  }
}

namespace {

struct BarSpec {
  double L = 3.0, rho = 2700, A = 0.01, I1 = 3e-6, I2 = 1e-6, nsm = 1.5;
  int n = 6;
  Vector3d x0{1.0, 0.5, -0.2}, axis{1, 0, 0};
  std::string exec, params;
  std::string deck() const {
    std::string s = exec + "CEND\nBEGIN BULK\n" + params;
    Vector3d e = axis.normalized();
    for (int i = 0; i <= n; ++i) s += test::grid(i + 1, x0 + e * (L * i / n));
    s += "MAT1,1,7.E10,,.3," + real(rho) + "\n";
    s += test::card({"PBAR", "1", "1", real(A), real(I1), real(I2), "4.E-6", real(nsm)});
    for (int i = 1; i <= n; ++i)
      s += test::card({"CBAR", std::to_string(i), "1", std::to_string(i), std::to_string(i + 1), "0.3", "-0.5", "1."});
    return s;
  }
  double mass() const { return (rho * A + nsm) * L; }
};

}  // namespace

TEST(MassProperties, UniformBarConsistentMass) {
  BarSpec b;
  b.params = "PARAM,COUPMASS,1\n";
  auto m = core::read_model_text(b.deck(), "bar.bdf");
  ASSERT_TRUE(m.coupled_mass());
  auto p = core::mass_properties(m, core::assemble(m));
  double mass = b.mass();
  EXPECT_NEAR(p.mass, mass, 1e-12 * mass) << "ρAL + NSM·L: flexrom " << p.mass << ", exact " << mass;
  Vector3d mid = b.x0 + 0.5 * b.L * b.axis;
  expect_vector_near(p.cg, mid, 1e-12 * mid.norm(), "cg at mid-length");
  // The cubic Hermite field represents a rigid rotation exactly: ∫ μ (x − L/2)² dx = m L²/12.
  // CBAR has no rotary inertia of bending and (BARMASS 0) no torsional inertia.
  double It = mass * b.L * b.L / 12;
  Matrix3d want = Matrix3d::Zero();
  want(1, 1) = want(2, 2) = It;
  expect_matrix_near(p.inertia_cg, want, 1e-12, "consistent-mass inertia about cg");
}

TEST(MassProperties, UniformBarLumpedMass) {
  BarSpec b;
  auto m = core::read_model_text(b.deck(), "bar.bdf");
  ASSERT_FALSE(m.coupled_mass());
  auto p = core::mass_properties(m, core::assemble(m));
  double mass = b.mass();
  EXPECT_NEAR(p.mass, mass, 1e-12 * mass) << "ρAL + NSM·L: flexrom " << p.mass << ", exact " << mass;
  // Half of each element at each end is the trapezoidal rule on ∫ μ (x − L/2)² dx:
  // I = m L²/12 (1 + 2/N²).
  double It = mass * b.L * b.L / 12 * (1 + 2.0 / (b.n * b.n));
  Matrix3d want = Matrix3d::Zero();
  want(1, 1) = want(2, 2) = It;
  expect_matrix_near(p.inertia_cg, want, 1e-12, "lumped-mass inertia about cg");
}

TEST(MassProperties, RotatedBarWithTorsionalInertia) {
  // Axis along (1, 1, 1)/√3 and BARMASS = 1: I_cg = (m L²/12)(I − e eᵀ) + ρ (I1 + I2) L e eᵀ.
  BarSpec b;
  b.axis = Vector3d(1, 1, 1).normalized();
  b.exec = "NASTRAN BARMASS=1\n";
  b.params = "PARAM,COUPMASS,1\n";
  auto m = core::read_model_text(b.deck(), "bar.bdf");
  ASSERT_EQ(m.barmass(), 1);
  auto p = core::mass_properties(m, core::assemble(m));
  Vector3d e = b.axis;
  double mass = b.mass();
  Matrix3d want = mass * b.L * b.L / 12 * (Matrix3d::Identity() - e * e.transpose()) +
                  b.rho * (b.I1 + b.I2) * b.L * e * e.transpose();
  EXPECT_NEAR(p.mass, mass, 1e-12 * mass);
  expect_matrix_near(p.inertia_cg, want, 1e-12, "rotated bar inertia about cg");
}

// GRAV is M a for a rigid translational acceleration a: its resultant about the origin is
// (m a, m cg × a), whatever the offsets, inertias and displacement systems (Dᵀ f = M_rb (a, 0)).
TEST(MassProperties, GravityLoadResultantIsWeightAtTheCg) {
  MassDeck d;
  auto m = core::read_model_text(d.bulk("GRAV,3,,9.81,.2,-.3,-1.\n"), "mass.bdf");
  auto g = core::assemble(m);
  auto p = core::mass_properties(m, g);
  Eigen::VectorXd f = core::load_vector(m, g, 3);
  Eigen::MatrixXd D = core::rigid_body_vectors(m, g.gset, Vector3d::Zero());
  Eigen::VectorXd res = D.transpose() * f;
  Vector3d a = 9.81 * Vector3d(0.2, -0.3, -1.0);
  expect_vector_near(res.head<3>(), p.mass * a, 1e-12 * p.mass * a.norm(), "GRAV resultant force");
  Vector3d mom = p.mass * p.cg.cross(a);
  expect_vector_near(res.tail<3>(), mom, 1e-12 * p.mass * a.norm() * p.cg.norm(), "GRAV resultant moment");
}
