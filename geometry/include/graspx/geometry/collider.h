#pragma once
/// @file
/// Any Shape prepared for certified distance queries against convex shapes.
#include <memory>

#include <Eigen/Geometry>

#include "graspx/geometry/convex.h"
#include "graspx/geometry/mesh_tree.h"
#include "graspx/geometry/shape.h"

namespace graspx::geometry {

/// A shape in its own frame S, ready for distance queries: its exact convex
/// core for a convex shape; for the (non-convex) tube, a mesh tree over its
/// triangulation with kTubeSegments segments. Immutable; cheap to copy
/// (shares its tree).
class Collider {
 public:
  /// @throws std::invalid_argument for an invalid shape (ValidateShape).
  explicit Collider(const Shape& shape);

  /// Distance between the convex shape `a` (placed in a common frame C) and
  /// this shape placed at X_CS, in C. For a tube, `slack` is passed to
  /// MeshTree::Query (0: exact); convex shapes are always exact to
  /// `tolerance` (m).
  Distance Query(const PlacedConvex& a, const Eigen::Isometry3d& X_CS, double slack = 0.0,
                 double tolerance = 1e-9) const;

  /// The convex core, or nullptr for a tube.
  const Convex* convex() const { return tree_ ? nullptr : &convex_; }
  /// Radius of a ball about the origin of S holding the shape.
  double bounding_radius() const { return bounding_radius_; }

 private:
  Convex convex_;
  std::shared_ptr<const MeshTree> tree_;
  double bounding_radius_ = 0.0;
};

}  // namespace graspx::geometry
