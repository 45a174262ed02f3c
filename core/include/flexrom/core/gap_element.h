#pragma once
// core::GapElement: the CGAP/PGAP gap law of METHODS.md §6 ([GAP] §3.1–3.2, Fig. 5) and the
// element's kinematics on a DOF set.
//
// With s = (u_A − u_B)·x the closure along the gap axis x (from GA to GB, or T1 of CID when CID
// is given: required when GA and GB coincide, the usual track/roller model) the axial force,
// positive in compression, is continuous and piecewise linear (Nastran's PGAP, Fig. 2 there):
//   F(s) = F0 + KB s                         s <  U0   (open)
//   F(s) = F0 + KB U0 + KA (s − U0)          s >= U0   (closed)
// so K0 = KB (may be 0), K1 = KA, δ = U0 in METHODS.md's notation. The element acts on GA with
// −F x and on GB with +F x: its internal force on the DOFs is F b, b = ∂s/∂u.
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "flexrom/core/model.h"
#include "flexrom/core/structural_matrices.h"

namespace flexrom::core {

struct GapLaw {
  double u0 = 0, f0 = 0, ka = 0, kb = 0;
  bool closed(double s) const { return s >= u0; }
  // F(s), positive in compression.
  double force(double s) const { return closed(s) ? f0 + kb * u0 + ka * (s - u0) : f0 + kb * s; }
  // dF/ds on the side of the kink that `closed` selects.
  double tangent(double s) const { return closed(s) ? ka : kb; }
  // Potential Π(s) with Π(0) = 0 and dΠ/ds = F: the gap's share of the energy balance.
  double energy(double s) const;
};

// One gap on the g-set: s = Σ b_k u[dof_k], with b holding ±x resolved in each grid's
// displacement system (GA's entries +, GB's −; GB = 0: grounded).
struct GapElement {
  int id = 0;
  GapLaw law;
  int ga = 0, gb = 0;
  Eigen::Vector3d axis{1, 0, 0};  // x in basic
  std::vector<long> dofs;          // g-set indices (translations of GA, then GB)
  std::vector<double> b;
  double closure(const Eigen::VectorXd& u_g) const;
};

// Every CGAP of the model on the g-set `gset` (grid axes from the grids' CD systems), in id order.
std::vector<GapElement> gap_elements(const Model& model, const DofMap& gset);

}  // namespace flexrom::core
