// HDF5 writer and reader of rom::ReducedModel (schema in reduced_model.h).
#include <fmt/format.h>
#include <hdf5.h>

#include <filesystem>
#include <limits>

#include "flexrom/core/errors.h"
#include "flexrom/core/hdf5_io.h"
#include "flexrom/rom/reduced_model.h"

namespace flexrom::rom {

namespace {
constexpr const char* kFormat = "flexrom reduced model 1";

Eigen::VectorXd as_vector(const Eigen::MatrixXd& m) { return Eigen::Map<const Eigen::VectorXd>(m.data(), m.size()); }

using DofStatus = ReducedModel::DofStatus;

// /grids/dof_status, or (a file written before it) the status inferred from what the file has:
// a boundary coordinate is Boundary; a grid with recovery rows has a zero row where the
// component held the DOF (T's row is zero) and a non-zero one where it condensed it.
void read_dof_status(const core::H5Reader& h5, const std::string& path, const std::vector<long>& gid, ReducedModel& r) {
  if (h5.exists("/grids/dof_status")) {
    auto st = h5.integers("/grids/dof_status");
    if (st.size() != 6 * gid.size())
      throw InputError(fmt::format("{}: /grids/dof_status has {} entries, not 6 per grid ({})", path, st.size(),
                                   6 * gid.size()));
    for (size_t i = 0; i < gid.size(); ++i)
      for (size_t k = 0; k < 6; ++k) {
        long v = st[6 * i + k];
        if (v < -1 || v > 3)
          throw InputError(fmt::format("{}: /grids/dof_status[{}] = {} is not -1, 0, 1, 2 or 3", path, 6 * i + k, v));
        r.grids[int(gid[i])].status[k] = DofStatus(v);
      }
    return;
  }
  for (auto& [id, info] : r.grids)
    for (int k = 1; k <= 6; ++k) {
      long row = r.output_row({id, k});
      if (row >= 0) info.status[size_t(k - 1)] = r.recovery.row(row).any() ? DofStatus::Condensed : DofStatus::Held;
    }
  for (const auto& c : r.coordinates)
    if (c.kind == ReducedModel::Kind::Boundary && r.grids.count(c.dof.grid) && c.dof.component >= 1 &&
        c.dof.component <= 6)
      r.grids[c.dof.grid].status[size_t(c.dof.component - 1)] = DofStatus::Boundary;
}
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
  std::vector<long> gid, gcd, gstatus;
  Eigen::MatrixXd gx(long(r.grids.size()), 3);
  long k = 0;
  for (const auto& [g, info] : r.grids) {
    gid.push_back(g);
    gcd.push_back(info.cd);
    gx.row(k++) = info.x.transpose();
    for (DofStatus st : info.status) gstatus.push_back(long(st));
  }
  h5.write("/grids/id", gid);
  h5.write("/grids/cd", gcd);
  h5.write("/grids/x", gx);
  h5.write("/grids/dof_status", gstatus);
  h5.write("/modes/fixed_interface_hz", r.fixed_interface_hz);
  h5.write("/modes/residual_hz", r.residual_hz);
  h5.write("/modes/orthogonal_hz", r.orthogonal_hz);
  if (r.orthogonal_basis.size()) h5.write("/modes/orthogonal_basis", r.orthogonal_basis);
  h5.attribute("/", "format", kFormat);
  for (const auto& [key, value] : r.provenance) h5.attribute("/", key, value);
  h5.commit();
}

bool is_reduced_model_file(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // no HDF5 diagnostics on stderr for a non-HDF5 file
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec) || H5Fis_hdf5(path.c_str()) <= 0) return false;
  try {
    core::H5Reader h5(path);
    return h5.string_attribute("/", "format") == kFormat;
  } catch (const std::exception&) {
    return false;
  }
}

// Every dataset is checked against the others before it is used (sizes, finite values, ids in
// range), so a damaged or hand-made file is an InputError naming the file and the dataset.
ReducedModel read_reduced_model(const std::string& path) {
  if (!is_reduced_model_file(path)) {
    core::H5Reader probe(path);  // cannot open / not HDF5: its own message
    throw InputError(fmt::format("{}: not a flexrom reduced model (no format attribute '{}')", path, kFormat));
  }
  core::H5Reader h5(path);
  ReducedModel r;
  auto finite = [&](const Eigen::MatrixXd& a, const char* name) {
    if (!a.allFinite()) throw InputError(fmt::format("{}: {} has a NaN or infinite entry", path, name));
  };
  r.K = h5.matrix("/reduced/K");
  r.M = h5.matrix("/reduced/M");
  finite(r.K, "/reduced/K");
  finite(r.M, "/reduced/M");
  auto kind = h5.integers("/reduced/kind"), id = h5.integers("/reduced/id"), comp = h5.integers("/reduced/component");
  long n = r.K.rows();
  if (r.K.cols() != n || r.M.rows() != n || r.M.cols() != n || long(kind.size()) != n || long(id.size()) != n ||
      long(comp.size()) != n)
    throw InputError(fmt::format("{}: /reduced: K, M, kind, id and component do not agree in size", path));
  if (n == 0) throw InputError(fmt::format("{}: /reduced: the reduced model has no coordinates", path));
  // symmetric to round-off of the products that formed them (|a_ij - a_ji| <= 1e-8 max|a|)
  for (auto [a, name] : {std::pair{&r.K, "/reduced/K"}, std::pair{&r.M, "/reduced/M"}})
    if ((*a - a->transpose()).cwiseAbs().maxCoeff() > 1e-8 * std::max(1e-300, a->cwiseAbs().maxCoeff()))
      throw InputError(fmt::format("{}: {} is not symmetric", path, name));
  auto valid_id = [](long v) { return v >= 1 && v <= std::numeric_limits<int>::max(); };
  for (long i = 0; i < n; ++i) {
    const size_t k = size_t(i);
    if (kind[k] < 0 || kind[k] > 2)
      throw InputError(fmt::format("{}: /reduced/kind[{}] = {} is not 0, 1 or 2", path, i, kind[k]));
    if (!valid_id(id[k])) throw InputError(fmt::format("{}: /reduced/id[{}] = {} is not a valid id", path, i, id[k]));
    if (comp[k] < 0 || comp[k] > 6)
      throw InputError(fmt::format("{}: /reduced/component[{}] = {} is not 0 to 6", path, i, comp[k]));
    r.coordinates.push_back({ReducedModel::Kind(kind[k]), DofRef{int(id[k]), int(comp[k])}});
  }
  auto onode = h5.integers("/recovery/node_id"), ocomp = h5.integers("/recovery/component");
  if (onode.size() != ocomp.size())
    throw InputError(fmt::format("{}: /recovery/node_id and /recovery/component differ in length", path));
  for (size_t i = 0; i < onode.size(); ++i) {
    if (!valid_id(onode[i]) || ocomp[i] < 0 || ocomp[i] > 6)
      throw InputError(fmt::format("{}: /recovery row {}: GRID {} component {} is not a valid DOF", path, i, onode[i],
                                   ocomp[i]));
    r.output_dofs.push_back({int(onode[i]), int(ocomp[i])});
  }
  r.recovery = h5.matrix("/recovery/matrix");
  finite(r.recovery, "/recovery/matrix");
  if (onode.empty()) r.recovery.resize(0, n);
  if (r.recovery.rows() != long(onode.size()) || (!onode.empty() && r.recovery.cols() != n))
    throw InputError(fmt::format("{}: /recovery/matrix does not match /recovery/node_id and the reduced size", path));
  auto gid = h5.integers("/grids/id"), gcd = h5.integers("/grids/cd");
  Eigen::MatrixXd gx = h5.matrix("/grids/x");
  finite(gx, "/grids/x");
  if (gcd.size() != gid.size() || gx.rows() != long(gid.size()) || (gx.rows() > 0 && gx.cols() != 3))
    throw InputError(fmt::format("{}: /grids: id ({}), cd ({}) and x ({} x {}) do not agree", path, gid.size(),
                                 gcd.size(), gx.rows(), gx.cols()));
  for (size_t i = 0; i < gid.size(); ++i) {
    if (!valid_id(gid[i]) || gcd[i] < 0 || gcd[i] > std::numeric_limits<int>::max())
      throw InputError(fmt::format("{}: /grids row {}: GRID {} CD {} is not valid", path, i, gid[i], gcd[i]));
    if (!r.grids.emplace(int(gid[i]), ReducedModel::GridInfo{gx.row(long(i)).transpose(), int(gcd[i])}).second)
      throw InputError(fmt::format("{}: /grids/id: GRID {} appears twice", path, gid[i]));
  }
  for (const auto& c : r.coordinates)
    if (c.kind == ReducedModel::Kind::Boundary && !r.grids.count(c.dof.grid))
      throw InputError(fmt::format("{}: boundary GRID {} is not in /grids", path, c.dof.grid));
  read_dof_status(h5, path, gid, r);
  r.fixed_interface_hz = as_vector(h5.matrix("/modes/fixed_interface_hz"));
  r.residual_hz = as_vector(h5.matrix("/modes/residual_hz"));
  r.orthogonal_hz = as_vector(h5.matrix("/modes/orthogonal_hz"));
  if (h5.exists("/modes/orthogonal_basis")) r.orthogonal_basis = h5.matrix("/modes/orthogonal_basis");
  for (const char* key : {"source", "producer", "method", "boundary_dofs", "fixed_interface_modes",
                          "residual_vectors", "created"})
    if (h5.has_attribute("/", key)) r.provenance[key] = h5.string_attribute("/", key);
  return r;
}

}  // namespace flexrom::rom
