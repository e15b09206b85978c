#pragma once
// Bullet collision shapes of the objects and hand links, and conversions
// between Eigen and Bullet. Includes Bullet: only for bullet_scene.cpp and
// bullet_shapes.cpp.
#include <memory>
#include <vector>

#include <btBulletDynamicsCommon.h>
#include <Eigen/Geometry>

#include "graspx/geometry/shape.h"
#include "graspx/objects/object.h"

namespace graspx::dynamics {

inline btVector3 Bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
inline Eigen::Vector3d Eg(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }
btTransform Bt(const Eigen::Isometry3d& X);
Eigen::Isometry3d Eg(const btTransform& T);

/// One convex child of a compound, placed in the compound's frame B.
struct PlacedShape {
  std::unique_ptr<btConvexShape> shape;
  Eigen::Isometry3d X_BS = Eigen::Isometry3d::Identity();
};

/// Bullet convex pieces of a shape in its own frame S: one exact shape for
/// the convex kinds (margins at most `max_margin`, m, inside boxes and
/// cylinders; never Bullet's 4 cm default), a frustum as the hull of two
/// 32-gons, and a tube as one hull per angular sector (48 sectors: the chord
/// of a sector's inner arc lies 0.07 mm inside a 34 mm bore).
std::vector<std::unique_ptr<btConvexShape>> BulletPieces(const geometry::Shape& shape,
                                                         double max_margin);

/// The object's convex pieces in its body frame B (X_BO: the object frame in
/// B): its primitives' BulletPieces (margins at most 2 mm); a mesh as the
/// reduced hulls (btShapeHull, 42 directions) of ConvexPieces with
/// DefaultCellSize cells.
std::vector<PlacedShape> ObjectShapes(const objects::Object& object, const Eigen::Isometry3d& X_BO);

}  // namespace graspx::dynamics
