// The only translation unit of graspx::objects including FCL.
#include "graspx/objects/collision.h"

#include <mutex>
#include <stdexcept>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>

#include "collision_cache.h"
#include "graspx/objects/object.h"

namespace graspx::objects {

using geometry::TriangleMesh;
namespace internal {

struct CollisionCache {
  std::once_flag once;
  std::vector<CollisionPart> parts;
};

std::shared_ptr<CollisionCache> NewCollisionCache() { return std::make_shared<CollisionCache>(); }

}  // namespace internal

namespace {

std::shared_ptr<fcl::CollisionGeometry<double>> MakeBvh(const TriangleMesh& mesh) {
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Triangle> tris;
  tris.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) tris.emplace_back(t[0], t[1], t[2]);
  model->beginModel(static_cast<int>(tris.size()), static_cast<int>(mesh.vertices.size()));
  model->addSubModel(mesh.vertices, tris);
  model->endModel();
  model->computeLocalAABB();
  return model;
}

std::shared_ptr<fcl::CollisionGeometry<double>> MakeConvex(const TriangleMesh& mesh) {
  auto vertices = std::make_shared<std::vector<fcl::Vector3d>>(mesh.vertices);
  auto faces = std::make_shared<std::vector<int>>();
  faces->reserve(4 * mesh.triangles.size());
  for (const auto& t : mesh.triangles) faces->insert(faces->end(), {3, t[0], t[1], t[2]});
  auto convex =
      std::make_shared<fcl::Convexd>(vertices, static_cast<int>(mesh.triangles.size()), faces);
  convex->computeLocalAABB();
  return convex;
}

}  // namespace

std::vector<CollisionPart> MakeCollisionParts(const Object& object) {
  std::vector<CollisionPart> parts;
  if (object.is_mesh()) {
    parts.push_back({MakeBvh(object.mesh()), Eigen::Isometry3d::Identity()});
    return parts;
  }
  for (const geometry::Shape& p : object.primitives()) {
    const Eigen::Vector3d& s = p.size;
    std::shared_ptr<fcl::CollisionGeometry<double>> g;
    Eigen::Isometry3d X_OP = p.X_FS;
    switch (p.kind) {
      case geometry::ShapeKind::kBox:
        g = std::make_shared<fcl::Boxd>(s.x(), s.y(), s.z());
        break;
      case geometry::ShapeKind::kCylinder:
        g = std::make_shared<fcl::Cylinderd>(s.x(), s.z());
        break;
      case geometry::ShapeKind::kSphere:
        g = std::make_shared<fcl::Sphered>(s.x());
        break;
      case geometry::ShapeKind::kCapsule:
        g = std::make_shared<fcl::Capsuled>(s.x(), s.z());
        break;
      case geometry::ShapeKind::kCone: {
        geometry::Shape local = p;
        local.X_FS = Eigen::Isometry3d::Identity();
        g = MakeConvex(geometry::Triangulate(local, 48));
        break;
      }
      case geometry::ShapeKind::kTube: {  // not convex: a BVH of its surface
        geometry::Shape local = p;
        local.X_FS = Eigen::Isometry3d::Identity();
        g = MakeBvh(geometry::Triangulate(local, 96));
        break;
      }
    }
    g->computeLocalAABB();
    parts.push_back({g, X_OP});
  }
  return parts;
}

namespace {

bool PartsCollide(const std::vector<CollisionPart>& a, const Eigen::Isometry3d& X_WA,
                  const std::vector<CollisionPart>& b, const Eigen::Isometry3d& X_WB) {
  for (const CollisionPart& pa : a) {
    const fcl::CollisionObjectd oa(pa.geometry, X_WA * pa.X_OP);
    for (const CollisionPart& pb : b) {
      const fcl::CollisionObjectd ob(pb.geometry, X_WB * pb.X_OP);
      fcl::CollisionRequestd request;  // boolean: the first contact answers
      fcl::CollisionResultd result;
      if (fcl::collide(&oa, &ob, request, result) > 0) return true;
    }
  }
  return false;
}

}  // namespace

bool ObjectsIntersect(const Object& a, const Eigen::Isometry3d& X_WA, const Object& b,
                      const Eigen::Isometry3d& X_WB) {
  return PartsCollide(a.collision_parts(), X_WA, b.collision_parts(), X_WB);
}

bool ObjectIntersectsBox(const Object& a, const Eigen::Isometry3d& X_WA,
                         const Eigen::Vector3d& size_B, const Eigen::Isometry3d& X_WB) {
  if (!(size_B.minCoeff() > 0) || !size_B.allFinite()) {
    throw std::invalid_argument("ObjectIntersectsBox: box size must be positive and finite");
  }
  auto box = std::make_shared<fcl::Boxd>(size_B.x(), size_B.y(), size_B.z());
  box->computeLocalAABB();
  return PartsCollide(a.collision_parts(), X_WA, {{box, Eigen::Isometry3d::Identity()}}, X_WB);
}

const std::vector<CollisionPart>& Object::collision_parts() const {
  if (!collision_) throw std::logic_error("Object::collision_parts: default-constructed Object");
  std::call_once(collision_->once, [this] { collision_->parts = MakeCollisionParts(*this); });
  return collision_->parts;
}

}  // namespace graspx::objects
