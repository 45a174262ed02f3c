// CBAR (beam_element.cpp) through the whole static and modal path: cantilever tip flexibility
// against closed forms (Euler–Bernoulli and Timoshenko), a rotated copy, and bending
// frequencies of clamped and free-free beams against the Euler–Bernoulli roots βL.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>
#include <string>

#include "flexrom/core/analysis.h"
#include "flexrom/core/bdf_reader.h"
#include "test_support.h"

using namespace flexrom;
using flexrom::test::real;

namespace {

struct BeamSpec {
  double L = 2.0;
  int n = 8;
  double E = 7e10, nu = 0.3, rho = 2700;
  double A = 0.01, I1 = 2e-5, I2 = 1e-5, J = 3e-5, nsm = 0;
  std::optional<double> k1, k2;  // blank: rigid in shear
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  Eigen::Vector3d v = Eigen::Vector3d::UnitY();  // CBAR orientation vector
  std::string grid_ps;                          // PS of every grid
  double G() const { return E / (2 * (1 + nu)); }
  int tip() const { return n + 1; }
  // Element frame (rows e_x, e_y, e_z), as Nastran defines it from the axis and v.
  Eigen::Matrix3d frame() const {
    Eigen::Vector3d ex = axis.normalized(), ez = ex.cross(v).normalized(), ey = ez.cross(ex);
    Eigen::Matrix3d f;
    f.row(0) = ex;
    f.row(1) = ey;
    f.row(2) = ez;
    return f;
  }
};

std::string beam_bulk(const BeamSpec& b) {
  std::string s;
  for (int i = 0; i <= b.n; ++i) s += test::grid(i + 1, b.axis.normalized() * (b.L * i / b.n), 0, 0, b.grid_ps);
  s += test::card({"MAT1", "1", real(b.E), "", real(b.nu), real(b.rho)});
  s += test::card({"PBAR", "1", "1", real(b.A), real(b.I1), real(b.I2), real(b.J), real(b.nsm), "", "+P1"});
  s += test::card({"+P1", "", "", "", "", "", "", "", "", "+P2"});
  s += test::card({"+P2", b.k1 ? real(*b.k1) : "", b.k2 ? real(*b.k2) : ""});
  for (int i = 1; i <= b.n; ++i)
    s += test::card({"CBAR", std::to_string(i), "1", std::to_string(i), std::to_string(i + 1), real(b.v[0]),
                     real(b.v[1]), real(b.v[2])});
  return s;
}

// Six unit-direction tip loads in the element frame: forces along e_x, e_y, e_z (sids 1-3),
// moments about e_x, e_y, e_z (sids 4-6). Column k of the result: tip (u, θ) in the element frame.
Eigen::Matrix<double, 6, 6> tip_flexibility(const BeamSpec& b, double P, double M, test::StaticRun* out = nullptr) {
  Eigen::Matrix3d fr = b.frame();
  std::string s = beam_bulk(b) + "SPC1,1,123456,1\n";
  for (int k = 0; k < 3; ++k) s += test::force(k + 1, b.tip(), P, fr.row(k).transpose());
  for (int k = 0; k < 3; ++k) s += test::force(k + 4, b.tip(), M, fr.row(k).transpose(), 0, true);
  test::StaticRun r = test::solve_static(s, 1, {1, 2, 3, 4, 5, 6});
  EXPECT_TRUE(r.summary.ok) << r.summary.message;
  EXPECT_LT(r.summary.max_residual, 1e-10) << "static residual ‖Ku − f‖/‖f‖";
  Eigen::Matrix<double, 6, 6> U;
  for (long k = 0; k < 6; ++k) {
    U.block<3, 1>(0, k) = fr * r.translation(b.tip(), k);
    U.block<3, 1>(3, k) = fr * r.rotation(b.tip(), k);
  }
  if (out) *out = std::move(r);
  return U;
}

// Closed-form cantilever tip response to the six loads above.
Eigen::Matrix<double, 6, 6> closed_form(const BeamSpec& b, double P, double M) {
  const double L = b.L, E = b.E, G = b.G();
  Eigen::Matrix<double, 6, 6> U = Eigen::Matrix<double, 6, 6>::Zero();
  double s1 = b.k1 ? P * L / (*b.k1 * G * b.A) : 0.0, s2 = b.k2 ? P * L / (*b.k2 * G * b.A) : 0.0;
  U(0, 0) = P * L / (E * b.A);                            // axial
  U(1, 1) = P * L * L * L / (3 * E * b.I1) + s1;          // plane 1: I1, K1
  U(5, 1) = P * L * L / (2 * E * b.I1);
  U(2, 2) = P * L * L * L / (3 * E * b.I2) + s2;          // plane 2: I2, K2
  U(4, 2) = -P * L * L / (2 * E * b.I2);
  U(3, 3) = M * L / (G * b.J);                            // torsion
  U(4, 4) = M * L / (E * b.I2);                           // moment about y: plane 2
  U(2, 4) = -M * L * L / (2 * E * b.I2);
  U(5, 5) = M * L / (E * b.I1);                           // moment about z: plane 1
  U(1, 5) = M * L * L / (2 * E * b.I1);
  return U;
}

// got and want are flexibilities (unit loads). Entries that the closed form gives are compared
// to 1e-9 relative; entries that vanish must stay below 1e-10 of their Cauchy–Schwarz bound
// sqrt(F_ii F_kk) (the largest value a symmetric positive flexibility allows there).
void expect_flexibility(const Eigen::Matrix<double, 6, 6>& got, const Eigen::Matrix<double, 6, 6>& want,
                        const std::string& what) {
  static const char* load[] = {"Fx", "Fy", "Fz", "Mx", "My", "Mz"};
  static const char* comp[] = {"ux", "uy", "uz", "rx", "ry", "rz"};
  for (int k = 0; k < 6; ++k) {
    for (int i = 0; i < 6; ++i) {
      double bound = std::sqrt(std::abs(want(i, i) * want(k, k)));
      double tol = std::max(1e-9 * std::abs(want(i, k)), 1e-10 * bound);
      EXPECT_NEAR(got(i, k), want(i, k), tol)
          << what << ": tip " << comp[i] << " under unit " << load[k] << ": flexrom " << got(i, k)
          << ", expected " << want(i, k);
    }
  }
}

}  // namespace

TEST(BeamStatics, EulerBernoulliCantileverTipLoads) {
  BeamSpec b;  // K1, K2 blank: rigid in shear
  expect_flexibility(tip_flexibility(b, 1.0, 1.0), closed_form(b, 1.0, 1.0), "Euler-Bernoulli");
}

TEST(BeamStatics, TimoshenkoCantileverTipLoads) {
  BeamSpec b;
  b.k1 = 0.85;
  b.k2 = 0.6;
  b.A = 0.04;  // stocky: shear is 3-5% of the tip deflection, so a wrong shear term shows
  b.I1 = 2e-4;
  b.I2 = 1e-4;
  b.J = 1e-4;
  b.L = 1.0;
  auto want = closed_form(b, 1.0, 1.0);
  double shear_part = b.L / (*b.k1 * b.G() * b.A);
  ASSERT_GT(shear_part / want(1, 1), 0.01) << "test set-up: shear must matter";
  expect_flexibility(tip_flexibility(b, 1.0, 1.0), want, "Timoshenko");
}

TEST(BeamStatics, SingleElementIsExact) {
  BeamSpec b;
  b.n = 1;
  b.k1 = 0.9;
  b.k2 = 0.8;
  expect_flexibility(tip_flexibility(b, 1.0, 1.0), closed_form(b, 1.0, 1.0), "one element");
}

TEST(BeamStatics, RotatedBeamGivesTheSameLocalResponse) {
  BeamSpec b;
  b.k1 = 0.85;
  b.k2 = 0.6;
  b.axis = Eigen::Vector3d(1, 1, 1) / std::sqrt(3.0);
  b.v = Eigen::Vector3d(0.3, -1.0, 0.7);
  test::StaticRun r;
  auto got = tip_flexibility(b, 1.0, 1.0, &r);
  expect_flexibility(got, closed_form(b, 1.0, 1.0), "rotated beam");
  // The same beam along x gives the same local numbers (invariance under rotation).
  BeamSpec straight = b;
  straight.axis = Eigen::Vector3d::UnitX();
  straight.v = Eigen::Vector3d::UnitY();
  auto ref = tip_flexibility(straight, 1.0, 1.0);
  expect_flexibility(got, ref, "rotated vs straight");
}

TEST(BeamStatics, OrientationGridG0EqualsOrientationVector) {
  BeamSpec b;
  b.axis = Eigen::Vector3d(1, 2, -0.5).normalized();
  b.v = Eigen::Vector3d(0.2, 0.1, 1.0);
  auto with_v = tip_flexibility(b, 1.0, 1.0);
  // Replace each CBAR's vector by G0 = a grid at GA + v (one orientation grid per element).
  std::string s = beam_bulk(b);
  std::string bulk;
  size_t pos = 0;
  while (pos < s.size()) {
    size_t e = s.find('\n', pos);
    std::string line = s.substr(pos, e - pos);
    pos = e + 1;
    if (line.rfind("CBAR", 0) != 0) {
      bulk += line + "\n";
      continue;
    }
    int id = std::stoi(line.substr(5, line.find(',', 5) - 5));
    Eigen::Vector3d xa = b.axis.normalized() * (b.L * (id - 1) / b.n);
    bulk += test::grid(1000 + id, xa + b.v, 0, 0, "123456");
    bulk += test::card({"CBAR", std::to_string(id), "1", std::to_string(id), std::to_string(id + 1),
                        std::to_string(1000 + id)});
  }
  Eigen::Matrix3d fr = b.frame();
  bulk += "SPC1,1,123456,1\n";
  for (int k = 0; k < 3; ++k) bulk += test::force(k + 1, b.tip(), 1.0, fr.row(k).transpose());
  for (int k = 0; k < 3; ++k) bulk += test::force(k + 4, b.tip(), 1.0, fr.row(k).transpose(), 0, true);
  auto r = test::solve_static(bulk, 1, {1, 2, 3, 4, 5, 6});
  ASSERT_TRUE(r.summary.ok) << r.summary.message;
  Eigen::Matrix<double, 6, 6> with_g0;
  for (long k = 0; k < 6; ++k) {
    with_g0.block<3, 1>(0, k) = fr * r.translation(b.tip(), k);
    with_g0.block<3, 1>(3, k) = fr * r.rotation(b.tip(), k);
  }
  expect_flexibility(with_g0, with_v, "G0 vs vector");
}

namespace {

void expect_modal_quality(const core::ModalAnalysis& a, const std::string& what) {
  EXPECT_TRUE(a.summary.converged) << what << ": " << a.summary.message;
  std::string per_mode;
  for (long i = 0; i < a.modes.size(); ++i)
    per_mode += "\n  mode " + std::to_string(i + 1) + ": f = " + std::to_string(a.modes.frequencies_hz[i]) +
                " Hz, residual " + std::to_string(a.modes.residuals[i] * 1e9) + "e-9";
  EXPECT_LT(a.summary.max_residual, 1e-8) << what << ": max ‖KΦ − MΦΛ‖ relative residual (ModalSummary)" << per_mode;
  EXPECT_LT(a.summary.max_orthogonality_error, 1e-10) << what << ": max |ΦᵀMΦ − I|";
  // Independent check on the a-set matrices: M-orthonormality, and the backward error
  // ‖Kφ − λMφ‖ / ((‖K‖ + |λ| ‖M‖) ‖φ‖), which is ~1e-16 for an eigenpair exact to round-off.
  Eigen::MatrixXd K = Eigen::MatrixXd(a.reduced.K), M = Eigen::MatrixXd(a.reduced.M);
  double nK = K.cwiseAbs().colwise().sum().maxCoeff(), nM = M.cwiseAbs().colwise().sum().maxCoeff();
  const Eigen::MatrixXd& P = a.modes.shapes;
  Eigen::MatrixXd G = P.transpose() * M * P;
  double orth = (G - Eigen::MatrixXd::Identity(G.rows(), G.cols())).cwiseAbs().maxCoeff();
  EXPECT_LT(orth, 1e-10) << what << ": recomputed max |ΦᵀMΦ − I| = " << orth;
  for (long i = 0; i < a.modes.size(); ++i) {
    double lam = a.modes.eigenvalues[i];
    double r = (K * P.col(i) - lam * M * P.col(i)).norm();
    double eta = r / ((nK + std::abs(lam) * nM) * P.col(i).norm());
    EXPECT_LT(eta, 1e-12) << what << ": mode " << i + 1 << " backward error";
  }
}

double eb_frequency(double betaL, const BeamSpec& b, double I) {
  return betaL * betaL / (2 * std::numbers::pi * b.L * b.L) * std::sqrt(b.E * I / (b.rho * b.A));
}

}  // namespace

TEST(BeamModes, ClampedCantileverBendingFrequencies) {
  const double betaL[3] = {1.875104, 4.694091, 7.854757};
  // One bending plane at a time: PS removes the other plane (and torsion) at every grid.
  for (int plane : {1, 2}) {
    BeamSpec b;
    b.n = 40;
    b.I1 = 4e-6;
    b.I2 = 1e-6;
    b.grid_ps = plane == 1 ? "345" : "246";
    std::string deck = "SOL 103\nCEND\nSPC = 1\nMETHOD = 7\nBEGIN BULK\nPARAM,COUPMASS,1\nEIGRL,7,,,3\n" +
                       beam_bulk(b) + "SPC1,1,123456,1\nENDDATA\n";
    auto model = core::read_model_text(deck, "cantilever.bdf");
    auto a = core::run_modes(model);
    ASSERT_EQ(a.modes.size(), 3) << "EIGRL ND = 3";
    EXPECT_EQ(a.method_sid, 7);
    double I = plane == 1 ? b.I1 : b.I2;
    for (int k = 0; k < 3; ++k) {
      double f = a.modes.frequencies_hz[k], fe = eb_frequency(betaL[k], b, I);
      EXPECT_NEAR(f, fe, 5e-4 * fe) << "plane " << plane << " bending mode " << k + 1 << ": flexrom " << f
                                    << " Hz, Euler-Bernoulli " << fe << " Hz";
    }
    expect_modal_quality(a, "cantilever plane " + std::to_string(plane));
  }
}

TEST(BeamModes, FreeFreeBeamRigidBodyAndFirstElasticModes) {
  BeamSpec b;
  b.n = 40;
  b.I1 = 4e-6;
  b.I2 = 1e-6;
  b.J = 5e-6;
  // BARMASS=1 gives the CBAR torsional inertia: without it the rigid twist has no mass.
  std::string deck = "NASTRAN BARMASS=1\nSOL 103\nCEND\nBEGIN BULK\nPARAM,COUPMASS,1\n" + beam_bulk(b) + "ENDDATA\n";
  auto model = core::read_model_text(deck, "freefree.bdf");
  ASSERT_EQ(model.barmass(), 1);
  core::ModalAnalysisOptions opt;
  opt.n_modes = 8;
  auto a = core::run_modes(model, opt);
  ASSERT_EQ(a.modes.size(), 8);
  EXPECT_TRUE(a.reduced.summary.autospc.empty()) << "a free-free beam has no singular grid DOF";
  double f7 = a.modes.frequencies_hz[6], f8 = a.modes.frequencies_hz[7];
  double fe2 = eb_frequency(4.730041, b, b.I2), fe1 = eb_frequency(4.730041, b, b.I1);
  for (int k = 0; k < 6; ++k)
    EXPECT_LT(std::abs(a.modes.frequencies_hz[k]), 1e-4 * f7)
        << "rigid-body mode " << k + 1 << ": " << a.modes.frequencies_hz[k] << " Hz, first elastic " << f7 << " Hz";
  EXPECT_NEAR(f7, fe2, 5e-4 * fe2) << "first elastic (plane 2, I2): flexrom " << f7 << " Hz, Euler-Bernoulli " << fe2;
  EXPECT_NEAR(f8, fe1, 5e-4 * fe1) << "second elastic (plane 1, I1): flexrom " << f8 << " Hz, Euler-Bernoulli " << fe1;
  expect_modal_quality(a, "free-free");
}

// Without BARMASS a CBAR has no torsional inertia, so the rigid twist of a free-free beam is a
// massless mechanism: K − σM is singular there. The solver must say so, not return modes.
TEST(BeamModes, FreeFreeWithoutTorsionalInertiaIsReported) {
  BeamSpec b;
  b.n = 10;
  std::string deck = "SOL 103\nCEND\nBEGIN BULK\nPARAM,COUPMASS,1\n" + beam_bulk(b) + "ENDDATA\n";
  auto model = core::read_model_text(deck, "freefree.bdf");
  ASSERT_EQ(model.barmass(), 0);
  core::ModalAnalysisOptions opt;
  opt.n_modes = 8;
  auto a = core::run_modes(model, opt);
  EXPECT_FALSE(a.summary.converged) << "a massless rigid twist cannot give mass-normalized modes";
  EXPECT_FALSE(a.summary.message.empty());
  EXPECT_EQ(a.modes.size(), 0);
  ASSERT_GE(a.summary.failed_dof, 0);
  ASSERT_LT(a.summary.failed_dof, a.reduced.aset.size());
  EXPECT_EQ(a.reduced.aset.dof(a.summary.failed_dof).component, 4)
      << "the singular pivot is a twist DOF, got " << a.reduced.aset.describe(a.summary.failed_dof);
}

// SPC with an enforced value D: a clamped cantilever whose tip is pushed by δ (rotation free)
// takes the cubic shape v(x) = δ (3 x² L − x³) / (2 L³), which the element reproduces exactly.
TEST(BeamStatics, EnforcedTipDisplacementGivesTheCubicShape) {
  BeamSpec b;
  const double delta = 0.01;
  std::string s = beam_bulk(b) + "SPC1,1,123456,1\n" + "SPC,1," + std::to_string(b.tip()) + ",2," + real(delta) + "\n" +
                  test::force(9, b.tip(), 0.0, Eigen::Vector3d(1, 0, 0));  // no load
  auto r = test::solve_static(s, 1, {9});
  ASSERT_TRUE(r.summary.ok) << r.summary.message;
  for (int i = 0; i <= b.n; ++i) {
    double x = b.L * i / b.n, L = b.L;
    double want = delta * (3 * x * x * L - x * x * x) / (2 * L * L * L);
    EXPECT_NEAR(r.u(i + 1, 2), want, 1e-9 * delta) << "GRID " << i + 1 << " at x = " << x << ": v = " << r.u(i + 1, 2)
                                                   << ", cubic " << want;
    double slope = delta * (6 * x * L - 3 * x * x) / (2 * L * L * L);
    EXPECT_NEAR(r.u(i + 1, 6), slope, 1e-9 * delta / L) << "GRID " << i + 1 << " rotation θz " << r.u(i + 1, 6)
                                                        << ", slope " << slope;
  }
}

// LOAD combines load sets linearly: u(LOAD 10 = 2·(1.5·set 1 − 0.5·set 2)) = 3 u1 − u2.
TEST(BeamStatics, LoadCombinationIsLinear) {
  BeamSpec b;
  std::string s = beam_bulk(b) + "SPC1,1,123456,1\n" + test::force(1, b.tip(), 100.0, Eigen::Vector3d(0, 1, 0.5)) +
                  test::force(2, 4, 60.0, Eigen::Vector3d(1, 0, -1), 0, true) + "LOAD,10,2.,1.5,1,-0.5,2\n";
  auto r = test::solve_static(s, 1, {1, 2, 10});
  ASSERT_TRUE(r.summary.ok) << r.summary.message;
  Eigen::VectorXd want = 3.0 * r.U.col(0) - r.U.col(1);
  double scale = want.cwiseAbs().maxCoeff();
  for (long i = 0; i < want.size(); ++i)
    EXPECT_NEAR(r.U(i, 2), want[i], 1e-12 * scale) << r.g.gset.describe(i) << ": LOAD 10 " << r.U(i, 2) << ", 3 u1 − u2 " << want[i];
}
