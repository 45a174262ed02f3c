#pragma once
// Element stiffness and mass matrices. Each element returns its matrices on the 6-DOF blocks
// of its grids, resolved in the basic system (`basic = true`) or on scalar DOFs already in
// the grids' displacement systems (`basic = false`, CELAS). Assembly rotates the basic ones.
#include <Eigen/Dense>
#include <vector>

#include "flexrom/core/model.h"

namespace flexrom::core {

struct ElementMatrices {
  std::vector<int> grids;                // basic: 6 DOFs per grid, in this order
  std::vector<DofRef> scalar_dofs;       // !basic: one DOF each, in the grids' CD systems
  bool basic = true;
  Eigen::MatrixXd K, M;                  // M may be empty (no mass)
};

struct MassOptions {
  bool coupled = false;  // PARAM,COUPMASS > 0
  int barmass = 0;       // NASTRAN BARMASS: >= 1 adds torsional inertia to CBAR
  double wtmass = 1.0;   // PARAM,WTMASS
  static MassOptions from(const Model& m) { return {m.coupled_mass(), m.barmass(), m.wtmass()}; }
};

// Element frame of a bar/beam: rows e_x (A->B through the offset ends), e_y, e_z.
struct BeamGeometry {
  Eigen::Vector3d end_a, end_b;      // offset end points (basic)
  Eigen::Vector3d offset_a, offset_b;  // grid -> end point (basic)
  Eigen::Matrix3d frame;             // rows e_x, e_y, e_z
  double length = 0;
};
BeamGeometry beam_geometry(const Model& model, const BeamElementCard& e);

ElementMatrices beam_matrices(const Model& model, const BeamElementCard& e, const MassOptions& mo);
ElementMatrices rod_matrices(const Model& model, const RodElement& e, const MassOptions& mo);
ElementMatrices spring_matrices(const Model& model, const SpringElement& e);
ElementMatrices bush_matrices(const Model& model, const BushElement& e);
ElementMatrices conm2_matrices(const Model& model, const ConcentratedMass& c, const MassOptions& mo);

// 6x6 rigid-body mass of a point mass m with centre of gravity at offset d from the reference
// and inertia J about its own centre: [[m I, -m[d]x], [m[d]x, J + m(|d|^2 I - d d^T)]].
Eigen::Matrix<double, 6, 6> rigid_mass(double m, const Eigen::Vector3d& d, const Eigen::Matrix3d& J);
// Skew matrix [v]x with [v]x w = v x w.
Eigen::Matrix3d skew(const Eigen::Vector3d& v);
// Rigid offset: motion of a point at grid + d in terms of the grid's (u, θ): [[I, -[d]x], [0, I]].
Eigen::Matrix<double, 6, 6> rigid_offset(const Eigen::Vector3d& d);

}  // namespace flexrom::core
