// Boundary/interior partition, unit loads and recovery rows for the Craig–Bampton reduction.
#include "cb_partition.h"

#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "flexrom/core/errors.h"

namespace flexrom::rom {

using core::SparseMatrix;
using RowMajorSparse = Eigen::SparseMatrix<double, Eigen::RowMajor, long>;

namespace {

// Selection matrix S (n × idx.size()) with S(idx[k], k) = 1, so that Sᵀ A S picks a block.
SparseMatrix selection(long n, const std::vector<long>& idx) {
  std::vector<Eigen::Triplet<double, long>> t;
  t.reserve(idx.size());
  for (size_t k = 0; k < idx.size(); ++k) t.emplace_back(idx[k], long(k), 1.0);
  SparseMatrix S(n, long(idx.size()));
  S.setFromTriplets(t.begin(), t.end());
  return S;
}

}  // namespace

Partition partition(const core::ReducedSystem& a, const std::vector<DofRef>& boundary) {
  Partition p;
  const long n = a.aset.size();
  p.is_boundary.assign(size_t(n), 0);
  for (const auto& d : boundary) {
    long i = a.aset.index(d);
    if (i < 0)
      throw InputError(fmt::format("boundary DOF GRID {} component {} is not an independent DOF of the component "
                                   "(constrained by SPC or AUTOSPC, dependent on an RBE2/RBE3, or not in the model)",
                                   d.grid, d.component));
    p.is_boundary[size_t(i)] = 1;
  }
  p.position.assign(size_t(n), -1);
  for (long i = 0; i < n; ++i) {
    auto& list = p.is_boundary[size_t(i)] ? p.boundary : p.interior;
    p.position[size_t(i)] = long(list.size());
    list.push_back(i);
  }
  if (p.interior.empty()) throw InputError("every DOF of the component is a boundary DOF: nothing to reduce");
  SparseMatrix Sb = selection(n, p.boundary), Si = selection(n, p.interior);
  SparseMatrix KSi = a.K * Si, MSi = a.M * Si;
  p.K_ii = Si.transpose() * KSi;
  p.M_ii = Si.transpose() * MSi;
  p.K_ib = SparseMatrix(KSi.transpose() * Sb);
  p.M_ib = SparseMatrix(MSi.transpose() * Sb);
  p.K_bb = Eigen::MatrixXd(Sb.transpose() * (a.K * Sb));
  p.M_bb = Eigen::MatrixXd(Sb.transpose() * (a.M * Sb));
  return p;
}

Eigen::MatrixXd interior_unit_loads(const Component& c, const Partition& p, const std::vector<DofRef>& dofs,
                                    const std::string& what, std::vector<char>* loaded) {
  RowMajorSparse T = c.a.T;
  std::vector<Eigen::VectorXd> cols;
  if (loaded) loaded->assign(dofs.size(), 0);
  for (size_t k = 0; k < dofs.size(); ++k) {
    const DofRef& d = dofs[k];
    long gi = c.g.gset.index(d);
    if (gi < 0) throw InputError(fmt::format("{} GRID {} component {} is not in the model", what, d.grid, d.component));
    Eigen::VectorXd f = Eigen::VectorXd::Zero(p.n_interior());
    bool any = false, on_boundary = false;
    for (RowMajorSparse::InnerIterator it(T, gi); it; ++it) {
      long ai = it.col();
      if (p.is_boundary[size_t(ai)]) {
        on_boundary = true;
      } else {
        f[p.position[size_t(ai)]] += it.value();
        any = true;
      }
    }
    if (!any && !on_boundary && !loaded)
      throw InputError(fmt::format("{} GRID {} component {} is {}: a load there does nothing", what, d.grid,
                                   d.component, not_independent_because(c, d)));
    if (any) cols.push_back(f);
    if (any && loaded) (*loaded)[k] = 1;
  }
  Eigen::MatrixXd F(p.n_interior(), long(cols.size()));
  for (size_t k = 0; k < cols.size(); ++k) F.col(long(k)) = cols[k];
  return F;
}

void grid_status(const Component& c, const Partition& p, ReducedModel& r) {
  using S = ReducedModel::DofStatus;
  RowMajorSparse T = c.a.T;
  const std::set<DofRef> autospc(c.a.summary.autospc.begin(), c.a.summary.autospc.end());
  for (auto& [grid, info] : r.grids)
    for (int k = 1; k <= 6; ++k) {
      S& s = info.status[size_t(k - 1)];
      long ai = c.a.aset.index(grid, k), gi = c.g.gset.index(grid, k);
      if (ai >= 0)
        s = p.is_boundary[size_t(ai)] ? S::Boundary : S::Condensed;
      else if (gi < 0)
        s = S::Unknown;
      else if (autospc.count({grid, k}))
        s = S::Singular;
      else  // dependent on an RBE2/RBE3 (a row of T) or held by SPC/PS (a zero row)
        s = T.row(gi).nonZeros() > 0 ? S::Condensed : S::Held;
    }
}

void recovery_rows(const Component& c, const Partition& p, const Eigen::MatrixXd& psi, const Eigen::MatrixXd& phi_all,
                   const std::vector<int>& grids, ReducedModel& r) {
  RowMajorSparse T = c.a.T;
  const long nb = p.n_boundary(), nm = phi_all.cols();
  std::vector<int> sorted = grids;
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  r.output_dofs.clear();
  for (int g : sorted) {
    if (c.g.gset.index(g, 1) < 0) throw InputError(fmt::format("output GRID {} is not in the model", g));
    for (int k = 1; k <= 6; ++k) r.output_dofs.push_back({g, k});
  }
  r.recovery = Eigen::MatrixXd::Zero(long(r.output_dofs.size()), nb + nm);
  for (size_t row = 0; row < r.output_dofs.size(); ++row) {
    long gi = c.g.gset.index(r.output_dofs[row]);
    for (RowMajorSparse::InnerIterator it(T, gi); it; ++it) {
      long ai = it.col(), pos = p.position[size_t(ai)];
      if (p.is_boundary[size_t(ai)]) {
        r.recovery(long(row), pos) += it.value();
      } else {
        r.recovery.row(long(row)).head(nb) += it.value() * psi.row(pos);
        r.recovery.row(long(row)).tail(nm) += it.value() * phi_all.row(pos);
      }
    }
  }
}

}  // namespace flexrom::rom
