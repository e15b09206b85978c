#pragma once
/// @file
/// Mass properties of uniform solids: primitives, compositions, closed meshes.

#include <vector>

#include <Eigen/Core>

#include "graspx/geometry/shape.h"
#include "graspx/objects/mesh.h"

namespace graspx::objects {

/// Mass properties of a rigid body S in frame O.
struct MassProperties {
  double volume = 0.0;                                 ///< m^3
  double mass = 0.0;                                   ///< kg
  Eigen::Vector3d p_OScm = Eigen::Vector3d::Zero();    ///< centre of mass in O (m)
  Eigen::Matrix3d I_SScm_O = Eigen::Matrix3d::Zero();  ///< inertia about Scm, in O (kg m^2)
};

/// Exact mass properties of one primitive of uniform `density` (kg/m^3).
MassProperties PrimitiveMassProperties(const geometry::Shape& primitive, double density);

/// Sum of bodies (parallel-axis theorem). Overlapping parts are simply summed
/// (their common volume counts twice): compositions should not overlap much.
/// An empty list gives all zeros.
MassProperties Combine(const std::vector<MassProperties>& parts);

/// Mass properties of the solid enclosed by a closed, outward-oriented mesh
/// (divergence theorem, exact for the polyhedron).
/// @throws std::invalid_argument if the enclosed (signed) volume is not > 0.
MassProperties MeshMassProperties(const geometry::TriangleMesh& mesh, double density);

/// Convex hull of the vertices (qhull), as a closed outward mesh.
/// @throws std::invalid_argument if the points are degenerate (flat, < 4).
geometry::TriangleMesh ConvexHull(const std::vector<Eigen::Vector3d>& points);

/// Returns `props` with all masses/inertias rescaled to total mass `mass`.
MassProperties WithMass(const MassProperties& props, double mass);

}  // namespace graspx::objects
