#pragma once
// Typed access to the fields of one bulk data card, with errors that name file, line, card,
// id and field (`beam.bdf:12: CBAR 7: field 4 (GA): expected an integer, got '1.5'`).
#include <optional>
#include <string>

#include "flexrom/core/bdf_deck.h"

namespace flexrom::core {

// Nastran real: `1.5`, `1.5E+3`, `1.5D-3`, and the shorthand exponents without `E`
// (`1.-5` = 1e-5, `4.3444-5`, `.5+3` = 500). A plain integer is accepted as a real.
// Returns nullopt when the text is not a number.
std::optional<double> parse_nastran_real(const std::string& text);
std::optional<long> parse_nastran_int(const std::string& text);

class CardFields {
 public:
  explicit CardFields(const BulkCard& card);
  const BulkCard& card() const { return card_; }
  const std::string& name() const { return card_.name; }
  long id() const { return id_; }
  size_t size() const { return card_.fields.size(); }
  bool blank(size_t i) const { return card_.blank(i); }
  const std::string& raw(size_t i) const { return card_.field(i); }

  long integer(size_t i, const char* label) const;
  long integer_or(size_t i, const char* label, long fallback) const;
  double real(size_t i, const char* label) const;
  double real_or(size_t i, const char* label, double fallback) const;
  std::string string_or(size_t i, const char* label, const std::string& fallback) const;
  bool is_integer(size_t i) const;  // non-blank and integer
  bool is_real(size_t i) const;     // non-blank and a real with '.' or exponent

  // Throws InputError located at field i (or at the card when i == 0).
  [[noreturn]] void fail(size_t i, const std::string& what) const;
  [[noreturn]] void fail(const std::string& what) const { fail(0, what); }

 private:
  const BulkCard& card_;
  long id_ = 0;
};

// Nastran component string ("123456", "0", "" -> {}) as a sorted list of 1..6.
std::string parse_components(const CardFields& f, size_t i, const char* label, bool allow_zero);

}  // namespace flexrom::core
