// Deck lexer (bdf_deck.cpp): formats, continuations, comments, INCLUDE, executive and case
// control, ENDDATA. Oracle: the flat field numbering of bdf_deck.h (fields[0] the name,
// [1..8] fields 2..9 of the first line, [9..16] of the first continuation, ...).
#include "flexrom/core/bdf_deck.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "test_support.h"

using flexrom::core::BulkCard;
using flexrom::core::Deck;
using flexrom::core::read_deck;
using flexrom::core::read_deck_text;
using flexrom::test::TempDir;

namespace {

// A small-field line: every field padded to 8 columns (field 1 first, field 10 last).
std::string small(const std::vector<std::string>& f) {
  std::string s;
  for (const auto& x : f) {
    std::string p = x;
    p.resize(8, ' ');
    s += p;
  }
  return s + "\n";
}

// A large-field line: field 1 (8 columns), four 16-column fields, field 10 (8 columns).
std::string large(const std::string& first, const std::vector<std::string>& data,
                  const std::string& marker = "") {
  std::string s = first;
  s.resize(8, ' ');
  for (size_t k = 0; k < 4; ++k) {
    std::string p = k < data.size() ? data[k] : "";
    p.resize(16, ' ');
    s += p;
  }
  return s + marker + "\n";
}

const BulkCard& only_card(const Deck& d) {
  EXPECT_EQ(d.cards.size(), 1u) << "expected exactly one card";
  return d.cards.at(0);
}

void expect_fields(const BulkCard& c, const std::vector<std::pair<size_t, std::string>>& want) {
  for (const auto& [i, v] : want)
    EXPECT_EQ(c.field(i), v) << c.name << ": flat field " << i << " is '" << c.field(i)
                             << "', expected '" << v << "'";
}

}  // namespace

TEST(BdfDeck, SmallFieldCard) {
  auto d = read_deck_text(small({"GRID", "12", "3", "1.0", "-2.5", "3.E1", "4", "123"}), "s.bdf");
  const BulkCard& c = only_card(d);
  EXPECT_EQ(c.name, "GRID");
  EXPECT_FALSE(d.has_bulk_marker) << "no BEGIN BULK: the whole text is bulk data";
  expect_fields(c, {{0, "GRID"}, {1, "12"}, {2, "3"}, {3, "1.0"}, {4, "-2.5"}, {5, "3.E1"},
                    {6, "4"}, {7, "123"}});
  EXPECT_TRUE(c.blank(8));
  EXPECT_EQ(c.where.file, "s.bdf");
  EXPECT_EQ(c.where.line, 1);
}

TEST(BdfDeck, SmallFieldIsColumnBasedNotWhitespaceBased) {
  // Fields 3 and 4 are blank; field 5 holds '7' in its last column.
  auto d = read_deck_text("CBAR    1       2                      7\n", "s.bdf");
  const BulkCard& c = only_card(d);
  expect_fields(c, {{1, "1"}, {2, "2"}, {3, ""}, {4, "7"}});
}

TEST(BdfDeck, LowerCaseIsUpperCased) {
  auto d = read_deck_text("grid,1,,1.5e+1,0.,0.\n", "s.bdf");
  const BulkCard& c = only_card(d);
  EXPECT_EQ(c.name, "GRID");
  expect_fields(c, {{3, "1.5E+1"}});
}

TEST(BdfDeck, TabsExpandToEightColumnStops) {
  auto d = read_deck_text("GRID\t5\t\t1.0\t2.0\t3.0\n", "t.bdf");
  const BulkCard& c = only_card(d);
  expect_fields(c, {{1, "5"}, {2, ""}, {3, "1.0"}, {4, "2.0"}, {5, "3.0"}});
}

TEST(BdfDeck, LargeFieldWithStarContinuation) {
  std::string text = large("GRID*", {"1001", "0", "1.234567890123", "-9.87654321E-3"}, "*") +
                     large("*", {"4.5", "7", "123456", ""});
  auto d = read_deck_text(text, "l.bdf");
  const BulkCard& c = only_card(d);
  EXPECT_EQ(c.name, "GRID") << "the large-field '*' is not part of the name";
  expect_fields(c, {{1, "1001"}, {2, "0"}, {3, "1.234567890123"}, {4, "-9.87654321E-3"}, {5, "4.5"},
                    {6, "7"}, {7, "123456"}});
  ASSERT_EQ(c.lines.size(), 2u);
  EXPECT_EQ(c.lines[0], 1);
  EXPECT_EQ(c.lines[1], 2);
  ASSERT_EQ(c.line_start.size(), 2u);
  EXPECT_EQ(c.line_start[0], 1u);
  EXPECT_EQ(c.line_start[1], 5u) << "the large continuation holds fields 6..9 of the first line";
}

TEST(BdfDeck, LargeFieldWithNamedStarMarkers) {
  // Patran/FEMAP style: field 10 '*G1' and the continuation starting with '*G1'. Four large-field
  // lines make two small-field lines' worth: fields [1..8] and [9..16].
  std::string text = large("PBAR*", {"7", "3", "2.5", "1.E-4"}, "*G1") +
                     large("*G1", {"2.E-4", "3.E-4", "0.5", ""}, "*G2") +
                     large("*G2", {"1.0", "2.0", "3.0", "4.0"}, "*G3") +
                     large("*G3", {"5.0", "6.0", "7.0", "8.0"});
  auto d = read_deck_text(text, "l.bdf");
  const BulkCard& c = only_card(d);
  expect_fields(c, {{1, "7"}, {2, "3"}, {3, "2.5"}, {4, "1.E-4"}, {5, "2.E-4"}, {6, "3.E-4"}, {7, "0.5"},
                    {9, "1.0"}, {10, "2.0"}, {11, "3.0"}, {12, "4.0"}, {13, "5.0"}, {14, "6.0"},
                    {15, "7.0"}, {16, "8.0"}});
}

TEST(BdfDeck, FreeFieldCards) {
  auto d = read_deck_text("GRID, 3 ,, 1.0,2.0 , 3.0\nCBAR,7,1,3,4,0.,1.,0.\n", "f.bdf");
  ASSERT_EQ(d.cards.size(), 2u);
  expect_fields(d.cards[0], {{0, "GRID"}, {1, "3"}, {2, ""}, {3, "1.0"}, {4, "2.0"}, {5, "3.0"}});
  expect_fields(d.cards[1], {{0, "CBAR"}, {1, "7"}, {2, "1"}, {3, "3"}, {4, "4"}, {5, "0."}, {6, "1."},
                             {7, "0."}});
  EXPECT_EQ(d.cards[1].where.line, 2);
}

TEST(BdfDeck, FreeFieldLargeCard) {
  auto d = read_deck_text("GRID*,5,,1.5,2.5\n*,3.5\n", "f.bdf");
  const BulkCard& c = only_card(d);
  expect_fields(c, {{1, "5"}, {2, ""}, {3, "1.5"}, {4, "2.5"}, {5, "3.5"}});
}

TEST(BdfDeck, ExplicitPlusContinuations) {
  std::string text = small({"PBAR", "1", "2", "1.0", "2.0", "3.0", "4.0", "5.0", "", "+PB1"}) +
                     small({"+PB1", "11.", "12.", "13.", "14.", "15.", "16.", "17.", "18.", "+PB2"}) +
                     small({"+PB2", "21.", "22.", "23."});
  auto d = read_deck_text(text, "c.bdf");
  const BulkCard& c = only_card(d);
  expect_fields(c, {{1, "1"}, {7, "5.0"}, {8, ""}, {9, "11."}, {16, "18."}, {17, "21."}, {18, "22."},
                    {19, "23."}});
  EXPECT_EQ(c.fields.size(), 20u) << "trailing blank fields are dropped";
  ASSERT_EQ(c.lines.size(), 3u);
  EXPECT_EQ(c.lines[2], 3);
  EXPECT_EQ(c.where_field(16).line, 2);
  EXPECT_EQ(c.where_field(17).line, 3);
  EXPECT_EQ(c.where_field(1).line, 1);
}

TEST(BdfDeck, ImplicitBlankContinuations) {
  std::string text = small({"PBAR", "1", "2", "1.0"}) + small({"", "11.", "", "13."}) +
                     small({"", "21."});
  auto d = read_deck_text(text, "c.bdf");
  const BulkCard& c = only_card(d);
  expect_fields(c, {{3, "1.0"}, {4, ""}, {8, ""}, {9, "11."}, {10, ""}, {11, "13."}, {17, "21."}});
}

TEST(BdfDeck, ShortFirstLineStillPadsToEightFields) {
  // The parent line ends after field 3; the continuation must still start at flat index 9.
  auto d = read_deck_text("CBAR,1,2\n,3.\n", "c.bdf");
  const BulkCard& c = only_card(d);
  expect_fields(c, {{1, "1"}, {2, "2"}, {8, ""}, {9, "3."}});
}

TEST(BdfDeck, SmallFieldCardContinuedByFreeFieldLine) {
  std::string text = small({"PBAR", "1", "2", "1.0", "2.0", "3.0", "4.0", "", "", "+A"}) +
                     "+A,11.,12.,,14.\n";
  auto d = read_deck_text(text, "m.bdf");
  const BulkCard& c = only_card(d);
  expect_fields(c, {{3, "1.0"}, {6, "4.0"}, {9, "11."}, {10, "12."}, {11, ""}, {12, "14."}});
}

TEST(BdfDeck, FreeFieldCardContinuedBySmallFieldLine) {
  std::string text = "PBAR,1,2,1.0,2.0,3.0,4.0,,,+A\n" + small({"+A", "11.", "12.", "", "14."}) +
                     small({"", "", "", "", "", "", "", "", "28."});
  auto d = read_deck_text(text, "m.bdf");
  const BulkCard& c = only_card(d);
  expect_fields(c, {{3, "1.0"}, {6, "4.0"}, {9, "11."}, {10, "12."}, {12, "14."}, {24, "28."}});
}

TEST(BdfDeck, CommentsAreIgnored) {
  std::string text =
      "$ a comment line\n"
      "GRID,1,,1.,2.,3. $ trailing comment, with a comma\n"
      "$ between cards\n" +
      small({"GRID", "2", "", "4.0", "5.0", "6.0"}).substr(0, 48) + "$ comment 7.0\n" +
      "   $ indented comment\n";
  auto d = read_deck_text(text, "c.bdf");
  ASSERT_EQ(d.cards.size(), 2u);
  expect_fields(d.cards[0], {{1, "1"}, {3, "1."}, {5, "3."}});
  expect_fields(d.cards[1], {{1, "2"}, {3, "4.0"}, {5, "6.0"}, {6, ""}});
  EXPECT_EQ(d.cards[1].where.line, 4);
}

TEST(BdfDeck, CommentBetweenParentAndContinuation) {
  auto d = read_deck_text("PBAR,1,2,1.,,,,,,+A\n$ comment in between\n\n+A,9.\n", "c.bdf");
  const BulkCard& c = only_card(d);
  expect_fields(c, {{3, "1."}, {9, "9."}});
  ASSERT_EQ(c.lines.size(), 2u);
  EXPECT_EQ(c.lines[1], 4);
}

TEST(BdfDeck, EnddataStopsReading) {
  auto d = read_deck_text("BEGIN BULK\nGRID,1,,0.,0.,0.\nENDDATA\nGRID,2,,0.,0.,0.\nthis is not a card\n",
                          "e.bdf");
  EXPECT_TRUE(d.has_bulk_marker);
  ASSERT_EQ(d.cards.size(), 1u) << "cards after ENDDATA must not be read";
  EXPECT_EQ(d.cards[0].field(1), "1");
}

TEST(BdfDeck, ExecutiveControlSolNumberAndNastranStatement) {
  std::string text =
      "NASTRAN BARMASS=1, SYSTEM(151)=1\n"
      "ID flexrom test\n"
      "SOL 103\n"
      "CEND\n"
      "BEGIN BULK\n"
      "GRID,1,,0.,0.,0.\n";
  auto d = read_deck_text(text, "x.bdf");
  ASSERT_TRUE(d.executive.sol.has_value());
  EXPECT_EQ(*d.executive.sol, 103);
  ASSERT_TRUE(d.executive.nastran.count("BARMASS")) << "NASTRAN BARMASS=1 not recorded";
  EXPECT_EQ(d.executive.nastran.at("BARMASS"), "1");
  EXPECT_EQ(d.cards.size(), 1u);
}

TEST(BdfDeck, ExecutiveControlNamedSolutions) {
  for (auto [name, number] : {std::pair<const char*, int>{"SEMODES", 103}, {"SESTATIC", 101},
                              {"sol 101", 101}}) {
    std::string line = std::string(name).rfind("sol", 0) == 0 ? std::string(name) : "SOL " + std::string(name);
    auto d = read_deck_text(line + "\nCEND\nBEGIN BULK\n", "x.bdf");
    ASSERT_TRUE(d.executive.sol.has_value()) << line;
    EXPECT_EQ(*d.executive.sol, number) << line;
  }
}

TEST(BdfDeck, CaseControlSubcasesInheritGlobalEntries) {
  std::string text =
      "SOL 101\n"
      "CEND\n"
      "TITLE = Wing box\n"
      "LOAD = 10\n"
      "SPC = 100\n"
      "METH = 1\n"
      "DISP(PLOT) = ALL\n"
      "SUBCASE 1\n"
      "  SUBTITLE = Up bending\n"
      "  LOAD = 20\n"
      "SUBCASE = 2\n"
      "  SPC = 200\n"
      "BEGIN BULK\n"
      "GRID,1,,0.,0.,0.\n";
  auto d = read_deck_text(text, "cc.bdf");
  const auto& cc = d.case_control;
  EXPECT_EQ(cc.global.integer("LOAD"), 10);
  EXPECT_EQ(cc.global.integer("METHOD"), 1) << "METH abbreviates METHOD";
  EXPECT_TRUE(cc.global.entries.count("DISPLACEMENT")) << "DISP(PLOT) abbreviates DISPLACEMENT";
  ASSERT_EQ(cc.subcases.size(), 2u);
  const auto& s1 = cc.subcases[0];
  const auto& s2 = cc.subcases[1];
  EXPECT_EQ(s1.id, 1);
  EXPECT_EQ(s2.id, 2);
  EXPECT_EQ(s1.integer("LOAD"), 20) << "own LOAD";
  EXPECT_EQ(s1.integer("SPC"), 100) << "inherited SPC";
  EXPECT_EQ(s1.integer("METHOD"), 1) << "inherited METHOD";
  EXPECT_EQ(s1.label(), "Up bending") << "SUBTITLE keeps its case";
  EXPECT_EQ(s2.integer("LOAD"), 10) << "inherited LOAD";
  EXPECT_EQ(s2.integer("SPC"), 200) << "own SPC";
  EXPECT_EQ(s2.integer("METHOD"), 1) << "inherited METHOD";
  EXPECT_EQ(cc.global.entries.at("TITLE"), "Wing box");
  EXPECT_FALSE(s1.integer("MPC").has_value()) << "nothing set, nothing inherited";
}

TEST(BdfDeck, IncludeRelativeToTheIncludingFileNested) {
  TempDir dir;
  dir.write("model/parts/beam.bdf",
            "$ beam part\n"
            "GRID,2,,1.,0.,0.\n"
            "INCLUDE 'props/pbar.bdf'\n"
            "GRID,3,,2.,0.,0.\n");
  dir.write("model/parts/props/pbar.bdf", "PBAR,1,2,1.,,,,,,+A\n+A,5.\n");
  std::string main = dir.write("model/main.bdf",
                               "SOL 103\n"
                               "CEND\n"
                               "BEGIN BULK\n"
                               "GRID,1,,0.,0.,0.\n"
                               "include 'parts/beam.bdf'\n"
                               "GRID,4,,3.,0.,0.\n"
                               "ENDDATA\n");
  auto d = read_deck(main);
  ASSERT_EQ(d.cards.size(), 5u);
  std::vector<std::string> ids;
  for (const auto& c : d.cards) ids.push_back(c.name + c.field(1));
  EXPECT_EQ(ids, (std::vector<std::string>{"GRID1", "GRID2", "PBAR1", "GRID3", "GRID4"}));
  auto file_of = [](const BulkCard& c) { return std::filesystem::path(c.where.file).lexically_normal(); };
  EXPECT_EQ(file_of(d.cards[1]), (dir.path() / "model/parts/beam.bdf").lexically_normal());
  EXPECT_EQ(d.cards[1].where.line, 2);
  EXPECT_EQ(file_of(d.cards[2]), (dir.path() / "model/parts/props/pbar.bdf").lexically_normal());
  EXPECT_EQ(d.cards[2].where.line, 1);
  EXPECT_EQ(d.cards[2].field(9), "5.") << "continuation inside the included file";
  EXPECT_EQ(d.cards[3].where.line, 4);
  EXPECT_EQ(file_of(d.cards[4]), std::filesystem::path(main).lexically_normal());
  EXPECT_EQ(d.cards[4].where.line, 6);
}

TEST(BdfDeck, IncludeFromInMemoryTextResolvesAgainstItsName) {
  TempDir dir;
  dir.write("sub/g.bdf", "GRID,9,,0.,0.,0.\n");
  std::string name = (dir.path() / "virtual.bdf").string();
  auto d = read_deck_text("GRID,1,,0.,0.,0.\nINCLUDE 'sub/g.bdf'\n", name);
  ASSERT_EQ(d.cards.size(), 2u);
  EXPECT_EQ(d.cards[1].field(1), "9");
}

TEST(BdfDeck, IncludeNameSplitOverTwoLines) {
  TempDir dir;
  dir.write("a/long_name.bdf", "GRID,5,,0.,0.,0.\n");
  std::string main = dir.write("m.bdf", "INCLUDE 'a/\n long_name.bdf'\n");
  auto d = read_deck(main);
  ASSERT_EQ(d.cards.size(), 1u);
  EXPECT_EQ(d.cards[0].field(1), "5");
}

TEST(BdfDeck, IncludeCycleIsReported) {
  TempDir dir;
  std::string main = dir.write("self.bdf", "GRID,1,,0.,0.,0.\nINCLUDE 'self.bdf'\n");
  flexrom::core::DeckReadOptions opt;
  opt.max_include_depth = 5;
  EXPECT_THROW(read_deck(main, opt), flexrom::InputError);
}

TEST(BdfDeck, MissingIncludeFileNamesTheIncludingLine) {
  TempDir dir;
  std::string main = dir.write("m.bdf", "GRID,1,,0.,0.,0.\nINCLUDE 'nothere.bdf'\n");
  try {
    read_deck(main);
    ADD_FAILURE() << "missing include should throw";
  } catch (const flexrom::InputError& e) {
    std::string expected = main + ":2: INCLUDE: cannot open '" + (dir.path() / "nothere.bdf").string() + "'";
    EXPECT_EQ(std::string(e.what()), expected);
  }
}
