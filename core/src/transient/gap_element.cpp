// Gap law and gap kinematics (gap_element.h, METHODS.md §6).
#include "flexrom/core/gap_element.h"

#include <fmt/format.h>

namespace flexrom::core {

// Π(s) = ∫₀ˢ F: open branch F0 s + KB s²/2; past U0 the closed branch adds KA (s − U0)²/2 to the
// open branch's value at U0 plus (F0 + KB U0)(s − U0). For U0 < 0 (initial interference) the
// integral from 0 runs on the closed branch, which the same formula gives.
double GapLaw::energy(double s) const {
  auto open = [&](double x) { return f0 * x + 0.5 * kb * x * x; };
  auto closed_part = [&](double x) {  // ∫_{U0}^{x} of the closed branch
    double d = x - u0;
    return (f0 + kb * u0) * d + 0.5 * ka * d * d;
  };
  double zero = u0 > 0 ? 0.0 : open(u0) + closed_part(0.0);  // Π's value at s = 0 before shifting
  double v = s < u0 ? open(s) : open(u0) + closed_part(s);
  return v - zero;
}

double GapElement::closure(const Eigen::VectorXd& u_g) const {
  double s = 0;
  for (size_t k = 0; k < dofs.size(); ++k) s += b[k] * u_g[dofs[k]];
  return s;
}

std::vector<GapElement> gap_elements(const Model& model, const DofMap& gset) {
  std::vector<GapElement> out;
  for (const auto& [id, c] : model.gaps) {
    const GapProperty& p = model.gap_props.at(c.pid);
    GapElement e;
    e.id = id;
    e.law = {p.u0, p.f0, p.ka, p.kb};
    e.ga = c.ga;
    e.gb = c.gb;
    const Grid& a = model.grids.at(c.ga);
    if (c.cid) {
      const CoordSystem& cs = model.coords.at(*c.cid);
      e.axis = cs.displacement_axes(a.x).col(0);  // T1 of CID at GA
    } else {
      const Grid& b = model.grids.at(c.gb);
      e.axis = (b.x - a.x).normalized();
    }
    auto add = [&](const Grid& g, double sign) {
      const Eigen::Vector3d local = grid_axes(model, g).transpose() * e.axis;  // x in g's CD components
      const long base = gset.index(g.id, 1);
      if (base < 0) throw InputError(c.where, "CGAP", id, fmt::format("GRID {} has no DOFs in the model", g.id));
      for (int k = 0; k < 3; ++k)
        if (local[k] != 0) {
          e.dofs.push_back(base + k);
          e.b.push_back(sign * local[k]);
        }
    };
    add(a, 1.0);
    if (c.gb) add(model.grids.at(c.gb), -1.0);
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace flexrom::core
