// PBARL/PBEAML shapes: section properties against hand calculations made here from the shapes'
// walls (outer rectangle minus inner, parallel-axis theorem written out independently), and
// Nastran's axis convention (DIM1 along z_elem: I1 = DIM1 DIM2³/12 for BAR, checked in
// validation/cases/nastran_beams against MSC's results).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "flexrom/core/beam_sections.h"

using flexrom::core::section_dimension_count;
using flexrom::core::section_properties;

namespace {
constexpr double kTol = 1e-12;
constexpr double pi = std::numbers::pi;

void expect_rel(double actual, double expected, const char* what) {
  EXPECT_NEAR(actual, expected, kTol * std::abs(expected)) << what << ": expected " << expected << ", got " << actual;
}
}  // namespace

TEST(BeamSections, BarFollowsNastransAxes) {
  auto p = section_properties("BAR", {0.05, 0.2}, 0.33);
  expect_rel(p.A, 0.01, "A");
  expect_rel(p.I1, 0.05 * std::pow(0.2, 3) / 12, "I1 = DIM1 DIM2^3 / 12");
  expect_rel(p.I2, 0.2 * std::pow(0.05, 3) / 12, "I2 = DIM2 DIM1^3 / 12");
  EXPECT_NEAR(p.I12, 0.0, 1e-20);
  // J of a 4:1 rectangle: beta = 0.2808 (series), a b^3 beta
  EXPECT_NEAR(p.J / (0.2 * std::pow(0.05, 3)), 0.2808, 5e-4) << "J / (a b^3)";
  EXPECT_DOUBLE_EQ(p.k1, 5.0 / 6.0);
}

TEST(BeamSections, RodAndTubes) {
  auto rod = section_properties("ROD", {0.05}, 0.3);
  expect_rel(rod.A, pi * 0.05 * 0.05, "ROD A");
  expect_rel(rod.I1, pi * std::pow(0.05, 4) / 4, "ROD I");
  expect_rel(rod.J, pi * std::pow(0.05, 4) / 2, "ROD J");
  auto tube = section_properties("TUBE", {0.1, 0.09}, 0.3);
  auto tube2 = section_properties("TUBE2", {0.1, 0.01}, 0.3);
  expect_rel(tube.A, pi * (0.01 - 0.0081), "TUBE A");
  expect_rel(tube2.I2, tube.I2, "TUBE2 (thickness) equals TUBE (inner radius)");
  // a thin tube's shear factor tends to 1/2
  auto thin = section_properties("TUBE", {1.0, 0.999}, 0.3);
  EXPECT_NEAR(thin.k1, 0.5, 1e-3);
  EXPECT_THROW(section_properties("TUBE", {0.1, 0.2}, 0.3), std::invalid_argument);
}

TEST(BeamSections, BoxIsOuterMinusInnerRectangle) {
  double w = 0.3, h = 0.2, t1 = 0.01, t2 = 0.02;  // DIM1 width, DIM2 height, DIM3 top/bottom, DIM4 sides
  auto p = section_properties("BOX", {w, h, t1, t2}, 0.3);
  double wi = w - 2 * t2, hi = h - 2 * t1;
  expect_rel(p.A, w * h - wi * hi, "A");
  // DIM1 along z: I1 = ∫y² dA uses the height, I2 = ∫z² dA the width
  expect_rel(p.I1, (w * h * h * h - wi * hi * hi * hi) / 12, "I1");
  expect_rel(p.I2, (h * w * w * w - hi * wi * wi * wi) / 12, "I2");
  // Bredt–Batho on the wall mid-lines
  double am = (w - t2) * (h - t1), s_over_t = 2 * (w - t2) / t1 + 2 * (h - t1) / t2;
  expect_rel(p.J, 4 * am * am / s_over_t, "J (Bredt)");
}

TEST(BeamSections, ISectionSymmetric) {
  double h = 0.3, b = 0.15, tw = 0.008, tf = 0.012;
  auto p = section_properties("I", {h, b, b, tw, tf, tf}, 0.3);
  double hw = h - 2 * tf;
  expect_rel(p.A, 2 * b * tf + hw * tw, "A");
  // strong axis: height along y (DIM1 of I is the height)
  double strong = (b * h * h * h - (b - tw) * hw * hw * hw) / 12;
  double weak = (2 * tf * b * b * b + hw * tw * tw * tw) / 12;
  expect_rel(std::max(p.I1, p.I2), strong, "strong-axis I");
  expect_rel(std::min(p.I1, p.I2), weak, "weak-axis I");
  EXPECT_NEAR(p.I12, 0.0, 1e-18);
}

TEST(BeamSections, UnsymmetricShapesAboutTheirCentroid) {
  // L 0.1 x 0.08, legs 0.01 and 0.008: area and the product of inertia about the centroid,
  // from the two legs by the parallel-axis theorem (written out here)
  double w = 0.1, h = 0.08, t1 = 0.01, t2 = 0.008;
  auto p = section_properties("L", {w, h, t1, t2}, 0.3);
  double a1 = w * t1, a2 = t2 * (h - t1);
  double z1 = w / 2, y1 = t1 / 2, z2 = t2 / 2, y2 = t1 + (h - t1) / 2;  // (z horizontal, y vertical)
  double A = a1 + a2, zc = (a1 * z1 + a2 * z2) / A, yc = (a1 * y1 + a2 * y2) / A;
  expect_rel(p.A, A, "L area");
  double Iyz = a1 * (z1 - zc) * (y1 - yc) + a2 * (z2 - zc) * (y2 - yc);
  expect_rel(std::abs(p.I12), std::abs(Iyz), "L |I12| about the centroid");
  double Iy = w * t1 * t1 * t1 / 12 + a1 * (y1 - yc) * (y1 - yc) + t2 * std::pow(h - t1, 3) / 12 + a2 * (y2 - yc) * (y2 - yc);
  expect_rel(p.I1, Iy, "L I1 = ∫y² dA");
  // T and CHAN: area
  auto t = section_properties("T", {0.1, 0.12, 0.01, 0.008}, 0.3);
  expect_rel(t.A, 0.1 * 0.01 + 0.008 * 0.11, "T area");
  auto c = section_properties("CHAN", {0.06, 0.15, 0.006, 0.009}, 0.3);
  expect_rel(c.A, 2 * 0.06 * 0.009 + 0.006 * (0.15 - 2 * 0.009), "CHAN area");
}

TEST(BeamSections, DimensionCountsAndBadShapes) {
  EXPECT_EQ(section_dimension_count("ROD"), 1);
  EXPECT_EQ(section_dimension_count("I"), 6);
  EXPECT_THROW(section_dimension_count("HAT1"), std::invalid_argument);
  EXPECT_THROW(section_properties("BAR", {0.05}, 0.3), std::invalid_argument);
  EXPECT_THROW(section_properties("BAR", {0.05, -0.2}, 0.3), std::invalid_argument);
  EXPECT_THROW(section_properties("BOX", {0.1, 0.1, 0.06, 0.01}, 0.3), std::invalid_argument);
}
