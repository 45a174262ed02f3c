// flexrom reduce cb MODEL.bdf [--boundary 1,21/123] [-n N | --fcut HZ] [--resvec GRIDS]
//                  [--output-grids GRIDS] [--check-grid G] [--dmig FILE] -o OUT.h5 [--json]
// Craig–Bampton reduction (METHODS.md §2) with its validation: the full model's modes beside the
// reduced model's (same constraints, boundary free), and the static check of [CB] Eq. 3.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>

#include <ctime>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/case_file.h"
#include "cli/command.h"
#include "flexrom/core/analysis.h"
#include "flexrom/core/errors.h"
#include "flexrom/core/modal_solver.h"
#include "flexrom/rom/cb_validation.h"
#include "flexrom/rom/craig_bampton.h"

namespace flexrom::cli {

using nlohmann::json;

namespace {

struct ReduceArgs {
  std::string boundary, resvec, output_grids, dmig, hold;
  std::optional<int> n_modes;  // default: the deck's EIGRL (case control METHOD) ND, else 20
  std::optional<double> f_cut_hz;
  std::optional<int> spc;
  std::optional<int> first_spoint;  // default: the deck's QSET1 SPOINTs, else 900001
  int block_size = 0;
  int check_grid = 0;
  int compare_modes = 10;
  bool no_check = false;
  // Where an option came from, for messages: a case file's key ("case.toml:7: [reduce]
  // check_grid") when it gave it; otherwise the option itself ("--check-grid").
  std::map<std::string, std::string> from;
  std::string label(const std::string& option) const {
    auto it = from.find(option);
    return it == from.end() ? "--" + option : it->second;
  }
};

// Notes for the user (stderr, or the JSON's "notes"): what a default or a deck card did that the
// user may not expect.
struct Notes {
  std::vector<std::string> lines;
  void add(std::string s) { lines.push_back(std::move(s)); }
};

// "1,21/123,30:40/456": grids (ranges allowed) with optional components after '/'. A grid
// without components stands for its free components (those in the a-set). `label` names the
// option (or case-file key) in messages.
std::vector<DofRef> parse_dofs(const std::string& spec, const std::string& label, const rom::Component& c) {
  std::vector<DofRef> out;
  std::stringstream ss(spec);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    size_t slash = item.find('/');
    std::vector<int> grids = parse_id_list(item.substr(0, slash), label);
    for (int gid : grids)
      if (!c.model.grids.count(gid)) throw InputError(fmt::format("{}: GRID {} is not in {}", label, gid, c.model.source));
    if (slash == std::string::npos) {
      for (int gid : grids) {
        auto d = rom::grid_dofs(c.a, c.g, {gid});
        if (d.empty())
          throw InputError(fmt::format("{}: GRID {} has no free component (every one is {})", label, gid,
                                       rom::not_independent_because(c, {gid, 1})));
        out.insert(out.end(), d.begin(), d.end());
      }
      continue;
    }
    std::string comps = item.substr(slash + 1);
    if (comps.empty() || comps.find_first_not_of("123456") != std::string::npos)
      throw InputError(label + ": components of '" + item + "' must be digits 1-6");
    for (int gid : grids)
      for (char ch : comps) out.push_back({gid, ch - '0'});
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// The boundary: --boundary, or the deck's ASET/ASET1. A named DOF that AUTOSPC removed (no
// stiffness in the component) is dropped with a note: it has nothing to join. One that SPC, GRID
// PS or a rigid element takes is an error naming the card that named it and the one that takes
// it (in Nastran the a-set, s-set and m-set are exclusive).
std::vector<DofRef> resolve_boundary(const ReduceArgs& args, const rom::Component& c, Notes& notes) {
  const bool deck = args.boundary.empty();
  std::vector<DofRef> named = deck ? rom::deck_boundary(c.model) : parse_dofs(args.boundary, args.label("boundary"), c);
  if (!deck && !c.model.aset.empty())
    notes.add(fmt::format("{} replaces the deck's ASET/ASET1 ({} DOFs)", args.label("boundary"), c.model.aset.size()));
  std::vector<DofRef> out;
  std::map<std::string, std::map<int, std::string>> dropped;  // card -> grid -> components
  for (const DofRef& d : named) {
    std::string card = args.label("boundary");
    if (deck) {
      auto it = c.model.aset_card.find(d);
      card = it != c.model.aset_card.end() ? it->second : "ASET/ASET1";
    }
    std::string why = rom::not_independent_because(c, d);
    if (why.empty()) {
      out.push_back(d);
      continue;
    }
    if (why == "not in the model")
      throw InputError(fmt::format("{}: GRID {} is not in {}", card, d.grid, c.model.source));
    if (why.starts_with("removed by AUTOSPC")) {
      dropped[card][d.grid] += char('0' + d.component);
      continue;
    }
    throw InputError(fmt::format("{}: GRID {} component {} cannot be a boundary DOF: it is {}", card, d.grid,
                                 d.component, why));
  }
  for (const auto& [card, grids] : dropped) {
    std::string list;
    for (const auto& [grid, comps] : grids) list += fmt::format("{}GRID {} {}", list.empty() ? "" : ", ", grid, comps);
    notes.add(fmt::format("{} names {}, which AUTOSPC removed (no stiffness there): not boundary DOFs", card, list));
  }
  if (out.empty()) {
    if (named.empty())
      throw InputError(c.model.source + ": no boundary DOFs: the deck has no ASET/ASET1 and --boundary was not given");
    throw InputError(fmt::format("{}: no boundary DOF is left: every one named is removed by AUTOSPC",
                                 deck ? c.model.source + ": ASET/ASET1" : args.label("boundary")));
  }
  return out;
}

// DOFs held in the static check: --hold (a grid stands for its boundary components), or the whole
// boundary.
std::vector<DofRef> resolve_hold(const ReduceArgs& args, const rom::Component& c, const std::vector<DofRef>& boundary) {
  if (args.hold.empty()) return boundary;
  const std::string label = args.label("hold");
  std::vector<DofRef> out;
  std::stringstream ss(args.hold);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    size_t slash = item.find('/');
    for (int gid : parse_id_list(item.substr(0, slash), label)) {
      if (!c.model.grids.count(gid)) throw InputError(fmt::format("{}: GRID {} is not in {}", label, gid, c.model.source));
      size_t before = out.size();
      for (const auto& d : boundary)
        if (d.grid == gid && (slash == std::string::npos || item.find(char('0' + d.component), slash) != std::string::npos))
          out.push_back(d);
      if (slash != std::string::npos)
        for (char ch : item.substr(slash + 1)) {
          DofRef d{gid, ch - '0'};
          if (ch < '1' || ch > '6') throw InputError(label + ": components of '" + item + "' must be digits 1-6");
          if (std::find(boundary.begin(), boundary.end(), d) == boundary.end())
            throw InputError(fmt::format("{}: GRID {} component {} is not a boundary DOF: only boundary DOFs can be "
                                         "held",
                                         label, gid, d.component));
        }
      if (out.size() == before)
        throw InputError(fmt::format("{}: GRID {} is not a boundary grid: only boundary DOFs can be held", label, gid));
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

using RowMajorT = Eigen::SparseMatrix<double, Eigen::RowMajor, long>;

// Translations of a grid where a force loads the component with `is_held` (per a-set DOF) held:
// their row of T reaches an a-set DOF that is not held (a force on a held or constrained DOF goes
// straight into the support).
std::vector<int> acting_translations(const rom::Component& c, const RowMajorT& T, const std::vector<char>& is_held,
                                     int grid) {
  std::vector<int> out;
  for (int k = 1; k <= 3; ++k) {
    long gi = c.g.gset.index(grid, k);
    if (gi < 0) continue;
    bool acts = false;
    for (RowMajorT::InnerIterator it(T, gi); it; ++it) acts |= !is_held[size_t(it.col())];
    if (acts) out.push_back(k);
  }
  return out;
}

// The default check grid: the grid farthest from the boundary grids' centroid (the natural load
// point) among those, not on the boundary, where a force does something. 0 when there is none.
int default_check_grid(const rom::Component& c, const RowMajorT& T, const std::vector<DofRef>& boundary,
                       const std::vector<char>& is_held) {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  std::set<int> bgrids;
  for (const auto& d : boundary) bgrids.insert(d.grid);
  for (int g : bgrids) centre += c.model.grids.at(g).x;
  centre /= double(std::max<size_t>(bgrids.size(), 1));
  // Farthest first; the first with a translation a force acts on wins.
  std::vector<std::pair<double, int>> by_distance;
  for (const auto& [id, g] : c.model.grids)
    if (!bgrids.count(id)) by_distance.push_back({-(g.x - centre).norm(), id});
  std::sort(by_distance.begin(), by_distance.end());
  for (const auto& [d, id] : by_distance)
    if (!acting_translations(c, T, is_held, id).empty()) return id;
  return 0;
}

std::string translations(const std::vector<int>& comps) {
  std::string s;
  for (int k : comps) s += (s.empty() ? "T" : ", T") + std::to_string(k);
  return s;
}

// The EIGRL the case control's METHOD names (as flexrom modes reads it), or none.
const core::EigrlCard* eigrl(const core::Model& m) {
  const core::CaseControl& cc = m.case_control;
  std::optional<int> method = cc.subcases.empty() ? cc.global.integer("METHOD") : cc.subcases.front().integer("METHOD");
  if (!method) return nullptr;
  auto it = m.eigrls.find(*method);
  if (it == m.eigrls.end())
    throw InputError(fmt::format("{}: case control: METHOD {} has no EIGRL", m.source, *method));
  return &it->second;
}

std::string now_utc() {
  std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

std::vector<double> to_std(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

int run_reduce_cb(const Common& c, const ReduceArgs& args) {
  core::Model m = load_model(c);
  core::StructuralMatrices g = core::assemble(m);
  core::ConstraintOptions co;
  co.spc_set = args.spc ? args.spc : core::case_spc(m);
  core::ReducedSystem a = core::apply_constraints(m, g, co);

  const rom::Component comp{m, g, a};
  const RowMajorT T = a.T;
  Notes notes;

  rom::CraigBamptonOptions o;
  o.boundary = resolve_boundary(args, comp, notes);
  // Modes: -n / --fcut, else the deck's EIGRL (case control METHOD) as Nastran's fixed-interface
  // modes, else 20.
  o.n_modes = 20;
  std::string modes_from = "the default (20)";
  if (args.n_modes || args.f_cut_hz) {
    if (args.n_modes) o.n_modes = *args.n_modes;
    o.f_cut_hz = args.f_cut_hz;
    modes_from = args.f_cut_hz ? fmt::format("{} {:g} Hz", args.label("fcut"), *args.f_cut_hz)
                               : fmt::format("{} {}", args.label("modes"), *args.n_modes);
  } else if (auto e = eigrl(m)) {
    if (e->nd > 0) o.n_modes = e->nd;
    else if (e->v2) o.f_cut_hz = *e->v2;
    modes_from = fmt::format("EIGRL {} ({}): {}", e->sid, e->where.str(),
                             e->nd > 0 ? fmt::format("ND = {}", e->nd)
                             : e->v2   ? fmt::format("below V2 = {:g} Hz", *e->v2)
                                       : "neither ND nor V2, so 20");
  }
  // Modal coordinates: --first-spoint, else the first SPOINT of the deck's QSET1 (the q-set a
  // Nastran Craig–Bampton deck names them with), else 900001.
  o.first_spoint = 900001;
  if (args.first_spoint) {
    o.first_spoint = *args.first_spoint;
  } else {
    for (const auto& d : m.qset)
      if (d.component == 0) {
        o.first_spoint = d.grid;  // qset is sorted: the smallest
        notes.add(fmt::format("modal coordinates are SPOINTs from {} (the deck's QSET1)", d.grid));
        break;
      }
  }
  o.block_size = args.block_size;
  std::vector<int> resvec_grids =
      args.resvec.empty() ? std::vector<int>{} : parse_id_list(args.resvec, args.label("resvec"));
  for (int gid : resvec_grids) {
    if (!m.grids.count(gid)) throw InputError(fmt::format("{}: GRID {} is not in {}", args.label("resvec"), gid, c.model));
    auto d = rom::loadable_dofs(a, g, {gid});
    if (d.empty())
      notes.add(fmt::format("{}: GRID {}: a load there does nothing (every component is {}): no residual vectors",
                            args.label("resvec"), gid, rom::not_independent_because(comp, {gid, 1})));
    o.resvec.insert(o.resvec.end(), d.begin(), d.end());
  }
  std::set<int> outputs;
  for (const auto& d : o.boundary) outputs.insert(d.grid);
  for (int gid : resvec_grids) outputs.insert(gid);
  if (!args.output_grids.empty())
    for (int gid : parse_id_list(args.output_grids, args.label("output-grids"))) {
      if (!m.grids.count(gid))
        throw InputError(fmt::format("{}: GRID {} is not in {}", args.label("output-grids"), gid, c.model));
      outputs.insert(gid);
    }

  // The static check: the DOFs held, the grid loaded (--check-grid, or the default), and the
  // translations a force there acts on.
  std::vector<DofRef> held = resolve_hold(args, comp, o.boundary);
  std::vector<char> is_held(size_t(a.aset.size()), 0);
  for (const auto& d : held) is_held[size_t(a.aset.index(d))] = 1;
  int check_grid = 0;
  std::vector<int> loaded;
  if (!args.no_check && args.check_grid) {
    const std::string label = fmt::format("{} {}", args.label("check-grid"), args.check_grid);
    check_grid = args.check_grid;
    if (!m.grids.count(check_grid)) throw InputError(fmt::format("{}: GRID {} is not in {}", args.label("check-grid"), check_grid, c.model));
    loaded = acting_translations(comp, T, is_held, check_grid);
    if (loaded.empty()) {
      std::string why;
      for (int k = 1; k <= 3; ++k) {
        std::string w = rom::not_independent_because(comp, {check_grid, k});
        why += fmt::format("{}T{} {}", k > 1 ? ", " : "", k, w.empty() ? "a held boundary DOF" : w);
      }
      throw InputError(fmt::format("{}: a force at GRID {} does nothing ({}): name a grid whose translations are "
                                   "free",
                                   label, check_grid, why));
    }
  } else if (!args.no_check) {
    check_grid = default_check_grid(comp, T, o.boundary, is_held);
    if (check_grid) loaded = acting_translations(comp, T, is_held, check_grid);
    else notes.add("static check skipped: no grid off the boundary has a free translation to load");
  }
  if (check_grid) outputs.insert(check_grid);
  o.output_grids.assign(outputs.begin(), outputs.end());
  if (!c.quiet)
    for (const auto& n : notes.lines) fmt::print(stderr, "note: {}: {}\n", c.model, n);
  if (show_progress(c)) o.progress = [](const std::string& s) { fmt::print(stderr, "  {}\n", s); };

  rom::CraigBamptonSummary s;
  rom::ReducedModel r = rom::craig_bampton({m, g, a}, o, s);
  if (!s.ok) {
    fmt::print(stderr, "error: {}: reduce cb: {}\n", c.model, s.message);
    if (s.failed_dof >= 0)
      fmt::print(stderr, "  (the boundary must hold the component: name DOFs that do, e.g. all six components of a "
                         "grid, with ASET1 or {})\n",
                 args.label("boundary"));
    return 3;
  }
  r.provenance["created"] = now_utc();
  r.provenance["spc_set"] = co.spc_set ? std::to_string(*co.spc_set) : "none";

  // Validation 1: the full model's lowest modes (same constraints, boundary free) beside the
  // reduced model's (its orthogonalized frequencies).
  json jval = json::object();
  std::vector<std::array<double, 3>> mode_rows;
  std::vector<char> rigid;
  if (!args.no_check && args.compare_modes > 0) {
    core::ModalOptions mo;
    mo.n_modes = int(std::min<long>(args.compare_modes, r.size()));
    core::Modes full;
    core::ModalSummary ms = core::ModalSolver(mo).solve(a.K, a.M, full);
    if (!ms.converged) {
      fmt::print(stderr, "error: {}: reduce cb: full-model modes for the check: {}\n", c.model, ms.message);
      return 3;
    }
    double first_elastic = 0;
    for (long k = 0; k < full.size(); ++k)
      if (full.frequencies_hz[k] > 1e-3 * full.frequencies_hz.maxCoeff()) {
        first_elastic = full.frequencies_hz[k];
        break;
      }
    for (long k = 0; k < full.size() && k < r.orthogonal_hz.size(); ++k) {
      double ff = full.frequencies_hz[k], fr = r.orthogonal_hz[k];
      // rigid-body modes: the error is not meaningful; report it against the first elastic mode
      double err = std::abs(ff) > 1e-4 * first_elastic ? (fr - ff) / ff * 100 : (fr - ff) / first_elastic * 100;
      mode_rows.push_back({ff, fr, err});
      rigid.push_back(std::abs(ff) <= 1e-4 * first_elastic);
    }
    json jm = json::array();
    for (size_t k = 0; k < mode_rows.size(); ++k)
      jm.push_back({{"full_hz", mode_rows[k][0]},
                    {"reduced_hz", mode_rows[k][1]},
                    {"rigid", bool(rigid[k])},
                    {"error_percent", rigid[k] ? json(nullptr) : json(mode_rows[k][2])}});
    jval["modes"] = jm;
  }
  // Validation 2: [CB] Eq. 3 at the check grid, 1000 along (1,1,1)/√3, with and without the
  // residual vectors (the modal block of K_r is diagonal, so dropping them leaves the modal
  // coordinates unchanged: one reduced solve gives both).
  std::optional<rom::StaticCheck> sc, sc_nores;
  if (check_grid) {
    rom::StaticCheckOptions so;
    so.load_grid = check_grid;
    rom::ReducedModel plain;
    std::vector<const rom::ReducedModel*> models = {&r};
    if (r.count(rom::ReducedModel::Kind::Residual)) {
      plain = r;
      for (long k = 0; k < plain.size(); ++k)
        if (plain.coordinates[size_t(k)].kind == rom::ReducedModel::Kind::Residual) plain.recovery.col(k).setZero();
      models.push_back(&plain);
    }
    std::vector<rom::StaticCheck> checks = rom::check_static({m, g, a}, models, held, so);
    sc = checks[0];
    if (checks.size() > 1) sc_nores = checks[1];
    if (!sc->ok) {
      fmt::print(stderr, "error: {}: reduce cb: static check{}: {}\n", c.model,
                 args.hold.empty() ? std::string() : fmt::format(" ({} {})", args.label("hold"), args.hold), sc->message);
      return 3;
    }
    json js = {{"grid", check_grid},
               {"force", 1000.0},
               {"direction", {so.direction.x(), so.direction.y(), so.direction.z()}},
               {"d_full", sc->d_full.norm()},
               {"d_reduced", sc->d_red.norm()},
               {"delta_d_percent", sc->delta_d_percent},
               {"loaded_components", loaded},
               {"default_grid", args.check_grid == 0}};
    if (sc_nores) js["delta_d_percent_without_resvec"] = sc_nores->delta_d_percent;
    jval["static"] = js;
  }

  if (!c.output.empty()) rom::write_reduced_model(r, c.output);
  if (!args.dmig.empty()) {
    try {
      rom::write_dmig(r, args.dmig);
    } catch (...) {  // a failed run leaves no output: not the reduced model either
      std::error_code ec;
      if (!c.output.empty()) std::filesystem::remove(c.output, ec);
      throw;
    }
  }

  if (c.json) {
    json j;
    j["model"] = m.source;
    j["boundary_dofs"] = s.n_boundary;
    j["interior_dofs"] = s.n_interior;
    j["modes"] = s.n_modes;
    j["residual_vectors"] = s.n_resvec;
    j["residual_vectors_dropped"] = s.resvec_dropped;
    j["reduced_size"] = r.size();
    j["fixed_interface_hz"] = to_std(r.fixed_interface_hz);
    j["residual_hz"] = to_std(r.residual_hz);
    j["orthogonal_hz"] = to_std(r.orthogonal_hz);
    j["max_mode_residual"] = s.max_mode_residual;
    j["factor_seconds"] = s.factor_seconds;
    j["total_seconds"] = s.total_seconds;
    j["validation"] = jval;
    j["modes_from"] = modes_from;
    j["notes"] = notes.lines;
    if (!c.output.empty()) j["output"] = c.output;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  say(c, fmt::format("{}: {}\n", m.source, a.summary.report()));
  say(c, s.report() + "\n");
  say(c, fmt::format("  number of fixed-interface modes from {}\n", modes_from));
  say(c, "  fixed-interface modes        residual vectors\n");
  long rows = std::max(r.fixed_interface_hz.size(), r.residual_hz.size());
  for (long k = 0; k < rows; ++k) {
    std::string left = k < r.fixed_interface_hz.size() ? fmt::format("  {:4d} {:14.6f} Hz", k + 1, r.fixed_interface_hz[k])
                                                       : std::string(24, ' ');
    std::string right = k < r.residual_hz.size() ? fmt::format("     {:4d} {:14.6f} Hz", k + 1, r.residual_hz[k]) : "";
    say(c, left + right + "\n");
  }
  say(c, fmt::format("orthogonalized basis: {} modes (boundary free)\n", r.orthogonal_hz.size()));
  if (!mode_rows.empty()) {
    say(c, "  mode     full model [Hz]   reduced [Hz]      error\n");
    for (size_t k = 0; k < mode_rows.size(); ++k)
      say(c, fmt::format("  {:4d}  {:16.6f}  {:14.6f}  {}\n", k + 1, mode_rows[k][0], mode_rows[k][1],
                         rigid[k] ? std::string("   (rigid)") : fmt::format("{:9.4f} %", mode_rows[k][2])));
  }
  for (long k = long(mode_rows.size()); k < r.orthogonal_hz.size(); ++k)
    say(c, fmt::format("  {:4d}  {:>16}  {:14.6f}\n", k + 1, "", r.orthogonal_hz[k]));
  if (sc) {
    std::string where = fmt::format("GRID {}{}", check_grid,
                                    args.check_grid ? "" : " (the free grid farthest from the boundary)");
    if (loaded.size() < 3) where += fmt::format(", on {} (the other translations are held)", translations(loaded));
    say(c, fmt::format("static check ([CB] Eq. 3): {} held, 1000 along (1,1,1)/sqrt(3) at {}:\n",
                       args.hold.empty() ? std::string("boundary") : args.label("hold") + " " + args.hold, where));
    say(c, fmt::format("  |d| full {:.6e}, reduced {:.6e}, delta d = {:.3g} %\n", sc->d_full.norm(), sc->d_red.norm(),
                       sc->delta_d_percent));
    if (sc_nores) say(c, fmt::format("  without the residual vectors: delta d = {:.3g} %\n", sc_nores->delta_d_percent));
  }
  if (!c.output.empty()) say(c, fmt::format("wrote {}\n", c.output));
  if (!args.dmig.empty()) say(c, fmt::format("wrote {} (DMIG KAAX, MAAX)\n", args.dmig));
  return 0;
}

// A case file instead of the deck: `flexrom reduce cb CASE.toml`, every option as a key of its
// [reduce] table (options given on the command line win).
//   [reduce]
//   model = "track_beam.bdf"       # relative to the case file
//   boundary = [1, 100, 101, 102]  # or "1,21/123"; default: the deck's ASET/ASET1
//   modes = 10                     # or fcut = 500.0
//   resvec = [31]
//   output = "track_beam_cb.h5"    # and dmig = "track_beam.pch"
void apply_case_file(const CLI::App& cb, Common& c, ReduceArgs& a) {
  const CaseFile cf(c.model, {{"reduce",
                               {"model", "boundary", "modes", "fcut", "resvec", "output_grids", "spc", "first_spoint",
                                "hold", "check_grid", "compare_modes", "check", "output", "dmig"}}});
  if (!cf.has("reduce")) throw InputError(c.model + ": no [reduce] table");
  auto given = [&](const char* opt) { return cb.count(opt) > 0; };
  const char* t = "reduce";
  // A key the case file gives (and the command line does not) names itself in messages.
  auto take = [&](const char* opt, const char* key) {
    bool from_file = !given(opt) && cf.has(t, key);
    if (from_file) a.from[std::string(opt).substr(2)] = cf.where(t, key);
    return from_file;
  };
  if (take("--boundary", "boundary")) a.boundary = cf.id_list(t, "boundary");
  if (take("--modes", "modes")) {
    a.n_modes = int(cf.integer(t, "modes", 0));
    if (*a.n_modes < 0) throw InputError(cf.where(t, "modes") + ": must not be negative");
  }
  if (take("--fcut", "fcut")) {
    a.f_cut_hz = cf.number(t, "fcut", 0);
    if (!(*a.f_cut_hz > 0 && std::isfinite(*a.f_cut_hz)))
      throw InputError(cf.where(t, "fcut") + ": must be a positive frequency");
  }
  if (take("--resvec", "resvec")) a.resvec = cf.id_list(t, "resvec");
  if (take("--output-grids", "output_grids")) a.output_grids = cf.id_list(t, "output_grids");
  if (take("--spc", "spc")) a.spc = int(cf.integer(t, "spc", 0));
  if (take("--first-spoint", "first_spoint")) {
    a.first_spoint = int(cf.integer(t, "first_spoint", 0));
    if (*a.first_spoint < 1) throw InputError(cf.where(t, "first_spoint") + ": must be a positive id");
  }
  if (take("--hold", "hold")) a.hold = cf.id_list(t, "hold");
  if (take("--check-grid", "check_grid")) a.check_grid = int(cf.integer(t, "check_grid", a.check_grid));
  if (take("--compare-modes", "compare_modes")) {
    a.compare_modes = int(cf.integer(t, "compare_modes", a.compare_modes));
    if (a.compare_modes < 0) throw InputError(cf.where(t, "compare_modes") + ": must not be negative");
  }
  if (!given("--no-check")) a.no_check = !cf.boolean(t, "check", true);
  if (!given("--output") && cf.has(t, "output")) c.output = cf.file(t, "output");
  if (!given("--dmig") && cf.has(t, "dmig")) a.dmig = cf.file(t, "dmig");
  // the id lists are read here, so that a typo names the case file's key, not a command-line option
  for (const char* k : {"resvec", "output_grids", "hold"})
    if (!given((std::string("--") + (std::string(k) == "output_grids" ? "output-grids" : k)).c_str()))
      (void)parse_id_list(cf.id_list(t, k), cf.where(t, k));
  if (!given("--boundary")) {
    std::stringstream ss(a.boundary);  // "1,21/123": grids, and components after a '/'
    for (std::string item; std::getline(ss, item, ',');) {
      size_t slash = item.find('/');
      (void)parse_id_list(item.substr(0, slash), cf.where(t, "boundary"));
      if (slash != std::string::npos &&
          (slash + 1 == item.size() || item.find_first_not_of("123456", slash + 1) != std::string::npos))
        throw InputError(cf.where(t, "boundary") + ": components of '" + item + "' must be digits 1-6");
    }
  }
  c.model = cf.file(t, "model");
}

bool is_case_file(const std::string& path) {
  return path.size() > 5 && path.compare(path.size() - 5, 5, ".toml") == 0;
}

}  // namespace

Command add_reduce_command(CLI::App& app) {
  auto c = std::make_shared<Common>();
  auto a = std::make_shared<ReduceArgs>();
  auto* reduce = app.add_subcommand("reduce", "model reductions");
  reduce->require_subcommand(1);
  auto* cb = reduce->add_subcommand("cb", "Craig–Bampton reduction with residual vectors (METHODS.md §2)");
  c->add_to(cb, "Nastran bulk data file, or a case file (.toml) with a [reduce] table");
  cb->add_option("--boundary", a->boundary,
                 "boundary grids, e.g. 1,21 (all components) or 21/123 or 30:40 (default: the deck's ASET/ASET1)");
  cb->add_option("-n,--modes", a->n_modes, "fixed-interface modes to keep (default: the deck's EIGRL ND, else 20)")
      ->check(CLI::NonNegativeNumber);
  cb->add_option("--fcut", a->f_cut_hz, "keep every fixed-interface mode below this frequency [Hz] instead of -n")
      ->check(CLI::PositiveNumber);
  cb->add_option("--resvec", a->resvec, "grids loaded by unit forces and moments: residual vectors (RESVEC)");
  cb->add_option("--output-grids", a->output_grids, "grids with recovery rows (boundary, resvec and check grids always)");
  cb->add_option("--spc", a->spc, "SPC set of the component (default: the deck's case control)");
  cb->add_option("--first-spoint", a->first_spoint,
                 "id of the first modal coordinate (SPOINT), default: the deck's QSET1, else 900001")
      ->check(CLI::PositiveNumber);
  cb->add_option("--block-size", a->block_size, "right-hand sides per block solve for the modes (default n/4 in [8, 48])")
      ->check(CLI::NonNegativeNumber);
  cb->add_option("--hold", a->hold, "boundary grids held in the static check, e.g. 1 (default: the whole boundary)");
  cb->add_option("--check-grid", a->check_grid, "grid loaded in the static check (default: the free grid farthest from the boundary)");
  cb->add_option("--compare-modes", a->compare_modes, "full-model modes compared with the reduced model (default 10)")
      ->check(CLI::NonNegativeNumber);
  cb->add_flag("--no-check", a->no_check, "skip the validation against the full model");
  cb->add_option("-o,--output", c->output, "reduced model (HDF5)");
  cb->add_option("--dmig", a->dmig, "also write K_r, M_r as Nastran DMIG punch cards");
  return {reduce, [c, a, cb] {
            if (is_case_file(c->model)) apply_case_file(*cb, *c, *a);
            return run_reduce_cb(*c, *a);
          }};
}

}  // namespace flexrom::cli
