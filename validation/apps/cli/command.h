#pragma once
// One flexrom subcommand per source file. Each file defines an add_<name>_command() that
// registers its options on the parent CLI11 app and returns what main() runs when the
// subcommand was given. Shared helpers for output and messages live here too.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

#include "flexrom/core/model.h"
#include "flexrom/core/structural_matrices.h"

namespace flexrom {
using core::DofRef;
}

namespace flexrom::core {
class H5Writer;
}

namespace flexrom::cli {

// Options that every subcommand reading one input file has.
struct Common {
  std::string model;   // the input (deck, reduced model, case file)
  std::string output;  // -o, when the subcommand writes one
  bool json = false;
  bool quiet = false;
  // `model` (positional, must exist), --json, -q.
  void add_to(CLI::App* sub, const std::string& what = "Nastran bulk data file");
};

struct Command {
  CLI::App* app = nullptr;
  std::function<int()> run;  // exit status: 0 ok, 2 bad input, 3 numerical failure
};

// Read a deck and print the one-line summary of cards that have no effect.
core::Model load_model(const Common& c);
// Print to stdout unless --quiet or --json.
void say(const Common& c, const std::string& s);
// Print a progress line on stderr only when it is a terminal and neither --quiet nor --json.
bool show_progress(const Common& c);
// "1,5,10:20" -> {1, 5, 10, ..., 20}; `option` names the flag in the error message.
std::vector<int> parse_id_list(const std::string& s, const std::string& option = "--nodes");
// /group/node_id, /group/component of a DOF map.
void write_dof_map(core::H5Writer& h5, const core::DofMap& map, const std::string& group);

Command add_modes_command(CLI::App& app);
Command add_mass_command(CLI::App& app);
Command add_static_command(CLI::App& app);
Command add_run_command(CLI::App& app);
Command add_reduce_command(CLI::App& app);
Command add_transfer_command(CLI::App& app);

// The SOL 103 / SOL 101 runs that `run` dispatches to.
struct ModesArgs {
  std::optional<int> n_modes;
  std::string method;  // block, lanczos, dense; empty: automatic (block, or dense for reduced models)
  int block_size = 0;
};
int run_modes(const Common& c, const ModesArgs& a);
int run_static(const Common& c, const std::string& nodes);

// flexrom transient (SOL 129 / SOL 109), also what `run` dispatches those to.
struct TransientArgs {
  std::string nodes, gaps;
  std::string method = "newmark";
  double alpha = -0.05;
  bool static_start = false;
  double damping = 0;
  int damping_modes = 20;
  std::string solver = "auto";
};
int run_transient(const Common& c, const TransientArgs& a);

Command add_transient_command(CLI::App& app);

}  // namespace flexrom::cli
