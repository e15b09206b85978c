#pragma once
/// @file
/// FCL collision geometry of an Object. FCL is only forward-declared here
/// and is a private dependency of graspx::objects: code that calls
/// fcl::collide on these parts includes <fcl/...> and links FCL itself.
/// Use FCL for boolean collision tests only, never for distances that must
/// not be over-estimated (docs/dependencies.md).

#include <memory>
#include <vector>

#include <Eigen/Geometry>

namespace fcl {
template <typename S>
class CollisionGeometry;
}

namespace graspx::objects {

class Object;

/// One FCL geometry placed in the object frame O at X_OP.
struct CollisionPart {
  std::shared_ptr<fcl::CollisionGeometry<double>> geometry;
  Eigen::Isometry3d X_OP = Eigen::Isometry3d::Identity();
};

/// Builds fresh collision parts: exact fcl::Box, Cylinder, Sphere, Capsule for
/// primitives; a truncated cone becomes an fcl::Convex of its 48-segment
/// triangulation (FCL's Cone is not truncated); a mesh object becomes one
/// fcl::BVHModel<fcl::OBBRSSd> with X_OP = identity. Prefer
/// Object::collision_parts(), which builds them once and caches them.
std::vector<CollisionPart> MakeCollisionParts(const Object& object);

/// Boolean collision of two placed objects (fcl::collide on their cached
/// collision parts; W is any common frame): true when they touch or
/// interpenetrate. Primitive parts are solids; a mesh object's part is its
/// surface, so a shape entirely inside a closed mesh without touching its
/// surface is not reported. Mesh against mesh is exact triangle against
/// triangle (OBBRSS trees), which graspx's distance code does not do.
bool ObjectsIntersect(const Object& a, const Eigen::Isometry3d& X_WA, const Object& b,
                      const Eigen::Isometry3d& X_WB);

/// As ObjectsIntersect, for an object and a solid box of full extents
/// `size_B` (m) whose centre frame B is at X_WB.
bool ObjectIntersectsBox(const Object& a, const Eigen::Isometry3d& X_WA,
                         const Eigen::Vector3d& size_B, const Eigen::Isometry3d& X_WB);

}  // namespace graspx::objects
