#pragma once
/// @file
/// Contact regions between touching shapes.
///
/// GraspIt!'s rule, which the seed's kinematic simulation followed: where two
/// surfaces touch along a face or a line, the contact is not one arbitrary
/// nearest point but the region where the two surfaces lie within the contact
/// tolerance of each other, represented by the vertices of its convex hull,
/// all with the region's normal (GraspIt! CollisionInterface::
/// compactContactSet; docs/planner.md, "Contact regions"). For a fixed normal
/// and friction the contact wrench is affine in the contact position, so the
/// hull's vertices span the same wrenches as the whole region.
///
/// Here a region is computed exactly for the flat and straight pieces of
/// shape primitives: a face (polygon), an edge or a straight line of a curved
/// surface (segment), or a point, clipped against each other in the contact
/// plane and by the gap tolerance (the gap between two nearly parallel
/// features is affine over the plane). Frames: everything is in one common
/// frame F (the object frame O in the planner).
#include <vector>

#include <Eigen/Core>

#include "graspx/geometry/shape.h"

namespace graspx::geometry {

/// The flat or straight piece of a shape's surface at a contact, in F.
struct SurfaceFeature {
  enum class Kind { kPoint, kSegment, kPolygon };
  Kind kind = Kind::kPoint;
  /// kPoint: one point; kSegment: the two end points; kPolygon: at least three
  /// vertices of a convex planar polygon, in order around it (m).
  std::vector<Eigen::Vector3d> points_F;
};

/// Angle (rad) within which two directions count as the same: GraspIt!'s
/// normal grouping (cosine above 1 - 1e-3, 2.56 degrees).
inline constexpr double kContactAngleTolerance = 0.044725;

/// Segments of the polygon that stands for a circular face (cylinder and
/// cone caps, tube rims). Its vertices lie on the circle, so the region is
/// never larger than the true one.
inline constexpr int kCapSegments = 16;

/// The feature of `shape` (placed in F by its X_FS) at its surface point
/// p_F that faces the unit direction `toward_F` (from the shape towards the
/// body it touches):
///  - a face whose outward normal is within `angle_tolerance` of toward_F and
///    that holds p_F: a box face; a cylinder or cone cap and a tube rim as a
///    kCapSegments-gon of their outer circle (the convex hull of a rim's
///    annulus is its outer disc);
///  - else a straight line of the surface through p_F whose outward normal is
///    within the tolerance of toward_F: a box edge, a generator of a
///    cylinder, cone, tube wall or capsule side;
///  - else the point p_F.
/// `surface_tolerance` (m) is how far p_F may lie from a face or line to be
/// on it (tubes add the sagitta of their distance triangulation).
SurfaceFeature FeatureAt(const Shape& shape, const Eigen::Vector3d& p_F,
                         const Eigen::Vector3d& toward_F, double surface_tolerance,
                         double angle_tolerance = kContactAngleTolerance);

/// The contact region between feature `a` and feature `b` that touch near
/// p_b, a point of b's surface where b's outward unit normal is n_b (a lies
/// on the side of +n_b). The region is where a lies within `gap_tolerance`
/// (m) above b, for two polygons, a polygon and a segment, or two parallel
/// segments (within kContactAngleTolerance); it is returned as the vertices
/// of its convex hull, lying on b's surface, with points closer than
/// `merge_distance` (m; GraspIt! drops points 0.32 mm apart) merged. Any
/// other pair (a point, crossing lines, an empty clip) gives {p_b}.
std::vector<Eigen::Vector3d> ContactRegion(const SurfaceFeature& a, const SurfaceFeature& b,
                                           const Eigen::Vector3d& p_b, const Eigen::Vector3d& n_b,
                                           double gap_tolerance, double merge_distance = 3.2e-4);

/// The points of `points` that are vertices of their convex hull seen along
/// the unit normal n (projected onto a plane perpendicular to n), in order
/// around the hull; collinear points give their two end points, and points
/// closer than `merge_distance` (m) count once. For regions that are not a
/// clip of two features, such as those on a triangle mesh.
std::vector<Eigen::Vector3d> PlanarHullVertices(const std::vector<Eigen::Vector3d>& points,
                                                const Eigen::Vector3d& n,
                                                double merge_distance = 3.2e-4);

}  // namespace graspx::geometry
