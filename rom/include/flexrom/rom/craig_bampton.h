#pragma once
// rom::CraigBampton: Craig–Bampton reduction of a component with residual vectors and an
// orthogonalized basis (METHODS.md §2, [CB] §3.1).
//
// The component's a-set (after SPC, RBE2/RBE3 and AUTOSPC, core::apply_constraints) is split
// into boundary DOFs b and interior DOFs i. One CHOLMOD factorization of K_ii serves the
// constraint modes Ψ = −K_ii⁻¹ K_ib, the fixed-interface modes (shift-invert at σ = 0) and the
// residual vectors X = K_ii⁻¹ F_i. A free-free component works when its boundary holds the
// rigid-body motion (K_ii then is positive definite); otherwise the factorization fails and the
// summary names the interior DOF where it did.
#include <Eigen/Dense>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "flexrom/core/factorization.h"
#include "flexrom/core/structural_matrices.h"
#include "flexrom/rom/reduced_model.h"

namespace flexrom::rom {

struct CraigBamptonOptions {
  std::vector<DofRef> boundary;       // g-set DOFs; those not in the a-set are an error
  int n_modes = 20;                   // fixed-interface modes to keep (0: none)
  std::optional<double> f_cut_hz;     // instead: every fixed-interface mode below this frequency
  std::vector<DofRef> resvec;         // interior DOFs loaded by unit forces (RESVEC)
  std::vector<int> output_grids;      // recovery rows (all six components of each grid)
  bool orthogonalize = true;          // eigenproblem of (K_r, M_r): orthogonal_hz, orthogonal_basis
  int first_spoint = 900001;          // id of the first modal coordinate
  double resvec_drop = 1e-10;         // residual vectors with relative mass norm below this: dependent
  double tolerance = 1e-10;           // eigen residual
  int block_size = 0;                 // fixed-interface modes: right-hand sides per block (0: n/4 in [8, 48])
  core::FactorizationOptions factorization;
  std::function<void(const std::string&)> progress;  // one line per step; empty = quiet
  std::string validate() const;
};

struct CraigBamptonSummary {
  bool ok = false;
  std::string message;            // why not, in words
  long failed_dof = -1;           // a-set index of a zero pivot in K_ii
  long n_aset = 0, n_boundary = 0, n_interior = 0, n_modes = 0, n_resvec = 0;
  long resvec_dropped = 0;        // linearly dependent (on the modes or each other) and dropped
  double factor_seconds = 0, constraint_mode_seconds = 0, modes_seconds = 0, resvec_seconds = 0;
  double reduce_seconds = 0, total_seconds = 0;
  long operator_solves = 0, block_solves = 0;  // eigen solves with the K_ii factor
  double max_mode_residual = 0;   // ‖K_ii φ − λ M_ii φ‖ / ‖K_ii φ‖
  std::string report() const;     // several lines for the terminal
};

// The component in a form the reduction needs: its a-set system (K, M, T) and its g-set matrices.
struct Component {
  const core::Model& model;
  const core::StructuralMatrices& g;
  const core::ReducedSystem& a;
};

// Reduce. On failure the summary says why and the returned model is empty.
ReducedModel craig_bampton(const Component& c, const CraigBamptonOptions& options, CraigBamptonSummary& summary);

// Boundary DOFs from a deck (ASET/ASET1/QSET1 are read into Model::aset): sorted, unique.
std::vector<DofRef> deck_boundary(const core::Model& model);
// Every a-set component of the given grids, sorted (components AUTOSPC or SPC removed are skipped).
std::vector<DofRef> grid_dofs(const core::ReducedSystem& a, const core::StructuralMatrices& g,
                              const std::vector<int>& grids);

// Why a DOF is not an independent a-set DOF of the component, naming the card: "held by GRID 5
// PS=126 (deck.bdf:12)", "held by SPC1 set 1 (deck.bdf:40)", "removed by AUTOSPC (no stiffness
// there)", "dependent on RBE2 7 (deck.bdf:30)", "not in the model"; empty when it is one.
std::string not_independent_because(const Component& c, const DofRef& d);

// Every g-set component of the given grids that a load can act on (its row of T is not zero:
// independent, or dependent on an RBE2/RBE3), for residual vectors and check loads.
std::vector<DofRef> loadable_dofs(const core::ReducedSystem& a, const core::StructuralMatrices& g,
                                  const std::vector<int>& grids);

}  // namespace flexrom::rom
