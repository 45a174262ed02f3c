#include "supernodal_solve.h"

#include <dlfcn.h>

#include <algorithm>
#include <mutex>
#include <stdexcept>
#include <thread>

extern "C" {
void dtrsm_(const char* side, const char* uplo, const char* transa, const char* diag, const int* m, const int* n,
            const double* alpha, const double* a, const int* lda, double* b, const int* ldb);
void dgemm_(const char* transa, const char* transb, const int* m, const int* n, const int* k, const double* alpha,
            const double* a, const int* lda, const double* b, const int* ldb, const double* beta, double* c,
            const int* ldc);
}

namespace flexrom::core::detail {
namespace {

// OpenBLAS's thread count, when the BLAS is OpenBLAS (looked up at run time: other BLAS
// libraries have no such call and are left alone).
struct BlasThreads {
  using Set = void (*)(int);
  using Get = int (*)();
  Set set = reinterpret_cast<Set>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  Get get = reinterpret_cast<Get>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
};
const BlasThreads& blas_threads() {
  static const BlasThreads b;
  return b;
}

// Sequential BLAS inside the parallel phase, restored afterwards.
class SequentialBlas {
 public:
  SequentialBlas() {
    const auto& b = blas_threads();
    if (b.set && b.get) {
      saved_ = b.get();
      b.set(1);
    }
  }
  ~SequentialBlas() {
    if (saved_ > 0) blas_threads().set(saved_);
  }

 private:
  int saved_ = 0;
};

void trsm(char trans, int m, int n, const double* a, int lda, double* b, int ldb) {
  const double one = 1.0;
  dtrsm_("R", "L", &trans, "N", &m, &n, &one, a, &lda, b, &ldb);
}
void gemm(char tb, int m, int n, int k, double alpha, const double* a, int lda, const double* b, int ldb, double beta,
          double* c, int ldc) {
  dgemm_("N", &tb, &m, &n, &k, &alpha, a, &lda, b, &ldb, &beta, c, &ldc);
}

}  // namespace

SupernodalSolver::SupernodalSolver(const cholmod_factor& L, int threads) : L_(L) {
  if (!L.is_super || !L.is_ll || L.itype != CHOLMOD_LONG || L.xtype != CHOLMOD_REAL)
    throw std::invalid_argument("SupernodalSolver: needs a real supernodal LL' factor with long indices");
  n_ = long(L.n);
  nsuper_ = long(L.nsuper);
  super_ = static_cast<const long*>(L.super);
  pi_ = static_cast<const long*>(L.pi);
  px_ = static_cast<const long*>(L.px);
  ls_ = static_cast<const long*>(L.s);
  perm_ = static_cast<const long*>(L.Perm);
  lx_ = static_cast<const double*>(L.x);

  // Supernodal elimination tree: the parent of s holds its first off-diagonal row.
  std::vector<long> owner(static_cast<size_t>(n_)), parent(static_cast<size_t>(nsuper_), -1);
  std::vector<double> work(static_cast<size_t>(nsuper_)), subtree(static_cast<size_t>(nsuper_));
  for (long s = 0; s < nsuper_; ++s)
    for (long k = super_[s]; k < super_[s + 1]; ++k) owner[size_t(k)] = s;
  for (long s = 0; s < nsuper_; ++s) {
    const long nscol = super_[s + 1] - super_[s], nsrow = pi_[s + 1] - pi_[s];
    max_off_ = std::max(max_off_, nsrow - nscol);
    if (nsrow > nscol) parent[size_t(s)] = owner[size_t(ls_[pi_[s] + nscol])];
    work[size_t(s)] = double(nsrow) * double(nscol);
  }
  // Subtree work and first descendant; CHOLMOD's postordered supernodes have every subtree as
  // the contiguous range [first descendant, root].
  std::vector<long> first(static_cast<size_t>(nsuper_)), count(static_cast<size_t>(nsuper_), 1);
  for (long s = 0; s < nsuper_; ++s) first[size_t(s)] = s;
  subtree = work;
  bool postordered = true;
  for (long s = 0; s < nsuper_; ++s) {
    const long p = parent[size_t(s)];
    if (p < 0) continue;
    if (p <= s) postordered = false;
    else {
      subtree[size_t(p)] += subtree[size_t(s)];
      first[size_t(p)] = std::min(first[size_t(p)], first[size_t(s)]);
      count[size_t(p)] += count[size_t(s)];
    }
  }
  for (long s = 0; s < nsuper_ && postordered; ++s) postordered = count[size_t(s)] == s - first[size_t(s)] + 1;

  threads_ = threads > 0 ? threads : int(std::clamp(std::thread::hardware_concurrency(), 1u, 8u));
  double total = 0;
  for (double w : work) total += w;
  if (!postordered || total < 2e6) threads_ = 1;  // small factors: one thread, no split

  std::vector<char> is_top(static_cast<size_t>(nsuper_), 0);
  if (threads_ == 1) {
    std::fill(is_top.begin(), is_top.end(), 1);
  } else {
    // Subtree-to-thread mapping: split the heaviest candidate subtree (its root joins the top)
    // until the longest-processing-time assignment of the candidates to the threads is within
    // 5 % of even, or the top holds a fifth of the work.
    std::vector<std::vector<long>> children(static_cast<size_t>(nsuper_));
    std::vector<long> candidates;
    for (long s = 0; s < nsuper_; ++s)
      (parent[size_t(s)] < 0 ? candidates : children[size_t(parent[size_t(s)])]).push_back(s);
    double top_work = 0;
    std::vector<std::vector<long>> bins;
    for (;;) {
      std::sort(candidates.begin(), candidates.end(),
                [&](long a, long b) { return subtree[size_t(a)] > subtree[size_t(b)]; });
      bins.assign(size_t(threads_), {});
      std::vector<double> load(static_cast<size_t>(threads_), 0.0);
      double sum = 0;
      for (long c : candidates) {
        const size_t t = size_t(std::min_element(load.begin(), load.end()) - load.begin());
        bins[t].push_back(c);
        load[t] += subtree[size_t(c)];
        sum += subtree[size_t(c)];
      }
      const double worst = *std::max_element(load.begin(), load.end());
      if (candidates.empty() || worst <= 1.05 * sum / threads_ || top_work > 0.2 * total) break;
      const long c = candidates.front();
      candidates.erase(candidates.begin());
      is_top[size_t(c)] = 1;
      top_work += work[size_t(c)];
      for (long ch : children[size_t(c)]) candidates.push_back(ch);
    }
    ranges_.resize(size_t(threads_));
    for (int t = 0; t < threads_; ++t) {
      for (long r : bins[size_t(t)]) ranges_[size_t(t)].push_back({first[size_t(r)], r});
      std::sort(ranges_[size_t(t)].begin(), ranges_[size_t(t)].end());
    }
  }
  top_index_.assign(size_t(n_), -1);
  for (long s = 0; s < nsuper_; ++s) {
    if (!is_top[size_t(s)]) continue;
    top_.push_back(s);
    for (long k = super_[s]; k < super_[s + 1]; ++k) top_index_[size_t(k)] = top_cols_++;
  }
  top_buffers_.resize(size_t(threads_));
  work_buffers_.resize(size_t(threads_));
}

// L y = b for supernode s (see the header); updates of top columns go to `top` when given.
void SupernodalSolver::forward(long s, double* Y, double* top, long nrhs, double* work) const {
  const long k1 = super_[s], nscol = super_[s + 1] - k1, psi = pi_[s], nsrow = pi_[s + 1] - psi;
  const double* Ls = lx_ + px_[s];
  double* W = Y + k1 * nrhs;
  trsm('T', int(nrhs), int(nscol), Ls, int(nsrow), W, int(nrhs));
  const long noff = nsrow - nscol;
  if (noff == 0) return;
  gemm('T', int(nrhs), int(noff), int(nscol), 1.0, W, int(nrhs), Ls + nscol, int(nsrow), 0.0, work, int(nrhs));
  const long* rows = ls_ + psi + nscol;
  for (long r = 0; r < noff; ++r) {
    const long col = rows[r];
    double* __restrict y = (top && top_index_[size_t(col)] >= 0) ? top + top_index_[size_t(col)] * nrhs : Y + col * nrhs;
    const double* __restrict w = work + r * nrhs;
    for (long k = 0; k < nrhs; ++k) y[k] -= w[k];
  }
}

// Lᵀ x = y for supernode s: its ancestors' columns of Y are final.
void SupernodalSolver::backward(long s, double* Y, long nrhs, double* work) const {
  const long k1 = super_[s], nscol = super_[s + 1] - k1, psi = pi_[s], nsrow = pi_[s + 1] - psi;
  const double* Ls = lx_ + px_[s];
  double* W = Y + k1 * nrhs;
  const long noff = nsrow - nscol;
  if (noff > 0) {
    const long* rows = ls_ + psi + nscol;
    for (long r = 0; r < noff; ++r) std::copy_n(Y + rows[r] * nrhs, nrhs, work + r * nrhs);
    gemm('N', int(nrhs), int(nscol), int(noff), -1.0, work, int(nrhs), Ls + nscol, int(nsrow), 1.0, W, int(nrhs));
  }
  trsm('N', int(nrhs), int(nscol), Ls, int(nsrow), W, int(nrhs));
}

void SupernodalSolver::solve(const double* b, double* x, long nrhs) const {
  if (nrhs <= 0) return;
  std::lock_guard<std::mutex> lock(mutex_);  // one solve at a time: the buffers are shared
  const long n = n_;
  const int T = threads_;
  const long nwork = std::max<long>(max_off_, 1) * nrhs;
  double* Y = y_.data(size_t(n * nrhs));
  // Y(:, i) = b(P(i), :): permuted and transposed.
  for (long i = 0; i < n; ++i) {
    const long src = perm_ ? perm_[i] : i;
    for (long c = 0; c < nrhs; ++c) Y[i * nrhs + c] = b[src + c * n];
  }

  // Forward: the subtrees in parallel, then the top.
  if (T > 1) {
    {
      SequentialBlas sequential;
      auto run = [&](int t) {
        double* top = top_buffers_[size_t(t)].data(size_t(top_cols_ * nrhs));
        std::fill_n(top, top_cols_ * nrhs, 0.0);
        double* work = work_buffers_[size_t(t)].data(size_t(nwork));
        for (auto [a, z] : ranges_[size_t(t)])
          for (long s = a; s <= z; ++s) forward(s, Y, top, nrhs, work);
      };
      std::vector<std::thread> pool;
      for (int t = 1; t < T; ++t) pool.emplace_back(run, t);
      run(0);
      for (auto& th : pool) th.join();
    }
    for (long s : top_)
      for (long k = super_[s]; k < super_[s + 1]; ++k) {
        double* y = Y + k * nrhs;
        for (int t = 0; t < T; ++t) {
          const double* u = top_buffers_[size_t(t)].data(0) + top_index_[size_t(k)] * nrhs;
          for (long c = 0; c < nrhs; ++c) y[c] += u[c];
        }
      }
  }
  double* work = work_buffers_[0].data(size_t(nwork));
  for (long s : top_) forward(s, Y, nullptr, nrhs, work);

  // Backward: the top, then the subtrees in parallel.
  for (auto it = top_.rbegin(); it != top_.rend(); ++it) backward(*it, Y, nrhs, work);
  if (T > 1) {
    SequentialBlas sequential;
    auto run = [&](int t) {
      double* w = work_buffers_[size_t(t)].data(size_t(nwork));
      const auto& rs = ranges_[size_t(t)];
      for (auto r = rs.rbegin(); r != rs.rend(); ++r)
        for (long s = r->second; s >= r->first; --s) backward(s, Y, nrhs, w);
    };
    std::vector<std::thread> pool;
    for (int t = 1; t < T; ++t) pool.emplace_back(run, t);
    run(0);
    for (auto& th : pool) th.join();
  }
  for (long i = 0; i < n; ++i) {
    const long dst = perm_ ? perm_[i] : i;
    for (long c = 0; c < nrhs; ++c) x[dst + c * n] = Y[i * nrhs + c];
  }
}

}  // namespace flexrom::core::detail
