#pragma once
// Nastran input file lexer: splits a deck into executive control, case control and bulk data
// cards, resolving INCLUDE, comments, small-field, large-field and free-field formats and
// continuation lines (explicit markers and implicit blank ones, mixed within one card).
//
// Field indexing follows Nastran's numbering as a flat list: fields[0] is the card name
// (field 1 of the first line), fields[1..8] are fields 2..9 of the first line, fields[9..16]
// fields 2..9 of the first continuation, and so on. Continuation markers are dropped.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "flexrom/core/errors.h"

namespace flexrom::core {

struct BulkCard {
  std::string name;                 // upper case, without the large-field '*'
  std::vector<std::string> fields;  // fields[0] == name; trimmed, upper case
  SourceLocation where;             // first line of the card
  std::vector<int> lines;           // source line of every physical line of the card
  std::vector<size_t> line_start;   // flat index of the first data field of each physical line
  std::vector<std::string> files;   // source file of every physical line (INCLUDE may split)

  bool blank(size_t i) const { return i >= fields.size() || fields[i].empty(); }
  const std::string& field(size_t i) const;
  // Source location of the line that holds flat field i.
  SourceLocation where_field(size_t i) const;
};

// One subcase of case control. Values not set in a subcase are inherited from the global part
// (above the first SUBCASE), as Nastran does.
struct Subcase {
  int id = 0;  // 0 = the global (default) subcase
  std::map<std::string, std::string> entries;  // LOAD -> "10", SPC -> "100", METHOD -> "1", ...
  std::optional<int> integer(const std::string& key) const;
  std::string label() const;  // SUBTITLE, else LABEL, else ""
};

struct CaseControl {
  Subcase global;
  std::vector<Subcase> subcases;  // resolved: each already contains the inherited global entries
};

struct ExecutiveControl {
  std::optional<int> sol;                      // 101, 103, ... (SESTATIC/SEMODES mapped)
  std::map<std::string, std::string> nastran;  // NASTRAN statement keywords (BARMASS=1, ...)
};

struct Deck {
  std::string path;
  ExecutiveControl executive;
  CaseControl case_control;
  bool has_bulk_marker = false;  // BEGIN BULK seen (else the whole file is bulk data)
  std::vector<BulkCard> cards;
};

struct DeckReadOptions {
  int max_include_depth = 20;
};

// Reads a deck from a file; throws InputError with file:line on malformed input.
Deck read_deck(const std::string& path, const DeckReadOptions& options = {});
// Reads a deck held in memory (`name` is used in messages and to resolve INCLUDE).
Deck read_deck_text(const std::string& text, const std::string& name,
                    const DeckReadOptions& options = {});

}  // namespace flexrom::core
