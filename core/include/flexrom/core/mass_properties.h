#pragma once
// Rigid-body mass properties (Nastran's grid point weight generator, METHODS.md §1):
// with D the six rigid-body vectors of the g-set about a reference point, M_rb = Dᵀ M D.
#include <Eigen/Dense>

#include "flexrom/core/structural_matrices.h"

namespace flexrom::core {

struct MassProperties {
  Eigen::Vector3d reference{0, 0, 0};     // GRDPNT grid position (basic), or the origin
  int reference_grid = 0;
  Eigen::Matrix<double, 6, 6> rigid_mass;  // Dᵀ M D about the reference, basic axes
  double mass = 0;
  Eigen::Vector3d cg{0, 0, 0};             // basic
  Eigen::Matrix3d inertia_cg;              // tensor about the cg, basic axes
  Eigen::Matrix3d inertia_reference;       // tensor about the reference point
};

// Rigid-body vectors of every g-set DOF about `reference` (g × 6).
Eigen::MatrixXd rigid_body_vectors(const Model& model, const DofMap& gset, const Eigen::Vector3d& reference);
// reference_grid = 0: basic origin (or PARAM,GRDPNT when set).
MassProperties mass_properties(const Model& model, const StructuralMatrices& g, int reference_grid = -1);

}  // namespace flexrom::core
