// Element quality on reading (element_quality.cpp): warp, skew, aspect ratio and Jacobian ratio
// by hand on simple shapes, one summary warning line per element type and metric, none for a
// clean mesh, and an InputError naming the element for a concave or inverted one.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "flexrom/core/bdf_reader.h"
#include "flexrom/core/element_quality.h"
#include "test_support.h"

using namespace flexrom;

namespace {

const std::string kProps = "MAT1,1,7.+10,,0.3\nPSHELL,1,1,0.01,1,,1\nPSOLID,2,1\n";

const core::ElementQuality& find(const std::vector<core::ElementQuality>& q, int id) {
  for (const auto& e : q)
    if (e.id == id) return e;
  throw std::runtime_error("no element " + std::to_string(id));
}

}  // namespace

TEST(QualityMetrics, ByHandOnSimpleShapes) {
  std::string s = kProps;
  // 1: unit square warped by ±0.1 -> warp 0.1 / √2; 2: 4 × 1 rectangle (aspect 4);
  // 3: parallelogram sheared by 45° (mid-lines at 45°: skew 45°); 4: trapezoid (Jacobian ratio).
  s += "GRID,1,,0.,0.,0.1\nGRID,2,,1.,0.,-0.1\nGRID,3,,1.,1.,0.1\nGRID,4,,0.,1.,-0.1\nCQUAD4,1,1,1,2,3,4\n";
  s += "GRID,11,,0.,0.,5.\nGRID,12,,4.,0.,5.\nGRID,13,,4.,1.,5.\nGRID,14,,0.,1.,5.\nCQUAD4,2,1,11,12,13,14\n";
  s += "GRID,21,,0.,0.,9.\nGRID,22,,1.,0.,9.\nGRID,23,,2.,1.,9.\nGRID,24,,1.,1.,9.\nCQUAD4,3,1,21,22,23,24\n";
  s += "GRID,31,,0.,0.,12.\nGRID,32,,3.,0.,12.\nGRID,33,,2.,1.,12.\nGRID,34,,1.,1.,12.\nCQUAD4,4,1,31,32,33,34\n";
  // 5: right triangle 1 × tan 5°: smallest angle 5°.
  s += "GRID,41,,0.,0.,20.\nGRID,42,,1.,0.,20.\nGRID,43,,1.,0.087488664,20.\nCTRIA3,5,1,41,42,43\n";
  auto m = core::read_model_text(s, "quality.bdf");
  auto q = core::element_quality(m);
  EXPECT_NEAR(find(q, 1).warp, 0.1 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(find(q, 2).aspect, 4.0, 1e-12);
  EXPECT_NEAR(find(q, 2).skew_deg, 90.0, 1e-9);
  EXPECT_NEAR(find(q, 3).skew_deg, 45.0, 1e-9) << "the parallelogram's mid-lines meet at 45°";
  // Trapezoid 3 (bottom) / 1 (top), height 1: det J at the corners ∝ 3·1 ... ratio = 1/3.
  EXPECT_NEAR(find(q, 4).jacobian_ratio, 1.0 / 3, 1e-12);
  EXPECT_NEAR(find(q, 5).skew_deg, 5.0, 1e-6);
  EXPECT_EQ(find(q, 2).warp, 0.0);
}

TEST(QualityWarnings, OneLinePerTypeAndMetric) {
  std::string s = kProps;
  // A strip of four quads with alternating corner heights ±0.1: the first three have warp
  // 0.1/√2 = 0.0707 > 0.05; the last, with its far edge flat, about half of that.
  for (int i = 0; i <= 4; ++i) {
    double z = (i % 2 ? 0.1 : -0.1);
    s += test::grid(1 + i, {double(i), 0, i < 4 ? z : 0.0}) + test::grid(11 + i, {double(i), 1, i < 4 ? -z : 0.0});
  }
  for (int i = 0; i < 4; ++i)
    s += test::card({"CQUAD4", std::to_string(1201 + i), "1", std::to_string(1 + i), std::to_string(2 + i),
                     std::to_string(12 + i), std::to_string(11 + i)});
  // A thin sliver triangle (smallest angle 2°) and a slender hexahedron (aspect 150).
  s += "GRID,41,,0.,0.,20.\nGRID,42,,1.,0.,20.\nGRID,43,,1.,0.0349208,20.\nCTRIA3,77,1,41,42,43\n";
  for (int k = 0; k < 8; ++k) {
    int c = k % 4;  // bottom face 0-3, top face 4-7
    double x = (c == 1 || c == 2) ? 150.0 : 0.0, y = (c == 2 || c == 3) ? 1.0 : 0.0;
    s += test::grid(51 + k, {x, y + 30, (k >= 4) ? 1.0 : 0.0});
  }
  s += "CHEXA,88,2,51,52,53,54,55,56\n,57,58\n";
  auto m = core::read_model_text(s, "quality.bdf");
  std::string all = core::element_quality_summary(m);
  std::cout << all << "\n";
  ASSERT_GE(m.quality_warnings.size(), 3u) << all;
  bool warp = false, skew = false, aspect = false;
  for (const auto& line : m.quality_warnings) {
    if (line.find("CQUAD4 elements exceed warp 0.05") != std::string::npos) {
      warp = true;
      EXPECT_NE(line.find("warning: 3 CQUAD4"), std::string::npos) << line;
      EXPECT_NE(line.find("(worst 12"), std::string::npos) << line;
    }
    if (line.find("CTRIA3 element is below skew 10") != std::string::npos) skew = true;
    if (line.find("warning: 1 CHEXA element exceeds aspect ratio 100 (worst 88: 150)") != std::string::npos)
      aspect = true;
  }
  EXPECT_TRUE(warp) << all;
  EXPECT_TRUE(skew) << all;
  EXPECT_TRUE(aspect) << all;
}

TEST(QualityWarnings, CleanMeshSaysNothing) {
  std::string s = kProps;
  for (int j = 0; j <= 2; ++j)
    for (int i = 0; i <= 2; ++i) s += test::grid(1 + i + 3 * j, {0.5 * i, 0.5 * j, 0});
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i) {
      int g = 1 + i + 3 * j;
      s += test::card({"CQUAD4", std::to_string(1 + i + 2 * j), "1", std::to_string(g), std::to_string(g + 1),
                       std::to_string(g + 4), std::to_string(g + 3)});
    }
  auto m = core::read_model_text(s, "clean.bdf");
  EXPECT_TRUE(m.quality_warnings.empty()) << core::element_quality_summary(m);
  EXPECT_EQ(core::element_quality_summary(m), "");
}

TEST(QualityErrors, InvertedSolidCornerIsAnInputError) {
  // A hexahedron whose top face is twisted so that one corner's Jacobian changes sign.
  std::string s = kProps + "GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nGRID,3,,1.,1.,0.\nGRID,4,,0.,1.,0.\n"
                           "GRID,5,,0.,0.,1.\nGRID,6,,1.,0.,1.\nGRID,7,,0.2,0.2,-0.5\nGRID,8,,0.,1.,1.\n"
                           "CHEXA,9,2,1,2,3,4,5,6\n,7,8\n";
  try {
    core::read_model_text(s, "inverted.bdf");
    FAIL() << "an inverted corner must be an error";
  } catch (const InputError& e) {
    std::string w = e.what();
    EXPECT_NE(w.find("inverted.bdf:"), std::string::npos) << w;
    EXPECT_NE(w.find("CHEXA 9"), std::string::npos) << w;
    EXPECT_NE(w.find("Jacobian"), std::string::npos) << w;
  }
}
