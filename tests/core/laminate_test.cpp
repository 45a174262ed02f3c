// Shell sections (laminate.cpp) and their use by the shell elements: ply stiffness against Kaw's
// published values, ABD matrices of [0/90]s and [0/90] graphite/epoxy by hand, PSHELL's
// 12I/T³ and TS/T, ZOFFS, THETA/MCID, PCOMP = PSHELL for one isotropic ply, and the frequency of
// a simply supported symmetric cross-ply plate against the laminate closed form.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include "flexrom/core/analysis.h"
#include "flexrom/core/bdf_reader.h"
#include "flexrom/core/element_matrices.h"
#include "flexrom/core/laminate.h"
#include "test_support.h"

using namespace flexrom;
using flexrom::test::real;
using std::numbers::pi;

namespace {

// T300/5208 graphite/epoxy (Kaw, Mechanics of Composite Materials, 2nd ed., Example 2.6):
// E1 = 181 GPa, E2 = 10.3 GPa, ν12 = 0.28, G12 = 7.17 GPa -> Q11 = 181.8, Q12 = 2.897,
// Q22 = 10.35, Q66 = 7.17 GPa. Ply thickness 0.125 mm (Kaw, Example 4.2), ρ = 1600.
const std::string kMat8 = "MAT8,8,181.+9,10.3+9,0.28,7.17+9,7.17+9,3.5+9,1600.\n";
constexpr double kPly = 0.125e-3;

core::Model read(const std::string& bulk) { return core::read_model_text(bulk, "laminate.bdf"); }

void expect_matrix_near(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b, double rel, const std::string& what) {
  double scale = std::max(b.cwiseAbs().maxCoeff(), 1e-300);
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), rel * scale) << what << ":\nflexrom\n" << a << "\nhand\n" << b;
}

}  // namespace

TEST(LaminatePly, PlaneStressStiffnessMatchesKaw) {
  auto m = read(kMat8);
  Eigen::Matrix3d Q = core::plane_stress_stiffness(m, 8, {}, "MAT8", 8);
  const double ref[4] = {181.8e9, 2.897e9, 10.35e9, 7.17e9};
  const double got[4] = {Q(0, 0), Q(0, 1), Q(1, 1), Q(2, 2)};
  for (int k = 0; k < 4; ++k)
    EXPECT_NEAR(got[k], ref[k], 1e-3 * ref[k]) << "Q term " << k << ": flexrom " << got[k] << ", Kaw " << ref[k];
  // Turned by 90°: Q11 and Q22 swap; by 45°: Q̄11 = (Q11 + 2Q12 + Q22 + 4Q66)/4, Q̄16 = (Q11 − Q22)/4.
  Eigen::Matrix3d Q90 = core::rotate_plane_stress(Q, pi / 2);
  EXPECT_NEAR(Q90(0, 0), Q(1, 1), 1e-9 * Q(0, 0));
  EXPECT_NEAR(Q90(1, 1), Q(0, 0), 1e-9 * Q(0, 0));
  Eigen::Matrix3d Q45 = core::rotate_plane_stress(Q, pi / 4);
  EXPECT_NEAR(Q45(0, 0), (Q(0, 0) + 2 * Q(0, 1) + Q(1, 1) + 4 * Q(2, 2)) / 4, 1e-9 * Q(0, 0));
  EXPECT_NEAR(std::abs(Q45(0, 2)), (Q(0, 0) - Q(1, 1)) / 4, 1e-9 * Q(0, 0));
}

// [0/90]s: z = −0.25, −0.125, 0, 0.125, 0.25 mm. A = Σ Q̄ t, B = 0, D = Σ Q̄ (z_k³ − z_{k−1}³)/3.
TEST(LaminateAbd, SymmetricCrossPlyByHand) {
  auto m = read(kMat8 + "PCOMP,10,,,,,,,SYM\n,8,1.25-4,0.,,8,1.25-4,90.\n");
  const auto& p = m.composite_props.at(10);
  ASSERT_EQ(p.layup().size(), 4u) << "SYM doubles the plies";
  EXPECT_NEAR(p.thickness(), 4 * kPly, 1e-15);
  core::ShellSection s = core::pcomp_section(m, p, 0.0);
  Eigen::Matrix3d Q = core::plane_stress_stiffness(m, 8, {}, "MAT8", 8), Qt = core::rotate_plane_stress(Q, pi / 2);
  const double t = kPly;
  Eigen::Matrix3d A = 2 * t * Q + 2 * t * Qt;
  double outer = 2 * (std::pow(2 * t, 3) - std::pow(t, 3)) / 3, inner = 2 * std::pow(t, 3) / 3;
  Eigen::Matrix3d D = outer * Q + inner * Qt;
  // Hand numbers (Kaw's Q): A11 = (181.8 + 10.35) GPa × 0.25 mm = 4.804e7 N/m, A12 = 2.897 GPa ×
  // 0.5 mm = 1.449e6, A66 = 7.17 GPa × 0.5 mm = 3.585e6; with (z³) in mm³ × 1e-9,
  // D11 = 181.8e9 × 2(0.25³ − 0.125³)/3 + 10.35e9 × 2 × 0.125³/3 = 1.6570 + 0.0135 = 1.6705 N·m,
  // D22 = 10.35e9 × 0.0091146 + 181.8e9 × 0.0013021 = 0.3311, D12 = 2.897e9 × 0.5³/12 = 0.03018,
  // D66 = 7.17e9 × 0.5³/12 = 0.07469 (× 1e-9).
  EXPECT_NEAR(s.A(0, 0), 4.804e7, 2e-3 * 4.804e7) << "A11";
  EXPECT_NEAR(s.A(0, 1), 1.449e6, 2e-3 * 1.449e6) << "A12";
  EXPECT_NEAR(s.A(2, 2), 3.585e6, 2e-3 * 3.585e6) << "A66";
  EXPECT_NEAR(s.D(0, 0), 1.6705, 2e-3 * 1.6705) << "D11";
  EXPECT_NEAR(s.D(1, 1), 0.3311, 2e-3 * 0.3311) << "D22";
  EXPECT_NEAR(s.D(0, 1), 0.03018, 2e-3 * 0.03018) << "D12";
  EXPECT_NEAR(s.D(2, 2), 0.07469, 2e-3 * 0.07469) << "D66";
  expect_matrix_near(s.A, A, 1e-12, "A");
  expect_matrix_near(s.D, D, 1e-12, "D");
  EXPECT_LT(s.B.cwiseAbs().maxCoeff(), 1e-9 * s.A(0, 0) * t) << "B of a symmetric laminate";
  EXPECT_NEAR(s.mass, 1600 * 4 * t, 1e-12) << "ρ t";
  EXPECT_NEAR(s.S(0, 0), 5.0 / 6 * (2 * t * 7.17e9 + 2 * t * 3.5e9), 1e-6 * s.S(0, 0)) << "5/6 Σ G1z t";
  std::cout << "[laminate] [0/90]s: A11 " << s.A(0, 0) << ", A12 " << s.A(0, 1) << ", A66 " << s.A(2, 2) << ", D11 "
            << s.D(0, 0) << ", D22 " << s.D(1, 1) << ", D12 " << s.D(0, 1) << ", D66 " << s.D(2, 2) << "\n";
}

// [0/90] (unsymmetric, Z0 = −t): B11 = ½ t² (Q22 − Q11) = −B22, B12 = B66 = 0.
TEST(LaminateAbd, UnsymmetricCrossPlyCouplesMembraneAndBending) {
  auto m = read(kMat8 + "PCOMP,11\n,8,1.25-4,0.,,8,1.25-4,90.\n");
  core::ShellSection s = core::pcomp_section(m, m.composite_props.at(11), 0.0);
  Eigen::Matrix3d Q = core::plane_stress_stiffness(m, 8, {}, "MAT8", 8);
  double b11 = 0.5 * kPly * kPly * (Q(1, 1) - Q(0, 0));
  EXPECT_NEAR(s.B(0, 0), b11, 1e-9 * std::abs(b11));
  EXPECT_NEAR(s.B(1, 1), -b11, 1e-9 * std::abs(b11));
  EXPECT_LT(std::abs(s.B(0, 1)) + std::abs(s.B(2, 2)), 1e-9 * std::abs(b11));
  // Z0 given: the laminate sits above the reference plane; the same as offsetting by t.
  auto m2 = read(kMat8 + "PCOMP,12,0.\n,8,1.25-4,0.,,8,1.25-4,90.\n");
  core::ShellSection up = core::pcomp_section(m2, m2.composite_props.at(12), 0.0);
  core::ShellSection shifted = core::offset_section(s, kPly);
  expect_matrix_near(up.B, shifted.B, 1e-9, "B with Z0 = 0");
  expect_matrix_near(up.D, shifted.D, 1e-9, "D with Z0 = 0");
}

// PSHELL: A = T G1, D = (12I/T³) T³/12 G2, S = (TS/T) T G3; ZOFFS moves the reference plane.
TEST(LaminateAbd, PshellSectionAndOffset) {
  auto m = read("MAT1,1,7.+10,,0.3,2700.\nPSHELL,1,1,0.002,1,0.5,1,0.7,0.3\n");
  core::ShellSection s = core::pshell_section(m, m.shell_props.at(1), 0.002, 0.3);
  const double E = 7e10, nu = 0.3, G = E / 2.6, t = 0.002;
  EXPECT_NEAR(s.A(0, 0), E * t / (1 - nu * nu), 1e-9 * s.A(0, 0));
  EXPECT_NEAR(s.A(2, 2), G * t, 1e-9 * s.A(0, 0));
  EXPECT_NEAR(s.D(0, 0), 0.5 * E * t * t * t / (12 * (1 - nu * nu)), 1e-9 * s.D(0, 0));
  EXPECT_NEAR(s.S(0, 0), 0.7 * G * t, 1e-9 * s.S(0, 0));
  EXPECT_NEAR(s.S(0, 1), 0.0, 1e-9 * s.S(0, 0)) << "isotropic: no turn of the axes shows";
  EXPECT_NEAR(s.mass, 2700 * t + 0.3, 1e-12);
  core::ShellSection o = core::offset_section(s, 0.01);
  expect_matrix_near(o.B, 0.01 * s.A, 1e-12, "B' = zA");
  expect_matrix_near(o.D, s.D + 1e-4 * s.A, 1e-12, "D' = D + z²A");
  auto m2 = read("MAT1,1,7.+10,,0.3\nPSHELL,1,1,0.002\n");
  EXPECT_FALSE(core::pshell_section(m2, m2.shell_props.at(1), 0.002, 0).has_bending) << "MID2 blank: membrane only";
}

// One isotropic ply in a PCOMP is the PSHELL of the same thickness (TS/T = 5/6).
TEST(LaminateElement, SingleIsotropicPlyPcompEqualsPshell) {
  std::string grids = "GRID,1,,0.,0.,0.\nGRID,2,,1.2,0.1,0.05\nGRID,3,,1.,1.,0.\nGRID,4,,-0.1,0.9,-0.05\n";
  auto a = read("MAT1,1,7.+10,,0.3,2700.\nPSHELL,1,1,0.01,1,,1,0.8333333333333334\n" + grids + "CQUAD4,1,1,1,2,3,4\n");
  auto b = read("MAT1,1,7.+10,,0.3,2700.\nPCOMP,1\n,1,0.01,0.\n" + grids + "CQUAD4,1,1,1,2,3,4\n");
  for (bool coupled : {false, true}) {
    core::MassOptions mo;
    mo.coupled = coupled;
    auto ka = core::shell_matrices(a, a.shells.at(1), mo), kb = core::shell_matrices(b, b.shells.at(1), mo);
    EXPECT_LT((ka.K - kb.K).norm(), 1e-12 * ka.K.norm()) << "stiffness";
    EXPECT_LT((ka.M - kb.M).norm(), 1e-12 * ka.M.norm()) << "mass";
  }
}

// THETA turns the material: MAT8 (E1, E2) at THETA = 90° is MAT8 (E2, E1) at 0°; MCID the same.
TEST(LaminateElement, MaterialOrientationThetaAndMcid) {
  std::string grids = "GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nGRID,3,,1.1,0.8,0.\nGRID,4,,0.,1.,0.\n"
                      "CORD2R,7,,0.,0.,0.,0.,0.,1.\n,0.,1.,0.\n";  // x axis of CID 7 along basic y (turned 90°)
  const double E1 = 181e9, E2 = 10.3e9, nu12 = 0.28, nu21 = nu12 * E2 / E1;
  std::string m8 = "MAT8,8," + real(E1) + "," + real(E2) + "," + real(nu12) + ",7.17+9,5.+9,3.+9\n";
  std::string m8t = "MAT8,8," + real(E2) + "," + real(E1) + "," + real(nu21) + ",7.17+9,3.+9,5.+9\n";
  auto turned = read(m8 + "PSHELL,1,8,0.01,8,,8\n" + grids + "CQUAD4,1,1,1,2,3,4,90.\n");
  auto by_mcid = read(m8 + "PSHELL,1,8,0.01,8,,8\n" + grids + "CQUAD4,1,1,1,2,3,4,7\n");
  auto swapped = read(m8t + "PSHELL,1,8,0.01,8,,8\n" + grids + "CQUAD4,1,1,1,2,3,4\n");
  core::MassOptions mo;
  auto kt = core::shell_matrices(turned, turned.shells.at(1), mo).K;
  auto km = core::shell_matrices(by_mcid, by_mcid.shells.at(1), mo).K;
  auto ks = core::shell_matrices(swapped, swapped.shells.at(1), mo).K;
  EXPECT_LT((kt - ks).norm(), 1e-9 * ks.norm()) << "THETA = 90";
  EXPECT_LT((km - ks).norm(), 1e-9 * ks.norm()) << "MCID along y";
  auto plain = read(m8 + "PSHELL,1,8,0.01,8,,8\n" + grids + "CQUAD4,1,1,1,2,3,4\n");
  EXPECT_GT((core::shell_matrices(plain, plain.shells.at(1), mo).K - ks).norm(), 1e-3 * ks.norm())
      << "the orientation must matter";
}

// ZOFFS e: a cantilever strip (ν = 0) under an axial tip force P on the grid line bends with the
// moment P e about the offset reference plane: w_tip = P e L² / (2 EI), stretch P L / (EA); a
// transverse tip force (N = 0) bends it as without offset.
TEST(LaminateElement, OffsetCouplesMembraneAndBending) {
  const double L = 1, b = 0.1, t = 0.01, E = 7e10, e = 0.02, P = 100;
  const double EI = E * b * t * t * t / 12, EA = E * b * t;
  std::string s = "MAT1,1,7.+10,,0.\nPSHELL,1,1,0.01,1,,1\n";
  const int n = 20;
  for (int i = 0; i <= n; ++i) {
    s += test::grid(1 + i, {L * i / n, 0, 0}, 0, 0, i == 0 ? "123456" : "");
    s += test::grid(101 + i, {L * i / n, b, 0}, 0, 0, i == 0 ? "123456" : "");
  }
  for (int i = 0; i < n; ++i)
    s += test::card({"CQUAD4", std::to_string(i + 1), "1", std::to_string(1 + i), std::to_string(2 + i),
                     std::to_string(102 + i), std::to_string(101 + i), "", real(e)});
  s += test::force(1, 1 + n, P / 2, {1, 0, 0}) + test::force(1, 101 + n, P / 2, {1, 0, 0});
  s += test::force(2, 1 + n, 0.5, {0, 0, 1}) + test::force(2, 101 + n, 0.5, {0, 0, 1});
  test::StaticRun r = test::solve_static(s, std::nullopt, {1, 2}, "zoffs.bdf");
  ASSERT_TRUE(r.summary.ok) << r.summary.message;
  double w = 0.5 * (r.u(1 + n, 3, 0) + r.u(101 + n, 3, 0));
  double w_ref = P * e * L * L / (2 * EI);
  double u_ref = P * L / EA;  // the grid line also moves by −e θ: u = PL/EA + e · (P e L / EI)
  double u = 0.5 * (r.u(1 + n, 1, 0) + r.u(101 + n, 1, 0));
  double u_full = u_ref + e * (P * e * L / EI);
  std::cout << "[ZOFFS] axial load: w_tip " << w << " (reference " << w_ref << "), u_tip " << u << " (reference "
            << u_full << ")\n";
  EXPECT_NEAR(std::abs(w), w_ref, 0.01 * w_ref) << "tip deflection from the offset";
  EXPECT_NEAR(u, u_full, 0.01 * u_full) << "tip stretch of the grid line";
  double wt = 0.5 * (r.u(1 + n, 3, 1) + r.u(101 + n, 3, 1)), wt_ref = L * L * L / (3 * EI);
  EXPECT_NEAR(wt, wt_ref, 0.01 * wt_ref) << "transverse load: flexrom " << wt << ", beam " << wt_ref;
}

// Simply supported [0/90]s plate (specially orthotropic, D16 = D26 = 0):
// ω² = π⁴/(ρh) (D11 m⁴/a⁴ + 2(D12 + 2D66) m²n²/(a²b²) + D22 n⁴/b⁴).
TEST(LaminatePlate, SimplySupportedCrossPlyFrequency) {
  const double a = 0.2, bb = 0.2;
  std::cout << "[laminate plate] SS [0/90]s 0.2 x 0.2 m, CQUAD4 + PCOMP: ω (rad/s) against the closed form\n";
  for (int n : {16, 32}) {
    std::string s = "PARAM,COUPMASS,1\n" + kMat8 + "PCOMP,10,,,,,,,SYM\n,8,1.25-4,0.,,8,1.25-4,90.\n";
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        std::string ps = (i == 0 || i == n || j == 0 || j == n) ? "1236" : "126";
        s += test::grid(1 + i + (n + 1) * j, {a * i / n, bb * j / n, 0}, 0, 0, ps);
      }
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        int g = 1 + i + (n + 1) * j;
        s += test::card({"CQUAD4", std::to_string(1 + i + n * j), "10", std::to_string(g), std::to_string(g + 1),
                         std::to_string(g + n + 2), std::to_string(g + n + 1)});
      }
    auto model = read(s);
    core::ShellSection sec = core::pcomp_section(model, model.composite_props.at(10), 0.0);
    const auto& D = sec.D;
    std::vector<std::pair<double, std::string>> exact;
    for (int mm = 1; mm <= 3; ++mm)
      for (int nn = 1; nn <= 3; ++nn) {
        double p = mm / a, q = nn / bb;
        double w2 = std::pow(pi, 4) / sec.mass *
                    (D(0, 0) * std::pow(p, 4) + 2 * (D(0, 1) + 2 * D(2, 2)) * p * p * q * q + D(1, 1) * std::pow(q, 4));
        exact.emplace_back(std::sqrt(w2), "(" + std::to_string(mm) + "," + std::to_string(nn) + ")");
      }
    std::sort(exact.begin(), exact.end());
    core::ModalAnalysisOptions opt;
    opt.n_modes = 3;
    auto an = core::run_modes(model, opt);
    ASSERT_TRUE(an.summary.converged) << an.summary.message;
    for (long k = 0; k < 3; ++k) {
      double w = std::sqrt(an.modes.eigenvalues[k]), ref = exact[size_t(k)].first;
      std::cout << "  " << n << "x" << n << " mode " << exact[size_t(k)].second << ": reference " << ref << ", flexrom "
                << w << ", error " << 100 * (w - ref) / ref << "%\n";
      if (n == 32) {
        EXPECT_NEAR(w, ref, 0.01 * ref) << "mode " << exact[size_t(k)].second << ": flexrom " << w << ", CLT " << ref;
      }
    }
  }
}

// MAT2 holding the plane-stress matrix of a MAT1 (and its G as MID3 shear) gives the same element.
TEST(LaminateElement, Mat2EqualsTheEquivalentMat1) {
  const double E = 7e10, nu = 0.3, c = E / (1 - nu * nu), G = E / (2 * (1 + nu));
  std::string grids = "GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nGRID,3,,1.1,0.8,0.1\nGRID,4,,0.,1.,0.\n"
                      "CQUAD4,1,1,1,2,3,4,25.\n";
  std::string mat2 = "MAT2,1," + real(c) + "," + real(nu * c) + ",0.," + real(c) + ",0.," + real(G) + ",2700.\n";
  std::string mat2_shear = "MAT2,2," + real(G) + ",0.,0.," + real(G) + ",0.,0.\n";
  auto a = read("MAT1,1,7.+10,,0.3,2700.\nPSHELL,1,1,0.01,1,,1\n" + grids);
  auto b = read(mat2 + mat2_shear + "PSHELL,1,1,0.01,1,,2\n" + grids);
  core::MassOptions mo;
  auto ka = core::shell_matrices(a, a.shells.at(1), mo), kb = core::shell_matrices(b, b.shells.at(1), mo);
  EXPECT_LT((ka.K - kb.K).norm(), 1e-9 * ka.K.norm());
  EXPECT_LT((ka.M - kb.M).norm(), 1e-12 * ka.M.norm());
}
