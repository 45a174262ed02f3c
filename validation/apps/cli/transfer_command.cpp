// flexrom transfer: aerodynamic surface loads → structural node loads (METHODS.md §5).
//   flexrom transfer CASE.toml -o LOADS.h5 [--json] [-q]      time histories from a case file
//   flexrom transfer --nodes NODES.csv --cells CELLS.csv -o FORCES.csv [--json]   one step
//   flexrom transfer --synthesize CASE.toml                   write the case's SYNTHETIC flap loads
// Exit status: 0 ok, 2 bad input (including too few or collinear nodes, naming the component),
// 3 numerical failure.
#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>

#include "cli/case_file.h"
#include "cli/command.h"
#include "flexrom/core/bdf_reader.h"
#include "flexrom/core/errors.h"
#include "flexrom/rom/load_history.h"
#include "flexrom/rom/load_transfer.h"
#include "flexrom/rom/surface_data.h"
#include "flexrom/rom/synthetic_flap_loads.h"

namespace flexrom::cli {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

struct TransferArgs {
  std::string case_file, nodes, cells, synthesize;
  Common c;
};

// ---- case file (cli/case_file.h): the tables and keys a transfer case may have -------------------
const CaseFile::Schema kTransferSchema = {
    {"structure", {"nodes", "deck", "grids"}},
    {"surface", {"format", "file", "files", "time_step", "start_time", "fluent_area_sign"}},
    {"transfer",
     {"method", "EJ", "k", "components", "kernel", "rbf_radius", "collinear_tolerance"}},
    {"output", {"file", "reference_point", "block_steps"}},
    {"synthetic",
     {"speed",
      "density",
      "cl",
      "cd",
      "cl_amplitude",
      "cd_amplitude",
      "peak_hz",
      "bandwidth_hz",
      "local_fluctuation",
      "time_step",
      "steps",
      "seed",
      "chord_panels",
      "span_panels",
      "root_chord",
      "tip_chord",
      "span",
      "sweep_deg",
      "deflection_deg",
      "thickness",
      "camber",
      "camber_position",
      "spars",
      "ribs"}}};

class Case : public CaseFile {
 public:
  explicit Case(const std::string& path) : CaseFile(path, kTransferSchema) {}
};

// Structural nodes: a CSV (id,x,y,z) or the GRIDs of a Nastran deck (positions in the basic
// system), all of them or the listed ids.
rom::StructuralNodes structural_nodes(const Case& cs) {
  const bool csv = cs.has("structure", "nodes"), deck = cs.has("structure", "deck");
  if (csv == deck)
    throw InputError(cs.path() +
                     ": [structure] needs exactly one of nodes (CSV) or deck (Nastran)");
  if (csv) return rom::read_nodes_csv(cs.file("structure", "nodes"));
  core::Model m = core::read_model(cs.file("structure", "deck"));
  rom::StructuralNodes n;
  std::vector<long> ids;
  if (cs.has("structure", "grids")) {
    const toml::array* a = cs.root()["structure"]["grids"].as_array();
    if (!a) throw InputError(cs.where("structure", "grids") + ": must be a list of GRID ids");
    for (auto&& e : *a) {
      auto v = e.value<int64_t>();
      if (!v || !e.is_integer())
        throw InputError(cs.where("structure", "grids") + ": must be a list of GRID ids");
      if (!m.grids.count(int(*v)))
        throw InputError(
            fmt::format("{}: GRID {} is not in {}", cs.where("structure", "grids"), *v, m.source));
      ids.push_back(long(*v));
    }
  } else {
    for (const auto& [id, g] : m.grids) ids.push_back(id);
  }
  n.xyz.resize(long(ids.size()), 3);
  for (size_t i = 0; i < ids.size(); ++i) {
    n.id.push_back(ids[i]);
    n.xyz.row(long(i)) = m.grids.at(int(ids[i])).x.transpose();
  }
  return n;
}

rom::TransferOptions transfer_options(const Case& cs) {
  rom::TransferOptions o;
  const std::string t = "transfer";
  if (cs.has(t, "method")) {
    try {
      o.method = rom::parse_method(cs.string(t, "method"));
    } catch (const InputError& e) {
      throw InputError(cs.where(t, "method") + ": " + e.what());
    }
  }
  o.ej = cs.number(t, "EJ", o.ej);
  o.k = cs.number(t, "k", o.k);
  if (cs.has(t, "components")) {
    const toml::array* a = cs.root()[t]["components"].as_array();
    if (!a) throw InputError(cs.where(t, "components") + ": must be a list such as [\"x\", \"z\"]");
    o.components = {false, false, false};
    for (auto&& e : *a) {
      auto s = e.value<std::string>();
      if (!s || s->size() != 1 || std::string("xyz").find((*s)[0]) == std::string::npos)
        throw InputError(cs.where(t, "components") + ": entries are \"x\", \"y\" or \"z\"");
      o.components[std::string("xyz").find((*s)[0])] = true;
    }
  }
  if (cs.has(t, "kernel")) {
    try {
      o.kernel = rom::parse_kernel(cs.string(t, "kernel"));
    } catch (const InputError& e) {
      throw InputError(cs.where(t, "kernel") + ": " + e.what());
    }
  }
  o.rbf_radius = cs.number(t, "rbf_radius", o.rbf_radius);
  o.collinear_tolerance = cs.number(t, "collinear_tolerance", o.collinear_tolerance);
  try {
    o.validate();
  } catch (const InputError& e) {
    throw InputError(cs.path() + ": [transfer]: " + e.what());
  }
  return o;
}

std::unique_ptr<rom::SurfaceSeries> open_surface(const Case& cs) {
  const std::string t = "surface";
  std::string format = cs.string(t, "format", "hdf5");
  if (format == "hdf5") return rom::open_hdf5_series(cs.file(t, "file"));
  if (format != "csv" && format != "fluent")
    throw InputError(cs.where(t, "format") + ": '" + format + "' is not one of hdf5, csv, fluent");
  if (!cs.has(t, "time_step"))
    throw InputError(cs.path() + ": [surface] time_step is required for step files");
  double dt = cs.number(t, "time_step", 0), t0 = cs.number(t, "start_time", 0);
  if (!(dt > 0 && std::isfinite(dt))) throw InputError(cs.where(t, "time_step") + ": must be a positive time");
  if (!std::isfinite(t0)) throw InputError(cs.where(t, "start_time") + ": must be finite");
  std::vector<std::string> files;
  try {
    files = rom::expand_step_files(cs.file(t, "files"));
  } catch (const InputError& e) {
    throw InputError(cs.where(t, "files") + ": " + e.what());
  }
  if (format == "csv") return rom::open_csv_series(files, dt, t0);
  rom::FluentOptions fo;
  fo.area_sign = cs.number(t, "fluent_area_sign", fo.area_sign);
  return rom::open_fluent_series(files, dt, t0, fo);
}

rom::SyntheticFlapOptions synthetic_options(const Case& cs) {
  rom::SyntheticFlapOptions o;
  const std::string t = "synthetic";
  auto& g = o.geometry;
  o.speed = cs.number(t, "speed", o.speed);
  o.density = cs.number(t, "density", o.density);
  o.cl = cs.number(t, "cl", o.cl);
  o.cd = cs.number(t, "cd", o.cd);
  o.cl_amplitude = cs.number(t, "cl_amplitude", o.cl_amplitude);
  o.cd_amplitude = cs.number(t, "cd_amplitude", o.cd_amplitude);
  o.peak_hz = cs.number(t, "peak_hz", o.peak_hz);
  o.bandwidth_hz = cs.number(t, "bandwidth_hz", o.bandwidth_hz);
  o.local_fluctuation = cs.number(t, "local_fluctuation", o.local_fluctuation);
  o.dt = cs.number(t, "time_step", o.dt);
  o.steps = cs.integer(t, "steps", o.steps);
  long seed = cs.integer(t, "seed", long(o.seed));
  if (seed < 0) throw InputError(cs.where(t, "seed") + ": must be >= 0");
  o.seed = std::uint64_t(seed);
  g.chord_panels = int(cs.integer(t, "chord_panels", g.chord_panels));
  g.span_panels = int(cs.integer(t, "span_panels", g.span_panels));
  g.root_chord = cs.number(t, "root_chord", g.root_chord);
  g.tip_chord = cs.number(t, "tip_chord", g.tip_chord);
  g.span = cs.number(t, "span", g.span);
  g.sweep_deg = cs.number(t, "sweep_deg", g.sweep_deg);
  g.deflection_deg = cs.number(t, "deflection_deg", g.deflection_deg);
  g.thickness = cs.number(t, "thickness", g.thickness);
  g.camber = cs.number(t, "camber", g.camber);
  g.camber_position = cs.number(t, "camber_position", g.camber_position);
  try {
    o.validate();
  } catch (const InputError& e) {
    throw InputError(cs.path() + ": [synthetic]: " + e.what());
  }
  return o;
}

// ---- the three forms ------------------------------------------------------------------------------
int run_synthesize(const TransferArgs& a) {
  Case cs(a.synthesize);
  if (!cs.has("synthetic"))
    throw InputError(cs.path() + ": no [synthetic] table to generate loads from");
  rom::SyntheticFlapOptions o = synthetic_options(cs);
  if (cs.string("surface", "format", "hdf5") != "hdf5")
    throw InputError(cs.path() + ": [surface] format must be hdf5 for --synthesize");
  std::string surface = cs.file("surface", "file"), nodes = cs.file("structure", "nodes");
  long spars = cs.integer("synthetic", "spars", 4), ribs = cs.integer("synthetic", "ribs", 8);
  rom::StructuralNodes n = rom::flap_spar_rib_nodes(o.geometry, int(spars), int(ribs));
  rom::write_synthetic_flap_loads(surface, o);
  try {
    rom::write_nodes_csv(nodes, n);
  } catch (...) {  // a failed run leaves no output: not the surface file either
    std::error_code ec;
    fs::remove(surface, ec);
    throw;
  }
  const long cells = 2L * o.geometry.chord_panels * o.geometry.span_panels;
  if (a.c.json) {
    json j;
    j["synthetic"] = true;
    j["surface"] = surface;
    j["nodes_file"] = nodes;
    j["cells"] = cells;
    j["steps"] = o.steps;
    j["nodes"] = n.size();
    j["reference_area"] = o.geometry.reference_area();
    j["dynamic_pressure"] = 0.5 * o.density * o.speed * o.speed;
    std::cout << j.dump(2) << "\n";
  } else {
    say(a.c, fmt::format("wrote SYNTHETIC flap loads {} ({} cells × {} steps, seed {}) and {} ({} "
                         "spar-rib nodes)\n",
                         surface, cells, o.steps, o.seed, nodes, n.size()));
  }
  return 0;
}

int run_one_step(const TransferArgs& a) {
  if (a.c.output.empty()) throw InputError("transfer --cells: -o FORCES.csv is required");
  rom::StructuralNodes nodes = rom::read_nodes_csv(a.nodes);
  rom::SurfaceStep cells = rom::read_surface_csv(a.cells);
  const auto& g = cells.geometry;
  rom::TransferMatrix T;
  try {
    T = rom::LoadTransfer().build(nodes, g.centre);
  } catch (const InputError& e) {
    throw InputError(a.nodes + ": " + e.what());
  }
  rom::MatrixX3 P(g.size(), 3);
  for (long A = 0; A < g.size(); ++A) P.row(A) = -cells.pressure(A) * g.area(A) * g.normal.row(A);
  rom::MatrixX3 F = T.apply(P);
  // Equivalence check about the origin (METHODS.md §5): resultant and moment before and after.
  Eigen::Vector3d Fc = P.colwise().sum().transpose(), Fn = F.colwise().sum().transpose(),
                  Mc = Eigen::Vector3d::Zero(), Mn = Eigen::Vector3d::Zero();
  double sf = 0, sm = 0;
  for (long A = 0; A < g.size(); ++A) {
    Mc += g.centre.row(A).transpose().cross(P.row(A).transpose());
    sf += P.row(A).norm();
    sm += g.centre.row(A).norm() * P.row(A).norm();
  }
  for (long j = 0; j < nodes.size(); ++j)
    Mn += nodes.xyz.row(j).transpose().cross(F.row(j).transpose());
  double ef = sf > 0 ? (Fn - Fc).norm() / sf : 0, em = sm > 0 ? (Mn - Mc).norm() / sm : 0;
  rom::write_forces_csv(a.c.output, nodes.id, F);
  if (a.c.json) {
    json j;
    j["method"] = T.summary.method;
    j["nodes"] = nodes.size();
    j["cells"] = g.size();
    j["force_surface"] = {Fc(0), Fc(1), Fc(2)};
    j["force_nodes"] = {Fn(0), Fn(1), Fn(2)};
    j["moment_surface"] = {Mc(0), Mc(1), Mc(2)};
    j["moment_nodes"] = {Mn(0), Mn(1), Mn(2)};
    j["force_error"] = ef;
    j["moment_error"] = em;
    j["output"] = a.c.output;
    std::cout << j.dump(2) << "\n";
  } else {
    say(a.c,
        fmt::format(
            "{} cells → {} nodes (spring-beam, 3EJ = k = 1): resultant ({:.6g}, {:.6g}, {:.6g}), "
            "force error {:.1e}, moment error {:.1e}\nwrote {}\n",
            g.size(), nodes.size(), Fn(0), Fn(1), Fn(2), ef, em, a.c.output));
  }
  return 0;
}

int run_case(const TransferArgs& a) {
  Case cs(a.case_file);
  rom::TransferOptions topt = transfer_options(cs);
  rom::HistoryOptions hopt;
  if (cs.has("output", "reference_point")) {
    const toml::array* r = cs.root()["output"]["reference_point"].as_array();
    if (!r || r->size() != 3)
      throw InputError(cs.where("output", "reference_point") + ": must be [x, y, z]");
    for (size_t i = 0; i < 3; ++i) {
      auto v = (*r)[i].value<double>();
      if (!v) throw InputError(cs.where("output", "reference_point") + ": must be three numbers");
      hopt.reference_point(long(i)) = *v;
    }
  }
  hopt.block_steps = cs.integer("output", "block_steps", hopt.block_steps);
  if (hopt.block_steps < 1) throw InputError(cs.where("output", "block_steps") + ": must be at least 1");
  std::string out =
      a.c.output.empty() ? (cs.has("output", "file") ? cs.file("output", "file") : "") : a.c.output;
  if (out.empty()) throw InputError(cs.path() + ": no output: give -o LOADS.h5 or [output] file");
  rom::StructuralNodes nodes = structural_nodes(cs);
  auto series = open_surface(cs);
  const bool progress = show_progress(a.c);
  if (progress)
    hopt.progress = [](long done, long total) {
      fmt::print(stderr, "\r  transfer: step {:6d} / {:6d} ", done, total);
      if (done == total) fmt::print(stderr, "\n");
    };
  rom::HistorySummary S;
  try {
    S = rom::transfer_history(*series, nodes, topt, hopt, out);
  } catch (const InputError& e) {
    // the node set's own defects (too few, collinear) name the structure it came from
    if (std::string(e.what()).rfind("load transfer", 0) == 0)
      throw InputError(cs.path() + ": [structure]: " + e.what());
    throw;
  }
  auto attrs = series->attributes();
  bool synthetic = attrs.count("synthetic") && attrs.at("synthetic") == "yes";
  if (a.c.json) {
    json j;
    j["case"] = cs.path();
    j["output"] = out;
    j["source"] = series->describe();
    j["synthetic"] = synthetic;
    j["method"] = S.transfer.method;
    j["EJ"] = topt.ej;
    j["k"] = topt.k;
    std::string comps;
    for (int d = 0; d < 3; ++d)
      if (topt.components[size_t(d)]) comps += "xyz"[d];
    j["components"] = comps;
    j["nodes"] = S.nodes;
    j["cells"] = S.cells;
    j["steps"] = S.steps;
    j["reference_point"] = {hopt.reference_point(0), hopt.reference_point(1),
                            hopt.reference_point(2)};
    j["max_force_error"] = S.max_force_error;
    j["max_moment_error"] = S.max_moment_error;
    j["worst_force_step"] = S.worst_force_step;
    j["worst_moment_step"] = S.worst_moment_step;
    j["max_force_error_vs_resultant"] = S.max_force_error_vs_resultant;
    j["max_dropped_force"] = {S.max_dropped_force(0), S.max_dropped_force(1),
                              S.max_dropped_force(2)};
    j["max_constraint_residual"] = S.transfer.max_constraint_residual;
    j["seconds"] = {{"build", S.build_seconds}, {"operator", S.operator_seconds},
                    {"read", S.read_seconds},   {"apply", S.apply_seconds},
                    {"check", S.check_seconds}, {"write", S.write_seconds}};
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  say(a.c, fmt::format("{}{}\n", synthetic ? "SYNTHETIC input: " : "", series->describe()));
  say(a.c, fmt::format("{} cells → {} nodes by {} (EJ = {:.6g}, k = {:.6g}), {} steps\n", S.cells,
                       S.nodes, S.transfer.method, topt.ej, topt.k, S.steps));
  say(a.c, fmt::format("conservation, worst over steps: force {:.2e} (step {}), moment about "
                       "({:.4g}, {:.4g}, {:.4g}) "
                       "{:.2e} (step {})\n",
                       S.max_force_error, S.worst_force_step, hopt.reference_point(0),
                       hopt.reference_point(1), hopt.reference_point(2), S.max_moment_error,
                       S.worst_moment_step));
  for (int d = 0; d < 3; ++d)
    if (!topt.components[size_t(d)])
      say(a.c, fmt::format("{} component not transferred: up to {:.6g} dropped\n", "xyz"[d],
                           S.max_dropped_force(d)));
  say(a.c, fmt::format("time: build {:.3f} s, operator {:.3f} s, read {:.3f} s, apply {:.3f} s, "
                       "checks {:.3f} s, "
                       "write {:.3f} s\nwrote {}\n",
                       S.build_seconds, S.operator_seconds, S.read_seconds, S.apply_seconds,
                       S.check_seconds, S.write_seconds, out));
  return 0;
}

}  // namespace

Command add_transfer_command(CLI::App& app) {
  auto a = std::make_shared<TransferArgs>();
  auto* sub = app.add_subcommand(
      "transfer", "aerodynamic surface loads to structural node loads (spring-beam)");
  auto* case_opt =
      sub->add_option("case", a->case_file, "case file (TOML)")->check(CLI::ExistingFile);
  auto* nodes =
      sub->add_option("--nodes", a->nodes, "one-step form: structural nodes CSV (id,x,y,z)")
          ->check(CLI::ExistingFile);
  auto* cells = sub->add_option("--cells", a->cells,
                                "one-step form: cells CSV (x,y,z,nx,ny,nz,area,pressure)")
                    ->check(CLI::ExistingFile);
  auto* synth =
      sub->add_option(
             "--synthesize", a->synthesize,
             "write the SYNTHETIC flap loads and nodes named in this case file's [synthetic], "
             "[surface] and [structure] tables")
          ->check(CLI::ExistingFile);
  nodes->needs(cells);
  cells->needs(nodes);
  case_opt->excludes(nodes)->excludes(synth);
  synth->excludes(nodes);
  sub->add_option("-o,--output", a->c.output, "LOADS.h5 (case form) or FORCES.csv (one-step form)");
  sub->add_flag("--json", a->c.json, "print one JSON object on stdout");
  sub->add_flag("-q,--quiet", a->c.quiet, "no progress or tables");
  return {sub, [a] {
            if (!a->synthesize.empty()) return run_synthesize(*a);
            if (!a->cells.empty()) return run_one_step(*a);
            if (a->case_file.empty())
              throw InputError("transfer: give CASE.toml, --nodes/--cells or --synthesize");
            return run_case(*a);
          }};
}

}  // namespace flexrom::cli
