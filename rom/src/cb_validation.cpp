// Static validation of a Craig–Bampton model ([CB] §4.1–4.2, Eq. 3–4; METHODS.md §2).
#include "flexrom/rom/cb_validation.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "cb_partition.h"
#include "flexrom/core/errors.h"

namespace flexrom::rom {

StaticCheck check_static(const Component& c, const ReducedModel& r, const std::vector<DofRef>& boundary,
                         const StaticCheckOptions& o) {
  StaticCheck out;
  long row = r.output_row({o.load_grid, 1});
  if (row < 0) throw InputError(fmt::format("static check: GRID {} is not an output grid of the reduced model", o.load_grid));
  // The load on the g-set: magnitude · direction on the grid's translations (its CD system).
  Eigen::Vector3d f3 = o.magnitude * o.direction.normalized();
  std::vector<DofRef> loaded = {{o.load_grid, 1}, {o.load_grid, 2}, {o.load_grid, 3}};

  // Full model: u_i = K_ii⁻¹ f_i, boundary held.
  Partition p = partition(c.a, boundary);
  Eigen::MatrixXd F_i = Eigen::MatrixXd::Zero(p.n_interior(), 1);
  Eigen::MatrixXd unit = interior_unit_loads(c, p, loaded);
  if (unit.cols() != 3) throw InputError(fmt::format("static check: GRID {} is a boundary grid; load an interior grid", o.load_grid));
  F_i = unit * f3;
  core::Factorization factor;
  core::FactorizationSummary fs = factor.factorize(p.K_ii, o.factorization);
  if (!fs.ok) {
    out.message = "K_ii is singular: the boundary does not hold the component";
    return out;
  }
  Eigen::VectorXd u_i = factor.solve(F_i);
  Eigen::VectorXd u_a = Eigen::VectorXd::Zero(c.a.aset.size());
  for (long k = 0; k < p.n_interior(); ++k) u_a[p.interior[size_t(k)]] = u_i[k];
  Eigen::VectorXd u_g = c.a.T * u_a;
  for (int k = 0; k < 3; ++k) out.d_full[k] = u_g[c.g.gset.index(o.load_grid, k + 1)];

  // Reduced model: f_r = Rᵀ f on the load grid's recovery rows; boundary coordinates held, the
  // modal block of K_r is diagonal.
  Eigen::VectorXd f_r = r.recovery.middleRows(row, 3).transpose() * f3;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(r.size());
  for (long k = 0; k < r.size(); ++k) {
    bool held = r.coordinates[size_t(k)].kind == ReducedModel::Kind::Boundary &&
                std::find(boundary.begin(), boundary.end(), r.coordinates[size_t(k)].dof) != boundary.end();
    if (held) continue;
    if (r.coordinates[size_t(k)].kind == ReducedModel::Kind::Boundary)
      throw InputError("static check: every boundary DOF of the reduced model must be held");
    q[k] = f_r[k] / r.K(k, k);
  }
  out.d_red = r.recovery.middleRows(row, 3) * q;
  double df = out.d_full.norm();
  if (!(df > 0)) {
    out.message = "the full model does not deflect at the load grid";
    return out;
  }
  out.delta_d_percent = (df - out.d_red.norm()) / df * 100;
  out.ok = true;
  return out;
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
