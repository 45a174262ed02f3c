// Assembly of reduced components and an FE part (component_assembly.h).
#include "flexrom/rom/component_assembly.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <set>

#include "flexrom/core/errors.h"

namespace flexrom::rom {

using DofStatus = ReducedModel::DofStatus;

namespace {

// What one component says about one DOF of a shared boundary grid.
struct Claim {
  size_t component;
  DofStatus status;
};

// The FE part's DOFs that something connects to: a stiffness or mass entry, or a rigid element
// (independent or dependent); rigid-element dependents with the card that makes them dependent.
struct FeConnections {
  std::set<DofRef> touched;
  std::map<DofRef, std::string> dependent;
};

FeConnections fe_connections(const core::Model& fe, const core::StructuralMatrices& g) {
  FeConnections out;
  for (const core::SparseMatrix* A : {&g.K, &g.M})
    for (long j = 0; j < A->outerSize(); ++j)
      for (core::SparseMatrix::InnerIterator it(*A, j); it; ++it)
        if (it.value() != 0) out.touched.insert(g.gset.dof(j));
  auto each = [](const std::string& comps, int grid, auto&& f) {
    for (char ch : comps) f(DofRef{grid, ch - '0'});
  };
  for (const auto& [id, e] : fe.rbe2s) {
    std::string card = fmt::format("RBE2 {} ({})", id, e.where.str());
    each("123456", e.gn, [&](DofRef d) { out.touched.insert(d); });
    for (int gm : e.gm)
      each(e.cm, gm, [&](DofRef d) {
        out.touched.insert(d);
        out.dependent[d] = card;
      });
  }
  for (const auto& [id, e] : fe.rbe3s) {
    std::string card = fmt::format("RBE3 {} ({})", id, e.where.str());
    for (const auto& grp : e.groups)
      for (int gi : grp.grids) each(grp.c, gi, [&](DofRef d) { out.touched.insert(d); });
    each(e.refc, e.refgrid, [&](DofRef d) { out.touched.insert(d); });
    if (e.um.empty()) each(e.refc, e.refgrid, [&](DofRef d) { out.dependent[d] = card; });
    for (const auto& [grid, comps] : e.um) each(comps, grid, [&](DofRef d) { out.dependent[d] = card; });
  }
  return out;
}

const char* in_words(DofStatus s) {
  switch (s) {
    case DofStatus::Boundary: return "a boundary DOF";
    case DofStatus::Held: return "held (SPC or GRID PS)";
    case DofStatus::Singular: return "removed by AUTOSPC";
    case DofStatus::Condensed: return "condensed (an interior DOF)";
    case DofStatus::Unknown: break;
  }
  return "not recorded";
}

}  // namespace

Eigen::MatrixXd AssembledModel::recover(size_t component, const ReducedModel& r, const Eigen::MatrixXd& u_g) const {
  const auto& idx = coordinate_index.at(component);
  Eigen::MatrixXd q(r.size(), u_g.cols());
  for (long k = 0; k < r.size(); ++k) q.row(k) = u_g.row(idx[size_t(k)]);
  return r.recovery * q;
}

void AssembledModel::fill_condensed(const std::vector<ReducedModel>& components, Eigen::MatrixXd& u_g) const {
  for (const auto& d : removed) {
    if (d.why != DofStatus::Condensed) continue;
    const ReducedModel& r = components.at(d.component);
    long row = r.output_row(d.dof), gi = g.gset.index(d.dof);
    if (row < 0 || gi < 0) continue;
    const auto& idx = coordinate_index.at(d.component);
    for (long col = 0; col < u_g.cols(); ++col) {
      double u = 0;
      for (long k = 0; k < r.size(); ++k) u += r.recovery(row, k) * u_g(idx[size_t(k)], col);
      u_g(gi, col) = u;
    }
  }
}

AssembledModel assemble_components(core::Model fe, const std::vector<ReducedModel>& components,
                                   const std::vector<std::string>& names) {
  auto name = [&](size_t c) {
    return c < names.size() ? names[c] : fmt::format("component {}", c + 1);
  };
  // 1. Every boundary grid must be a grid of the FE part (created when the part lacks it, from
  //    the first component that has it; the others must have it at the same place).
  double size = 1;
  for (const auto& [id, g] : fe.grids) size = std::max(size, g.x.norm());
  for (const auto& r : components)
    for (const auto& [id, info] : r.grids) size = std::max(size, info.x.norm());
  const double tol = 1e-6 * size;
  std::map<int, size_t> created_by;
  std::set<int> shared;  // every component's boundary grids
  for (size_t c = 0; c < components.size(); ++c)
    for (int id : components[c].boundary_grids()) {
      shared.insert(id);
      auto info = components[c].grids.find(id);
      if (info == components[c].grids.end())
        throw InputError(fmt::format("{}: boundary GRID {} has no position in the reduced model", name(c), id));
      auto it = fe.grids.find(id);
      if (it == fe.grids.end()) {
        if (info->second.cd != 0)
          throw InputError(fmt::format("{}: boundary GRID {} has displacement system {}: define the grid (and the "
                                       "system) in the FE part of the assembly",
                                       name(c), id, info->second.cd));
        core::Grid g;
        g.id = id;
        g.x = g.x_input = info->second.x;
        fe.grids[id] = g;
        created_by[id] = c;
        continue;
      }
      const Eigen::Vector3d& x = info->second.x;
      if ((it->second.x - x).norm() <= tol && it->second.cd == info->second.cd) continue;
      std::string here = fmt::format("at ({:g}, {:g}, {:g}), CD {}", x.x(), x.y(), x.z(), info->second.cd);
      const Eigen::Vector3d& y = it->second.x;
      std::string there = fmt::format("({:g}, {:g}, {:g}), CD {}", y.x(), y.y(), y.z(), it->second.cd);
      if (auto cb = created_by.find(id); cb != created_by.end())
        throw InputError(fmt::format("boundary GRID {} of {} ({}) is not boundary GRID {} of {} (at {}): not the "
                                     "same grid",
                                     id, name(c), here, id, name(cb->second), there));
      throw InputError(it->second.where, "GRID", id,
                       fmt::format("is not the boundary grid of {} (there {})", name(c), here));
    }
  AssembledModel out;

  // 2. What each component carries at the shared grids' six components, and what the FE part
  //    connects to; then each DOF is free, held or removed (component_assembly.h).
  std::map<DofRef, std::vector<Claim>> claims;
  for (size_t c = 0; c < components.size(); ++c) {
    const ReducedModel& r = components[c];
    std::set<DofRef> coords;
    for (const auto& co : r.coordinates)
      if (co.kind == ReducedModel::Kind::Boundary) coords.insert(co.dof);
    for (int id : shared) {
      auto it = r.grids.find(id);
      // a grid of another deck's numbering elsewhere is not the shared grid
      if (it == r.grids.end() || (fe.grids.at(id).x - it->second.x).norm() > tol) continue;
      for (int k = 1; k <= 6; ++k) {
        DofStatus s = it->second.status[size_t(k - 1)];
        if (coords.count({id, k})) s = DofStatus::Boundary;
        else if (s == DofStatus::Boundary) s = DofStatus::Unknown;  // no coordinate: not carried
        claims[{id, k}].push_back({c, s});
      }
    }
  }
  // (assembly ignores GRID PS, so the FE part's matrices do not change when step 2 adds some)
  core::StructuralMatrices fe_g = core::assemble(fe);
  const FeConnections fc = fe_connections(fe, fe_g);
  for (const auto& [dof, list] : claims) {
    const Claim *boundary = nullptr, *held = nullptr, *condensed = nullptr, *other = nullptr;
    for (const Claim& cl : list) {
      const Claim*& slot = cl.status == DofStatus::Boundary ? boundary
                           : cl.status == DofStatus::Held    ? held
                           : cl.status == DofStatus::Condensed ? condensed
                                                               : other;
      if (!slot) slot = &cl;
    }
    const bool fe_connects = fc.touched.count(dof) > 0;
    auto what = [&](const Claim* cl) { return fmt::format("{} in {}", in_words(cl->status), name(cl->component)); };
    if (boundary && condensed)
      throw InputError(fmt::format("GRID {} component {} is a boundary DOF of {} but condensed (an interior DOF) in "
                                   "{}: make it a boundary DOF of both (ASET/ASET1 or --boundary) or of neither",
                                   dof.grid, dof.component, name(boundary->component), name(condensed->component)));
    if (fe_connects && condensed)
      throw InputError(fmt::format("GRID {} component {}: the FE part of the assembly connects to it, but it is {}: "
                                   "make it a boundary DOF of that component",
                                   dof.grid, dof.component, what(condensed)));
    if (held) {
      if (auto dep = fc.dependent.find(dof); dep != fc.dependent.end())
        throw InputError(fmt::format("GRID {} component {} is {} but dependent on {} of the FE part", dof.grid,
                                     dof.component, what(held), dep->second));
      out.removed.push_back({dof, DofStatus::Held, held->component});
      if (boundary) out.boundary_held.push_back({dof, DofStatus::Held, held->component});
      continue;
    }
    if (boundary || fe_connects) continue;
    const Claim* by = condensed ? condensed : other ? other : &list.front();
    out.removed.push_back({dof, by->status, by->component});
  }
  for (const auto& d : out.removed) {
    std::string& ps = fe.grids.at(d.dof.grid).ps;
    if (ps.find(char('0' + d.dof.component)) == std::string::npos) ps += char('0' + d.dof.component);
    std::sort(ps.begin(), ps.end());
  }

  out.model = std::move(fe);

  // 3. g-set: the FE part's DOFs, then each component's SPOINTs: kept where they are free (no
  //    grid id, no earlier component's), else renumbered to the next free block.
  std::vector<DofRef> dofs = fe_g.gset.dofs();
  std::set<int> used;
  int highest = 0;
  for (const auto& [id, g] : out.model.grids) highest = std::max(highest, id);
  for (const auto& r : components)
    for (const auto& co : r.coordinates)
      if (co.kind != ReducedModel::Kind::Boundary) highest = std::max(highest, co.dof.grid);
  int next_block = (highest / 1000 + 1) * 1000 + 1;
  std::vector<std::map<int, int>> spoint_of(components.size());
  out.renumbered.assign(components.size(), 0);
  for (size_t c = 0; c < components.size(); ++c) {
    std::vector<const ReducedModel::Coordinate*> modal;
    for (const auto& co : components[c].coordinates)
      if (co.kind != ReducedModel::Kind::Boundary) modal.push_back(&co);
    bool keep = true;
    std::set<int> mine;
    for (const auto* co : modal)
      keep &= co->dof.grid > 0 && !used.count(co->dof.grid) && !out.model.grids.count(co->dof.grid) &&
              mine.insert(co->dof.grid).second;
    out.renumbered[c] = !keep;
    int next = next_block;
    for (const auto* co : modal) {
      int id = keep ? co->dof.grid : next++;
      spoint_of[c][co->dof.grid] = id;
      used.insert(id);
      dofs.push_back({id, 0});
      out.modal_coordinates.push_back({id, c, co->dof.grid, co->kind});
    }
    if (!keep) next_block = ((next - 1) / 1000 + 1) * 1000 + 1;
  }
  out.g.gset = core::DofMap(dofs);
  const long n = out.g.gset.size();

  // 4. K and M: the FE part's, plus every component's on its coordinates.
  std::vector<Eigen::Triplet<double, long>> tk, tm;
  for (int pass = 0; pass < 2; ++pass) {
    const core::SparseMatrix& A = pass == 0 ? fe_g.K : fe_g.M;
    auto& t = pass == 0 ? tk : tm;
    for (long k = 0; k < A.outerSize(); ++k)
      for (core::SparseMatrix::InnerIterator it(A, k); it; ++it) t.emplace_back(it.row(), it.col(), it.value());
  }
  for (size_t c = 0; c < components.size(); ++c) {
    const ReducedModel& r = components[c];
    std::vector<long> idx;
    for (const auto& co : r.coordinates) {
      DofRef d = co.kind == ReducedModel::Kind::Boundary ? co.dof : DofRef{spoint_of[c].at(co.dof.grid), 0};
      long i = out.g.gset.index(d);
      if (i < 0) throw InputError(fmt::format("{}: coordinate GRID {} component {} has no DOF in the assembly", name(c),
                                              co.dof.grid, co.dof.component));
      idx.push_back(i);
    }
    for (long i = 0; i < r.size(); ++i)
      for (long j = 0; j < r.size(); ++j) {
        if (r.K(i, j) != 0) tk.emplace_back(idx[size_t(i)], idx[size_t(j)], r.K(i, j));
        if (r.M(i, j) != 0) tm.emplace_back(idx[size_t(i)], idx[size_t(j)], r.M(i, j));
      }
    out.coordinate_index.push_back(std::move(idx));
    for (int id : r.boundary_grids()) out.constraint_options.autospc_exempt.insert(id);
  }
  out.g.K.resize(n, n);
  out.g.M.resize(n, n);
  out.g.K.setFromTriplets(tk.begin(), tk.end());
  out.g.M.setFromTriplets(tm.begin(), tm.end());
  return out;
}

}  // namespace flexrom::rom
