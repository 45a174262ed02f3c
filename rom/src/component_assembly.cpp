// Assembly of reduced components and an FE part (component_assembly.h).
#include "flexrom/rom/component_assembly.h"

#include <fmt/format.h>

#include <set>

#include "flexrom/core/errors.h"

namespace flexrom::rom {

Eigen::MatrixXd AssembledModel::recover(size_t component, const ReducedModel& r, const Eigen::MatrixXd& u_g) const {
  const auto& idx = coordinate_index.at(component);
  Eigen::MatrixXd q(r.size(), u_g.cols());
  for (long k = 0; k < r.size(); ++k) q.row(k) = u_g.row(idx[size_t(k)]);
  return r.recovery * q;
}

AssembledModel assemble_components(core::Model fe, const std::vector<ReducedModel>& components,
                                   const std::vector<std::string>& names) {
  auto name = [&](size_t c) {
    return c < names.size() ? names[c] : fmt::format("component {}", c + 1);
  };
  // 1. Every boundary grid must be a grid of the FE part (created when the part lacks it).
  double size = 1;
  for (const auto& [id, g] : fe.grids) size = std::max(size, g.x.norm());
  for (size_t c = 0; c < components.size(); ++c)
    for (const auto& [id, info] : components[c].grids) {
      bool boundary = false;
      for (const auto& co : components[c].coordinates)
        boundary |= co.kind == ReducedModel::Kind::Boundary && co.dof.grid == id;
      if (!boundary) continue;
      auto it = fe.grids.find(id);
      if (it == fe.grids.end()) {
        if (info.cd != 0)
          throw InputError(fmt::format("{}: boundary GRID {} has displacement system {}: define the grid (and the "
                                       "system) in the FE part of the assembly",
                                       name(c), id, info.cd));
        core::Grid g;
        g.id = id;
        g.x = g.x_input = info.x;
        fe.grids[id] = g;
        continue;
      }
      if ((it->second.x - info.x).norm() > 1e-6 * size || it->second.cd != info.cd)
        throw InputError(it->second.where, "GRID", id,
                         fmt::format("is not the boundary grid of {} (there at ({:g}, {:g}, {:g}), CD {})", name(c),
                                     info.x.x(), info.x.y(), info.x.z(), info.cd));
    }
  AssembledModel out;
  core::StructuralMatrices fe_g = core::assemble(fe);
  out.model = std::move(fe);

  // 2. g-set: the FE part's DOFs, then each component's SPOINTs.
  std::vector<DofRef> dofs = fe_g.gset.dofs();
  std::set<int> spoints;
  for (size_t c = 0; c < components.size(); ++c)
    for (const auto& co : components[c].coordinates)
      if (co.kind != ReducedModel::Kind::Boundary) {
        if (!spoints.insert(co.dof.grid).second || out.model.grids.count(co.dof.grid))
          throw InputError(fmt::format("{}: SPOINT {} is already used by another component or is a GRID id (reduce "
                                       "it with another first SPOINT id)",
                                       name(c), co.dof.grid));
        dofs.push_back(co.dof);
      }
  out.g.gset = core::DofMap(dofs);
  const long n = out.g.gset.size();

  // 3. K and M: the FE part's, plus every component's on its coordinates.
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
      long i = out.g.gset.index(co.dof);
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
    for (const auto& co : r.coordinates)
      if (co.kind == ReducedModel::Kind::Boundary) out.constraint_options.autospc_exempt.insert(co.dof.grid);
  }
  out.g.K.resize(n, n);
  out.g.M.resize(n, n);
  out.g.K.setFromTriplets(tk.begin(), tk.end());
  out.g.M.setFromTriplets(tm.begin(), tm.end());
  return out;
}

}  // namespace flexrom::rom
