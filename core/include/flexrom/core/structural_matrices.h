#pragma once
// Assembly of the g-set (6 DOFs per grid, in each grid's displacement system) and the
// constraint transformation to the independent a-set (METHODS.md §1):
//   u_g = T u_a + u_enforced,   K_aa = Tᵀ K_gg T,   M_aa = Tᵀ M_gg T.
// SPC (case control SPC set, SPCADD, GRID PS) rows of T are zero; RBE2/RBE3 dependent rows
// hold their constraint equations resolved to independent DOFs; AUTOSPC removes singular DOFs.
#include <Eigen/Sparse>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "flexrom/core/model.h"

namespace flexrom::core {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, long>;

// (grid, component) <-> equation index.
class DofMap {
 public:
  DofMap() = default;
  explicit DofMap(std::vector<DofRef> dofs);
  long size() const { return static_cast<long>(dofs_.size()); }
  const DofRef& dof(long i) const { return dofs_[static_cast<size_t>(i)]; }
  const std::vector<DofRef>& dofs() const { return dofs_; }
  // -1 when the DOF is not in this set.
  long index(const DofRef& d) const;
  long index(int grid, int component) const { return index(DofRef{grid, component}); }
  std::string describe(long i) const;  // "GRID 12 component 4"

 private:
  std::vector<DofRef> dofs_;
  std::vector<std::pair<DofRef, long>> sorted_;
};

// Eigen 3.4's SparseMatrix has no move constructor or assignment: moving one copies it (0.7 GB
// for the 1M-DOF wing box's K), and `A = {}` copies an empty matrix into A, keeping the storage.
// The structs below that hold model-size matrices therefore move by swapping, and release()
// frees a matrix's storage.
inline void release(SparseMatrix& A) { SparseMatrix().swap(A); }

struct StructuralMatrices {
  DofMap gset;          // all grids × 6, grids sorted by id
  SparseMatrix K, M;    // g-set, full symmetric storage

  StructuralMatrices() = default;
  StructuralMatrices(const StructuralMatrices&) = default;
  StructuralMatrices& operator=(const StructuralMatrices&) = default;
  StructuralMatrices(StructuralMatrices&& o) noexcept { swap(o); }
  StructuralMatrices& operator=(StructuralMatrices&& o) noexcept {
    swap(o);
    return *this;
  }
  void swap(StructuralMatrices& o) noexcept {
    std::swap(gset, o.gset);
    K.swap(o.K);
    M.swap(o.M);
  }
};

StructuralMatrices assemble(const Model& model);

// Displacement directions (columns) of a grid, in basic.
Eigen::Matrix3d grid_axes(const Model& model, const Grid& g);

struct ConstraintOptions {
  std::optional<int> spc_set;  // case control SPC =
  bool autospc = true;         // PARAM,AUTOSPC (default YES, as Nastran SOL 101/103)
  double autospc_eps = 1e-8;   // singular when λ_min(3x3 block) < eps · λ_max
  // Grids AUTOSPC leaves alone: boundary grids of reduced components, whose stiffness lives in
  // the components' modal coordinates (a statically determinate boundary has none of its own).
  std::set<int> autospc_exempt;
  std::string validate() const;
};

struct ConstraintSummary {
  long n_spc = 0, n_dependent = 0, n_independent = 0;
  std::vector<DofRef> autospc;  // DOFs AUTOSPC constrained
  std::string report() const;   // one line per fact, for the terminal
};

struct ReducedSystem {
  DofMap aset;
  SparseMatrix T;              // g × a
  Eigen::VectorXd u_enforced;  // g-set values from SPC D fields
  SparseMatrix K, M;           // a × a
  ConstraintSummary summary;
  // u_g from a-set displacements (columns).
  Eigen::MatrixXd expand(const Eigen::MatrixXd& ua, bool with_enforced = true) const;

  ReducedSystem() = default;
  ReducedSystem(const ReducedSystem&) = default;
  ReducedSystem& operator=(const ReducedSystem&) = default;
  ReducedSystem(ReducedSystem&& o) noexcept { swap(o); }
  ReducedSystem& operator=(ReducedSystem&& o) noexcept {
    swap(o);
    return *this;
  }
  void swap(ReducedSystem& o) noexcept {
    std::swap(aset, o.aset);
    T.swap(o.T);
    u_enforced.swap(o.u_enforced);
    K.swap(o.K);
    M.swap(o.M);
    std::swap(summary, o.summary);
  }
};

ReducedSystem apply_constraints(const Model& model, const StructuralMatrices& g,
                                const ConstraintOptions& options);

// Loads of one load set id (FORCE, MOMENT, GRAV, LOAD combinations) on the g-set.
Eigen::VectorXd load_vector(const Model& model, const StructuralMatrices& g, int sid);

}  // namespace flexrom::core
