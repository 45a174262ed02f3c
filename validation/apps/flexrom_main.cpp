// flexrom: the command line.
//   flexrom modes  MODEL.bdf [-n N] [-o OUT.h5] [--json]
//   flexrom mass   MODEL.bdf [--grid G] [--json]
//   flexrom static MODEL.bdf [--nodes 1,31] [-o OUT.h5] [--json]
//   flexrom run    MODEL.bdf            (the deck's SOL 101 / SOL 103 with its case control)
// Exit status: 0 ok, 2 bad input (file:line: card id: what), 3 numerical failure.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "flexrom/core/analysis.h"
#include "flexrom/core/bdf_reader.h"
#include "flexrom/core/hdf5_io.h"

using namespace flexrom;
using nlohmann::json;

namespace {

struct Common {
  std::string model;
  std::string output;
  bool json = false;
  bool quiet = false;
};

core::Model load(const Common& c) {
  core::Model m = core::read_model(c.model);
  std::string ignored = core::ignored_cards_summary(m);
  if (!ignored.empty() && !c.quiet) fmt::print(stderr, "warning: {}: {}\n", c.model, ignored);
  return m;
}

void say(const Common& c, const std::string& s) {
  if (!c.quiet && !c.json) fmt::print("{}", s);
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

int cmd_modes(const Common& c, std::optional<int> n, const std::string& method = "block", int block_size = 0) {
  core::Model m = load(c);
  core::ModalAnalysisOptions opt;
  opt.n_modes = n;
  opt.solver.block_size = block_size;
  if (!c.quiet && !c.json && isatty(STDERR_FILENO))
    opt.solver.progress = [](int restart, int converged, double worst) {
      fmt::print(stderr, "\r  block Krylov: restart {:3d}, {:4d} modes converged, worst residual {:.1e} ", restart,
                 converged, worst);
    };
  if (method == "lanczos") opt.solver.method = core::ModalOptions::Method::Lanczos;
  if (method == "dense") opt.solver.method = core::ModalOptions::Method::Dense;
  core::ModalAnalysis a = core::run_modes(m, opt);
  if (opt.solver.progress) fmt::print(stderr, "\n");
  core::MassProperties mp = core::mass_properties(m, a.g);
  if (!a.summary.converged) {
    std::string where = a.summary.failed_dof >= 0 && a.summary.failed_dof < a.reduced.aset.size()
                            ? " (first zero pivot at " + a.reduced.aset.describe(a.summary.failed_dof) + ")"
                            : "";
    fmt::print(stderr, "error: {}: modes: {}{}\n", c.model, a.summary.message, where);
    return 3;
  }
  if (!c.output.empty()) {
    core::H5Writer h5(c.output);
    h5.group("/modes");
    h5.group("/dofs");
    h5.write("/modes/frequencies_hz", a.modes.frequencies_hz);
    h5.write("/modes/eigenvalues", a.modes.eigenvalues);
    h5.write("/modes/residuals", a.modes.residuals);
    h5.write("/modes/shapes", a.shapes_g);
    write_dof_map(h5, a.g.gset, "/dofs");
    h5.attribute("/", "source", m.source);
    h5.attribute("/", "producer", "flexrom modes");
    h5.attribute("/modes", "normalization", "mass (phi^T M phi = 1)");
    h5.attribute("/modes", "shift", a.summary.shift);
    h5.commit();
  }
  if (c.json) {
    json j;
    j["model"] = m.source;
    j["frequencies_hz"] = std::vector<double>(a.modes.frequencies_hz.data(), a.modes.frequencies_hz.data() + a.modes.size());
    j["mass"] = mp.mass;
    j["dofs"] = a.reduced.aset.size();
    j["max_residual"] = a.summary.max_residual;
    j["shift"] = a.summary.shift;
    j["factor_seconds"] = a.summary.factor_seconds;
    j["solve_seconds"] = a.summary.solve_seconds;
    j["operator_seconds"] = a.summary.operator_seconds;
    j["operator_solves"] = a.summary.operator_solves;
    j["block_solves"] = a.summary.block_solves;
    j["method"] = a.summary.method;
    if (!a.reduced.summary.autospc.empty()) j["autospc_dofs"] = a.reduced.summary.autospc.size();
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  say(c, fmt::format("{}: {}\n", m.source, a.reduced.summary.report()));
  say(c, fmt::format("{} modes by {} (shift {:.4g}, {} restarts, {} right-hand sides in {} block solves; "
                     "factorization {:.3f} s, solves {:.3f} s, rest {:.3f} s)\n", a.modes.size(), a.summary.method,
                     a.summary.shift, a.summary.iterations, a.summary.operator_solves, a.summary.block_solves,
                     a.summary.factor_seconds, a.summary.operator_seconds,
                     a.summary.solve_seconds - a.summary.operator_seconds));
  say(c, "  mode      frequency [Hz]     eigenvalue      residual\n");
  for (long i = 0; i < a.modes.size(); ++i)
    say(c, fmt::format("  {:4d}  {:18.6f}  {:14.6e}  {:10.2e}\n", i + 1, a.modes.frequencies_hz[i],
                       a.modes.eigenvalues[i], a.modes.residuals[i]));
  say(c, fmt::format("total mass {:.6g}\n", mp.mass));
  if (!c.output.empty()) say(c, fmt::format("wrote {}\n", c.output));
  return 0;
}

json matrix_json(const Eigen::Matrix3d& m) {
  json j = json::array();
  for (int i = 0; i < 3; ++i) j.push_back({m(i, 0), m(i, 1), m(i, 2)});
  return j;
}

int cmd_mass(const Common& c, int grid) {
  core::Model m = load(c);
  core::StructuralMatrices g = core::assemble(m);
  core::MassProperties p = core::mass_properties(m, g, grid);
  if (c.json) {
    json j;
    j["model"] = m.source;
    j["mass"] = p.mass;
    j["cg"] = {p.cg.x(), p.cg.y(), p.cg.z()};
    j["inertia"] = matrix_json(p.inertia_cg);
    j["inertia_reference"] = matrix_json(p.inertia_reference);
    j["reference_grid"] = p.reference_grid;
    j["reference"] = {p.reference.x(), p.reference.y(), p.reference.z()};
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  say(c, fmt::format("{}: rigid-body mass properties (grid point weight generator), reference {}\n", m.source,
                     p.reference_grid ? fmt::format("GRID {}", p.reference_grid) : std::string("basic origin")));
  say(c, fmt::format("  mass          {:.6e}\n  cg (basic)    {:.6e} {:.6e} {:.6e}\n", p.mass, p.cg.x(), p.cg.y(), p.cg.z()));
  say(c, "  inertia about the cg (basic axes):\n");
  for (int i = 0; i < 3; ++i)
    say(c, fmt::format("    {:14.6e} {:14.6e} {:14.6e}\n", p.inertia_cg(i, 0), p.inertia_cg(i, 1), p.inertia_cg(i, 2)));
  return 0;
}

std::vector<int> parse_nodes(const std::string& s) {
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
      throw InputError("--nodes: cannot read '" + item + "' (use 1,5,10:20)");
    }
  }
  return out;
}

int cmd_static(const Common& c, const std::string& nodes_arg) {
  core::Model m = load(c);
  core::StaticAnalysis a = core::run_static(m);
  for (size_t k = 0; k < a.summaries.size(); ++k)
    if (!a.summaries[k].ok) {
      fmt::print(stderr, "error: {}: static: {}\n", c.model, a.summaries[k].message);
      return 3;
    }
  for (const auto& s : a.summaries)
    for (const auto& w : s.warnings) fmt::print(stderr, "warning: {}: {}\n", c.model, w);
  std::vector<int> nodes = nodes_arg.empty() ? std::vector<int>{} : parse_nodes(nodes_arg);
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"flexrom: reduced-order models and validation for aircraft structural dynamics"};
  app.require_subcommand(1);
  Common c;
  std::optional<int> n_modes;
  int grid = -1;
  std::string nodes;
  auto add_common = [&](CLI::App* s) {
    s->add_option("model", c.model, "Nastran bulk data file")->required()->check(CLI::ExistingFile);
    s->add_flag("--json", c.json, "print one JSON object on stdout");
    s->add_flag("-q,--quiet", c.quiet, "no progress or tables");
  };
  auto* modes = app.add_subcommand("modes", "normal modes (SOL 103): frequency table, mode shapes");
  add_common(modes);
  modes->add_option("-n,--modes", n_modes, "number of modes (default: EIGRL ND, else 10)")->check(CLI::PositiveNumber);
  modes->add_option("-o,--output", c.output, "HDF5 results file");
  std::string method = "block";
  modes->add_option("--method", method, "eigensolver: block (block shift-invert Krylov), lanczos (Spectra), dense")
      ->check(CLI::IsMember({"block", "lanczos", "dense"}));
  int block_size = 0;
  modes->add_option("--block-size", block_size, "right-hand sides per block solve (default: automatic)")
      ->check(CLI::NonNegativeNumber);
  auto* mass = app.add_subcommand("mass", "rigid-body mass properties (grid point weight generator)");
  add_common(mass);
  mass->add_option("--grid", grid, "reference grid (default: PARAM,GRDPNT, else the basic origin)");
  auto* stat = app.add_subcommand("static", "linear statics (SOL 101) of the deck's subcases");
  add_common(stat);
  stat->add_option("--nodes", nodes, "grids to report, e.g. 1,31 or 10:20");
  stat->add_option("-o,--output", c.output, "HDF5 results file");
  auto* run = app.add_subcommand("run", "run the deck's SOL 101 or SOL 103 with its case control");
  add_common(run);
  run->add_option("--nodes", nodes, "grids to report (SOL 101)");
  run->add_option("-o,--output", c.output, "HDF5 results file");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    if (*modes) return cmd_modes(c, n_modes, method, block_size);
    if (*mass) return cmd_mass(c, grid);
    if (*stat) return cmd_static(c, nodes);
    if (*run) {
      core::Model m = core::read_model(c.model);
      int sol = m.executive.sol.value_or(0);
      if (sol == 103) return cmd_modes(c, std::nullopt);
      if (sol == 101) return cmd_static(c, nodes);
      fmt::print(stderr, "error: {}: SOL {} is not supported (flexrom runs SOL 101 and SOL 103)\n", c.model,
                 sol ? std::to_string(sol) : std::string("(none given)"));
      return 2;
    }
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
