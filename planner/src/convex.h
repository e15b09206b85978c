#pragma once
// Exact distance between convex shapes (GJK with a certified lower bound) and
// between a convex shape and a triangle mesh (AABB tree + GJK).
//
// Why not fcl::distance: FCL 0.7's GJK (libccd and its own) stops early on
// curved shapes and over-estimates distances, by up to 6 cm for a box and a
// capsule and several millimetres for cylinders in our measurements (see
// docs/planner.md). Conservative advancement needs a distance that is never
// too large, so graspx runs its own GJK and uses the certified lower bound.
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspx/hands/hand_model.h"
#include "graspx/objects/primitive.h"

namespace graspx::planner::geometry {

using Eigen::Isometry3d;
using Eigen::Vector3d;

/// A convex shape: a core (point, segment, box, cylinder, frustum, triangle
/// or vertex set) swept by a ball of radius `margin` (spheres and capsules
/// are a point or a segment with a margin). Local frame S: boxes, cylinders,
/// frustums and segments are centred at the origin with their axis along z.
struct Convex {
  enum Kind { kPoint, kSegment, kBox, kCylinder, kFrustum, kTriangle, kPolytope };
  Kind kind = kPoint;
  Vector3d half =
      Vector3d::Zero();  // box: half extents; segment: (0,0,half length);
                         // cylinder: (r, r, half height); frustum: (r_bottom, r_top, half height)
  double margin = 0.0;   // sphere/capsule radius
  std::vector<Vector3d> points;  // triangle (3) or polytope vertices, in S

  static Convex Sphere(double r);
  static Convex Capsule(double r, double length);  // length of the cylindrical part, along z
  static Convex Box(const Vector3d& size);
  static Convex Cylinder(double r, double length);
  static Convex Frustum(double r_bottom, double r_top, double height);
  static Convex Triangle(const Vector3d& a, const Vector3d& b, const Vector3d& c);
  static Convex Polytope(std::vector<Vector3d> vertices);

  /// Support point of the core in direction d (in S), margin excluded.
  Vector3d CoreSupport(const Vector3d& d) const;
  /// Radius of a ball about the origin of S holding the whole shape.
  double BoundingRadius() const;
};

/// A convex shape placed by X (S in the common frame).
struct Placed {
  const Convex* shape = nullptr;
  Isometry3d X = Isometry3d::Identity();
};

/// Result of a distance query, in the common frame.
struct Distance {
  double distance = 0.0;     ///< upper bound (the witness points' separation); 0 if intersecting
  double lower_bound = 0.0;  ///< certified: the true distance is at least this (<= distance)
  Vector3d p_a = Vector3d::Zero();  ///< witness point on A
  Vector3d p_b = Vector3d::Zero();  ///< witness point on B
  bool intersecting = false;
  int triangle = -1;  ///< mesh queries: index of the nearest triangle
};

/// GJK distance between two placed convex shapes; `tolerance` bounds
/// distance - lower_bound (absolute, metres) unless the iteration cap is hit.
Distance ConvexDistance(const Placed& a, const Placed& b, double tolerance = 1e-9);

/// Axis-aligned bounds of a placed shape.
void Bounds(const Placed& a, Vector3d* lo, Vector3d* hi);

/// A static triangle mesh with an AABB tree, for distance queries.
class MeshTree {
 public:
  MeshTree(const std::vector<Vector3d>& vertices, const std::vector<Eigen::Vector3i>& triangles);
  /// Distance from a placed convex shape to the mesh surface (both in the
  /// mesh frame). Only candidates closer than `cutoff` are examined; the
  /// result's distance is +inf when nothing is closer. With `slack` in
  /// [0, 1), subtrees whose bounding-box distance exceeds (1 - slack) times
  /// the best distance found are skipped: the result's lower_bound is then
  /// still certified and at least (1 - slack) times the true distance, which
  /// is all conservative advancement needs far from contact, at a fraction
  /// of the cost of the exact answer (slack = 0).
  Distance Query(const Placed& a, double cutoff = 1e300, double slack = 0.0) const;
  int num_triangles() const { return static_cast<int>(tris_.size()); }

 private:
  struct Node {
    Vector3d lo, hi;
    int left = -1, right = -1;  // children; -1 for a leaf
    int begin = 0, end = 0;     // leaf: range in order_
  };
  int Build(int begin, int end);
  std::vector<Convex> tris_;
  std::vector<Vector3d> tri_lo_, tri_hi_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

/// The convex shape of a hand collision shape (in its shape frame S).
/// @throws std::invalid_argument for an unknown shape kind.
Convex HandConvex(const hands::Shape& s);
/// The convex shape of an object primitive (in its primitive frame).
/// @throws std::invalid_argument for an unknown primitive kind.
Convex PrimitiveConvex(const objects::Primitive& p);

}  // namespace graspx::planner::geometry
