// Transient-response cards (bdf_reader_dynamics.cpp, dynamic_cards.h): fields, defaults, the
// TABLED1 look-up rules, the gap law and its energy, and the errors for what is not supported.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "flexrom/core/bdf_reader.h"
#include "flexrom/core/gap_element.h"
#include "flexrom/core/transient_analysis.h"

namespace flexrom::core {
namespace {

const char* kDeck = R"(SOL 129
CEND
SPC = 1
DLOAD = 7
IC = 3
TSTEPNL = 4
BEGIN BULK
GRID,1,,0.,0.,0.
GRID,2,,1.,0.,0.
GRID,3,,0.,0.,0.
CORD2R,10,,0.,0.,0.,0.,0.,1.
,0.,1.,0.
CGAP,11,5,1,2,0.,0.,1.
CGAP,12,5,1,3,,,,10
PGAP,5,0.002,10.,1.E6
TIC,3,1,1,0.001,0.5
DAREA,20,1,1,2.5,2,3,-1.
TABLED1,30,,,,,,,,+
+,0.,0.,1.,2.,1.,4.,2.,0.,+
+,ENDT
TLOAD1,40,20,0.1,,30
TLOAD2,41,20,,LOAD,0.5,1.5,10.,90.,+
+,-0.5,2.
DLOAD,7,2.,1.,40,0.5,41
TSTEPNL,4,100,1.-3,2,ADAPT,,7
TSTEP,5,10,0.01,1,,,,,+
+,,20,0.02,5
SPC1,1,23456,1
SPC1,1,123456,2,3
CONM2,1,1,,2.
ENDDATA
)";

TEST(DynamicCards, FieldsAndDefaults) {
  Model m = read_model_text(kDeck, "dyn.bdf");
  ASSERT_EQ(m.gaps.size(), 2u);
  const GapCard& g11 = m.gaps.at(11);
  EXPECT_EQ(g11.ga, 1);
  EXPECT_EQ(g11.gb, 2);
  ASSERT_TRUE(g11.v.has_value());
  EXPECT_FALSE(g11.cid.has_value());
  EXPECT_EQ(*m.gaps.at(12).cid, 10);
  const GapProperty& p = m.gap_props.at(5);
  EXPECT_DOUBLE_EQ(p.u0, 0.002);
  EXPECT_DOUBLE_EQ(p.f0, 10.0);
  EXPECT_DOUBLE_EQ(p.ka, 1e6);
  EXPECT_DOUBLE_EQ(p.kb, 1e-14 * 1e6);  // MSC's default open stiffness
  ASSERT_EQ(m.initial_conditions.size(), 1u);
  EXPECT_DOUBLE_EQ(m.initial_conditions[0].v0, 0.5);
  ASSERT_EQ(m.dareas.size(), 2u);
  EXPECT_EQ(m.dareas[1].grid, 2);
  EXPECT_EQ(m.dareas[1].component, 3);
  EXPECT_DOUBLE_EQ(m.dareas[1].scale, -1.0);
  const TransientLoadCard& t1 = m.tloads.at(40);
  EXPECT_DOUBLE_EQ(t1.delay, 0.1);
  EXPECT_EQ(t1.tid, 30);
  const TransientLoadCard& t2 = m.tloads.at(41);
  EXPECT_DOUBLE_EQ(t2.t1, 0.5);
  EXPECT_DOUBLE_EQ(t2.frequency, 10.0);
  EXPECT_DOUBLE_EQ(t2.phase_deg, 90.0);
  EXPECT_DOUBLE_EQ(t2.c, -0.5);
  EXPECT_DOUBLE_EQ(t2.b, 2.0);
  const TimeStepControl& nl = m.nonlinear_time_steps.at(4);
  ASSERT_EQ(nl.segments.size(), 1u);
  EXPECT_EQ(nl.segments[0].steps, 100);
  EXPECT_DOUBLE_EQ(nl.segments[0].dt, 1e-3);
  EXPECT_EQ(nl.segments[0].every, 2);
  EXPECT_EQ(nl.max_iterations, 7);
  const TimeStepControl& ts = m.time_steps.at(5);
  ASSERT_EQ(ts.segments.size(), 2u);
  EXPECT_EQ(ts.segments[1].steps, 20);
  EXPECT_DOUBLE_EQ(ts.duration(), 10 * 0.01 + 20 * 0.02);
  // Case control
  EXPECT_EQ(m.case_control.global.integer("DLOAD"), 7);
  EXPECT_EQ(m.case_control.global.integer("TSTEPNL"), 4);
  EXPECT_EQ(m.case_control.global.integer("IC"), 3);
}

TEST(DynamicCards, Tabled1LookUp) {
  Model m = read_model_text(kDeck, "dyn.bdf");
  const DynamicTable& t = m.dynamic_tables.at(30);  // (0,0) (1,2) (1,4) (2,0): a jump at x = 1
  EXPECT_DOUBLE_EQ(t(0.5), 1.0);
  EXPECT_DOUBLE_EQ(t(1.0), 3.0);   // mean at the discontinuity
  EXPECT_DOUBLE_EQ(t(1.5), 2.0);
  EXPECT_DOUBLE_EQ(t(-1.0), -2.0);  // linear extrapolation from the first two points
  EXPECT_DOUBLE_EQ(t(3.0), -4.0);   // and the last two
}

TEST(DynamicCards, DloadTermsCombineScalesDelaysAndForms) {
  Model m = read_model_text(kDeck, "dyn.bdf");
  auto terms = dynamic_load_terms(m, 7);
  ASSERT_EQ(terms.size(), 2u);
  // TLOAD1: 2 · 1 · F(t − 0.1)
  EXPECT_DOUBLE_EQ(terms[0].f(0.6), 2.0 * 1.0);
  EXPECT_EQ(terms[0].darea.size(), 2u);
  // TLOAD2: 2 · 0.5 · t̃² e^(−0.5 t̃) cos(2π 10 t̃ + 90°), t̃ = t − 0.5, zero outside [0.5, 1.5]
  const double tt = 0.73 - 0.5;
  EXPECT_NEAR(terms[1].f(0.73), 1.0 * tt * tt * std::exp(-0.5 * tt) * std::cos(2 * std::numbers::pi * 10 * tt + std::numbers::pi / 2),
              1e-14);
  EXPECT_DOUBLE_EQ(terms[1].f(0.4), 0.0);
  EXPECT_DOUBLE_EQ(terms[1].f(1.6), 0.0);
}

TEST(DynamicCards, GapKinematicsAndLaw) {
  Model m = read_model_text(kDeck, "dyn.bdf");
  StructuralMatrices g = assemble(m);
  auto gaps = gap_elements(m, g.gset);
  ASSERT_EQ(gaps.size(), 2u);
  EXPECT_NEAR((gaps[0].axis - Eigen::Vector3d(1, 0, 0)).norm(), 0, 1e-15);  // GA -> GB
  EXPECT_NEAR((gaps[1].axis - Eigen::Vector3d(0, 1, 0)).norm(), 0, 1e-15);  // T1 of CID 10
  Eigen::VectorXd u = Eigen::VectorXd::Zero(g.gset.size());
  u[g.gset.index(1, 1)] = 0.003;
  u[g.gset.index(2, 1)] = -0.001;
  EXPECT_DOUBLE_EQ(gaps[0].closure(u), 0.004);
  const GapLaw& L = gaps[0].law;
  // continuous at U0, slopes KB then KA, preload F0
  EXPECT_NEAR(L.force(0.002 - 1e-12), L.force(0.002), 1e-4);
  EXPECT_DOUBLE_EQ(L.force(0.0), 10.0);
  EXPECT_NEAR(L.force(0.004) - L.force(0.003), 1e6 * 0.001, 1e-6);
  // Π' = F: central differences of the energy on both branches and across the kink
  for (double s : {-0.01, 0.001, 0.0025, 0.01}) {
    const double h = 1e-7;
    EXPECT_NEAR((L.energy(s + h) - L.energy(s - h)) / (2 * h), L.force(s), 1e-5 * std::max(1.0, std::abs(L.force(s))));
  }
  EXPECT_DOUBLE_EQ(L.energy(0.0), 0.0);
}

Model read_with(const std::string& replace, const std::string& with) {
  std::string d = kDeck;
  d.replace(d.find(replace), replace.size(), with);
  return read_model_text(d, "bad.bdf");
}

void expect_error(const std::string& replace, const std::string& with, const std::string& needle) {
  try {
    read_with(replace, with);
    FAIL() << "no error for " << with;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.bdf:"), std::string::npos) << e.what();
  }
}

TEST(DynamicCards, UnsupportedAndInconsistentInputIsAnError) {
  expect_error("PGAP,5,0.002,10.,1.E6", "PGAP,5,0.002,10.,1.E6,,1.E5", "KT");
  expect_error("PGAP,5,0.002,10.,1.E6", "PGAP,5,0.002,10.,1.E6,,,0.3", "friction");
  expect_error("PGAP,5,0.002,10.,1.E6", "PGAP,5,0.002,10.,-1.", "KA must be > 0");
  expect_error("CGAP,12,5,1,3,,,,10", "CGAP,12,5,1,3", "CID is required");
  expect_error("CGAP,12,5,1,3,,,,10", "CGAP,12,6,1,3,,,,10", "PGAP 6 is not defined");
  expect_error("TLOAD1,40,20,0.1,,30", "TLOAD1,40,20,0.1,DISP,30", "enforced");
  expect_error("TLOAD1,40,20,0.1,,30", "TLOAD1,40,20,3,,30", "DELAY");
  expect_error("TLOAD1,40,20,0.1,,30", "TLOAD1,40,21,0.1,,30", "EXCITEID 21");
  expect_error("TLOAD1,40,20,0.1,,30", "TLOAD1,40,20,0.1,,31", "TABLED1 31");
  expect_error("TIC,3,1,1,0.001,0.5", "TIC,3,9,1,0.001,0.5", "GRID 9");
  expect_error("TIC,3,1,1,0.001,0.5", "TIC,3,1,0,0.001,0.5", "scalar points");
  expect_error("+,ENDT", "+,", "ENDT");
  expect_error("TSTEPNL,4,100,1.-3", "TSTEPNL,4,100,-1.", "DT must be > 0");
  expect_error("DLOAD,7,2.,1.,40,0.5,41", "DLOAD,7,2.,1.,40,0.5,42", "not a TLOAD1 or TLOAD2");
}

TEST(DynamicCards, CaseControlMustNameWhatTheRunNeeds) {
  Model m = read_with("TSTEPNL = 4", "TSTEPNL = 9");
  EXPECT_THROW(transient_case(m), InputError);
  m = read_with("SOL 129", "SOL 109");
  EXPECT_THROW(transient_case(m), InputError);  // gaps need SOL 129
  m = read_with("DLOAD = 7", "DLOAD = 8");
  EXPECT_THROW(transient_case(m), InputError);
}

}  // namespace
}  // namespace flexrom::core
