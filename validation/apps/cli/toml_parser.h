#pragma once
// toml++ for every translation unit of flexrom (include this, never <toml++/toml.h> directly, so
// that all of them see the same definitions).
//
// Guard against a defect of Debian's toml++ 3.3.0: a table header whose first character after
// '[' / '[[' (and blanks) cannot start a key -- "[#", "[+", "[[[1]]]", "[ é]" -- reaches
// parser::parse_key() in breach of its precondition
//     TOML_ASSERT_ASSUME(is_bare_key_character(*cp) || is_string_delimiter(*cp))
// (fixed upstream: marzer/tomlplusplus pull request #301, after 3.4.0). With assertions on (the
// clang fuzz build) that aborts the process; as __builtin_assume (clang with NDEBUG) it is
// undefined behaviour that lets the compiler drop the check behind it. parse_key() itself goes on
// to reject the character as a parse error ("expected bare key starting character or string
// delimiter, saw '#'", with line and column), which is the upstream fix's behaviour and what the
// gcc Release build (where the macro expands to nothing) already does. So the precondition
// macro is made a no-op here, in every build; the parser's own errors, which flexrom reports as
// InputError with file and line, are untouched. Found by tools/fuzz.sh toml; the inputs are kept
// in tests/fuzz/toml/toml_header_*.toml and tests/malformed/toml/header_*.toml.
#include <toml++/impl/preprocessor.h>  // #pragma once: toml.h below does not redefine the macros
#undef TOML_ASSERT_ASSUME
#define TOML_ASSERT_ASSUME(expr) static_assert(true)
#include <toml++/toml.h>
