// HDF5 writer and reader of rom::ReducedModel (schema in reduced_model.h).
#include <fmt/format.h>
#include <hdf5.h>

#include "flexrom/core/errors.h"
#include "flexrom/core/hdf5_io.h"
#include "flexrom/rom/reduced_model.h"

namespace flexrom::rom {

namespace {
constexpr const char* kFormat = "flexrom reduced model 1";

Eigen::VectorXd as_vector(const Eigen::MatrixXd& m) { return Eigen::Map<const Eigen::VectorXd>(m.data(), m.size()); }
}  // namespace

void write_reduced_model(const ReducedModel& r, const std::string& path) {
  core::H5Writer h5(path);
  for (const char* g : {"/reduced", "/recovery", "/grids", "/modes"}) h5.group(g);
  h5.write("/reduced/K", r.K);
  h5.write("/reduced/M", r.M);
  std::vector<long> kind, id, comp;
  for (const auto& c : r.coordinates) {
    kind.push_back(long(c.kind));
    id.push_back(c.dof.grid);
    comp.push_back(c.dof.component);
  }
  h5.write("/reduced/kind", kind);
  h5.write("/reduced/id", id);
  h5.write("/reduced/component", comp);
  std::vector<long> onode, ocomp;
  for (const auto& d : r.output_dofs) {
    onode.push_back(d.grid);
    ocomp.push_back(d.component);
  }
  h5.write("/recovery/matrix", r.recovery.rows() ? r.recovery : Eigen::MatrixXd(0, r.size()));
  h5.write("/recovery/node_id", onode);
  h5.write("/recovery/component", ocomp);
  std::vector<long> gid, gcd;
  Eigen::MatrixXd gx(long(r.grids.size()), 3);
  long k = 0;
  for (const auto& [g, info] : r.grids) {
    gid.push_back(g);
    gcd.push_back(info.cd);
    gx.row(k++) = info.x.transpose();
  }
  h5.write("/grids/id", gid);
  h5.write("/grids/cd", gcd);
  h5.write("/grids/x", gx);
  h5.write("/modes/fixed_interface_hz", r.fixed_interface_hz);
  h5.write("/modes/residual_hz", r.residual_hz);
  h5.write("/modes/orthogonal_hz", r.orthogonal_hz);
  if (r.orthogonal_basis.size()) h5.write("/modes/orthogonal_basis", r.orthogonal_basis);
  h5.attribute("/", "format", kFormat);
  for (const auto& [key, value] : r.provenance) h5.attribute("/", key, value);
  h5.commit();
}

bool is_reduced_model_file(const std::string& path) {
  if (H5Fis_hdf5(path.c_str()) <= 0) return false;
  try {
    core::H5Reader h5(path);
    return h5.string_attribute("/", "format") == kFormat;
  } catch (const std::exception&) {
    return false;
  }
}

ReducedModel read_reduced_model(const std::string& path) {
  if (!is_reduced_model_file(path))
    throw InputError(fmt::format("{}: not a flexrom reduced model (no format attribute '{}')", path, kFormat));
  core::H5Reader h5(path);
  ReducedModel r;
  r.K = h5.matrix("/reduced/K");
  r.M = h5.matrix("/reduced/M");
  auto kind = h5.integers("/reduced/kind"), id = h5.integers("/reduced/id"), comp = h5.integers("/reduced/component");
  long n = r.K.rows();
  if (r.K.cols() != n || r.M.rows() != n || r.M.cols() != n || long(kind.size()) != n || long(id.size()) != n ||
      long(comp.size()) != n)
    throw InputError(fmt::format("{}: /reduced: K, M, kind, id and component do not agree in size", path));
  for (long i = 0; i < n; ++i) {
    if (kind[size_t(i)] < 0 || kind[size_t(i)] > 2)
      throw InputError(fmt::format("{}: /reduced/kind[{}] = {} is not 0, 1 or 2", path, i, kind[size_t(i)]));
    r.coordinates.push_back({ReducedModel::Kind(kind[size_t(i)]), DofRef{int(id[size_t(i)]), int(comp[size_t(i)])}});
  }
  auto onode = h5.integers("/recovery/node_id"), ocomp = h5.integers("/recovery/component");
  for (size_t i = 0; i < onode.size(); ++i) r.output_dofs.push_back({int(onode[i]), int(ocomp[i])});
  r.recovery = h5.matrix("/recovery/matrix");
  if (onode.empty()) r.recovery.resize(0, n);
  if (r.recovery.rows() != long(onode.size()) || (!onode.empty() && r.recovery.cols() != n))
    throw InputError(fmt::format("{}: /recovery/matrix does not match /recovery/node_id and the reduced size", path));
  auto gid = h5.integers("/grids/id"), gcd = h5.integers("/grids/cd");
  Eigen::MatrixXd gx = h5.matrix("/grids/x");
  for (size_t i = 0; i < gid.size(); ++i) r.grids[int(gid[i])] = {gx.row(long(i)).transpose(), int(gcd[i])};
  r.fixed_interface_hz = as_vector(h5.matrix("/modes/fixed_interface_hz"));
  r.residual_hz = as_vector(h5.matrix("/modes/residual_hz"));
  r.orthogonal_hz = as_vector(h5.matrix("/modes/orthogonal_hz"));
  if (h5.exists("/modes/orthogonal_basis")) r.orthogonal_basis = h5.matrix("/modes/orthogonal_basis");
  for (const char* key : {"source", "producer", "method", "boundary_dofs", "fixed_interface_modes",
                          "residual_vectors", "created"})
    try {
      r.provenance[key] = h5.string_attribute("/", key);
    } catch (const std::exception&) {
    }
  return r;
}

}  // namespace flexrom::rom
