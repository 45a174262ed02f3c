// flexrom mass MODEL [--grid G] [--json]
#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "cli/command.h"
#include "flexrom/core/mass_properties.h"

namespace flexrom::cli {

using nlohmann::json;

namespace {

json matrix_json(const Eigen::Matrix3d& m) {
  json j = json::array();
  for (int i = 0; i < 3; ++i) j.push_back({m(i, 0), m(i, 1), m(i, 2)});
  return j;
}

int run_mass(const Common& c, int grid) {
  core::Model m = load_model(c);
  core::StructuralMatrices g = core::assemble(m);
  core::MassProperties p = core::mass_properties(m, g, grid);
  if (c.json) {
    json j;
    j["model"] = m.source;
    j["mass"] = p.mass;
    j["cg"] = {p.cg.x(), p.cg.y(), p.cg.z()};
    j["inertia"] = matrix_json(p.inertia_cg);
    j["inertia_reference"] = matrix_json(p.inertia_reference);
    j["reference_grid"] = p.reference_grid;
    j["reference"] = {p.reference.x(), p.reference.y(), p.reference.z()};
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  say(c, fmt::format("{}: rigid-body mass properties (grid point weight generator), reference {}\n", m.source,
                     p.reference_grid ? fmt::format("GRID {}", p.reference_grid) : std::string("basic origin")));
  say(c, fmt::format("  mass          {:.6e}\n  cg (basic)    {:.6e} {:.6e} {:.6e}\n", p.mass, p.cg.x(), p.cg.y(), p.cg.z()));
  say(c, "  inertia about the cg (basic axes):\n");
  for (int i = 0; i < 3; ++i)
    say(c, fmt::format("    {:14.6e} {:14.6e} {:14.6e}\n", p.inertia_cg(i, 0), p.inertia_cg(i, 1), p.inertia_cg(i, 2)));
  return 0;
}


}  // namespace

Command add_mass_command(CLI::App& app) {
  auto c = std::make_shared<Common>();
  auto grid = std::make_shared<int>(-1);
  auto* sub = app.add_subcommand("mass", "rigid-body mass properties (grid point weight generator)");
  c->add_to(sub);
  sub->add_option("--grid", *grid, "reference grid (default: PARAM,GRDPNT, else the basic origin)");
  return {sub, [c, grid] { return run_mass(*c, *grid); }};
}

}  // namespace flexrom::cli
