// Static validation of a Craig–Bampton model ([CB] §4.1–4.2, Eq. 3–4; METHODS.md §2).
#include "flexrom/rom/cb_validation.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "cb_partition.h"
#include "flexrom/core/errors.h"

namespace flexrom::rom {

namespace {

// u = R q of the reduced model held at `held`, loaded by f3 on the load grid's translations.
Eigen::Vector3d reduced_deflection(const ReducedModel& r, const std::vector<DofRef>& held, const Eigen::Vector3d& f3,
                                   int load_grid, std::string& message) {
  long row = r.output_row({load_grid, 1});
  if (row < 0) throw InputError(fmt::format("static check: GRID {} is not an output grid of the reduced model", load_grid));
  // f_r = Rᵀ f on the load grid's recovery rows; K_r on the coordinates not held.
  std::vector<long> free;
  long n_held = 0;
  for (long k = 0; k < r.size(); ++k) {
    const auto& co = r.coordinates[size_t(k)];
    bool is_held = co.kind == ReducedModel::Kind::Boundary && std::find(held.begin(), held.end(), co.dof) != held.end();
    n_held += is_held;
    if (!is_held) free.push_back(k);
  }
  if (n_held != long(held.size()))
    throw InputError("static check: every held DOF must be a boundary DOF of the reduced model");
  Eigen::VectorXd f_r = r.recovery.middleRows(row, 3).transpose() * f3;
  const long nf = long(free.size());
  Eigen::MatrixXd Kf(nf, nf);
  Eigen::VectorXd ff(nf);
  for (long i = 0; i < nf; ++i) {
    ff[i] = f_r[free[size_t(i)]];
    for (long j = 0; j < nf; ++j) Kf(i, j) = r.K(free[size_t(i)], free[size_t(j)]);
  }
  Eigen::LLT<Eigen::MatrixXd> llt(Kf);
  if (llt.info() != Eigen::Success) {
    message = "the reduced stiffness without the held DOFs is not positive definite";
    return Eigen::Vector3d::Zero();
  }
  Eigen::VectorXd qf = llt.solve(ff), q = Eigen::VectorXd::Zero(r.size());
  for (long i = 0; i < nf; ++i) q[free[size_t(i)]] = qf[i];
  return r.recovery.middleRows(row, 3) * q;
}

}  // namespace

std::vector<StaticCheck> check_static(const Component& c, const std::vector<const ReducedModel*>& models,
                                      const std::vector<DofRef>& held, const StaticCheckOptions& o) {
  // The load on the g-set: magnitude · direction on the grid's translations (its CD system).
  Eigen::Vector3d f3 = o.magnitude * o.direction.normalized();
  std::vector<DofRef> loaded = {{o.load_grid, 1}, {o.load_grid, 2}, {o.load_grid, 3}};
  std::vector<StaticCheck> out(models.size());

  // Full model, once for all reduced models: the held DOFs play the "boundary" of a partition.
  // The force's components at translations that are held (SPC, GRID PS, AUTOSPC, or the held
  // boundary) go straight into the supports, in the full model as in the reduced one (whose
  // recovery rows there are zero or held coordinates): only the others load the interior.
  Partition p = partition(c.a, held);
  std::vector<char> acts;
  Eigen::MatrixXd unit = interior_unit_loads(c, p, loaded, "static check: load", &acts);
  if (unit.cols() == 0)
    throw InputError(fmt::format("static check: a force at GRID {} does nothing: none of its translations is free "
                                 "(each is held by SPC, GRID PS or AUTOSPC, or is a held boundary DOF)",
                                 o.load_grid));
  Eigen::VectorXd f_acting(unit.cols());
  for (long k = 0, col = 0; k < 3; ++k)
    if (acts[size_t(k)]) f_acting[col++] = f3[k];
  core::Factorization factor;
  core::FactorizationSummary fs = factor.factorize(p.K_ii, o.factorization);
  if (!fs.ok) {
    for (auto& sc : out) sc.message = "the stiffness without the held DOFs is singular: they do not hold the component";
    return out;
  }
  Eigen::VectorXd u_f = factor.solve(Eigen::MatrixXd(unit * f_acting));
  Eigen::VectorXd u_a = Eigen::VectorXd::Zero(c.a.aset.size());
  for (long k = 0; k < p.n_interior(); ++k) u_a[p.interior[size_t(k)]] = u_f[k];
  Eigen::VectorXd u_g = c.a.T * u_a;
  Eigen::Vector3d d_full;
  for (int k = 0; k < 3; ++k) d_full[k] = u_g[c.g.gset.index(o.load_grid, k + 1)];

  for (size_t m = 0; m < models.size(); ++m) {
    StaticCheck& sc = out[m];
    sc.d_full = d_full;
    sc.d_red = reduced_deflection(*models[m], held, f3, o.load_grid, sc.message);
    if (!sc.message.empty()) continue;
    double df = d_full.norm();
    if (!(df > 0)) {
      sc.message = "the full model does not deflect at the load grid";
      continue;
    }
    sc.delta_d_percent = (df - sc.d_red.norm()) / df * 100;
    sc.ok = true;
  }
  return out;
}

StaticCheck check_static(const Component& c, const ReducedModel& r, const std::vector<DofRef>& held,
                         const StaticCheckOptions& o) {
  return check_static(c, std::vector<const ReducedModel*>{&r}, held, o).front();
}

ForceComparison compare_forces(const Eigen::Vector3d& f_full, const Eigen::Vector3d& f_red) {
  ForceComparison c;
  double nf = f_full.norm(), nr = f_red.norm();
  c.delta_f_percent = nf > 0 ? (nf - nr) / nf * 100 : 0;
  // atan2 of |a × b| and a·b keeps small angles accurate (acos loses them near 1).
  c.angle_deg = std::atan2(f_full.cross(f_red).norm(), f_full.dot(f_red)) * 180 / std::numbers::pi;
  return c;
}

}  // namespace flexrom::rom
