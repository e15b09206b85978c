#include "graspx/geometry/collider.h"

namespace graspx::geometry {

Collider::Collider(const Shape& shape) {
  ValidateShape(shape, "collider");
  bounding_radius_ = BoundingRadius(shape);
  if (IsConvex(shape.kind)) {
    convex_ = ConvexOf(shape);
    return;
  }
  Shape in_S = shape;
  in_S.X_FS = Eigen::Isometry3d::Identity();
  const TriangleMesh mesh_S = Triangulate(in_S, kTubeSegments);
  tree_ = std::make_shared<const MeshTree>(mesh_S.vertices, mesh_S.triangles);
}

Distance Collider::Query(const PlacedConvex& a, const Eigen::Isometry3d& X_CS, double slack,
                         double tolerance) const {
  if (!tree_) return ConvexDistance(a, PlacedConvex{&convex_, X_CS}, tolerance);
  const Eigen::Isometry3d X_SC = X_CS.inverse();
  Distance d = tree_->Query(PlacedConvex{a.shape, X_SC * a.X}, 1e300, slack);
  d.p_a = X_CS * d.p_a;
  d.p_b = X_CS * d.p_b;
  return d;
}

}  // namespace graspx::geometry
