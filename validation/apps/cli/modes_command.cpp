// flexrom modes MODEL|REDUCED.h5 [-n N] [-o OUT.h5] [--json] [--method block|lanczos|dense]
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/assembly_case.h"
#include "cli/case_file.h"
#include "cli/command.h"
#include "flexrom/core/analysis.h"
#include "flexrom/core/hdf5_io.h"
#include "flexrom/core/mass_properties.h"
#include "flexrom/core/modal_solver.h"
#include "flexrom/rom/component_assembly.h"
#include "flexrom/rom/reduced_model.h"

namespace flexrom::cli {

using nlohmann::json;

namespace {

// What the frequency table, the JSON object and the HDF5 file need, from a deck or a reduced model.
struct ModesResult {
  std::string source;
  core::Modes modes;
  Eigen::MatrixXd shapes;  // on `dofs`
  core::DofMap dofs;
  core::ModalSummary summary;
  long solved_dofs = 0;
  std::optional<double> mass;
  std::string constraints;  // one line on the constraints, for the terminal
  long autospc = 0;
  std::string producer = "flexrom modes";
  // An assembly's bookkeeping: lines after the constraints line, JSON keys, HDF5 datasets.
  std::string details;
  json extra_json = json::object();
  std::function<void(core::H5Writer&)> extra_h5;
};

// Reduced models and assemblies of them: their matrices are dense blocks, so up to this many
// DOFs the dense solver is both the fastest and the most accurate choice (unless --method).
constexpr long kDenseReducedDofs = 2000;

void progress_line(int restart, int converged, double worst) {
  fmt::print(stderr, "\r  block Lanczos: step {:3d}, {:4d} modes converged, worst residual {:.1e} ", restart,
             converged, worst);
}

void set_method(core::ModalOptions& o, const ModesArgs& args) {
  if (args.method == "lanczos") o.method = core::ModalOptions::Method::Lanczos;
  if (args.method == "dense") o.method = core::ModalOptions::Method::Dense;
  o.block_size = args.block_size;
}

int report_modes(const Common& c, const ModesResult& r) {
  const core::ModalSummary& s = r.summary;
  const core::Modes& modes = r.modes;
  if (!c.output.empty()) {
    core::H5Writer h5(c.output);
    h5.group("/modes");
    h5.group("/dofs");
    h5.write("/modes/frequencies_hz", modes.frequencies_hz);
    h5.write("/modes/eigenvalues", modes.eigenvalues);
    h5.write("/modes/residuals", modes.residuals);
    h5.write("/modes/shapes", r.shapes);
    write_dof_map(h5, r.dofs, "/dofs");
    h5.attribute("/", "source", r.source);
    h5.attribute("/", "producer", r.producer);
    h5.attribute("/modes", "normalization", "mass (phi^T M phi = 1)");
    h5.attribute("/modes", "shift", s.shift);
    if (r.extra_h5) r.extra_h5(h5);
    h5.commit();
  }
  if (c.json) {
    json j;
    j["model"] = r.source;
    j["frequencies_hz"] = std::vector<double>(modes.frequencies_hz.data(), modes.frequencies_hz.data() + modes.size());
    j["mass"] = r.mass ? json(*r.mass) : json(nullptr);
    j["dofs"] = r.solved_dofs;
    j["max_residual"] = s.max_residual;
    j["shift"] = s.shift;
    j["factor_seconds"] = s.factorization.seconds;
    j["solve_seconds"] = s.solve_seconds;
    j["operator_seconds"] = s.operator_seconds;
    j["operator_solves"] = s.operator_solves;
    j["block_solves"] = s.block_solves;
    j["method"] = s.method;
    j["factor_nonzeros"] = s.factorization.factor_nonzeros;
    j["factor_ordering"] = s.factorization.ordering;
    j["numeric_factorization"] = s.factorization.numeric;
    if (r.autospc) j["autospc_dofs"] = r.autospc;
    j.update(r.extra_json);
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  say(c, fmt::format("{}: {}\n", r.source, r.constraints));
  say(c, r.details);
  const core::FactorizationSummary& f = s.factorization;
  say(c, fmt::format("{} modes by {} (shift {:.4g}, {} steps, {} right-hand sides in {} block solves; "
                     "factorization {:.3f} s ({} ordering, {} nonzeros, {}), solves {:.3f} s, rest {:.3f} s)\n",
                     modes.size(), s.method, s.shift, s.iterations, s.operator_solves, s.block_solves,
                     f.seconds, f.ordering.empty() ? "no" : f.ordering,
                     f.factor_nonzeros < 1000000 ? fmt::format("{}", f.factor_nonzeros)
                                                 : fmt::format("{:.1f} million", 1e-6 * double(f.factor_nonzeros)),
                     f.numeric.empty() ? "dense" : f.numeric, s.operator_seconds, s.solve_seconds - s.operator_seconds));
  say(c, "  mode      frequency [Hz]     eigenvalue      residual\n");
  for (long i = 0; i < modes.size(); ++i)
    say(c, fmt::format("  {:4d}  {:18.6f}  {:14.6e}  {:10.2e}\n", i + 1, modes.frequencies_hz[i],
                       modes.eigenvalues[i], modes.residuals[i]));
  if (r.mass) say(c, fmt::format("total mass {:.6g}\n", *r.mass));
  if (!c.output.empty()) say(c, fmt::format("wrote {}\n", c.output));
  return 0;
}

// A reduced model (flexrom reduce): its own eigenproblem (K_r, M_r), boundary free.
int run_modes_reduced(const Common& c, const ModesArgs& args) {
  rom::ReducedModel rm = rom::read_reduced_model(c.model);
  core::StructuralMatrices s = rm.as_structural();
  core::ModalOptions o;
  set_method(o, args);
  o.n_modes = int(std::min<long>(args.n_modes.value_or(10), rm.size()));
  if (args.method.empty() && rm.size() <= kDenseReducedDofs) o.method = core::ModalOptions::Method::Dense;
  ModesResult r;
  r.source = c.model;
  r.summary = core::ModalSolver(o).solve(s.K, s.M, r.modes);
  if (!r.summary.converged) {
    fmt::print(stderr, "error: {}: modes: {}\n", c.model, r.summary.message);
    return 3;
  }
  r.shapes = r.modes.shapes;
  r.dofs = s.gset;
  r.solved_dofs = rm.size();
  // Total mass: the reduced mass of a rigid x translation of the boundary (exact: the constraint
  // modes carry rigid-body motion), when every boundary grid displaces in basic axes.
  bool basic = true;
  Eigen::VectorXd ux = Eigen::VectorXd::Zero(rm.size());
  for (long k = 0; k < rm.size(); ++k) {
    const auto& co = rm.coordinates[size_t(k)];
    if (co.kind != rom::ReducedModel::Kind::Boundary) continue;
    auto g = rm.grids.find(co.dof.grid);
    basic &= g != rm.grids.end() && g->second.cd == 0;
    if (co.dof.component == 1) ux[k] = 1;
  }
  if (basic && ux.any()) r.mass = ux.dot(rm.M * ux);
  r.constraints = fmt::format("reduced model, {} coordinates ({} boundary, {} modal, {} residual), boundary free",
                              rm.size(), rm.count(rom::ReducedModel::Kind::Boundary),
                              rm.count(rom::ReducedModel::Kind::Modal), rm.count(rom::ReducedModel::Kind::Residual));
  r.producer = "flexrom modes (reduced model)";
  return report_modes(c, r);
}

// "900001-900020" for consecutive ids, else the ids.
std::string id_ranges(const std::vector<int>& ids) {
  std::string s;
  for (size_t i = 0; i < ids.size();) {
    size_t j = i;
    while (j + 1 < ids.size() && ids[j + 1] == ids[j] + 1) ++j;
    s += (s.empty() ? "" : ", ") + (j > i ? fmt::format("{}-{}", ids[i], ids[j]) : std::to_string(ids[i]));
    i = j + 1;
  }
  return s;
}

// Which assembled SPOINT is which component's coordinate, and what became of the shared boundary
// grids' components (component_assembly.h): printed, in the JSON and in /assembly of the HDF5.
//   /assembly/spoint_id, /assembly/spoint_component (1-based, the order of `components`),
//   /assembly/spoint_original (the id in that component's file), /assembly/spoint_kind (1 modal,
//   2 residual); /assembly/removed_node_id, /assembly/removed_component, /assembly/removed_why
//   (1 held by a component's SPC/PS, 2 or -1 nothing carries it, 3 condensed in component
//   /assembly/removed_by); attributes component_1, component_2, ... = the files.
void describe_assembly(const rom::AssembledModel& am, const std::vector<rom::ReducedModel>& parts,
                       const std::vector<std::string>& names, ModesResult& r) {
  using Kind = rom::ReducedModel::Kind;
  using Status = rom::ReducedModel::DofStatus;
  json comps = json::array();
  for (size_t c = 0; c < parts.size(); ++c) {
    std::vector<int> ids, original;
    for (const auto& mc : am.modal_coordinates)
      if (mc.component == c) {
        ids.push_back(mc.spoint);
        original.push_back(mc.original);
      }
    long modal = parts[c].count(Kind::Modal), residual = parts[c].count(Kind::Residual);
    std::string line = fmt::format("  {}: {} boundary DOFs, {} modal + {} residual coordinates", names[c],
                                   parts[c].count(Kind::Boundary), modal, residual);
    if (!ids.empty()) line += ": SPOINT " + id_ranges(ids);
    if (am.renumbered[c]) line += fmt::format(" (reduced as {}: renumbered)", id_ranges(original));
    r.details += line + "\n";
    comps.push_back({{"file", names[c]},
                     {"boundary_dofs", parts[c].count(Kind::Boundary)},
                     {"modal", modal},
                     {"residual", residual},
                     {"spoints", ids},
                     {"original_spoints", original},
                     {"renumbered", bool(am.renumbered[c])}});
  }
  long held = 0, condensed = 0, nothing = 0;
  for (const auto& d : am.removed)
    (d.why == Status::Held ? held : d.why == Status::Condensed ? condensed : nothing) += 1;
  if (!am.removed.empty())
    r.details += fmt::format("  shared boundary grids: {} components held (SPC or GRID PS in a component), {} condensed "
                             "in their component (not assembly DOFs), {} that nothing carries (held)\n",
                             held, condensed, nothing);
  for (const auto& d : am.boundary_held)
    r.details += fmt::format("  GRID {} component {}: a boundary DOF, but held in {}: held\n", d.dof.grid,
                             d.dof.component, names[d.component]);
  r.extra_json["components"] = comps;
  r.extra_json["held_dofs"] = held;
  r.extra_json["condensed_dofs"] = condensed;
  r.extra_json["uncarried_dofs"] = nothing;
  r.extra_h5 = [&am, names](core::H5Writer& h5) {
    h5.group("/assembly");
    std::vector<long> id, comp, orig, kind, rn, rc, rw, rb;
    for (const auto& mc : am.modal_coordinates) {
      id.push_back(mc.spoint);
      comp.push_back(long(mc.component) + 1);
      orig.push_back(mc.original);
      kind.push_back(long(mc.kind));
    }
    for (const auto& d : am.removed) {
      rn.push_back(d.dof.grid);
      rc.push_back(d.dof.component);
      rw.push_back(long(d.why));
      rb.push_back(long(d.component) + 1);
    }
    h5.write("/assembly/spoint_id", id);
    h5.write("/assembly/spoint_component", comp);
    h5.write("/assembly/spoint_original", orig);
    h5.write("/assembly/spoint_kind", kind);
    h5.write("/assembly/removed_node_id", rn);
    h5.write("/assembly/removed_component", rc);
    h5.write("/assembly/removed_why", rw);
    h5.write("/assembly/removed_by", rb);
    for (size_t c = 0; c < names.size(); ++c) h5.attribute("/assembly", fmt::format("component_{}", c + 1), names[c]);
  };
}

// An assembly case file: reduced components (HDF5 from flexrom reduce) and an optional plain FE
// part joined through shared boundary grids (rom::assemble_components), solved like a model.
//   [assembly]
//   components = ["left.h5", "right.h5"]   # relative to the case file
//   fe = "attachments.bdf"                 # optional: springs, grids, SPCs
//   spc = 1                                # optional: SPC set of the FE part
int run_modes_assembly(const Common& c, const ModesArgs& args) {
  const CaseFile cf(c.model, {{"assembly", {"components", "fe", "spc"}}});
  if (!cf.has("assembly")) throw InputError(c.model + ": no [assembly] table");
  AssemblyComponents components = read_assembly_components(cf, c.model);
  std::vector<rom::ReducedModel>& parts = components.parts;
  const std::vector<std::string>& names = components.names;
  core::Model fe;
  if (cf.has("assembly", "fe")) {
    Common fc = c;
    fc.model = cf.file("assembly", "fe");
    fe = load_model(fc);
  }
  rom::AssembledModel am = rom::assemble_components(std::move(fe), parts, names);
  core::ConstraintOptions co = am.constraint_options;
  if (cf.has("assembly", "spc")) co.spc_set = int(cf.integer("assembly", "spc", 0));
  core::ReducedSystem rs = core::apply_constraints(am.model, am.g, co);
  core::ModalOptions o;
  set_method(o, args);
  o.n_modes = int(std::min<long>(args.n_modes.value_or(10), rs.aset.size()));
  if (args.method.empty() && rs.aset.size() <= kDenseReducedDofs) o.method = core::ModalOptions::Method::Dense;
  if (show_progress(c)) o.progress = progress_line;
  ModesResult r;
  r.source = c.model;
  r.summary = core::ModalSolver(o).solve(rs.K, rs.M, r.modes);
  if (o.progress) fmt::print(stderr, "\n");
  if (!r.summary.converged) {
    fmt::print(stderr, "error: {}: modes: {}\n", c.model, r.summary.message);
    return 3;
  }
  r.shapes = rs.expand(r.modes.shapes, false);
  am.fill_condensed(parts, r.shapes);
  r.dofs = am.g.gset;
  r.solved_dofs = rs.aset.size();
  r.constraints = fmt::format("assembly of {} reduced component(s){}; {}", parts.size(),
                              cf.has("assembly", "fe") ? " and an FE part" : "", rs.summary.report());
  r.autospc = long(rs.summary.autospc.size());
  describe_assembly(am, parts, names, r);
  r.producer = "flexrom modes (assembly)";
  return report_modes(c, r);
}

}  // namespace

// An HDF5 file (by signature or by name) is read as a reduced model, so that a damaged or foreign
// one gets the reduced-model reader's message rather than a deck reader's.
static bool looks_hdf5(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".h5" || ext == ".hdf5" || ext == ".he5") return true;
  std::ifstream f(path, std::ios::binary);
  char sig[8] = {};
  f.read(sig, 8);
  return f.gcount() == 8 && std::string(sig, 8) == std::string("\x89HDF\r\n\x1a\n", 8);
}

int run_modes(const Common& c, const ModesArgs& args) {
  if (rom::is_reduced_model_file(c.model) || looks_hdf5(c.model)) return run_modes_reduced(c, args);
  if (c.model.size() > 5 && c.model.compare(c.model.size() - 5, 5, ".toml") == 0) return run_modes_assembly(c, args);
  core::Model m = load_model(c);
  core::ModalAnalysisOptions opt;
  opt.n_modes = args.n_modes;
  set_method(opt.solver, args);
  if (show_progress(c)) opt.solver.progress = progress_line;
  core::ModalAnalysis a = core::run_modes(m, opt);
  if (opt.solver.progress) fmt::print(stderr, "\n");
  if (!a.summary.converged) {
    const long f = a.summary.failed_dof;
    std::string where;
    if (f >= 0 && f < a.reduced.aset.size())
      where = " (first zero pivot at " + a.reduced.aset.describe(f) +
              (a.reduced.M.coeff(f, f) == 0 ? ", which has no mass" : "") + ")";
    fmt::print(stderr, "error: {}: modes: {}{}\n", c.model, a.summary.message, where);
    return 3;
  }
  ModesResult r;
  r.source = m.source;
  r.modes = std::move(a.modes);
  r.shapes = std::move(a.shapes_g);
  r.dofs = a.g.gset;
  r.summary = a.summary;
  r.solved_dofs = a.reduced.aset.size();
  r.mass = core::mass_properties(m, a.g).mass;
  r.constraints = a.reduced.summary.report();
  r.autospc = long(a.reduced.summary.autospc.size());
  return report_modes(c, r);
}

Command add_modes_command(CLI::App& app) {
  auto c = std::make_shared<Common>();
  auto a = std::make_shared<ModesArgs>();
  auto* sub = app.add_subcommand("modes", "normal modes (SOL 103): frequency table, mode shapes");
  c->add_to(sub, "Nastran bulk data file, a reduced model (HDF5) from flexrom reduce, or an assembly case (.toml)");
  sub->add_option("-n,--modes", a->n_modes, "number of modes (default: EIGRL ND, else 10)")->check(CLI::PositiveNumber);
  sub->add_option("-o,--output", c->output, "HDF5 results file");
  sub->add_option("--method", a->method, "eigensolver: block (block shift-invert Krylov), lanczos (Spectra), dense")
      ->check(CLI::IsMember({"block", "lanczos", "dense"}));
  sub->add_option("--block-size", a->block_size, "right-hand sides per block solve (default: automatic)")
      ->check(CLI::NonNegativeNumber);
  return {sub, [c, a] { return run_modes(*c, *a); }};
}

}  // namespace flexrom::cli
