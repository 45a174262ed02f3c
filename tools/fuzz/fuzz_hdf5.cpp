// Fuzz entries: the HDF5 readers (surface series and reduced model). The bytes are written to a
// file and opened with Debian's libhdf5 as the commands do.
#include "flexrom/core/modal_solver.h"
#include "flexrom/rom/component_assembly.h"
#include "flexrom/rom/reduced_model.h"
#include "flexrom/rom/surface_data.h"
#include "fuzz_targets.h"

namespace flexrom::fuzz {

namespace {
void surface_body(const std::uint8_t* data, std::size_t size) {
  const std::string path = write_input("fuzz_surface.h5", data, size);
  auto s = rom::open_hdf5_series(path);
  (void)s->describe();
  (void)s->attributes();
  Eigen::MatrixXd p;
  const long block = 3;
  for (long first = 0; first < s->steps(); first += block) s->read(first, std::min(block, s->steps() - first), p);
}

void reduced_body(const std::uint8_t* data, std::size_t size) {
  const std::string path = write_input("fuzz_reduced.h5", data, size);
  if (!rom::is_reduced_model_file(path)) return;
  rom::ReducedModel r = rom::read_reduced_model(path);
  if (r.size() > 200) return;
  core::StructuralMatrices s = r.as_structural();
  core::ModalOptions o;
  o.n_modes = int(std::min<long>(3, r.size()));
  o.method = core::ModalOptions::Method::Dense;
  core::Modes modes;
  (void)core::ModalSolver(o).solve(s.K, s.M, modes);
  // Two copies joined at their boundary grids: the per-grid DOF status (/grids/dof_status or the
  // status inferred for older files) and the renumbering of the second copy's modal coordinates.
  rom::AssembledModel am = rom::assemble_components(core::Model{}, {r, r});
  (void)core::apply_constraints(am.model, am.g, am.constraint_options);
}
}  // namespace

int fuzz_surface_hdf5(const std::uint8_t* data, std::size_t size) {
  return guarded("surface_hdf5", surface_body, data, size);
}
int fuzz_reduced_model(const std::uint8_t* data, std::size_t size) {
  return guarded("reduced_model", reduced_body, data, size);
}

}  // namespace flexrom::fuzz
