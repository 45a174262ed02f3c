// flexrom run MODEL: the deck's SOL 101, 103, 109 or 129 with its case control.
#include <fmt/format.h>

#include "cli/command.h"
#include "flexrom/core/bdf_reader.h"

namespace flexrom::cli {

Command add_run_command(CLI::App& app) {
  auto c = std::make_shared<Common>();
  auto nodes = std::make_shared<std::string>();
  auto* sub = app.add_subcommand("run", "run the deck's SOL 101, 103, 109 or 129 with its case control");
  c->add_to(sub);
  sub->add_option("--nodes", *nodes, "grids to report (SOL 101, 109, 129)");
  sub->add_option("-o,--output", c->output, "HDF5 results file");
  return {sub, [c, nodes] {
            core::Model m = core::read_model(c->model);
            int sol = m.executive.sol.value_or(0);
            if (sol == 103) return run_modes(*c, ModesArgs{});
            if (sol == 101) return run_static(*c, *nodes);
            if (sol == 109 || sol == 129) {
              TransientArgs t;
              t.nodes = *nodes;
              return run_transient(*c, t);
            }
            fmt::print(stderr, "error: {}: SOL {} is not supported (flexrom runs SOL 101, 103, 109 and 129)\n", c->model,
                       sol ? std::to_string(sol) : std::string("(none given)"));
            return 2;
          }};
}

}  // namespace flexrom::cli
