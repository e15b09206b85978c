// Object frame rule, mass properties of objects, open-mesh fallback, and the
// FCL collision parts.
#include "graspx/objects/object.h"

#include <cmath>
#include <thread>

#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include "../test_util.h"
#include "graspx/objects/collision.h"

namespace graspx::objects {
namespace {

using namespace graspx::geometry;  // NOLINT: shapes and meshes

using Eigen::Isometry3d;
using Eigen::Vector3d;

Isometry3d At(double x, double y, double z) { return Isometry3d(Eigen::Translation3d(x, y, z)); }

TEST(ObjectTest, PrimitivesAreRecentredOntoTheTable) {
  Object::Spec spec;
  spec.name = "stack";
  spec.density = 500;
  // Given in F: a box and a sphere, off-centre and below z = 0.
  const Object o = Object::FromPrimitives(
      {Box(0.1, 0.2, 0.3, At(1.0, 2.0, -0.5)), Sphere(0.05, At(1.0, 2.0, -0.3))}, spec);
  EXPECT_TRUE(o.X_FileO().translation().isApprox(Vector3d(1.0, 2.0, -0.65)));
  EXPECT_NEAR(o.bbox_min().z(), 0.0, 1e-15);
  EXPECT_NEAR(o.bbox_max().z(), 0.4, 1e-12);  // box -0.65..-0.35, sphere to -0.25
  EXPECT_NEAR(o.bbox_min().x() + o.bbox_max().x(), 0.0, 1e-12);
  EXPECT_NEAR(o.bbox_min().y() + o.bbox_max().y(), 0.0, 1e-12);
  EXPECT_TRUE(o.primitives()[0].X_FS.translation().isApprox(Vector3d(0, 0, 0.15)));
  const double vol = 0.1 * 0.2 * 0.3 + 4.0 / 3.0 * M_PI * 0.05 * 0.05 * 0.05;
  EXPECT_NEAR(o.mass_properties().volume, vol, 1e-12);
  EXPECT_NEAR(o.mass(), 500 * vol, 1e-9);
  EXPECT_FALSE(o.is_mesh());
  EXPECT_TRUE(o.watertight());
  EXPECT_THROW(o.mesh(), std::logic_error);
  EXPECT_EQ(o.surface().triangles.size(), 12u + Triangulate(Sphere(0.05), 48).triangles.size());
  // max_radius: exact, and >= every surface vertex distance from the COM.
  double brute = 0;
  for (const Vector3d& v : o.surface().vertices) {
    brute = std::max(brute, (v - o.mass_properties().p_OScm).norm());
  }
  EXPECT_GE(o.max_radius(), brute - 1e-12);
  EXPECT_LE(o.max_radius(), brute + 1e-3);
}

TEST(ObjectTest, MassOverridesDensity) {
  Object::Spec spec;
  spec.name = "ball";
  spec.mass = 0.2;
  const Object o = Object::FromPrimitives({Sphere(0.036)}, spec);
  EXPECT_NEAR(o.mass(), 0.2, 1e-12);
  EXPECT_NEAR(o.density(), 0.2 / (4.0 / 3.0 * M_PI * std::pow(0.036, 3)), 1e-9);
  EXPECT_NEAR(o.mass_properties().I_SScm_O(0, 0), 0.4 * 0.2 * 0.036 * 0.036, 1e-12);
  EXPECT_NEAR(o.max_radius(), 0.036, 1e-15);
  EXPECT_TRUE(o.mass_properties().p_OScm.isApprox(Vector3d(0, 0, 0.036)));
}

TEST(ObjectTest, BadSpecsThrow) {
  Object::Spec spec;
  spec.name = "x";
  EXPECT_THROW(Object::FromPrimitives({}, spec), std::invalid_argument);
  EXPECT_THROW(Object::FromPrimitives({Box(0.1, 0, 0.1)}, spec), std::invalid_argument);
  spec.density = -1;
  EXPECT_THROW(Object::FromPrimitives({Box(0.1, 0.1, 0.1)}, spec), std::invalid_argument);
  spec.density = 1000;
  EXPECT_THROW(Object::FromMesh(TriangleMesh{}, spec), std::invalid_argument);
  TriangleMesh nan = Triangulate(Box(1, 1, 1));
  nan.vertices[0].x() = NAN;
  EXPECT_THROW(Object::FromMesh(nan, spec), std::invalid_argument);
}

TEST(ObjectTest, ClosedMeshUsesDivergenceTheoremAndIsRecentred) {
  Object::Spec spec;
  spec.name = "cyl";
  spec.density = 800;
  const Shape cyl = Cylinder(0.03, 0.1, At(0.2, -0.1, 0.4));
  const TriangleMesh mesh = Triangulate(cyl, 64);
  const Object o = Object::FromMesh(mesh, spec);
  EXPECT_TRUE(o.is_mesh());
  EXPECT_TRUE(o.watertight());
  EXPECT_TRUE(o.warnings().empty());
  EXPECT_TRUE(o.X_FileO().translation().isApprox(Vector3d(0.2, -0.1, 0.35), 1e-12));
  EXPECT_NEAR(o.bbox_min().z(), 0, 1e-15);
  const MassProperties ref = MeshMassProperties(Transformed(mesh, o.X_FileO().inverse()), 800);
  EXPECT_NEAR(o.mass(), ref.mass, 1e-12);
  EXPECT_TRUE(o.mass_properties().p_OScm.isApprox(Vector3d(0, 0, 0.05), 1e-9));
  EXPECT_NEAR(o.mass_properties().volume, Volume(cyl), 0.01 * Volume(cyl));
  EXPECT_NEAR(o.max_radius(), std::hypot(0.03, 0.05), 1e-9);
  EXPECT_EQ(o.surface().triangles.size(), mesh.triangles.size());
}

TEST(ObjectTest, InsideOutMeshIsFlipped) {
  Object::Spec spec;
  spec.name = "inv";
  TriangleMesh m = Triangulate(Box(0.1, 0.1, 0.1));
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  const Object o = Object::FromMesh(m, spec);
  EXPECT_NEAR(o.mass_properties().volume, 1e-3, 1e-12);
  ASSERT_EQ(o.warnings().size(), 1u);
}

TEST(ObjectTest, OpenMeshWarnsAndUsesTheConvexHull) {
  Object::Spec spec;
  spec.name = "open_box";
  TriangleMesh m = Triangulate(Box(0.1, 0.2, 0.3));
  m.triangles.pop_back();  // open
  const Object o = Object::FromMesh(m, spec);
  EXPECT_FALSE(o.watertight());
  ASSERT_FALSE(o.warnings().empty());
  EXPECT_NE(o.warnings().back().find("convex hull"), std::string::npos);
  // The hull of the 8 corners is the box itself.
  EXPECT_NEAR(o.mass_properties().volume, 0.006, 1e-12);
  EXPECT_TRUE(o.mass_properties().I_SScm_O.isApprox(
      PrimitiveMassProperties(Box(0.1, 0.2, 0.3), 1000).I_SScm_O, 1e-9));
  // A flat open mesh has no volume at all: refused.
  TriangleMesh flat;
  flat.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  flat.triangles = {{0, 1, 2}, {1, 3, 2}};
  EXPECT_THROW(Object::FromMesh(flat, spec), std::invalid_argument);
}

TEST(CollisionTest, PartsMatchPrimitivesAndCollideCorrectly) {
  Object::Spec spec;
  spec.name = "combo";
  const Object o = Object::FromPrimitives(
      {Box(0.1, 0.1, 0.1, At(0, 0, 0.05)), Cylinder(0.02, 0.1, At(0, 0, 0.15)),
       Cone(0.03, 0.01, 0.04, At(0, 0, 0.22)), Capsule(0.01, 0.02, At(0.08, 0, 0.02)),
       Sphere(0.02, At(-0.08, 0, 0.02))},
      spec);
  const auto& parts = o.collision_parts();
  ASSERT_EQ(parts.size(), 5u);
  EXPECT_EQ(&parts, &Object(o).collision_parts());  // shared cache across copies
  EXPECT_EQ(parts[0].geometry->getNodeType(), fcl::GEOM_BOX);
  EXPECT_EQ(parts[1].geometry->getNodeType(), fcl::GEOM_CYLINDER);
  EXPECT_EQ(parts[2].geometry->getNodeType(), fcl::GEOM_CONVEX);
  EXPECT_EQ(parts[3].geometry->getNodeType(), fcl::GEOM_CAPSULE);
  EXPECT_EQ(parts[4].geometry->getNodeType(), fcl::GEOM_SPHERE);
  // Distance from a probe sphere to the cone part matches the exact geometry:
  // probe centre on the axis above the cone's top (z = 0.24 + 0.03).
  auto probe = std::make_shared<fcl::Sphered>(0.005);
  auto distance = [&](const CollisionPart& part, const Vector3d& p_O) {
    fcl::CollisionObjectd a(part.geometry, part.X_OP);
    fcl::CollisionObjectd b(probe, Isometry3d(Eigen::Translation3d(p_O)));
    fcl::DistanceRequestd req;
    fcl::DistanceResultd res;
    fcl::distance(&a, &b, req, res);
    return res.min_distance;
  };
  const double top = o.primitives()[2].X_FS.translation().z() + 0.02;
  EXPECT_NEAR(distance(parts[2], Vector3d(0, 0, top + 0.03)), 0.03 - 0.005, 1e-6);
  // Positions in O after re-centring (x shifted by the bbox centre, -0.005).
  const Vector3d box_O = o.primitives()[0].X_FS.translation();
  const Vector3d sphere_O = o.primitives()[4].X_FS.translation();
  EXPECT_NEAR(box_O.x(), 0.005, 1e-12);
  EXPECT_NEAR(distance(parts[0], box_O + Vector3d(0.2, 0, 0)), 0.2 - 0.05 - 0.005, 1e-6);
  EXPECT_NEAR(distance(parts[4], sphere_O + Vector3d(0, 0, 0.08)), 0.08 - 0.02 - 0.005, 1e-6);
}

TEST(CollisionTest, MeshBvhIsSharedAcrossThreads) {
  Object::Spec spec;
  spec.name = "ball";
  const Object o = Object::FromMesh(Triangulate(Sphere(0.05), 96), spec);
  std::vector<const std::vector<CollisionPart>*> seen(4);
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i) threads.emplace_back([&, i] { seen[i] = &o.collision_parts(); });
  for (auto& t : threads) t.join();
  for (auto* s : seen) EXPECT_EQ(s, seen[0]);
  ASSERT_EQ(seen[0]->size(), 1u);
  EXPECT_EQ((*seen[0])[0].geometry->getObjectType(), fcl::OT_BVH);
  auto probe = std::make_shared<fcl::Sphered>(0.01);
  fcl::CollisionObjectd a((*seen[0])[0].geometry, Isometry3d::Identity());
  for (double x : {0.055, 0.065}) {  // ball centre at (0, 0, 0.05) in O
    fcl::CollisionObjectd b(probe, Isometry3d(Eigen::Translation3d(x, 0, 0.05)));
    fcl::CollisionRequestd req;
    fcl::CollisionResultd res;
    fcl::collide(&a, &b, req, res);
    EXPECT_EQ(res.isCollision(), x < 0.059);
  }
}

}  // namespace
}  // namespace graspx::objects
