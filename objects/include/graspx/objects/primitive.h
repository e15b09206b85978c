#pragma once
/// @file
/// Shape primitives with exact volume, centre of mass, inertia and support.

#include <string>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspx/objects/mesh.h"

namespace graspx::objects {

enum class PrimitiveKind { kBox, kCylinder, kSphere, kCone, kCapsule };

/// "box", "cylinder", "sphere", "cone", "capsule".
std::string_view ToString(PrimitiveKind kind);
/// Inverse of ToString. @throws std::invalid_argument for an unknown name.
PrimitiveKind PrimitiveKindFromString(const std::string& name);

/// A solid shape primitive placed in the object frame O.
///
/// `size` (metres): box: full extents (x, y, z); cylinder: (radius, radius,
/// length); sphere: (r, r, r); cone (a truncated cone / frustum):
/// (bottom_radius, top_radius, height), either radius may be 0 but not both;
/// capsule: (radius, radius, length of the cylindrical part).
///
/// `X_OP` is the pose of the primitive frame P in O. Cylinder, cone and capsule
/// axes are P's z, centred at P's origin (FCL convention: z from -h/2 to +h/2;
/// the cone's bottom radius is at z = -h/2). The box and sphere are centred
/// at P's origin.
struct Primitive {
  PrimitiveKind kind = PrimitiveKind::kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Isometry3d X_OP = Eigen::Isometry3d::Identity();
};

/// Factories. They do not validate; call ValidatePrimitive (Object does).
Primitive Box(double size_x, double size_y, double size_z,
              const Eigen::Isometry3d& X_OP = Eigen::Isometry3d::Identity());
Primitive Cylinder(double radius, double length,
                   const Eigen::Isometry3d& X_OP = Eigen::Isometry3d::Identity());
Primitive Sphere(double radius, const Eigen::Isometry3d& X_OP = Eigen::Isometry3d::Identity());
Primitive Cone(double bottom_radius, double top_radius, double height,
               const Eigen::Isometry3d& X_OP = Eigen::Isometry3d::Identity());
Primitive Capsule(double radius, double length,
                  const Eigen::Isometry3d& X_OP = Eigen::Isometry3d::Identity());

/// @throws std::invalid_argument (mentioning `what`) for non-finite or
///   non-positive sizes (cone: negative radius or both zero; capsule length may
///   be 0), unequal radii where they must be equal, or a non-rigid X_OP.
void ValidatePrimitive(const Primitive& primitive, const std::string& what = "primitive");

/// Exact volume (m^3).
double Volume(const Primitive& primitive);
/// Exact centre of mass of the uniform solid, in O (m).
Eigen::Vector3d CenterOfMass(const Primitive& primitive);
/// Exact inertia of the uniform solid of `density` (kg/m^3) about its own
/// centre of mass, expressed in O (kg m^2).
Eigen::Matrix3d Inertia(const Primitive& primitive, double density);

/// Exact support point: a point of the primitive's surface maximising
/// dot(p_O, dir_O); `dir_O` need not be unit (zero -> any surface point). In O.
Eigen::Vector3d Support(const Primitive& primitive, const Eigen::Vector3d& dir_O);

/// Exact largest distance from `p_O` to a point of the primitive (its surface).
double MaxDistanceFrom(const Primitive& primitive, const Eigen::Vector3d& p_O);

/// Exact axis-aligned bounds of the primitive in O.
void PrimitiveBounds(const Primitive& primitive, Eigen::Vector3d* min_O, Eigen::Vector3d* max_O);

/// Closed, outward-oriented triangulation in O. Curved surfaces use
/// `segments` (>= 3) around the axis (spheres and capsule caps use
/// segments/2 latitude bands). Vertices lie on the exact surface (so volumes
/// are slightly under-estimated, converging as O(1/segments^2)).
TriangleMesh Triangulate(const Primitive& primitive, int segments = 48);

}  // namespace graspx::objects
