#include "flexrom/core/block_krylov.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <limits>
#include <random>

namespace flexrom::core {
namespace {

using Mat = Eigen::MatrixXd;

// Makes V M-orthogonal to Q (given MQ = M Q) and M-orthonormal within itself, two passes of
// block classical Gram–Schmidt (the second re-orthogonalizes); returns MV = M V of the result.
// M V is recomputed after each pass rather than updated: the update cancels when V is nearly in
// span(Q), and an inexact M Q corrupts the Rayleigh–Ritz matrix. Directions already in span(Q)
// or linearly dependent are dropped.
Mat m_orthonormalize(const Mat& Q, const Mat& MQ, long q, Mat& V, const SparseMatrix& M) {
  Mat MV;
  for (int pass = 0; pass < 2; ++pass) {
    if (q > 0) V.noalias() -= Q.leftCols(q) * (MQ.leftCols(q).transpose() * V);
    MV = M.selfadjointView<Eigen::Lower>() * V;
    Mat G = V.transpose() * MV;
    G = 0.5 * (G + G.transpose());
    Eigen::SelfAdjointEigenSolver<Mat> es(G);
    double dmax = es.eigenvalues().maxCoeff();
    std::vector<long> keep;
    for (long i = 0; i < G.rows(); ++i)
      if (dmax > 0 && es.eigenvalues()[i] > 1e-20 * dmax) keep.push_back(i);
    Mat B(G.rows(), long(keep.size()));
    for (size_t k = 0; k < keep.size(); ++k)
      B.col(long(k)) = es.eigenvectors().col(keep[k]) / std::sqrt(es.eigenvalues()[keep[k]]);
    V = V * B;
    MV = MV * B;
  }
  return MV;
}

double norm1(const SparseMatrix& A) {  // max column sum (K and M are stored in full)
  Eigen::VectorXd col = Eigen::VectorXd::Zero(A.cols());
  for (long k = 0; k < A.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(A, k); it; ++it) col[it.col()] += std::abs(it.value());
  return col.maxCoeff();
}

}  // namespace

Eigen::VectorXd eigen_residuals(const SparseMatrix& K, const SparseMatrix& M, const Eigen::MatrixXd& X,
                                const Eigen::VectorXd& lambda, double sigma) {
  Eigen::MatrixXd KX = K.selfadjointView<Eigen::Lower>() * X;
  Eigen::MatrixXd MX = M.selfadjointView<Eigen::Lower>() * X;
  double nk = -1, nm = -1;
  Eigen::VectorXd res(X.cols());
  for (long i = 0; i < X.cols(); ++i) {
    double r = (KX.col(i) - lambda[i] * MX.col(i)).norm();
    if (std::abs(lambda[i]) > 10 * std::abs(sigma)) {
      res[i] = r / KX.col(i).norm();
    } else {
      if (nk < 0) {
        nk = norm1(K);
        nm = norm1(M);
      }
      res[i] = r / ((nk + std::abs(lambda[i]) * nm) * X.col(i).norm());
    }
  }
  return res;
}

BlockKrylovResult block_krylov_eigen(const Factorization& shifted, const SparseMatrix& M,
                                     const BlockKrylovOptions& o) {
  BlockKrylovResult r;
  const long n = M.rows();
  const long nev = o.n_eigen;
  // Defaults measured on a 50k-DOF beam lattice (20 modes): a block of b right-hand sides costs
  // about as much as 2.5 single solves at b = 10 and 1.5 at b = 4, while the Krylov depth m/b
  // sets the restarts; b = nev/4 in [4, 12] and m = 4 nev gave the fewest solve-equivalents.
  const long b = o.block_size > 0 ? o.block_size : std::clamp<long>(nev / 4, 4, 12);
  long m = o.basis_size > 0 ? o.basis_size : std::max<long>(4 * nev, 3 * nev + 2 * b);
  m = std::min<long>((m + b - 1) / b * b, n);
  const long keep = std::min<long>(std::max<long>(nev + b, m / 2), m - b);
  auto t_solves = std::chrono::duration<double>::zero();

  auto spmm = [&](const Mat& V) -> Mat { return M.selfadjointView<Eigen::Lower>() * V; };
  auto solve = [&](const Mat& MV) {  // A V = (K − σM)⁻¹ (M V)
    auto t0 = std::chrono::steady_clock::now();
    Mat X = shifted.solve(MV);
    t_solves += std::chrono::steady_clock::now() - t0;
    ++r.block_solves;
    r.vector_solves += MV.cols();
    return X;
  };

  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> normal;
  Mat V(n, b);
  for (long i = 0; i < V.size(); ++i) V.data()[i] = normal(rng);
  V = solve(spmm(V));  // one filtering step: starts in the operator's range (drops massless directions)

  // Basis Q, MQ = M Q and W = A Q, allocated once; q columns in use.
  Mat Q(n, m), MQ(n, m), W(n, m);
  long q = 0;
  double previous_worst = std::numeric_limits<double>::infinity();
  for (int cycle = 0; cycle <= o.max_restarts; ++cycle) {
    while (q < m) {
      Mat MV = m_orthonormalize(Q, MQ, q, V, M);
      if (V.cols() == 0) break;  // invariant subspace found
      long c = std::min<long>(V.cols(), m - q);
      Q.middleCols(q, c) = V.leftCols(c);
      MQ.middleCols(q, c) = MV.leftCols(c);
      W.middleCols(q, c) = solve(MV.leftCols(c));
      V = W.middleCols(q, c);
      q += c;
    }
    // Rayleigh–Ritz: H = (MQ)ᵀ A Q
    long k = q;
    Mat H = MQ.leftCols(k).transpose() * W.leftCols(k);
    H = 0.5 * (H + H.transpose());
    Eigen::SelfAdjointEigenSolver<Mat> es(H);
    Eigen::VectorXd theta = es.eigenvalues().reverse();  // descending
    Mat Y = es.eigenvectors().rowwise().reverse();
    long want = std::min(nev, k);
    long kk = std::min(keep, k);
    Mat X = Q.leftCols(k) * Y.leftCols(kk);
    Mat AX = W.leftCols(k) * Y.leftCols(kk);
    // Convergence on the operator residual ‖A x − θ x‖ / ‖θ x‖. Its round-off floor is about
    // ε θ_max / θ (rigid-body modes make θ_max = 1/|σ| large); the residual of K φ = λ M φ is
    // that times up to ‖K − σM‖ / (λ − σ). ModalSolver polishes the result (see there).
    Eigen::VectorXd res(kk);
    Mat R = AX - X * theta.head(kk).asDiagonal();
    for (long i = 0; i < kk; ++i) {
      double d = std::abs(theta[i]) * X.col(i).norm();
      res[i] = R.col(i).norm() / (d > 0 ? d : 1);
    }
    // Done at tolerance/100, or at tolerance once a restart no longer halves the worst
    // residual (its round-off floor is reached).
    double worst = want ? res.head(want).maxCoeff() : 0.0;
    if (o.progress) o.progress(cycle, int((res.head(want).array() <= o.tolerance).count()), worst);
    bool done = want == nev && (worst <= 1e-2 * o.tolerance || (worst <= o.tolerance && worst > 0.5 * previous_worst));
    previous_worst = worst;
    bool exhausted = q < m;  // the Krylov space became invariant: nothing more to find
    if (done || cycle == o.max_restarts || exhausted) {
      r.converged = done || (exhausted && (res.head(want).array() <= o.tolerance).all());
      r.restarts = cycle;
      if (!o.polish || want == 0) {
        r.theta = theta.head(want);
        r.vectors = X.leftCols(want);
        r.residuals = res.head(want);
        break;
      }
      // Polish: one more block step from the wanted Ritz vectors, B = [X, A X], and the
      // Rayleigh–Ritz step of A on span(B) (A B = [A X, A² X] needs one solve of `want`
      // right-hand sides). Every vector gains one inverse iteration, which lowers the residual of
      // K φ = λ M φ well below what the operator criterion guarantees.
      Mat B(n, 2 * want), AB(n, 2 * want);
      B << X.leftCols(want), AX.leftCols(want);
      Mat MAX = spmm(AX.leftCols(want));
      AB << AX.leftCols(want), solve(MAX);
      Mat MB = spmm(B);
      Mat G = B.transpose() * MB;
      G = 0.5 * (G + G.transpose());
      Eigen::SelfAdjointEigenSolver<Mat> eg(G);
      std::vector<long> good;
      for (long i = 0; i < G.rows(); ++i)
        if (eg.eigenvalues()[i] > 1e-14 * eg.eigenvalues().maxCoeff()) good.push_back(i);
      Mat T(G.rows(), long(good.size()));
      for (size_t i = 0; i < good.size(); ++i)
        T.col(long(i)) = eg.eigenvectors().col(good[i]) / std::sqrt(eg.eigenvalues()[good[i]]);
      Mat Hp = (MB * T).transpose() * (AB * T);
      Hp = 0.5 * (Hp + Hp.transpose());
      Eigen::SelfAdjointEigenSolver<Mat> ep(Hp);
      long t = std::min<long>(want, Hp.rows());
      r.theta = ep.eigenvalues().reverse().head(t);
      Mat Yp = ep.eigenvectors().rowwise().reverse().leftCols(t);
      r.vectors = B * (T * Yp);
      Mat Rp = AB * (T * Yp) - r.vectors * r.theta.asDiagonal();
      r.residuals.resize(t);
      for (long i = 0; i < t; ++i) r.residuals[i] = Rp.col(i).norm() / (std::abs(r.theta[i]) * r.vectors.col(i).norm());
      break;
    }
    // Thick restart: keep the best kk Ritz vectors, expand with the residual block of the
    // wanted pairs that converge slowest.
    std::vector<long> order(static_cast<size_t>(want));
    for (long i = 0; i < want; ++i) order[size_t(i)] = i;
    std::sort(order.begin(), order.end(), [&](long a, long c) { return res[a] > res[c]; });
    long nb = std::min<long>(b, want);
    V.resize(n, nb);
    for (long i = 0; i < nb; ++i) V.col(i) = R.col(order[size_t(i)]);
    Mat MX = MQ.leftCols(k) * Y.leftCols(kk);
    Q.leftCols(kk) = X;
    W.leftCols(kk) = AX;
    MQ.leftCols(kk) = MX;
    q = kk;
  }
  r.solve_seconds = t_solves.count();
  return r;
}

}  // namespace flexrom::core
