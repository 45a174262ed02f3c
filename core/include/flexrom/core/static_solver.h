#pragma once
// Linear statics K_aa u_a = Tᵀ (f_g − K_gg u_enforced) for many load cases on one factorization.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "flexrom/core/factorization.h"
#include "flexrom/core/structural_matrices.h"

namespace flexrom::core {

struct StaticOptions {
  FactorizationOptions factorization;
};

struct StaticSummary {
  bool ok = false;
  std::string message;
  long failed_dof = -1;  // a-set index of the first non-positive pivot (mechanism)
  double factor_seconds = 0, solve_seconds = 0;
  double max_residual = 0;  // ‖K u − f‖ / ‖f‖ over the cases
  std::vector<std::string> warnings;  // e.g. loads applied to DOFs that AUTOSPC removed
};

// loads_g: g-set load vectors (columns). Returns g-set displacements (columns).
StaticSummary solve_static(const StructuralMatrices& g, const ReducedSystem& rs,
                           const Eigen::MatrixXd& loads_g, Eigen::MatrixXd& displacements_g,
                           const StaticOptions& options = {});

}  // namespace flexrom::core
