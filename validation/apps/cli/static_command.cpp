// flexrom static MODEL [--nodes 1,31] [-o OUT.h5] [--json]
#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "flexrom/core/analysis.h"
#include "flexrom/core/errors.h"
#include "flexrom/core/hdf5_io.h"

namespace flexrom::cli {

using nlohmann::json;

int run_static(const Common& c, const std::string& nodes_arg) {
  core::Model m = load_model(c);
  core::StaticAnalysis a = core::run_static(m);
  for (size_t k = 0; k < a.summaries.size(); ++k)
    if (!a.summaries[k].ok) {
      fmt::print(stderr, "error: {}: static: {}\n", c.model, a.summaries[k].message);
      return 3;
    }
  for (const auto& s : a.summaries)
    for (const auto& w : s.warnings) fmt::print(stderr, "warning: {}: {}\n", c.model, w);
  std::vector<int> nodes = nodes_arg.empty() ? std::vector<int>{} : parse_id_list(nodes_arg);
  for (int n : nodes)
    if (!m.grids.count(n)) throw InputError("--nodes: GRID " + std::to_string(n) + " is not in " + m.source);
  if (!c.output.empty()) {
    core::H5Writer h5(c.output);
    h5.group("/static");
    h5.group("/dofs");
    Eigen::MatrixXd U(a.g.gset.size(), long(a.cases.size()));
    std::vector<long> ids;
    for (size_t k = 0; k < a.cases.size(); ++k) {
      U.col(long(k)) = a.cases[k].displacements_g;
      ids.push_back(a.cases[k].subcase);
    }
    h5.write("/static/displacements", U);
    h5.write("/static/subcases", ids);
    write_dof_map(h5, a.g.gset, "/dofs");
    h5.attribute("/", "source", m.source);
    h5.attribute("/", "producer", "flexrom static");
    h5.commit();
  }
  if (c.json) {
    json j;
    j["model"] = m.source;
    json subs = json::object();
    for (const auto& sc : a.cases) {
      json per = json::object();
      for (int n : nodes) {
        long base = a.g.gset.index(n, 1);
        per[std::to_string(n)] = std::vector<double>(sc.displacements_g.data() + base, sc.displacements_g.data() + base + 6);
      }
      subs[std::to_string(sc.subcase)] = per;
    }
    j["subcases"] = subs;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  for (const auto& cs : a.constraints) say(c, fmt::format("{}: {}\n", m.source, cs.report()));
  for (const auto& sc : a.cases) {
    say(c, fmt::format("subcase {} (LOAD {}{}){}\n", sc.subcase, sc.load_sid,
                       sc.spc_sid ? fmt::format(", SPC {}", *sc.spc_sid) : "", sc.label.empty() ? "" : ": " + sc.label));
    std::vector<int> shown = nodes;
    if (shown.empty()) {
      // the grid with the largest translation
      long best = 0;
      double bv = -1;
      for (long i = 0; i < sc.displacements_g.size(); ++i)
        if (a.g.gset.dof(i).component <= 3 && std::abs(sc.displacements_g[i]) > bv) {
          bv = std::abs(sc.displacements_g[i]);
          best = i;
        }
      shown.push_back(a.g.gset.dof(best).grid);
      say(c, "  (largest translation; --nodes to choose)\n");
    }
    say(c, "      GRID            T1            T2            T3            R1            R2            R3\n");
    for (int n : shown) {
      long base = a.g.gset.index(n, 1);
      std::string row = fmt::format("  {:8d}", n);
      for (int k = 0; k < 6; ++k) row += fmt::format(" {:13.6e}", sc.displacements_g[base + k]);
      say(c, row + "\n");
    }
  }
  return 0;
}


Command add_static_command(CLI::App& app) {
  auto c = std::make_shared<Common>();
  auto nodes = std::make_shared<std::string>();
  auto* sub = app.add_subcommand("static", "linear statics (SOL 101) of the deck's subcases");
  c->add_to(sub);
  sub->add_option("--nodes", *nodes, "grids to report, e.g. 1,31 or 10:20");
  sub->add_option("-o,--output", c->output, "HDF5 results file");
  return {sub, [c, nodes] { return run_static(*c, *nodes); }};
}

}  // namespace flexrom::cli
