#pragma once
// Structural load histories from a surface pressure series (METHODS.md §5, [GAP] §4.2): build the
// transfer once, then read the surface in blocks of time steps, apply the pressure operator to each
// block as one matrix product, check force and moment equivalence at every step and stream the
// node forces to HDF5. Memory: the operator (3·nodes × cells) plus one block (cells × block).
//
// Output HDF5 schema (LOADS.h5):
//   /nodes/id (n), /nodes/xyz (n × 3), /time (steps)
//   /loads/fx, /loads/fy, /loads/fz (steps × n), chunked: force on node j at step i (zero for a
//     component that was not transferred)
//   /checks/reference_point (3)
//   /checks/force_surface, /checks/force_nodes (steps × 3): resultant before and after transfer
//   /checks/moment_surface, /checks/moment_nodes (steps × 3): moment about the reference point
//   /checks/force_error (steps): |ΔF| / Σ_A |P_A|
//   /checks/moment_error (steps): |ΔM| / Σ_A |r_A − q| |P_A|
//   /checks/force_dropped (steps × 3): resultant of the components not transferred
//   root attributes: producer, method, ej, k, components, source, synthetic (when the input was)
// "Before" sums only the transferred components, so that the errors measure the transfer.
#include <Eigen/Dense>
#include <functional>
#include <string>

#include "flexrom/rom/load_transfer.h"
#include "flexrom/rom/surface_data.h"

namespace flexrom::rom {

struct HistoryOptions {
  Eigen::Vector3d reference_point{0, 0, 0};  // moment check about this point
  long block_steps = 64;                     // time steps per block (memory: cells × block doubles)
  std::function<void(long done, long total)> progress;
  void validate() const;
};

struct HistorySummary {
  TransferSummary transfer;
  long steps = 0, nodes = 0, cells = 0;
  // Worst over all steps of the relative errors defined above, and where they occur.
  double max_force_error = 0, max_moment_error = 0;
  long worst_force_step = 0, worst_moment_step = 0;
  // Worst |ΔF| / |F| over steps with a resultant (|F| > 1e-9 Σ|P_A|); the "paper's" measure.
  double max_force_error_vs_resultant = 0;
  Eigen::Vector3d max_dropped_force{0, 0, 0};  // max over steps of |Σ P_A,d| for dropped d
  double build_seconds = 0, operator_seconds = 0, read_seconds = 0, apply_seconds = 0,
         check_seconds = 0, write_seconds = 0;
};

// Runs the transfer of `in` onto `nodes` and writes `output` (HDF5, tmp + rename). Throws
// InputError/TransferGeometryError for bad input before anything is written.
HistorySummary transfer_history(SurfaceSeries& in, const StructuralNodes& nodes,
                                const TransferOptions& transfer, const HistoryOptions& options,
                                const std::string& output);

// The whole of a LOADS.h5 file, for tests and small post-processing.
struct LoadHistory {
  StructuralNodes nodes;
  Eigen::VectorXd time;
  Eigen::MatrixXd fx, fy, fz;  // steps × n
  Eigen::Vector3d reference_point;
  Eigen::MatrixXd force_surface, force_nodes, moment_surface, moment_nodes;  // steps × 3
  Eigen::VectorXd force_error, moment_error;
};
LoadHistory read_load_history(const std::string& path);

}  // namespace flexrom::rom
