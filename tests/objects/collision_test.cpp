// Boolean collision of placed objects (objects/collision.h): closed-form
// cases for primitives and boxes, a YCB mesh against probe spheres checked
// against a brute-force distance over every triangle, and mesh against mesh.
#include "graspx/objects/collision.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "../test_util.h"
#include "graspx/objects/library.h"
#include "graspx/objects/object.h"

namespace graspx::objects {
namespace {

using namespace graspx::geometry;  // NOLINT: shapes
using Eigen::Isometry3d;
using Eigen::Vector3d;

Isometry3d At(double x, double y, double z, double yaw = 0.0) {
  Isometry3d X = Isometry3d::Identity();
  X.translation() = Vector3d(x, y, z);
  X.linear() = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
  return X;
}

Object SphereObject(double r) {
  Object::Spec spec;
  spec.name = "ball";
  return Object::FromPrimitives({Sphere(r, At(0, 0, r))}, spec);
}

Object CubeObject(double side) {
  Object::Spec spec;
  spec.name = "cube";
  return Object::FromPrimitives({Box(side, side, side, At(0, 0, side / 2))}, spec);
}

// Closest distance from p to triangle abc (Ericson, Real-Time Collision
// Detection, 5.1.5).
double PointTriangleDistance(const Vector3d& p, const Vector3d& a, const Vector3d& b,
                             const Vector3d& c) {
  const Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.norm();
  const Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + ab * (d1 / (d1 - d3)))).norm();
  const Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + ac * (d2 / (d2 - d6)))).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).norm();
  }
  const double denom = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

TEST(ObjectsIntersect, SpheresTouchWhenCentresAreCloserThanTheRadii) {
  struct Case {
    double r1, r2, d;
    bool intersect;
  };
  const Case cases[] = {{0.03, 0.02, 0.049, true},  {0.03, 0.02, 0.051, false},
                        {0.01, 0.01, 0.0199, true}, {0.01, 0.01, 0.0201, false},
                        {0.05, 0.01, 0.0, true},    {0.05, 0.01, 0.2, false}};
  for (const Case& c : cases) {
    SCOPED_TRACE(testing::Message() << c.r1 << " " << c.r2 << " " << c.d);
    EXPECT_EQ(ObjectsIntersect(SphereObject(c.r1), At(0, 0, 0), SphereObject(c.r2),
                               At(c.d, 0, c.r1 - c.r2)),
              c.intersect);
  }
}

TEST(ObjectIntersectsBox, RotatedCubeAgainstAnObstacle) {
  // A 0.1 m cube turned by 45 degrees reaches x = 0.05 sqrt(2); the
  // obstacle's near face is at its centre minus 0.05.
  const Object cube = CubeObject(0.1);
  const double touch = 0.05 * std::sqrt(2.0) + 0.05;
  const Vector3d size(0.1, 0.1, 0.1);
  EXPECT_TRUE(ObjectIntersectsBox(cube, At(0, 0, 0, M_PI / 4), size, At(touch - 5e-4, 0, 0.05)));
  EXPECT_FALSE(ObjectIntersectsBox(cube, At(0, 0, 0, M_PI / 4), size, At(touch + 5e-4, 0, 0.05)));
  EXPECT_FALSE(ObjectIntersectsBox(cube, At(0, 0, 0), size, At(0.1005, 0, 0.05)));
  EXPECT_TRUE(ObjectIntersectsBox(cube, At(0, 0, 0), size, At(0.0995, 0, 0.05)));
  EXPECT_THROW(ObjectIntersectsBox(cube, At(0, 0, 0), Vector3d(0.1, 0, 0.1), At(0, 0, 0)),
               std::invalid_argument);
}

TEST(ObjectsIntersect, YcbMeshAgainstProbeSpheresMatchesBruteForce) {
  const Object orange =
      LoadObject((test::YcbDir() / "orange/017_orange_google_16k_textured.obj").string());
  const auto& mesh = orange.mesh();
  const double r = 0.01;
  const Object probe = SphereObject(r);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  const Vector3d lo = orange.bbox_min() - Vector3d::Constant(0.02);
  const Vector3d hi = orange.bbox_max() + Vector3d::Constant(0.02);
  int hits = 0, misses = 0;
  for (int i = 0; i < 150; ++i) {
    const Vector3d p = lo + (hi - lo).cwiseProduct(Vector3d(u(rng), u(rng), u(rng)));
    double surface = std::numeric_limits<double>::infinity();
    for (const auto& t : mesh.triangles) {
      surface = std::min(surface, PointTriangleDistance(p, mesh.vertices[t[0]], mesh.vertices[t[1]],
                                                        mesh.vertices[t[2]]));
    }
    if (std::abs(surface - r) < 1e-5) continue;  // too close to call
    const bool expected = surface < r;           // the mesh part is a surface
    EXPECT_EQ(ObjectsIntersect(orange, Isometry3d::Identity(), probe, At(p.x(), p.y(), p.z() - r)),
              expected)
        << "probe at " << p.transpose() << ", surface distance " << surface;
    (expected ? hits : misses)++;
  }
  EXPECT_GT(hits, 10);
  EXPECT_GT(misses, 10);
}

TEST(ObjectsIntersect, MeshAgainstMesh) {
  const Object orange =
      LoadObject((test::YcbDir() / "orange/017_orange_google_16k_textured.obj").string());
  const Object mug = LoadObject((test::YcbDir() / "mug/025_mug_google_16k_textured.obj").string());
  const double width = orange.bbox_max().x() - orange.bbox_min().x();
  EXPECT_TRUE(ObjectsIntersect(orange, At(0, 0, 0), orange, At(0.3 * width, 0, 0)));
  EXPECT_TRUE(ObjectsIntersect(orange, At(0, 0, 0), orange, At(0.95 * width, 0, 0.01)));
  EXPECT_FALSE(ObjectsIntersect(orange, At(0, 0, 0), orange, At(1.05 * width, 0, 0)));
  // The mug beside the orange, then pushed into it.
  const double reach = orange.bbox_max().x() - mug.bbox_min().x();
  EXPECT_FALSE(ObjectsIntersect(orange, At(0, 0, 0), mug, At(reach + 0.002, 0, 0)));
  EXPECT_TRUE(ObjectsIntersect(orange, At(0, 0, 0), mug, At(reach - 0.02, 0, 0)));
}

}  // namespace
}  // namespace graspx::objects
