#include "graspx/geometry/shape.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace graspx::geometry {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kPi = std::numbers::pi;

bool Finite(const Vector3d& v) { return v.allFinite(); }

/// Frustum polynomial integrals with rho(z) = a + b z, z in [0, h] from the
/// bottom face: returns {∫rho^2, ∫rho^2 z, ∫rho^2 z^2, ∫rho^4}.
struct FrustumIntegrals {
  double i0, i1, i2, i4;
};
FrustumIntegrals Frustum(double bottom, double top, double h) {
  const double a = bottom;
  const double b = (top - bottom) / h;
  FrustumIntegrals r;
  r.i0 = a * a * h + a * b * h * h + b * b * h * h * h / 3.0;
  r.i1 = a * a * h * h / 2.0 + 2.0 * a * b * h * h * h / 3.0 + b * b * std::pow(h, 4) / 4.0;
  r.i2 = a * a * h * h * h / 3.0 + a * b * std::pow(h, 4) / 2.0 + b * b * std::pow(h, 5) / 5.0;
  r.i4 = h / 5.0 *
         (std::pow(bottom, 4) + std::pow(bottom, 3) * top + bottom * bottom * top * top +
          bottom * std::pow(top, 3) + std::pow(top, 4));
  return r;
}

/// COM in S (z only is non-zero for axisymmetric shapes).
Vector3d ComInP(const Shape& p) {
  if (p.kind == ShapeKind::kCone) {
    const double h = p.size.z();
    const auto f = Frustum(p.size.x(), p.size.y(), h);
    return Vector3d(0, 0, f.i1 / f.i0 - h / 2.0);
  }
  return Vector3d::Zero();
}

/// Inertia about the COM, in S, for unit density.
Matrix3d UnitInertiaP(const Shape& p) {
  const Vector3d& s = p.size;
  Matrix3d I = Matrix3d::Zero();
  switch (p.kind) {
    case ShapeKind::kBox: {
      const double m = s.prod();
      I.diagonal() << m / 12.0 * (s.y() * s.y() + s.z() * s.z()),
          m / 12.0 * (s.x() * s.x() + s.z() * s.z()), m / 12.0 * (s.x() * s.x() + s.y() * s.y());
      break;
    }
    case ShapeKind::kCylinder: {
      const double r = s.x(), h = s.z();
      const double m = kPi * r * r * h;
      const double ixx = m * (3.0 * r * r + h * h) / 12.0;
      I.diagonal() << ixx, ixx, m * r * r / 2.0;
      break;
    }
    case ShapeKind::kSphere: {
      const double r = s.x();
      const double m = 4.0 / 3.0 * kPi * r * r * r;
      I.diagonal().setConstant(0.4 * m * r * r);
      break;
    }
    case ShapeKind::kTube: {
      const double ro2 = s.x() * s.x(), ri2 = s.y() * s.y(), h = s.z();
      const double m = kPi * (ro2 - ri2) * h;
      const double ixx = m * (3.0 * (ro2 + ri2) + h * h) / 12.0;
      I.diagonal() << ixx, ixx, m * (ro2 + ri2) / 2.0;
      break;
    }
    case ShapeKind::kCone: {
      const double h = s.z();
      const auto f = Frustum(s.x(), s.y(), h);
      const double m = kPi * f.i0;
      const double zc = f.i1 / f.i0;  // from the bottom face
      const double izz = kPi * f.i4 / 2.0;
      const double ixx_base = kPi * (f.i4 / 4.0 + f.i2);
      const double ixx = ixx_base - m * zc * zc;
      I.diagonal() << ixx, ixx, izz;
      break;
    }
    case ShapeKind::kCapsule: {
      const double r = s.x(), L = s.z();
      const double mc = kPi * r * r * L;
      const double mh = 2.0 / 3.0 * kPi * r * r * r;  // one hemisphere
      const double izz = mc * r * r / 2.0 + 2.0 * (0.4 * mh * r * r);
      const double dz = L / 2.0 + 3.0 * r / 8.0;
      const double ixx =
          mc * (L * L / 12.0 + r * r / 4.0) + 2.0 * mh * (83.0 / 320.0 * r * r + dz * dz);
      I.diagonal() << ixx, ixx, izz;
      break;
    }
  }
  return I;
}

/// Rim circle (centre z, radius) of an axisymmetric convex primitive; the
/// surface's extreme points lie on these (capsule handled apart).
struct Rim {
  double z, r;
};

}  // namespace

std::string_view ToString(ShapeKind kind) {
  switch (kind) {
    case ShapeKind::kBox:
      return "box";
    case ShapeKind::kCylinder:
      return "cylinder";
    case ShapeKind::kSphere:
      return "sphere";
    case ShapeKind::kCone:
      return "cone";
    case ShapeKind::kCapsule:
      return "capsule";
    case ShapeKind::kTube:
      return "tube";
  }
  return "unknown";
}

const std::vector<ShapeKind>& AllShapeKinds() {
  static const std::vector<ShapeKind> all = {ShapeKind::kBox,     ShapeKind::kCylinder,
                                             ShapeKind::kSphere,  ShapeKind::kCone,
                                             ShapeKind::kCapsule, ShapeKind::kTube};
  return all;
}

bool IsConvex(ShapeKind kind) { return kind != ShapeKind::kTube; }

ShapeKind ShapeKindFromString(const std::string& name) {
  for (ShapeKind k : AllShapeKinds()) {
    if (ToString(k) == name) return k;
  }
  throw std::invalid_argument("unknown shape type '" + name +
                              "' (expected box, cylinder, sphere, cone, capsule or tube)");
}

Shape Box(double sx, double sy, double sz, const Isometry3d& X_FS) {
  return {ShapeKind::kBox, Vector3d(sx, sy, sz), X_FS};
}
Shape Cylinder(double radius, double length, const Isometry3d& X_FS) {
  return {ShapeKind::kCylinder, Vector3d(radius, radius, length), X_FS};
}
Shape Sphere(double radius, const Isometry3d& X_FS) {
  return {ShapeKind::kSphere, Vector3d(radius, radius, radius), X_FS};
}
Shape Cone(double bottom_radius, double top_radius, double height, const Isometry3d& X_FS) {
  return {ShapeKind::kCone, Vector3d(bottom_radius, top_radius, height), X_FS};
}
Shape Capsule(double radius, double length, const Isometry3d& X_FS) {
  return {ShapeKind::kCapsule, Vector3d(radius, radius, length), X_FS};
}
Shape Tube(double outer_radius, double inner_radius, double length, const Isometry3d& X_FS) {
  return {ShapeKind::kTube, Vector3d(outer_radius, inner_radius, length), X_FS};
}

void ValidateShape(const Shape& p, const std::string& what) {
  const std::string kind(ToString(p.kind));
  if (!Finite(p.size)) throw std::invalid_argument(what + ": " + kind + " size is not finite");
  const Matrix3d R = p.X_FS.linear();
  if (!p.X_FS.matrix().allFinite() || (R * R.transpose() - Matrix3d::Identity()).norm() > 1e-6 ||
      R.determinant() < 0) {
    throw std::invalid_argument(what + ": pose is not a finite rigid transform");
  }
  const Vector3d& s = p.size;
  auto positive = [&](double v, const char* field) {
    if (!(v > 0)) {
      throw std::invalid_argument(what + ": " + kind + " " + field + " must be > 0 (got " +
                                  std::to_string(v) + ")");
    }
  };
  switch (p.kind) {
    case ShapeKind::kBox:
      positive(s.x(), "size x");
      positive(s.y(), "size y");
      positive(s.z(), "size z");
      break;
    case ShapeKind::kCylinder:
    case ShapeKind::kSphere:
      positive(s.x(), "radius");
      if (s.y() != s.x() || (p.kind == ShapeKind::kSphere && s.z() != s.x())) {
        throw std::invalid_argument(what + ": " + kind + " radii must be equal");
      }
      if (p.kind == ShapeKind::kCylinder) positive(s.z(), "length");
      break;
    case ShapeKind::kCone:
      if (s.x() < 0 || s.y() < 0 || (s.x() == 0 && s.y() == 0)) {
        throw std::invalid_argument(what + ": cone radii must be >= 0 and not both 0");
      }
      positive(s.z(), "height");
      break;
    case ShapeKind::kCapsule:
      positive(s.x(), "radius");
      if (s.y() != s.x()) throw std::invalid_argument(what + ": capsule radii must be equal");
      if (!(s.z() >= 0)) throw std::invalid_argument(what + ": capsule length must be >= 0");
      break;
    case ShapeKind::kTube:
      positive(s.x(), "outer radius");
      positive(s.y(), "inner radius");
      positive(s.z(), "length");
      if (!(s.y() < s.x())) {
        throw std::invalid_argument(what + ": tube inner radius must be below its outer radius");
      }
      break;
  }
}

double Volume(const Shape& p) {
  const Vector3d& s = p.size;
  switch (p.kind) {
    case ShapeKind::kBox:
      return s.prod();
    case ShapeKind::kCylinder:
      return kPi * s.x() * s.x() * s.z();
    case ShapeKind::kSphere:
      return 4.0 / 3.0 * kPi * std::pow(s.x(), 3);
    case ShapeKind::kCone:
      return kPi * s.z() / 3.0 * (s.x() * s.x() + s.x() * s.y() + s.y() * s.y());
    case ShapeKind::kCapsule:
      return kPi * s.x() * s.x() * s.z() + 4.0 / 3.0 * kPi * std::pow(s.x(), 3);
    case ShapeKind::kTube:
      return kPi * (s.x() * s.x() - s.y() * s.y()) * s.z();
  }
  return 0.0;
}

Vector3d CenterOfMass(const Shape& p) { return p.X_FS * ComInP(p); }

Matrix3d Inertia(const Shape& p, double density) {
  const Matrix3d R = p.X_FS.linear();
  return density * R * UnitInertiaP(p) * R.transpose();
}

Vector3d Support(const Shape& p, const Vector3d& dir_F) {
  const Matrix3d R = p.X_FS.linear();
  const Vector3d d = R.transpose() * dir_F;  // direction in S
  const Vector3d& s = p.size;
  Vector3d q = Vector3d::Zero();
  auto rim_point = [&](double z, double r) {
    const double n = std::hypot(d.x(), d.y());
    return n > 0 ? Vector3d(r * d.x() / n, r * d.y() / n, z) : Vector3d(r, 0, z);
  };
  switch (p.kind) {
    case ShapeKind::kBox:
      for (int i = 0; i < 3; ++i) q[i] = (d[i] >= 0 ? 0.5 : -0.5) * s[i];
      break;
    case ShapeKind::kSphere: {
      const double n = d.norm();
      q = n > 0 ? Vector3d(s.x() * d / n) : Vector3d(s.x(), 0, 0);
      break;
    }
    case ShapeKind::kCylinder:
    case ShapeKind::kTube:
    case ShapeKind::kCone: {
      const double r_bot = s.x();
      const double r_top = p.kind == ShapeKind::kCone ? s.y() : s.x();
      const Vector3d a = rim_point(-s.z() / 2.0, r_bot);
      const Vector3d b = rim_point(s.z() / 2.0, r_top);
      q = a.dot(d) >= b.dot(d) ? a : b;
      break;
    }
    case ShapeKind::kCapsule: {
      const double n = d.norm();
      const Vector3d c(0, 0, d.z() >= 0 ? s.z() / 2.0 : -s.z() / 2.0);
      q = c + (n > 0 ? Vector3d(s.x() * d / n) : Vector3d(s.x(), 0, 0));
      break;
    }
  }
  return p.X_FS * q;
}

double MaxDistanceFrom(const Shape& p, const Vector3d& p_F) {
  const Vector3d q = p.X_FS.inverse() * p_F;  // the point in S
  const Vector3d& s = p.size;
  switch (p.kind) {
    case ShapeKind::kBox: {
      Vector3d far;
      for (int i = 0; i < 3; ++i) far[i] = std::abs(q[i]) + 0.5 * s[i];
      return far.norm();
    }
    case ShapeKind::kSphere:
      return q.norm() + s.x();
    case ShapeKind::kCylinder:
    case ShapeKind::kTube:
    case ShapeKind::kCone: {
      // The farthest point of a convex body is an extreme point: on a rim.
      const double rho = std::hypot(q.x(), q.y());
      const double r_bot = s.x();
      const double r_top = p.kind == ShapeKind::kCone ? s.y() : s.x();
      const double d_bot = std::hypot(rho + r_bot, q.z() + s.z() / 2.0);
      const double d_top = std::hypot(rho + r_top, q.z() - s.z() / 2.0);
      return std::max(d_bot, d_top);
    }
    case ShapeKind::kCapsule: {
      const double d1 = (q - Vector3d(0, 0, s.z() / 2.0)).norm();
      const double d2 = (q + Vector3d(0, 0, s.z() / 2.0)).norm();
      return std::max(d1, d2) + s.x();
    }
  }
  return 0.0;
}

void ShapeBounds(const Shape& p, Vector3d* min_F, Vector3d* max_F) {
  for (int i = 0; i < 3; ++i) {
    const Vector3d e = Vector3d::Unit(i);
    (*max_F)[i] = Support(p, e)[i];
    (*min_F)[i] = Support(p, -e)[i];
  }
}

double BoundingRadius(const Shape& p) {
  const Vector3d& s = p.size;
  switch (p.kind) {
    case ShapeKind::kBox:
      return 0.5 * s.norm();
    case ShapeKind::kCylinder:
    case ShapeKind::kTube:
      return std::hypot(s.x(), 0.5 * s.z());
    case ShapeKind::kSphere:
      return s.x();
    case ShapeKind::kCone:
      return std::hypot(std::max(s.x(), s.y()), 0.5 * s.z());
    case ShapeKind::kCapsule:
      return s.x() + 0.5 * s.z();
  }
  return 0.0;
}

Shape Placed(const Shape& shape, const Isometry3d& X_GF) {
  Shape out = shape;
  out.X_FS = X_GF * shape.X_FS;
  return out;
}

namespace {

/// A face of a shape near a point: its distance from the point and its
/// outward normal, in S.
struct FaceCandidate {
  double gap;
  Vector3d n_S;
};

std::vector<FaceCandidate> FacesNear(const Shape& shape, const Vector3d& p) {
  std::vector<FaceCandidate> faces;
  const Vector3d& size = shape.size;
  const double rho = std::hypot(p.x(), p.y());
  const Vector3d radial = rho > 0 ? Vector3d(p.x() / rho, p.y() / rho, 0.0) : Vector3d::Zero();
  switch (shape.kind) {
    case ShapeKind::kBox: {
      const Vector3d half = 0.5 * size;
      for (int i = 0; i < 3; ++i) {
        Vector3d n = Vector3d::Zero();
        n(i) = p(i) >= 0 ? 1.0 : -1.0;
        faces.push_back({std::abs(half(i) - std::abs(p(i))), n});
      }
      break;
    }
    case ShapeKind::kSphere:
      if (p.norm() > 0) faces.push_back({0.0, p.normalized()});
      break;
    case ShapeKind::kCylinder: {
      const double h = 0.5 * size.z();
      faces.push_back({std::abs(h - std::abs(p.z())), Vector3d(0, 0, p.z() >= 0 ? 1.0 : -1.0)});
      if (rho > 0) faces.push_back({std::abs(size.x() - rho), radial});
      break;
    }
    case ShapeKind::kTube: {
      const double h = 0.5 * size.z();
      faces.push_back({std::abs(h - std::abs(p.z())), Vector3d(0, 0, p.z() >= 0 ? 1.0 : -1.0)});
      if (rho > 0) {
        faces.push_back({std::abs(size.x() - rho), radial});
        faces.push_back({std::abs(rho - size.y()), -radial});
      }
      break;
    }
    case ShapeKind::kCapsule: {
      const double h = 0.5 * size.z();
      const Vector3d d = p - Vector3d(0, 0, std::clamp(p.z(), -h, h));
      if (d.norm() > 0) faces.push_back({0.0, d.normalized()});
      break;
    }
    case ShapeKind::kCone: {
      const double r0 = size.x(), r1 = size.y(), h = size.z();
      const double t = std::clamp(p.z() / h + 0.5, 0.0, 1.0);
      const double slant = std::hypot(r1 - r0, h);
      faces.push_back({std::abs(p.z() + 0.5 * h), Vector3d(0, 0, -1)});
      faces.push_back({std::abs(p.z() - 0.5 * h), Vector3d(0, 0, 1)});
      if (rho > 0) {
        // Side normal: perpendicular to the slant (r1 - r0, h) in the (rho, z) plane.
        faces.push_back({std::abs(rho - (r0 + (r1 - r0) * t)) * h / slant,
                         (radial * h + Vector3d(0, 0, r0 - r1)).normalized()});
      }
      break;
    }
  }
  return faces;
}

}  // namespace

bool OutwardNormal(const Shape& shape, const Vector3d& p_F, const Vector3d& sep_F, Vector3d* n_F) {
  const Vector3d p = shape.X_FS.inverse() * p_F;
  const Vector3d sep = shape.X_FS.linear().transpose() * sep_F;
  const std::vector<FaceCandidate> faces = FacesNear(shape, p);
  if (faces.empty()) return false;
  double best_gap = std::numeric_limits<double>::infinity();
  for (const auto& f : faces) best_gap = std::min(best_gap, f.gap);
  // Tube distances run on its triangulation (collider.h), whose facets lie
  // up to a sagitta inside the exact surface.
  double tolerance = 1e-6 * shape.size.maxCoeff();
  if (shape.kind == ShapeKind::kTube) {
    tolerance += 2.0 * shape.size.x() * (1.0 - std::cos(kPi / kTubeSegments));
  }
  const FaceCandidate* best = nullptr;
  double best_dot = 0.0;
  for (const auto& f : faces) {
    if (f.gap > best_gap + tolerance) continue;  // the point is not on this face
    const double dot = f.n_S.dot(sep);
    if (best == nullptr || dot > best_dot) {
      best = &f;
      best_dot = dot;
    }
  }
  *n_F = shape.X_FS.linear() * best->n_S;
  return true;
}

namespace {

/// Surface of revolution about S's z through the given profile rings (from
/// bottom to top); a ring of radius 0 becomes a single pole vertex. The first
/// and last rings are closed by a cap (fan around a centre vertex) unless
/// they are poles.
TriangleMesh Revolve(const std::vector<Rim>& rings, int segments) {
  TriangleMesh m;
  std::vector<int> first(rings.size());
  std::vector<bool> pole(rings.size());
  for (std::size_t k = 0; k < rings.size(); ++k) {
    first[k] = static_cast<int>(m.vertices.size());
    pole[k] = rings[k].r == 0.0;
    if (pole[k]) {
      m.vertices.emplace_back(0, 0, rings[k].z);
    } else {
      for (int i = 0; i < segments; ++i) {
        const double a = 2.0 * kPi * i / segments;
        m.vertices.emplace_back(rings[k].r * std::cos(a), rings[k].r * std::sin(a), rings[k].z);
      }
    }
  }
  auto idx = [&](std::size_t k, int i) { return pole[k] ? first[k] : first[k] + (i % segments); };
  for (std::size_t k = 0; k + 1 < rings.size(); ++k) {
    for (int i = 0; i < segments; ++i) {
      const int a = idx(k, i), b = idx(k, i + 1), c = idx(k + 1, i + 1), d = idx(k + 1, i);
      // Outward: counter-clockwise seen from outside (increasing angle, up).
      if (!pole[k]) m.triangles.emplace_back(a, b, c);
      if (!pole[k + 1]) m.triangles.emplace_back(a, c, d);
    }
  }
  if (!pole.front()) {
    const int c = static_cast<int>(m.vertices.size());
    m.vertices.emplace_back(0, 0, rings.front().z);
    for (int i = 0; i < segments; ++i) m.triangles.emplace_back(c, idx(0, i + 1), idx(0, i));
  }
  if (!pole.back()) {
    const std::size_t k = rings.size() - 1;
    const int c = static_cast<int>(m.vertices.size());
    m.vertices.emplace_back(0, 0, rings.back().z);
    for (int i = 0; i < segments; ++i) m.triangles.emplace_back(c, idx(k, i), idx(k, i + 1));
  }
  return m;
}

/// A tube's closed surface: outer wall (outward), inner wall (facing the
/// axis), and the two annular rims.
TriangleMesh TubeMesh(double r_out, double r_in, double length, int segments) {
  TriangleMesh m;
  const double h = length / 2.0;
  // Rings: 0 outer bottom, 1 outer top, 2 inner bottom, 3 inner top.
  const double ring_r[4] = {r_out, r_out, r_in, r_in};
  const double ring_z[4] = {-h, h, -h, h};
  for (int k = 0; k < 4; ++k) {
    for (int i = 0; i < segments; ++i) {
      const double a = 2.0 * kPi * i / segments;
      m.vertices.emplace_back(ring_r[k] * std::cos(a), ring_r[k] * std::sin(a), ring_z[k]);
    }
  }
  auto v = [&](int k, int i) { return k * segments + (i % segments); };
  for (int i = 0; i < segments; ++i) {
    const int j = i + 1;
    m.triangles.emplace_back(v(0, i), v(0, j), v(1, j));  // outer wall, outward
    m.triangles.emplace_back(v(0, i), v(1, j), v(1, i));
    m.triangles.emplace_back(v(2, i), v(3, j), v(2, j));  // inner wall, towards the axis
    m.triangles.emplace_back(v(2, i), v(3, i), v(3, j));
    m.triangles.emplace_back(v(1, i), v(1, j), v(3, j));  // top rim, +z
    m.triangles.emplace_back(v(1, i), v(3, j), v(3, i));
    m.triangles.emplace_back(v(0, i), v(2, j), v(0, j));  // bottom rim, -z
    m.triangles.emplace_back(v(0, i), v(2, i), v(2, j));
  }
  return m;
}

}  // namespace

TriangleMesh Triangulate(const Shape& p, int segments) {
  segments = std::max(segments, 3);
  const Vector3d& s = p.size;
  TriangleMesh m;
  switch (p.kind) {
    case ShapeKind::kBox: {
      for (int i = 0; i < 8; ++i) {
        m.vertices.emplace_back((i & 1 ? 0.5 : -0.5) * s.x(), (i & 2 ? 0.5 : -0.5) * s.y(),
                                (i & 4 ? 0.5 : -0.5) * s.z());
      }
      // Faces as quads (outward, counter-clockwise), split into two triangles.
      const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                               {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
      for (const auto& q : quads) {
        m.triangles.emplace_back(q[0], q[1], q[2]);
        m.triangles.emplace_back(q[0], q[2], q[3]);
      }
      break;
    }
    case ShapeKind::kCylinder:
      m = Revolve({{-s.z() / 2.0, s.x()}, {s.z() / 2.0, s.x()}}, segments);
      break;
    case ShapeKind::kTube:
      m = TubeMesh(s.x(), s.y(), s.z(), segments);
      break;
    case ShapeKind::kCone:
      m = Revolve({{-s.z() / 2.0, s.x()}, {s.z() / 2.0, s.y()}}, segments);
      break;
    case ShapeKind::kSphere:
    case ShapeKind::kCapsule: {
      const double r = s.x();
      const double half = p.kind == ShapeKind::kCapsule ? s.z() / 2.0 : 0.0;
      const int bands = std::max(2, segments / 2);
      std::vector<Rim> rings;
      for (int j = 0; j <= bands; ++j) {
        const double lat = -kPi / 2.0 + kPi * j / bands;
        const double z = r * std::sin(lat);
        const double rr = (j == 0 || j == bands) ? 0.0 : r * std::cos(lat);
        // Capsule: split at the equator into two rings half apart.
        if (p.kind == ShapeKind::kCapsule && 2 * j == bands && half > 0) {
          rings.push_back({-half, rr});
          rings.push_back({half, rr});
        } else {
          rings.push_back({z + (2 * j < bands ? -half : 2 * j > bands ? half : 0.0), rr});
        }
      }
      m = Revolve(rings, segments);
      break;
    }
  }
  for (auto& v : m.vertices) v = p.X_FS * v;
  return m;
}

}  // namespace graspx::geometry
