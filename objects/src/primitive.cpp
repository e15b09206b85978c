#include "graspx/objects/primitive.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace graspx::objects {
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

/// COM in P (z only is non-zero for axisymmetric shapes).
Vector3d ComInP(const Primitive& p) {
  if (p.kind == PrimitiveKind::kCone) {
    const double h = p.size.z();
    const auto f = Frustum(p.size.x(), p.size.y(), h);
    return Vector3d(0, 0, f.i1 / f.i0 - h / 2.0);
  }
  return Vector3d::Zero();
}

/// Inertia about the COM, in P, for unit density.
Matrix3d UnitInertiaP(const Primitive& p) {
  const Vector3d& s = p.size;
  Matrix3d I = Matrix3d::Zero();
  switch (p.kind) {
    case PrimitiveKind::kBox: {
      const double m = s.prod();
      I.diagonal() << m / 12.0 * (s.y() * s.y() + s.z() * s.z()),
          m / 12.0 * (s.x() * s.x() + s.z() * s.z()), m / 12.0 * (s.x() * s.x() + s.y() * s.y());
      break;
    }
    case PrimitiveKind::kCylinder: {
      const double r = s.x(), h = s.z();
      const double m = kPi * r * r * h;
      const double ixx = m * (3.0 * r * r + h * h) / 12.0;
      I.diagonal() << ixx, ixx, m * r * r / 2.0;
      break;
    }
    case PrimitiveKind::kSphere: {
      const double r = s.x();
      const double m = 4.0 / 3.0 * kPi * r * r * r;
      I.diagonal().setConstant(0.4 * m * r * r);
      break;
    }
    case PrimitiveKind::kCone: {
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
    case PrimitiveKind::kCapsule: {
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

std::string_view ToString(PrimitiveKind kind) {
  switch (kind) {
    case PrimitiveKind::kBox:
      return "box";
    case PrimitiveKind::kCylinder:
      return "cylinder";
    case PrimitiveKind::kSphere:
      return "sphere";
    case PrimitiveKind::kCone:
      return "cone";
    case PrimitiveKind::kCapsule:
      return "capsule";
  }
  return "unknown";
}

PrimitiveKind PrimitiveKindFromString(const std::string& name) {
  for (PrimitiveKind k : {PrimitiveKind::kBox, PrimitiveKind::kCylinder, PrimitiveKind::kSphere,
                          PrimitiveKind::kCone, PrimitiveKind::kCapsule}) {
    if (ToString(k) == name) return k;
  }
  throw std::invalid_argument("unknown primitive type '" + name +
                              "' (expected box, cylinder, sphere, cone or capsule)");
}

Primitive Box(double sx, double sy, double sz, const Isometry3d& X_OP) {
  return {PrimitiveKind::kBox, Vector3d(sx, sy, sz), X_OP};
}
Primitive Cylinder(double radius, double length, const Isometry3d& X_OP) {
  return {PrimitiveKind::kCylinder, Vector3d(radius, radius, length), X_OP};
}
Primitive Sphere(double radius, const Isometry3d& X_OP) {
  return {PrimitiveKind::kSphere, Vector3d(radius, radius, radius), X_OP};
}
Primitive Cone(double bottom_radius, double top_radius, double height, const Isometry3d& X_OP) {
  return {PrimitiveKind::kCone, Vector3d(bottom_radius, top_radius, height), X_OP};
}
Primitive Capsule(double radius, double length, const Isometry3d& X_OP) {
  return {PrimitiveKind::kCapsule, Vector3d(radius, radius, length), X_OP};
}

void ValidatePrimitive(const Primitive& p, const std::string& what) {
  const std::string kind(ToString(p.kind));
  if (!Finite(p.size)) throw std::invalid_argument(what + ": " + kind + " size is not finite");
  const Matrix3d R = p.X_OP.linear();
  if (!p.X_OP.matrix().allFinite() || (R * R.transpose() - Matrix3d::Identity()).norm() > 1e-6 ||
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
    case PrimitiveKind::kBox:
      positive(s.x(), "size x");
      positive(s.y(), "size y");
      positive(s.z(), "size z");
      break;
    case PrimitiveKind::kCylinder:
    case PrimitiveKind::kSphere:
      positive(s.x(), "radius");
      if (s.y() != s.x() || (p.kind == PrimitiveKind::kSphere && s.z() != s.x())) {
        throw std::invalid_argument(what + ": " + kind + " radii must be equal");
      }
      if (p.kind == PrimitiveKind::kCylinder) positive(s.z(), "length");
      break;
    case PrimitiveKind::kCone:
      if (s.x() < 0 || s.y() < 0 || (s.x() == 0 && s.y() == 0)) {
        throw std::invalid_argument(what + ": cone radii must be >= 0 and not both 0");
      }
      positive(s.z(), "height");
      break;
    case PrimitiveKind::kCapsule:
      positive(s.x(), "radius");
      if (s.y() != s.x()) throw std::invalid_argument(what + ": capsule radii must be equal");
      if (!(s.z() >= 0)) throw std::invalid_argument(what + ": capsule length must be >= 0");
      break;
  }
}

double Volume(const Primitive& p) {
  const Vector3d& s = p.size;
  switch (p.kind) {
    case PrimitiveKind::kBox:
      return s.prod();
    case PrimitiveKind::kCylinder:
      return kPi * s.x() * s.x() * s.z();
    case PrimitiveKind::kSphere:
      return 4.0 / 3.0 * kPi * std::pow(s.x(), 3);
    case PrimitiveKind::kCone:
      return kPi * s.z() / 3.0 * (s.x() * s.x() + s.x() * s.y() + s.y() * s.y());
    case PrimitiveKind::kCapsule:
      return kPi * s.x() * s.x() * s.z() + 4.0 / 3.0 * kPi * std::pow(s.x(), 3);
  }
  return 0.0;
}

Vector3d CenterOfMass(const Primitive& p) { return p.X_OP * ComInP(p); }

Matrix3d Inertia(const Primitive& p, double density) {
  const Matrix3d R = p.X_OP.linear();
  return density * R * UnitInertiaP(p) * R.transpose();
}

Vector3d Support(const Primitive& p, const Vector3d& dir_O) {
  const Matrix3d R = p.X_OP.linear();
  const Vector3d d = R.transpose() * dir_O;  // direction in P
  const Vector3d& s = p.size;
  Vector3d q = Vector3d::Zero();
  auto rim_point = [&](double z, double r) {
    const double n = std::hypot(d.x(), d.y());
    return n > 0 ? Vector3d(r * d.x() / n, r * d.y() / n, z) : Vector3d(r, 0, z);
  };
  switch (p.kind) {
    case PrimitiveKind::kBox:
      for (int i = 0; i < 3; ++i) q[i] = (d[i] >= 0 ? 0.5 : -0.5) * s[i];
      break;
    case PrimitiveKind::kSphere: {
      const double n = d.norm();
      q = n > 0 ? Vector3d(s.x() * d / n) : Vector3d(s.x(), 0, 0);
      break;
    }
    case PrimitiveKind::kCylinder:
    case PrimitiveKind::kCone: {
      const double r_bot = s.x();
      const double r_top = p.kind == PrimitiveKind::kCone ? s.y() : s.x();
      const Vector3d a = rim_point(-s.z() / 2.0, r_bot);
      const Vector3d b = rim_point(s.z() / 2.0, r_top);
      q = a.dot(d) >= b.dot(d) ? a : b;
      break;
    }
    case PrimitiveKind::kCapsule: {
      const double n = d.norm();
      const Vector3d c(0, 0, d.z() >= 0 ? s.z() / 2.0 : -s.z() / 2.0);
      q = c + (n > 0 ? Vector3d(s.x() * d / n) : Vector3d(s.x(), 0, 0));
      break;
    }
  }
  return p.X_OP * q;
}

double MaxDistanceFrom(const Primitive& p, const Vector3d& p_O) {
  const Vector3d q = p.X_OP.inverse() * p_O;  // the point in P
  const Vector3d& s = p.size;
  switch (p.kind) {
    case PrimitiveKind::kBox: {
      Vector3d far;
      for (int i = 0; i < 3; ++i) far[i] = std::abs(q[i]) + 0.5 * s[i];
      return far.norm();
    }
    case PrimitiveKind::kSphere:
      return q.norm() + s.x();
    case PrimitiveKind::kCylinder:
    case PrimitiveKind::kCone: {
      // The farthest point of a convex body is an extreme point: on a rim.
      const double rho = std::hypot(q.x(), q.y());
      const double r_bot = s.x();
      const double r_top = p.kind == PrimitiveKind::kCone ? s.y() : s.x();
      const double d_bot = std::hypot(rho + r_bot, q.z() + s.z() / 2.0);
      const double d_top = std::hypot(rho + r_top, q.z() - s.z() / 2.0);
      return std::max(d_bot, d_top);
    }
    case PrimitiveKind::kCapsule: {
      const double d1 = (q - Vector3d(0, 0, s.z() / 2.0)).norm();
      const double d2 = (q + Vector3d(0, 0, s.z() / 2.0)).norm();
      return std::max(d1, d2) + s.x();
    }
  }
  return 0.0;
}

void PrimitiveBounds(const Primitive& p, Vector3d* min_O, Vector3d* max_O) {
  for (int i = 0; i < 3; ++i) {
    const Vector3d e = Vector3d::Unit(i);
    (*max_O)[i] = Support(p, e)[i];
    (*min_O)[i] = Support(p, -e)[i];
  }
}

namespace {

/// Surface of revolution about P's z through the given profile rings (from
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

}  // namespace

TriangleMesh Triangulate(const Primitive& p, int segments) {
  segments = std::max(segments, 3);
  const Vector3d& s = p.size;
  TriangleMesh m;
  switch (p.kind) {
    case PrimitiveKind::kBox: {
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
    case PrimitiveKind::kCylinder:
      m = Revolve({{-s.z() / 2.0, s.x()}, {s.z() / 2.0, s.x()}}, segments);
      break;
    case PrimitiveKind::kCone:
      m = Revolve({{-s.z() / 2.0, s.x()}, {s.z() / 2.0, s.y()}}, segments);
      break;
    case PrimitiveKind::kSphere:
    case PrimitiveKind::kCapsule: {
      const double r = s.x();
      const double half = p.kind == PrimitiveKind::kCapsule ? s.z() / 2.0 : 0.0;
      const int bands = std::max(2, segments / 2);
      std::vector<Rim> rings;
      for (int j = 0; j <= bands; ++j) {
        const double lat = -kPi / 2.0 + kPi * j / bands;
        const double z = r * std::sin(lat);
        const double rr = (j == 0 || j == bands) ? 0.0 : r * std::cos(lat);
        // Capsule: split at the equator into two rings half apart.
        if (p.kind == PrimitiveKind::kCapsule && 2 * j == bands && half > 0) {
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
  for (auto& v : m.vertices) v = p.X_OP * v;
  return m;
}

}  // namespace graspx::objects
