// Load-transfer benchmark (tools/bench/README.md): the paper's size, 67,818 cells × 1446 steps onto
// 64 spar–rib nodes ([GAP] §4.2), on the SYNTHETIC flap panel mesh (267 chord panels per surface ×
// 127 span panels = 67,818 cells). Times, in one run:
//   build   the spring–beam transfer matrix T and the pressure operator G (once)
//   apply   F = G p for every block of steps (dgemm through Eigen + OpenBLAS)
//   gemm    the same product shape on random matrices, and a square 2000³ dgemm: the machine's rate
//   naive   the direct way: per step, per cell, per component, weights + 3×3 solve + distribute
//           (timed on a few steps, extrapolated to all of them; its forces are compared with G p)
// Pressures are generated block by block (not timed as transfer), so memory stays at G + one block.
//
//   flexrom_bench_transfer [--steps 1446] [--block 128] [--naive-steps 3]
//                          [--chord 267] [--span 127]
#define EIGEN_USE_BLAS
#include <fmt/format.h>
#include <sys/resource.h>

#include <Eigen/Dense>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <string>

#include "flexrom/rom/load_transfer.h"
#include "flexrom/rom/synthetic_flap_loads.h"

using namespace flexrom;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

long arg(int argc, char** argv, const char* name, long fallback) {
  for (int i = 1; i + 1 < argc; ++i)
    if (std::strcmp(argv[i], name) == 0) return std::atol(argv[i + 1]);
  return fallback;
}

// Best of `reps` timings of C = A B (dgemm) in seconds.
double time_gemm(long m, long k, long n, int reps) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Random(m, k), B = Eigen::MatrixXd::Random(k, n), C(m, n);
  double best = 1e300;
  for (int r = 0; r < reps; ++r) {
    auto t0 = Clock::now();
    C.noalias() = A * B;
    best = std::min(best, since(t0));
  }
  if (!std::isfinite(C(0, 0))) std::abort();
  return best;
}

// The naive transfer of one step: for each cell and component, the spring–beam weights and the
// 3×3 equivalence system solved afresh (METHODS.md §5), the cell force spread at once.
void naive_step(const rom::StructuralNodes& nodes, const rom::SurfaceGeometry& g,
                const Eigen::VectorXd& p, Eigen::MatrixXd& F /* nodes × 3 */) {
  const long n = nodes.size();
  F.setZero(n, 3);
  Eigen::VectorXd w(n);
  for (long A = 0; A < g.size(); ++A) {
    for (long j = 0; j < n; ++j) {
      double L = (nodes.xyz.row(j) - g.centre.row(A)).norm();
      w(j) = 1.0 / (L * L * L + 1.0);  // 3EJ = k = 1
    }
    for (int d = 0; d < 3; ++d) {
      const double P = -p(A) * g.area(A) * g.normal(A, d);
      const int ia = (d + 1) % 3, ib = (d + 2) % 3;
      Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
      for (long j = 0; j < n; ++j) {
        Eigen::Vector3d c(1.0, nodes.xyz(j, ia), nodes.xyz(j, ib));
        M.noalias() += w(j) * c * c.transpose();
      }
      Eigen::Vector3d lam =
          M.fullPivLu().solve(Eigen::Vector3d(P, P * g.centre(A, ia), P * g.centre(A, ib)));
      for (long j = 0; j < n; ++j)
        F(j, d) += w(j) * (lam(0) + lam(1) * nodes.xyz(j, ia) + lam(2) * nodes.xyz(j, ib));
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  rom::SyntheticFlapOptions o;
  o.steps = arg(argc, argv, "--steps", 1446);
  o.geometry.chord_panels = int(arg(argc, argv, "--chord", 267));
  o.geometry.span_panels = int(arg(argc, argv, "--span", 127));
  const long block = arg(argc, argv, "--block", 128);
  const long naive_steps = std::min<long>(arg(argc, argv, "--naive-steps", 3), o.steps);

  auto t0 = Clock::now();
  rom::SyntheticFlapLoads gen(o);
  const double t_gen_setup = since(t0);
  const auto& g = gen.geometry();
  rom::StructuralNodes nodes = rom::flap_spar_rib_nodes(o.geometry);
  const long m = g.size(), n = nodes.size(), rows = 3 * n;

  t0 = Clock::now();
  rom::TransferMatrix T = rom::LoadTransfer().build(nodes, g.centre);
  const double t_build = since(t0);
  t0 = Clock::now();
  Eigen::MatrixXd G = T.pressure_operator(g);
  T.release();
  const double t_operator = since(t0);

  // Apply to every block of steps; keep the first naive_steps results for the comparison.
  Eigen::MatrixXd p, F, first;
  double t_apply = 0, t_generate = 0, checksum = 0;
  for (long s0 = 0; s0 < o.steps; s0 += block) {
    long nb = std::min(block, o.steps - s0);
    t0 = Clock::now();
    gen.read(s0, nb, p);
    t_generate += since(t0);
    t0 = Clock::now();
    F = rom::apply_pressure_operator(G, p);
    t_apply += since(t0);
    checksum += F.sum();
    if (s0 == 0) first = F.leftCols(std::min(naive_steps, nb));
  }
  const double flops = 2.0 * double(rows) * double(m) * double(o.steps);

  // The machine's dgemm on the same shape (one block) and on a square product.
  const double t_gemm_block = time_gemm(rows, m, std::min(block, o.steps), 3);
  const double gemm_rate =
      2.0 * double(rows) * double(m) * double(std::min(block, o.steps)) / t_gemm_block;
  const long sq = 2000;
  const double t_sq = time_gemm(sq, sq, sq, 2);
  const double sq_rate = 2.0 * double(sq) * double(sq) * double(sq) / t_sq;

  // Naive per-cell, per-step solve.
  Eigen::MatrixXd Fn;
  double t_naive = 0, naive_diff = 0;
  gen.read(0, naive_steps, p);
  for (long s = 0; s < naive_steps; ++s) {
    t0 = Clock::now();
    naive_step(nodes, g, p.col(s), Fn);
    t_naive += since(t0);
    Eigen::VectorXd ref(rows);
    for (int d = 0; d < 3; ++d) ref.segment(d * n, n) = Fn.col(d);
    naive_diff = std::max(naive_diff,
                          (ref - first.col(s)).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff());
  }
  const double t_naive_all = t_naive / double(std::max<long>(1, naive_steps)) * double(o.steps);

  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  fmt::print(
      "load transfer benchmark: {} cells x {} steps -> {} nodes (SYNTHETIC flap mesh {} x {} x 2), "
      "block {} steps\n",
      m, o.steps, n, o.geometry.chord_panels, o.geometry.span_panels, block);
  fmt::print("| what | time [s] | GFLOP/s | note |\n|---|---:|---:|---|\n");
  fmt::print(
      "| build T (spring-beam, 3 components) | {:.3f} | | {} cells x {} nodes x 3, one 3x3 solve + "
      "refinement each |\n",
      t_build, m, n);
  fmt::print("| pressure operator G = -T diag(S n) | {:.3f} | | {} x {} |\n", t_operator, rows, m);
  fmt::print("| apply G p, all steps | {:.3f} | {:.1f} | {:.1f} GFLOP in {} blocks |\n", t_apply,
             flops / t_apply / 1e9, flops / 1e9, (o.steps + block - 1) / block);
  fmt::print(
      "| dgemm, same shape ({} x {} x {}) | {:.4f} | {:.1f} | best of 3, random matrices |\n", rows,
      m, std::min(block, o.steps), t_gemm_block, gemm_rate / 1e9);
  fmt::print("| dgemm, square {}^3 | {:.3f} | {:.1f} | best of 2 |\n", sq, t_sq, sq_rate / 1e9);
  fmt::print("| naive per-cell per-step solve, {} steps | {:.3f} | | measured |\n", naive_steps,
             t_naive);
  fmt::print(
      "| naive, extrapolated to {} steps | {:.1f} | | {:.0f}x the matrix path (build + apply) |\n",
      o.steps, t_naive_all, t_naive_all / (t_build + t_operator + t_apply));
  fmt::print(
      "apply rate / same-shape dgemm rate = {:.2f} (goal >= 0.5); naive vs matrix forces: max rel. "
      "diff {:.1e}\n",
      (flops / t_apply) / gemm_rate, naive_diff);
  fmt::print(
      "(pressure generation, not part of the transfer: {:.3f} s + setup {:.3f} s; peak RSS {:.0f} "
      "MB; checksum {:.6e})\n",
      t_generate, t_gen_setup, double(ru.ru_maxrss) / 1024.0, checksum);
  return naive_diff < 1e-9 ? 0 : 1;
}
