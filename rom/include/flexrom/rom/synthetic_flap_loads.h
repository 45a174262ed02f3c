#pragma once
// SYNTHETIC unsteady loads on a flap panel mesh, for testing and benchmarking the load transfer
// when no CFD is at hand. Nothing here comes from a flow solution. It reproduces the magnitudes of
// [GAP] §4.1–4.2: 100 m/s, 1.225 kg/m³, CL 3.30–3.34, CD 1.59–1.63, reaction forces peaking near
// 19–21 Hz, Δt = 0.667 ms, 1446 steps; and the paper's 64 spar–rib target nodes.
//
// Geometry: a tapered, swept flap of NACA 4-digit section (closed trailing edge), deflected by
// `deflection_deg` (trailing edge down) about its leading edge; x streamwise, y spanwise, z up.
// Upper and lower surfaces are meshed into chord_panels × span_panels quadrilaterals each, with
// cosine chordwise spacing; cell centre = mean of the corners, vector area = ½ d₁ × d₂ (diagonals).
//
// Pressure (gauge), q = ½ρV²:  p_A(t) = q [α(t) f₁(A) + β(t) f₂(A) + ε Σ_k s_k(t) g_k(A)]
//   f₁: a lift-like shape (suction on the upper surface, pressure on the lower), f₂: a drag-like
//   shape (pressure on upstream-facing panels), g_k: smooth chord/span patterns with their lift
//   and drag projected out. α(t), β(t) solve the 2×2 system that makes the integrated forces
//   F = −Σ p_A S_A n_A exactly D(t) = q S CD(t) along x and L(t) = q S CL(t) along z, with
//   CL(t) = cl + cl_amplitude s_L(t), CD(t) = cd + cd_amplitude s_D(t).
//   s(t): band-limited, a sum of 24 cosines with random phases and frequencies drawn from a
//   Gaussian of full width at half maximum `bandwidth_hz` about `peak_hz`; zero mean over the
//   record, scaled to max |s| = 1. Seeded (mt19937_64, own Box–Muller): same seed, same loads.
// S = span × mean chord (planform of the undeflected flap).
#include <Eigen/Dense>
#include <cstdint>
#include <string>

#include "flexrom/rom/surface_data.h"

namespace flexrom::rom {

struct FlapGeometry {
  double root_chord = 1.2, tip_chord = 0.9, span = 4.0;  // m
  double sweep_deg = 8.0;                                // leading-edge sweep
  double deflection_deg = 25.0;                          // trailing edge down
  double thickness = 0.12, camber = 0.04, camber_position = 0.4;
  int chord_panels = 48;  // per surface
  int span_panels = 32;
  void validate() const;
  double reference_area() const { return span * 0.5 * (root_chord + tip_chord); }
};

// 2 × chord_panels × span_panels cells: the upper surface first (chord index fastest), then the
// lower.
SurfaceGeometry flap_panel_mesh(const FlapGeometry& g);
// Spar–rib intersections on the upper and lower skins: 2 × spars × ribs nodes (4 × 8 × 2 = 64),
// ids 1000·rib + 10·spar + 1 (upper) or 2 (lower), ribs and spars numbered from 1.
StructuralNodes flap_spar_rib_nodes(const FlapGeometry& g, int spars = 4, int ribs = 8);

struct SyntheticFlapOptions {
  FlapGeometry geometry;
  double speed = 100.0;                             // m/s
  double density = 1.225;                           // kg/m³
  double cl = 3.32, cd = 1.61;                      // mean lift and drag coefficients on S
  double cl_amplitude = 0.02, cd_amplitude = 0.02;  // max |CL(t) − cl| = a (CL ∈ [cl − a, cl + a])
  double peak_hz = 20.0, bandwidth_hz = 2.0;        // spectral peak and its FWHM
  double local_fluctuation = 0.05;                  // ε: local patterns, fraction of q
  double dt = 6.67e-4;                              // s
  long steps = 1446;
  std::uint64_t seed = 1;
  void validate() const;
};

// The generator as a surface series (pressures computed per block, nothing stored per step).
class SyntheticFlapLoads : public SurfaceSeries {
 public:
  explicit SyntheticFlapLoads(const SyntheticFlapOptions& options);
  const SurfaceGeometry& geometry() const override { return geometry_; }
  long steps() const override { return options_.steps; }
  const Eigen::VectorXd& times() const override { return times_; }
  void read(long first, long count, Eigen::MatrixXd& pressure) override;
  std::string describe() const override;
  std::map<std::string, std::string> attributes() const override;
  // The requested coefficient histories CL(t), CD(t) (what the integrated forces reproduce).
  const Eigen::VectorXd& cl_history() const { return cl_t_; }
  const Eigen::VectorXd& cd_history() const { return cd_t_; }
  double dynamic_pressure() const { return q_; }
  double reference_area() const { return options_.geometry.reference_area(); }

 private:
  SyntheticFlapOptions options_;
  SurfaceGeometry geometry_;
  Eigen::VectorXd times_, cl_t_, cd_t_;
  Eigen::MatrixXd basis_;  // cells × (2 + patterns): f1, f2, g_k (per unit q)
  Eigen::MatrixXd coeff_;  // (2 + patterns) × steps
  double q_ = 0;
};

// Writes the series to HDF5 (layout "pressure"), root attributes synthetic = "yes" and every
// generator parameter.
void write_synthetic_flap_loads(const std::string& path, const SyntheticFlapOptions& options,
                                long block = 64);

}  // namespace flexrom::rom
