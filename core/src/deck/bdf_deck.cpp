// Nastran deck lexer. See bdf_deck.h for the field numbering.
#include "flexrom/core/bdf_deck.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace flexrom::core {
namespace {

struct Line {
  std::string text;
  SourceLocation where;
};

std::string upper(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(const std::string& s) {
  size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return {};
  size_t b = s.find_last_not_of(" \t\r\n");
  return s.substr(a, b - a + 1);
}

std::string expand_tabs(const std::string& s) {
  if (s.find('\t') == std::string::npos) return s;
  std::string out;
  for (char c : s) {
    if (c == '\t') {
      do out.push_back(' ');
      while (out.size() % 8 != 0);
    } else {
      out.push_back(c);
    }
  }
  return out;
}

std::string strip_comment(const std::string& s) {
  size_t p = s.find('$');
  return p == std::string::npos ? s : s.substr(0, p);
}

bool starts_with_keyword(const std::string& upper_trimmed, const char* kw) {
  size_t n = std::char_traits<char>::length(kw);
  if (upper_trimmed.compare(0, n, kw) != 0) return false;
  return upper_trimmed.size() == n || !std::isalnum(static_cast<unsigned char>(upper_trimmed[n]));
}

std::vector<Line> split_lines(const std::string& text, const std::string& file) {
  std::vector<Line> lines;
  std::istringstream in(text);
  std::string s;
  int n = 0;
  while (std::getline(in, s)) {
    ++n;
    if (!s.empty() && s.back() == '\r') s.pop_back();
    // A deck is text: a control byte (NUL, ESC, ...) means a binary or UTF-16 file, which would
    // otherwise surface as a confusing card-name or field error with unprintable characters.
    for (size_t k = 0; k < s.size(); ++k) {
      unsigned char c = static_cast<unsigned char>(s[k]);
      if ((c < 0x20 && c != '\t' && c != '\f' && c != '\v') || c == 0x7f)
        throw InputError(SourceLocation{file, n}.str() +
                         fmt::format(": byte 0x{:02x} in column {} is not text (a binary or UTF-16 file?)", c, k + 1));
    }
    lines.push_back({expand_tabs(s), {file, n}});
  }
  return lines;
}

std::string read_file(const std::string& path, const SourceLocation* from) {
  const std::string who = from ? from->str() + ": INCLUDE: '" + path + "'" : path;
  std::error_code ec;
  auto st = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st))
    throw InputError(who + (std::filesystem::is_directory(st) ? ": is a directory, not a deck" : ": is not a regular file"));
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    if (from) throw InputError(from->str() + ": INCLUDE: cannot open '" + path + "'");
    throw InputError(path + ": cannot open file");
  }
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// Replaces INCLUDE statements (anywhere in the deck) by the lines of the included file.
// The file name is quoted and may continue over several lines; it is relative to the
// directory of the including file.
void expand_includes(const std::vector<Line>& in, const std::string& dir, int depth,
                     const DeckReadOptions& opt, std::vector<Line>& out) {
  for (size_t i = 0; i < in.size(); ++i) {
    std::string u = upper(trim(strip_comment(in[i].text)));
    if (!starts_with_keyword(u, "INCLUDE")) {
      out.push_back(in[i]);
      continue;
    }
    if (depth >= opt.max_include_depth)
      throw InputError(in[i].where.str() + ": INCLUDE: nested deeper than " +
                       std::to_string(opt.max_include_depth) + " levels (a file includes itself?)");
    // Gather the quoted name, possibly over continuation lines.
    std::string raw = trim(in[i].text);
    raw = trim(raw.substr(7));
    std::string name;
    size_t q1 = raw.find('\'');
    if (q1 == std::string::npos) {
      name = trim(strip_comment(raw));  // unquoted: a single word
    } else {
      std::string rest = raw.substr(q1 + 1);
      size_t j = i;
      while (rest.find('\'') == std::string::npos) {
        if (++j >= in.size())
          throw InputError(in[i].where.str() + ": INCLUDE: file name has no closing quote");
        rest += trim(in[j].text);
      }
      name = rest.substr(0, rest.find('\''));
      i = j;
    }
    if (name.empty()) throw InputError(in[i].where.str() + ": INCLUDE: no file name");
    std::filesystem::path p(name);
    if (p.is_relative()) p = std::filesystem::path(dir) / p;
    std::string text = read_file(p.string(), &in[i].where);
    auto sub = split_lines(text, p.string());
    expand_includes(sub, p.parent_path().string(), depth + 1, opt, out);
  }
}

// ---- executive and case control -------------------------------------------------------------

void parse_executive(const std::vector<Line>& lines, ExecutiveControl& exec) {
  for (const auto& l : lines) {
    std::string u = upper(trim(strip_comment(l.text)));
    if (u.empty()) continue;
    if (starts_with_keyword(u, "SOL")) {
      std::string v = trim(u.substr(3));
      v = v.substr(0, v.find_first_of(" ,"));
      static const std::map<std::string, int> named = {
          {"SESTATIC", 101}, {"STATICS", 101}, {"SEMODES", 103}, {"MODES", 103},
          {"SEDTRAN", 109},  {"NLTRAN", 129}};
      if (auto it = named.find(v); it != named.end()) {
        exec.sol = it->second;
      } else {
        try {
          exec.sol = std::stoi(v);
        } catch (...) {
          throw InputError(l.where.str() + ": SOL: cannot read solution sequence '" + v + "'");
        }
      }
    } else if (starts_with_keyword(u, "NASTRAN")) {
      std::string rest = u.substr(7);
      std::stringstream ss(rest);
      std::string item;
      while (std::getline(ss, item, ',')) {
        size_t eq = item.find('=');
        if (eq == std::string::npos) continue;
        exec.nastran[trim(item.substr(0, eq))] = trim(item.substr(eq + 1));
      }
    }
  }
}

// Case control keywords may be abbreviated to their first four letters.
std::string canonical_case_key(const std::string& key) {
  static const char* known[] = {"LOAD", "SPC", "MPC", "METHOD", "SUBTITLE", "LABEL", "TITLE",
                                "DISPLACEMENT", "ECHO", "STRESS", "FORCE", "SPCFORCES", "OLOAD",
                                "VECTOR", "SUBCASE", "ANALYSIS",
                                // transient response (TSTEP before TSTEPNL: "TSTEP" is a prefix of it)
                                "DLOAD", "TSTEP", "TSTEPNL"};
  for (const char* k : known) {
    std::string ks(k);
    if (key == ks) return ks;
    if (key.size() >= 4 && ks.compare(0, key.size(), key) == 0) return ks;
  }
  return key;
}

void parse_case_control(const std::vector<Line>& lines, CaseControl& cc) {
  Subcase* current = &cc.global;
  std::vector<Subcase> subs;
  for (const auto& l : lines) {
    std::string t = trim(strip_comment(l.text));
    if (t.empty()) continue;
    std::string u = upper(t);
    if (starts_with_keyword(u, "SUBCASE") || starts_with_keyword(u, "SUBC")) {
      std::string v = trim(u.substr(u.find_first_of(" =") == std::string::npos
                                        ? u.size()
                                        : u.find_first_of(" =")));
      if (!v.empty() && v[0] == '=') v = trim(v.substr(1));
      Subcase s;
      try {
        s.id = std::stoi(v);
      } catch (...) {
        throw InputError(l.where.str() + ": SUBCASE: needs an integer id");
      }
      subs.push_back(s);
      current = &subs.back();
      continue;
    }
    size_t eq = t.find('=');
    if (eq == std::string::npos) continue;  // BEGIN, OUTPUT(...), etc.
    std::string key = upper(trim(t.substr(0, eq)));
    key = key.substr(0, key.find('('));
    key = trim(key);
    std::string value = trim(t.substr(eq + 1));
    std::string ckey = canonical_case_key(key);
    if (ckey != "TITLE" && ckey != "SUBTITLE" && ckey != "LABEL") value = upper(value);
    // set selections that flexrom acts on name a set by its integer id
    if (ckey == "LOAD" || ckey == "SPC" || ckey == "MPC" || ckey == "METHOD") {
      bool digits = !value.empty() && value.find_first_not_of("0123456789") == std::string::npos;
      if (!digits || value.size() > 9)
        throw InputError(l.where.str() + ": " + ckey + " = " + value + ": needs the integer id of a set");
    }
    current->entries[ckey] = value;
  }
  for (auto& s : subs) {
    for (const auto& [k, v] : cc.global.entries)
      if (!s.entries.count(k)) s.entries[k] = v;
  }
  cc.subcases = std::move(subs);
}

// ---- bulk data ------------------------------------------------------------------------------

enum class Format { Small, Large, Free };

struct PhysicalLine {
  Format format;
  std::string first;              // field 1 (name or continuation marker), trimmed, upper
  std::vector<std::string> data;  // 8 fields (small/free) or 4 (large)
  std::string marker;             // field 10 (explicit continuation marker), trimmed
  SourceLocation where;
};

std::string fixed_field(const std::string& s, size_t start, size_t width) {
  if (start >= s.size()) return {};
  return upper(trim(s.substr(start, width)));
}

PhysicalLine lex_line(const std::string& raw, const SourceLocation& where) {
  PhysicalLine pl;
  pl.where = where;
  std::string s = strip_comment(raw);
  if (s.find(',') != std::string::npos) {
    pl.format = Format::Free;
    std::vector<std::string> parts;
    std::stringstream ss(s);
    std::string item;
    while (std::getline(ss, item, ',')) parts.push_back(upper(trim(item)));
    if (!s.empty() && s.back() == ',') parts.push_back("");
    pl.first = parts.empty() ? "" : parts[0];
    bool large = !pl.first.empty() && (pl.first.back() == '*' || pl.first[0] == '*');
    size_t per_line = large ? 4 : 8;
    if (large) pl.format = Format::Large;
    for (size_t i = 1; i < parts.size(); ++i) {
      if (i <= per_line) {
        pl.data.push_back(parts[i]);
      } else if (i == per_line + 1) {
        pl.marker = parts[i];
      } else if (!parts[i].empty()) {
        throw InputError(where.str() + ": free-field line has more than " +
                         std::to_string(per_line + 2) + " fields");
      }
    }
    pl.data.resize(per_line);
    return pl;
  }
  pl.first = fixed_field(s, 0, 8);
  // a large-field card's name ends with '*'; its continuation lines start with '*' ('*', '*G1')
  bool large = !pl.first.empty() && (pl.first.back() == '*' || pl.first[0] == '*');
  if (large) {
    pl.format = Format::Large;
    for (int k = 0; k < 4; ++k) pl.data.push_back(fixed_field(s, 8 + 16 * k, 16));
    pl.marker = fixed_field(s, 72, 8);
  } else {
    pl.format = Format::Small;
    for (int k = 0; k < 8; ++k) pl.data.push_back(fixed_field(s, 8 + 8 * k, 8));
    pl.marker = fixed_field(s, 72, 8);
  }
  return pl;
}

bool is_continuation(const PhysicalLine& pl) {
  return pl.first.empty() || pl.first[0] == '+' || pl.first[0] == '*';
}

void append_line(BulkCard& card, const PhysicalLine& pl) {
  size_t n = card.fields.size() - 1;  // data fields so far
  if (pl.format != Format::Large || n % 8 != 4) {
    // a small-field, free-field or leading large-field line starts a new 8-field line
    size_t padded = (n + 7) / 8 * 8;
    card.fields.resize(padded + 1);
  }
  card.line_start.push_back(card.fields.size());
  card.lines.push_back(pl.where.line);
  card.files.push_back(pl.where.file);
  for (const auto& d : pl.data) card.fields.push_back(d);
}

bool valid_card_name(const std::string& name) {
  if (name.empty() || !std::isalpha(static_cast<unsigned char>(name[0]))) return false;
  return std::all_of(name.begin(), name.end(),
                     [](char c) { return std::isalnum(static_cast<unsigned char>(c)); });
}

void lex_bulk(const std::vector<Line>& lines, std::vector<BulkCard>& cards) {
  std::string pending_marker;  // explicit field-10 marker of the card's last line
  SourceLocation pending_where;
  auto close_card = [&]() {
    if (!cards.empty() && pending_marker.size() > 1 &&
        (pending_marker[0] == '+' || pending_marker[0] == '*')) {
      throw InputError(pending_where.str() + ": " + cards.back().name +
                       (cards.back().blank(1) ? "" : " " + cards.back().fields[1]) +
                       ": truncated card: continuation marker '" + pending_marker +
                       "' but no continuation line follows");
    }
    pending_marker.clear();
  };
  for (const auto& l : lines) {
    std::string body = strip_comment(l.text);
    if (trim(body).empty()) continue;
    std::string u = upper(trim(body));
    if (starts_with_keyword(u, "ENDDATA")) break;
    if (starts_with_keyword(u, "BEGIN")) continue;  // BEGIN BULK repeated (superelements)
    PhysicalLine pl = lex_line(body, l.where);
    if (is_continuation(pl)) {
      if (cards.empty())
        throw InputError(l.where.str() + ": continuation line '" + trim(body).substr(0, 16) +
                         "' has no parent card");
      append_line(cards.back(), pl);
    } else {
      close_card();
      BulkCard c;
      c.name = pl.first;
      if (!c.name.empty() && c.name.back() == '*') c.name.pop_back();
      if (!valid_card_name(c.name))
        throw InputError(l.where.str() + ": cannot read a card name from '" +
                         trim(body).substr(0, 24) + "'");
      c.where = l.where;
      c.fields.push_back(c.name);
      append_line(c, pl);
      cards.push_back(std::move(c));
    }
    pending_marker = pl.marker;
    pending_where = l.where;
  }
  close_card();
  for (auto& c : cards) {
    while (c.fields.size() > 1 && c.fields.back().empty()) c.fields.pop_back();
  }
}

}  // namespace

const std::string& BulkCard::field(size_t i) const {
  static const std::string empty;
  return i < fields.size() ? fields[i] : empty;
}

SourceLocation BulkCard::where_field(size_t i) const {
  SourceLocation w = where;
  for (size_t k = 0; k < line_start.size(); ++k) {
    if (line_start[k] <= i) {
      w.line = lines[k];
      w.file = files[k];
    }
  }
  return w;
}

std::optional<int> Subcase::integer(const std::string& key) const {
  auto it = entries.find(key);
  if (it == entries.end()) return std::nullopt;
  try {
    return std::stoi(it->second);
  } catch (...) {
    return std::nullopt;
  }
}

std::string Subcase::label() const {
  for (const char* k : {"SUBTITLE", "LABEL"}) {
    auto it = entries.find(k);
    if (it != entries.end() && !it->second.empty()) return it->second;
  }
  return {};
}

Deck read_deck_text(const std::string& text, const std::string& name,
                    const DeckReadOptions& options) {
  Deck deck;
  deck.path = name;
  std::vector<Line> lines;
  std::string dir = std::filesystem::path(name).parent_path().string();
  expand_includes(split_lines(text, name), dir, 0, options, lines);

  // Locate CEND and BEGIN BULK.
  std::optional<size_t> cend, bulk;
  for (size_t i = 0; i < lines.size(); ++i) {
    std::string u = upper(trim(strip_comment(lines[i].text)));
    if (!cend && !bulk && starts_with_keyword(u, "CEND")) cend = i;
    if (!bulk && starts_with_keyword(u, "BEGIN")) {
      std::string rest = trim(u.substr(5));
      if (rest.rfind("BULK", 0) == 0 || rest.rfind("SUPER", 0) == 0) bulk = i;
    }
  }
  auto slice = [&](size_t a, size_t b) {
    return std::vector<Line>(lines.begin() + static_cast<long>(a), lines.begin() + static_cast<long>(b));
  };
  size_t bulk_begin = 0;
  if (bulk) {
    deck.has_bulk_marker = true;
    size_t cc_begin = cend ? *cend + 1 : 0;
    if (cend) parse_executive(slice(0, *cend), deck.executive);
    parse_case_control(slice(cc_begin, *bulk), deck.case_control);
    bulk_begin = *bulk + 1;
  } else if (cend) {
    parse_executive(slice(0, *cend), deck.executive);
    parse_case_control(slice(*cend + 1, lines.size()), deck.case_control);
    bulk_begin = lines.size();
  }
  lex_bulk(slice(bulk_begin, lines.size()), deck.cards);
  return deck;
}

Deck read_deck(const std::string& path, const DeckReadOptions& options) {
  return read_deck_text(read_file(path, nullptr), path, options);
}

}  // namespace flexrom::core
