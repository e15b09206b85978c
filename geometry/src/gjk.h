#pragma once
// The GJK iteration of ConvexDistance (convex.h) over any two support
// functions, so that callers with special placements (the mesh tree's
// triangles and axis-aligned node boxes, placed by a translation only)
// inline their supports. Internal to geometry/.
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "graspx/geometry/convex.h"

namespace graspx::geometry::internal {

/// A vertex of the GJK simplex: w = a - b, a and b support points of A and B.
struct GjkVertex {
  Eigen::Vector3d w, a, b;
};

/// Closest point to the origin on the simplex s[0..n); reduces it to the
/// supporting sub-simplex and returns the barycentric weights of the kept
/// vertices. Returns false when the origin lies inside a (non-degenerate)
/// tetrahedron. Defined in convex.cpp.
bool ClosestOnSimplex(std::array<GjkVertex, 4>& s, int& n, std::array<double, 4>& lambda);

/// A stop test that never stops: GjkDistance runs to convergence.
struct NeverStop {
  bool operator()(double /*lower*/, double /*vn*/) const { return false; }
};

/// ConvexDistance between A (core support `support_a`, world points, its
/// origin `origin_a`, margin `margin_a`) and B likewise. A support function
/// maps a direction (world) to a support point of the core (world). The
/// arithmetic is that of ConvexDistance for any supports that return the
/// same points.
///
/// `stop(lower, vn)` is asked once per iteration with the cores' certified
/// lower bound so far (`lower`, never decreasing) and the norm of the
/// current closest point (`vn`, at least the cores' distance), both before
/// the margins are subtracted. When it returns true the iteration ends and
/// GjkDistance returns a default Distance with `*stopped` set: for callers
/// that only need a yes/no answer which the bounds already decide. Until
/// it does, the arithmetic is the same as without a stop test.
template <class SupportA, class SupportB, class Stop = NeverStop>
Distance GjkDistance(const Eigen::Vector3d& origin_a, double margin_a, const SupportA& support_a,
                     const Eigen::Vector3d& origin_b, double margin_b, const SupportB& support_b,
                     double tolerance, const Stop& stop = {}, bool* stopped = nullptr) {
  using Eigen::Vector3d;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::array<GjkVertex, 4> s;
  std::array<double, 4> lambda{1, 0, 0, 0};
  int n = 0;
  auto support = [&](const Vector3d& dir) {
    GjkVertex v;
    v.a = support_a(dir);
    v.b = support_b(-dir);
    v.w = v.a - v.b;
    return v;
  };
  Vector3d dir = origin_a - origin_b;
  if (dir.squaredNorm() == 0) dir = Vector3d::UnitX();
  s[0] = support(-dir);
  n = 1;
  Vector3d v = s[0].w;
  double lower = -kInf;
  bool intersecting = false;
  const double margin = margin_a + margin_b;
  for (int iter = 0; iter < 128; ++iter) {
    const double vn = v.norm();
    if (vn <= 1e-14) {
      intersecting = true;
      break;
    }
    const GjkVertex w = support(-v);
    lower = std::max(lower, v.dot(w.w) / vn);
    if (stop(lower, vn)) {
      *stopped = true;
      return Distance{};
    }
    // Converged to tolerance (callers need the distance refined, not only
    // certified positive).
    if (vn - lower <= tolerance) break;
    bool duplicate = false;
    for (int i = 0; i < n; ++i) duplicate = duplicate || (s[i].w - w.w).squaredNorm() < 1e-28;
    if (duplicate) break;
    s[n++] = w;
    if (!ClosestOnSimplex(s, n, lambda)) {
      intersecting = true;
      break;
    }
    Vector3d v_new = Vector3d::Zero();
    for (int i = 0; i < n; ++i) v_new += lambda[i] * s[i].w;
    if (v_new.squaredNorm() >= v.squaredNorm() * (1 - 1e-15)) {
      v = v_new;
      break;  // no progress: v is (numerically) the closest point
    }
    v = v_new;
  }
  Distance r;
  Vector3d pa = Vector3d::Zero(), pb = Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    pa += lambda[i] * s[i].a;
    pb += lambda[i] * s[i].b;
  }
  if (intersecting) {
    r.intersecting = true;
    r.distance = 0.0;
    r.lower_bound = -margin;  // nothing certified beyond "not separated"
    r.p_a = pa;
    r.p_b = pb;
    return r;
  }
  const double vn = v.norm();
  const Vector3d u = v / vn;  // from B towards A
  r.distance = vn - margin;
  r.lower_bound = std::min(lower, vn) - margin;
  r.p_a = pa - margin_a * u;
  r.p_b = pb + margin_b * u;
  r.intersecting = r.distance <= 0;
  if (r.intersecting) r.distance = 0.0;
  return r;
}

/// Convex::CoreSupport with the point, segment and box cases inline (the
/// same expressions; the other kinds call it).
inline Eigen::Vector3d CoreSupport(const Convex& c, const Eigen::Vector3d& d) {
  switch (c.kind) {
    case Convex::kPoint:
      return Eigen::Vector3d::Zero();
    case Convex::kSegment:
      return Eigen::Vector3d(0, 0, d.z() >= 0 ? c.half.z() : -c.half.z());
    case Convex::kBox:
      return Eigen::Vector3d(d.x() >= 0 ? c.half.x() : -c.half.x(),
                             d.y() >= 0 ? c.half.y() : -c.half.y(),
                             d.z() >= 0 ? c.half.z() : -c.half.z());
    default:
      return c.CoreSupport(d);
  }
}

/// PlacedSupport of a segment, from its axis alone: (X.linear()^T d).z()
/// is the axis' dot product with d, and X * (0, 0, h) the axis times h plus
/// the translation, the same values as the general expression's (its other
/// products are by zero).
inline Eigen::Vector3d SegmentSupport(const PlacedConvex& p, const Eigen::Vector3d& d) {
  const auto axis = p.X.linear().col(2);
  const double h = axis.dot(d) >= 0 ? p.shape->half.z() : -p.shape->half.z();
  return axis * h + p.X.translation();
}

/// The support of a convex shape placed by X (world = X * core).
inline Eigen::Vector3d PlacedSupport(const PlacedConvex& p, const Eigen::Vector3d& d) {
  return p.X * CoreSupport(*p.shape, p.X.linear().transpose() * d);
}

}  // namespace graspx::geometry::internal
