// flexrom transient MODEL [--nodes 1,21] [--gaps 11,12] [-o OUT.h5] [--json]
//                        [--method newmark|hht] [--alpha A] [--static-start] [--damping Z --damping-modes N]
// Direct transient response, SOL 129 (gaps) or SOL 109, of a deck, or of an assembly case whose
// [assembly] fe deck carries the gaps, loads (DLOAD, TLOAD1/2, DAREA, TABLED1), TIC and TSTEPNL
// (components reduced by Craig–Bampton, joined as `flexrom modes ASSEMBLY.toml` joins them).
// METHODS.md §6–7; the integrator is core/src/transient/transient_integrator.cpp.
#include <fmt/format.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>

#include "cli/assembly_case.h"
#include "cli/case_file.h"
#include "cli/command.h"
#include "flexrom/core/analysis.h"
#include "flexrom/core/hdf5_io.h"
#include "flexrom/core/transient_analysis.h"
#include "flexrom/rom/assembly_transient.h"

namespace flexrom::cli {

using nlohmann::json;

namespace {

// Past this many recorded values (rows × steps × 3) the HDF5 file holds the named, gap, load and
// constraint grids instead of every grid (a warning says so).
constexpr double kMaxRecordedValues = 3e7;

struct Setup {
  std::string source;
  core::Model model;  // the deck, or the assembly's FE part (with the components' boundary grids)
  core::StructuralMatrices g;
  core::ReducedSystem rs;
  std::vector<core::GapElement> gaps;
  core::DofResolver resolve;
  std::vector<int> recovered;  // grids only a component holds (assembly)
  std::unique_ptr<rom::AssemblyTransientModel> assembly;
};

Setup setup_deck(const Common& c) {
  Setup s;
  s.model = load_model(c);
  s.source = s.model.source;
  s.g = core::assemble(s.model);
  core::ConstraintOptions co;
  co.spc_set = core::case_spc(s.model);
  co.autospc_exempt = core::gap_grids(s.model);
  s.rs = core::apply_constraints(s.model, s.g, co);
  s.gaps = core::gap_elements(s.model, s.g.gset);
  return s;
}

Setup setup_assembly(const Common& c) {
  const CaseFile cf(c.model, {{"assembly", {"components", "fe", "spc"}}});
  if (!cf.has("assembly")) throw InputError(c.model + ": no [assembly] table");
  if (!cf.has("assembly", "fe"))
    throw InputError(c.model + ": [assembly] fe is required for a transient run (its deck carries the gaps, loads, "
                               "TIC, TSTEPNL and case control)");
  AssemblyComponents components = read_assembly_components(cf, c.model);
  std::vector<rom::ReducedModel>& parts = components.parts;
  const std::vector<std::string>& names = components.names;
  Common fc = c;
  fc.model = cf.file("assembly", "fe");
  core::Model fe = load_model(fc);
  std::optional<int> spc;
  if (cf.has("assembly", "spc")) spc = int(cf.integer("assembly", "spc", 0));
  Setup s;
  s.source = c.model;
  s.assembly = std::make_unique<rom::AssemblyTransientModel>(
      rom::assemble_for_transient(std::move(fe), std::move(parts), names, spc));
  s.model = s.assembly->assembled.model;
  s.g = s.assembly->assembled.g;
  s.rs = s.assembly->rs;
  s.gaps = s.assembly->gaps;
  s.resolve = s.assembly->resolver();
  for (const auto& [gid, comp] : s.assembly->recovered) s.recovered.push_back(gid);
  return s;
}

}  // namespace

int run_transient(const Common& c, const TransientArgs& args) {
  const bool assembly = c.model.size() > 5 && c.model.compare(c.model.size() - 5, 5, ".toml") == 0;
  Setup s = assembly ? setup_assembly(c) : setup_deck(c);
  const core::TransientCase tc = core::transient_case(s.model);

  // Grids recorded: the named ones for JSON; for the HDF5 file every grid (deck grids and the
  // components' recovered grids) unless that is too much to hold.
  std::vector<int> named = args.nodes.empty() ? std::vector<int>{} : parse_id_list(args.nodes, "--nodes");
  std::set<int> known;
  for (const auto& [gid, g] : s.model.grids) known.insert(gid);
  known.insert(s.recovered.begin(), s.recovered.end());
  for (int gid : named)
    if (!known.count(gid)) throw InputError(fmt::format("--nodes: GRID {} is not in {}", gid, s.source));
  std::set<int> gap_ids;
  if (!args.gaps.empty())
    for (int id : parse_id_list(args.gaps, "--gaps")) {
      if (!s.model.gaps.count(id)) throw InputError(fmt::format("--gaps: CGAP {} is not in {}", id, s.source));
      gap_ids.insert(id);
    }
  long total_steps = 0;
  for (const auto& seg : tc.steps.segments) total_steps += seg.steps / seg.every;
  std::set<int> recorded(named.begin(), named.end());
  std::vector<std::string> warnings;
  if (!c.output.empty()) {
    if (double(known.size()) * 6 * 3 * double(total_steps + 1) <= kMaxRecordedValues) {
      recorded = known;
    } else {
      for (const auto& e : s.gaps) recorded.insert({e.ga, e.gb});
      recorded.erase(0);
      warnings.push_back(fmt::format("{} grids × {} output steps is too much to record: the HDF5 file holds the "
                                     "--nodes and gap grids (name more with --nodes)",
                                     known.size(), total_steps + 1));
    }
  }
  std::vector<DofRef> out_dofs;
  for (int gid : recorded)
    for (int k = 1; k <= 6; ++k) {
      const DofRef d{gid, k};
      std::vector<std::pair<long, double>> row;
      if (s.g.gset.index(d) >= 0 || (s.resolve && s.resolve(d, row))) out_dofs.push_back(d);
    }

  core::TransientDamping damping = core::deck_damping(s.model);
  damping.modal_ratio = args.damping;
  damping.modal_modes = args.damping_modes;
  std::vector<DofRef> reaction_dofs;
  core::TransientSystem sys = core::transient_system(s.model, s.g, s.rs, s.gaps, tc.loads, tc.ic, damping, out_dofs,
                                                     reaction_dofs, s.resolve);
  core::TransientOptions o;
  o.method = args.method == "hht" ? core::TransientOptions::Method::HHT : core::TransientOptions::Method::Newmark;
  o.alpha = args.alpha;
  o.segments = tc.steps.segments;
  o.max_iterations = tc.steps.nonlinear ? tc.steps.max_iterations : 10;
  o.max_bisections = tc.steps.nonlinear ? tc.steps.max_bisections : 0;
  o.static_start = args.static_start;
  using S = core::TransientOptions::Solver;
  o.solver = args.solver == "modal" ? S::Modal : args.solver == "dense" ? S::Dense : args.solver == "sparse" ? S::Sparse : S::Automatic;
  const bool progress = show_progress(c);
  if (progress)
    o.progress = [](long k, long n) {
      if (k % 20 == 0 || k == n) fmt::print(stderr, "\r  step {:6d} of {}", k, n);
    };
  core::ResponseHistory h;
  core::TransientSummary sum = core::integrate_transient(sys, o, h);
  if (progress) fmt::print(stderr, "\n");
  if (!sum.ok) {
    fmt::print(stderr, "error: {}: transient: {}\n", s.source, sum.message);
    return 3;
  }
  for (const auto& w : sum.warnings) warnings.push_back(w);

  // Index helpers.
  std::map<DofRef, long> out_col;
  for (size_t k = 0; k < out_dofs.size(); ++k) out_col[out_dofs[k]] = long(k);
  std::map<int, std::array<long, 6>> reaction_grid;
  for (size_t k = 0; k < reaction_dofs.size(); ++k) {
    auto& a = reaction_grid.try_emplace(reaction_dofs[k].grid, std::array<long, 6>{-1, -1, -1, -1, -1, -1})
                  .first->second;
    a[size_t(reaction_dofs[k].component - 1)] = long(k);
  }
  const long nt = h.time.size();

  if (!c.output.empty()) {
    core::H5Writer w(c.output);
    for (const char* grp : {"/transient", "/transient/dofs", "/transient/spc_dofs", "/transient/events"}) w.group(grp);
    w.write("/transient/time", h.time);
    w.write("/transient/displacements", h.u);
    w.write("/transient/velocities", h.v);
    w.write("/transient/accelerations", h.a);
    std::vector<long> node, comp;
    for (const auto& d : out_dofs) node.push_back(d.grid), comp.push_back(d.component);
    w.write("/transient/dofs/node_id", node);
    w.write("/transient/dofs/component", comp);
    std::vector<long> gid;
    for (const auto& e : s.gaps) gid.push_back(e.id);
    w.write("/transient/gap_ids", gid);
    w.write("/transient/gap_forces", h.gap_force);
    w.write("/transient/gap_closure", h.gap_closure);
    w.write("/transient/spc_forces", h.reactions);
    node.clear(), comp.clear();
    for (const auto& d : reaction_dofs) node.push_back(d.grid), comp.push_back(d.component);
    w.write("/transient/spc_dofs/node_id", node);
    w.write("/transient/spc_dofs/component", comp);
    Eigen::VectorXd et(long(h.event_times.size()));
    std::vector<long> eg, ec;
    for (size_t k = 0; k < h.event_times.size(); ++k) {
      et[long(k)] = h.event_times[k];
      eg.push_back(s.gaps[size_t(h.event_gaps[k])].id);
      ec.push_back(h.event_closed[k]);
    }
    w.write("/transient/events/time", et);
    w.write("/transient/events/gap_id", eg);
    w.write("/transient/events/closed", ec);
    w.attribute("/", "source", s.source);
    w.attribute("/", "producer", "flexrom transient");
    w.attribute("/transient", "sol", long(tc.sol));
    w.attribute("/transient", "method", o.method == core::TransientOptions::Method::HHT
                                            ? fmt::format("HHT-alpha, alpha = {}", o.alpha)
                                            : std::string("Newmark average acceleration"));
    w.attribute("/transient", "solver", sum.solver);
    w.attribute("/transient", "gap_force_sign", "positive in compression (closed gap)");
    w.commit();
  }

  if (c.json) {
    json j;
    j["model"] = s.source;
    j["sol"] = tc.sol;
    j["time"] = std::vector<double>(h.time.data(), h.time.data() + nt);
    for (const char* key : {"displacements", "velocities", "accelerations"}) {
      const Eigen::MatrixXd& m = std::string(key) == "displacements" ? h.u : std::string(key) == "velocities" ? h.v : h.a;
      json per = json::object();
      for (int gid : named) {
        json steps = json::array();
        for (long r = 0; r < nt; ++r) {
          std::vector<double> v(6, 0.0);
          for (int k = 1; k <= 6; ++k)
            if (auto it = out_col.find({gid, k}); it != out_col.end()) v[size_t(k - 1)] = m(r, it->second);
          steps.push_back(v);
        }
        per[std::to_string(gid)] = steps;
      }
      j[key] = per;
    }
    json gf = json::object();
    for (size_t k = 0; k < s.gaps.size(); ++k)
      if (gap_ids.empty() || gap_ids.count(s.gaps[k].id)) {
        const Eigen::VectorXd col = h.gap_force.col(long(k));
        gf[std::to_string(s.gaps[k].id)] = std::vector<double>(col.data(), col.data() + nt);
      }
    j["gap_forces"] = gf;
    json spc = json::object();
    for (int gid : named) {
      auto it = reaction_grid.find(gid);
      if (it == reaction_grid.end()) continue;
      json steps = json::array();
      for (long r = 0; r < nt; ++r) {
        std::vector<double> v(6, 0.0);
        for (int k = 0; k < 6; ++k)
          if (it->second[size_t(k)] >= 0) v[size_t(k)] = h.reactions(r, it->second[size_t(k)]);
        steps.push_back(v);
      }
      spc[std::to_string(gid)] = steps;
    }
    j["spc_forces"] = spc;
    j["events"] = sum.events;
    json ev = json::array();
    for (size_t k = 0; k < h.event_times.size(); ++k)
      ev.push_back({{"time", h.event_times[k]}, {"gap", s.gaps[size_t(h.event_gaps[k])].id},
                    {"closed", h.event_closed[k] != 0}});
    j["gap_events"] = ev;
    json sec = json::object();
    for (const auto& [k, v] : sum.seconds) sec[k] = v;
    j["seconds"] = sec;
    j["summary"] = {{"steps", sum.steps},         {"cut_steps", sum.cut_steps}, {"bisections", sum.bisections},
                    {"newton_iterations", sum.newton_iterations}, {"factorizations", sum.factorizations},
                    {"solver", sum.solver},       {"max_residual", sum.max_residual}};
    j["warnings"] = warnings;
    std::cout << j.dump() << "\n";
    return 0;
  }
  for (const auto& wmsg : warnings)
    if (!c.quiet) fmt::print(stderr, "warning: {}\n", wmsg);
  say(c, fmt::format("{}: SOL {} transient, {} output steps to t = {:g}\n", s.source, tc.sol, nt,
                     nt ? h.time[nt - 1] : 0.0));
  say(c, "  " + sum.report() + "\n");
  say(c, fmt::format("  time: {:.3f} s (factorization {:.3f}, Newton {:.3f}, contact instants {:.3f})\n",
                     sum.seconds["total"], sum.seconds["factorization"], sum.seconds["newton"], sum.seconds["events"]));
  if (!s.gaps.empty()) {
    say(c, "  gap      peak force    time closed\n");
    for (size_t k = 0; k < s.gaps.size(); ++k) {
      double closed = 0;
      for (long r = 1; r < nt; ++r)
        if (s.gaps[k].law.closed(h.gap_closure(r, long(k)))) closed += h.time[r] - h.time[r - 1];
      say(c, fmt::format("  {:6d}  {:12.5g}  {:10.4g} s\n", s.gaps[k].id, h.gap_force.col(long(k)).maxCoeff(), closed));
    }
  }
  for (int gid : named)
    if (auto it = reaction_grid.find(gid); it != reaction_grid.end()) {
      double peak = 0;
      for (long r = 0; r < nt; ++r) {
        double f2 = 0;
        for (int k = 0; k < 3; ++k)
          if (it->second[size_t(k)] >= 0) f2 += std::pow(h.reactions(r, it->second[size_t(k)]), 2);
        peak = std::max(peak, std::sqrt(f2));
      }
      say(c, fmt::format("  GRID {}: peak constraint force |F| = {:.5g}\n", gid, peak));
    }
  if (!c.output.empty()) say(c, fmt::format("wrote {}\n", c.output));
  return 0;
}

Command add_transient_command(CLI::App& app) {
  auto c = std::make_shared<Common>();
  auto a = std::make_shared<TransientArgs>();
  auto* sub = app.add_subcommand("transient", "direct transient response with gaps (SOL 129) or without (SOL 109)");
  c->add_to(sub, "Nastran deck (SOL 129/109) or an assembly case (.toml) whose fe deck carries the gaps and loads");
  sub->add_option("--nodes", a->nodes, "grids whose u, v, a and constraint forces are reported (1,21,30:40)");
  sub->add_option("--gaps", a->gaps, "CGAP ids whose forces are reported (default: all)");
  sub->add_option("-o,--output", c->output, "HDF5 results file");
  sub->add_option("--method", a->method, "newmark (average acceleration, default) or hht (HHT-alpha)")
      ->check(CLI::IsMember({"newmark", "hht"}));
  sub->add_option("--alpha", a->alpha, "HHT alpha in [-1/3, 0] (default -0.05)");
  sub->add_flag("--static-start", a->static_start, "start from the static equilibrium under the load at t0");
  sub->add_option("--damping", a->damping, "modal damping ratio on the lowest --damping-modes modes (added to "
                                           "PARAM ALPHA1/ALPHA2/G)");
  sub->add_option("--damping-modes", a->damping_modes, "modes that get --damping (default 20; 0: all, small models)");
  sub->add_option("--solver", a->solver,
                  "linear algebra: auto (modal coordinates up to 2500 DOFs, else CHOLMOD), modal, dense, sparse")
      ->check(CLI::IsMember({"auto", "modal", "dense", "sparse"}));
  return {sub, [c, a] { return run_transient(*c, *a); }};
}

}  // namespace flexrom::cli
