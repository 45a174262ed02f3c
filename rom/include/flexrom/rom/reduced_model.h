#pragma once
// rom::ReducedModel: a reduced component (Craig–Bampton, METHODS.md §2) as a value that can be
// saved, read back and solved like a model: dense K_r, M_r on the reduced coordinates, which DOF
// each coordinate is, the recovery rows for output DOFs, the mode tables and the provenance.
//
// Reduced coordinates q, in this order:
//   boundary  (grid, component) of the component's a-set: physical interface DOFs;
//   modal     fixed-interface normal modes, named as Nastran names q-set SPOINTs;
//   residual  residual vectors (RESVEC), also SPOINT-named, after the modal ones.
// Physical displacements of output DOFs: u_out = R q (R = the rows of T = [[I, 0], [Ψ, Φ]] that
// the outputs need, METHODS.md §2 "Recovery").
#include <Eigen/Dense>
#include <array>
#include <map>
#include <string>
#include <vector>

#include "flexrom/core/model.h"
#include "flexrom/core/structural_matrices.h"

namespace flexrom::rom {

using core::DofRef;

struct ReducedModel {
  enum class Kind { Boundary, Modal, Residual };
  struct Coordinate {
    Kind kind = Kind::Boundary;
    DofRef dof;  // Boundary: (grid, 1..6); Modal/Residual: (SPOINT id, 0)
  };
  std::vector<Coordinate> coordinates;
  Eigen::MatrixXd K, M;  // reduced stiffness and mass, symmetric

  // Recovery: u(output_dofs[k]) = recovery.row(k) · q, in each grid's displacement system.
  std::vector<DofRef> output_dofs;
  Eigen::MatrixXd recovery;

  // Mode tables. fixed_interface_hz: the kept fixed-interface modes; residual_hz: the residual
  // vectors' frequencies after their own small eigenproblem (METHODS.md §2); orthogonal_hz: the
  // eigenvalues of (K_r, M_r) (orthogonalized basis, what Adams shows).
  Eigen::VectorXd fixed_interface_hz, residual_hz, orthogonal_hz;
  // Z: M_r-normalized eigenvectors of (K_r, M_r), columns ascending (empty if not computed); one
  // per finite eigenvalue: directions of the reduced coordinates without mass are no modes.
  Eigen::MatrixXd orthogonal_basis;

  // What the component did with each of the six components of a grid (every grid of the
  // component; older files: boundary and output grids), so that an assembly joins only what the
  // component carries:
  //   Boundary   a boundary coordinate of the reduced model;
  //   Held       constrained in the component's deck (SPC, GRID PS): held wherever the grid is;
  //   Singular   removed by AUTOSPC (no stiffness in the component): the component adds nothing;
  //   Condensed  an interior DOF (or dependent on an RBE2/RBE3): the component's coordinates
  //              determine it (recovery rows); it is not a DOF anyone else can join;
  //   Unknown    not recorded (a file from before the record, without recovery rows).
  enum class DofStatus { Boundary = 0, Held = 1, Singular = 2, Condensed = 3, Unknown = -1 };
  // Position (basic) and displacement coordinate system of every grid of the component (files
  // written before the DOF status: boundary and output grids), so that an assembly can check that
  // a shared grid is the same grid.
  struct GridInfo {
    Eigen::Vector3d x{0, 0, 0};
    int cd = 0;
    std::array<DofStatus, 6> status{DofStatus::Unknown, DofStatus::Unknown, DofStatus::Unknown,
                                    DofStatus::Unknown, DofStatus::Unknown, DofStatus::Unknown};
  };
  std::map<int, GridInfo> grids;

  // Provenance: source deck, producer, options in words, date, and anything else worth keeping.
  std::map<std::string, std::string> provenance;

  long size() const { return static_cast<long>(coordinates.size()); }
  long count(Kind k) const;
  // Grids with at least one boundary coordinate, ascending.
  std::vector<int> boundary_grids() const;
  std::vector<DofRef> boundary_dofs() const;
  // The coordinates as a DofMap (boundary DOFs and SPOINTs with component 0).
  core::DofMap dof_map() const;
  // Row of an output DOF in `recovery`, -1 when it is not an output.
  long output_row(const DofRef& d) const;
  // Interface forces at the boundary coordinates (rows in coordinate order of the boundary
  // ones): F_b = (K_r q + M_r q̈)_b, what the component's boundary DOFs take from the rest of the
  // structure (plus any external load applied to the component, which the caller subtracts).
  // q, q̈: reduced coordinates as columns; q̈ may be empty (statics).
  Eigen::MatrixXd interface_forces(const Eigen::MatrixXd& q, const Eigen::MatrixXd& qdd = {}) const;
  // Sparse copies of K_r and M_r (full symmetric storage), for the core solvers.
  core::StructuralMatrices as_structural() const;
};

// HDF5 (rom/src/reduced_model_io.cpp). Schema:
//   /reduced/K, /reduced/M                    (n × n)
//   /reduced/kind                             (n: 0 boundary, 1 modal, 2 residual)
//   /reduced/id, /reduced/component           (n: grid or SPOINT id; component 1..6 or 0)
//   /recovery/matrix                          (n_out × n)
//   /recovery/node_id, /recovery/component    (n_out)
//   /grids/id, /grids/x (n_grids × 3, basic), /grids/cd
//   /grids/dof_status                         (6 n_grids: grid k's components 1..6 at 6k..6k+5;
//                                              DofStatus: 0 boundary, 1 held, 2 singular,
//                                              3 condensed, -1 unknown). Files without it
//                                              (written before it) are read with the status
//                                              inferred: boundary coordinates, and for grids
//                                              with recovery rows a zero row held, else condensed.
//   /modes/fixed_interface_hz, /modes/residual_hz, /modes/orthogonal_hz, /modes/orthogonal_basis
//   attributes on /: format = "flexrom reduced model 1", and every provenance entry.
void write_reduced_model(const ReducedModel& r, const std::string& path);
// Throws InputError naming the file when it is not a flexrom reduced model or is inconsistent.
ReducedModel read_reduced_model(const std::string& path);
// True when `path` is an HDF5 file that holds a flexrom reduced model.
bool is_reduced_model_file(const std::string& path);

// Nastran DMIG punch cards (rom/src/dmig_punch.cpp): K_r and M_r as DMIG matrices `kname` and
// `mname` (form 6, symmetric, upper triangle by columns, large field), with the SPOINT cards for
// the modal coordinates, ready for K2GG = kname, M2GG = mname in case control.
struct DmigOptions {
  std::string stiffness_name = "KAAX", mass_name = "MAAX";
  double drop_below = 0;  // |value| ≤ drop_below · max|column| is not written (0: only exact zeros)
};
void write_dmig(const ReducedModel& r, const std::string& path, const DmigOptions& options = {});

}  // namespace flexrom::rom
