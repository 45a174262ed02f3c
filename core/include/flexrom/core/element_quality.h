#pragma once
// Element quality of shells and solids, checked on reading (as Nastran's GEOMCHECK does): the
// elements beyond a limit are counted in one warning line per element type and metric, e.g.
// "warning: 3 CQUAD4 elements exceed warp 0.05 (worst 1201: 0.12)". A corner Jacobian that is
// not positive (a concave, crossed or collapsed element) is an InputError naming the element.
#include <string>
#include <vector>

#include "flexrom/core/model.h"

namespace flexrom::core {

// Limits: Nastran's GEOMCHECK defaults where it has one (Q4_WARP 0.05, Q4_SKEW 30°, T3_SKEW 10°,
// Q4_AR, T3_AR, TETRA_AR, HEXA_AR, PENTA_AR 100); the Jacobian ratio limit is flexrom's own.
struct QualityLimits {
  double warp = 0.05;             // quads: corner distance from the mean plane / mean diagonal length
  double quad_skew_deg = 30;      // quads: angle between the lines joining opposite edge mid-points
  double tria_skew_deg = 10;      // triangles: smallest interior angle
  double aspect = 100;            // longest / shortest edge (quads: longest / shortest mid-line)
  double jacobian_ratio = 0.2;    // min / max of the Jacobian determinant at the corners
};

struct ElementQuality {
  int id = 0;
  std::string card;               // CQUAD4, CHEXA, ...
  double warp = 0;                // quads only
  double skew_deg = 90;           // shells only (90 = perfect)
  double aspect = 1;
  double jacobian_ratio = 1;
};

// Metrics of every shell and solid element of the model.
std::vector<ElementQuality> element_quality(const Model& model);
// The warning lines (empty when every element is within the limits).
std::vector<std::string> element_quality_warnings(const Model& model, const QualityLimits& limits = {});
// Model::quality_warnings joined by newlines ("" when there are none).
std::string element_quality_summary(const Model& model);

}  // namespace flexrom::core
