// flexrom modes MODEL [-n N] [-o OUT.h5] [--json] [--method block|lanczos|dense]
#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "flexrom/core/analysis.h"
#include "flexrom/core/hdf5_io.h"
#include "flexrom/core/mass_properties.h"

namespace flexrom::cli {

using nlohmann::json;

int run_modes(const Common& c, const ModesArgs& args) {
  core::Model m = load_model(c);
  core::ModalAnalysisOptions opt;
  opt.n_modes = args.n_modes;
  opt.solver.block_size = args.block_size;
  if (show_progress(c))
    opt.solver.progress = [](int restart, int converged, double worst) {
      fmt::print(stderr, "\r  block Krylov: restart {:3d}, {:4d} modes converged, worst residual {:.1e} ", restart,
                 converged, worst);
    };
  if (args.method == "lanczos") opt.solver.method = core::ModalOptions::Method::Lanczos;
  if (args.method == "dense") opt.solver.method = core::ModalOptions::Method::Dense;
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


Command add_modes_command(CLI::App& app) {
  auto c = std::make_shared<Common>();
  auto a = std::make_shared<ModesArgs>();
  auto* sub = app.add_subcommand("modes", "normal modes (SOL 103): frequency table, mode shapes");
  c->add_to(sub);
  sub->add_option("-n,--modes", a->n_modes, "number of modes (default: EIGRL ND, else 10)")->check(CLI::PositiveNumber);
  sub->add_option("-o,--output", c->output, "HDF5 results file");
  sub->add_option("--method", a->method, "eigensolver: block (block shift-invert Krylov), lanczos (Spectra), dense")
      ->check(CLI::IsMember({"block", "lanczos", "dense"}));
  sub->add_option("--block-size", a->block_size, "right-hand sides per block solve (default: automatic)")
      ->check(CLI::NonNegativeNumber);
  return {sub, [c, a] { return run_modes(*c, *a); }};
}

}  // namespace flexrom::cli
