// SOL 109 / SOL 129 from a deck (transient_analysis.h).
#include "flexrom/core/transient_analysis.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>

#include "flexrom/core/analysis.h"

namespace flexrom::core {

namespace {

// Time function of one TLOAD card, delay included (t̃ = t − τ).
//   TLOAD1: F(t − τ) from TABLED1.
//   TLOAD2: t̃ = t − T1 − τ; 0 outside 0 ≤ t̃ ≤ T2 − T1; else t̃^B e^(C t̃) cos(2π F t̃ + P°).
std::function<double(double)> tload_function(const Model& m, const TransientLoadCard& t, double scale) {
  if (t.form == TransientLoadCard::Form::Table) {
    const DynamicTable table = m.dynamic_tables.at(t.tid);
    const double tau = t.delay;
    return [table, tau, scale](double time) { return scale * table(time - tau); };
  }
  const double t1 = t.t1, t2 = t.t2, tau = t.delay, f = t.frequency, b = t.b, c = t.c;
  const double phase = t.phase_deg * std::numbers::pi / 180;
  return [=](double time) {
    const double tt = time - t1 - tau;
    if (tt < 0 || tt > t2 - t1) return 0.0;
    const double pw = b == 0 ? 1.0 : std::pow(tt, b);
    return scale * pw * std::exp(c * tt) * std::cos(2 * std::numbers::pi * f * tt + phase);
  };
}

double table_interval(const DynamicTable& t) {
  double d = 0;
  for (size_t k = 1; k < t.x.size(); ++k)
    if (t.x[k] > t.x[k - 1]) d = d == 0 ? t.x[k] - t.x[k - 1] : std::min(d, t.x[k] - t.x[k - 1]);
  return d;
}

DynamicLoadTerm term(const Model& m, const TransientLoadCard& t, double scale) {
  DynamicLoadTerm d;
  d.f = tload_function(m, t, scale);
  for (const auto& e : m.dareas)
    if (e.sid == t.excite) d.darea.emplace_back(DofRef{e.grid, e.component}, e.scale);
  bool has_static = false;
  for (const auto& l : m.nodal_loads) has_static |= l.sid == t.excite;
  for (const auto& g : m.gravs) has_static |= g.sid == t.excite;
  has_static |= m.load_combinations.count(t.excite) > 0;
  if (has_static) d.static_sid = t.excite;
  d.describe = t.form == TransientLoadCard::Form::Table ? fmt::format("TLOAD1 {} (TABLED1 {})", t.sid, t.tid)
                                                        : fmt::format("TLOAD2 {}", t.sid);
  if (t.form == TransientLoadCard::Form::Table) d.sampling = table_interval(m.dynamic_tables.at(t.tid));
  return d;
}

const Subcase& transient_subcase(const Model& m) {
  const CaseControl& cc = m.case_control;
  if (cc.subcases.size() > 1)
    throw InputError(m.source + ": case control: a transient run takes one subcase, the deck has " +
                     std::to_string(cc.subcases.size()));
  return cc.subcases.empty() ? cc.global : cc.subcases.front();
}

}  // namespace

std::vector<DynamicLoadTerm> dynamic_load_terms(const Model& m, int sid) {
  std::vector<DynamicLoadTerm> out;
  if (auto it = m.dloads.find(sid); it != m.dloads.end()) {
    for (const auto& [si, li] : it->second.terms) out.push_back(term(m, m.tloads.at(li), it->second.scale * si));
    return out;
  }
  if (auto it = m.tloads.find(sid); it != m.tloads.end()) {
    out.push_back(term(m, it->second, 1.0));
    return out;
  }
  throw InputError(m.source + ": case control: DLOAD " + std::to_string(sid) + " is neither a DLOAD nor a TLOAD1/TLOAD2");
}

const TimeStepControl& time_step_control(const Model& m, int id, bool nonlinear) {
  const auto& map = nonlinear ? m.nonlinear_time_steps : m.time_steps;
  auto it = map.find(id);
  if (it == map.end())
    throw InputError(m.source + fmt::format(": case control: {} {} is not defined", nonlinear ? "TSTEPNL" : "TSTEP", id));
  return it->second;
}

std::set<int> gap_grids(const Model& m) {
  std::set<int> out;
  for (const auto& [id, g] : m.gaps) {
    out.insert(g.ga);
    if (g.gb) out.insert(g.gb);
  }
  return out;
}

TransientDamping deck_damping(const Model& m) {
  TransientDamping d;
  d.mass = m.param_real("ALPHA1", 0);
  d.stiffness = m.param_real("ALPHA2", 0);
  const double g = m.param_real("G", 0), w3 = m.param_real("W3", 0);
  if (g != 0 && w3 > 0) d.stiffness += g / w3;  // Nastran: structural damping G as viscous G/W3 K in transient
  if (d.mass < 0 || d.stiffness < 0) throw InputError(m.source + ": PARAM ALPHA1, ALPHA2, G must not be negative");
  return d;
}

TransientSystem transient_system(const Model& model, const StructuralMatrices& g, const ReducedSystem& rs,
                                 const std::vector<GapElement>& gaps, const std::vector<DynamicLoadTerm>& loads,
                                 std::optional<int> ic, const TransientDamping& damping,
                                 const std::vector<DofRef>& output_dofs, std::vector<DofRef>& reaction_dofs,
                                 const DofResolver& resolve) {
  if (rs.u_enforced.size() && rs.u_enforced.cwiseAbs().maxCoeff() > 0)
    throw InputError(model.source + ": enforced SPC displacements (SPC D) are not supported in transient response");
  const long ng = g.gset.size(), na = rs.aset.size();
  TransientSystem s;
  s.K = rs.K;
  s.M = rs.M;
  s.damping = damping;
  const SparseMatrix Tt = rs.T.transpose();

  // Rows of T that are zero: constrained DOFs (SPC, GRID PS, AUTOSPC).
  std::vector<char> zero_row(size_t(ng), 1);
  for (long k = 0; k < rs.T.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(rs.T, k); it; ++it)
      if (it.value() != 0) zero_row[size_t(it.row())] = 0;

  // Gaps: s = b_gᵀ u_g = (Tᵀ b_g)ᵀ u_a.
  for (const auto& e : gaps) {
    TransientSystem::Gap gp;
    gp.id = e.id;
    gp.law = e.law;
    Eigen::VectorXd bg = Eigen::VectorXd::Zero(ng);
    for (size_t k = 0; k < e.dofs.size(); ++k) bg[e.dofs[k]] += e.b[k];
    const Eigen::VectorXd ba = Tt * bg;
    for (long k = 0; k < na; ++k)
      if (ba[k] != 0) gp.b.emplace_back(k, ba[k]);
    if (gp.b.empty()) {
      const auto& c = model.gaps.at(e.id);
      throw InputError(c.where, "CGAP", e.id,
                       fmt::format("neither GA {} nor GB {} has a free DOF along the gap axis (both constrained?)",
                                   e.ga, e.gb));
    }
    s.gaps.push_back(std::move(gp));
  }

  // The g-set row of a physical DOF: its own index, or what `resolve` says.
  auto row_of = [&](const DofRef& d, const std::string& what) {
    std::vector<std::pair<long, double>> row;
    const long i = g.gset.index(d);
    if (i >= 0)
      row.emplace_back(i, 1.0);
    else if (!resolve || !resolve(d, row))
      throw InputError(model.source + fmt::format(": {}: GRID {} component {} is not a DOF of the model", what, d.grid,
                                                  d.component));
    return row;
  };

  // Loads: g-set columns, one per TLOAD term, then Tᵀ.
  const long nch = long(loads.size());
  SparseMatrix Fg(ng, nch);
  {
    std::vector<Eigen::Triplet<double, long>> tr;
    for (long j = 0; j < nch; ++j) {
      const auto& t = loads[size_t(j)];
      for (const auto& [dof, v] : t.darea) {
        for (const auto& [i, w] : row_of(dof, "DAREA of " + t.describe)) tr.emplace_back(i, j, w * v);
      }
      if (t.static_sid) {
        std::set<int> sets = {t.static_sid};
        if (auto lc = model.load_combinations.find(t.static_sid); lc != model.load_combinations.end())
          for (const auto& [si, li] : lc->second.terms) sets.insert(li);
        for (const auto& l : model.nodal_loads)
          if (sets.count(l.sid) && g.gset.index(l.grid, 1) < 0)
            throw InputError(l.where, l.moment ? "MOMENT" : "FORCE", l.sid,
                             fmt::format("GRID {} is not a grid of the model's g-set (a reduced component's "
                                         "recovered grid takes DAREA loads only)",
                                         l.grid));
        const Eigen::VectorXd f = load_vector(model, g, t.static_sid);
        for (long i = 0; i < ng; ++i)
          if (f[i] != 0) tr.emplace_back(i, j, f[i]);
      }
    }
    Fg.setFromTriplets(tr.begin(), tr.end());
  }
  s.load_map = Tt * Fg;
  std::vector<std::function<double(double)>> fns;
  double sampling = 0;
  for (const auto& t : loads) {
    fns.push_back(t.f);
    if (t.sampling > 0) sampling = sampling == 0 ? t.sampling : std::min(sampling, t.sampling);
  }
  s.loads = std::make_shared<FunctionChannels>(std::move(fns), sampling);

  // Initial conditions (TIC): on independent a-set DOFs only.
  if (ic) {
    s.u0 = Eigen::VectorXd::Zero(na);
    s.v0 = Eigen::VectorXd::Zero(na);
    bool any = false;
    for (const auto& c : model.initial_conditions) {
      if (c.sid != *ic) continue;
      any = true;
      const long a = rs.aset.index(c.grid, c.component);
      if (a < 0)
        throw InputError(c.where, "TIC", c.sid,
                         fmt::format("GRID {} component {} is constrained or dependent (not in the a-set)", c.grid,
                                     c.component));
      s.u0[a] = c.u0;
      s.v0[a] = c.v0;
    }
    if (!any) throw InputError(model.source + ": case control: IC " + std::to_string(*ic) + " has no TIC entries");
  }

  // Outputs: rows of T for the requested g-set DOFs.
  {
    SparseMatrix P(long(output_dofs.size()), ng);
    std::vector<Eigen::Triplet<double, long>> tr;
    for (size_t r = 0; r < output_dofs.size(); ++r)
      for (const auto& [i, w] : row_of(output_dofs[r], "output")) tr.emplace_back(long(r), i, w);
    P.setFromTriplets(tr.begin(), tr.end());
    s.output = P * rs.T;
  }

  // Constraint forces at the constrained DOFs that carry anything (stiffness, mass, a gap or a
  // load): AUTOSPC'd DOFs without stiffness and free-floating ones give zero and are left out.
  std::set<DofRef> autospc(rs.summary.autospc.begin(), rs.summary.autospc.end());
  std::vector<long> rrows;
  std::vector<char> touched(size_t(ng), 0);
  for (const auto* A : {&g.K, &g.M})
    for (long k = 0; k < A->outerSize(); ++k)
      for (SparseMatrix::InnerIterator it(*A, k); it; ++it)
        if (it.value() != 0) touched[size_t(it.row())] = 1;
  for (const auto& e : gaps)
    for (long d : e.dofs) touched[size_t(d)] = 1;
  for (long k = 0; k < Fg.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(Fg, k); it; ++it) touched[size_t(it.row())] = 1;
  reaction_dofs.clear();
  for (long i = 0; i < ng; ++i) {
    if (!zero_row[size_t(i)] || !touched[size_t(i)]) continue;
    if (autospc.count(g.gset.dof(i))) continue;
    rrows.push_back(i);
    reaction_dofs.push_back(g.gset.dof(i));
  }
  const long nr = long(rrows.size());
  SparseMatrix P(nr, ng);
  {
    std::vector<Eigen::Triplet<double, long>> tr;
    for (long r = 0; r < nr; ++r) tr.emplace_back(r, rrows[size_t(r)], 1.0);
    P.setFromTriplets(tr.begin(), tr.end());
  }
  s.reaction_K = P * (g.K * rs.T);
  s.reaction_M = P * (g.M * rs.T);
  s.reaction_gap = Eigen::MatrixXd::Zero(nr, long(gaps.size()));
  for (size_t k = 0; k < gaps.size(); ++k)
    for (size_t j = 0; j < gaps[k].dofs.size(); ++j)
      for (long r = 0; r < nr; ++r)
        if (rrows[size_t(r)] == gaps[k].dofs[j]) s.reaction_gap(r, long(k)) += gaps[k].b[j];
  s.reaction_load = P * Fg;
  return s;
}

TransientCase transient_case(const Model& model) {
  TransientCase tc;
  tc.sol = model.executive.sol.value_or(0);
  if (tc.sol != 109 && tc.sol != 129)
    throw InputError(model.source + ": SOL " + std::to_string(tc.sol) + " is not a transient solution (109 or 129)");
  if (tc.sol == 109 && !model.gaps.empty()) {
    const auto& [id, c] = *model.gaps.begin();
    throw InputError(c.where, "CGAP", id, "gap elements need SOL 129 (SOL 109 is linear)");
  }
  const Subcase& sc = transient_subcase(model);
  const bool nl = tc.sol == 129;
  std::optional<int> step_id = nl ? sc.integer("TSTEPNL") : sc.integer("TSTEP");
  if (!step_id && nl) step_id = sc.integer("TSTEP");
  if (!step_id)
    throw InputError(model.source + fmt::format(": case control: SOL {} needs {} = id", tc.sol, nl ? "TSTEPNL" : "TSTEP"));
  tc.tstep = *step_id;
  tc.steps = time_step_control(model, tc.tstep, nl);
  if (auto d = sc.integer("DLOAD")) {
    tc.dload = *d;
    tc.loads = dynamic_load_terms(model, tc.dload);
  }
  tc.ic = sc.integer("IC");
  if (!tc.dload && !tc.ic)
    throw InputError(model.source + ": case control: neither DLOAD nor IC: nothing excites the model");
  if (tc.ic && !std::any_of(model.initial_conditions.begin(), model.initial_conditions.end(),
                            [&](const InitialCondition& c) { return c.sid == *tc.ic; }))
    throw InputError(model.source + ": case control: IC " + std::to_string(*tc.ic) + " has no TIC entries");
  return tc;
}

TransientAnalysis run_transient(const Model& model, const TransientAnalysisOptions& options) {
  TransientAnalysis a;
  const TransientCase tc = transient_case(model);
  a.sol = tc.sol;
  a.dload = tc.dload;
  a.tstep = tc.tstep;
  a.ic = tc.ic;
  a.loads = tc.loads;
  const TimeStepControl& ts = tc.steps;
  a.g = assemble(model);
  ConstraintOptions co;
  co.spc_set = options.spc_set ? options.spc_set : case_spc(model);
  co.autospc_exempt = gap_grids(model);
  a.reduced = apply_constraints(model, a.g, co);
  a.gaps = gap_elements(model, a.g.gset);
  for (int gid : options.output_grids) {
    if (!model.grids.count(gid)) throw InputError(fmt::format("{}: output GRID {} is not defined", model.source, gid));
    for (int c = 1; c <= 6; ++c) a.output_dofs.push_back({gid, c});
  }
  TransientDamping damping = deck_damping(model);
  damping.mass += options.damping.mass;
  damping.stiffness += options.damping.stiffness;
  damping.modal_ratio = options.damping.modal_ratio;
  damping.modal_modes = options.damping.modal_modes;
  TransientSystem sys =
      transient_system(model, a.g, a.reduced, a.gaps, a.loads, a.ic, damping, a.output_dofs, a.reaction_dofs);

  TransientOptions& o = a.options;
  o.method = options.method;
  o.alpha = options.alpha;
  o.segments = ts.segments;
  o.max_iterations = ts.nonlinear ? ts.max_iterations : 10;
  o.max_bisections = ts.nonlinear ? ts.max_bisections : 0;
  o.static_start = options.static_start;
  o.progress = options.progress;
  o.factorization = options.factorization;
  o.solver = options.solver;
  a.summary = integrate_transient(sys, o, a.history);
  return a;
}

}  // namespace flexrom::core
