// Assembly of element matrices into the g-set and nodal load vectors.
#include <fmt/format.h>

#include <algorithm>

#include "flexrom/core/element_matrices.h"
#include "flexrom/core/structural_matrices.h"

namespace flexrom::core {

DofMap::DofMap(std::vector<DofRef> dofs) : dofs_(std::move(dofs)) {
  sorted_.reserve(dofs_.size());
  for (size_t i = 0; i < dofs_.size(); ++i) sorted_.emplace_back(dofs_[i], static_cast<long>(i));
  std::sort(sorted_.begin(), sorted_.end());
}

long DofMap::index(const DofRef& d) const {
  auto it = std::lower_bound(sorted_.begin(), sorted_.end(), std::make_pair(d, -1L));
  return (it != sorted_.end() && it->first == d) ? it->second : -1;
}

std::string DofMap::describe(long i) const {
  const DofRef& d = dof(i);
  return fmt::format("GRID {} component {}", d.grid, d.component);
}

Eigen::Matrix3d grid_axes(const Model& model, const Grid& g) {
  return model.coords.at(g.cd).displacement_axes(g.x);
}

namespace {

struct TripletSink {
  std::vector<Eigen::Triplet<double, long>> k, m;
};

void scatter(const Model& model, const DofMap& gset, const ElementMatrices& em, TripletSink& out) {
  if (!em.basic) {
    std::vector<long> idx;
    for (const auto& d : em.scalar_dofs) idx.push_back(gset.index(d));
    for (size_t i = 0; i < idx.size(); ++i)
      for (size_t j = 0; j < idx.size(); ++j) {
        if (em.K.size()) out.k.emplace_back(idx[i], idx[j], em.K(long(i), long(j)));
        if (em.M.size()) out.m.emplace_back(idx[i], idx[j], em.M(long(i), long(j)));
      }
    return;
  }
  // Rotate basic 6-blocks into each grid's displacement system: u_basic = R u_cd.
  long n = static_cast<long>(em.grids.size()) * 6;
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(n, n);
  std::vector<long> idx;
  for (size_t a = 0; a < em.grids.size(); ++a) {
    const Grid& g = model.grids.at(em.grids[a]);
    Eigen::Matrix3d r = grid_axes(model, g);
    long o = static_cast<long>(a) * 6;
    R.block(o, o, 3, 3) = r;
    R.block(o + 3, o + 3, 3, 3) = r;
    long base = gset.index(g.id, 1);
    for (int c = 0; c < 6; ++c) idx.push_back(base + c);
  }
  auto push = [&](const Eigen::MatrixXd& A, std::vector<Eigen::Triplet<double, long>>& t) {
    if (!A.size()) return;
    Eigen::MatrixXd B = R.transpose() * A * R;
    for (long i = 0; i < n; ++i)
      for (long j = 0; j < n; ++j)
        if (B(i, j) != 0) t.emplace_back(idx[size_t(i)], idx[size_t(j)], B(i, j));
  };
  push(em.K, out.k);
  push(em.M, out.m);
}

}  // namespace

StructuralMatrices assemble(const Model& model) {
  StructuralMatrices s;
  std::vector<DofRef> dofs;
  dofs.reserve(model.grids.size() * 6);
  for (const auto& [id, g] : model.grids)
    for (int c = 1; c <= 6; ++c) dofs.push_back({id, c});
  s.gset = DofMap(std::move(dofs));
  MassOptions mo = MassOptions::from(model);
  TripletSink t;
  t.k.reserve(model.beams.size() * 144 * 2);
  t.m.reserve(model.beams.size() * 144 * 2);
  for (const auto& [id, e] : model.beams) scatter(model, s.gset, beam_matrices(model, e, mo), t);
  for (const auto& [id, e] : model.rods) scatter(model, s.gset, rod_matrices(model, e, mo), t);
  for (const auto& [id, e] : model.springs) scatter(model, s.gset, spring_matrices(model, e), t);
  for (const auto& [id, e] : model.bushes) scatter(model, s.gset, bush_matrices(model, e), t);
  for (const auto& [id, c] : model.masses) scatter(model, s.gset, conm2_matrices(model, c, mo), t);
  long n = s.gset.size();
  s.K.resize(n, n);
  s.M.resize(n, n);
  s.K.setFromTriplets(t.k.begin(), t.k.end());
  s.M.setFromTriplets(t.m.begin(), t.m.end());
  return s;
}

Eigen::VectorXd load_vector(const Model& model, const StructuralMatrices& g, int sid) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(g.gset.size());
  // Adds the FORCE/MOMENT/GRAV cards of one set; false when the set has none.
  auto add_simple = [&](int set, double scale) {
    bool found = false;
    for (const auto& l : model.nodal_loads) {
      if (l.sid != set) continue;
      found = true;
      const Grid& gr = model.grids.at(l.grid);
      Eigen::Vector3d v = model.coords.at(l.cid).displacement_axes(gr.x) * (l.n * l.scale * scale);
      Eigen::Vector3d local = grid_axes(model, gr).transpose() * v;
      long base = g.gset.index(l.grid, l.moment ? 4 : 1);
      for (int c = 0; c < 3; ++c) f[base + c] += local[c];
    }
    for (const auto& gv : model.gravs) {
      if (gv.sid != set) continue;
      found = true;
      // f = M a, a = the rigid translational acceleration A·N (basic) at every grid
      Eigen::Vector3d acc = model.coords.at(gv.cid).axes * (gv.n * gv.scale * scale);
      Eigen::VectorXd a = Eigen::VectorXd::Zero(g.gset.size());
      for (const auto& [id, gr] : model.grids) {
        Eigen::Vector3d local = grid_axes(model, gr).transpose() * acc;
        long base = g.gset.index(id, 1);
        for (int c = 0; c < 3; ++c) a[base + c] = local[c];
      }
      f += g.M * a;
    }
    return found;
  };
  auto it = model.load_combinations.find(sid);
  if (it != model.load_combinations.end()) {
    for (const auto& [si, li] : it->second.terms) {
      if (model.load_combinations.count(li))
        throw InputError(it->second.where, "LOAD", sid, fmt::format("set {} is itself a LOAD combination", li));
      if (!add_simple(li, it->second.scale * si))
        throw InputError(it->second.where, "LOAD", sid, fmt::format("load set {} is not defined", li));
    }
  } else if (!add_simple(sid, 1.0)) {
    throw InputError(model.source + ": case control: LOAD " + std::to_string(sid) + " is not defined");
  }
  return f;
}

}  // namespace flexrom::core
