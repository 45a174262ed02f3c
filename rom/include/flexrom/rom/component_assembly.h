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
//
// Only what the components carry is joined. Of the six components of a shared boundary grid,
// each component says (ReducedModel::GridInfo::status) whether it is a boundary coordinate, held
// by the component's SPC/PS, removed by its AUTOSPC, or condensed as interior. In the assembly a
// DOF is
//   held          when a component holds it (SPC or GRID PS: a property of the grid), or when
//                 nothing carries it (no component's boundary, no FE element);
//   free          when a component has it as a boundary DOF, or the FE part connects to it;
//   not a DOF     when a component condensed it and nothing else carries it: it is removed, and
//                 its displacement comes from that component's recovery rows (fill_condensed);
// and a DOF that is a boundary DOF of one component but condensed in another, or that the FE
// part connects to while a component condensed it, is an InputError naming both.
//
// Modal coordinates keep the SPOINT ids they were reduced with unless those collide with a grid
// or an earlier component's; a colliding component's modal coordinates are renumbered to the
// next free block (ids from a multiple of 1000, plus 1), as Nastran numbers superelements' q-sets
// in the residual. `modal_coordinates` says which assembled SPOINT is which component's.
#include <string>
#include <vector>

#include "flexrom/core/model.h"
#include "flexrom/core/structural_matrices.h"
#include "flexrom/rom/reduced_model.h"

namespace flexrom::rom {

struct AssembledModel {
  core::Model model;              // the FE part, with every component's boundary grids
  core::StructuralMatrices g;     // FE g-set + components' SPOINTs; K, M include the components
  // per component: g-set index of each reduced coordinate
  std::vector<std::vector<long>> coordinate_index;
  // Constraint options for core::apply_constraints on the assembly: AUTOSPC exempts the
  // components' boundary grids (component_assembly.cpp); set spc_set as for any model.
  core::ConstraintOptions constraint_options;

  // Every component's modal and residual coordinates: the assembled SPOINT id, the component
  // (index into the components given), and the id it has in that component's reduced model.
  struct ModalCoordinate {
    int spoint = 0;
    size_t component = 0;
    int original = 0;
    ReducedModel::Kind kind = ReducedModel::Kind::Modal;
  };
  std::vector<ModalCoordinate> modal_coordinates;
  std::vector<char> renumbered;  // per component: its modal coordinates were renumbered

  // Components of shared boundary grids that are not free DOFs of the assembly (held through
  // GRID PS of `model`): why (Held: a component's SPC/PS; Singular or Unknown: nothing carries
  // it; Condensed: a component condensed it) and which component decided it.
  struct RemovedDof {
    DofRef dof;
    ReducedModel::DofStatus why = ReducedModel::DofStatus::Held;
    size_t component = 0;
  };
  std::vector<RemovedDof> removed;
  // Boundary DOFs of a component that another component holds (SPC/PS): held in the assembly.
  std::vector<RemovedDof> boundary_held;

  // Physical displacements (g-set columns of u) at a component's output DOFs: R q with q
  // gathered from the assembled solution.
  Eigen::MatrixXd recover(size_t component, const ReducedModel& r, const Eigen::MatrixXd& u_g) const;
  // Rows of u_g (g-set) at the condensed DOFs, from the condensing component's recovery rows
  // (where it has them): u = R q. `components` as given to assemble_components.
  void fill_condensed(const std::vector<ReducedModel>& components, Eigen::MatrixXd& u_g) const;
};

// `fe` may be empty (no grids): the components' boundary grids are then created from their
// stored positions (basic displacement systems only). A boundary grid of a component that the FE
// part or another component has elsewhere, or in another displacement system, is an InputError;
// so is a DOF claimed inconsistently (above).
AssembledModel assemble_components(core::Model fe, const std::vector<ReducedModel>& components,
                                   const std::vector<std::string>& names = {});

}  // namespace flexrom::rom
