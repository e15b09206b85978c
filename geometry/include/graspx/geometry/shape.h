#pragma once
/// @file
/// The one shape vocabulary of graspx: solid shape primitives placed in their
/// owner's frame, with exact volume, centre of mass, inertia, support,
/// bounds, surface normals and triangulation.
///
/// An object model (objects/) is a list of shapes in the object frame O; a
/// hand link (hands/) is a list of shapes in the link frame L. In both cases
/// the owner's frame is called F here and a shape's own frame S.
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspx/geometry/triangle_mesh.h"

namespace graspx::geometry {

enum class ShapeKind { kBox, kCylinder, kSphere, kCone, kCapsule, kTube };

/// "box", "cylinder", "sphere", "cone", "capsule", "tube".
std::string_view ToString(ShapeKind kind);
/// Inverse of ToString. @throws std::invalid_argument for an unknown name.
ShapeKind ShapeKindFromString(const std::string& name);
/// Every kind, in declaration order.
const std::vector<ShapeKind>& AllShapeKinds();

/// A solid shape placed in its owner's frame F.
///
/// `size` (metres), in the shape frame S:
///  - box: full extents (x, y, z), centred at S's origin;
///  - cylinder: (radius, radius, length) about z_S, centred;
///  - sphere: (r, r, r), centred;
///  - cone (a truncated cone, frustum): (bottom_radius, top_radius, height)
///    about z_S, centred, the bottom at z_S = -height/2; either radius may be
///    0 but not both;
///  - capsule: (radius, radius, length of the cylindrical part) about z_S;
///  - tube (a hollow cylinder open at both ends, e.g. a mug's wall):
///    (outer_radius, inner_radius, length) about z_S, centred; the only shape
///    that is not convex.
///
/// `X_FS` is the pose of S in F.
struct Shape {
  ShapeKind kind = ShapeKind::kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Isometry3d X_FS = Eigen::Isometry3d::Identity();
};

/// Factories. They do not validate; call ValidateShape.
Shape Box(double size_x, double size_y, double size_z,
          const Eigen::Isometry3d& X_FS = Eigen::Isometry3d::Identity());
Shape Cylinder(double radius, double length,
               const Eigen::Isometry3d& X_FS = Eigen::Isometry3d::Identity());
Shape Sphere(double radius, const Eigen::Isometry3d& X_FS = Eigen::Isometry3d::Identity());
Shape Cone(double bottom_radius, double top_radius, double height,
           const Eigen::Isometry3d& X_FS = Eigen::Isometry3d::Identity());
Shape Capsule(double radius, double length,
              const Eigen::Isometry3d& X_FS = Eigen::Isometry3d::Identity());
Shape Tube(double outer_radius, double inner_radius, double length,
           const Eigen::Isometry3d& X_FS = Eigen::Isometry3d::Identity());

/// @throws std::invalid_argument (the message starts with `what`) for non-finite
///   or non-positive sizes (cone: a negative radius or both zero; capsule
///   length may be 0; tube: inner radius not in (0, outer radius)), unequal
///   radii where they must be equal, or a non-rigid X_FS.
void ValidateShape(const Shape& shape, const std::string& what = "shape");

/// Segments of the triangulation on which tube distances are computed
/// (collider.h): its facets lie within r (1 - cos(pi / 256)), 3 µm for a
/// 40 mm tube, of the exact surface.
inline constexpr int kTubeSegments = 256;

/// True for every kind but the tube.
bool IsConvex(ShapeKind kind);

/// Exact volume (m^3).
double Volume(const Shape& shape);
/// Exact centre of mass of the uniform solid, in F (m).
Eigen::Vector3d CenterOfMass(const Shape& shape);
/// Exact inertia of the uniform solid of `density` (kg/m^3) about its own
/// centre of mass, expressed in F (kg m^2).
Eigen::Matrix3d Inertia(const Shape& shape, double density);

/// Exact support point of the shape's convex hull: a surface point
/// maximising dot(p_F, dir_F); `dir_F` need not be unit. In F.
Eigen::Vector3d Support(const Shape& shape, const Eigen::Vector3d& dir_F);

/// Exact largest distance from `p_F` to a point of the shape.
double MaxDistanceFrom(const Shape& shape, const Eigen::Vector3d& p_F);

/// Radius of the smallest ball about the origin of S that holds the shape.
double BoundingRadius(const Shape& shape);

/// Exact axis-aligned bounds of the shape in F.
void ShapeBounds(const Shape& shape, Eigen::Vector3d* min_F, Eigen::Vector3d* max_F);

/// The shape with X_FS replaced by X_GF * X_FS (the same shape expressed in
/// another frame G).
Shape Placed(const Shape& shape, const Eigen::Isometry3d& X_GF);

/// Outward unit surface normal at (or within a few micrometres of) the
/// surface point p_F. Where the point lies on several faces (a box edge, a
/// cylinder rim, a tube's rim) the face whose normal best matches `sep_F`
/// (the unit direction from the shape towards whatever touches it; zero if
/// unknown) is chosen. Returns false when no normal is defined there (the
/// centre of a sphere).
bool OutwardNormal(const Shape& shape, const Eigen::Vector3d& p_F, const Eigen::Vector3d& sep_F,
                   Eigen::Vector3d* n_F);

/// Closed, outward-oriented triangulation in F. Curved surfaces use
/// `segments` (>= 3) around the axis (spheres and capsule caps use
/// segments/2 latitude bands). Vertices lie on the exact surface (volumes
/// are slightly under-estimated, converging as O(1/segments^2)).
TriangleMesh Triangulate(const Shape& shape, int segments = 48);

}  // namespace graspx::geometry
