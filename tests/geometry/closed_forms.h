// Closed-form distances that the geometry tests check graspx's (and FCL's)
// distances against.
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

namespace graspx::geometry::test {

/// Distance from p to a solid axis-aligned box with half extents `half`
/// centred at the origin; 0 inside.
inline double PointBoxDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& half) {
  return (p.cwiseAbs() - half).cwiseMax(0.0).norm();
}

/// Distance from p to a solid cylinder (radius r, half height h) about z
/// centred at the origin; 0 inside.
inline double PointCylinderDistance(const Eigen::Vector3d& p, double r, double h) {
  const double dr = std::max(0.0, std::hypot(p.x(), p.y()) - r);
  const double dz = std::max(0.0, std::abs(p.z()) - h);
  return std::hypot(dr, dz);
}

}  // namespace graspx::geometry::test
