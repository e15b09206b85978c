// The contacts of the final grasp: contact regions between the links and the
// object, reduced to the vertices of their convex hulls (sim_phases.h,
// geometry/contact_region.h).
#include <algorithm>
#include <cmath>

#include "graspx/geometry/contact_region.h"
#include "sim_phases.h"

namespace graspx::planner::internal {
namespace {

/// How far a nearest point may lie from a face or an edge to be on it (m).
constexpr double kSurfaceTolerance = 1e-6;

/// The region's points on a primitive part of the object.
std::vector<Vector3d> PrimitiveRegion(const SimModel& m, int link, const LinkDistance& d,
                                      const Vector3d& n_out, const Isometry3d& X_OL, double tol) {
  const geometry::Shape link_shape = geometry::Placed(m.links[link].shapes[d.shape], X_OL);
  const geometry::SurfaceFeature a =
      geometry::FeatureAt(link_shape, d.p_O_link, -n_out, kSurfaceTolerance);
  const geometry::SurfaceFeature b =
      geometry::FeatureAt(m.object.primitives()[d.part], d.p_O_object, n_out, kSurfaceTolerance);
  return geometry::ContactRegion(a, b, d.p_O_object, n_out, tol);
}

/// The region's points on a mesh: the vertices of the triangles near the
/// link that face it and lie within the tolerance of it, and the link
/// feature's points that lie within the tolerance of the mesh (projected
/// onto it), reduced to their hull's vertices.
std::vector<Vector3d> MeshRegion(const SimModel& m, int link, const LinkDistance& d,
                                 const Vector3d& n_out, const Isometry3d& X_OL, double tol,
                                 int* queries) {
  const auto& shape = m.links[link].shapes[d.shape];
  const geometry::PlacedConvex placed{&m.links[link].convex[d.shape], X_OL * shape.X_FS};
  const auto& mesh = m.object.mesh();
  const double cos_tol = std::cos(geometry::kContactAngleTolerance);
  std::vector<Vector3d> points = {d.p_O_object};
  const geometry::Convex point = geometry::Convex::Sphere(0.0);
  for (int t : m.mesh->TrianglesWithin(placed, tol)) {
    ++*queries;
    if (geometry::TriangleNormal(mesh, t).dot(n_out) < cos_tol) continue;
    for (int k = 0; k < 3; ++k) {
      const Vector3d& v = mesh.vertices[mesh.triangles[t](k)];
      Isometry3d X = Isometry3d::Identity();
      X.translation() = v;
      const geometry::Distance dv = geometry::ConvexDistance({&point, X}, placed);
      ++*queries;
      if (dv.intersecting || dv.distance <= tol) points.push_back(v);
    }
  }
  const geometry::SurfaceFeature a =
      geometry::FeatureAt(geometry::Placed(shape, X_OL), d.p_O_link, -n_out, kSurfaceTolerance);
  for (const auto& x : a.points_F) {
    Isometry3d X = Isometry3d::Identity();
    X.translation() = x;
    const geometry::Distance dm = m.mesh->Query({&point, X});
    ++*queries;
    if (dm.distance <= tol && geometry::TriangleNormal(mesh, dm.triangle).dot(n_out) >= cos_tol)
      points.push_back(dm.p_b);
  }
  return geometry::PlanarHullVertices(points, n_out);
}

}  // namespace

void LinkObjectContacts(const SimModel& m, int l, const Isometry3d& X_OL, double tol, int* queries,
                        std::vector<GraspContact>* out, const LinkQueries* last_queries) {
  const int n_parts = m.mesh ? 1 : static_cast<int>(m.parts.size());
  for (int sh = 0; sh < static_cast<int>(m.links[l].shapes.size()); ++sh) {
    for (int p = 0; p < n_parts; ++p) {
      // The closing's last query of this shape, when it was made at this pose.
      const ShapeQuery* last = m.mesh && last_queries && sh < static_cast<int>(last_queries->size())
                                   ? &(*last_queries)[sh]
                                   : nullptr;
      if (last && m.KnownApart(l, sh, X_OL, *last)) continue;
      const LinkDistance d = m.ShapePartDistance(l, sh, m.mesh ? -1 : p, X_OL, queries, last);
      if (d.distance >= tol || d.distance < 0)
        continue;  // apart, or intersecting: no nearest points
      const Vector3d n_out = m.OutwardNormal(d);
      const std::vector<Vector3d> region = m.mesh ? MeshRegion(m, l, d, n_out, X_OL, tol, queries)
                                                  : PrimitiveRegion(m, l, d, n_out, X_OL, tol);
      for (const Vector3d& p_OC : region) {
        // The same point with the same normal from another shape or part
        // of the link (a shared face, an overlap) counts once.
        const bool duplicate = std::any_of(out->begin(), out->end(), [&](const GraspContact& c) {
          return c.link == l && (c.contact.p_OC - p_OC).norm() < 3.2e-4 &&
                 (-c.contact.n_OC).dot(n_out) > std::cos(geometry::kContactAngleTolerance);
        });
        if (duplicate) continue;
        GraspContact gc;
        gc.link = l;
        gc.gap = std::max(0.0, d.distance);
        gc.contact.p_OC = p_OC;
        gc.contact.n_OC = -n_out;
        gc.contact.mu = m.ContactFriction(l, X_OL, p_OC);
        gc.contact.link = m.hand.link(l).name;
        out->push_back(gc);
      }
    }
  }
}

std::vector<GraspContact> ObjectContacts(const SimModel& m, SimState* s) {
  std::vector<GraspContact> out;
  for (int l = 0; l < m.hand.num_links(); ++l)
    LinkObjectContacts(
        m, l, s->X_OL[l], m.options.contact_tolerance, &s->queries, &out,
        l < static_cast<int>(s->last_queries.size()) ? &s->last_queries[l] : nullptr);
  return out;
}

}  // namespace graspx::planner::internal
