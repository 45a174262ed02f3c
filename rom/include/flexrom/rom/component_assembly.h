#pragma once
// Assembly of reduced components (Craig–Bampton ReducedModels) and a plain finite element part
// through shared boundary grids into one model that the core eigen and static solvers accept
// like any other (METHODS.md §2; Nastran's DMIG/K2GG route does the same).
//
// The assembled g-set is the FE part's (6 DOFs per grid) followed by every component's modal
// and residual coordinates (SPOINTs, component 0). Each component's K_r and M_r are added on its
// boundary DOFs and its own SPOINTs; then core::apply_constraints applies the FE part's SPCs,
// rigid elements and AUTOSPC to the whole, so a grid that only a component stiffens is not
// removed.
#include <string>
#include <vector>

#include "flexrom/core/model.h"
#include "flexrom/core/structural_matrices.h"
#include "flexrom/rom/reduced_model.h"

namespace flexrom::rom {

struct AssembledModel {
  core::Model model;              // the FE part, with every component's boundary grids
  core::StructuralMatrices g;     // FE g-set + components' SPOINTs; K, M include the components
  std::vector<std::vector<long>> coordinate_index;
  // Constraint options for core::apply_constraints on the assembly: AUTOSPC exempts the
  // components' boundary grids (component_assembly.cpp); set spc_set as for any model.
  core::ConstraintOptions constraint_options;  // per component: g-set index of each reduced coordinate
  // Physical displacements (g-set columns of u) at a component's output DOFs: R q with q
  // gathered from the assembled solution.
  Eigen::MatrixXd recover(size_t component, const ReducedModel& r, const Eigen::MatrixXd& u_g) const;
};

// `fe` may be empty (no grids): the components' boundary grids are then created from their
// stored positions (basic displacement systems only). A boundary grid of a component that the FE
// part defines elsewhere, or in another displacement system, is an InputError; so is an SPOINT id
// used by two components.
AssembledModel assemble_components(core::Model fe, const std::vector<ReducedModel>& components,
                                   const std::vector<std::string>& names = {});

}  // namespace flexrom::rom
