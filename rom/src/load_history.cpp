// Load histories: block-wise transfer of a surface series with per-step conservation checks
// (load_history.h).
#include "flexrom/rom/load_history.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "flexrom/core/errors.h"
#include "flexrom/core/hdf5_io.h"

namespace flexrom::rom {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

}  // namespace

void HistoryOptions::validate() const {
  if (!reference_point.allFinite())
    throw InputError("load transfer: reference point is not finite");
  if (block_steps < 1)
    throw InputError(fmt::format("load transfer: block_steps must be >= 1 (got {})", block_steps));
}

HistorySummary transfer_history(SurfaceSeries& in, const StructuralNodes& nodes,
                                const TransferOptions& topt, const HistoryOptions& opt,
                                const std::string& output) {
  opt.validate();
  HistorySummary S;
  const SurfaceGeometry& g = in.geometry();
  const long m = g.size(), n = nodes.size(), steps = in.steps();
  S.steps = steps;
  S.nodes = n;
  S.cells = m;

  auto t0 = Clock::now();
  TransferMatrix T = LoadTransfer(topt).build(nodes, g.centre);
  S.transfer = T.summary;
  S.build_seconds = since(t0);
  t0 = Clock::now();
  Eigen::MatrixXd G = T.pressure_operator(g);
  T.release();

  // Surface-side checks (METHODS.md §5): with v_A = −S_A n_A restricted to the transferred
  // components, the cell force is P_A = p_A v_A, so per step
  //   F = Σ p_A v_A,  M_q = Σ p_A (r_A − q) × v_A,  scales Σ |p_A||v_A| and Σ |p_A||r_A − q||v_A|
  // are rows of a small operator C applied to the block. C is appended to G, so that the transfer
  // and the surface-side sums are one product (9 more rows on 3n) over one pass through the block.
  const Eigen::RowVector3d q = opt.reference_point.transpose();
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(9, m);  // rows: F(3), M(3), dropped F(3)
  Eigen::MatrixXd Cs(2, m);                         // scales, applied to |p|
  for (long A = 0; A < m; ++A) {
    Eigen::Vector3d v = -g.area(A) * g.normal.row(A).transpose(), va = v,
                    vd = Eigen::Vector3d::Zero();
    for (int d = 0; d < 3; ++d)
      if (!topt.components[size_t(d)]) {
        vd(d) = v(d);
        va(d) = 0;
      }
    Eigen::Vector3d arm = (g.centre.row(A) - q).transpose();
    C.block<3, 1>(0, A) = va;
    C.block<3, 1>(3, A) = arm.cross(va);
    C.block<3, 1>(6, A) = vd;
    Cs(0, A) = va.norm();
    Cs(1, A) = arm.norm() * va.norm();
  }
  MatrixX3 arms = nodes.xyz.rowwise() - q;
  const long nr = 3 * n;
  Eigen::MatrixXd Gx(nr + 9, m);
  Gx.topRows(nr) = G;
  Gx.bottomRows(9) = C;
  G.resize(0, 0);
  C.resize(0, 0);
  S.operator_seconds = since(t0);

  core::H5Writer h5(output);
  h5.group("/nodes");
  h5.write("/nodes/id", nodes.id);
  h5.write("/nodes/xyz", Eigen::MatrixXd(nodes.xyz));
  h5.write("/time", Eigen::VectorXd(in.times()));
  h5.group("/loads");
  const long chunk = std::clamp<long>(opt.block_steps, 1, std::max<long>(1, steps));
  for (const char* name : {"/loads/fx", "/loads/fy", "/loads/fz"})
    h5.create_chunked(name, {steps, n}, chunk);
  h5.attribute("/loads", "meaning",
               "force on node j (column) at time step i (row), in the model's force unit");

  Eigen::MatrixXd fs(steps, 3), fn(steps, 3), ms(steps, 3), mn(steps, 3), fd(steps, 3);
  Eigen::VectorXd ef(steps), em(steps);
  Eigen::MatrixXd p, F;
  Eigen::Matrix2Xd Sp;
  for (long s0 = 0; s0 < steps; s0 += opt.block_steps) {
    const long nb = std::min(opt.block_steps, steps - s0);
    t0 = Clock::now();
    in.read(s0, nb, p);
    S.read_seconds += since(t0);
    t0 = Clock::now();
    F = apply_pressure_operator(Gx, p);  // (3n + 9) × nb: node forces, then F, M, dropped F
    S.apply_seconds += since(t0);
    t0 = Clock::now();
    Sp.resize(2, nb);
    for (long s = 0; s < nb; ++s) {
      double a = 0, b = 0;
      const double* ps = p.col(s).data();
      for (long A = 0; A < m; ++A) {
        const double v = std::abs(ps[A]);
        a += v * Cs(0, A);
        b += v * Cs(1, A);
      }
      Sp(0, s) = a;
      Sp(1, s) = b;
    }
    for (long s = 0; s < nb; ++s) {
      const long i = s0 + s;
      Eigen::Vector3d Fn, Mn = Eigen::Vector3d::Zero();
      for (int d = 0; d < 3; ++d) Fn(d) = F.col(s).segment(d * n, n).sum();
      for (long j = 0; j < n; ++j) {
        Eigen::Vector3d fj(F(j, s), F(n + j, s), F(2 * n + j, s));
        Mn += arms.row(j).transpose().cross(fj);
      }
      Eigen::Vector3d Fc = F.col(s).segment<3>(nr), Mc = F.col(s).segment<3>(nr + 3);
      fs.row(i) = Fc.transpose();
      fn.row(i) = Fn.transpose();
      ms.row(i) = Mc.transpose();
      mn.row(i) = Mn.transpose();
      fd.row(i) = F.col(s).segment<3>(nr + 6).transpose();
      double sf = Sp(0, s), sm = Sp(1, s);
      ef(i) = sf > 0 ? (Fn - Fc).norm() / sf : (Fn - Fc).norm();
      em(i) = sm > 0 ? (Mn - Mc).norm() / sm : (Mn - Mc).norm();
      if (ef(i) > S.max_force_error || i == 0) {
        S.max_force_error = ef(i);
        S.worst_force_step = i;
      }
      if (em(i) > S.max_moment_error || i == 0) {
        S.max_moment_error = em(i);
        S.worst_moment_step = i;
      }
      if (Fc.norm() > 1e-9 * sf && sf > 0)
        S.max_force_error_vs_resultant =
            std::max(S.max_force_error_vs_resultant, (Fn - Fc).norm() / Fc.norm());
      S.max_dropped_force = S.max_dropped_force.cwiseMax(fd.row(i).transpose().cwiseAbs());
    }
    S.check_seconds += since(t0);
    t0 = Clock::now();
    for (int d = 0; d < 3; ++d) {
      Eigen::MatrixXd blk = F.middleRows(d * n, n);  // n × nb column-major = nb × n row-major
      static const char* names[] = {"/loads/fx", "/loads/fy", "/loads/fz"};
      h5.write_block(names[d], s0, nb, blk.data());
    }
    S.write_seconds += since(t0);
    if (opt.progress) opt.progress(s0 + nb, steps);
  }
  if (!(std::isfinite(S.max_force_error) && std::isfinite(S.max_moment_error)))
    throw NumericalError(
        "load transfer: the conservation check is not finite (NaN in the transfer)");

  t0 = Clock::now();
  h5.group("/checks");
  h5.write("/checks/reference_point", Eigen::VectorXd(opt.reference_point));
  h5.write("/checks/force_surface", fs);
  h5.write("/checks/force_nodes", fn);
  h5.write("/checks/moment_surface", ms);
  h5.write("/checks/moment_nodes", mn);
  h5.write("/checks/force_dropped", fd);
  h5.write("/checks/force_error", ef);
  h5.write("/checks/moment_error", em);
  h5.attribute("/checks", "force_error",
               "|F_nodes - F_surface| / sum_A |P_A| (transferred components)");
  h5.attribute("/checks", "moment_error",
               "|M_nodes - M_surface| / sum_A |r_A - q| |P_A| about q = reference_point");
  h5.attribute("/", "producer", "flexrom transfer");
  h5.attribute("/", "method", S.transfer.method);
  h5.attribute("/", "ej", topt.ej);
  h5.attribute("/", "k", topt.k);
  std::string comps;
  for (int d = 0; d < 3; ++d)
    if (topt.components[size_t(d)]) comps += "xyz"[d];
  h5.attribute("/", "components", comps);
  h5.attribute("/", "source", in.describe());
  for (const auto& [k, v] : in.attributes()) h5.attribute("/", k, v);
  h5.commit();
  S.write_seconds += since(t0);
  return S;
}

LoadHistory read_load_history(const std::string& path) {
  core::H5Reader h5(path);
  LoadHistory L;
  L.nodes.id = h5.integers("/nodes/id");
  L.nodes.xyz = h5.matrix("/nodes/xyz");
  L.time = h5.matrix("/time").col(0);
  L.fx = h5.matrix("/loads/fx");
  L.fy = h5.matrix("/loads/fy");
  L.fz = h5.matrix("/loads/fz");
  L.reference_point = h5.matrix("/checks/reference_point").col(0);
  L.force_surface = h5.matrix("/checks/force_surface");
  L.force_nodes = h5.matrix("/checks/force_nodes");
  L.moment_surface = h5.matrix("/checks/moment_surface");
  L.moment_nodes = h5.matrix("/checks/moment_nodes");
  L.force_error = h5.matrix("/checks/force_error").col(0);
  L.moment_error = h5.matrix("/checks/moment_error").col(0);
  return L;
}

}  // namespace flexrom::rom
