#pragma once
// Coordinate systems (CORD2R/C/S, CORD1R): every one is resolved to an origin and three axes in
// the basic system. Positions given in a cylindrical (r, θ°, z) or spherical (r, θ°, φ°) system
// are converted to basic; the displacement axes of a grid in a curvilinear system depend on the
// grid's position (radial, tangential, axial), as in Nastran.
#include <Eigen/Dense>

namespace flexrom::core {

struct CoordSystem {
  enum class Type { Rectangular, Cylindrical, Spherical };
  int id = 0;
  Type type = Type::Rectangular;
  Eigen::Vector3d origin{0, 0, 0};
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // columns: unit x, y, z in basic

  // A point given in this system's coordinates -> basic.
  Eigen::Vector3d to_basic(const Eigen::Vector3d& local) const;
  // Columns are the displacement directions at a basic point (basic components).
  Eigen::Matrix3d displacement_axes(const Eigen::Vector3d& x_basic) const;

  // Builds a system from three points in basic (A origin, B on z, C in the xz plane).
  static CoordSystem from_points(int id, Type type, const Eigen::Vector3d& a,
                                 const Eigen::Vector3d& b, const Eigen::Vector3d& c);
};

}  // namespace flexrom::core
