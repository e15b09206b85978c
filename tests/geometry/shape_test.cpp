// Shape normals and the tube's collider, checked against closed forms and
// brute force over points of the exact surface.
#include "graspx/geometry/shape.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "graspx/geometry/collider.h"

namespace graspx::geometry {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

Isometry3d SomePose() {
  Isometry3d X = Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.7, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X.translation() = Vector3d(0.1, -0.2, 0.3);
  return X;
}

struct NormalCase {
  const char* name;
  Shape shape;     // in its own frame (X_FS = identity); placed by SomePose below
  Vector3d p_S;    // a surface point, in S
  Vector3d sep_S;  // direction towards the touching body, in S (may be zero)
  Vector3d n_S;    // expected outward normal, in S
};

TEST(ShapeTest, OutwardNormalsOfFacesEdgesAndRims) {
  const double r2 = std::sqrt(0.5);
  const std::vector<NormalCase> cases = {
      {"box face", Box(0.2, 0.1, 0.06), {0.1, 0.01, 0.0}, {}, {1, 0, 0}},
      {"box edge, from the side", Box(0.2, 0.1, 0.06), {0.1, 0.0, 0.03}, {0.9, 0, 0.1}, {1, 0, 0}},
      {"box edge, from above", Box(0.2, 0.1, 0.06), {0.1, 0.0, 0.03}, {0.1, 0, 0.9}, {0, 0, 1}},
      {"cylinder side", Cylinder(0.04, 0.1), {0.04 * r2, 0.04 * r2, 0.01}, {}, {r2, r2, 0}},
      {"cylinder top", Cylinder(0.04, 0.1), {0.01, 0.0, 0.05}, {}, {0, 0, 1}},
      {"sphere", Sphere(0.03), {0.0, 0.0, -0.03}, {}, {0, 0, -1}},
      {"capsule cap", Capsule(0.01, 0.05), {0.0, 0.01, 0.025}, {}, {0, 1, 0}},
      {"cone side",
       Cone(0.03, 0.01, 0.04),
       {0.02, 0.0, 0.0},
       {},
       Vector3d(0.04, 0, 0.02).normalized()},
      {"tube outer wall", Tube(0.04, 0.034, 0.075), {0.0, -0.04, 0.0}, {}, {0, -1, 0}},
      {"tube inner wall", Tube(0.04, 0.034, 0.075), {0.034, 0.0, 0.01}, {}, {-1, 0, 0}},
      {"tube rim", Tube(0.04, 0.034, 0.075), {0.037, 0.0, 0.0375}, {}, {0, 0, 1}},
      {"tube rim edge, from outside",
       Tube(0.04, 0.034, 0.075),
       {0.04, 0.0, 0.0375},
       {1, 0, 0.2},
       {1, 0, 0}},
      {"tube rim edge, from inside",
       Tube(0.04, 0.034, 0.075),
       {0.0, 0.034, 0.0375},
       {0, -1, 0.2},
       {0, -1, 0}},
  };
  const Isometry3d X_FS = SomePose();
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const Shape placed = Placed(c.shape, X_FS);
    Vector3d n_F;
    ASSERT_TRUE(OutwardNormal(placed, X_FS * c.p_S, X_FS.linear() * c.sep_S, &n_F));
    EXPECT_LT((n_F - X_FS.linear() * c.n_S).norm(), 1e-9);
  }
  Vector3d n;
  EXPECT_FALSE(OutwardNormal(Sphere(0.03), Vector3d::Zero(), Vector3d::Zero(), &n));
}

/// Distance from p to the solid tube (0 inside the wall), in S.
double PointTubeDistance(const Vector3d& p, double r_out, double r_in, double h) {
  const double rho = std::hypot(p.x(), p.y());
  const double dr = std::max({0.0, rho - r_out, r_in - rho});
  const double dz = std::max(0.0, std::abs(p.z()) - h);
  return std::hypot(dr, dz);
}

TEST(ShapeTest, TubeColliderMatchesTheExactSolidWithinItsSagitta) {
  const double r_out = 0.04, r_in = 0.034, h = 0.0375;
  const Shape tube = Tube(r_out, r_in, 2 * h);
  const Collider collider(tube);
  EXPECT_EQ(collider.convex(), nullptr);
  EXPECT_NEAR(collider.bounding_radius(), std::hypot(r_out, h), 1e-15);
  // Facets lie inside the exact surface by at most the sagitta.
  const double sagitta = r_out * (1 - std::cos(std::numbers::pi / kTubeSegments));
  const Convex ball = Convex::Sphere(0.002);
  const Isometry3d X_CS = SomePose();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.06, 0.06);
  int inside_bore = 0, outside = 0;
  for (int k = 0; k < 400; ++k) {
    const Vector3d c_S(u(rng), u(rng), u(rng));
    const double exact = PointTubeDistance(c_S, r_out, r_in, h) - 0.002;
    if (exact <= 0.0005) continue;  // touching or inside the wall: not this test's case
    const bool in_bore = std::hypot(c_S.x(), c_S.y()) < r_in;
    ++(in_bore ? inside_bore : outside);
    Isometry3d X_CA = Isometry3d::Identity();
    X_CA.translation() = X_CS * c_S;
    const Distance d = collider.Query(PlacedConvex{&ball, X_CA}, X_CS);
    ASSERT_FALSE(d.intersecting);
    EXPECT_LE(d.lower_bound, d.distance + 1e-12);
    EXPECT_NEAR(d.distance, exact, sagitta + 1e-9);
    // Outer facets lie inside the exact wall, inner facets inside the bore:
    // the gap is never smaller than the true one from outside, never larger
    // from the bore.
    if (!in_bore) {
      EXPECT_GE(d.distance, exact - 1e-9);
    } else {
      EXPECT_LE(d.distance, exact + 1e-9);
    }
    // The witness point lies within the sagitta of the exact surface, in C.
    const Vector3d w_S = X_CS.inverse() * d.p_b;
    EXPECT_LT(PointTubeDistance(w_S, r_out, r_in, h), sagitta + 1e-9);
  }
  EXPECT_GT(inside_bore, 10);  // the cavity is empty: a ball inside it is not in contact
  EXPECT_GT(outside, 100);
}

}  // namespace
}  // namespace graspx::geometry
