// rom::ReducedModel: coordinate bookkeeping and sparse views for the core solvers.
#include "flexrom/rom/reduced_model.h"

#include <algorithm>

namespace flexrom::rom {

long ReducedModel::count(Kind k) const {
  return std::count_if(coordinates.begin(), coordinates.end(), [k](const Coordinate& c) { return c.kind == k; });
}

std::vector<DofRef> ReducedModel::boundary_dofs() const {
  std::vector<DofRef> out;
  for (const auto& c : coordinates)
    if (c.kind == Kind::Boundary) out.push_back(c.dof);
  return out;
}

std::vector<int> ReducedModel::boundary_grids() const {
  std::vector<int> out;
  for (const auto& c : coordinates)
    if (c.kind == Kind::Boundary) out.push_back(c.dof.grid);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

core::DofMap ReducedModel::dof_map() const {
  std::vector<DofRef> d;
  d.reserve(coordinates.size());
  for (const auto& c : coordinates) d.push_back(c.dof);
  return core::DofMap(std::move(d));
}

long ReducedModel::output_row(const DofRef& d) const {
  auto it = std::find(output_dofs.begin(), output_dofs.end(), d);
  return it == output_dofs.end() ? -1 : long(it - output_dofs.begin());
}

Eigen::MatrixXd ReducedModel::interface_forces(const Eigen::MatrixXd& q, const Eigen::MatrixXd& qdd) const {
  Eigen::MatrixXd all = K * q;
  if (qdd.size()) all += M * qdd;
  Eigen::MatrixXd out(count(Kind::Boundary), q.cols());
  long row = 0;
  for (long k = 0; k < size(); ++k)
    if (coordinates[size_t(k)].kind == Kind::Boundary) out.row(row++) = all.row(k);
  return out;
}

core::StructuralMatrices ReducedModel::as_structural() const {
  core::StructuralMatrices s;
  s.gset = dof_map();
  s.K = K.sparseView();
  s.M = M.sparseView();
  return s;
}

}  // namespace flexrom::rom
