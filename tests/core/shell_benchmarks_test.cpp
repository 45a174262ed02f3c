// Shell benchmarks of MacNeal & Harder (1985, "A proposed standard set of problems to test finite
// element accuracy", Finite Elements in Analysis and Design 1, 3–20) and plate vibration
// (Leissa 1969, "Vibration of Plates", NASA SP-160) with CQUAD4 (shell_element.cpp). Each test
// prints a small convergence table (reference, flexrom, error, mesh); the finest mesh must be
// within 1% of the reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include "flexrom/core/analysis.h"
#include "flexrom/core/bdf_reader.h"
#include "test_support.h"

using namespace flexrom;
using flexrom::test::real;
using Eigen::Vector3d;
using std::numbers::pi;

namespace {

std::string id(long i) { return std::to_string(i); }

// Structured nx × ny mesh of CQUAD4 (or CTRIA3, each quad split) on the map (u, v) ∈ [0, 1]² ->
// position; grid (i, j) has id 1 + i + (nx + 1) j; `ps(i, j)` gives its permanent constraints.
struct Mesh {
  int nx = 0, ny = 0;
  int grid(int i, int j) const { return 1 + i + (nx + 1) * j; }
};

std::string structured(const Mesh& m, const std::function<Vector3d(double, double)>& pos,
                       const std::function<std::string(int, int)>& ps, const std::string& card = "CQUAD4") {
  std::string s;
  for (int j = 0; j <= m.ny; ++j)
    for (int i = 0; i <= m.nx; ++i)
      s += test::grid(m.grid(i, j), pos(double(i) / m.nx, double(j) / m.ny), 0, 0, ps(i, j));
  int eid = 1;
  for (int j = 0; j < m.ny; ++j)
    for (int i = 0; i < m.nx; ++i) {
      int a = m.grid(i, j), b = m.grid(i + 1, j), c = m.grid(i + 1, j + 1), d = m.grid(i, j + 1);
      if (card == "CQUAD4") {
        s += test::card({"CQUAD4", id(eid++), "1", id(a), id(b), id(c), id(d)});
      } else {
        s += test::card({"CTRIA3", id(eid++), "1", id(a), id(b), id(c)});
        s += test::card({"CTRIA3", id(eid++), "1", id(a), id(c), id(d)});
      }
    }
  return s;
}

void print_row(const std::string& what, const std::string& mesh, double ref, double value) {
  std::cout << "  " << std::left << std::setw(34) << what << std::setw(10) << mesh << " reference " << std::setw(12)
            << ref << " flexrom " << std::setw(12) << value << " error " << std::showpos << std::setprecision(3)
            << 100 * (value - ref) / ref << "%" << std::noshowpos << std::setprecision(6) << "\n";
}

// ---- Scordelis–Lo roof: R = 25, L = 50, t = 0.25, E = 4.32e8, ν = 0, 90 per unit area of
// gravity, 40° half-angle, diaphragm ends. Quarter model: x ∈ [0, 25] (x = 0 mid-span), φ from
// the crown (0) to the free edge (40°); y = R sin φ, z = R cos φ. Reference: vertical
// displacement at the mid-side of the free edge 0.3024 (MacNeal–Harder).
double scordelis_lo(int n, const std::string& card = "CQUAD4") {
  const double R = 25, L = 50, phi = 40 * pi / 180;
  Mesh m{n, n};
  auto pos = [&](double u, double v) {
    return Vector3d(u * L / 2, R * std::sin(v * phi), R * std::cos(v * phi));
  };
  auto ps = [&](int i, int j) {
    std::string c;
    if (i == 0) c += "156";       // x = 0: symmetry
    if (i == m.nx) c += "234";    // diaphragm: u_y = u_z = 0 (θx = 0)
    if (j == 0) c += "246";       // crown: symmetry about y = 0
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
    return c;
  };
  // 90 per unit area as gravity on ρ t = 90 (consistent loads: COUPMASS).
  std::string s = "PARAM,COUPMASS,1\nMAT1,1,4.32+8,,0.,360.\nPSHELL,1,1,0.25,1,,1\nGRAV,1,,1.,0.,0.,-1.\n";
  s += structured(m, pos, ps, card);
  test::StaticRun r = test::solve_static(s, std::nullopt, {1}, "scordelis_lo.bdf");
  EXPECT_TRUE(r.summary.ok) << r.summary.message;
  return -r.u(m.grid(0, n), 3);
}

// ---- Pinched cylinder with end diaphragms: R = 300, L = 600, t = 3, E = 3e6, ν = 0.3, two
// opposite loads P = 1 at mid-length. Octant: x ∈ [0, 300] (x = 0 mid-length), φ ∈ [0, 90°]
// from the loaded point; reference radial displacement under the load 1.8248e-5.
double pinched_cylinder(int n) {
  const double R = 300, L = 600;
  Mesh m{n, n};
  auto pos = [&](double u, double v) {
    return Vector3d(u * L / 2, R * std::sin(v * pi / 2), R * std::cos(v * pi / 2));
  };
  auto ps = [&](int i, int j) {
    std::string c;
    if (i == 0) c += "156";
    if (i == m.nx) c += "234";
    if (j == 0) c += "246";
    if (j == m.ny) c += "345";
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
    return c;
  };
  std::string s = "MAT1,1,3.+6,,0.3\nPSHELL,1,1,3.,1,,1\n";
  s += structured(m, pos, ps);
  s += test::force(1, m.grid(0, 0), 0.25, {0, 0, -1});  // a quarter of P on the octant
  test::StaticRun r = test::solve_static(s, std::nullopt, {1}, "pinched_cylinder.bdf");
  EXPECT_TRUE(r.summary.ok) << r.summary.message;
  return -r.u(m.grid(0, 0), 3);
}

// ---- Twisted beam: L = 12, width 1.1, t = 0.32, 90° twist, E = 29e6, ν = 0.22, clamped root;
// unit tip load in the tip's width direction (in-plane, reference 5.424e-3) and normal to it
// (out-of-plane, 1.754e-3); the tip load is shared by the tip grids and their mean displacement
// along the load is compared. Root width along y, tip width along z.
std::pair<double, double> twisted_beam(int nl, int nw, double twist = pi / 2, const std::string& card = "CQUAD4",
                                       double beta0 = 0, const std::string& extra = "") {
  const double L = 12, w = 1.1;
  Mesh m{nl, nw};
  auto pos = [&](double u, double v) {
    double beta = beta0 + u * twist, s = (v - 0.5) * w;
    return Vector3d(u * L, s * std::cos(beta), s * std::sin(beta));
  };
  auto ps = [&](int i, int) { return i == 0 ? std::string("123456") : std::string(); };
  std::string s = extra + "MAT1,1,29.+6,,0.22\nPSHELL,1,1,0.32,1,,1\n";
  s += structured(m, pos, ps, card);
  for (int j = 0; j <= nw; ++j) {
    s += test::force(1, m.grid(nl, j), 1.0 / (nw + 1), {0, 0, 1});  // in-plane at the tip
    s += test::force(2, m.grid(nl, j), 1.0 / (nw + 1), {0, 1, 0});  // out-of-plane
  }
  test::StaticRun r = test::solve_static(s, std::nullopt, {1, 2}, "twisted_beam.bdf");
  EXPECT_TRUE(r.summary.ok) << r.summary.message;
  double in = 0, out = 0;
  for (int j = 0; j <= nw; ++j) {
    in += r.u(m.grid(nl, j), 3, 0) / (nw + 1);
    out += r.u(m.grid(nl, j), 2, 1) / (nw + 1);
  }
  return {in, out};
}

// Lowest frequencies (rad/s) of a flat a × b plate in the x-y plane; membrane and drilling DOFs
// held at every grid (they do not couple with bending on a flat plate).
std::vector<double> plate_omegas(int nx, int ny, double a, double b, const std::string& bulk_props,
                                 const std::function<std::string(int, int)>& bending_ps, int modes,
                                 const std::string& card = "CQUAD4") {
  Mesh m{nx, ny};
  auto pos = [&](double u, double v) { return Vector3d(u * a, v * b, 0); };
  auto ps = [&](int i, int j) {
    std::string c = "126" + bending_ps(i, j);
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
    return c;
  };
  std::string s = bulk_props + structured(m, pos, ps, card);
  auto model = core::read_model_text(s, "plate.bdf");
  core::ModalAnalysisOptions opt;
  opt.n_modes = modes;
  auto an = core::run_modes(model, opt);
  EXPECT_TRUE(an.summary.converged) << an.summary.message;
  std::vector<double> w;
  for (long k = 0; k < an.modes.size(); ++k) w.push_back(std::sqrt(std::max(0.0, an.modes.eigenvalues[k])));
  return w;
}

}  // namespace

TEST(ShellBenchmarks, ScordelisLoRoof) {
  const double ref = 0.3024;
  std::cout << "[Scordelis-Lo roof] vertical displacement at the mid-side of the free edge (MacNeal-Harder)\n";
  double last = 0;
  for (int n : {4, 8, 16}) {
    last = scordelis_lo(n);
    print_row("CQUAD4", std::to_string(n) + "x" + std::to_string(n), ref, last);
  }
  EXPECT_NEAR(last, ref, 0.01 * ref) << "16x16 CQUAD4: flexrom " << last << ", reference " << ref;
  double tri = 0;
  for (int n : {8, 16, 32}) {
    tri = scordelis_lo(n, "CTRIA3");
    print_row("CTRIA3", std::to_string(n) + "x" + std::to_string(n) + "x2", ref, tri);
  }
  EXPECT_NEAR(tri, ref, 0.01 * ref) << "32x32x2 CTRIA3: flexrom " << tri << ", reference " << ref;
}

TEST(ShellBenchmarks, PinchedCylinderWithDiaphragms) {
  const double ref = 1.8248e-5;
  std::cout << "[pinched cylinder] radial displacement under the load (MacNeal-Harder)\n";
  double last = 0;
  for (int n : {8, 16, 32, 48}) {
    last = pinched_cylinder(n);
    print_row("CQUAD4", std::to_string(n) + "x" + std::to_string(n), ref, last);
  }
  EXPECT_NEAR(last, ref, 0.01 * ref) << "48x48 CQUAD4: flexrom " << last << ", reference " << ref;
}

TEST(ShellBenchmarks, TwistedBeam) {
  const double ref_in = 5.424e-3, ref_out = 1.754e-3;
  std::cout << "[twisted beam] tip displacement along the load (MacNeal-Harder)\n";
  std::pair<double, double> r;
  for (auto [nl, nw] : {std::pair{12, 2}, std::pair{24, 4}, std::pair{48, 8}}) {
    r = twisted_beam(nl, nw);
    std::string mesh = std::to_string(nl) + "x" + std::to_string(nw);
    print_row("CQUAD4 in-plane load", mesh, ref_in, r.first);
    print_row("CQUAD4 out-of-plane load", mesh, ref_out, r.second);
  }
  EXPECT_NEAR(r.first, ref_in, 0.01 * ref_in) << "in-plane: flexrom " << r.first << ", reference " << ref_in;
  EXPECT_NEAR(r.second, ref_out, 0.01 * ref_out) << "out-of-plane: flexrom " << r.second << ", reference " << ref_out;
}

// In-plane bending of a straight strip (the twisted beam's strip at twist 0, load along y) with
// CTRIA3: the constant-strain triangle locks here; Allman's membrane (shell_element.cpp) bends.
// Reference: Timoshenko beam, P L³/(3 E I) + P L/(k G A), plane-stress shear coefficient
// k = 10(1 + ν)/(12 + 11ν).
TEST(ShellBenchmarks, InPlaneBendingWithTriangles) {
  const double E = 29e6, nu = 0.22, t = 0.32, w = 1.1, L = 12, G = E / (2 * (1 + nu));
  const double I = t * w * w * w / 12, k = 10 * (1 + nu) / (12 + 11 * nu);
  const double ref = L * L * L / (3 * E * I) + L / (k * G * t * w);
  std::cout << "[straight strip, in-plane tip load] tip displacement against Timoshenko beam theory\n";
  double last = 0;
  for (auto [nl, nw] : {std::pair{12, 2}, std::pair{24, 4}, std::pair{48, 8}, std::pair{96, 16}}) {
    last = twisted_beam(nl, nw, 0.0, "CTRIA3").second;
    print_row("CTRIA3", std::to_string(nl) + "x" + std::to_string(nw) + "x2", ref, last);
  }
  EXPECT_NEAR(last, ref, 0.01 * ref) << "96x16x2 CTRIA3: flexrom " << last << ", reference " << ref;
}

// Simply supported square plate: ω_mn = π² (m²/a² + n²/b²) √(D/(ρh)), D = E h³ / (12 (1 − ν²)).
TEST(ShellBenchmarks, SimplySupportedPlateFrequencies) {
  const double a = 1, b = 1, h = 0.01, E = 2e11, nu = 0.3, rho = 7800;
  const double D = E * h * h * h / (12 * (1 - nu * nu)), c = std::sqrt(D / (rho * h));
  std::vector<double> exact;
  for (int mm = 1; mm <= 4; ++mm)
    for (int nn = 1; nn <= 4; ++nn) exact.push_back(pi * pi * (mm * mm / (a * a) + nn * nn / (b * b)) * c);
  std::sort(exact.begin(), exact.end());
  exact.resize(6);  // (1,1), (1,2), (2,1), (2,2), (1,3), (3,1)
  std::string props = "MAT1,1,2.+11,,0.3,7800.\nPSHELL,1,1,0.01,1,,1\n";
  std::cout << "[simply supported plate] ω (rad/s) against the series solution\n";
  for (const std::string mass : {"PARAM,COUPMASS,1\n", ""}) {
    for (int n : {8, 16, 32}) {
      auto ss = [&](int i, int j) { return (i == 0 || i == n || j == 0 || j == n) ? std::string("3") : std::string(); };
      auto w = plate_omegas(n, n, a, b, mass + props, ss, 6);
      ASSERT_EQ(w.size(), 6u);
      for (size_t k = 0; k < 6; ++k) {
        print_row(std::string(mass.empty() ? "lumped" : "coupled") + " mode " + std::to_string(k + 1),
                  std::to_string(n) + "x" + std::to_string(n), exact[k], w[k]);
        if (n == 32) {
          EXPECT_NEAR(w[k], exact[k], 0.01 * exact[k])
              << "mode " << k + 1 << " (" << (mass.empty() ? "lumped" : "coupled") << "): flexrom " << w[k]
              << ", series " << exact[k];
        }
      }
    }
  }
}

// The same plate with CTRIA3 (MITC3 bending; each quad split along a diagonal), coupled mass.
TEST(ShellBenchmarks, SimplySupportedPlateFrequenciesWithTriangles) {
  const double a = 1, h = 0.01, E = 2e11, nu = 0.3, rho = 7800;
  const double D = E * h * h * h / (12 * (1 - nu * nu)), c = std::sqrt(D / (rho * h));
  const double exact[3] = {2 * pi * pi * c, 5 * pi * pi * c, 5 * pi * pi * c};
  std::string props = "PARAM,COUPMASS,1\nMAT1,1,2.+11,,0.3,7800.\nPSHELL,1,1,0.01,1,,1\n";
  std::cout << "[simply supported plate, CTRIA3] ω (rad/s) against the series solution\n";
  for (int n : {8, 16, 32}) {
    auto ss = [&](int i, int j) { return (i == 0 || i == n || j == 0 || j == n) ? std::string("3") : std::string(); };
    auto w = plate_omegas(n, n, a, a, props, ss, 3, "CTRIA3");
    ASSERT_EQ(w.size(), 3u);
    for (size_t k = 0; k < 3; ++k) {
      print_row("coupled mode " + std::to_string(k + 1), std::to_string(n) + "x" + std::to_string(n) + "x2", exact[k],
                w[k]);
      if (n == 32) {
        EXPECT_NEAR(w[k], exact[k], 0.01 * exact[k]) << "CTRIA3 mode " << k + 1 << ": " << w[k] << " vs " << exact[k];
      }
    }
  }
}

// Square cantilever plate (clamped along x = 0), ν = 0.3: λ = ω a² √(ρh/D) from Leissa (1969),
// Table 4.53: 3.492, 8.525, 21.43, 27.33, 31.11.
TEST(ShellBenchmarks, CantileverPlateFrequencies) {
  const double a = 1, h = 0.01, E = 2e11, nu = 0.3, rho = 7800;
  const double D = E * h * h * h / (12 * (1 - nu * nu));
  const double leissa[5] = {3.492, 8.525, 21.43, 27.33, 31.11};
  std::string props = "PARAM,COUPMASS,1\nMAT1,1,2.+11,,0.3,7800.\nPSHELL,1,1,0.01,1,,1\n";
  std::cout << "[cantilever plate] λ = ω a² √(ρh/D) against Leissa\n";
  for (int n : {8, 16}) {
    auto clamp = [&](int i, int) { return i == 0 ? std::string("345") : std::string(); };
    auto w = plate_omegas(n, n, a, a, props, clamp, 5);
    ASSERT_EQ(w.size(), 5u);
    for (size_t k = 0; k < 5; ++k) {
      double lam = w[k] * a * a * std::sqrt(rho * h / D);
      print_row("mode " + std::to_string(k + 1), std::to_string(n) + "x" + std::to_string(n), leissa[k], lam);
      if (n == 16) {
        EXPECT_NEAR(lam, leissa[k], 0.01 * leissa[k])
            << "mode " << k + 1 << ": flexrom " << lam << ", Leissa " << leissa[k];
      }
    }
  }
}
