#pragma once
// Shell section stiffness: the resultants (N, M, Q) per unit width in terms of the reference-plane
// strains ε = (εx, εy, γxy), curvatures κ = (κx, κy, κxy) and transverse shear γ = (γxz, γyz):
//     [N]   [A  B] [ε]        Q = S γ,
//     [M] = [B  D] [κ],
// in the element's axes (METHODS.md §1). PSHELL (Nastran): A = T·G1, D = (12I/T³)·T³/12·G2,
// S = (TS/T)·T·G3 with Gi the plane-stress matrix of MIDi; PCOMP: classical lamination theory
// (Jones, Mechanics of Composite Materials, §4.2), A, B, D = Σ_k Q̄_k (z_k − z_{k−1}, (z_k² − z_{k−1}²)/2,
// (z_k³ − z_{k−1}³)/3) with Q̄_k the ply's plane-stress matrix turned to the element axes.
#include <Eigen/Dense>

#include "flexrom/core/model.h"

namespace flexrom::core {

struct ShellSection {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();  // membrane
  Eigen::Matrix3d B = Eigen::Matrix3d::Zero();  // membrane–bending coupling
  Eigen::Matrix3d D = Eigen::Matrix3d::Zero();  // bending
  Eigen::Matrix2d S = Eigen::Matrix2d::Zero();  // transverse shear
  bool has_bending = false;
  bool shear_rigid = false;  // bending without transverse shear flexibility (Kirchhoff): MID3 blank
  double mass = 0;           // mass per area, ρ·t + NSM (before WTMASS)
  double thickness = 0;
};

// Plane-stress stiffness on (ε1, ε2, γ12) of MAT1, MAT2 or MAT8 `mid`, in the material's axes.
// MAT1: E/(1−ν²)[[1, ν, 0], [ν, 1, 0], [0, 0, ·]] with G on the shear term; MAT8:
// Q11 = E1/(1−ν12ν21), Q22 = E2/(1−ν12ν21), Q12 = ν12 E2/(1−ν12ν21), Q66 = G12, ν21 = ν12 E2/E1.
// Throws InputError at `where` (card, id) when `mid` is none of them.
Eigen::Matrix3d plane_stress_stiffness(const Model& m, int mid, const SourceLocation& where,
                                       const char* card, int id);
// Transverse shear moduli on (γ1z, γ2z): MAT1 G·I, MAT8 diag(G1Z, G2Z), MAT2 [[G11, G12], [G12, G22]]
// (Nastran's use of a MAT2 as MID3). `rigid` is set when the material gives none (MAT8 G1Z blank).
Eigen::Matrix2d transverse_shear_stiffness(const Model& m, int mid, bool& rigid);
double material_density(const Model& m, int mid);

// Q̄ = Tᵀ Q T for material axis 1 at angle θ (radians, about the normal) from the element x axis:
// T turns element engineering strains into material ones,
// T = [[c², s², cs], [s², c², −cs], [−2cs, 2cs, c² − s²]].
Eigen::Matrix3d rotate_plane_stress(const Eigen::Matrix3d& Q, double theta);
// S̄ = Rᵀ S R, R = [[c, s], [−s, c]].
Eigen::Matrix2d rotate_transverse_shear(const Eigen::Matrix2d& S, double theta);

// PSHELL of thickness t (the property's T or the element's corner value), material axes at θ.
ShellSection pshell_section(const Model& m, const ShellProperty& p, double t, double theta);
// PCOMP laminate, material axes at θ; plies' angles are added to θ. LAM: blank, SYM, MEM
// (membrane terms only), BEND (bending terms only). Transverse shear: 5/6 Σ_k Ḡ_k t_k (the
// homogeneous-plate value; Nastran's own PCOMP shear uses an equilibrium-based estimate).
ShellSection pcomp_section(const Model& m, const CompositeProperty& p, double theta);
// The section seen from a plane at distance −z from its reference plane (ZOFFS = z moves the
// reference plane to +z above the grids): A' = A, B' = B + zA, D' = D + 2zB + z²A.
ShellSection offset_section(const ShellSection& s, double z);

}  // namespace flexrom::core
