// flexrom_verify_craig_bampton: the static validation of [CB] §4 (Tables 1–3) on flexrom's
// Craig–Bampton models of the synthetic high-lift components (data/models/high_lift), and the
// re-assembly of a beam split into two reduced halves. Prints the tables beside the paper's and
// exits 1 when a figure misses its threshold.
//
//   flexrom_verify_craig_bampton DATA_DIR [--modes N]
//
// Step 1 ([CB] Table 1, Eq. 3): each body held at its attachments, 1000 N along (1,1,1)/√3 at a
//   point; Δd% of the reduced model with N fixed-interface modes, without and with residual
//   vectors at the load point. Threshold: |Δd%| < 0.01 with residual vectors.
// Step 2 ([CB] Tables 2–3, Eq. 4): the track beam on its four attachment springs (a plain FE part
//   assembled with the reduced beam); ΔF% and θ of every spring force, without and with residual
//   vectors. Threshold: |ΔF%| < 0.01, θ < 0.01° (exact in theory at any n: see the printout).
// Step 3: a free-free beam split at its middle grid into two reduced halves and re-assembled;
//   the first ten elastic frequencies against the whole model's, 15 modes per half.
//   Threshold: 0.5 %.
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "flexrom/core/analysis.h"
#include "flexrom/core/bdf_reader.h"
#include "flexrom/core/modal_solver.h"
#include "flexrom/core/static_solver.h"
#include "flexrom/rom/cb_validation.h"
#include "flexrom/rom/component_assembly.h"
#include "flexrom/rom/craig_bampton.h"

using namespace flexrom;

namespace {

int failures = 0;

void check(bool ok, const std::string& what) {
  if (!ok) {
    ++failures;
    fmt::print("  FAILED: {}\n", what);
  }
}

struct Loaded {
  core::Model model;
  core::StructuralMatrices g;
  core::ReducedSystem a;
};

Loaded load(const std::string& path) {
  Loaded l;
  l.model = core::read_model(path);
  l.g = core::assemble(l.model);
  core::ConstraintOptions co;
  co.spc_set = core::case_spc(l.model);
  l.a = core::apply_constraints(l.model, l.g, co);
  return l;
}

rom::ReducedModel reduce(const Loaded& l, const std::vector<rom::DofRef>& boundary, int n_modes,
                         const std::vector<int>& resvec, const std::vector<int>& outputs, int first_spoint = 900001) {
  rom::CraigBamptonOptions o;
  o.boundary = boundary;
  o.n_modes = n_modes;
  o.resvec = rom::loadable_dofs(l.a, l.g, resvec);
  o.output_grids = outputs;
  o.first_spoint = first_spoint;
  rom::CraigBamptonSummary s;
  rom::ReducedModel r = rom::craig_bampton({l.model, l.g, l.a}, o, s);
  if (!s.ok) throw NumericalError("reduction of " + l.model.source + ": " + s.message);
  return r;
}

// ---- Step 1 -----------------------------------------------------------------------------------
struct Body {
  const char* name;
  const char* file;
  std::vector<int> held;  // attachment grids ([CB] §4.1)
  int load_grid;
  double paper;           // [CB] Table 1
};

void step1(const std::string& dir, int n_modes) {
  fmt::print("Step 1 - static validation of the Craig-Bampton bases ([CB] 4.1, Table 1, Eq. 3)\n");
  fmt::print("  body held at its attachments, 1000 N along (1,1,1)/sqrt(3); {} fixed-interface modes\n", n_modes);
  fmt::print("  {:<18} {:>8} {:>12} {:>14} {:>14} {:>12}\n", "body", "load at", "|d| full", "dd% no RESVEC",
             "dd% RESVEC", "paper dd%");
  std::vector<Body> bodies = {
      {"track beam", "track_beam.bdf", {1}, 31, -0.13},
      {"flap body", "flap_body.bdf", {201, 202}, 312, 0.0},
      {"outboard fairing", "fairing.bdf", {1, 2}, 40, -2.4},
  };
  for (const auto& b : bodies) {
    Loaded l = load(dir + "/" + b.file);
    std::vector<rom::DofRef> boundary = rom::deck_boundary(l.model);
    std::vector<rom::DofRef> held = rom::grid_dofs(l.a, l.g, b.held);
    rom::StaticCheckOptions so;
    so.load_grid = b.load_grid;
    rom::ReducedModel without = reduce(l, boundary, n_modes, {}, {b.load_grid});
    rom::ReducedModel with = reduce(l, boundary, n_modes, {b.load_grid}, {b.load_grid});
    std::vector<rom::StaticCheck> sc = rom::check_static({l.model, l.g, l.a}, {&without, &with}, held, so);
    const rom::StaticCheck &plain = sc[0], &res = sc[1];
    check(plain.ok && res.ok, std::string(b.name) + ": " + plain.message + res.message);
    fmt::print("  {:<18} {:>8} {:12.5e} {:14.4f} {:14.2e} {:12.2f}\n", b.name, b.load_grid, res.d_full.norm(),
               plain.delta_d_percent, res.delta_d_percent, b.paper);
    check(std::abs(res.delta_d_percent) < 0.01, fmt::format("{}: |dd%| = {:.3g} with residual vectors", b.name,
                                                             std::abs(res.delta_d_percent)));
  }
}

// ---- Step 2 -----------------------------------------------------------------------------------
struct Spring {
  const char* name;
  int eid;
  double paper_df[2], paper_theta[2];  // [CB] Tables 2 (inboard) and 3 (outboard)
};

// Force that each grounded CBUSH exerts on its grid: −K u (K diagonal in basic, the decks use CID 0).
Eigen::Vector3d spring_force(const core::Model& m, int eid, const core::StructuralMatrices& g, const Eigen::VectorXd& u) {
  const core::BushElement& e = m.bushes.at(eid);
  const core::BushProperty& p = m.bush_props.at(e.pid);
  Eigen::Vector3d f;
  for (int k = 0; k < 3; ++k) f[k] = -p.k[k] * u[g.gset.index(e.ga, k + 1)];
  return f;
}

void step2(const std::string& dir, int n_modes) {
  fmt::print("\nStep 2 - track station on its attachment springs ([CB] 4.2, Tables 2-3, Eq. 4)\n");
  std::vector<Spring> springs = {{"spigot", 1002, {-0.3, 5.2}, {0.2, 10.3}},
                                 {"inboard pad", 1003, {0.0, -0.1}, {0.0, 2.9}},
                                 {"outboard pad", 1004, {0.0, -0.1}, {0.0, 2.9}},
                                 {"forward attach", 1001, {6.5, -0.5}, {2.1, 0.7}}};
  // Full model: beam + springs, its own static solve.
  core::Model full = core::read_model(dir + "/track_station.bdf");
  core::StaticAnalysis fa = core::run_static(full);
  check(fa.summaries.size() == 1 && fa.summaries[0].ok, "full station static solve");
  const Eigen::VectorXd& u_full = fa.cases.at(0).displacements_g;

  // The plain FE part: the station deck without the beam (springs and their grids only).
  core::Model fe = full;
  fe.beams.clear();
  fe.masses.clear();
  fe.nodal_loads.clear();
  std::set<int> keep;
  for (const auto& [id, e] : fe.bushes) keep.insert(e.ga);
  std::erase_if(fe.grids, [&](const auto& kv) { return !keep.count(kv.first); });

  Loaded beam = load(dir + "/track_beam.bdf");
  std::vector<rom::DofRef> boundary = rom::deck_boundary(beam.model);
  const Eigen::Vector3d f3 = 1000.0 * Eigen::Vector3d(1, 1, 1).normalized();
  for (bool with_resvec : {false, true}) {
    rom::ReducedModel r = reduce(beam, boundary, n_modes, with_resvec ? std::vector<int>{31} : std::vector<int>{}, {31});
    rom::AssembledModel am = rom::assemble_components(fe, {r}, {"track beam"});
    core::ReducedSystem rs = core::apply_constraints(am.model, am.g, am.constraint_options);
    // The tip load enters through the beam's recovery rows: f_q = R_31ᵀ f.
    Eigen::VectorXd f = Eigen::VectorXd::Zero(am.g.gset.size());
    Eigen::VectorXd fq = r.recovery.middleRows(r.output_row({31, 1}), 3).transpose() * f3;
    for (long k = 0; k < r.size(); ++k) f[am.coordinate_index[0][size_t(k)]] += fq[k];
    Eigen::MatrixXd U;
    core::StaticSummary ss = core::solve_static(am.g, rs, f, U);
    check(ss.ok, "assembled station static solve: " + ss.message);
    fmt::print("  {} fixed-interface modes, {}:\n", n_modes, with_resvec ? "with residual vectors at the tip"
                                                                           : "without residual vectors");
    fmt::print("  {:<16} {:>13} {:>12} {:>12} {:>22}\n", "attachment", "|F| full [N]", "dF%", "theta [deg]",
               "paper dF% / theta (in, out)");
    for (const auto& s : springs) {
      Eigen::Vector3d ff = spring_force(full, s.eid, fa.g, u_full);
      Eigen::Vector3d fr = spring_force(am.model, s.eid, am.g, U.col(0));
      rom::ForceComparison fc = rom::compare_forces(ff, fr);
      fmt::print("  {:<16} {:13.3f} {:12.2e} {:12.2e}   {:5.1f}/{:4.1f}, {:5.1f}/{:4.1f}\n", s.name, ff.norm(),
                 fc.delta_f_percent, fc.angle_deg, s.paper_df[0], s.paper_theta[0], s.paper_df[1], s.paper_theta[1]);
      check(std::abs(fc.delta_f_percent) < 0.01, fmt::format("{}: |dF%| = {:.3g}", s.name, fc.delta_f_percent));
      check(fc.angle_deg < 0.01, fmt::format("{}: theta = {:.3g} deg", s.name, fc.angle_deg));
    }
  }
  fmt::print("  The interface forces of a linear static Craig-Bampton model are exact at any number of modes:\n"
             "  the boundary block of K_r is the static condensation, and the load enters it through Psi^T f.\n"
             "  The paper's differences come from what its Adams model adds (friction pads, spigot preload).\n");
}

// ---- Step 3 -----------------------------------------------------------------------------------
std::string beam_half(int first, int last, bool with_material) {
  std::string s = with_material ? "PARAM,COUPMASS,1\nMAT1,1,7.0E10,,0.33,2700.\nPBEAM,1,1,1.2E-3,8.0E-7,3.0E-7,0.,5.0E-7\n" : "";
  for (int i = first; i <= last; ++i) s += fmt::format("GRID,{},,{},{},0.\n", i, 0.05 * (i - 1), 0.001 * (i - 1));
  for (int e = first; e < last; ++e) s += fmt::format("CBEAM,{},1,{},{},0.,1.,1.\n", e, e, e + 1);
  for (int i = first; i <= last; ++i)
    if (i % 7 == 3) s += fmt::format("CONM2,{},{},,0.3,0.,0.02,0.01\n", 900 + i, i);
  return s;
}

void step3(int n_modes) {
  fmt::print("\nStep 3 - a free-free beam split at grid 21 into two reduced halves, re-assembled\n");
  auto system = [](const std::string& text, const std::string& name) {
    Loaded l;
    l.model = core::read_model_text(text, name);
    l.g = core::assemble(l.model);
    l.a = core::apply_constraints(l.model, l.g, {});
    return l;
  };
  Loaded whole = system(beam_half(1, 41, true), "whole.bdf");
  Loaded left = system(beam_half(1, 21, true), "left.bdf");
  Loaded right = system(beam_half(21, 41, true), "right.bdf");
  rom::ReducedModel rl = reduce(left, rom::grid_dofs(left.a, left.g, {21}), n_modes, {}, {}, 900001);
  rom::ReducedModel rr = reduce(right, rom::grid_dofs(right.a, right.g, {21}), n_modes, {}, {}, 910001);
  rom::AssembledModel am = rom::assemble_components(core::Model{}, {rl, rr}, {"left half", "right half"});
  core::ReducedSystem rs = core::apply_constraints(am.model, am.g, am.constraint_options);
  core::ModalOptions mo;
  mo.n_modes = 16;
  mo.method = core::ModalOptions::Method::Dense;  // 246 and 36 DOFs: the dense solver is the oracle
  core::Modes mw, ma;
  core::ModalSummary sw = core::ModalSolver(mo).solve(whole.a.K, whole.a.M, mw);
  core::ModalSummary sa = core::ModalSolver(mo).solve(rs.K, rs.M, ma);
  check(sw.converged && sa.converged, "modes of the whole and the assembled beam: " + sw.message + " / " + sa.message);
  fmt::print("  {} fixed-interface modes per half; assembled: {} DOFs (whole: {})\n", n_modes, rs.K.rows(),
             whole.a.K.rows());
  fmt::print("  {:>4} {:>14} {:>14} {:>10}\n", "mode", "whole [Hz]", "assembled [Hz]", "error");
  double worst = 0;
  for (long k = 6; k < 16 && k < mw.size() && k < ma.size(); ++k) {
    double e = (ma.frequencies_hz[k] - mw.frequencies_hz[k]) / mw.frequencies_hz[k] * 100;
    worst = std::max(worst, std::abs(e));
    fmt::print("  {:4d} {:14.5f} {:14.5f} {:9.4f}%\n", k + 1, mw.frequencies_hz[k], ma.frequencies_hz[k], e);
  }
  check(ma.size() >= 16 && worst < 0.5, fmt::format("split beam: worst error {:.3g} % of the first ten elastic modes", worst));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    fmt::print(stderr, "usage: flexrom_verify_craig_bampton DATA_DIR [--modes N]\n");
    return 2;
  }
  std::string dir = argv[1];
  int n_modes = 10;
  if (argc >= 4 && std::string(argv[2]) == "--modes") n_modes = std::atoi(argv[3]);
  try {
    step1(dir, n_modes);
    step2(dir, n_modes);
    step3(15);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  fmt::print("\n{}\n", failures ? fmt::format("{} check(s) FAILED", failures) : std::string("all checks passed"));
  return failures ? 1 : 0;
}
