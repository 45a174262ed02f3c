// Regression check of the toml++ guard in validation/apps/cli/toml_parser.h, compiled with
// assertions on (-UNDEBUG), as the clang fuzz build that found the defect is: table headers whose
// first character cannot start a key must come back as toml::parse_error naming the character
// (line and column), not abort in toml++'s parse_key() precondition (Debian toml++ 3.3.0;
// marzer/tomlplusplus pull request #301). Without the guard this program aborts on the first case.
#ifdef NDEBUG
#error "toml_guard_check must be compiled with assertions on"
#endif
#include <cstdio>
#include <string>
#include <string_view>

#include "cli/toml_parser.h"

int main() {
  // the headers found by tools/fuzz.sh toml (tests/fuzz/toml/toml_header_*.toml), reduced, and
  // the upstream pull request's cases
  const std::string_view cases[] = {"[#", "[+x]\n", "[ \xc3\xa9]\n", "[[[1]]]\n", "[[=\n", "a = 1\n[ # c\nb = 2\n"};
  int bad = 0;
  for (auto text : cases) {
    try {
      (void)toml::parse(text, std::string_view("case.toml"));
      std::printf("FAIL: '%.*s' parsed\n", int(text.size()), text.data());
      ++bad;
    } catch (const toml::parse_error& e) {
      const std::string what(e.description());
      const bool named = what.find("expected bare key starting character or string delimiter") != std::string::npos;
      std::printf("%s: '%.*s' -> line %u column %u: %s\n", named ? "ok" : "FAIL (other message)", int(text.size()),
                  text.data(), unsigned(e.source().begin.line), unsigned(e.source().begin.column), what.c_str());
      if (!named) ++bad;
    }
  }
  return bad == 0 ? 0 : 1;
}
