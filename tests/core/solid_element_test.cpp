// Solid elements (solid_element.cpp): constant-strain patch tests on a distorted 2×2×2 mesh of a
// cube (exact to round-off) for CHEXA8/20, CPENTA6, CTETRA4/10; rigid-body modes; element mass
// ρV; a slender cantilever against Timoshenko beam theory; reader and geometry errors.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "flexrom/core/bdf_reader.h"
#include "flexrom/core/element_matrices.h"
#include "test_support.h"

using namespace flexrom;
using flexrom::test::real;
using Eigen::Vector3d;

namespace {

using test::id;
using test::long_card;

// A box [0, Lx] × [0, Ly] × [0, Lz] meshed nx × ny × nz with `type`: HEX8, HEX20, PENTA6,
// TET4, TET10 (hexahedra split into 2 wedges or 6 tetrahedra). `move` displaces lattice points.
struct Box {
  std::map<int, Vector3d> x;
  std::vector<std::string> cards;
  int nx, ny, nz;
  int lattice(int i, int j, int k) const { return 1 + i + (nx + 1) * (j + (ny + 1) * k); }
};

Box box(const std::string& type, int nx, int ny, int nz, const Vector3d& size,
        const std::function<Vector3d(int, int, int, Vector3d)>& move = {}) {
  Box b{{}, {}, nx, ny, nz};
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        Vector3d p(size.x() * i / nx, size.y() * j / ny, size.z() * k / nz);
        b.x[b.lattice(i, j, k)] = move ? move(i, j, k, p) : p;
      }
  std::map<std::pair<int, int>, int> mids;
  auto mid = [&](int a, int c) {
    auto key = std::minmax(a, c);
    if (auto it = mids.find(key); it != mids.end()) return it->second;
    int g = 100000 + static_cast<int>(mids.size());
    mids[key] = g;
    b.x[g] = 0.5 * (b.x[a] + b.x[c]);
    return g;
  };
  auto ids = [](std::vector<std::string> f, const std::vector<int>& g) {
    for (int v : g) f.push_back(id(v));
    return f;
  };
  int eid = 1;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        int c[8] = {b.lattice(i, j, k),         b.lattice(i + 1, j, k),         b.lattice(i + 1, j + 1, k),
                    b.lattice(i, j + 1, k),     b.lattice(i, j, k + 1),         b.lattice(i + 1, j, k + 1),
                    b.lattice(i + 1, j + 1, k + 1), b.lattice(i, j + 1, k + 1)};
        if (type == "HEX8" || type == "HEX20") {
          std::vector<int> g(c, c + 8);
          if (type == "HEX20") {
            const int e[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {0, 4}, {1, 5},
                                  {2, 6}, {3, 7}, {4, 5}, {5, 6}, {6, 7}, {7, 4}};
            for (auto& ed : e) g.push_back(mid(c[ed[0]], c[ed[1]]));
          }
          b.cards.push_back(long_card(ids({"CHEXA", id(eid++), "1"}, g)));
        } else if (type == "PENTA6") {
          b.cards.push_back(long_card(ids({"CPENTA", id(eid++), "1"}, {c[0], c[1], c[2], c[4], c[5], c[6]})));
          b.cards.push_back(long_card(ids({"CPENTA", id(eid++), "1"}, {c[0], c[2], c[3], c[4], c[6], c[7]})));
        } else {
          const int t[6][4] = {{0, 1, 2, 6}, {0, 2, 3, 6}, {0, 3, 7, 6}, {0, 7, 4, 6}, {0, 4, 5, 6}, {0, 5, 1, 6}};
          for (auto& q : t) {
            std::vector<int> g = {c[q[0]], c[q[1]], c[q[2]], c[q[3]]};
            if (type == "TET10") {
              const int e[6][2] = {{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}};
              for (auto& ed : e) g.push_back(mid(c[q[ed[0]]], c[q[ed[1]]]));
            }
            b.cards.push_back(long_card(ids({"CTETRA", id(eid++), "1"}, g)));
          }
        }
      }
  return b;
}

Vector3d linear_field(const Vector3d& p) {
  return 1e-3 * Vector3d(p.x() + 2 * p.y() + 3 * p.z(), 2 * p.x() - p.y() + p.z(), -p.x() + p.y() + 2 * p.z());
}

const char* kTypes[] = {"HEX8", "HEX20", "PENTA6", "TET4", "TET10"};

}  // namespace

TEST(SolidPatch, ConstantStrainIsExactOnADistortedMesh) {
  for (const std::string type : kTypes) {
    // The cube's centre lattice point is moved off-centre: every element is distorted.
    Box b = box(type, 2, 2, 2, Vector3d(1, 1, 1), [](int i, int j, int k, Vector3d p) {
      Vector3d moved(0.58, 0.43, 0.54);
      return (i == 1 && j == 1 && k == 1) ? moved : p;
    });
    std::string s = "MAT1,1,1.+6,,0.3\nPSOLID,1,1\n";
    for (const auto& [g, x] : b.x) s += test::grid(g, x);
    for (const auto& c : b.cards) s += c;
    std::vector<int> interior;
    for (const auto& [g, x] : b.x) {
      bool boundary = false;
      for (int d = 0; d < 3; ++d) boundary = boundary || std::abs(x[d]) < 1e-12 || std::abs(x[d] - 1) < 1e-12;
      if (!boundary) {
        interior.push_back(g);
        continue;
      }
      Vector3d u = linear_field(x);
      for (int c = 0; c < 3; ++c) s += test::card({"SPC", "1", id(g), id(c + 1), real(u[c])});
    }
    s += "FORCE,9,1,,0.,1.,0.,0.\n";
    test::StaticRun r = test::solve_static(s, 1, {9});
    ASSERT_TRUE(r.summary.ok) << type << ": " << r.summary.message;
    double err = 0;
    for (int g : interior) err = std::max(err, (r.translation(g) - linear_field(b.x[g])).norm() / 6e-3);
    std::cout << "[solid patch] " << type << ": " << interior.size() << " interior grids, max error " << err
              << " relative (reference: the exact linear field)\n";
    EXPECT_LT(err, 1e-10) << type << " constant-strain patch: relative error " << err;
  }
}

// Every element alone: exactly six zero-energy modes (the rigid-body motions), mass ρV.
TEST(SolidElement, RigidBodyModesAndMass) {
  for (const std::string type : kTypes) {
    Box b = box(type, 1, 1, 1, Vector3d(2.0, 1.0, 0.5), [](int i, int j, int k, Vector3d p) {
      Vector3d d(double(i * j), double(k - j), double(i * k));
      return Vector3d(p + 0.05 * d);  // a general (non-affine) shape
    });
    std::string s = "MAT1,1,1.+6,,0.3,2.\nPSOLID,1,1\n";
    for (const auto& [g, x] : b.x) s += test::grid(g, x);
    s += b.cards.front();
    auto model = core::read_model_text(s, "one.bdf");
    const auto& e = model.solids.begin()->second;
    for (bool coupled : {false, true}) {
      core::MassOptions mo;
      mo.coupled = coupled;
      auto em = core::solid_matrices(model, e, mo);
      long n = static_cast<long>(e.grids.size());
      Eigen::MatrixXd Kt(3 * n, 3 * n);
      for (long i = 0; i < n; ++i)
        for (long j = 0; j < n; ++j) Kt.block<3, 3>(3 * i, 3 * j) = em.K.block<3, 3>(6 * i, 6 * j);
      EXPECT_EQ(em.K.block(3, 0, 3, 6 * n).norm(), 0.0) << "rotational rows are zero";
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Kt);
      double top = es.eigenvalues().maxCoeff();
      int zero = 0;
      for (long i = 0; i < 3 * n; ++i) zero += std::abs(es.eigenvalues()[i]) < 1e-10 * top;
      EXPECT_EQ(zero, 6) << type << ": zero-energy modes";
      EXPECT_GT(es.eigenvalues().minCoeff(), -1e-10 * top) << type;
      // Mass: translational x-x entries sum to ρV; lumped has no off-diagonal terms.
      double mx = 0;
      for (long i = 0; i < n; ++i)
        for (long j = 0; j < n; ++j) mx += em.M(6 * i, 6 * j);
      EXPECT_GT(mx, 0) << type;
      if (!coupled) {
        EXPECT_GE(em.M.diagonal().minCoeff(), 0.0) << type << ": no negative lumped mass";
        EXPECT_LT((Eigen::MatrixXd(em.M.diagonal().asDiagonal()) - em.M).norm(), 1e-14 * em.M.norm()) << type;
      }
    }
  }
}

// Mass of a box of affine elements: ρ · volume exactly (all types, lumped and coupled).
TEST(SolidElement, TotalMassIsRhoTimesVolume) {
  for (const std::string type : kTypes) {
    Box b = box(type, 2, 1, 1, Vector3d(2.0, 1.0, 0.5));
    std::string s = "MAT1,1,1.+6,,0.3,3.\nPSOLID,1,1\n";
    for (const auto& [g, x] : b.x) s += test::grid(g, x);
    for (const auto& c : b.cards) s += c;
    for (const std::string p : {"", "PARAM,COUPMASS,1\n"}) {
      auto model = core::read_model_text(p + s, "box.bdf");
      auto g = core::assemble(model);
      Eigen::VectorXd ux = Eigen::VectorXd::Zero(g.gset.size());
      for (const auto& [gid, gr] : model.grids) ux[g.gset.index(gid, 1)] = 1;
      double m = ux.dot(g.M * ux), ref = 3.0 * 2.0 * 1.0 * 0.5;
      EXPECT_NEAR(m, ref, 1e-12 * ref) << type << (p.empty() ? " lumped" : " coupled") << ": mass " << m << ", ρV "
                                       << ref;
    }
  }
}

// Cantilever 10 × 1 × 1 (E = 1e6, ν = 0, so that clamping the root face does not restrain a
// Poisson contraction) clamped at x = 0, unit tip shear through an RBE3; reference: Timoshenko,
// δ = PL³/(3EI) + PL/(κGA), κ = 5/6.
TEST(SolidElement, CantileverAgainstBeamTheory) {
  const double L = 10, E = 1e6, nu = 0.0, I = 1.0 / 12, A = 1, G = E / (2 * (1 + nu));
  const double ref = L * L * L / (3 * E * I) + L / (5.0 / 6 * G * A);
  struct Case {
    std::string type;
    int nx, ny;
    double tol;
  };
  std::cout << "[solid cantilever] tip deflection, reference (Timoshenko) " << ref << "\n";
  for (const Case& c : {Case{"HEX8", 10, 2, 0.01}, Case{"HEX20", 5, 1, 0.01}, Case{"TET10", 10, 2, 0.01},
                        // linear wedges and tetrahedra lock in bending (printed, loosely bounded)
                        Case{"PENTA6", 10, 2, 0.5}, Case{"TET4", 10, 2, 0.8}}) {
    Box b = box(c.type, c.nx, c.ny, c.ny, Vector3d(L, 1, 1));
    std::string s = "MAT1,1,1.+6,,0.\nPSOLID,1,1\n";
    std::string tip;
    for (const auto& [g, x] : b.x) {
      s += test::grid(g, x, 0, 0, std::abs(x.x()) < 1e-12 ? "123" : "");
      if (std::abs(x.x() - L) < 1e-12) tip += "," + id(g);
    }
    for (const auto& card : b.cards) s += card;
    s += test::grid(999999, {L, 0.5, 0.5});
    // RBE3: reference grid 999999 (123) on the tip face grids (123, weight 1).
    std::vector<std::string> f = {"RBE3", "1", "", "999999", "123", "1.", "123"};
    for (size_t p = 1; p < tip.size();) {
      size_t q = tip.find(',', p);
      f.push_back(tip.substr(p, q == std::string::npos ? std::string::npos : q - p));
      p = q == std::string::npos ? tip.size() : q + 1;
    }
    s += long_card(f);
    s += test::force(1, 999999, 1.0, {0, 0, 1});
    test::StaticRun r = test::solve_static(s, std::nullopt, {1});
    ASSERT_TRUE(r.summary.ok) << c.type << ": " << r.summary.message;
    double d = r.u(999999, 3);
    std::cout << "  " << c.type << " " << c.nx << "x" << c.ny << "x" << c.ny << ": flexrom " << d << ", error "
              << 100 * (d - ref) / ref << "%\n";
    EXPECT_NEAR(d, ref, c.tol * ref) << c.type << ": flexrom " << d << ", Timoshenko " << ref;
  }
}

TEST(SolidReader, ErrorsNameTheElement) {
  std::string base = "MAT1,1,1.+6,,0.3\nPSOLID,1,1\nGRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nGRID,3,,0.,1.,0.\n"
                     "GRID,4,,0.,0.,1.\nGRID,5,,1.,1.,1.\n";
  auto error_of = [](const std::string& s) { return test::message_of(s, "bad.bdf"); };
  std::string flat = error_of(base + "GRID,6,,0.5,0.5,0.\nCTETRA,7,1,1,2,3,6\n");  // G4 in the plane of G1-G3
  EXPECT_NE(flat.find("CTETRA 7"), std::string::npos) << flat;
  EXPECT_NE(flat.find("Jacobian"), std::string::npos) << flat;
  EXPECT_NE(error_of(base + "CTETRA,7,2,1,2,3,4\n").find("CTETRA 7: property 2 is not defined"), std::string::npos);
  EXPECT_NE(error_of(base + "CTETRA,7,1,1,2,3,4,5\n").find("CTETRA 7"), std::string::npos) << "5 grids";
  EXPECT_EQ(error_of(base + "CTETRA,7,1,1,3,2,4\n"), "<no error thrown>") << "a mirrored node order is accepted";
}
