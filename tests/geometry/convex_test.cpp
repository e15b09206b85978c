// Certified convex distances (GJK) and mesh distances (AABB tree), checked
// against closed forms and brute-force references.
#include "graspx/geometry/convex.h"
#include "graspx/geometry/mesh_tree.h"
#include "graspx/geometry/shape.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "closed_forms.h"

namespace graspx::geometry {
using Eigen::Isometry3d;
using Eigen::Vector3d;
namespace {

using test::PointBoxDistance;
using test::PointCylinderDistance;

Isometry3d RandomPose(std::mt19937& rng, double radius) {
  std::uniform_real_distribution<double> u(-1, 1);
  Isometry3d X = Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(3 * u(rng), Vector3d(u(rng), u(rng), u(rng)).normalized())
                   .toRotationMatrix();
  X.translation() = radius * Vector3d(u(rng), u(rng), u(rng));
  return X;
}

TEST(ConvexDistance, SphereBoxMatchesClosedForm) {
  std::mt19937 rng(1);
  const Convex box = Convex::Box(Vector3d(0.07, 0.14, 0.2));
  const Convex ball = Convex::Sphere(0.01);
  for (int i = 0; i < 2000; ++i) {
    const Isometry3d X = RandomPose(rng, 0.2);
    const double exact = PointBoxDistance(X.translation(), 0.5 * Vector3d(0.07, 0.14, 0.2)) - 0.01;
    if (exact <= 1e-6) continue;
    const Distance d = ConvexDistance({&ball, X}, {&box, Isometry3d::Identity()});
    EXPECT_NEAR(d.distance, exact, 1e-9);
    EXPECT_LE(d.lower_bound, exact + 1e-12);
    EXPECT_NEAR((d.p_a - d.p_b).norm(), d.distance, 1e-9);
  }
}

TEST(ConvexDistance, CapsuleCylinderMatchesBruteForce) {
  // FCL's GJK over-estimates this pair by millimetres; ours must not.
  std::mt19937 rng(2);
  const Convex can = Convex::Cylinder(0.035, 0.2);
  const Convex finger = Convex::Capsule(0.0105, 0.04);
  int checked = 0;
  for (int i = 0; i < 1500; ++i) {
    Isometry3d X = RandomPose(rng, 0.1);
    const Vector3d a = X * Vector3d(0, 0, -0.02), b = X * Vector3d(0, 0, 0.02);
    double brute = 1e9;
    for (int k = 0; k <= 4000; ++k) {
      brute = std::min(brute, PointCylinderDistance(a + (b - a) * (k / 4000.0), 0.035, 0.1));
    }
    brute -= 0.0105;
    if (brute < 1e-4) continue;
    ++checked;
    const Distance d = ConvexDistance({&finger, X}, {&can, Isometry3d::Identity()});
    // Sampling over-estimates the true distance by at most ~(0.04/4000)^2/r.
    EXPECT_LE(d.lower_bound, brute + 1e-9);
    EXPECT_NEAR(d.distance, brute, 2e-6);
    EXPECT_LE(d.distance - d.lower_bound, 1e-8);
  }
  EXPECT_GT(checked, 500);
}

TEST(ConvexDistance, LowerBoundHoldsForEveryPairOfShapes) {
  // For every pair, the certified lower bound is at most the distance of any
  // two sampled surface points, and the witnesses realise the upper bound.
  std::mt19937 rng(3);
  const std::vector<Convex> shapes = {Convex::Box(Vector3d(0.05, 0.03, 0.08)),
                                      Convex::Cylinder(0.03, 0.1),
                                      Convex::Sphere(0.02),
                                      Convex::Capsule(0.012, 0.05),
                                      Convex::Frustum(0.04, 0.015, 0.06),
                                      Convex::Triangle({0, 0, 0}, {0.05, 0, 0}, {0, 0.04, 0.01})};
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    for (std::size_t j = 0; j < shapes.size(); ++j) {
      for (int t = 0; t < 100; ++t) {
        const Isometry3d Xa = RandomPose(rng, 0.15), Xb = RandomPose(rng, 0.15);
        const Distance d = ConvexDistance({&shapes[i], Xa}, {&shapes[j], Xb});
        if (d.intersecting) continue;
        EXPECT_LE(d.lower_bound, d.distance + 1e-15);
        EXPECT_LE(d.distance - d.lower_bound, 1e-8) << i << " " << j;
        // Sample support points in random directions (points of the surfaces).
        double sampled = 1e9;
        for (int k = 0; k < 400; ++k) {
          const Vector3d da = Vector3d(u(rng), u(rng), u(rng)).normalized();
          const Vector3d db = Vector3d(u(rng), u(rng), u(rng)).normalized();
          const Vector3d pa =
              Xa * (shapes[i].CoreSupport(Xa.linear().transpose() * da)) + shapes[i].margin * da;
          const Vector3d pb =
              Xb * (shapes[j].CoreSupport(Xb.linear().transpose() * db)) + shapes[j].margin * db;
          sampled = std::min(sampled, (pa - pb).norm());
        }
        EXPECT_LE(d.lower_bound, sampled + 1e-12);
      }
    }
  }
}

TEST(ConvexDistance, OverlappingShapesIntersect) {
  const Convex box = Convex::Box(Vector3d(0.1, 0.1, 0.1));
  const Convex ball = Convex::Sphere(0.02);
  Isometry3d X = Isometry3d::Identity();
  X.translation() = Vector3d(0.06, 0, 0);  // 1 cm deep into the box
  const Distance d = ConvexDistance({&ball, X}, {&box, Isometry3d::Identity()});
  EXPECT_TRUE(d.intersecting);
  EXPECT_LE(d.lower_bound, 0.0);
}

TEST(MeshTree, MatchesBruteForceOverTriangles) {
  // A bumpy closed-ish surface: a triangulated height field.
  std::vector<Vector3d> v;
  std::vector<Eigen::Vector3i> t;
  const int n = 24;
  for (int i = 0; i <= n; ++i) {
    for (int j = 0; j <= n; ++j) {
      const double x = 0.2 * i / n - 0.1, y = 0.2 * j / n - 0.1;
      v.emplace_back(x, y, 0.01 * std::sin(40 * x) * std::cos(30 * y));
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const int a = i * (n + 1) + j;
      t.emplace_back(a, a + n + 1, a + 1);
      t.emplace_back(a + 1, a + n + 1, a + n + 2);
    }
  }
  const MeshTree tree(v, t);
  std::vector<Convex> tris;
  for (const auto& f : t) tris.push_back(Convex::Triangle(v[f(0)], v[f(1)], v[f(2)]));
  std::mt19937 rng(4);
  // Every core the tree's certified skips bound (segment, box, cylinder,
  // point, frustum) and one they do not (a vertex set).
  const Convex shapes[] = {Convex::Capsule(0.01, 0.04),
                           Convex::Box(Vector3d(0.05, 0.02, 0.01)),
                           Convex::Cylinder(0.03, 0.02),
                           Convex::Sphere(0.012),
                           Convex::Frustum(0.02, 0.005, 0.03),
                           Convex::Polytope({Vector3d(0, 0, 0), Vector3d(0.03, 0, 0),
                                             Vector3d(0, 0.02, 0), Vector3d(0, 0, 0.04)})};
  for (const Convex& shape : shapes) {
    for (int k = 0; k < 40; ++k) {
      Isometry3d X = RandomPose(rng, 0.08);
      X.translation().z() = 0.03 + 0.03 * std::abs(X.translation().z());
      double brute = 1e9;
      std::vector<int> within;  // triangles within 5 mm, by brute force
      for (std::size_t i = 0; i < tris.size(); ++i) {
        const Distance d = ConvexDistance({&shape, X}, {&tris[i], Isometry3d::Identity()});
        brute = std::min(brute, d.distance);
        if (d.intersecting || d.lower_bound <= 0.005) within.push_back(static_cast<int>(i));
      }
      const Distance d = tree.Query({&shape, X});
      EXPECT_NEAR(d.distance, brute, 1e-12) << shape.kind;
      EXPECT_LE(d.lower_bound, brute + 1e-12) << shape.kind;
      EXPECT_GE(d.triangle, 0);
      const Distance slack = tree.Query({&shape, X}, 1e300, 0.25);
      EXPECT_LE(slack.lower_bound, brute + 1e-12) << shape.kind;
      // The slack bound's ratio holds apart; touching, any bound <= 0 is right.
      if (brute > 0) {
        EXPECT_GE(slack.lower_bound, 0.75 * brute - 1e-9) << shape.kind;
      }
      EXPECT_EQ(tree.TrianglesWithin({&shape, X}, 0.005), within) << shape.kind;
    }
  }
}

TEST(MeshTree, MatchesBruteForceNearACurvedSurface) {
  // Shapes 0.02-5 mm outside a triangulated sphere, where the early-exit
  // GJKs decide most: the exact query and the triangles within a distance
  // against every triangle, the slack query's ratio.
  const TriangleMesh sphere = Triangulate(Sphere(0.05), 64);
  const MeshTree tree(sphere.vertices, sphere.triangles);
  std::vector<Convex> tris;
  for (const auto& f : sphere.triangles) {
    tris.push_back(
        Convex::Triangle(sphere.vertices[f(0)], sphere.vertices[f(1)], sphere.vertices[f(2)]));
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Convex shapes[] = {Convex::Capsule(0.01, 0.04), Convex::Box(Vector3d(0.05, 0.02, 0.01)),
                           Convex::Sphere(0.012), Convex::Cylinder(0.02, 0.03)};
  for (const Convex& shape : shapes) {
    for (const double gap : {2e-5, 1e-4, 5e-4, 2e-3, 5e-3}) {
      for (int k = 0; k < 6; ++k) {
        Isometry3d X = RandomPose(rng, 0.0);
        const Vector3d u = Vector3d(unit(rng), unit(rng), unit(rng)).normalized();
        // The shape's lowest point along u lies gap beyond the sphere's tangent plane.
        const Vector3d low =
            X.linear() * shape.CoreSupport(-(X.linear().transpose() * u)) - shape.margin * u;
        X.translation() = (0.05 + gap - u.dot(low)) * u;
        double brute = 1e9;
        std::vector<Distance> to_tri;
        for (const Convex& tri : tris) {
          to_tri.push_back(ConvexDistance({&shape, X}, {&tri, Isometry3d::Identity()}));
          brute = std::min(brute, to_tri.back().distance);
        }
        // The triangles within thresholds about the gap, where the GJKs'
        // early stops decide both ways: those of the brute-force lower bounds.
        for (const double within : {0.5 * gap, gap, 1.5 * gap, 3 * gap}) {
          std::vector<int> expected;
          for (std::size_t i = 0; i < to_tri.size(); ++i) {
            if (to_tri[i].intersecting || to_tri[i].lower_bound <= within)
              expected.push_back(static_cast<int>(i));
          }
          EXPECT_EQ(tree.TrianglesWithin({&shape, X}, within), expected)
              << shape.kind << " gap " << gap << " within " << within;
        }
        const Distance d = tree.Query({&shape, X});
        EXPECT_NEAR(d.distance, brute, 1e-12) << shape.kind << " gap " << gap;
        EXPECT_LE(d.lower_bound, brute + 1e-12) << shape.kind << " gap " << gap;
        EXPECT_GE(d.lower_bound, brute - 1e-9) << shape.kind << " gap " << gap;
        const Distance slack = tree.Query({&shape, X}, 1e300, 0.25);
        EXPECT_LE(slack.lower_bound, brute + 1e-12) << shape.kind << " gap " << gap;
        EXPECT_GE(slack.lower_bound, 0.75 * brute - 1e-9) << shape.kind << " gap " << gap;
        EXPECT_GE(slack.distance, brute - 1e-12) << shape.kind << " gap " << gap;
      }
    }
  }
}

}  // namespace
}  // namespace graspx::geometry
