#pragma once
// SOL 109 (linear) and SOL 129 (with CGAP gaps) direct transient response from a deck's case
// control, as Nastran runs them: SPC set, DLOAD (TLOAD1/TLOAD2 on DAREA or static load sets,
// combined by DLOAD), IC (TIC), TSTEP/TSTEPNL, PARAM ALPHA1/ALPHA2 (Rayleigh) and G/W3 (structural
// damping as G/W3 K). Integrated on the a-set by integrate_transient (transient_integrator.h).
//
// Constraint forces (Nastran's SPCFORCES) at every constrained g-set DOF:
//   q_s = (K_gg u_g + M_gg ü_g + C_gg u̇_g + Σ F_i b_i − p_g)_s,  u_g = T u_a,
// the force the constraint applies to the structure (a gap's grounded end GB included).
#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "flexrom/core/gap_element.h"
#include "flexrom/core/structural_matrices.h"
#include "flexrom/core/transient_integrator.h"

namespace flexrom::core {

// One TLOAD1/TLOAD2 term of a DLOAD: p(t) = scale · f(t) · (DAREA + static load set).
struct DynamicLoadTerm {
  std::function<double(double)> f;  // includes the DLOAD scale factors S·Si and the delay
  std::vector<std::pair<DofRef, double>> darea;  // components in each grid's displacement system
  int static_sid = 0;  // EXCITEID naming FORCE/MOMENT/GRAV/LOAD cards (0: none)
  std::string describe;  // "TLOAD1 5 (TABLED1 7)"
  double sampling = 0;   // TLOAD1: the table's smallest x interval (0: analytic)
};

// The terms of case-control DLOAD = sid (a DLOAD combination or a single TLOAD1/TLOAD2).
std::vector<DynamicLoadTerm> dynamic_load_terms(const Model& model, int sid);

// Time-step segments of TSTEP/TSTEPNL id (SOL 129 uses TSTEPNL, SOL 109 TSTEP).
const TimeStepControl& time_step_control(const Model& model, int id, bool nonlinear);

struct TransientAnalysisOptions {
  std::optional<int> spc_set;                    // overrides case control SPC
  TransientOptions::Method method = TransientOptions::Method::Newmark;
  double alpha = -0.05;                          // HHT α
  TransientDamping damping;                      // added to PARAM ALPHA1/ALPHA2/G/W3
  bool static_start = false;
  std::vector<int> output_grids;                 // grids whose u, v, a are recorded (empty: none)
  std::function<void(long, long)> progress;
  FactorizationOptions factorization;
  TransientOptions::Solver solver = TransientOptions::Solver::Automatic;
};

struct TransientAnalysis {
  int sol = 129;
  int dload = 0, tstep = 0;
  std::optional<int> ic;
  StructuralMatrices g;
  ReducedSystem reduced;
  std::vector<GapElement> gaps;        // g-set
  std::vector<DynamicLoadTerm> loads;
  std::vector<DofRef> output_dofs;     // rows of history.u/v/a
  std::vector<DofRef> reaction_dofs;   // columns of history.reactions (constrained g-set DOFs)
  TransientOptions options;
  ResponseHistory history;
  TransientSummary summary;
};

// The system on the a-set of (model, g, rs): K, M, damping, gaps, loads, initial conditions, the
// output rows for `output_dofs` (g-set DOFs) and the constraint-force rows. Bad input (a gap or
// load on a DOF the a-set does not keep, TIC on a constrained DOF, enforced SPC displacements)
// throws InputError naming the card.
// `resolve` (optional) gives the g-set row of a physical DOF that the g-set does not hold itself:
// u(d) = Σ w_k u_g[k] (a reduced component's recovered grid: R's row on the component's
// coordinates); loads on such a DOF act through the same row (f_g += w f), outputs read it.
using DofResolver = std::function<bool(const DofRef&, std::vector<std::pair<long, double>>&)>;
TransientSystem transient_system(const Model& model, const StructuralMatrices& g, const ReducedSystem& rs,
                                 const std::vector<GapElement>& gaps, const std::vector<DynamicLoadTerm>& loads,
                                 std::optional<int> ic, const TransientDamping& damping,
                                 const std::vector<DofRef>& output_dofs, std::vector<DofRef>& reaction_dofs,
                                 const DofResolver& resolve = {});

// What the case control asks for (first subcase, or the global part): SOL, DLOAD and its terms,
// TSTEP/TSTEPNL, IC. InputError when something is missing or undefined.
struct TransientCase {
  int sol = 129;
  int dload = 0, tstep = 0;
  std::optional<int> ic;
  TimeStepControl steps;
  std::vector<DynamicLoadTerm> loads;
};
TransientCase transient_case(const Model& model);

// SOL 109/129 from the deck's case control (first subcase, or the global part).
TransientAnalysis run_transient(const Model& model, const TransientAnalysisOptions& options = {});

// The grids of the model's gaps. AUTOSPC must leave them alone (ConstraintOptions::autospc_exempt):
// a gap's stiffness is in its law, not in K, so a grid held only by gaps looks singular to it.
std::set<int> gap_grids(const Model& model);

// The deck's damping: PARAM ALPHA1 (mass), ALPHA2 (stiffness), G/W3 (stiffness, when W3 > 0).
TransientDamping deck_damping(const Model& model);

}  // namespace flexrom::core
