// Craig–Bampton reduction with residual vectors and orthogonalization (METHODS.md §2).
#include "flexrom/rom/craig_bampton.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <vector>

#include "flexrom/core/block_krylov.h"
#include "flexrom/core/errors.h"
#include "flexrom/core/modal_solver.h"
#include "cb_partition.h"

namespace flexrom::rom {

using core::SparseMatrix;
using Mat = Eigen::MatrixXd;
using Vec = Eigen::VectorXd;

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double hz(double lambda) { return std::copysign(std::sqrt(std::abs(lambda)), lambda) / (2 * std::numbers::pi); }

// All eigenpairs of K_r z = λ M_r z (M_r positive definite, K_r semidefinite), ascending, zᵀM_r z = 1,
// as the core's dense modes (modal_solver.cpp): through the Cholesky factor L of K_r − σM_r, the
// standard problem L⁻¹ M_r L⁻ᵀ y = θ y, λ = σ + 1/θ, z = L⁻ᵀ y. Any σ < 0 makes K_r − σM_r
// definite; σ = −λ₁ (the lowest fixed-interface eigenvalue, when there is one) keeps the rigid-body
// and low modes to round-off and the largest λ resolved (θ/θ_max = |σ|/λ). The low λ stay accurate
// when M_r is nearly singular (boundary DOFs that carry almost no mass, such as the drilling
// rotations of flat shells), where a Cholesky factor of M_r (Eigen's generalized solver) loses them
// to round-off. Directions without mass (M_r z = 0: θ = 0, an infinite λ; boundary rotations of a
// plate whose constraint modes move no mass, e.g. at a grid between two held edges) are no modes
// and are left out, as the core's dense modes leave them out: θ ≤ 1e-14 θ_max (round-off of the
// dense eigensolver) is such a direction, and Z has n − (their number) columns. False when
// K_r − σM_r is not positive definite.
bool reduced_modes(const Mat& K, const Mat& M, double lambda1, Vec& lambda, Mat& Z) {
  const long n = K.rows();
  double sigma = -1.0;
  if (lambda1 > 0) {
    sigma = -lambda1;
  } else {
    std::vector<double> ratio;
    for (long i = 0; i < n; ++i)
      if (M(i, i) > 0 && K(i, i) > 0) ratio.push_back(K(i, i) / M(i, i));
    if (!ratio.empty()) {
      std::nth_element(ratio.begin(), ratio.begin() + long(ratio.size() / 2), ratio.end());
      sigma = -1e-8 * ratio[ratio.size() / 2];
    }
  }
  Eigen::LLT<Mat> llt(K - sigma * M);
  if (llt.info() != Eigen::Success) return false;
  Mat Li = llt.matrixL().solve(Mat::Identity(n, n));
  Mat C = Li * M * Li.transpose();
  Eigen::SelfAdjointEigenSolver<Mat> es(0.5 * (C + C.transpose()));
  if (es.info() != Eigen::Success || !(es.eigenvalues().maxCoeff() > 0)) return false;
  const double theta_max = es.eigenvalues().maxCoeff();
  long m = 0;
  while (m < n && es.eigenvalues()[n - 1 - m] > 1e-14 * theta_max) ++m;
  lambda.resize(m);
  Z.resize(n, m);
  for (long k = 0; k < m; ++k) {
    const long i = n - 1 - k;  // θ descending = λ ascending
    lambda[k] = sigma + 1.0 / es.eigenvalues()[i];
    Vec z = Li.transpose() * es.eigenvectors().col(i);
    Z.col(k) = z / std::sqrt(z.dot(M * z));
  }
  return true;
}

// Fixed-interface modes K_ii φ = λ M_ii φ, the lowest `nev`, from the factor of K_ii (σ = 0:
// K_ii is positive definite once the boundary is held). Small interiors go dense.
struct InteriorModes {
  Vec lambda;
  Mat phi;
  long operator_solves = 0, block_solves = 0;
  std::string message;
};

InteriorModes interior_modes(const Partition& p, const core::Factorization& factor, long nev, double tolerance,
                             int block_size) {
  InteriorModes out;
  const long ni = p.n_interior();
  nev = std::min(nev, ni);
  if (nev <= 0) return out;
  if (ni <= std::max<long>(400, 3 * nev)) {
    core::ModalOptions mo;
    mo.method = core::ModalOptions::Method::Dense;
    mo.n_modes = int(nev);
    mo.shift = 0.0;
    core::Modes modes;
    core::ModalSummary s = core::ModalSolver(mo).solve(p.K_ii, p.M_ii, modes);
    if (!s.converged && modes.size() == 0) out.message = s.message;
    out.lambda = modes.eigenvalues;
    out.phi = modes.shapes;
    return out;
  }
  core::BlockKrylovOptions bo;
  bo.n_eigen = int(nev);
  bo.tolerance = tolerance;
  // Block size: measured on the 200k-DOF grillage panel of tools/bench (50 modes): b = 8, 12, 16,
  // 32, 48 took 5.03, 5.05, 5.58, 7.32, 10.26 s (208 to 480 right-hand sides): for many modes of
  // a component, narrow blocks and more steps beat the core's wide default. nev/4 in [8, 48].
  bo.block_size = block_size > 0 ? block_size : int(std::clamp<long>(nev / 4, 8, 48));
  core::BlockKrylovResult br = core::block_krylov_eigen(factor, p.M_ii, bo);
  out.operator_solves = br.vector_solves;
  out.block_solves = br.block_solves;
  if (!br.converged) {
    out.message = fmt::format("fixed-interface modes did not converge in {} restarts", br.restarts);
    return out;
  }
  // θ = 1/λ, descending θ = ascending λ.
  out.lambda = br.theta.array().inverse().matrix();
  out.phi = br.vectors;
  return out;
}

// Residual vectors (METHODS.md §2, Nastran RESVEC): X = K_ii⁻¹ F_i, made M_ii-orthogonal to Φ
// (twice, classical Gram–Schmidt), then the small problem (Xᵀ K_ii X) z = μ (Xᵀ M_ii X) z makes
// them K- and M-orthogonal to each other: X Z with Zᵀ (Xᵀ M X) Z = I, Zᵀ (Xᵀ K X) Z = diag(μ).
// Directions whose M-norm after the projection is below `drop` of the largest are dependent on
// the modes (or on each other) and are dropped: they add nothing to the basis.
struct ResidualVectors {
  Vec mu;
  Mat X;
  long dropped = 0;
};

ResidualVectors residual_vectors(const Partition& p, const core::Factorization& factor, const Mat& F_i,
                                 const Mat& phi, double drop) {
  ResidualVectors out;
  if (F_i.cols() == 0) return out;
  Mat X = factor.solve(F_i);
  // Scale for "dependent": the largest M-norm² of the unprojected vectors.
  const double ref = (X.transpose() * (p.M_ii * X)).diagonal().maxCoeff();
  if (phi.cols() > 0) {
    const Mat MPhi = p.M_ii * phi;
    for (int pass = 0; pass < 2; ++pass) X.noalias() -= phi * (MPhi.transpose() * X);
  }
  Mat MX = p.M_ii * X;
  Mat G = X.transpose() * MX;
  G = 0.5 * (G + G.transpose());
  Eigen::SelfAdjointEigenSolver<Mat> eg(G);
  std::vector<long> keep;
  for (long k = 0; k < G.rows(); ++k)
    if (eg.eigenvalues()[k] > drop * ref) keep.push_back(k);
  out.dropped = G.rows() - long(keep.size());
  if (keep.empty()) return out;
  Mat B(G.rows(), long(keep.size()));
  for (size_t k = 0; k < keep.size(); ++k)
    B.col(long(k)) = eg.eigenvectors().col(keep[k]) / std::sqrt(eg.eigenvalues()[keep[k]]);
  X = X * B;  // M-orthonormal
  Mat KX = p.K_ii * X;
  Mat H = X.transpose() * KX;
  Eigen::SelfAdjointEigenSolver<Mat> eh(0.5 * (H + H.transpose()));
  out.X = X * eh.eigenvectors();
  out.mu = eh.eigenvalues();
  return out;
}

}  // namespace

std::string CraigBamptonOptions::validate() const {
  if (boundary.empty()) return "no boundary DOFs: name them (ASET/ASET1 in the deck, or --boundary)";
  if (n_modes < 0) return "the number of modes must not be negative";
  if (f_cut_hz && !(*f_cut_hz > 0)) return "the cut-off frequency must be positive";
  if (!(resvec_drop > 0 && resvec_drop < 1)) return "resvec_drop must lie in (0, 1)";
  if (!(tolerance > 0 && tolerance < 1)) return "tolerance must lie in (0, 1)";
  if (block_size < 0) return "the block size must not be negative";
  if (first_spoint < 1) return "the first SPOINT id must be positive";
  return {};
}

std::string CraigBamptonSummary::report() const {
  std::string s = fmt::format("Craig–Bampton: {} a-set DOFs = {} boundary + {} interior; kept {} fixed-interface "
                              "modes and {} residual vectors",
                              n_aset, n_boundary, n_interior, n_modes, n_resvec);
  if (resvec_dropped) s += fmt::format(" ({} dependent residual vectors dropped)", resvec_dropped);
  s += fmt::format("\n  K_ii factorization {:.3f} s, constraint modes {:.3f} s, fixed-interface modes {:.3f} s",
                   factor_seconds, constraint_mode_seconds, modes_seconds);
  if (operator_solves) s += fmt::format(" ({} right-hand sides in {} block solves)", operator_solves, block_solves);
  s += fmt::format(", residual vectors {:.3f} s, reduced matrices {:.3f} s; total {:.3f} s", resvec_seconds,
                   reduce_seconds, total_seconds);
  if (n_modes) s += fmt::format("\n  largest fixed-interface mode residual {:.1e}", max_mode_residual);
  return s;
}

std::vector<DofRef> deck_boundary(const core::Model& model) {
  return std::vector<DofRef>(model.aset.begin(), model.aset.end());
}

std::vector<DofRef> grid_dofs(const core::ReducedSystem& a, const core::StructuralMatrices& g,
                              const std::vector<int>& grids) {
  std::vector<DofRef> out;
  for (int gid : grids) {
    if (g.gset.index(gid, 1) < 0) throw InputError(fmt::format("GRID {} is not in the model", gid));
    for (int c = 1; c <= 6; ++c)
      if (a.aset.index(gid, c) >= 0) out.push_back({gid, c});
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::string not_independent_because(const Component& c, const DofRef& d) {
  if (c.a.aset.index(d) >= 0) return {};
  auto g = c.model.grids.find(d.grid);
  if (g == c.model.grids.end() || d.component < 1 || d.component > 6 || c.g.gset.index(d) < 0)
    return "not in the model";
  const char ch = char('0' + d.component);
  if (g->second.ps.find(ch) != std::string::npos)
    return fmt::format("held by GRID {} PS={} ({})", d.grid, g->second.ps, g->second.where.str());
  for (const auto& [id, e] : c.model.rbe2s)
    if (e.cm.find(ch) != std::string::npos && std::find(e.gm.begin(), e.gm.end(), d.grid) != e.gm.end())
      return fmt::format("dependent on RBE2 {} ({})", id, e.where.str());
  for (const auto& [id, e] : c.model.rbe3s) {
    bool dep = e.um.empty() ? e.refgrid == d.grid && e.refc.find(ch) != std::string::npos : false;
    for (const auto& [grid, comps] : e.um) dep |= grid == d.grid && comps.find(ch) != std::string::npos;
    if (dep) return fmt::format("dependent on RBE3 {} ({})", id, e.where.str());
  }
  if (std::find(c.a.summary.autospc.begin(), c.a.summary.autospc.end(), d) != c.a.summary.autospc.end())
    return "removed by AUTOSPC (no stiffness there)";
  for (const auto& e : c.model.spcs)
    if (e.grid == d.grid && e.components.find(ch) != std::string::npos)
      return fmt::format("held by SPC set {} ({})", e.sid, e.where.str());
  return "constrained";
}

std::vector<DofRef> loadable_dofs(const core::ReducedSystem& a, const core::StructuralMatrices& g,
                                  const std::vector<int>& grids) {
  Eigen::SparseMatrix<double, Eigen::RowMajor, long> T = a.T;
  std::vector<DofRef> out;
  for (int gid : grids) {
    if (g.gset.index(gid, 1) < 0) throw InputError(fmt::format("GRID {} is not in the model", gid));
    for (int k = 1; k <= 6; ++k)
      if (T.row(g.gset.index(gid, k)).nonZeros() > 0) out.push_back({gid, k});
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

ReducedModel craig_bampton(const Component& c, const CraigBamptonOptions& o, CraigBamptonSummary& s) {
  auto t_start = std::chrono::steady_clock::now();
  s = {};
  if (auto msg = o.validate(); !msg.empty()) throw InputError("Craig–Bampton: " + msg);
  auto step = [&](const std::string& what) {
    if (o.progress) o.progress(what);
  };

  // 1. Partition the a-set into boundary and interior (cb_partition.h).
  for (const auto& d : o.boundary)
    if (auto why = not_independent_because(c, d); !why.empty())
      throw InputError(fmt::format("Craig–Bampton: boundary DOF GRID {} component {} is not an independent DOF of the "
                                   "component: {}",
                                   d.grid, d.component, why));
  Partition p = partition(c.a, o.boundary);
  s.n_aset = c.a.aset.size();
  s.n_boundary = p.n_boundary();
  s.n_interior = p.n_interior();

  // 2. One factorization of K_ii (positive definite when the boundary holds the component).
  step("factorizing K_ii");
  core::Factorization factor;
  core::FactorizationSummary fs = factor.factorize(p.K_ii, o.factorization);
  s.factor_seconds = fs.seconds;
  if (!fs.ok) {
    s.failed_dof = fs.failed_column >= 0 ? p.interior[size_t(fs.failed_column)] : -1;
    s.message = "K_ii (boundary held fixed) is singular: the boundary DOFs do not hold the component's rigid-body "
                "motion, or the interior has a mechanism";
    if (s.failed_dof >= 0) s.message += " (first zero pivot at " + c.a.aset.describe(s.failed_dof) + ")";
    return {};
  }

  // 3. Constraint modes Ψ = −K_ii⁻¹ K_ib (one block solve for all boundary DOFs).
  step("constraint modes");
  auto t = std::chrono::steady_clock::now();
  Mat psi = -factor.solve(Mat(p.K_ib));
  s.constraint_mode_seconds = seconds_since(t);

  // 4. Fixed-interface modes, the lowest n or all below f_cut (requested in growing batches).
  t = std::chrono::steady_clock::now();
  InteriorModes modes;
  if (o.f_cut_hz) {
    double lambda_cut = std::pow(2 * std::numbers::pi * *o.f_cut_hz, 2);
    for (long nev = std::max<long>(o.n_modes, 10);; nev *= 2) {
      step(fmt::format("fixed-interface modes below {:g} Hz ({} requested)", *o.f_cut_hz, nev));
      modes = interior_modes(p, factor, nev, o.tolerance, o.block_size);
      if (!modes.message.empty() || modes.lambda.size() < nev || modes.lambda.maxCoeff() > lambda_cut) break;
    }
    long keep = 0;
    while (keep < modes.lambda.size() && modes.lambda[keep] <= lambda_cut) ++keep;
    modes.lambda.conservativeResize(keep);
    modes.phi.conservativeResize(Eigen::NoChange, keep);
  } else {
    // With n = 0 the lowest mode is still computed: it is the mechanism check below.
    step(fmt::format("{} fixed-interface modes", o.n_modes));
    modes = interior_modes(p, factor, std::max(o.n_modes, 1), o.tolerance, o.block_size);
  }
  if (!modes.message.empty()) {
    s.message = modes.message;
    return {};
  }
  // A boundary that does not hold the rigid-body motion leaves K_ii singular in exact arithmetic;
  // in floating point the factorization often succeeds with a round-off pivot, and the lowest
  // fixed-interface mode then has round-off strain energy: its Rayleigh quotient against the
  // diagonal stiffness of the DOFs it moves, λ / Σ K_jj φ_j², is near machine precision (a
  // genuine low mode of a fine mesh stays above 1e-9). Below 1e-11 it is a mechanism, and the DOF
  // that moves most is named.
  if (modes.lambda.size()) {
    Vec phi0 = modes.phi.col(0);
    double diag_energy = (p.K_ii.diagonal().array() * phi0.array().square()).sum();
    if (!(modes.lambda[0] > 1e-11 * diag_energy)) {
      long k;
      phi0.cwiseAbs().maxCoeff(&k);
      s.failed_dof = p.interior[size_t(k)];
      s.message = fmt::format("K_ii (boundary held fixed) is singular: the boundary DOFs do not hold the component's "
                              "rigid-body motion, or the interior has a mechanism (lowest fixed-interface eigenvalue "
                              "{:.3g}, strain energy ratio {:.2g}; the mode moves {} most)",
                              modes.lambda[0], modes.lambda[0] / diag_energy, c.a.aset.describe(s.failed_dof));
      return {};
    }
  }
  if (o.n_modes == 0 && !o.f_cut_hz) {
    modes.lambda.resize(0);
    modes.phi.resize(p.n_interior(), 0);
  }
  s.modes_seconds = seconds_since(t);
  s.operator_solves = modes.operator_solves;
  s.block_solves = modes.block_solves;
  s.n_modes = modes.lambda.size();
  if (s.n_modes) {
    Vec res = core::eigen_residuals(p.K_ii, p.M_ii, modes.phi, modes.lambda, 0.0);
    s.max_mode_residual = res.maxCoeff();
  }

  // 5. Residual vectors for unit loads at the named DOFs (their interior part; a load on a
  //    boundary DOF needs none: the constraint modes carry it exactly).
  t = std::chrono::steady_clock::now();
  step("residual vectors");
  Mat F_i = interior_unit_loads(c, p, o.resvec, "Craig–Bampton: residual vector DOF");
  ResidualVectors rv = residual_vectors(p, factor, F_i, modes.phi, o.resvec_drop);
  s.resvec_seconds = seconds_since(t);
  s.n_resvec = rv.X.cols();
  s.resvec_dropped = rv.dropped;

  // 6. Reduced matrices (METHODS.md §2), with Φ_all = [Φ, X] and Λ_all = diag(λ, μ):
  //    K_r = diag(K_bb + K_bi Ψ, Λ_all)
  //    M_bb = M_bb + M_bi Ψ + Ψᵀ M_ib + Ψᵀ M_ii Ψ,  M_bm = (M_bi + Ψᵀ M_ii) Φ_all,  M_mm = I.
  t = std::chrono::steady_clock::now();
  step("reduced matrices");
  const long nb = p.n_boundary(), nm = s.n_modes + s.n_resvec;
  Mat phi_all(p.n_interior(), nm);
  phi_all << modes.phi, rv.X;
  Vec lambda_all(nm);
  lambda_all << modes.lambda, rv.mu;

  ReducedModel r;
  r.K = Mat::Zero(nb + nm, nb + nm);
  r.M = Mat::Zero(nb + nm, nb + nm);
  // Sparse × dense products throughout: nothing of size n_i × n_i, and no dense copy of K_ib, M_ib.
  r.K.topLeftCorner(nb, nb) = p.K_bb + Mat(p.K_ib.transpose() * psi);
  r.K.bottomRightCorner(nm, nm) = lambda_all.asDiagonal();
  Mat Mii_psi = p.M_ii * psi;
  Mat Mbi_psi = p.M_ib.transpose() * psi;
  r.M.topLeftCorner(nb, nb) = p.M_bb + Mbi_psi + Mbi_psi.transpose() + psi.transpose() * Mii_psi;
  Mat Mbm = p.M_ib.transpose() * phi_all;
  Mbm.noalias() += Mii_psi.transpose() * phi_all;
  r.M.topRightCorner(nb, nm) = Mbm;
  r.M.bottomLeftCorner(nm, nb) = Mbm.transpose();
  r.M.bottomRightCorner(nm, nm).setIdentity();
  r.K = 0.5 * (r.K + r.K.transpose()).eval();
  r.M = 0.5 * (r.M + r.M.transpose()).eval();

  for (long k = 0; k < nb; ++k) r.coordinates.push_back({ReducedModel::Kind::Boundary, c.a.aset.dof(p.boundary[size_t(k)])});
  for (long k = 0; k < nm; ++k)
    r.coordinates.push_back({k < s.n_modes ? ReducedModel::Kind::Modal : ReducedModel::Kind::Residual,
                             DofRef{o.first_spoint + int(k), 0}});
  r.fixed_interface_hz = modes.lambda.unaryExpr(&hz);
  r.residual_hz = rv.mu.unaryExpr(&hz);

  // 7. Recovery rows u_out = R q for the output grids (METHODS.md §2 "Recovery").
  recovery_rows(c, p, psi, phi_all, o.output_grids, r);

  // 8. Orthogonalization: K_r z = λ M_r z (M_r is positive definite; K_r may be singular for a
  //    free-free component: its rigid-body modes come out at λ ≈ 0), by reduced_modes above.
  if (o.orthogonalize) {
    step("orthogonalization");
    Vec lambda;
    if (!reduced_modes(r.K, r.M, modes.lambda.size() ? modes.lambda.minCoeff() : 0.0, lambda, r.orthogonal_basis)) {
      s.message = "orthogonalization: K_r - sigma M_r is not positive definite";
      return {};
    }
    r.orthogonal_hz = lambda.unaryExpr(&hz);
  }
  s.reduce_seconds = seconds_since(t);

  // Every grid of the component (not only the boundary and output grids): its position, system
  // and what the reduction did with its six components, so that an assembly can tell a grid this
  // component condensed whole (no ASET there) from one it does not have.
  for (const auto& [id, g] : c.model.grids) {
    ReducedModel::GridInfo& info = r.grids[id];
    info.x = g.x;
    info.cd = g.cd;
  }
  grid_status(c, p, r);
  r.provenance["source"] = c.model.source;
  r.provenance["producer"] = "flexrom reduce cb";
  r.provenance["method"] = "Craig-Bampton (METHODS.md 2)";
  r.provenance["boundary_dofs"] = std::to_string(nb);
  r.provenance["fixed_interface_modes"] = std::to_string(s.n_modes);
  r.provenance["residual_vectors"] = std::to_string(s.n_resvec);
  s.total_seconds = seconds_since(t_start);
  s.ok = true;
  return r;
}

}  // namespace flexrom::rom
