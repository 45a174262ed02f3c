#pragma once
// Transient response of reduced components joined to a plain FE part whose deck carries the gaps,
// loads, TIC, TSTEPNL and case control (`flexrom transient ASSEMBLY.toml`, and the gap-flap
// study's reduced flap). The assembly is rom::assemble_components (component_assembly.h); in
// addition, a grid that the FE part defines but that only a component's recovery rows hold (a
// load node inside a Craig–Bampton component: neither a boundary grid nor connected to anything
// in the FE part) is taken out of the FE part and acts through the component: a load on it
// enters as Rᵀ f on the component's coordinates (with residual vectors for that DOF the static
// response to it is exact, METHODS.md §2), its displacement is R q.
#include <map>
#include <string>
#include <vector>

#include "flexrom/core/gap_element.h"
#include "flexrom/core/transient_analysis.h"
#include "flexrom/rom/component_assembly.h"
#include "flexrom/rom/reduced_model.h"

namespace flexrom::rom {

struct AssemblyTransientModel {
  AssembledModel assembled;
  std::vector<ReducedModel> components;
  core::ReducedSystem rs;                 // after the FE part's SPCs, rigid elements and AUTOSPC
  std::vector<core::GapElement> gaps;     // on the assembled g-set
  std::map<int, size_t> recovered;        // grid -> component that recovers it (not in the g-set)
  // u(d) as a row of the assembled g-set, for a recovered grid's DOF (false when none).
  bool resolve(const DofRef& d, std::vector<std::pair<long, double>>& row) const;
  core::DofResolver resolver() const;
};

// `fe` is the FE part read from its deck; `spc_set` as for the deck (case control SPC when
// empty). A gap on a grid that neither the FE part nor a component's boundary keeps is an
// InputError (a reduced model keeps only its boundary grids as DOFs).
AssemblyTransientModel assemble_for_transient(core::Model fe, std::vector<ReducedModel> components,
                                              const std::vector<std::string>& names,
                                              std::optional<int> spc_set = std::nullopt);

}  // namespace flexrom::rom
