// rom::LoadTransfer: spring–beam force equivalence, nearest node, RBF (load_transfer.h).
#include "flexrom/rom/load_transfer.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <vector>

namespace flexrom::rom {

namespace {

constexpr const char* kAxis = "xyz";

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Centred node coordinates and their RMS distance from the centroid (1 for a single point).
struct Frame {
  Eigen::RowVector3d centroid;
  double length = 1;
};

Frame node_frame(const StructuralNodes& nodes) {
  Frame f;
  f.centroid = nodes.xyz.colwise().mean();
  double rms = std::sqrt((nodes.xyz.rowwise() - f.centroid).rowwise().squaredNorm().mean());
  f.length = rms > 0 ? rms : 1.0;
  return f;
}

}  // namespace

void TransferOptions::validate() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(ej))
    throw InputError(fmt::format("load transfer: EJ must be positive and finite (got {})", ej));
  if (!positive(k))
    throw InputError(fmt::format("load transfer: k must be positive and finite (got {})", k));
  if (!(std::isfinite(rbf_radius) && rbf_radius >= 0))
    throw InputError(fmt::format("load transfer: rbf_radius must be >= 0 (got {})", rbf_radius));
  if (!(collinear_tolerance > 0 && collinear_tolerance < 1))
    throw InputError(fmt::format("load transfer: collinear_tolerance must be in (0, 1) (got {})",
                                 collinear_tolerance));
  if (!components[0] && !components[1] && !components[2])
    throw InputError("load transfer: no force component selected");
}

std::string to_string(TransferOptions::Method m) {
  switch (m) {
    case TransferOptions::Method::SpringBeam:
      return "spring_beam";
    case TransferOptions::Method::Nearest:
      return "nearest";
    case TransferOptions::Method::Rbf:
      return "rbf";
  }
  return "?";
}

TransferOptions::Method parse_method(const std::string& s) {
  if (s == "spring_beam" || s == "spring-beam") return TransferOptions::Method::SpringBeam;
  if (s == "nearest") return TransferOptions::Method::Nearest;
  if (s == "rbf") return TransferOptions::Method::Rbf;
  throw InputError("load transfer: method '" + s + "' is not one of spring_beam, nearest, rbf");
}

TransferOptions::Kernel parse_kernel(const std::string& s) {
  if (s == "imq" || s == "inverse_multiquadric")
    return TransferOptions::Kernel::InverseMultiquadric;
  if (s == "tps" || s == "thin_plate") return TransferOptions::Kernel::ThinPlate;
  throw InputError("load transfer: RBF kernel '" + s + "' is not one of imq, tps");
}

MatrixX3 TransferMatrix::apply(const MatrixX3& cell_forces) const {
  if (cell_forces.rows() != cells_)
    throw std::invalid_argument(fmt::format("TransferMatrix::apply: {} cell forces for {} cells",
                                            cell_forces.rows(), cells_));
  MatrixX3 f = MatrixX3::Zero(nodes_, 3);
  for (int d = 0; d < 3; ++d)
    if (active(d)) f.col(d).noalias() = t_[size_t(d)] * cell_forces.col(d);
  return f;
}

// G_d(j, A) = −T_d(j, A) S_A n_A,d, so that Σ_A G_d(j, A) p_A = Σ_A T_d(j, A) P_A,d with the cell
// force P_A = −p_A S_A n_A (METHODS.md §5).
Eigen::MatrixXd TransferMatrix::pressure_operator(const SurfaceGeometry& g) const {
  if (g.size() != cells_)
    throw std::invalid_argument(
        fmt::format("pressure_operator: geometry has {} cells, the transfer {}", g.size(), cells_));
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(3 * nodes_, cells_);
  for (int d = 0; d < 3; ++d) {
    if (!active(d)) continue;
    if (t_[size_t(d)].size() == 0) throw std::logic_error("pressure_operator after release()");
    Eigen::VectorXd s = -(g.area.array() * g.normal.col(d).array()).matrix();
    G.middleRows(d * nodes_, nodes_).noalias() = t_[size_t(d)] * s.asDiagonal();
  }
  return G;
}

Eigen::MatrixXd apply_pressure_operator(const Eigen::MatrixXd& g, const Eigen::MatrixXd& pressure) {
  Eigen::MatrixXd f(g.rows(), pressure.cols());
  f.noalias() = g * pressure;  // dgemm (EIGEN_USE_BLAS)
  return f;
}

LoadTransfer::LoadTransfer(const TransferOptions& options) : options_(options) {
  options_.validate();
}

namespace {

// Spread of the nodes perpendicular to component d (in the (a, b) plane of the other two axes),
// relative to their overall size: the smaller singular value of the centred (a, b) coordinates over
// the largest singular value of the centred 3-D coordinates. 0 for collinear nodes.
double planar_spread(const StructuralNodes& nodes, int d) {
  int a = (d + 1) % 3, b = (d + 2) % 3;
  Eigen::RowVector3d c = nodes.xyz.colwise().mean();
  Eigen::MatrixXd x3 = nodes.xyz.rowwise() - c;
  Eigen::MatrixXd x2(nodes.size(), 2);
  x2.col(0) = x3.col(std::min(a, b));
  x2.col(1) = x3.col(std::max(a, b));
  double s3 = Eigen::JacobiSVD<Eigen::MatrixXd>(x3).singularValues()(0);
  if (!(s3 > 0)) return 0;
  Eigen::VectorXd s2 = Eigen::JacobiSVD<Eigen::MatrixXd>(x2).singularValues();
  return s2(1) / s3;
}

void check_spring_beam_geometry(const StructuralNodes& nodes, const TransferOptions& o) {
  std::string failed;
  char first = 0;
  std::string why;
  for (int d = 0; d < 3; ++d) {
    if (!o.components[size_t(d)]) continue;
    int a = std::min((d + 1) % 3, (d + 2) % 3), b = std::max((d + 1) % 3, (d + 2) % 3);
    std::string reason;
    if (nodes.size() < 3) {
      reason = fmt::format(
          "{} structural node{} given, the spring-beam method needs at least 3 that are not "
          "collinear in the ({}, {}) plane",
          nodes.size(), nodes.size() == 1 ? "" : "s", kAxis[a], kAxis[b]);
    } else {
      double spread = planar_spread(nodes, d);
      if (!(spread > o.collinear_tolerance))
        reason = fmt::format(
            "the {} structural nodes are collinear in the ({}, {}) plane (spread ratio {:.1e} <= "
            "{:.0e}); the force and moment equivalence needs three non-collinear nodes there",
            nodes.size(), kAxis[a], kAxis[b], spread, o.collinear_tolerance);
    }
    if (reason.empty()) continue;
    if (!first) {
      first = kAxis[d];
      why = reason;
    }
    failed += (failed.empty() ? "" : ", ") + std::string(1, kAxis[d]);
  }
  if (first) {
    std::string also = failed.size() > 1 ? " (failing components: " + failed + ")" : "";
    throw TransferGeometryError(first, why + also);
  }
}

}  // namespace

TransferMatrix LoadTransfer::build(const StructuralNodes& nodes,
                                   const MatrixX3& cell_centres) const {
  const TransferOptions& o = options_;
  auto t0 = std::chrono::steady_clock::now();
  const long n = nodes.size(), m = cell_centres.rows();
  if (n == 0)
    throw TransferGeometryError(o.components[0] ? 'x' : (o.components[1] ? 'y' : 'z'),
                                "no structural nodes");
  if (!nodes.xyz.allFinite())
    throw InputError("load transfer: structural node coordinates are not finite");
  if (!cell_centres.allFinite()) throw InputError("load transfer: cell centres are not finite");
  TransferMatrix T;
  T.nodes_ = n;
  T.cells_ = m;
  T.summary.method = to_string(o.method);
  T.summary.nodes = n;
  T.summary.cells = m;
  T.summary.components = o.components;
  for (int d = 0; d < 3; ++d)
    if (o.components[size_t(d)]) T.t_[size_t(d)] = Eigen::MatrixXd::Zero(n, m);

  const Frame frame = node_frame(nodes);
  // Node coordinates centred on the node centroid and scaled by their RMS size (conditioning only:
  // the equivalence conditions are linear in the coordinates, so P_j does not change).
  const MatrixX3 xs = (nodes.xyz.rowwise() - frame.centroid) / frame.length;

  if (o.method == TransferOptions::Method::SpringBeam) {
    check_spring_beam_geometry(nodes, o);
    // METHODS.md §5, [GAP] §2 (spring–beam Lagrangian, 3×3 system), §4.2 Eq. (11)–(13). For a cell at r_A
    // and component d with perpendicular coordinates (a, b):
    //   c_j = L_j³/(3EJ) + 1/k,  L_j = |r_j − r_A|,  w_j = 1/c_j
    //   minimize ½ Σ c_j P_j²  s.t.  Σ P_j = P, Σ P_j a_j = P a_A, Σ P_j b_j = P b_A
    //   ⇒ P_j = w_j (λ + λ_a a_j + λ_b b_j),  A [λ λ_a λ_b]ᵀ = P [1 a_A b_A]ᵀ,
    //     A = Σ_j w_j [1 a_j b_j]ᵀ [1 a_j b_j]
    // Column A of T_d holds P_j / P. One step of iterative refinement on the constraint residual
    // brings the equivalence to rounding level even where A is ill-conditioned (a cell on a node).
    const double inv3ej = 1.0 / (3.0 * o.ej), invk = 1.0 / o.k;
    Eigen::VectorXd w(n);
    double worst = 0;
    for (long A = 0; A < m; ++A) {
      const Eigen::RowVector3d rA = cell_centres.row(A);
      for (long j = 0; j < n; ++j) {
        double L = (nodes.xyz.row(j) - rA).norm();
        w(j) = 1.0 / (L * L * L * inv3ej + invk);
      }
      const Eigen::RowVector3d xA = (rA - frame.centroid) / frame.length;
      for (int d = 0; d < 3; ++d) {
        if (!o.components[size_t(d)]) continue;
        const int ia = (d + 1) % 3, ib = (d + 2) % 3;
        Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
        for (long j = 0; j < n; ++j) {
          Eigen::Vector3d c(1.0, xs(j, ia), xs(j, ib));
          M.noalias() += w(j) * c * c.transpose();
        }
        const Eigen::Vector3d e(1.0, xA(ia), xA(ib));
        Eigen::FullPivLU<Eigen::Matrix3d> lu(M);
        Eigen::Vector3d lam = lu.solve(e);
        auto col = T.t_[size_t(d)].col(A);
        auto distribute = [&](const Eigen::Vector3d& l, bool add) {
          for (long j = 0; j < n; ++j) {
            double p = w(j) * (l(0) + l(1) * xs(j, ia) + l(2) * xs(j, ib));
            col(j) = add ? col(j) + p : p;
          }
        };
        auto residual = [&] {
          Eigen::Vector3d r = e;
          for (long j = 0; j < n; ++j) r -= col(j) * Eigen::Vector3d(1.0, xs(j, ia), xs(j, ib));
          return r;
        };
        distribute(lam, false);
        distribute(lu.solve(residual()), true);
        worst = std::max(
            worst, residual().cwiseAbs().maxCoeff() / (1.0 + std::abs(e(1)) + std::abs(e(2))));
      }
    }
    T.summary.max_constraint_residual = worst;
  } else if (o.method == TransferOptions::Method::Nearest) {
    // Each cell force goes whole to its nearest node (ties: the first). Conserves the resultant
    // force, not the moment.
    for (long A = 0; A < m; ++A) {
      long best = 0;
      double bd = std::numeric_limits<double>::infinity();
      for (long j = 0; j < n; ++j) {
        double dist = (nodes.xyz.row(j) - cell_centres.row(A)).squaredNorm();
        if (dist < bd) {
          bd = dist;
          best = j;
        }
      }
      for (int d = 0; d < 3; ++d)
        if (o.components[size_t(d)]) T.t_[size_t(d)](best, A) = 1.0;
    }
  } else {
    // RBF with a linear polynomial, conservative form: a displacement field interpolated from the
    // nodes, s(x) = Σ α_j φ(|x − r_j|) + β₀ + Σ β_i ξ_i(x), with Σ α_j = 0, Σ α_j ξ_i(r_j) = 0,
    // gives u_cells = H u_nodes; virtual work then transfers forces as F_nodes = Hᵀ F_cells. H
    // reproduces constants (resultant conserved) and linear fields, hence rigid rotations: moments
    // are conserved about axes whose lever arms lie in the span of the polynomial (all, when the
    // nodes span 3-D space). ξ_i are the node coordinates along their principal directions.
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(Eigen::MatrixXd(xs), Eigen::ComputeFullV);
    const Eigen::VectorXd sv = svd.singularValues();
    int rank = 0;
    for (int i = 0; i < 3; ++i)
      if (sv(0) > 0 && sv(i) > o.collinear_tolerance * sv(0)) ++rank;
    const Eigen::MatrixXd axes = svd.matrixV().leftCols(rank);  // 3 × rank
    T.summary.polynomial_rank = rank;
    const double c =
        (o.rbf_radius > 0 ? o.rbf_radius : frame.length) / frame.length;  // scaled units
    auto phi = [&](double r) {
      if (o.kernel == TransferOptions::Kernel::InverseMultiquadric)
        return 1.0 / std::sqrt(r * r + c * c);
      return r > 0 ? r * r * std::log(r) : 0.0;
    };
    const long np = 1 + rank, N = n + np;
    Eigen::MatrixXd Msys = Eigen::MatrixXd::Zero(N, N);
    const Eigen::MatrixXd xi = Eigen::MatrixXd(xs) * axes;  // n × rank
    for (long i = 0; i < n; ++i)
      for (long j = 0; j < n; ++j) Msys(i, j) = phi((xs.row(i) - xs.row(j)).norm());
    for (long i = 0; i < n; ++i) {
      Msys(i, n) = Msys(n, i) = 1.0;
      for (int q = 0; q < rank; ++q) Msys(i, n + 1 + q) = Msys(n + 1 + q, i) = xi(i, q);
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(Msys);
    if (lu.rank() < N)
      throw InputError(
          fmt::format("load transfer (rbf): the interpolation system of the {} structural nodes is "
                      "singular (duplicate nodes?)",
                      n));
    // T = Hᵀ = X_nᵀ Eᵀ with X = M⁻¹ restricted to its first n columns, E the cell rows [φ | 1 ξ].
    const Eigen::MatrixXd Xn = lu.inverse().leftCols(n);  // N × n
    const long block = 4096;
    Eigen::MatrixXd Et(N, block);
    Eigen::MatrixXd Tb;
    for (long a0 = 0; a0 < m; a0 += block) {
      long nb = std::min(block, m - a0);
      for (long A = 0; A < nb; ++A) {
        Eigen::RowVector3d x = (cell_centres.row(a0 + A) - frame.centroid) / frame.length;
        for (long j = 0; j < n; ++j) Et(j, A) = phi((x - xs.row(j)).norm());
        Et(n, A) = 1.0;
        Eigen::RowVectorXd p = x * axes;
        for (int q = 0; q < rank; ++q) Et(n + 1 + q, A) = p(q);
      }
      Tb.noalias() = Xn.transpose() * Et.leftCols(nb);
      for (int d = 0; d < 3; ++d)
        if (o.components[size_t(d)]) T.t_[size_t(d)].middleCols(a0, nb) = Tb;
    }
  }
  T.summary.build_seconds = seconds_since(t0);
  return T;
}

}  // namespace flexrom::rom
