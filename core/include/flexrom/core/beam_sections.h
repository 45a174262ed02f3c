#pragma once
// Cross-section library for PBARL and PBEAML (MSC's MSCBML0 shapes). Element axes: y along
// DIM1 of the BAR (the "width" drawn horizontally in Nastran's figures), z along the height.
// I1 = ∫y² dA (bending in plane 1), I2 = ∫z² dA, both about the centroid.
#include <string>
#include <vector>

namespace flexrom::core {

struct SectionProperties {
  double A = 0, I1 = 0, I2 = 0, I12 = 0, J = 0;
  double k1 = 0, k2 = 0;  // shear area factors used for this shape (plane 1, plane 2)
};

// Number of DIMi fields of a shape; throws std::invalid_argument for an unknown type.
int section_dimension_count(const std::string& type);
// Properties of a shape; throws std::invalid_argument with the reason for bad dimensions.
SectionProperties section_properties(const std::string& type, const std::vector<double>& dims,
                                     double nu);

}  // namespace flexrom::core
