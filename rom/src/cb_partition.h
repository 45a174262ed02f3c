#pragma once
// Boundary/interior partition of a component's a-set for the Craig–Bampton reduction, and the
// pieces of the reduction that work row by row on the constraint transformation u_g = T u_a:
// unit loads for residual vectors and recovery rows (METHODS.md §2).
#include <Eigen/Dense>
#include <array>
#include <vector>

#include "flexrom/rom/craig_bampton.h"

namespace flexrom::rom {

struct Partition {
  std::vector<long> boundary, interior;  // a-set indices, ascending
  std::vector<long> position;            // a-set index -> position in boundary or interior
  std::vector<char> is_boundary;         // per a-set index
  core::SparseMatrix K_ii, K_ib, M_ii, M_ib;
  Eigen::MatrixXd K_bb, M_bb;
  long n_boundary() const { return long(boundary.size()); }
  long n_interior() const { return long(interior.size()); }
};

// Throws InputError when a boundary DOF is not an independent DOF of the a-set (constrained by
// SPC or AUTOSPC, or dependent on an RBE2/RBE3), or when nothing is left in the interior.
Partition partition(const core::ReducedSystem& a, const std::vector<DofRef>& boundary);

// Interior parts of unit loads at g-set DOFs (one column each, f_a = Tᵀ e_g); loads that act only
// on boundary DOFs have no interior part and are skipped. A DOF where a load does nothing
// (removed by SPC or AUTOSPC) is an InputError that names it as `what` ("residual vector DOF"),
// unless `loaded` is given: it then says, per DOF, whether it got a column (1) or not (0).
Eigen::MatrixXd interior_unit_loads(const Component& c, const Partition& p, const std::vector<DofRef>& dofs,
                                    const std::string& what, std::vector<char>* loaded = nullptr);

// What the reduction does with each of a grid's six components (ReducedModel::DofStatus):
// boundary, interior or dependent (condensed), SPC/PS (held) or AUTOSPC (singular).
void grid_status(const Component& c, const Partition& p, ReducedModel& r);  // every grid of r.grids

// Rows of T_g · [[I, 0], [Ψ, Φ_all]] for all six components of each grid (boundary and interior
// coordinates in the reduced order); fills r.output_dofs and r.recovery.
void recovery_rows(const Component& c, const Partition& p, const Eigen::MatrixXd& psi,
                   const Eigen::MatrixXd& phi_all, const std::vector<int>& grids, ReducedModel& r);

}  // namespace flexrom::rom
