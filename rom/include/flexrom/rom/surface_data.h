#pragma once
// Aerodynamic surface data over time (METHODS.md §5, [GAP] §4.2): per cell a centre, a unit
// outward normal, an area and a gauge pressure at every time step. The geometry is fixed; only
// the pressure changes with time. Three sources, one responsibility per file:
//   surface_csv.cpp     one CSV per time step (header x,y,z,nx,ny,nz,area,pressure), plus the
//                       structural-node (id,x,y,z) and nodal-force (id,fx,fy,fz) tables
//   surface_fluent.cpp  Fluent's ASCII surface export (what the paper used), one file per step
//   surface_series.cpp  geometry checks, a series of one file per step, glob expansion
//   surface_hdf5.cpp    HDF5, chunked, read in blocks of time steps so memory stays bounded
//
// HDF5 surface schema (any one of three layouts; lengths in the model's units, pressure gauge):
//   /surface/centre (cells × 3), /surface/normal (cells × 3), /surface/area (cells),
//   /surface/cell_id (cells, optional), /time (steps)
//   layout "pressure":  /pressure (steps × cells), chunked along the steps
//   layout "per_step":  /steps/<name>/pressure (cells), one dataset per step, in name order
//   layout "cells_3d":  /cells (steps × cells × 8), columns x,y,z,nx,ny,nz,area,pressure, chunked;
//                       /surface is then optional (the geometry of step 0 is used, and every
//                       later step must repeat it)
//   root attribute "layout" names the layout; "synthetic" = "yes" marks generated data.
#include <Eigen/Dense>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace flexrom::rom {

using MatrixX3 = Eigen::Matrix<double, Eigen::Dynamic, 3>;

struct SurfaceGeometry {
  std::vector<long> id;  // cell ids (1..m when the source has none)
  MatrixX3 centre;       // r_A
  MatrixX3 normal;       // n_A, unit, pointing out of the body into the flow
  Eigen::VectorXd area;  // S_A
  long size() const { return long(area.size()); }
  // Finite values, unit normals (within 1e-3, then renormalized), areas >= 0; InputError naming
  // `source` and the cell (with its line, when `lines` gives one per cell) otherwise.
  void check(const std::string& source, const std::vector<int>& lines = {});
};

// One time step: geometry and gauge pressure p_A (the cell force is P_A = −p_A S_A n_A).
struct SurfaceStep {
  SurfaceGeometry geometry;
  Eigen::VectorXd pressure;
  std::vector<int> line;  // source line of each cell (filled by the text readers)
};

// Structural target nodes (the paper: 64 spar–rib intersections of the flap).
struct StructuralNodes {
  std::vector<long> id;
  MatrixX3 xyz;
  long size() const { return long(id.size()); }
};

// ---- CSV (surface_csv.cpp) ---------------------------------------------------------------------
// Comma-separated, first non-comment line a header; '#' lines and blank lines are skipped.
// Surface: columns x,y,z,nx,ny,nz,area,pressure in any order (an optional id column; others are
// ignored). Malformed rows throw InputError "file:line: what".
SurfaceStep read_surface_csv(const std::string& path);
void write_surface_csv(const std::string& path, const SurfaceStep& step);  // tmp + rename
// Nodes: header id,x,y,z.  Forces: header id,fx,fy,fz (forces is n × 3).
StructuralNodes read_nodes_csv(const std::string& path);
void write_nodes_csv(const std::string& path, const StructuralNodes& nodes);
void write_forces_csv(const std::string& path, const std::vector<long>& id, const MatrixX3& forces);

// ---- Fluent ASCII surface export (surface_fluent.cpp) ------------------------------------------
// Fluent's "File > Export > Solution Data > ASCII" of a wall surface, cell centred: a header row
// of quantity names (cellnumber, x-coordinate, y-coordinate, z-coordinate, pressure, x-face-area,
// y-face-area, z-face-area, others ignored), then one row per face, separated by commas and/or
// blanks. Fluent's face-area vectors on a wall point out of the fluid, i.e. into the body, so the
// outward normal is n = area_sign · A/|A| with area_sign = −1 (set +1 for vectors already
// pointing into the flow). Area S = |A|.
struct FluentOptions {
  double area_sign = -1.0;  // −1: Fluent's A points into the body (default); +1: into the flow
  void validate() const;
};
SurfaceStep read_surface_fluent(const std::string& path, const FluentOptions& options = {});
// Writes a step in the same format (tests and examples): header and one row per cell.
void write_surface_fluent(const std::string& path, const SurfaceStep& step,
                          const FluentOptions& options = {});

// ---- A time series of surface pressures on fixed geometry --------------------------------------
class SurfaceSeries {
 public:
  virtual ~SurfaceSeries() = default;
  virtual const SurfaceGeometry& geometry() const = 0;
  virtual long steps() const = 0;
  virtual const Eigen::VectorXd& times() const = 0;
  // Pressures of steps [first, first + count) as the columns of `pressure` (cells × count).
  virtual void read(long first, long count, Eigen::MatrixXd& pressure) = 0;
  virtual std::string describe() const = 0;
  // Provenance carried to the output (e.g. synthetic = yes, generator parameters).
  virtual std::map<std::string, std::string> attributes() const { return {}; }
};

// One file per step (CSV or Fluent), in the order given; time t_i = t0 + i·dt. Every step must
// have the geometry of the first (checked to 1e-9 relative). Step files are read when their block
// is requested, never all at once.
std::unique_ptr<SurfaceSeries> open_csv_series(const std::vector<std::string>& files, double dt,
                                               double t0 = 0);
std::unique_ptr<SurfaceSeries> open_fluent_series(const std::vector<std::string>& files, double dt,
                                                  double t0 = 0, const FluentOptions& options = {});
// The same for any per-step reader (`format` names it in messages).
std::unique_ptr<SurfaceSeries> open_step_files(
    const std::vector<std::string>& files, double dt, double t0,
    std::function<SurfaceStep(const std::string&)> reader, const std::string& format);
// Files matching a glob pattern, sorted by name with numbers compared by value (step_2 < step_10).
std::vector<std::string> expand_step_files(const std::string& pattern);

// ---- HDF5 (surface_hdf5.cpp) --------------------------------------------------------------------
std::unique_ptr<SurfaceSeries> open_hdf5_series(const std::string& path);

enum class SurfaceLayout { Pressure, PerStep, Cells3D };
// Streams a series into an HDF5 file in one of the layouts above, block by block.
class SurfaceH5Writer {
 public:
  SurfaceH5Writer(const std::string& path, const SurfaceGeometry& geometry,
                  const Eigen::VectorXd& times, SurfaceLayout layout = SurfaceLayout::Pressure);
  ~SurfaceH5Writer();
  SurfaceH5Writer(const SurfaceH5Writer&) = delete;
  SurfaceH5Writer& operator=(const SurfaceH5Writer&) = delete;
  // Steps [first, first + pressure.cols()) (cells × count); blocks may come in any order.
  void write(long first, const Eigen::MatrixXd& pressure);
  void attribute(const std::string& name, const std::string& value);
  void attribute(const std::string& name, double value);
  void commit();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Copies a whole series into HDF5 in blocks of `block` steps, with the series' own string
// attributes and the numeric ones given here.
void write_hdf5_series(const std::string& path, SurfaceSeries& series,
                       SurfaceLayout layout = SurfaceLayout::Pressure, long block = 64,
                       const std::map<std::string, double>& numbers = {});

}  // namespace flexrom::rom
