// parse_nastran_real / parse_nastran_int and CardFields typed access (bdf_fields.cpp).
// Oracle: the value each text denotes by Nastran's rules, written out by hand.
#include "flexrom/core/bdf_fields.h"

#include <gtest/gtest.h>

#include <climits>
#include <string>

#include "flexrom/core/bdf_deck.h"

using flexrom::InputError;
using flexrom::core::CardFields;
using flexrom::core::parse_nastran_int;
using flexrom::core::parse_nastran_real;
using flexrom::core::read_deck_text;

namespace {

void expect_real(const std::string& text, double expected) {
  auto v = parse_nastran_real(text);
  ASSERT_TRUE(v.has_value()) << "parse_nastran_real('" << text << "') returned nullopt, expected "
                             << expected;
  // The texts below are exactly what strtod gives for the expanded form; allow one ulp or so.
  EXPECT_NEAR(*v, expected, 4e-16 * std::abs(expected))
      << "parse_nastran_real('" << text << "') = " << *v << ", expected " << expected;
}

void expect_not_real(const std::string& text) {
  auto v = parse_nastran_real(text);
  EXPECT_FALSE(v.has_value()) << "parse_nastran_real('" << text << "') should be rejected, got "
                              << (v ? std::to_string(*v) : "");
}

}  // namespace

TEST(ParseNastranReal, PlainDecimal) {
  expect_real("1.5", 1.5);
  expect_real("-2.25", -2.25);
  expect_real("+0.125", 0.125);
  expect_real(".5", 0.5);
  expect_real("5.", 5.0);
}

TEST(ParseNastranReal, ExplicitExponentE) {
  expect_real("1.5E+3", 1500.0);
  expect_real("1.5E3", 1500.0);
  expect_real("-2.5E-2", -0.025);
}

TEST(ParseNastranReal, FortranDoubleExponentD) {
  expect_real("1.5D-3", 1.5e-3);
  expect_real("2.D+2", 200.0);
}

TEST(ParseNastranReal, ShorthandExponentWithoutLetter) {
  expect_real("1.-5", 1e-5);
  expect_real("4.3444-5", 4.3444e-5);
  expect_real(".5+3", 500.0);
  expect_real("-1.2-3", -1.2e-3);
  expect_real("7.17+10", 7.17e10);
  expect_real("+3.+2", 300.0);
}

TEST(ParseNastranReal, IntegersAreAcceptedAsReals) {
  expect_real("12", 12.0);
  expect_real("-7", -7.0);
  expect_real("0", 0.0);
  expect_real("+42", 42.0);
}

TEST(ParseNastranReal, RejectsNonNumbers) {
  expect_not_real("abc");
  expect_not_real("1.2.3");
  expect_not_real("1-5x");
  expect_not_real("");
  expect_not_real("+");
  expect_not_real("-");
  expect_not_real(".");
  expect_not_real("E5");
  expect_not_real("1.5E");
  expect_not_real("1.5E+3.0");
  expect_not_real("1+");
  expect_not_real("1.0-5-6");
  expect_not_real("NAN");
  expect_not_real("INF");
  expect_not_real("0X1A");
}

// The function maps a lower-case 'd' exponent to 'E' and looks for 'e' when deciding whether an
// exponent letter is present, so a lower-case 'e' must be accepted just like 'E' and 'd'.
TEST(ParseNastranReal, LowerCaseExponentLettersAcceptedLikeUpperCase) {
  expect_real("1.5d-3", 1.5e-3);
  expect_real("1.5e-3", 1.5e-3);
  expect_real("2.e+2", 200.0);
}

TEST(ParseNastranInt, AcceptsSignedIntegers) {
  for (auto [text, value] : {std::pair<const char*, long>{"12", 12}, {"-7", -7}, {"+3", 3}, {"0", 0},
                             {"99999999", 99999999}}) {
    auto v = parse_nastran_int(text);
    ASSERT_TRUE(v.has_value()) << "parse_nastran_int('" << text << "') returned nullopt";
    EXPECT_EQ(*v, value) << "parse_nastran_int('" << text << "')";
  }
}

TEST(ParseNastranInt, RejectsRealsAndJunk) {
  for (const char* text : {"1.0", "1.", "1E3", "1-5", "", "+", "-", "abc", "1 2", "12A", "--1"}) {
    auto v = parse_nastran_int(text);
    EXPECT_FALSE(v.has_value()) << "parse_nastran_int('" << text << "') should be rejected, got "
                                << (v ? std::to_string(*v) : "");
  }
}

// A number that does not fit a long must not come back as a silently saturated LONG_MAX.
TEST(ParseNastranInt, RejectsOutOfRange) {
  auto v = parse_nastran_int("99999999999999999999");
  EXPECT_FALSE(v.has_value()) << "parse_nastran_int('99999999999999999999') returned "
                              << (v ? std::to_string(*v) : "") << " (LONG_MAX = " << LONG_MAX
                              << "); expected nullopt";
}

TEST(CardFieldsTest, TypedAccessDefaultsAndErrors) {
  auto deck = read_deck_text("GRID,17,,1.5,2.-1,,,,\n", "fields.bdf");
  ASSERT_EQ(deck.cards.size(), 1u);
  CardFields f(deck.cards[0]);
  EXPECT_EQ(f.id(), 17) << "CardFields::id() is field 2 as an integer";
  EXPECT_EQ(f.integer(1, "ID"), 17);
  EXPECT_NEAR(f.real(3, "X1"), 1.5, 0.0);
  EXPECT_NEAR(f.real(4, "X2"), 0.2, 1e-16) << "'2.-1' is 2e-1";
  EXPECT_NEAR(f.real_or(5, "X3", -4.0), -4.0, 0.0) << "blank field gives the fallback";
  EXPECT_EQ(f.integer_or(2, "CP", 9), 9) << "blank field gives the fallback";
  EXPECT_TRUE(f.is_integer(1));
  EXPECT_FALSE(f.is_real(1)) << "an integer field is not a real field";
  EXPECT_TRUE(f.is_real(3));
  EXPECT_TRUE(f.blank(2));
  EXPECT_TRUE(f.blank(100)) << "fields beyond the card are blank";
  try {
    f.integer(3, "X1");
    ADD_FAILURE() << "integer() of '1.5' should throw";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "fields.bdf:1: GRID 17: field 4 (X1): expected an integer, got '1.5'");
  }
  try {
    f.real(5, "X3");
    ADD_FAILURE() << "real() of a blank field should throw";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "fields.bdf:1: GRID 17: field 6 (X3): required real is blank");
  }
}

TEST(CardFieldsTest, ErrorLocatedOnTheContinuationLineThatHoldsTheField) {
  // Field 2 of continuation 2 (flat index 17) sits on physical line 4 of the file.
  auto deck = read_deck_text("$ comment\nPBAR,1,2,1.,1.,1.,1.,,,+A\n+A,,,,,,,,,+B\n+B,XYZ\n", "loc.bdf");
  ASSERT_EQ(deck.cards.size(), 1u);
  CardFields f(deck.cards[0]);
  try {
    f.real(17, "K1");
    ADD_FAILURE() << "real() of 'XYZ' should throw";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "loc.bdf:4: PBAR 1: field 2 of continuation 2 (K1): expected a real number, got 'XYZ'");
  }
}

TEST(ParseComponents, SortedDigitsAndErrors) {
  auto deck = read_deck_text("SPC1,1,3216,5\nSPC1,2,0,5\nSPC1,3,1231,5\nSPC1,4,17,5\n", "c.bdf");
  ASSERT_EQ(deck.cards.size(), 4u);
  EXPECT_EQ(flexrom::core::parse_components(CardFields(deck.cards[0]), 2, "C", false), "1236");
  EXPECT_EQ(flexrom::core::parse_components(CardFields(deck.cards[1]), 2, "C", true), "")
      << "component 0 means none where allowed";
  EXPECT_THROW(flexrom::core::parse_components(CardFields(deck.cards[1]), 2, "C", false), InputError);
  try {
    flexrom::core::parse_components(CardFields(deck.cards[2]), 2, "C", false);
    ADD_FAILURE() << "repeated component should throw";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "c.bdf:3: SPC1 3: C: component 1 repeated in '1231'");
  }
  try {
    flexrom::core::parse_components(CardFields(deck.cards[3]), 2, "C", false);
    ADD_FAILURE() << "component 7 should throw";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "c.bdf:4: SPC1 4: C: '17' is not a component list (digits 1-6)");
  }
}
