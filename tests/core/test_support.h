#pragma once
// Helpers shared by the core unit tests: temporary folders, deck text in free-field format, and
// a static solve of several load sets on one factorization.
#include <Eigen/Dense>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "flexrom/core/bdf_reader.h"
#include "flexrom/core/static_solver.h"
#include "flexrom/core/structural_matrices.h"

namespace flexrom::test {

// A finite-element-like SPD matrix: an nx × ny × nz grid of nodes with `dofs` DOFs each, every
// pair of neighbours along the grid lines and the in-plane diagonals coupled by a random element
// matrix Bᵀ B (B random (dofs + 2) × 2 dofs), plus a small diagonal so that it is definite.
inline flexrom::core::SparseMatrix grid_matrix(int nx, int ny, int nz, int dofs, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const long n = long(dofs) * nx * ny * nz;
  std::vector<Eigen::Triplet<double, long>> t;
  auto node = [&](int i, int j, int k) { return (long(k) * ny + j) * nx + i; };
  auto couple = [&](long a, long b) {
    Eigen::MatrixXd B(dofs + 2, 2 * dofs);
    for (long k = 0; k < B.size(); ++k) B.data()[k] = u(rng);
    Eigen::MatrixXd k = B.transpose() * B;
    for (int r = 0; r < 2 * dofs; ++r)
      for (int c = 0; c < 2 * dofs; ++c)
        t.emplace_back((r < dofs ? dofs * a : dofs * b) + r % dofs, (c < dofs ? dofs * a : dofs * b) + c % dofs,
                       k(r, c));
  };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        if (i + 1 < nx) couple(node(i, j, k), node(i + 1, j, k));
        if (j + 1 < ny) couple(node(i, j, k), node(i, j + 1, k));
        if (k + 1 < nz) couple(node(i, j, k), node(i, j, k + 1));
        if (i + 1 < nx && j + 1 < ny) couple(node(i, j, k), node(i + 1, j + 1, k));
      }
  for (long d = 0; d < n; ++d) t.emplace_back(d, d, 0.1);
  flexrom::core::SparseMatrix A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}


// A fresh folder under the system temporary directory, removed with everything in it.
class TempDir {
 public:
  TempDir() {
    static std::atomic<int> counter{0};
    auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
    std::random_device rd;  // distinct across processes (ctest -j runs tests in parallel)
    for (int attempt = 0;; ++attempt) {
      path_ = std::filesystem::temp_directory_path() /
              ("flexrom_core_tests_" + std::to_string(stamp) + "_" + std::to_string(rd()) + "_" +
               std::to_string(counter++));
      if (std::filesystem::create_directories(path_)) break;  // false: it already existed
      if (attempt > 100) throw std::runtime_error("cannot create a fresh temporary folder");
    }
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  // Writes `text` to path()/relative (creating folders) and returns the full path.
  std::string write(const std::string& relative, const std::string& text) const {
    std::filesystem::path p = path_ / relative;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream out(p, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + p.string());
    return p.string();
  }

 private:
  std::filesystem::path path_;
};

// A real number as a Nastran field: full precision, always with a '.' or an exponent.
inline std::string real(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17G", v);
  std::string s(buf);
  if (s.find_first_of(".E") == std::string::npos) s += ".";
  return s;
}

// One free-field card: fields joined by commas (strings used verbatim).
inline std::string card(std::initializer_list<std::string> fields) {
  std::string s;
  for (const auto& f : fields) s += (s.empty() ? "" : ",") + f;
  return s + "\n";
}

// The message of the InputError that reading a deck text throws ("<no error thrown>" if none).
inline std::string message_of(const std::string& text, const std::string& name = "err.bdf") {
  try {
    core::read_model_text(text, name);
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("<not an InputError: ") + e.what() + ">";
  }
  return "<no error thrown>";
}

inline std::string id(int i) { return std::to_string(i); }

// A free-field card of any length: eight data fields per line, then continuation lines.
inline std::string long_card(const std::vector<std::string>& fields) {
  std::string s = fields[0];
  for (size_t i = 1; i < fields.size(); ++i) {
    if (i > 1 && (i - 1) % 8 == 0) s += "\n";
    s += "," + fields[i];
  }
  return s + "\n";
}

inline std::string grid(int id, const Eigen::Vector3d& x, int cp = 0, int cd = 0,
                        const std::string& ps = "") {
  return card({"GRID", std::to_string(id), cp ? std::to_string(cp) : "", real(x[0]), real(x[1]),
               real(x[2]), cd ? std::to_string(cd) : "", ps});
}

inline std::string force(int sid, int g, double scale, const Eigen::Vector3d& n, int cid = 0,
                         bool moment = false) {
  return card({moment ? "MOMENT" : "FORCE", std::to_string(sid), std::to_string(g),
               cid ? std::to_string(cid) : "", real(scale), real(n[0]), real(n[1]), real(n[2])});
}

// Static solution of several load sets with one SPC set.
struct StaticRun {
  core::Model model;
  core::StructuralMatrices g;
  core::ReducedSystem rs;
  core::StaticSummary summary;
  Eigen::MatrixXd U;  // g-set displacements, one column per load set
  std::vector<int> sids;

  // Displacement (grid, component 1..6) of load set column k.
  double u(int grid, int component, long k = 0) const {
    long i = g.gset.index(grid, component);
    if (i < 0) throw std::out_of_range("no DOF " + std::to_string(grid) + "/" + std::to_string(component));
    return U(i, k);
  }
  Eigen::Vector3d translation(int grid, long k = 0) const {
    return {u(grid, 1, k), u(grid, 2, k), u(grid, 3, k)};
  }
  Eigen::Vector3d rotation(int grid, long k = 0) const {
    return {u(grid, 4, k), u(grid, 5, k), u(grid, 6, k)};
  }
};

inline StaticRun solve_static(const std::string& bulk, std::optional<int> spc_set,
                              const std::vector<int>& sids, const std::string& name = "test.bdf") {
  StaticRun r;
  r.model = core::read_model_text(bulk, name);
  r.g = core::assemble(r.model);
  core::ConstraintOptions co;
  co.spc_set = spc_set;
  r.rs = core::apply_constraints(r.model, r.g, co);
  Eigen::MatrixXd F(r.g.gset.size(), static_cast<long>(sids.size()));
  for (size_t k = 0; k < sids.size(); ++k) F.col(static_cast<long>(k)) = core::load_vector(r.model, r.g, sids[k]);
  r.summary = core::solve_static(r.g, r.rs, F, r.U);
  r.sids = sids;
  return r;
}

// |a − b| / |b| (|a − b| when b == 0).
inline double rel_err(double a, double b) {
  double d = std::abs(a - b);
  return b != 0 ? d / std::abs(b) : d;
}

}  // namespace flexrom::test
