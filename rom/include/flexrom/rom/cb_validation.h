#pragma once
// Static validation of a Craig–Bampton model against its full model ([CB] §4.1, Eq. 3;
// METHODS.md §2): the component held at some of its boundary DOFs (its attachment points; the
// other boundary DOFs stay free), a force at one grid, and the
// deflection magnitude there, full versus reduced:
//   Δd% = (|d_full| − |d_red|) / |d_full| × 100.
// And the force comparison of Eq. 4 for constraint forces F at attachments:
//   ΔF% = (|F_full| − |F_red|) / |F_full| × 100,  θ = angle(F_full, F_red).
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "flexrom/rom/craig_bampton.h"

namespace flexrom::rom {

struct StaticCheckOptions {
  int load_grid = 0;                                         // must be an output grid of the reduced model
  Eigen::Vector3d direction = Eigen::Vector3d(1, 1, 1).normalized();  // the paper's trisectrix
  double magnitude = 1000.0;                                 // N (the model's force unit)
  core::FactorizationOptions factorization;
};

struct StaticCheck {
  bool ok = false;
  std::string message;
  Eigen::Vector3d d_full{0, 0, 0}, d_red{0, 0, 0};  // translation of the load grid (its CD system)
  double delta_d_percent = 0;
};

// Full: K_ff u_f = f_f on the a-set without the held DOFs (one sparse factorization); reduced:
// K_r on the coordinates that are not held (dense), u = R q. Every held DOF must be a boundary
// DOF of the reduced model.
StaticCheck check_static(const Component& c, const ReducedModel& r, const std::vector<DofRef>& held,
                         const StaticCheckOptions& options);
// Several reduced models of the same component (e.g. with and without residual vectors) against
// one full solution.
std::vector<StaticCheck> check_static(const Component& c, const std::vector<const ReducedModel*>& models,
                                      const std::vector<DofRef>& held, const StaticCheckOptions& options);

struct ForceComparison {
  double delta_f_percent = 0;  // Eq. 4
  double angle_deg = 0;
};
ForceComparison compare_forces(const Eigen::Vector3d& f_full, const Eigen::Vector3d& f_red);

}  // namespace flexrom::rom
