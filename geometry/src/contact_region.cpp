// Contact regions: surface features of shape primitives and their clipping
// in the contact plane (see contact_region.h).
#include "graspx/geometry/contact_region.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

namespace graspx::geometry {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kPi = std::numbers::pi;

SurfaceFeature PointFeature(const Vector3d& p) { return {SurfaceFeature::Kind::kPoint, {p}}; }
SurfaceFeature SegmentFeature(const Vector3d& a, const Vector3d& b) {
  return {SurfaceFeature::Kind::kSegment, {a, b}};
}
SurfaceFeature CircleFeature(double r, double z) {
  SurfaceFeature f{SurfaceFeature::Kind::kPolygon, {}};
  for (int i = 0; i < kCapSegments; ++i) {
    const double a = 2.0 * kPi * i / kCapSegments;
    f.points_F.emplace_back(r * std::cos(a), r * std::sin(a), z);
  }
  return f;
}

/// Tolerances of one feature query, in the shape frame S.
struct Query {
  Vector3d p;  // the contact point
  Vector3d d;  // unit direction towards the other body
  double tol;  // surface tolerance (m)
  double cos_tol, sin_tol;
};

SurfaceFeature BoxFeature(const Vector3d& size, const Query& q) {
  const Vector3d h = 0.5 * size;
  for (int i = 0; i < 3; ++i) {
    for (double s : {1.0, -1.0}) {
      if (!(s * q.d(i) > q.cos_tol) || std::abs(q.p(i) - s * h(i)) > q.tol) continue;
      const int j = (i + 1) % 3, k = (i + 2) % 3;
      SurfaceFeature f{SurfaceFeature::Kind::kPolygon, {}};
      for (const auto& [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
        Vector3d v;
        v(i) = s * h(i);
        v(j) = a * h(j);
        v(k) = b * h(k);
        f.points_F.push_back(v);
      }
      return f;
    }
  }
  for (int i = 0; i < 3; ++i) {  // an edge along axis i
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    if (std::abs(q.d(i)) >= q.sin_tol) continue;
    if (std::abs(std::abs(q.p(j)) - h(j)) > q.tol || std::abs(std::abs(q.p(k)) - h(k)) > q.tol)
      continue;
    Vector3d a, b;
    a(j) = b(j) = std::copysign(h(j), q.p(j));
    a(k) = b(k) = std::copysign(h(k), q.p(k));
    a(i) = -h(i);
    b(i) = h(i);
    return SegmentFeature(a, b);
  }
  return PointFeature(q.p);
}

/// Caps of an axisymmetric shape: a face at z = +-h/2 of radius r_top /
/// r_bottom (0: no face), holding points with rho in [rho_min, r].
SurfaceFeature CapFeature(double r_bottom, double r_top, double half, double rho_min,
                          const Query& q, bool* found) {
  const double rho = std::hypot(q.p.x(), q.p.y());
  for (double s : {1.0, -1.0}) {
    const double r = s > 0 ? r_top : r_bottom;
    if (r <= 0 || !(s * q.d.z() > q.cos_tol) || std::abs(q.p.z() - s * half) > q.tol) continue;
    if (rho > r + q.tol || rho < rho_min - q.tol) continue;
    *found = true;
    return CircleFeature(r, s * half);
  }
  *found = false;
  return {};
}

/// A straight generator from (r0, z0) to (r1, z1) in the (rho, z) half-plane
/// of the contact point's azimuth, with outward normal `n_rz` (in (rho, z)).
SurfaceFeature GeneratorFeature(double r0, double z0, double r1, double z1, const Vector2d& n_rz,
                                const Query& q, bool* found) {
  *found = false;
  const double rho = std::hypot(q.p.x(), q.p.y());
  if (rho <= 0) return {};
  const Vector3d u(q.p.x() / rho, q.p.y() / rho, 0.0);
  const Vector3d n = n_rz.x() * u + n_rz.y() * Vector3d::UnitZ();
  if (!(n.dot(q.d) > q.cos_tol)) return {};
  // Distance of the point from the generator's line in the (rho, z) plane.
  const Vector2d a(r0, z0), b(r1, z1), x(rho, q.p.z());
  const Vector2d t = (b - a).normalized();
  const double along = (x - a).dot(t);
  const double off = std::abs((x - a).x() * t.y() - (x - a).y() * t.x());
  if (off > q.tol || along < -q.tol || along > (b - a).norm() + q.tol) return {};
  *found = true;
  return SegmentFeature(r0 * u + z0 * Vector3d::UnitZ(), r1 * u + z1 * Vector3d::UnitZ());
}

SurfaceFeature FeatureInS(const Shape& shape, const Query& q) {
  const Vector3d& s = shape.size;
  const double half = 0.5 * s.z();
  bool found = false;
  SurfaceFeature f;
  switch (shape.kind) {
    case ShapeKind::kBox:
      return BoxFeature(s, q);
    case ShapeKind::kSphere:
      break;
    case ShapeKind::kCylinder:
      f = CapFeature(s.x(), s.x(), half, 0.0, q, &found);
      if (!found) f = GeneratorFeature(s.x(), -half, s.x(), half, {1, 0}, q, &found);
      break;
    case ShapeKind::kCone: {
      const double r0 = s.x(), r1 = s.y();
      f = CapFeature(r0, r1, half, 0.0, q, &found);
      if (!found) {
        const Vector2d n = Vector2d(s.z(), r0 - r1).normalized();
        f = GeneratorFeature(r0, -half, r1, half, n, q, &found);
      }
      break;
    }
    case ShapeKind::kCapsule:
      f = GeneratorFeature(s.x(), -half, s.x(), half, {1, 0}, q, &found);
      break;
    case ShapeKind::kTube: {
      Query qt = q;  // tube distances run on a triangulation (shape.h)
      qt.tol += 2.0 * s.x() * (1.0 - std::cos(kPi / kTubeSegments));
      f = CapFeature(s.x(), s.x(), half, s.y(), qt, &found);
      if (!found) f = GeneratorFeature(s.x(), -half, s.x(), half, {1, 0}, qt, &found);
      if (!found) f = GeneratorFeature(s.y(), -half, s.y(), half, {-1, 0}, qt, &found);
      break;
    }
  }
  return found ? f : PointFeature(q.p);
}

// --- The contact plane and clipping. ---------------------------------------

/// The plane through o with unit normal n, and 2-D coordinates in it.
struct ContactPlane {
  Vector3d o, n, e1, e2;
  ContactPlane(const Vector3d& origin, const Vector3d& normal) : o(origin), n(normal) {
    int axis = 0;
    n.cwiseAbs().minCoeff(&axis);
    const Vector3d a = Vector3d::Unit(axis);
    e1 = (a - a.dot(n) * n).normalized();
    e2 = n.cross(e1);
  }
  Vector2d Uv(const Vector3d& x) const { return {e1.dot(x - o), e2.dot(x - o)}; }
  double Height(const Vector3d& x) const { return n.dot(x - o); }
  Vector3d Lift(const Vector2d& uv, double h) const {
    return o + uv.x() * e1 + uv.y() * e2 + h * n;
  }
};

/// An affine function over the plane, f(uv) = c + g . uv.
struct Affine {
  double c = 0.0;
  Vector2d g = Vector2d::Zero();
  double operator()(const Vector2d& uv) const { return c + g.dot(uv); }
};

double Cross(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

/// The heights of a planar polygon as an affine function of uv (from its
/// three best-spread vertices); false when it is seen edge-on.
bool PolygonHeight(const std::vector<Vector2d>& uv, const std::vector<double>& h, Affine* f) {
  std::size_t i1 = 0, i2 = 0;
  double best = 0;
  for (std::size_t i = 1; i < uv.size(); ++i) {
    const double d = (uv[i] - uv[0]).norm();
    if (d > best) {
      best = d;
      i1 = i;
    }
  }
  best = 0;
  for (std::size_t i = 1; i < uv.size(); ++i) {
    const double area = std::abs(Cross(uv[i1] - uv[0], uv[i] - uv[0]));
    if (area > best) {
      best = area;
      i2 = i;
    }
  }
  if (!(best > 1e-14)) return false;
  Eigen::Matrix3d A;
  A << 1, uv[0].x(), uv[0].y(), 1, uv[i1].x(), uv[i1].y(), 1, uv[i2].x(), uv[i2].y();
  const Vector3d x = A.partialPivLu().solve(Vector3d(h[0], h[i1], h[i2]));
  f->c = x(0);
  f->g = x.tail<2>();
  return true;
}

/// Keeps the part of a convex polygon where f >= 0.
std::vector<Vector2d> ClipPolygon(const std::vector<Vector2d>& poly,
                                  const std::function<double(const Vector2d&)>& f) {
  std::vector<Vector2d> out;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vector2d& a = poly[i];
    const Vector2d& b = poly[(i + 1) % poly.size()];
    const double fa = f(a), fb = f(b);
    if (fa >= 0) out.push_back(a);
    if ((fa >= 0) != (fb >= 0)) out.push_back(a + fa / (fa - fb) * (b - a));
  }
  return out;
}

/// Counter-clockwise order.
void MakeCounterClockwise(std::vector<Vector2d>* poly) {
  double area = 0;
  for (std::size_t i = 0; i < poly->size(); ++i)
    area += Cross((*poly)[i], (*poly)[(i + 1) % poly->size()]);
  if (area < 0) std::reverse(poly->begin(), poly->end());
}

/// A feature in the plane: its uv points and heights above the plane.
struct Flat {
  SurfaceFeature::Kind kind;
  std::vector<Vector2d> uv;
  std::vector<double> h;
  Affine height;  // polygons only
};

Flat Flatten(const SurfaceFeature& f, const ContactPlane& plane, bool* ok) {
  Flat flat{f.kind, {}, {}, {}};
  for (const auto& x : f.points_F) {
    flat.uv.push_back(plane.Uv(x));
    flat.h.push_back(plane.Height(x));
  }
  *ok = true;
  if (f.kind == SurfaceFeature::Kind::kPolygon) {
    *ok = PolygonHeight(flat.uv, flat.h, &flat.height);
    MakeCounterClockwise(&flat.uv);
    if (*ok) {  // the heights follow the (possibly reversed) order again
      flat.h.clear();
      for (const auto& uv : flat.uv) flat.h.push_back(flat.height(uv));
    }
  } else if (f.kind == SurfaceFeature::Kind::kSegment) {
    *ok = (flat.uv[1] - flat.uv[0]).norm() > 1e-12;
  }
  return flat;
}

/// Height of a segment feature above the plane at the point of its line
/// nearest to uv.
double SegmentHeightAt(const Flat& s, const Vector2d& uv) {
  const Vector2d d = s.uv[1] - s.uv[0];
  const double t = (uv - s.uv[0]).dot(d) / d.squaredNorm();
  return s.h[0] + t * (s.h[1] - s.h[0]);
}

double HeightAt(const Flat& f, const Vector2d& uv) {
  return f.kind == SurfaceFeature::Kind::kPolygon ? f.height(uv) : SegmentHeightAt(f, uv);
}

/// Clips the segment s to [t0, t1] (parameters along it) where f(point) >= 0.
void ClipSegment(const Flat& s, const std::function<double(const Vector2d&)>& f, double* t0,
                 double* t1) {
  const Vector2d a = s.uv[0], d = s.uv[1] - s.uv[0];
  const double f0 = f(a), f1 = f(a + d);  // f is affine along the segment
  if (f0 < 0 && f1 < 0) {
    *t1 = *t0 - 1;  // empty
    return;
  }
  if (f0 < 0) *t0 = std::max(*t0, f0 / (f0 - f1));
  if (f1 < 0) *t1 = std::min(*t1, f0 / (f0 - f1));
}

/// The region's uv points for a polygon `a` above a polygon `b`.
std::vector<Vector2d> PolygonPolygon(const Flat& a, const Flat& b, double gap) {
  std::vector<Vector2d> region = a.uv;
  for (std::size_t i = 0; i < b.uv.size() && !region.empty(); ++i) {
    const Vector2d p = b.uv[i], e = b.uv[(i + 1) % b.uv.size()] - p;
    region = ClipPolygon(region, [&](const Vector2d& x) { return Cross(e, x - p); });
  }
  if (region.empty()) return region;
  return ClipPolygon(region, [&](const Vector2d& x) { return gap - (a.height(x) - b.height(x)); });
}

/// A segment and a polygon (either above the other); the region's uv points.
std::vector<Vector2d> SegmentPolygon(const Flat& seg, const Flat& poly, bool seg_above,
                                     double gap) {
  double t0 = 0, t1 = 1;
  for (std::size_t i = 0; i < poly.uv.size() && t0 <= t1; ++i) {
    const Vector2d p = poly.uv[i], e = poly.uv[(i + 1) % poly.uv.size()] - p;
    ClipSegment(
        seg, [&](const Vector2d& x) { return Cross(e, x - p); }, &t0, &t1);
  }
  if (t0 <= t1) {
    ClipSegment(
        seg,
        [&](const Vector2d& x) {
          const double up = SegmentHeightAt(seg, x) - poly.height(x);
          return gap - (seg_above ? up : -up);
        },
        &t0, &t1);
  }
  if (t0 > t1) return {};
  const Vector2d d = seg.uv[1] - seg.uv[0];
  return {seg.uv[0] + t0 * d, seg.uv[0] + t1 * d};
}

/// Two segments: their overlap when parallel (`a` above `b`).
std::vector<Vector2d> SegmentSegment(const Flat& a, const Flat& b, double gap, double sin_tol,
                                     double line_tol) {
  const Vector2d db = b.uv[1] - b.uv[0];
  const Vector2d ub = db.normalized();
  const Vector2d ua = (a.uv[1] - a.uv[0]).normalized();
  if (std::abs(Cross(ua, ub)) > sin_tol) return {};  // crossing lines: a point contact
  // The two lines must coincide in the plane (both pass by the contact).
  if (std::abs(Cross(ub, a.uv[0] - b.uv[0])) > line_tol) return {};
  double s0 = std::max(0.0, std::min((a.uv[0] - b.uv[0]).dot(ub), (a.uv[1] - b.uv[0]).dot(ub)));
  double s1 =
      std::min(db.norm(), std::max((a.uv[0] - b.uv[0]).dot(ub), (a.uv[1] - b.uv[0]).dot(ub)));
  if (s0 > s1) return {};
  double t0 = s0 / db.norm(), t1 = s1 / db.norm();
  ClipSegment(
      b, [&](const Vector2d& x) { return gap - (SegmentHeightAt(a, x) - SegmentHeightAt(b, x)); },
      &t0, &t1);
  if (t0 > t1) return {};
  return {b.uv[0] + t0 * db, b.uv[0] + t1 * db};
}

}  // namespace

SurfaceFeature FeatureAt(const Shape& shape, const Vector3d& p_F, const Vector3d& toward_F,
                         double surface_tolerance, double angle_tolerance) {
  const Isometry3d& X = shape.X_FS;
  Query q;
  q.p = X.inverse() * p_F;
  q.d = X.linear().transpose() * toward_F.normalized();
  q.tol = surface_tolerance;
  q.cos_tol = std::cos(angle_tolerance);
  q.sin_tol = std::sin(angle_tolerance);
  SurfaceFeature f = FeatureInS(shape, q);
  for (auto& x : f.points_F) x = X * x;
  return f;
}

std::vector<Vector3d> ContactRegion(const SurfaceFeature& a, const SurfaceFeature& b,
                                    const Vector3d& p_b, const Vector3d& n_b, double gap_tolerance,
                                    double merge_distance) {
  using Kind = SurfaceFeature::Kind;
  const std::vector<Vector3d> single = {p_b};
  if (a.kind == Kind::kPoint || b.kind == Kind::kPoint) return single;
  const ContactPlane plane(p_b, n_b);
  bool ok_a = false, ok_b = false;
  const Flat fa = Flatten(a, plane, &ok_a);
  const Flat fb = Flatten(b, plane, &ok_b);
  if (!ok_a || !ok_b) return single;
  std::vector<Vector2d> uv;
  const double sin_tol = std::sin(kContactAngleTolerance);
  if (fa.kind == Kind::kPolygon && fb.kind == Kind::kPolygon) {
    uv = PolygonPolygon(fa, fb, gap_tolerance);
  } else if (fa.kind == Kind::kSegment && fb.kind == Kind::kPolygon) {
    uv = SegmentPolygon(fa, fb, true, gap_tolerance);
  } else if (fa.kind == Kind::kPolygon && fb.kind == Kind::kSegment) {
    uv = SegmentPolygon(fb, fa, false, gap_tolerance);
  } else {
    uv = SegmentSegment(fa, fb, gap_tolerance, sin_tol, gap_tolerance + merge_distance);
  }
  std::vector<Vector3d> out;
  for (const auto& x : uv) {
    const Vector3d p = plane.Lift(x, HeightAt(fb, x));
    bool near = false;
    for (const auto& q : out) near = near || (q - p).norm() < merge_distance;
    if (!near) out.push_back(p);
  }
  return out.empty() ? single : out;
}

std::vector<Vector3d> PlanarHullVertices(const std::vector<Vector3d>& points, const Vector3d& n,
                                         double merge_distance) {
  std::vector<Vector3d> unique;
  for (const auto& p : points) {
    bool near = false;
    for (const auto& q : unique) near = near || (q - p).norm() < merge_distance;
    if (!near) unique.push_back(p);
  }
  if (unique.size() <= 2) return unique;
  const ContactPlane plane(unique.front(), n.normalized());
  std::vector<std::pair<Vector2d, int>> uv;
  for (std::size_t i = 0; i < unique.size(); ++i) uv.emplace_back(plane.Uv(unique[i]), int(i));
  std::sort(uv.begin(), uv.end(), [](const auto& a, const auto& b) {
    return a.first.x() < b.first.x() || (a.first.x() == b.first.x() && a.first.y() < b.first.y());
  });
  // Andrew's monotone chain; collinear points are dropped.
  auto turn = [](const Vector2d& o, const Vector2d& a, const Vector2d& b) {
    return Cross(a - o, b - o);
  };
  std::vector<std::pair<Vector2d, int>> hull(2 * uv.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < uv.size(); ++i) {
    while (k >= 2 && turn(hull[k - 2].first, hull[k - 1].first, uv[i].first) <= 1e-18) --k;
    hull[k++] = uv[i];
  }
  for (std::size_t i = uv.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && turn(hull[k - 2].first, hull[k - 1].first, uv[i - 1].first) <= 1e-18) --k;
    hull[k++] = uv[i - 1];
  }
  hull.resize(k - 1);
  std::vector<Vector3d> out;
  for (const auto& h : hull) out.push_back(unique[h.second]);
  return out;
}

}  // namespace graspx::geometry
