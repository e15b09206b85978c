#pragma once
/// @file
/// Exact distance between convex shapes: GJK with a certified lower bound.
///
/// Why not fcl::distance: conservative advancement needs a distance that is
/// never too large. FCL 0.7's GJK at its default tolerance over-estimates
/// distances between curved shapes by millimetres (docs/planner.md); ours
/// returns, with every answer, a lower bound certified by the separating
/// direction of its last iteration.
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspx/geometry/shape.h"

namespace graspx::geometry {

/// A convex shape: a core (point, segment, box, cylinder, frustum, triangle
/// or vertex set) swept by a ball of radius `margin` (spheres and capsules
/// are a point or a segment with a margin). Local frame S: boxes, cylinders,
/// frustums and segments are centred at the origin with their axis along z.
struct Convex {
  enum Kind { kPoint, kSegment, kBox, kCylinder, kFrustum, kTriangle, kPolytope };
  Kind kind = kPoint;
  /// box: half extents; segment: (0, 0, half length); cylinder: (r, r, half
  /// height); frustum: (r_bottom, r_top, half height). Metres.
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  double margin = 0.0;                  ///< sphere/capsule radius (m)
  std::vector<Eigen::Vector3d> points;  ///< triangle (3) or polytope vertices, in S

  static Convex Sphere(double r);
  static Convex Capsule(double r, double length);  ///< length of the cylindrical part, along z
  static Convex Box(const Eigen::Vector3d& size);
  static Convex Cylinder(double r, double length);
  static Convex Frustum(double r_bottom, double r_top, double height);
  static Convex Triangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                         const Eigen::Vector3d& c);
  static Convex Polytope(std::vector<Eigen::Vector3d> vertices);

  /// Support point of the core in direction d (in S), margin excluded.
  Eigen::Vector3d CoreSupport(const Eigen::Vector3d& d) const;
  /// Radius of a ball about the origin of S holding the whole shape.
  double BoundingRadius() const;
};

/// The convex shape of a convex Shape (kind and size; its X_FS is not used).
/// @throws std::invalid_argument for a tube (not convex: see collider.h).
Convex ConvexOf(const Shape& shape);

/// A convex shape placed in a common frame C by X = X_CS.
struct PlacedConvex {
  const Convex* shape = nullptr;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
};

/// Result of a distance query, in the common frame C.
struct Distance {
  double distance = 0.0;     ///< upper bound (the witness points' separation); 0 if intersecting
  double lower_bound = 0.0;  ///< certified: the true distance is at least this (<= distance)
  Eigen::Vector3d p_a = Eigen::Vector3d::Zero();  ///< witness point on A
  Eigen::Vector3d p_b = Eigen::Vector3d::Zero();  ///< witness point on B
  bool intersecting = false;
  int triangle = -1;  ///< mesh queries: index of the nearest triangle of B
};

/// GJK distance between two placed convex shapes; `tolerance` bounds
/// distance - lower_bound (absolute, metres) unless the iteration cap is hit.
Distance ConvexDistance(const PlacedConvex& a, const PlacedConvex& b, double tolerance = 1e-9);

/// Axis-aligned bounds of a placed convex shape, in C.
void Bounds(const PlacedConvex& a, Eigen::Vector3d* lo, Eigen::Vector3d* hi);

}  // namespace graspx::geometry
