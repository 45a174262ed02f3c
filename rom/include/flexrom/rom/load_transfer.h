#pragma once
// rom::LoadTransfer: aerodynamic cell forces → structural node forces (METHODS.md §5, [GAP] §2,
// §4.2). The default is the spring–beam force equivalence: each Cartesian component of each cell
// force is spread over the nodes by hypothetical cantilevers on springs, minimizing their strain
// energy subject to exact force and moment equivalence. Nearest-node and RBF (inverse multiquadric
// or thin-plate spline, with a linear polynomial) transfers are there for comparison.
//
// The result is a rom::TransferMatrix: one matrix T_d (nodes × cells) per component d, built once
// from the geometry; a time history is transferred by one matrix product per block of steps.
#include <Eigen/Dense>
#include <array>
#include <string>

#include "flexrom/core/errors.h"
#include "flexrom/rom/surface_data.h"

namespace flexrom::rom {

struct TransferOptions {
  enum class Method { SpringBeam, Nearest, Rbf };
  enum class Kernel { InverseMultiquadric, ThinPlate };
  Method method = Method::SpringBeam;
  // Spring–beam: cantilever bending stiffness EJ and spring stiffness k; the compliance of the
  // path to node j is c_j = L_j³/(3EJ) + 1/k. Default 3EJ = k = 1 ([GAP] §2).
  double ej = 1.0 / 3.0;
  double k = 1.0;
  // Which force components are transferred (x, y, z). The paper drops the spanwise one; here all
  // three are kept unless switched off. A dropped component is not transferred at all.
  std::array<bool, 3> components{true, true, true};
  // RBF: kernel and its length c (φ = 1/sqrt(r² + c²), or r² log r); 0 = the RMS distance of the
  // nodes from their centroid.
  Kernel kernel = Kernel::InverseMultiquadric;
  double rbf_radius = 0;
  // Nodes whose spread perpendicular to a component is below this fraction of their size are
  // treated as collinear (spring–beam) or coplanar (RBF polynomial).
  double collinear_tolerance = 1e-9;
  // Throws InputError naming the bad option.
  void validate() const;
};

std::string to_string(TransferOptions::Method m);
// "spring_beam" | "nearest" | "rbf"; InputError otherwise.
TransferOptions::Method parse_method(const std::string& s);
TransferOptions::Kernel parse_kernel(const std::string& s);  // "imq" | "tps"

// Too few or collinear structural nodes for the force component `component` ('x', 'y', 'z').
class TransferGeometryError : public InputError {
 public:
  TransferGeometryError(char component, const std::string& what)
      : InputError("load transfer, " + std::string(1, component) + " component: " + what),
        component_(component) {}
  char component() const { return component_; }

 private:
  char component_;
};

struct TransferSummary {
  std::string method;
  long nodes = 0, cells = 0;
  std::array<bool, 3> components{true, true, true};
  // Spring–beam: worst residual of the three equivalence conditions over all cells and
  // components, relative to the cell force (after one refinement step; rounding level).
  double max_constraint_residual = 0;
  // RBF: rank of the polynomial part (3 = nodes span 3-D space; fewer: moments about in-plane
  // axes are not conserved).
  int polynomial_rank = 0;
  double build_seconds = 0;
};

class TransferMatrix {
 public:
  TransferMatrix() = default;
  long nodes() const { return nodes_; }
  long cells() const { return cells_; }
  bool active(int d) const { return summary.components[size_t(d)]; }
  // T_d: node force component d = T_d · cell force component d. Empty for a dropped component.
  const Eigen::MatrixXd& component(int d) const { return t_[size_t(d)]; }
  // Node forces (nodes × 3) of one set of cell forces (cells × 3).
  MatrixX3 apply(const MatrixX3& cell_forces) const;
  // The pressure operator G (3·nodes × cells), rows d·nodes + j: G_d = −T_d diag(S_A n_A,d), so the
  // node forces of a block of steps are one product F = G · p (p: cells × steps). Dropped
  // components give zero rows.
  Eigen::MatrixXd pressure_operator(const SurfaceGeometry& g) const;
  // Frees T (after pressure_operator, when only G is needed).
  void release() { t_ = {}; }
  TransferSummary summary;

 private:
  friend class LoadTransfer;
  long nodes_ = 0, cells_ = 0;
  std::array<Eigen::MatrixXd, 3> t_;
};

class LoadTransfer {
 public:
  explicit LoadTransfer(const TransferOptions& options = {});
  // Builds T from the node positions and the cell centres. Throws TransferGeometryError for too
  // few or collinear nodes (spring–beam, per component) and InputError for bad options.
  TransferMatrix build(const StructuralNodes& nodes, const MatrixX3& cell_centres) const;
  const TransferOptions& options() const { return options_; }

 private:
  TransferOptions options_;
};

// F = G p for a block of steps (p: cells × steps) → 3·nodes × steps, through BLAS.
Eigen::MatrixXd apply_pressure_operator(const Eigen::MatrixXd& g, const Eigen::MatrixXd& pressure);

}  // namespace flexrom::rom
