// flexrom: the command line. One subcommand per file in cli/ (cli/command.h).
//   flexrom modes  MODEL.bdf [-n N] [-o OUT.h5] [--json]
//   flexrom mass   MODEL.bdf [--grid G] [--json]
//   flexrom static MODEL.bdf [--nodes 1,31] [-o OUT.h5] [--json]
//   flexrom run    MODEL.bdf            (the deck's SOL 101 / 103 / 109 / 129 with its case control)
//   flexrom reduce cb MODEL.bdf --boundary ... -n N [--resvec GRIDS] -o OUT.h5
//   flexrom transient MODEL.bdf|ASSEMBLY.toml [--nodes 1,21] [--gaps 11,12] [-o OUT.h5] [--json]
// Exit status: 0 ok, 2 bad input (file:line: card id: what), 3 numerical failure.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cli/command.h"
#include "flexrom/core/errors.h"

using namespace flexrom;

int main(int argc, char** argv) {
  CLI::App app{"flexrom: reduced-order models and validation for aircraft structural dynamics"};
  app.require_subcommand(1);
  std::vector<cli::Command> commands = {
      cli::add_modes_command(app),
      cli::add_mass_command(app),
      cli::add_static_command(app),
      cli::add_run_command(app),
      cli::add_reduce_command(app),
      cli::add_transfer_command(app),
      cli::add_transient_command(app),
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    for (const auto& cmd : commands)
      if (*cmd.app) return cmd.run();
  } catch (const InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const NumericalError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 3;
  }
  return 0;
}
