#include "graspx/geometry/convex.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "gjk.h"

namespace graspx::geometry {
namespace {

using Eigen::Vector3d;

constexpr double kInf = std::numeric_limits<double>::infinity();

Vector3d WorldSupport(const PlacedConvex& p, const Vector3d& d) {
  return internal::PlacedSupport(p, d);
}

}  // namespace

namespace internal {
namespace {

/// A sub-simplex of the GJK simplex: up to three (index, barycentric weight)
/// pairs, in the order they are kept.
struct SubSimplex {
  std::array<std::pair<int, double>, 3> v;
  int count = 0;
  void Add(int index, double weight) { v[count++] = {index, weight}; }
};

/// Makes `sub`'s vertices s[0..n), in their order, with their weights.
void Keep(const SubSimplex& sub, std::array<GjkVertex, 4>& s, int& n,
          std::array<double, 4>& lambda) {
  bool ascending = true;  // then s[m] = s[i] in place (i >= m) is safe
  for (int k = 1; k < sub.count; ++k) ascending = ascending && sub.v[k].first > sub.v[k - 1].first;
  if (ascending) {
    for (int m = 0; m < sub.count; ++m) {
      const auto& [i, l] = sub.v[m];
      if (i != m) s[m] = s[i];
      lambda[m] = l;
    }
  } else {
    std::array<GjkVertex, 3> t;  // at most three are kept
    for (int m = 0; m < sub.count; ++m) {
      t[m] = s[sub.v[m].first];
      lambda[m] = sub.v[m].second;
    }
    for (int m = 0; m < sub.count; ++m) s[m] = t[m];
  }
  n = sub.count;
}

/// The sub-simplex of the triangle (s[ia], s[ib], s[ic]) nearest the origin
/// (Ericson, Real-Time Collision Detection, 5.1.5, with p = origin).
SubSimplex ClosestOnTriangle(const std::array<GjkVertex, 4>& s, int ia, int ib, int ic) {
  SubSimplex out;
  const Vector3d& a = s[ia].w;
  const Vector3d& b = s[ib].w;
  const Vector3d& c = s[ic].w;
  const Vector3d ab = b - a, ac = c - a, ap = -a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) {
    out.Add(ia, 1.0);
    return out;
  }
  const Vector3d bp = -b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) {
    out.Add(ib, 1.0);
    return out;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    out.Add(ia, 1 - v);
    out.Add(ib, v);
    return out;
  }
  const Vector3d cp = -c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) {
    out.Add(ic, 1.0);
    return out;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    out.Add(ia, 1 - w);
    out.Add(ic, w);
    return out;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    out.Add(ib, 1 - w);
    out.Add(ic, w);
    return out;
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  out.Add(ia, 1 - v - w);
  out.Add(ib, v);
  out.Add(ic, w);
  return out;
}

/// The sub-simplex of the tetrahedron s[0..4) nearest the origin, or
/// count 0 when the origin is inside it (on the inner side of every face).
SubSimplex ClosestOnTetrahedron(const std::array<GjkVertex, 4>& s) {
  static constexpr int kFaces[4][4] = {{0, 1, 2, 3}, {0, 3, 1, 2}, {0, 2, 3, 1}, {1, 3, 2, 0}};
  double best = kInf;
  SubSimplex best_sub;
  for (const auto& f : kFaces) {
    const Vector3d& a = s[f[0]].w;
    const Vector3d nrm = (s[f[1]].w - a).cross(s[f[2]].w - a);
    const double side_origin = nrm.dot(-a);
    const double side_opposite = nrm.dot(s[f[3]].w - a);
    const bool outside =
        side_origin * side_opposite <= 0 && !(side_origin == 0 && side_opposite != 0);
    if (!outside) continue;
    const SubSimplex sub = ClosestOnTriangle(s, f[0], f[1], f[2]);
    Vector3d p = Vector3d::Zero();
    for (int i = 0; i < sub.count; ++i) p += sub.v[i].second * s[sub.v[i].first].w;
    const double d2 = p.squaredNorm();
    if (d2 < best) {
      best = d2;
      best_sub = sub;
    }
  }
  return best_sub;
}

}  // namespace

bool ClosestOnSimplex(std::array<GjkVertex, 4>& s, int& n, std::array<double, 4>& lambda) {
  SubSimplex sub;
  if (n == 1) {
    lambda[0] = 1.0;
    return true;
  }
  if (n == 2) {
    const Vector3d& a = s[0].w;
    const Vector3d ab = s[1].w - a;
    const double len2 = ab.squaredNorm();
    double t = len2 > 0 ? std::clamp(-a.dot(ab) / len2, 0.0, 1.0) : 0.0;
    if (t <= 0) {
      sub.Add(0, 1.0);
    } else if (t >= 1) {
      sub.Add(1, 1.0);
    } else {
      sub.Add(0, 1 - t);
      sub.Add(1, t);
    }
  } else if (n == 3) {
    sub = ClosestOnTriangle(s, 0, 1, 2);
  } else {
    sub = ClosestOnTetrahedron(s);
    if (sub.count == 0) return false;
  }
  Keep(sub, s, n, lambda);
  return true;
}

}  // namespace internal

Convex Convex::Sphere(double r) {
  Convex c;
  c.kind = kPoint;
  c.margin = r;
  return c;
}
Convex Convex::Capsule(double r, double length) {
  Convex c;
  c.kind = kSegment;
  c.half = Vector3d(0, 0, 0.5 * length);
  c.margin = r;
  return c;
}
Convex Convex::Box(const Vector3d& size) {
  Convex c;
  c.kind = kBox;
  c.half = 0.5 * size;
  return c;
}
Convex Convex::Cylinder(double r, double length) {
  Convex c;
  c.kind = kCylinder;
  c.half = Vector3d(r, r, 0.5 * length);
  return c;
}
Convex Convex::Frustum(double r_bottom, double r_top, double height) {
  Convex c;
  c.kind = kFrustum;
  c.half = Vector3d(r_bottom, r_top, 0.5 * height);
  return c;
}
Convex Convex::Triangle(const Vector3d& a, const Vector3d& b, const Vector3d& c) {
  Convex t;
  t.kind = kTriangle;
  t.points = {a, b, c};
  return t;
}
Convex Convex::Polytope(std::vector<Vector3d> vertices) {
  Convex t;
  t.kind = kPolytope;
  t.points = std::move(vertices);
  return t;
}

Vector3d Convex::CoreSupport(const Vector3d& d) const {
  switch (kind) {
    case kPoint:
      return Vector3d::Zero();
    case kSegment:
      return Vector3d(0, 0, d.z() >= 0 ? half.z() : -half.z());
    case kBox:
      return Vector3d(d.x() >= 0 ? half.x() : -half.x(), d.y() >= 0 ? half.y() : -half.y(),
                      d.z() >= 0 ? half.z() : -half.z());
    case kCylinder: {
      const double rho = std::hypot(d.x(), d.y());
      const double s = rho > 0 ? half.x() / rho : 0.0;
      return Vector3d(s * d.x(), s * d.y(), d.z() >= 0 ? half.z() : -half.z());
    }
    case kFrustum: {
      const double rho = std::hypot(d.x(), d.y());
      const Vector3d radial = rho > 0 ? Vector3d(d.x() / rho, d.y() / rho, 0) : Vector3d::Zero();
      const Vector3d bottom = half.x() * radial - Vector3d(0, 0, half.z());
      const Vector3d top = half.y() * radial + Vector3d(0, 0, half.z());
      return d.dot(top) >= d.dot(bottom) ? top : bottom;
    }
    case kTriangle:
    case kPolytope: {
      int best = 0;
      double best_dot = -kInf;
      for (std::size_t i = 0; i < points.size(); ++i) {
        const double v = d.dot(points[i]);
        if (v > best_dot) {
          best_dot = v;
          best = static_cast<int>(i);
        }
      }
      return points[best];
    }
  }
  return Vector3d::Zero();
}

double Convex::BoundingRadius() const {
  double r = 0;
  switch (kind) {
    case kPoint:
      break;
    case kSegment:
      r = half.z();
      break;
    case kBox:
      r = half.norm();
      break;
    case kCylinder:
      r = std::hypot(half.x(), half.z());
      break;
    case kFrustum:
      r = std::hypot(std::max(half.x(), half.y()), half.z());
      break;
    case kTriangle:
    case kPolytope:
      for (const auto& p : points) r = std::max(r, p.norm());
      break;
  }
  return r + margin;
}

void Bounds(const PlacedConvex& a, Vector3d* lo, Vector3d* hi) {
  for (int i = 0; i < 3; ++i) {
    const Vector3d e = Vector3d::Unit(i);
    (*hi)(i) = WorldSupport(a, e)(i) + a.shape->margin;
    (*lo)(i) = WorldSupport(a, -e)(i) - a.shape->margin;
  }
}

Distance ConvexDistance(const PlacedConvex& a, const PlacedConvex& b, double tolerance) {
  return internal::GjkDistance(
      a.X.translation(), a.shape->margin, [&](const Vector3d& d) { return WorldSupport(a, d); },
      b.X.translation(), b.shape->margin, [&](const Vector3d& d) { return WorldSupport(b, d); },
      tolerance);
}

Convex ConvexOf(const Shape& s) {
  switch (s.kind) {
    case ShapeKind::kBox:
      return Convex::Box(s.size);
    case ShapeKind::kCylinder:
      return Convex::Cylinder(s.size.x(), s.size.z());
    case ShapeKind::kSphere:
      return Convex::Sphere(s.size.x());
    case ShapeKind::kCapsule:
      return Convex::Capsule(s.size.x(), s.size.z());
    case ShapeKind::kCone:
      return Convex::Frustum(s.size.x(), s.size.y(), s.size.z());
    case ShapeKind::kTube:
      break;
  }
  throw std::invalid_argument("ConvexOf: a " + std::string(ToString(s.kind)) + " is not convex");
}

}  // namespace graspx::geometry
