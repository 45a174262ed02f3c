#pragma once
// SOL 101 and SOL 103 as Nastran runs them from a deck's case control: the model's matrices,
// its constraints (SPC set of the subcase), and the solve. Command-line flags override.
#include <map>
#include <optional>
#include <vector>

#include "flexrom/core/mass_properties.h"
#include "flexrom/core/modal_solver.h"
#include "flexrom/core/static_solver.h"

namespace flexrom::core {

struct ModalAnalysisOptions {
  std::optional<int> n_modes;  // overrides EIGRL ND
  std::optional<int> spc_set;  // overrides case control SPC
  ModalOptions solver;         // n_modes / range filled from EIGRL when not overridden
};

struct ModalAnalysis {
  StructuralMatrices g;      // g-set; K is released before the eigensolution (the a-set K is in reduced)
  ReducedSystem reduced;
  Modes modes;               // a-set shapes
  Eigen::MatrixXd shapes_g;  // g-set shapes
  ModalSummary summary;
  int method_sid = 0;        // EIGRL used (0: none)
};

ModalAnalysis run_modes(const Model& model, const ModalAnalysisOptions& options = {});

struct StaticCase {
  int subcase = 0, load_sid = 0;
  std::optional<int> spc_sid;
  std::string label;
  Eigen::VectorXd displacements_g;
};

struct StaticAnalysis {
  StructuralMatrices g;
  std::vector<StaticCase> cases;
  std::vector<StaticSummary> summaries;  // one per distinct SPC set
  std::vector<ConstraintSummary> constraints;
};

StaticAnalysis run_static(const Model& model, const StaticOptions& options = {});

// The SPC set a subcase (or the global part) asks for.
std::optional<int> case_spc(const Model& model);

}  // namespace flexrom::core
