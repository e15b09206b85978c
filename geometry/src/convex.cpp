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

bool ClosestOnSimplex(std::array<GjkVertex, 4>& s, int& n, std::array<double, 4>& lambda) {
  // Keeps the vertices `kept` (index, weight) as s[0..m), in their order.
  auto keep = [&](std::initializer_list<std::pair<int, double>> kept) {
    int m = 0;
    bool ascending = true;  // then s[m] = s[i] in place (i >= m) is safe
    int last = -1;
    for (const auto& kv : kept) {
      ascending = ascending && kv.first > last;
      last = kv.first;
    }
    if (ascending) {
      for (const auto& [i, l] : kept) {
        if (i != m) s[m] = s[i];
        lambda[m] = l;
        ++m;
      }
    } else {
      std::array<GjkVertex, 3> t;  // at most three are kept
      for (const auto& [i, l] : kept) {
        t[m] = s[i];
        lambda[m] = l;
        ++m;
      }
      for (int i = 0; i < m; ++i) s[i] = t[i];
    }
    n = m;
  };
  // Ericson, Real-Time Collision Detection, 5.1.5, with p = origin.
  auto triangle = [&](int ia, int ib, int ic, std::array<std::pair<int, double>, 3>* out,
                      int* count) {
    const Vector3d& a = s[ia].w;
    const Vector3d& b = s[ib].w;
    const Vector3d& c = s[ic].w;
    const Vector3d ab = b - a, ac = c - a, ap = -a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) {
      (*out)[0] = {ia, 1.0};
      *count = 1;
      return;
    }
    const Vector3d bp = -b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) {
      (*out)[0] = {ib, 1.0};
      *count = 1;
      return;
    }
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
      const double v = d1 / (d1 - d3);
      (*out)[0] = {ia, 1 - v};
      (*out)[1] = {ib, v};
      *count = 2;
      return;
    }
    const Vector3d cp = -c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) {
      (*out)[0] = {ic, 1.0};
      *count = 1;
      return;
    }
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
      const double w = d2 / (d2 - d6);
      (*out)[0] = {ia, 1 - w};
      (*out)[1] = {ic, w};
      *count = 2;
      return;
    }
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
      const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
      (*out)[0] = {ib, 1 - w};
      (*out)[1] = {ic, w};
      *count = 2;
      return;
    }
    const double denom = 1.0 / (va + vb + vc);
    const double v = vb * denom, w = vc * denom;
    (*out)[0] = {ia, 1 - v - w};
    (*out)[1] = {ib, v};
    (*out)[2] = {ic, w};
    *count = 3;
  };
  auto point_of = [&](const std::array<std::pair<int, double>, 3>& sel, int count) {
    Vector3d p = Vector3d::Zero();
    for (int i = 0; i < count; ++i) p += sel[i].second * s[sel[i].first].w;
    return p;
  };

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
      keep({{0, 1.0}});
    } else if (t >= 1) {
      keep({{1, 1.0}});
    } else {
      keep({{0, 1 - t}, {1, t}});
    }
    return true;
  }
  if (n == 3) {
    std::array<std::pair<int, double>, 3> sel;
    int count = 0;
    triangle(0, 1, 2, &sel, &count);
    if (count == 1)
      keep({sel[0]});
    else if (count == 2)
      keep({sel[0], sel[1]});
    else
      keep({sel[0], sel[1], sel[2]});
    return true;
  }
  // Tetrahedron: the origin is inside when it is on the inner side of every face.
  static constexpr int kFaces[4][4] = {{0, 1, 2, 3}, {0, 3, 1, 2}, {0, 2, 3, 1}, {1, 3, 2, 0}};
  bool inside = true;
  double best = kInf;
  std::array<std::pair<int, double>, 3> best_sel;
  int best_count = 0;
  for (const auto& f : kFaces) {
    const Vector3d& a = s[f[0]].w;
    const Vector3d nrm = (s[f[1]].w - a).cross(s[f[2]].w - a);
    const double side_origin = nrm.dot(-a);
    const double side_opposite = nrm.dot(s[f[3]].w - a);
    const bool outside =
        side_origin * side_opposite <= 0 && !(side_origin == 0 && side_opposite != 0);
    if (!outside) continue;
    inside = false;
    std::array<std::pair<int, double>, 3> sel;
    int count = 0;
    triangle(f[0], f[1], f[2], &sel, &count);
    const double d2 = point_of(sel, count).squaredNorm();
    if (d2 < best) {
      best = d2;
      best_sel = sel;
      best_count = count;
    }
  }
  if (inside) return false;
  if (best_count == 1)
    keep({best_sel[0]});
  else if (best_count == 2)
    keep({best_sel[0], best_sel[1]});
  else
    keep({best_sel[0], best_sel[1], best_sel[2]});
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
