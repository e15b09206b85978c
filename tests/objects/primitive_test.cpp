// Exact primitive geometry and mass properties against closed forms, an
// independent slice integration, and the triangulation's divergence sum.
#include "graspx/geometry/shape.h"

#include <cmath>
#include <functional>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "graspx/objects/mass_properties.h"

namespace graspx::objects {
namespace {

using namespace graspx::geometry;  // NOLINT: shapes and meshes

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

Isometry3d SomePose() {
  Isometry3d X = Isometry3d::Identity();
  X.linear() =
      (Eigen::AngleAxisd(0.7, Vector3d::UnitZ()) * Eigen::AngleAxisd(-0.4, Vector3d::UnitY()) *
       Eigen::AngleAxisd(1.1, Vector3d::UnitX()))
          .toRotationMatrix();
  X.translation() << 0.03, -0.02, 0.05;
  return X;
}

/// Independent slice integration of an axisymmetric solid of radius rho(z),
/// z in [z0, z1] (P frame), unit density: returns {volume, z_com, Izz, Ixx}
/// (inertias about the COM).
std::array<double, 4> SliceIntegrate(const std::function<double(double)>& rho, double z0, double z1,
                                     int n = 200000) {
  double v = 0, mz = 0, izz = 0, ixx0 = 0;
  const double dz = (z1 - z0) / n;
  for (int i = 0; i < n; ++i) {
    const double z = z0 + (i + 0.5) * dz;
    const double r = rho(z);
    const double a = kPi * r * r * dz;
    v += a;
    mz += a * z;
    izz += 0.5 * a * r * r;
    ixx0 += a * (r * r / 4.0 + z * z);
  }
  const double zc = mz / v;
  return {v, zc, izz, ixx0 - v * zc * zc};
}

TEST(PrimitiveTest, SphereVolumeExact) {
  for (double r : {0.001, 0.036, 0.5, 2.0}) {
    EXPECT_NEAR(Volume(Sphere(r)), 4.0 / 3.0 * kPi * r * r * r, 1e-9 * std::max(1.0, r * r * r));
    EXPECT_NEAR(Inertia(Sphere(r), 1.0)(0, 0), 0.4 * Volume(Sphere(r)) * r * r, 1e-12);
  }
}

TEST(PrimitiveTest, BoxInertiaClosedForm) {
  const double a = 0.06, b = 0.12, c = 0.19, rho = 730;
  const Matrix3d I = Inertia(Box(a, b, c), rho);
  const double m = rho * a * b * c;
  EXPECT_NEAR(Volume(Box(a, b, c)), a * b * c, 1e-15);
  EXPECT_NEAR(I(0, 0), m * (b * b + c * c) / 12, 1e-12);
  EXPECT_NEAR(I(1, 1), m * (a * a + c * c) / 12, 1e-12);
  EXPECT_NEAR(I(2, 2), m * (a * a + b * b) / 12, 1e-12);
  EXPECT_NEAR(I(0, 1), 0.0, 1e-15);
  // Rotated: I_O = R I_P R^T; eigenvalues and trace are invariant.
  const Isometry3d X = SomePose();
  const Matrix3d IR = Inertia(Box(a, b, c, X), rho);
  EXPECT_TRUE(IR.isApprox(X.linear() * I * X.linear().transpose(), 1e-12));
  EXPECT_NEAR(IR.trace(), I.trace(), 1e-12);
  EXPECT_TRUE(CenterOfMass(Box(a, b, c, X)).isApprox(X.translation()));
}

TEST(PrimitiveTest, CylinderInertiaClosedForm) {
  const double r = 0.0325, h = 0.15, rho = 1000;
  const double m = rho * kPi * r * r * h;
  const Matrix3d I = Inertia(Cylinder(r, h), rho);
  EXPECT_NEAR(Volume(Cylinder(r, h)), kPi * r * r * h, 1e-15);
  EXPECT_NEAR(I(2, 2), m * r * r / 2, 1e-12);
  EXPECT_NEAR(I(0, 0), m * (3 * r * r + h * h) / 12, 1e-12);
  EXPECT_NEAR(I(1, 1), I(0, 0), 1e-15);
}

TEST(PrimitiveTest, ConeMatchesSliceIntegration) {
  for (auto [rb, rt, h] :
       {std::array<double, 3>{0.0325, 0.0125, 0.045}, std::array<double, 3>{0.02, 0.0, 0.05},
        std::array<double, 3>{0.0, 0.03, 0.04}, std::array<double, 3>{0.01, 0.03, 0.02}}) {
    const Shape p = Cone(rb, rt, h);
    const auto ref =
        SliceIntegrate([&](double z) { return rb + (rt - rb) * (z + h / 2) / h; }, -h / 2, h / 2);
    EXPECT_NEAR(Volume(p), ref[0], 1e-9 * ref[0]);
    EXPECT_NEAR(CenterOfMass(p).z(), ref[1], 1e-8);
    const Matrix3d I = Inertia(p, 1.0);
    EXPECT_NEAR(I(2, 2), ref[2], 1e-8 * ref[2]);
    EXPECT_NEAR(I(0, 0), ref[3], 1e-8 * ref[3]);
    // The cylinder is the special case rb == rt.
  }
  const Shape cyl_as_cone = Cone(0.02, 0.02, 0.1);
  EXPECT_NEAR(Volume(cyl_as_cone), Volume(Cylinder(0.02, 0.1)), 1e-15);
  EXPECT_TRUE(Inertia(cyl_as_cone, 1).isApprox(Inertia(Cylinder(0.02, 0.1), 1), 1e-12));
}

TEST(PrimitiveTest, CapsuleMatchesSliceIntegration) {
  const double r = 0.02, L = 0.07;
  const auto ref = SliceIntegrate(
      [&](double z) {
        const double d = std::max(0.0, std::abs(z) - L / 2);
        return std::sqrt(std::max(0.0, r * r - d * d));
      },
      -L / 2 - r, L / 2 + r, 400000);
  const Shape p = Capsule(r, L);
  EXPECT_NEAR(Volume(p), ref[0], 1e-7 * ref[0]);
  EXPECT_NEAR(CenterOfMass(p).norm(), 0.0, 1e-15);
  const Matrix3d I = Inertia(p, 1.0);
  EXPECT_NEAR(I(2, 2), ref[2], 1e-6 * ref[2]);
  EXPECT_NEAR(I(0, 0), ref[3], 1e-6 * ref[3]);
}

TEST(PrimitiveTest, TriangulationIsClosedAndConvergesToExactMassProperties) {
  const Isometry3d X = SomePose();
  const std::vector<Shape> prims = {Box(0.1, 0.05, 0.02, X),    Cylinder(0.03, 0.1, X),
                                    Sphere(0.036, X),           Cone(0.0325, 0.0125, 0.045, X),
                                    Cone(0.03, 0.0, 0.06, X),   Capsule(0.02, 0.07, X),
                                    Tube(0.04, 0.034, 0.075, X)};
  for (const Shape& p : prims) {
    SCOPED_TRACE(std::string(ToString(p.kind)));
    const MassProperties exact = PrimitiveMassProperties(p, 1000.0);
    double previous_error = INFINITY;
    for (int n : {12, 48, 192, 768}) {
      const TriangleMesh m = Triangulate(p, n);
      ASSERT_TRUE(IsWatertight(m));
      const MassProperties tri = MeshMassProperties(m, 1000.0);
      const double err = std::abs(tri.volume - exact.volume) / exact.volume;
      EXPECT_LE(err, previous_error + 1e-15);
      previous_error = err;
      if (n == 768) {
        EXPECT_LT(err, 1e-4);
        EXPECT_LT((tri.p_OScm - exact.p_OScm).norm(), 1e-5);
        EXPECT_LT((tri.I_SScm_O - exact.I_SScm_O).norm(), 1e-3 * exact.I_SScm_O.norm());
      }
    }
    if (p.kind == ShapeKind::kBox) {
      EXPECT_LT(previous_error, 1e-12);  // exact polyhedron
    }
  }
}

TEST(PrimitiveTest, SupportAndMaxDistanceAreExact) {
  const Isometry3d X = SomePose();
  const std::vector<Shape> prims = {Box(0.1, 0.05, 0.02, X),    Cylinder(0.03, 0.1, X),
                                    Sphere(0.036, X),           Cone(0.0325, 0.0125, 0.045, X),
                                    Cone(0.0, 0.02, 0.03, X),   Capsule(0.02, 0.07, X),
                                    Tube(0.04, 0.034, 0.075, X)};
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 0.05);
  for (const Shape& p : prims) {
    SCOPED_TRACE(std::string(ToString(p.kind)));
    const TriangleMesh fine = Triangulate(p, 720);
    for (int k = 0; k < 20; ++k) {
      const Vector3d q(g(rng), g(rng), g(rng));
      double brute = 0;
      for (const Vector3d& v : fine.vertices) brute = std::max(brute, (v - q).norm());
      const double exact = MaxDistanceFrom(p, q);
      EXPECT_GE(exact, brute - 1e-12);  // vertices lie on the surface
      EXPECT_LE(exact, brute + 2e-5);   // and the fine mesh gets close
      const Vector3d d(g(rng), g(rng), g(rng));
      double best = -INFINITY;
      for (const Vector3d& v : fine.vertices) best = std::max(best, v.dot(d));
      const Vector3d s = Support(p, d);
      EXPECT_GE(s.dot(d), best - 1e-12);
      EXPECT_LE(s.dot(d), best + 2e-5 * d.norm());
    }
    Vector3d lo, hi, mlo, mhi;
    ShapeBounds(p, &lo, &hi);
    BoundingBox(fine, &mlo, &mhi);
    EXPECT_TRUE((lo.array() <= mlo.array() + 1e-12).all());
    EXPECT_TRUE((hi.array() >= mhi.array() - 1e-12).all());
    EXPECT_LT((lo - mlo).norm() + (hi - mhi).norm(), 1e-4);
  }
}

TEST(PrimitiveTest, ValidationRejectsBadSizes) {
  EXPECT_THROW(ValidateShape(Box(0.1, -0.1, 0.1)), std::invalid_argument);
  EXPECT_THROW(ValidateShape(Sphere(0.0)), std::invalid_argument);
  EXPECT_THROW(ValidateShape(Cylinder(0.1, NAN)), std::invalid_argument);
  EXPECT_THROW(ValidateShape(Cone(0.0, 0.0, 0.1)), std::invalid_argument);
  EXPECT_THROW(ValidateShape(Cone(-0.1, 0.1, 0.1)), std::invalid_argument);
  EXPECT_THROW(ValidateShape(Capsule(0.1, -0.1)), std::invalid_argument);
  EXPECT_NO_THROW(ValidateShape(Capsule(0.1, 0.0)));
  EXPECT_NO_THROW(ValidateShape(Cone(0.1, 0.0, 0.1)));
  EXPECT_THROW(ValidateShape(Tube(0.04, 0.04, 0.1)), std::invalid_argument);
  EXPECT_THROW(ValidateShape(Tube(0.04, 0.0, 0.1)), std::invalid_argument);
  EXPECT_THROW(ValidateShape(Tube(0.04, 0.03, 0.0)), std::invalid_argument);
  EXPECT_NO_THROW(ValidateShape(Tube(0.04, 0.034, 0.075)));
  Shape scaled = Box(0.1, 0.1, 0.1);
  scaled.X_FS.linear() *= 2.0;
  EXPECT_THROW(ValidateShape(scaled), std::invalid_argument);
  EXPECT_EQ(ShapeKindFromString("cone"), ShapeKind::kCone);
  EXPECT_EQ(ShapeKindFromString("tube"), ShapeKind::kTube);
  EXPECT_THROW(ShapeKindFromString("torus"), std::invalid_argument);
}

TEST(MassPropertiesTest, CombineUsesParallelAxisTheorem) {
  // Two equal spheres side by side: closed form of the pair.
  const double r = 0.01, d = 0.05, rho = 1000;
  const auto a =
      PrimitiveMassProperties(Sphere(r, Isometry3d(Eigen::Translation3d(-d / 2, 0, 0))), rho);
  const auto b =
      PrimitiveMassProperties(Sphere(r, Isometry3d(Eigen::Translation3d(d / 2, 0, 0))), rho);
  const auto c = Combine({a, b});
  const double m = a.mass;
  EXPECT_NEAR(c.mass, 2 * m, 1e-15);
  EXPECT_NEAR(c.p_OScm.norm(), 0, 1e-15);
  EXPECT_NEAR(c.I_SScm_O(0, 0), 2 * 0.4 * m * r * r, 1e-15);
  EXPECT_NEAR(c.I_SScm_O(1, 1), 2 * (0.4 * m * r * r + m * d * d / 4), 1e-15);
  // A box split in two halves gives the whole box.
  const auto whole = PrimitiveMassProperties(Box(0.2, 0.1, 0.05), rho);
  const auto h1 = PrimitiveMassProperties(
      Box(0.1, 0.1, 0.05, Isometry3d(Eigen::Translation3d(-0.05, 0, 0))), rho);
  const auto h2 = PrimitiveMassProperties(
      Box(0.1, 0.1, 0.05, Isometry3d(Eigen::Translation3d(0.05, 0, 0))), rho);
  EXPECT_TRUE(Combine({h1, h2}).I_SScm_O.isApprox(whole.I_SScm_O, 1e-12));
}

}  // namespace
}  // namespace graspx::objects
