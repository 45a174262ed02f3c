// Malformed decks (bdf_deck.cpp, bdf_fields.cpp, bdf_reader.cpp): every error is an InputError
// whose text is exactly `<file>:<line>: <CARD> <id>: <what>` (DESIGN.md, Conventions).
#include <gtest/gtest.h>

#include <string>

#include "flexrom/core/bdf_reader.h"
#include "flexrom/core/structural_matrices.h"
#include "test_support.h"

using flexrom::InputError;
using flexrom::core::read_model_text;

namespace {

// A valid two-grid bar (lines 1-5) that the cases below extend or break.
const std::string kBase =
    "GRID,1,,0.,0.,0.\n"                        // 1
    "GRID,2,,1.,0.,0.\n"                        // 2
    "MAT1,1,7.E10,,.3,2700.\n"                  // 3
    "PBAR,1,1,1.E-4,1.E-8,1.E-8,2.E-8\n"        // 4
    "CBAR,1,1,1,2,0.,1.,0.\n";                  // 5

std::string pad(std::string s, size_t width) {
  s.resize(width, ' ');
  return s;
}

using flexrom::test::message_of;

}  // namespace

TEST(BdfErrors, BaseDeckIsValid) { EXPECT_EQ(message_of(kBase), "<no error thrown>"); }

TEST(BdfErrors, UndefinedGridInCbar) {
  EXPECT_EQ(message_of(kBase + "CBAR,7,1,1,99,0.,1.,0.\n"), "err.bdf:6: CBAR 7: GRID 99 is not defined");
}

TEST(BdfErrors, BadRealInGrid) {
  EXPECT_EQ(message_of(kBase + "GRID,3,,1.2.3,0.,0.\n"),
            "err.bdf:6: GRID 3: field 4 (X1): expected a real number, got '1.2.3'");
}

TEST(BdfErrors, IntegerFieldGivenAReal) {
  EXPECT_EQ(message_of(kBase + "CBAR,7,1,1.5,2,0.,1.,0.\n"),
            "err.bdf:6: CBAR 7: field 4 (GA): expected an integer, got '1.5'");
}

TEST(BdfErrors, DuplicateGridId) {
  EXPECT_EQ(message_of(kBase + "GRID,2,,5.,0.,0.\n"),
            "err.bdf:6: GRID 2: duplicate id 2 (first defined at err.bdf:2)");
}

TEST(BdfErrors, UnsupportedElement) {
  EXPECT_EQ(message_of(kBase + "GRID,3,,1.,1.,0.\nGRID,4,,0.,1.,0.\nCSHEAR,1001,1,1,2,3,4\n"),
            "err.bdf:8: CSHEAR 1001: card CSHEAR is not supported by flexrom");
}

TEST(BdfErrors, MissingPropertyForCbar) {
  EXPECT_EQ(message_of(kBase + "CBAR,7,5,1,2,0.,1.,0.\n"), "err.bdf:6: CBAR 7: property 5 is not defined");
}

TEST(BdfErrors, MissingMaterial) {
  EXPECT_EQ(message_of(kBase + "PBAR,2,9,1.E-4,1.E-8,1.E-8,2.E-8\n"), "err.bdf:6: PBAR 2: MAT 9 is not defined");
}

TEST(BdfErrors, TruncatedContinuationBeforeNextCard) {
  EXPECT_EQ(message_of(kBase + "PBAR,2,1,1.E-4,1.E-8,1.E-8,2.E-8,,,+A\nGRID,3,,2.,0.,0.\n"),
            "err.bdf:6: PBAR 2: truncated card: continuation marker '+A' but no continuation line follows");
}

TEST(BdfErrors, TruncatedContinuationAtEndOfFile) {
  std::string line = pad("PBAR", 8) + pad("2", 8) + pad("1", 8) + pad("1.E-4", 8) + pad("1.E-8", 8) +
                     pad("1.E-8", 8) + pad("2.E-8", 8) + pad("", 16) + "+PB2\n";
  ASSERT_EQ(line.find("+PB2"), 72u);
  EXPECT_EQ(message_of(kBase + line),
            "err.bdf:6: PBAR 2: truncated card: continuation marker '+PB2' but no continuation line follows");
}

// Large-field continuation markers start with '*': a GRID* whose second half (X3, CD, PS, SEID)
// is missing must be reported like the '+' case, not read with X3 = 0.
TEST(BdfErrors, TruncatedLargeFieldContinuation) {
  std::string line = pad("GRID*", 8) + pad("3", 16) + pad("0", 16) + pad("2.0", 16) + pad("5.0", 16) + "*G3\n";
  ASSERT_EQ(line.find("*G3"), 72u);
  EXPECT_EQ(message_of(kBase + line),
            "err.bdf:6: GRID 3: truncated card: continuation marker '*G3' but no continuation line follows");
}

TEST(BdfErrors, ContinuationWithoutParent) {
  // There is no card to name: the message gives file, line and the line's start.
  EXPECT_EQ(message_of("+A,1.,2.\n" + kBase), "err.bdf:1: continuation line '+A,1.,2.' has no parent card");
}

TEST(BdfErrors, BadComponentStringInSpc1) {
  EXPECT_EQ(message_of(kBase + "SPC1,1,1237,1\n"),
            "err.bdf:6: SPC1 1: C: '1237' is not a component list (digits 1-6)");
}

TEST(BdfErrors, UndefinedCoordinateSystemCp) {
  EXPECT_EQ(message_of(kBase + "GRID,3,5,0.,0.,1.\n"), "err.bdf:6: GRID 3: CP 5 is not defined");
}

TEST(BdfErrors, UndefinedCoordinateSystemCd) {
  EXPECT_EQ(message_of(kBase + "GRID,3,,0.,0.,1.,8\n"), "err.bdf:6: GRID 3: CD 8 is not defined");
}

TEST(BdfErrors, CollinearCord2rPoints) {
  EXPECT_EQ(message_of(kBase + "CORD2R,4,,0.,0.,0.,0.,0.,1.,+C\n+C,0.,0.,2.\n"),
            "err.bdf:6: CORD2R 4: points A, B and C are collinear");
}

TEST(BdfErrors, UndefinedReferenceSystemOfCord2r) {
  EXPECT_EQ(message_of(kBase + "CORD2R,4,9,0.,0.,0.,0.,0.,1.,+C\n+C,1.,0.,0.\n"),
            "err.bdf:6: CORD2R 4: reference system RID 9 is not defined");
}

TEST(BdfErrors, PbarlUnknownSectionType) {
  EXPECT_EQ(message_of(kBase + "PBARL,3,1,,HEXA,,,,,+P\n+P,1.,2.\n"),
            "err.bdf:6: PBARL 3: section type 'HEXA' is not supported");
}

TEST(BdfErrors, Mat1WithoutStiffness) {
  EXPECT_EQ(message_of(kBase + "MAT1,2,,,.3,2700.\n"), "err.bdf:6: MAT1 2: E and G are both blank");
}

TEST(BdfErrors, ErrorOnAContinuationLineNamesThatLine) {
  // CONM2 I11 is field 2 of the first continuation: physical line 7.
  EXPECT_EQ(message_of(kBase + "CONM2,9,2,,5.,,,,,+M\n+M,1.0X\n"),
            "err.bdf:7: CONM2 9: field 2 of continuation 1 (I11): expected a real number, got '1.0X'");
}

TEST(BdfErrors, ForceOnUndefinedGrid) {
  EXPECT_EQ(message_of(kBase + "FORCE,10,99,,1.,0.,0.,1.\n"), "err.bdf:6: FORCE 10: GRID 99 is not defined");
}

TEST(BdfErrors, ErrorInIncludedFileNamesThatFile) {
  flexrom::test::TempDir dir;
  std::string sub = dir.write("parts/sub.bdf", "$ part\nGRID,5,,0.,abc,0.\n");
  std::string main = dir.write("main.bdf", kBase + "INCLUDE 'parts/sub.bdf'\n");
  try {
    flexrom::core::read_model(main);
    ADD_FAILURE() << "bad real in the included file should throw";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), sub + ":2: GRID 5: field 5 (X2): expected a real number, got 'ABC'");
  }
}

TEST(BdfErrors, OrientationParallelToAxisAtAssembly) {
  auto m = read_model_text(kBase + "GRID,3,,2.,0.,0.\nCBAR,2,1,2,3,1.,0.,0.\n", "err.bdf");
  try {
    flexrom::core::assemble(m);
    ADD_FAILURE() << "orientation vector along the axis should throw";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "err.bdf:7: CBAR 2: orientation vector is parallel to the element axis");
  }
}

// A grid id beyond the int range must not wrap around onto another grid (4294967298 = 2^32 + 2).
TEST(BdfErrors, GridIdBeyondIntRangeIsRejected) {
  std::string msg = message_of(kBase + "CBAR,7,1,1,4294967298,0.,1.,0.\n");
  EXPECT_NE(msg, "<no error thrown>")
      << "CBAR 7 references GRID 4294967298, which does not exist; it was silently connected to GRID 2";
  EXPECT_EQ(msg.rfind("err.bdf:6: CBAR 7: ", 0), 0u) << "message: " << msg;
}

// A DOF that an RBE2 makes dependent and an SPC also constrains: the message must name the
// element's file, line, card and id like every other input error.
TEST(BdfErrors, DependentDofAlsoSpcNamesTheRigidElement) {
  auto m = read_model_text(kBase + "GRID,3,,2.,0.,0.\nRBE2,5,2,123456,3\nSPC1,1,1,3\n", "err.bdf");
  auto g = flexrom::core::assemble(m);
  flexrom::core::ConstraintOptions co;
  co.spc_set = 1;
  try {
    flexrom::core::apply_constraints(m, g, co);
    ADD_FAILURE() << "dependent + SPC should throw";
  } catch (const InputError& e) {
    std::string msg = e.what();
    EXPECT_EQ(msg.rfind("err.bdf:7: RBE2 5: ", 0), 0u) << "message: " << msg;
    EXPECT_NE(msg.find("GRID 3 component 1"), std::string::npos) << "message: " << msg;
    EXPECT_NE(msg.find("SPC"), std::string::npos) << "message: " << msg;
  }
}

TEST(BdfErrors, NoEffectCardsAreCountedAndSummarised) {
  auto m = read_model_text(kBase + "PLOTEL,100,1,2\nPLOTEL,101,1,2\nDTI,UNITS,1,KG\nPARAM,POST,-1\n", "ok.bdf");
  ASSERT_TRUE(m.ignored_cards.count("PLOTEL")) << "PLOTEL not counted in Model::ignored_cards";
  EXPECT_EQ(m.ignored_cards.at("PLOTEL"), 2);
  ASSERT_TRUE(m.ignored_cards.count("DTI"));
  EXPECT_EQ(m.ignored_cards.at("DTI"), 1);
  ASSERT_TRUE(m.ignored_cards.count("PARAM,POST")) << "an unused PARAM is counted too";
  std::string summary = flexrom::core::ignored_cards_summary(m);
  EXPECT_EQ(summary, "ignored 4 cards without effect on the analysis: DTI (1), PARAM,POST (1), PLOTEL (2)");
  EXPECT_EQ(m.grids.size(), 2u) << "the rest of the deck is read";
  auto clean = read_model_text(kBase, "ok.bdf");
  EXPECT_EQ(flexrom::core::ignored_cards_summary(clean), "") << "nothing ignored, nothing said";
}
