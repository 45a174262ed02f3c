// Helpers shared by the subcommands (cli/command.h).
#include <fmt/format.h>
#include <unistd.h>

#include <sstream>

#include "cli/command.h"
#include "flexrom/core/bdf_reader.h"
#include "flexrom/core/errors.h"
#include "flexrom/core/hdf5_io.h"

namespace flexrom::cli {

void Common::add_to(CLI::App* sub, const std::string& what) {
  sub->add_option("model", model, what)->required()->check(CLI::ExistingFile);
  sub->add_flag("--json", json, "print one JSON object on stdout");
  sub->add_flag("-q,--quiet", quiet, "no progress or tables");
}

core::Model load_model(const Common& c) {
  core::Model m = core::read_model(c.model);
  std::string ignored = core::ignored_cards_summary(m);
  if (!ignored.empty() && !c.quiet) fmt::print(stderr, "warning: {}: {}\n", c.model, ignored);
  if (!c.quiet)
    for (const auto& w : m.quality_warnings) fmt::print(stderr, "warning: {}: {}\n", c.model, w);
  return m;
}

void say(const Common& c, const std::string& s) {
  if (!c.quiet && !c.json) fmt::print("{}", s);
}

bool show_progress(const Common& c) { return !c.quiet && !c.json && isatty(STDERR_FILENO); }

std::vector<int> parse_id_list(const std::string& s, const std::string& option) {
  std::vector<int> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    size_t colon = item.find(':');
    try {
      if (colon == std::string::npos) {
        out.push_back(std::stoi(item));
      } else {
        int a = std::stoi(item.substr(0, colon)), b = std::stoi(item.substr(colon + 1));
        for (int k = a; k <= b; ++k) out.push_back(k);
      }
    } catch (...) {
      throw InputError(option + ": cannot read '" + item + "' (use 1,5,10:20)");
    }
  }
  return out;
}

void write_dof_map(core::H5Writer& h5, const core::DofMap& map, const std::string& group) {
  std::vector<long> node, comp;
  for (const auto& d : map.dofs()) {
    node.push_back(d.grid);
    comp.push_back(d.component);
  }
  h5.write(group + "/node_id", node);
  h5.write(group + "/component", comp);
}

}  // namespace flexrom::cli
