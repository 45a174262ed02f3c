#pragma once
// Small component decks for the Craig–Bampton tests: a beam along x (CBEAM, PBEAM with
// unequal bending stiffnesses and torsion, coupled mass) carrying offset point masses, like the
// track beams and flap bodies of [CB] §3 that Nastran models as beams with concentrated masses.
#include <Eigen/Dense>
#include <string>

#include "core/test_support.h"
#include "flexrom/core/analysis.h"
#include "flexrom/core/bdf_reader.h"
#include "flexrom/rom/craig_bampton.h"

namespace flexrom::test {

// Grids 1..n_elements+1 at x = 0, L/n, ..., L; SPC1 set 1 clamps grid 1 (use it or not).
inline std::string beam_component(int n_elements = 20, double length = 2.0) {
  std::string s = "PARAM,COUPMASS,1\nMAT1,1,7.0E10,,0.33,2700.\n";
  // A = 1.2e-3, I1 = 8e-7, I2 = 3e-7, J = 5e-7 (an aluminium channel-like section); CBEAM so
  // that coupled mass has torsional inertia and M is positive definite (dense oracles need it)
  s += "PBEAM,1,1,1.2E-3,8.0E-7,3.0E-7,0.,5.0E-7\n";
  for (int i = 0; i <= n_elements; ++i)
    s += grid(i + 1, {length * i / n_elements, 0.002 * i, 0.0});
  for (int e = 1; e <= n_elements; ++e)
    s += card({"CBEAM", std::to_string(e), "1", std::to_string(e), std::to_string(e + 1), "0.", "1.", "1."});
  // concentrated masses with offsets (fittings), 0.4 kg each
  int m1 = n_elements / 3 + 1, m2 = 2 * n_elements / 3 + 1;
  s += card({"CONM2", "901", std::to_string(m1), "", "0.4", "0.", "0.05", "0.02"});
  s += card({"CONM2", "902", std::to_string(m2), "", "0.4", "0.", "-0.03", "0.04"});
  s += "SPC1,1,123456,1\n";
  return s;
}

// The component's matrices with (or without) its clamp SPC set.
struct ComponentSystem {
  core::Model model;
  core::StructuralMatrices g;
  core::ReducedSystem a;
  rom::Component component() const { return {model, g, a}; }
};

inline ComponentSystem component_system(const std::string& bulk, std::optional<int> spc) {
  ComponentSystem c;
  c.model = core::read_model_text(bulk, "component.bdf");
  c.g = core::assemble(c.model);
  core::ConstraintOptions co;
  co.spc_set = spc;
  c.a = core::apply_constraints(c.model, c.g, co);
  return c;
}

}  // namespace flexrom::test
