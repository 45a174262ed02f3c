// rom::LoadTransfer (METHODS.md §5, [GAP] §2, §4.2). Oracles: the equivalence conditions summed
// in long double (force, and moment about three points), the minimum-energy solution of the full
// KKT system (an independent formulation of the same minimization), and the symmetry of a ring
// configuration (shares must fall with distance).
#include "flexrom/rom/load_transfer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

#include "core/test_support.h"
#include "flexrom/rom/load_history.h"
#include "flexrom/rom/synthetic_flap_loads.h"

namespace flexrom::rom {
namespace {

using L3 = Eigen::Matrix<long double, 3, 1>;

L3 ld(const Eigen::RowVector3d& v) {
  return L3((long double)v(0), (long double)v(1), (long double)v(2));
}

// Worst relative force error and moment errors about three points (defined as in load_history.h:
// |ΔF| / Σ|P_A|, |ΔM| / Σ|r_A − q||P_A|), sums in long double.
struct Errors {
  double force = 0, force_vs_resultant = 0;
  std::array<double, 3> moment{0, 0, 0};
};

const std::array<Eigen::RowVector3d, 3> kPoints = {Eigen::RowVector3d(0, 0, 0),
                                                   Eigen::RowVector3d(12.5, -3.0, 7.0),
                                                   Eigen::RowVector3d(0.4, 2.1, -0.3)};

Errors conservation(const MatrixX3& cells, const MatrixX3& P, const StructuralNodes& nodes,
                    const MatrixX3& F) {
  Errors e;
  L3 Fc = L3::Zero(), Fn = L3::Zero();
  long double scale = 0;
  for (long A = 0; A < cells.rows(); ++A) {
    Fc += ld(P.row(A));
    scale += ld(P.row(A)).norm();
  }
  for (long j = 0; j < nodes.size(); ++j) Fn += ld(F.row(j));
  e.force = double((Fn - Fc).norm() / scale);
  e.force_vs_resultant = double((Fn - Fc).norm() / Fc.norm());
  for (size_t k = 0; k < 3; ++k) {
    L3 q = ld(kPoints[k]), Mc = L3::Zero(), Mn = L3::Zero();
    long double ms = 0;
    for (long A = 0; A < cells.rows(); ++A) {
      L3 arm = ld(cells.row(A)) - q;
      Mc += arm.cross(ld(P.row(A)));
      ms += arm.norm() * ld(P.row(A)).norm();
    }
    for (long j = 0; j < nodes.size(); ++j) Mn += (ld(nodes.xyz.row(j)) - q).cross(ld(F.row(j)));
    e.moment[k] = double((Mn - Mc).norm() / ms);
  }
  return e;
}

MatrixX3 random_points(std::mt19937_64& rng, long n, const Eigen::RowVector3d& lo,
                       const Eigen::RowVector3d& hi) {
  std::uniform_real_distribution<double> u(0, 1);
  MatrixX3 x(n, 3);
  for (long i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) x(i, d) = lo(d) + (hi(d) - lo(d)) * u(rng);
  return x;
}

StructuralNodes make_nodes(const MatrixX3& xyz) {
  StructuralNodes n;
  n.xyz = xyz;
  for (long i = 0; i < xyz.rows(); ++i) n.id.push_back(100 + i);
  return n;
}

// Minimum of ½ Σ c_j P_j² subject to Σ P_j = 1, Σ P_j a_j = a_A, Σ P_j b_j = b_A, solved as the
// full (n + 3) KKT system [diag(c) Bᵀ; B 0] [P; −λ] = [0; e] — not the reduced 3×3 system the code
// uses.
Eigen::VectorXd kkt_share(const MatrixX3& nodes, const Eigen::RowVector3d& cell, int d, double ej,
                          double k) {
  const long n = nodes.rows();
  const int a = (d + 1) % 3, b = (d + 2) % 3;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + 3, n + 3);
  Eigen::VectorXd r = Eigen::VectorXd::Zero(n + 3);
  for (long j = 0; j < n; ++j) {
    double L = (nodes.row(j) - cell).norm();
    K(j, j) = L * L * L / (3 * ej) + (std::isinf(k) ? 0.0 : 1.0 / k);
    Eigen::Vector3d c(1.0, nodes(j, a), nodes(j, b));
    K.block(n, j, 3, 1) = c;
    K.block(j, n, 1, 3) = c.transpose();
  }
  r.tail<3>() << 1.0, cell(a), cell(b);
  return Eigen::VectorXd(K.fullPivLu().solve(r)).head(n);
}

TEST(LoadTransfer, DefaultsAreThePapers) {
  TransferOptions o;
  EXPECT_DOUBLE_EQ(3 * o.ej, 1.0);
  EXPECT_DOUBLE_EQ(o.k, 1.0);
  EXPECT_TRUE(o.components[0] && o.components[1] && o.components[2])
      << "the spanwise component is kept by default";
  EXPECT_EQ(o.method, TransferOptions::Method::SpringBeam);
}

TEST(LoadTransfer, OptionsValidate) {
  TransferOptions o;
  o.ej = 0;
  EXPECT_THROW(o.validate(), InputError);
  o = {};
  o.k = -1;
  EXPECT_THROW(LoadTransfer{o}, InputError);
  o = {};
  o.components = {false, false, false};
  EXPECT_THROW(o.validate(), InputError);
  EXPECT_THROW(parse_method("spline"), InputError);
  EXPECT_EQ(parse_method("rbf"), TransferOptions::Method::Rbf);
}

// Random clouds, two length scales (metres and millimetres: in mm the weights 1/(L³ + 1) span nine
// orders of magnitude), forces of random direction with a mean part.
TEST(LoadTransfer, RandomCloudsConserveForceAndMomentAboutThreePoints) {
  std::mt19937_64 rng(42);
  Errors worst;
  for (double scale : {1.0, 1000.0}) {
    for (int trial = 0; trial < 3; ++trial) {
      StructuralNodes nodes =
          make_nodes(random_points(rng, 12 + 10 * trial, Eigen::RowVector3d(-1, 0, -0.5) * scale,
                                   Eigen::RowVector3d(2, 5, 0.5) * scale));
      MatrixX3 cells = random_points(rng, 400, Eigen::RowVector3d(-2, -1, -1) * scale,
                                     Eigen::RowVector3d(3, 6, 1) * scale);
      TransferMatrix T = LoadTransfer().build(nodes, cells);
      for (int step = 0; step < 3; ++step) {
        MatrixX3 P = random_points(rng, cells.rows(), Eigen::RowVector3d(-1, -1, -0.5),
                                   Eigen::RowVector3d(2, 1, 3));
        MatrixX3 F = T.apply(P);
        Errors e = conservation(cells, P, nodes, F);
        worst.force = std::max(worst.force, e.force);
        worst.force_vs_resultant = std::max(worst.force_vs_resultant, e.force_vs_resultant);
        for (size_t k = 0; k < 3; ++k) worst.moment[k] = std::max(worst.moment[k], e.moment[k]);
        EXPECT_LT(e.force, 1e-12) << "scale " << scale << " trial " << trial;
        for (size_t k = 0; k < 3; ++k)
          EXPECT_LT(e.moment[k], 1e-12) << "point " << k << " scale " << scale;
      }
      EXPECT_LT(T.summary.max_constraint_residual, 1e-12);
    }
  }
  std::cout << "[ conservation ] random clouds: force " << worst.force
            << " (vs |F|: " << worst.force_vs_resultant << "), moment about 3 points "
            << worst.moment[0] << " " << worst.moment[1] << " " << worst.moment[2] << "\n";
}

// The flap panel mesh and its 64 spar–rib nodes, with the synthetic pressures, through the
// pressure operator G (the path the CLI takes).
TEST(LoadTransfer, FlapPanelMeshConservesAtEveryStep) {
  SyntheticFlapOptions o;
  o.steps = 12;
  o.geometry.chord_panels = 30;
  o.geometry.span_panels = 20;
  SyntheticFlapLoads gen(o);
  StructuralNodes nodes = flap_spar_rib_nodes(o.geometry);
  ASSERT_EQ(nodes.size(), 64);
  const auto& g = gen.geometry();
  TransferMatrix T = LoadTransfer().build(nodes, g.centre);
  Eigen::MatrixXd G = T.pressure_operator(g);
  Eigen::MatrixXd p;
  gen.read(0, o.steps, p);
  Eigen::MatrixXd F = apply_pressure_operator(G, p);
  Errors worst;
  for (long s = 0; s < o.steps; ++s) {
    MatrixX3 P(g.size(), 3), Fn(nodes.size(), 3);
    for (long A = 0; A < g.size(); ++A) P.row(A) = -p(A, s) * g.area(A) * g.normal.row(A);
    for (long j = 0; j < nodes.size(); ++j) Fn.row(j) << F(j, s), F(64 + j, s), F(128 + j, s);
    Errors e = conservation(g.centre, P, nodes, Fn);
    worst.force = std::max(worst.force, e.force);
    worst.force_vs_resultant = std::max(worst.force_vs_resultant, e.force_vs_resultant);
    for (size_t k = 0; k < 3; ++k) worst.moment[k] = std::max(worst.moment[k], e.moment[k]);
  }
  EXPECT_LT(worst.force, 1e-12);
  EXPECT_LT(worst.force_vs_resultant, 1e-12);
  for (size_t k = 0; k < 3; ++k) EXPECT_LT(worst.moment[k], 1e-12) << "point " << k;
  std::cout << "[ conservation ] flap mesh: force " << worst.force
            << " (vs |F|: " << worst.force_vs_resultant << "), moment about 3 points "
            << worst.moment[0] << " " << worst.moment[1] << " " << worst.moment[2] << "\n";
}

// Each column of T_d is the minimizer of the spring–beam energy: compare with the full KKT solve.
TEST(LoadTransfer, SpringBeamSharesAreTheMinimumEnergySolution) {
  std::mt19937_64 rng(7);
  StructuralNodes nodes =
      make_nodes(random_points(rng, 9, Eigen::RowVector3d(0, 0, 0), Eigen::RowVector3d(2, 3, 1)));
  MatrixX3 cells =
      random_points(rng, 5, Eigen::RowVector3d(-1, -1, -1), Eigen::RowVector3d(3, 4, 2));
  for (double k : {0.1, 1.0, 50.0}) {
    TransferOptions o;
    o.k = k;
    o.ej = 0.7;
    TransferMatrix T = LoadTransfer(o).build(nodes, cells);
    for (int d = 0; d < 3; ++d)
      for (long A = 0; A < cells.rows(); ++A) {
        Eigen::VectorXd ref = kkt_share(nodes.xyz, cells.row(A), d, o.ej, o.k);
        EXPECT_LT((T.component(d).col(A) - ref).norm(), 1e-10 * ref.norm())
            << "k " << k << " d " << d << " cell " << A;
      }
  }
}

// A cell exactly on a structural node (zero beam length): the spring keeps the compliance finite,
// equivalence holds, and the coincident node's share grows towards 1 as the spring stiffens.
TEST(LoadTransfer, CellOnANodeIsHandled) {
  std::mt19937_64 rng(3);
  StructuralNodes nodes = make_nodes(
      random_points(rng, 10, Eigen::RowVector3d(0, 0, 0), Eigen::RowVector3d(1, 2, 0.5)));
  MatrixX3 cells(1, 3);
  cells.row(0) = nodes.xyz.row(4);
  double previous = -1;
  for (double k : {0.01, 1.0, 100.0, 1e4, 1e6}) {
    TransferOptions o;
    o.k = k;
    TransferMatrix T = LoadTransfer(o).build(nodes, cells);
    for (int d = 0; d < 3; ++d) {
      ASSERT_TRUE(T.component(d).allFinite());
      MatrixX3 P = MatrixX3::Zero(1, 3);
      P(0, d) = 1.0;
      Errors e = conservation(cells, P, nodes, T.apply(P));
      EXPECT_LT(e.force, 1e-12);
      for (size_t q = 0; q < 3; ++q) EXPECT_LT(e.moment[q], 1e-12) << "k " << k << " d " << d;
    }
    double share = T.component(2)(4, 0);
    EXPECT_GT(share, previous) << "k " << k;
    previous = share;
  }
  EXPECT_GT(previous, 0.999) << "with a stiff spring the coincident node takes (almost) all";
}

TEST(LoadTransfer, CollinearOrTooFewNodesNameTheComponent) {
  MatrixX3 cells(1, 3);
  cells << 0.3, 0.2, 0.1;
  {  // a line along y: every projection is collinear
    MatrixX3 x(5, 3);
    for (int i = 0; i < 5; ++i) x.row(i) << 0.0, double(i), 0.0;
    try {
      LoadTransfer().build(make_nodes(x), cells);
      ADD_FAILURE() << "collinear nodes accepted";
    } catch (const TransferGeometryError& e) {
      EXPECT_EQ(e.component(), 'x');
      EXPECT_NE(std::string(e.what()).find("collinear"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("x, y, z"), std::string::npos) << e.what();
    }
  }
  {  // nodes in the plane z = 0: x and y components fail, z alone works
    MatrixX3 x(4, 3);
    x << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0;
    try {
      LoadTransfer().build(make_nodes(x), cells);
      ADD_FAILURE() << "planar nodes accepted for the in-plane components";
    } catch (const TransferGeometryError& e) {
      EXPECT_EQ(e.component(), 'x') << e.what();
      EXPECT_NE(std::string(e.what()).find("(y, z) plane"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("x, y"), std::string::npos) << e.what();
    }
    TransferOptions o;
    o.components = {false, false, true};
    TransferMatrix T = LoadTransfer(o).build(make_nodes(x), cells);
    EXPECT_NEAR(T.component(2).col(0).sum(), 1.0, 1e-14);
    EXPECT_EQ(T.component(0).size(), 0) << "a dropped component is not built";
  }
  {  // two nodes
    MatrixX3 x(2, 3);
    x << 0, 0, 0, 1, 1, 1;
    TransferOptions o;
    o.components = {false, true, false};
    try {
      LoadTransfer(o).build(make_nodes(x), cells);
      ADD_FAILURE() << "two nodes accepted";
    } catch (const TransferGeometryError& e) {
      EXPECT_EQ(e.component(), 'y');
      EXPECT_NE(std::string(e.what()).find("2 structural nodes"), std::string::npos) << e.what();
    }
  }
}

// "Greater near, lesser far": nodes on three concentric squares about the cell's projection, so the
// moment conditions hold by symmetry; each node's share is then w_j / Σ w, falling with distance.
TEST(LoadTransfer, GreaterNearLesserFar) {
  MatrixX3 x(12, 3);
  const double radii[] = {0.3, 0.8, 1.7};
  const double PI = 3.14159265358979323846;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 4; ++k) {
      double th = PI / 2 * k + 0.4 * r;
      x.row(4 * r + k) << radii[r] * std::cos(th), radii[r] * std::sin(th), 0.0;
    }
  MatrixX3 cell(1, 3);
  cell << 0.0, 0.0, 0.25;
  for (double k : {0.1, 1.0, 1000.0 / 3.0}) {
    TransferOptions o;
    o.k = k;
    o.components = {false, false, true};
    Eigen::VectorXd s = LoadTransfer(o).build(make_nodes(x), cell).component(2).col(0);
    EXPECT_NEAR(s.sum(), 1.0, 1e-14);
    for (int r = 0; r < 3; ++r)
      for (int q = 0; q < 4; ++q) {
        EXPECT_GT(s(4 * r + q), 0.0);
        if (r > 0) {
          EXPECT_GT(s(4 * (r - 1)), s(4 * r + q)) << "ring " << r << " k " << k;
        }
        EXPECT_NEAR(s(4 * r + q), s(4 * r), 1e-13) << "equal distance, equal share";
      }
  }
}

// As k grows past 1000·EJ the distribution stops changing ([GAP] §2 after Gao et al.): it tends to
// the pure-beam solution (k = ∞), computed here by the KKT oracle.
TEST(LoadTransfer, DistributionSettlesAsSpringStiffens) {
  std::mt19937_64 rng(11);
  StructuralNodes nodes = make_nodes(
      random_points(rng, 16, Eigen::RowVector3d(0, 0, 0), Eigen::RowVector3d(1, 3, 0.4)));
  MatrixX3 cell =
      random_points(rng, 1, Eigen::RowVector3d(0.2, 0.5, 0.1), Eigen::RowVector3d(0.8, 2.5, 0.3));
  const double ej = 1.0 / 3.0;
  Eigen::VectorXd beam =
      kkt_share(nodes.xyz, cell.row(0), 2, ej, std::numeric_limits<double>::infinity());
  auto change = [&](double k) {
    TransferOptions o;
    o.ej = ej;
    o.k = k;
    Eigen::VectorXd s = LoadTransfer(o).build(nodes, cell).component(2).col(0);
    return (s - beam).norm() / beam.norm();
  };
  double c1 = change(ej), c1000 = change(1000 * ej), c1e5 = change(1e5 * ej);
  std::cout << "[ k sweep ] |P(k) - P(beam)|/|P(beam)|: k=EJ " << c1 << ", 1000 EJ " << c1000
            << ", 1e5 EJ " << c1e5 << "\n";
  EXPECT_LT(c1000, 1e-2) << "at k = 1000 EJ the distribution is within 1% of the beam limit";
  EXPECT_LT(c1000, 0.05 * c1) << "and it has stopped changing compared with k = EJ";
  EXPECT_LT(c1e5, c1000);
}

TEST(LoadTransfer, NearestConservesForceButNotMoment) {
  std::mt19937_64 rng(5);
  StructuralNodes nodes =
      make_nodes(random_points(rng, 8, Eigen::RowVector3d(0, 0, 0), Eigen::RowVector3d(1, 2, 1)));
  MatrixX3 cells =
      random_points(rng, 200, Eigen::RowVector3d(0, 0, 0), Eigen::RowVector3d(1, 2, 1));
  TransferOptions o;
  o.method = TransferOptions::Method::Nearest;
  TransferMatrix T = LoadTransfer(o).build(nodes, cells);
  MatrixX3 P = random_points(rng, 200, Eigen::RowVector3d(-1, -1, 0), Eigen::RowVector3d(1, 1, 2));
  Errors e = conservation(cells, P, nodes, T.apply(P));
  EXPECT_LT(e.force, 1e-14);
  EXPECT_GT(e.moment[0], 1e-4) << "the check can fail: nearest node does not preserve moments";
  for (long A = 0; A < cells.rows(); ++A) {
    long best;
    (nodes.xyz.rowwise() - cells.row(A)).rowwise().squaredNorm().minCoeff(&best);
    EXPECT_EQ(T.component(1)(best, A), 1.0);
  }
}

TEST(LoadTransfer, RbfConservesForceAndMomentForSpatialNodes) {
  std::mt19937_64 rng(9);
  StructuralNodes nodes = make_nodes(
      random_points(rng, 20, Eigen::RowVector3d(0, 0, 0), Eigen::RowVector3d(1, 3, 0.3)));
  MatrixX3 cells = random_points(rng, 300, Eigen::RowVector3d(-0.2, -0.2, -0.1),
                                 Eigen::RowVector3d(1.2, 3.2, 0.4));
  MatrixX3 P = random_points(rng, 300, Eigen::RowVector3d(-1, -1, 0), Eigen::RowVector3d(1, 1, 2));
  for (auto kernel :
       {TransferOptions::Kernel::InverseMultiquadric, TransferOptions::Kernel::ThinPlate}) {
    TransferOptions o;
    o.method = TransferOptions::Method::Rbf;
    o.kernel = kernel;
    TransferMatrix T = LoadTransfer(o).build(nodes, cells);
    EXPECT_EQ(T.summary.polynomial_rank, 3);
    Errors e = conservation(cells, P, nodes, T.apply(P));
    EXPECT_LT(e.force, 1e-11);
    for (size_t q = 0; q < 3; ++q) EXPECT_LT(e.moment[q], 1e-10) << "point " << q;
  }
  MatrixX3 flat = nodes.xyz;
  flat.col(2).setZero();
  TransferOptions o;
  o.method = TransferOptions::Method::Rbf;
  TransferMatrix T = LoadTransfer(o).build(make_nodes(flat), cells);
  EXPECT_EQ(T.summary.polynomial_rank, 2) << "coplanar nodes: linear polynomial in the plane only";
  EXPECT_LT(conservation(cells, P, make_nodes(flat), T.apply(P)).force, 1e-11);
}

// The streaming pipeline: per-step checks written to LOADS.h5 agree with an independent long-double
// integration of the surface, and the node loads in the file sum to the surface resultant.
TEST(LoadTransfer, HistoryFileCarriesLoadsAndChecks) {
  test::TempDir tmp;
  SyntheticFlapOptions so;
  so.steps = 23;
  so.geometry.chord_panels = 16;
  so.geometry.span_panels = 10;
  SyntheticFlapLoads gen(so);
  StructuralNodes nodes = flap_spar_rib_nodes(so.geometry);
  HistoryOptions ho;
  ho.block_steps = 5;  // blocks that do not divide the steps
  ho.reference_point = Eigen::Vector3d(0.5, 2.0, 0.0);
  long calls = 0;
  ho.progress = [&](long done, long total) {
    ++calls;
    EXPECT_LE(done, total);
  };
  std::string out = (tmp.path() / "loads.h5").string();
  HistorySummary S = transfer_history(gen, nodes, TransferOptions{}, ho, out);
  EXPECT_EQ(calls, 5);
  EXPECT_LT(S.max_force_error, 1e-12);
  EXPECT_LT(S.max_moment_error, 1e-12);
  LoadHistory L = read_load_history(out);
  ASSERT_EQ(L.fx.rows(), 23);
  ASSERT_EQ(L.fx.cols(), 64);
  Eigen::MatrixXd p;
  gen.read(0, so.steps, p);
  const auto& g = gen.geometry();
  for (long s = 0; s < so.steps; ++s) {
    L3 Fc = L3::Zero();
    long double scale = 0;
    for (long A = 0; A < g.size(); ++A) {
      L3 P = ld(-p(A, s) * g.area(A) * g.normal.row(A));
      Fc += P;
      scale += P.norm();
    }
    L3 Fn((long double)L.fx.row(s).sum(), (long double)L.fy.row(s).sum(),
          (long double)L.fz.row(s).sum());
    EXPECT_LT(double((Fn - Fc).norm() / scale), 1e-12) << "step " << s;
    EXPECT_LT(double((ld(L.force_surface.row(s)) - Fc).norm() / scale), 1e-12) << "step " << s;
    EXPECT_NEAR(L.force_error(s),
                double((ld(L.force_nodes.row(s)) - ld(L.force_surface.row(s))).norm() / scale),
                1e-15);
  }
  // Lift on the 64 nodes is the requested CL history (the generator's contract, through the
  // transfer).
  for (long s = 0; s < so.steps; ++s)
    EXPECT_NEAR(L.fz.row(s).sum() / (gen.dynamic_pressure() * gen.reference_area()),
                gen.cl_history()(s), 1e-9);
  // Spanwise switched off: no y loads, and the dropped resultant is reported.
  TransferOptions no_y;
  no_y.components = {true, false, true};
  std::string out2 = (tmp.path() / "loads_xz.h5").string();
  HistorySummary S2 = transfer_history(gen, nodes, no_y, ho, out2);
  LoadHistory L2 = read_load_history(out2);
  EXPECT_EQ(L2.fy.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(S2.max_dropped_force(1), 0.0);
  EXPECT_LT(S2.max_force_error, 1e-12);
}

}  // namespace
}  // namespace flexrom::rom
