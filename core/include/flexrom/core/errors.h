#pragma once
// Error types shared by every flexrom library.
//
// InputError: the user's input is wrong (a deck, a case file, a table). Its message names the
// file, the line, the card and its id, e.g. `wing.bdf:412: CQUAD4 1001: GRID 17 is not defined`.
// The command line prints it and exits with status 2.
//
// NumericalError: the input is well formed but the numbers say no (singular matrix, mechanism,
// no convergence). Solvers prefer to report these in their Summary; where a function has no
// Summary to fill it throws this, and the command line exits with status 3.
#include <stdexcept>
#include <string>

namespace flexrom {

struct SourceLocation {
  std::string file;
  int line = 0;
  std::string str() const { return file.empty() ? std::string("<input>") : file + ":" + std::to_string(line); }
};

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
  // "<file>:<line>: <card> <id>: <what>"
  InputError(const SourceLocation& where, const std::string& card, long id, const std::string& what)
      : std::runtime_error(where.str() + ": " + card + (id != 0 ? " " + std::to_string(id) : "") +
                           ": " + what) {}
};

class NumericalError : public std::runtime_error {
 public:
  explicit NumericalError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace flexrom
