#include "graspx/objects/mass_properties.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace graspx::objects {

using geometry::TriangleMesh;

using Eigen::Matrix3d;
using Eigen::Vector3d;

MassProperties PrimitiveMassProperties(const geometry::Shape& primitive, double density) {
  MassProperties mp;
  mp.volume = Volume(primitive);
  mp.mass = density * mp.volume;
  mp.p_OScm = CenterOfMass(primitive);
  mp.I_SScm_O = Inertia(primitive, density);
  return mp;
}

MassProperties Combine(const std::vector<MassProperties>& parts) {
  MassProperties out;
  for (const MassProperties& p : parts) {
    out.volume += p.volume;
    out.mass += p.mass;
    out.p_OScm += p.mass * p.p_OScm;
  }
  if (out.mass > 0) out.p_OScm /= out.mass;
  for (const MassProperties& p : parts) {
    const Vector3d d = p.p_OScm - out.p_OScm;
    out.I_SScm_O +=
        p.I_SScm_O + p.mass * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose());
  }
  return out;
}

MassProperties MeshMassProperties(const TriangleMesh& mesh, double density) {
  if (mesh.vertices.empty() || mesh.triangles.empty()) {
    throw std::invalid_argument("MeshMassProperties: empty mesh");
  }
  // Tetrahedra from a reference point r (the vertex mean: keeps round-off small).
  Vector3d r = Vector3d::Zero();
  for (const Vector3d& v : mesh.vertices) r += v;
  r /= static_cast<double>(mesh.vertices.size());
  double vol = 0.0;
  Vector3d first = Vector3d::Zero();   // ∫ x dV (about r)
  Matrix3d second = Matrix3d::Zero();  // ∫ x x^T dV (about r)
  for (const auto& t : mesh.triangles) {
    const Vector3d a = mesh.vertices[t[0]] - r, b = mesh.vertices[t[1]] - r,
                   c = mesh.vertices[t[2]] - r;
    const double v = a.dot(b.cross(c)) / 6.0;
    const Vector3d s = a + b + c;
    vol += v;
    first += v * s / 4.0;
    second +=
        v / 20.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  if (!(vol > 0)) {
    throw std::invalid_argument("MeshMassProperties: enclosed volume is not positive (" +
                                std::to_string(vol) + " m^3): open or inverted mesh");
  }
  const Vector3d c = first / vol;                         // COM about r
  const Matrix3d cov = second - vol * c * c.transpose();  // ∫ y y^T dV about the COM
  MassProperties mp;
  mp.volume = vol;
  mp.mass = density * vol;
  mp.p_OScm = r + c;
  mp.I_SScm_O = density * (cov.trace() * Matrix3d::Identity() - cov);
  return mp;
}

TriangleMesh ConvexHull(const std::vector<Vector3d>& points) {
  if (points.size() < 4) throw std::invalid_argument("ConvexHull: fewer than 4 points");
  std::vector<coordT> coords;
  coords.reserve(3 * points.size());
  for (const Vector3d& p : points) {
    if (!p.allFinite()) throw std::invalid_argument("ConvexHull: non-finite point");
    coords.insert(coords.end(), {p.x(), p.y(), p.z()});
  }
  qhT qh_storage;
  qhT* qh = &qh_storage;
  FILE* devnull = std::fopen("/dev/null", "w");
  qh_zero(qh, devnull);
  char options[] = "qhull Qt";
  const int exitcode = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coords.data(), False,
                                    options, nullptr, devnull);
  TriangleMesh hull;
  if (exitcode == 0) {
    std::vector<int> map(points.size(), -1);
    facetT* facet;
    FORALLfacets {
      int ids[3];
      int k = 0;
      vertexT *vertex, **vertexp;
      FOREACHvertex_(facet->vertices) {
        if (k < 3) ids[k] = qh_pointid(qh, vertex->point);
        ++k;
      }
      if (k != 3) continue;
      for (int& id : ids) {
        if (map[id] < 0) {
          map[id] = static_cast<int>(hull.vertices.size());
          hull.vertices.push_back(points[id]);
        }
        id = map[id];
      }
      Eigen::Vector3i tri(ids[0], ids[1], ids[2]);
      const Vector3d n = (hull.vertices[tri[1]] - hull.vertices[tri[0]])
                             .cross(hull.vertices[tri[2]] - hull.vertices[tri[0]]);
      const Vector3d qn(facet->normal[0], facet->normal[1], facet->normal[2]);
      if (n.dot(qn) < 0) std::swap(tri[1], tri[2]);
      hull.triangles.push_back(tri);
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (devnull != nullptr) std::fclose(devnull);
  if (exitcode != 0 || hull.triangles.size() < 4) {
    throw std::invalid_argument("ConvexHull: degenerate point set (flat or collinear)");
  }
  return hull;
}

MassProperties WithMass(const MassProperties& props, double mass) {
  MassProperties out = props;
  if (props.mass > 0) {
    const double k = mass / props.mass;
    out.I_SScm_O *= k;
  }
  out.mass = mass;
  return out;
}

}  // namespace graspx::objects
