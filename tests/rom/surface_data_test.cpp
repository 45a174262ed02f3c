// Surface readers and writers (surface_data.h): round trips, malformed files reported with their
// line numbers, a Fluent export sample written here by hand, HDF5 layouts read in blocks.
#include "flexrom/rom/surface_data.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "core/test_support.h"
#include "flexrom/core/errors.h"
#include "flexrom/core/hdf5_io.h"

namespace flexrom::rom {
namespace {

SurfaceStep random_step(long m, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  SurfaceStep s;
  s.geometry.centre.resize(m, 3);
  s.geometry.normal.resize(m, 3);
  s.geometry.area.resize(m);
  s.pressure.resize(m);
  for (long i = 0; i < m; ++i) {
    Eigen::RowVector3d n(u(rng), u(rng), u(rng) + 2.0);
    s.geometry.centre.row(i) << 10 * u(rng), 3 * u(rng), u(rng);
    s.geometry.normal.row(i) = n.normalized();
    s.geometry.area(i) = 0.01 + std::abs(u(rng));
    s.pressure(i) = 5000 * u(rng);
    s.geometry.id.push_back(7 + 3 * i);
  }
  return s;
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no error>";
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST(SurfaceCsv, RoundTripIsExact) {
  test::TempDir tmp;
  SurfaceStep s = random_step(50, 1);
  std::string path = (tmp.path() / "step.csv").string();
  write_surface_csv(path, s);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  SurfaceStep r = read_surface_csv(path);
  EXPECT_EQ(r.geometry.id, s.geometry.id);
  EXPECT_EQ(r.geometry.centre, s.geometry.centre);
  EXPECT_LT((r.geometry.normal - s.geometry.normal).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(r.geometry.area, s.geometry.area);
  EXPECT_EQ(r.pressure, s.pressure);
  EXPECT_EQ(r.line.front(), 2);
}

TEST(SurfaceCsv, ColumnsInAnyOrderCommentsAndNoIds) {
  test::TempDir tmp;
  std::string p = tmp.write("s.csv",
                            "# exported by hand\n"
                            "pressure, area, nz, ny, nx, z, y, x, comment\n"
                            "\n"
                            "100, 0.5, 1, 0, 0, 3, 2, 1, a\n"
                            "# a comment between rows\n"
                            "-50, 0.25, 0, 0, -1, 6, 5, 4, b\n");
  SurfaceStep s = read_surface_csv(p);
  ASSERT_EQ(s.geometry.size(), 2);
  EXPECT_EQ(s.geometry.id, (std::vector<long>{1, 2}));
  EXPECT_EQ(s.geometry.centre.row(1), Eigen::RowVector3d(4, 5, 6));
  EXPECT_EQ(s.geometry.normal.row(1), Eigen::RowVector3d(-1, 0, 0));
  EXPECT_EQ(s.pressure(0), 100);
  EXPECT_EQ(s.line, (std::vector<int>{4, 6}));
}

TEST(SurfaceCsv, MalformedRowsNameFileAndLine) {
  test::TempDir tmp;
  const std::string head = "x,y,z,nx,ny,nz,area,pressure\n";
  std::string p = tmp.write("a.csv", "x,y,z,nx,ny,area,pressure\n0,0,0,0,0,1,1\n");
  EXPECT_TRUE(
      contains(error_of([&] { read_surface_csv(p); }), "a.csv:1: the header has no column 'nz'"))
      << error_of([&] { read_surface_csv(p); });
  p = tmp.write("b.csv", head + "0,0,0,0,0,1,1,2\n0,0,0,0,0,1,one,2\n");
  EXPECT_TRUE(contains(error_of([&] { read_surface_csv(p); }),
                       "b.csv:3: column 'area': 'one' is not a number"))
      << error_of([&] { read_surface_csv(p); });
  p = tmp.write("c.csv", head + "# c\n0,0,0,0,0,1,1\n");
  EXPECT_TRUE(contains(error_of([&] { read_surface_csv(p); }),
                       "c.csv:3: 7 fields, the header (line 1) has 8"))
      << error_of([&] { read_surface_csv(p); });
  p = tmp.write("d.csv", head + "0,0,0,0,0,1,1,2\n0,0,0,0,0.5,0,1,2\n");
  EXPECT_TRUE(contains(error_of([&] { read_surface_csv(p); }), "d.csv:3: cell 2: normal"))
      << error_of([&] { read_surface_csv(p); });
  p = tmp.write("e.csv", head + "0,0,0,0,0,1,-1,2\n");
  EXPECT_TRUE(contains(error_of([&] { read_surface_csv(p); }), "e.csv:2: cell 1: negative area"));
  p = tmp.write("f.csv", head);
  EXPECT_TRUE(contains(error_of([&] { read_surface_csv(p); }), "f.csv:1: header but no data rows"));
  p = tmp.write("g.csv", head + "0,0,nan,0,0,1,1,2\n");
  EXPECT_TRUE(contains(error_of([&] { read_surface_csv(p); }), "g.csv:2:"));
  EXPECT_TRUE(contains(error_of([&] { read_surface_csv((tmp.path() / "missing.csv").string()); }),
                       "cannot open"));
}

TEST(NodesCsv, RoundTripAndDuplicateIds) {
  test::TempDir tmp;
  StructuralNodes n;
  n.xyz.resize(3, 3);
  n.xyz << 0.1, 0.2, 0.3, 1e-17, -4, 5.5, 7, 8, 9;
  n.id = {11, 12, 13};
  std::string p = (tmp.path() / "nodes.csv").string();
  write_nodes_csv(p, n);
  StructuralNodes r = read_nodes_csv(p);
  EXPECT_EQ(r.id, n.id);
  EXPECT_EQ(r.xyz, n.xyz);
  p = tmp.write("dup.csv", "id,x,y,z\n1,0,0,0\n2,1,0,0\n1,0,1,0\n");
  EXPECT_TRUE(contains(error_of([&] { read_nodes_csv(p); }),
                       "dup.csv:4: node 1 is already defined on line 2"))
      << error_of([&] { read_nodes_csv(p); });
  p = tmp.write("badid.csv", "id,x,y,z\n1.5,0,0,0\n");
  EXPECT_TRUE(contains(error_of([&] { read_nodes_csv(p); }), "badid.csv:2: column 'id'"));
}

// A Fluent ASCII export as Fluent writes it (fixed-width, comma and blank separated, E notation),
// with the face-area vector out of the fluid (into the body).
TEST(SurfaceFluent, ReadsAHandWrittenExport) {
  test::TempDir tmp;
  std::string p = tmp.write(
      "flap-0001.txt",
      "cellnumber,    x-coordinate,    y-coordinate,    z-coordinate,        pressure,"
      "     x-face-area,     y-face-area,     z-face-area, wall-shear\n"
      "         1,  1.000000000E+00,  2.000000000E+00,  3.000000000E-01, -1.250000000E+03,"
      "  0.000000000E+00,  0.000000000E+00, -2.000000000E-02,  1.0E+00\n"
      "         2,  1.500000000E+00,  2.000000000E+00, -3.000000000E-01,  8.000000000E+02,"
      "  3.000000000E-03,  0.000000000E+00,  4.000000000E-03,  2.0E+00\n");
  SurfaceStep s = read_surface_fluent(p);
  ASSERT_EQ(s.geometry.size(), 2);
  EXPECT_EQ(s.geometry.id, (std::vector<long>{1, 2}));
  EXPECT_EQ(s.geometry.centre.row(1), Eigen::RowVector3d(1.5, 2.0, -0.3));
  EXPECT_DOUBLE_EQ(s.geometry.area(0), 0.02);
  EXPECT_DOUBLE_EQ(s.geometry.area(1), 0.005);
  // Outward normal of the body = −A/|A|: cell 1 is on the upper skin (A points down into the body).
  EXPECT_EQ(s.geometry.normal.row(0), Eigen::RowVector3d(0, 0, 1));
  EXPECT_NEAR((s.geometry.normal.row(1) - Eigen::RowVector3d(-0.6, 0, -0.8)).norm(), 0, 1e-15);
  EXPECT_EQ(s.pressure(0), -1250);
  // The cell force −p S n equals Fluent's own p·A.
  Eigen::RowVector3d P = -s.pressure(1) * s.geometry.area(1) * s.geometry.normal.row(1);
  EXPECT_NEAR((P - 800.0 * Eigen::RowVector3d(3e-3, 0, 4e-3)).norm(), 0, 1e-12);
  FluentOptions into_flow;
  into_flow.area_sign = 1;
  EXPECT_EQ(read_surface_fluent(p, into_flow).geometry.normal.row(0), Eigen::RowVector3d(0, 0, -1));
}

TEST(SurfaceFluent, MalformedAndRoundTrip) {
  test::TempDir tmp;
  std::string p = tmp.write(
      "bad.txt",
      "cellnumber x-coordinate y-coordinate z-coordinate pressure x-face-area y-face-area\n"
      "1 0 0 0 1 0 0\n");
  EXPECT_TRUE(contains(error_of([&] { read_surface_fluent(p); }),
                       "bad.txt:1: Fluent header has no 'z-face-area'"))
      << error_of([&] { read_surface_fluent(p); });
  p = tmp.write("bad2.txt",
                "cellnumber x-coordinate y-coordinate z-coordinate pressure x-face-area "
                "y-face-area z-face-area\n"
                "1 0 0 0 1 0 0 1\n"
                "\n"
                "2 0 0 0 1.0.0 0 0 1\n");
  EXPECT_TRUE(contains(error_of([&] { read_surface_fluent(p); }),
                       "bad2.txt:4: pressure: '1.0.0' is not a number"))
      << error_of([&] { read_surface_fluent(p); });
  p = tmp.write("bad3.txt",
                "cellnumber x-coordinate y-coordinate z-coordinate pressure x-face-area "
                "y-face-area z-face-area\n"
                "1 0 0 0 1 0 0 0\n");
  EXPECT_TRUE(contains(error_of([&] { read_surface_fluent(p); }),
                       "bad3.txt:2: cell 1: zero face-area vector"));
  SurfaceStep s = random_step(20, 4);
  std::string out = (tmp.path() / "rt.txt").string();
  write_surface_fluent(out, s);
  SurfaceStep r = read_surface_fluent(out);
  EXPECT_EQ(r.geometry.id, s.geometry.id);
  EXPECT_LT((r.geometry.centre - s.geometry.centre).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((r.geometry.normal - s.geometry.normal).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((r.geometry.area - s.geometry.area).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((r.pressure - s.pressure).cwiseAbs().maxCoeff(), 1e-11);
}

TEST(SurfaceSeries, StepFilesInNaturalOrderWithGeometryCheck) {
  test::TempDir tmp;
  SurfaceStep s = random_step(30, 2);
  for (int k : {1, 2, 10}) {
    SurfaceStep t = s;
    t.pressure.setConstant(double(k));
    write_surface_csv((tmp.path() / fmt::format("step_{}.csv", k)).string(), t);
  }
  auto files = expand_step_files((tmp.path() / "step_*.csv").string());
  ASSERT_EQ(files.size(), 3u);
  EXPECT_TRUE(contains(files[2], "step_10.csv")) << files[2];
  auto series = open_csv_series(files, 0.5, 1.0);
  EXPECT_EQ(series->steps(), 3);
  EXPECT_EQ(series->times(), Eigen::Vector3d(1.0, 1.5, 2.0));
  Eigen::MatrixXd p;
  series->read(1, 2, p);
  EXPECT_EQ(p.col(0), Eigen::VectorXd::Constant(30, 2.0));
  EXPECT_EQ(p.col(1), Eigen::VectorXd::Constant(30, 10.0));
  SurfaceStep moved = s;
  moved.geometry.centre(4, 1) += 1e-3;
  write_surface_csv((tmp.path() / "step_11.csv").string(), moved);
  files = expand_step_files((tmp.path() / "step_*.csv").string());
  series = open_csv_series(files, 0.5);
  std::string err = error_of([&] { series->read(0, 4, p); });
  EXPECT_TRUE(contains(err, "step_11.csv:6: cell 19: geometry differs")) << err;
  EXPECT_TRUE(contains(error_of([&] { expand_step_files((tmp.path() / "none_*.csv").string()); }),
                       "no step files"));
}

class SurfaceHdf5 : public ::testing::TestWithParam<SurfaceLayout> {};

TEST_P(SurfaceHdf5, RoundTripInBlocks) {
  test::TempDir tmp;
  const long m = 37, steps = 29;
  SurfaceStep s = random_step(m, 3);
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(steps, 0.0, 0.28);
  Eigen::MatrixXd P = Eigen::MatrixXd::Random(m, steps) * 1000;
  std::string path = (tmp.path() / "surf.h5").string();
  {
    SurfaceH5Writer w(path, s.geometry, t, GetParam());
    w.write(20, P.middleCols(20, 9));  // blocks in any order, of any size
    w.write(0, P.leftCols(13));
    w.write(13, P.middleCols(13, 7));
    w.attribute("synthetic", "yes");
    w.commit();
  }
  auto series = open_hdf5_series(path);
  EXPECT_EQ(series->steps(), steps);
  EXPECT_EQ(series->times(), t);
  EXPECT_EQ(series->geometry().centre, s.geometry.centre);
  EXPECT_LT((series->geometry().normal - s.geometry.normal).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(series->geometry().area, s.geometry.area);
  EXPECT_EQ(series->geometry().id, s.geometry.id);
  EXPECT_EQ(series->attributes().at("synthetic"), "yes");
  Eigen::MatrixXd block;
  for (long f = 0; f < steps; f += 6) {
    long n = std::min<long>(6, steps - f);
    series->read(f, n, block);
    EXPECT_EQ(block, P.middleCols(f, n)) << "block at " << f;
  }
}

INSTANTIATE_TEST_SUITE_P(Layouts, SurfaceHdf5,
                         ::testing::Values(SurfaceLayout::Pressure, SurfaceLayout::PerStep,
                                           SurfaceLayout::Cells3D),
                         [](const ::testing::TestParamInfo<SurfaceLayout>& i) {
                           return std::string(i.param == SurfaceLayout::Pressure  ? "Pressure"
                                              : i.param == SurfaceLayout::PerStep ? "PerStep"
                                                                                  : "Cells3D");
                         });

TEST(SurfaceHdf5Errors, MissingPiecesAreInputErrors) {
  test::TempDir tmp;
  std::string path = (tmp.path() / "bad.h5").string();
  {
    core::H5Writer w(path);
    w.write("/pressure", Eigen::MatrixXd(Eigen::MatrixXd::Zero(3, 4)));
    w.commit();
  }
  EXPECT_TRUE(contains(error_of([&] { open_hdf5_series(path); }), "/time not found"));
  std::string path2 = (tmp.path() / "bad2.h5").string();
  {
    SurfaceStep s = random_step(4, 5);
    core::H5Writer w(path2);
    w.write("/time", Eigen::VectorXd(Eigen::VectorXd::LinSpaced(3, 0, 1)));
    w.group("/surface");
    w.write("/surface/centre", Eigen::MatrixXd(s.geometry.centre));
    w.write("/surface/normal", Eigen::MatrixXd(s.geometry.normal));
    w.write("/surface/area", Eigen::VectorXd(s.geometry.area));
    w.write("/pressure", Eigen::MatrixXd(Eigen::MatrixXd::Zero(3, 5)));
    w.commit();
  }
  EXPECT_TRUE(
      contains(error_of([&] { open_hdf5_series(path2); }), "/pressure must be 3 steps × 4 cells"))
      << error_of([&] { open_hdf5_series(path2); });
  EXPECT_TRUE(contains(error_of([&] { open_hdf5_series((tmp.path() / "none.h5").string()); }),
                       "cannot open"));
}

}  // namespace
}  // namespace flexrom::rom
