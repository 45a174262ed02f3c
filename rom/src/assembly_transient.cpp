// Reduced components + FE part for transient response (assembly_transient.h).
#include "flexrom/rom/assembly_transient.h"

#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "flexrom/core/analysis.h"

#include "flexrom/core/errors.h"

namespace flexrom::rom {

namespace {

// Grids that the FE part's elements, constraints and gaps use (a recovered grid must not be one).
std::map<int, std::string> referenced_grids(const core::Model& m) {
  std::map<int, std::string> ref;
  auto add = [&](int g, const std::string& what) {
    if (g > 0 && !ref.count(g)) ref[g] = what;
  };
  for (const auto& [id, e] : m.beams)
    for (int g : {e.ga, e.gb}) add(g, fmt::format("{} {}", e.cbeam ? "CBEAM" : "CBAR", id));
  for (const auto& [id, e] : m.rods)
    for (int g : {e.ga, e.gb}) add(g, fmt::format("CROD {}", id));
  for (const auto& [id, e] : m.springs)
    for (int g : {e.g1, e.g2}) add(g, fmt::format("CELAS {}", id));
  for (const auto& [id, e] : m.bushes)
    for (int g : {e.ga, e.gb}) add(g, fmt::format("CBUSH {}", id));
  for (const auto& [id, e] : m.masses) add(e.g, fmt::format("CONM2 {}", id));
  for (const auto& [id, r] : m.rbe2s) {
    add(r.gn, fmt::format("RBE2 {}", id));
    for (int g : r.gm) add(g, fmt::format("RBE2 {}", id));
  }
  for (const auto& [id, r] : m.rbe3s) {
    add(r.refgrid, fmt::format("RBE3 {}", id));
    for (const auto& grp : r.groups)
      for (int g : grp.grids) add(g, fmt::format("RBE3 {}", id));
  }
  for (const auto& s : m.spcs) add(s.grid, fmt::format("SPC {}", s.sid));
  for (const auto& [id, e] : m.shells)
    for (int g : e.grids) add(g, fmt::format("{} {}", e.card(), id));
  for (const auto& [id, e] : m.solids)
    for (int g : e.grids) add(g, fmt::format("{} {}", e.card(), id));
  return ref;
}

}  // namespace

bool AssemblyTransientModel::resolve(const DofRef& d, std::vector<std::pair<long, double>>& row) const {
  auto it = recovered.find(d.grid);
  if (it == recovered.end()) return false;
  const ReducedModel& r = components[it->second];
  const long k = r.output_row(d);
  if (k < 0) return false;
  const auto& idx = assembled.coordinate_index[it->second];
  row.clear();
  for (long j = 0; j < r.size(); ++j)
    if (r.recovery(k, j) != 0) row.emplace_back(idx[size_t(j)], r.recovery(k, j));
  return true;
}

core::DofResolver AssemblyTransientModel::resolver() const {
  return [this](const DofRef& d, std::vector<std::pair<long, double>>& row) { return resolve(d, row); };
}

AssemblyTransientModel assemble_for_transient(core::Model fe, std::vector<ReducedModel> components,
                                              const std::vector<std::string>& names, std::optional<int> spc_set) {
  AssemblyTransientModel out;
  auto name = [&](size_t c) { return c < names.size() ? names[c] : fmt::format("component {}", c + 1); };
  double size = 1;
  for (const auto& [id, g] : fe.grids) size = std::max(size, g.x.norm());
  const auto refs = referenced_grids(fe);
  std::set<int> gap_grids;
  for (const auto& [id, g] : fe.gaps) gap_grids.insert({g.ga, g.gb});
  for (size_t c = 0; c < components.size(); ++c) {
    const ReducedModel& r = components[c];
    std::set<int> boundary;
    for (const auto& co : r.coordinates)
      if (co.kind == ReducedModel::Kind::Boundary) boundary.insert(co.dof.grid);
    std::set<int> outputs;
    for (const auto& d : r.output_dofs)
      if (!boundary.count(d.grid)) outputs.insert(d.grid);
    for (int gid : outputs) {
      auto it = fe.grids.find(gid);
      if (it == fe.grids.end()) continue;
      const auto info = r.grids.find(gid);
      if (info != r.grids.end() &&
          ((it->second.x - info->second.x).norm() > 1e-6 * size || it->second.cd != info->second.cd))
        throw InputError(it->second.where, "GRID", gid,
                         fmt::format("is recovered by {} at ({:g}, {:g}, {:g}) CD {}: not the same grid", name(c),
                                     info->second.x.x(), info->second.x.y(), info->second.x.z(), info->second.cd));
      if (gap_grids.count(gid)) {
        const auto& gp = *std::find_if(fe.gaps.begin(), fe.gaps.end(),
                                       [&](const auto& e) { return e.second.ga == gid || e.second.gb == gid; });
        throw InputError(gp.second.where, "CGAP", gp.first,
                         fmt::format("GRID {} is inside {}, which keeps only its boundary grids as DOFs: put the gap "
                                     "on a boundary grid (reduce with it in the boundary)",
                                     gid, name(c)));
      }
      if (auto rf = refs.find(gid); rf != refs.end())
        throw InputError(it->second.where, "GRID", gid,
                         fmt::format("is inside {} (a recovered grid) but {} of the FE part uses it: join the FE part "
                                     "at the component's boundary grids",
                                     name(c), rf->second.empty() ? "an element" : rf->second));
      if (out.recovered.count(gid)) continue;
      out.recovered[gid] = c;
      fe.grids.erase(it);
    }
  }
  // A gap on a grid that is nowhere (neither FE part nor a boundary) was caught by the reader;
  // one on a component's interior grid that the FE part does not define is caught here.
  out.assembled = assemble_components(std::move(fe), components, names);
  out.components = std::move(components);
  core::ConstraintOptions co = out.assembled.constraint_options;
  co.spc_set = spc_set ? spc_set : core::case_spc(out.assembled.model);
  for (int g : core::gap_grids(out.assembled.model)) co.autospc_exempt.insert(g);
  out.rs = core::apply_constraints(out.assembled.model, out.assembled.g, co);
  out.gaps = core::gap_elements(out.assembled.model, out.assembled.g.gset);
  return out;
}

}  // namespace flexrom::rom
