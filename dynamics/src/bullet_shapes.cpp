// Bullet shapes of objects and hand links.
#include "bullet_shapes.h"

#include <algorithm>
#include <cmath>

#include <BulletCollision/CollisionShapes/btShapeHull.h>

#include "graspx/dynamics/decomposition.h"

namespace graspx::dynamics {

btTransform Bt(const Eigen::Isometry3d& X) {
  btMatrix3x3 R;
  const Eigen::Matrix3d& M = X.linear();
  R.setValue(M(0, 0), M(0, 1), M(0, 2), M(1, 0), M(1, 1), M(1, 2), M(2, 0), M(2, 1), M(2, 2));
  return btTransform(R, Bt(X.translation()));
}

Eigen::Isometry3d Eg(const btTransform& T) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const btMatrix3x3& R = T.getBasis();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) X.linear()(i, j) = R[i][j];
  X.translation() = Eg(T.getOrigin());
  return X;
}

namespace {

std::unique_ptr<btConvexShape> PrimitiveShape(const objects::Primitive& pr) {
  const Eigen::Vector3d s = pr.size;
  std::unique_ptr<btConvexShape> shape;
  switch (pr.kind) {
    case objects::PrimitiveKind::kBox:
      shape = std::make_unique<btBoxShape>(btVector3(s.x() / 2, s.y() / 2, s.z() / 2));
      shape->setMargin(std::min(0.002, 0.2 * s.minCoeff()));
      break;
    case objects::PrimitiveKind::kCylinder:
      shape = std::make_unique<btCylinderShapeZ>(btVector3(s.x(), s.x(), s.z() / 2));
      shape->setMargin(std::min(0.002, 0.2 * std::min(s.x(), s.z())));
      break;
    case objects::PrimitiveKind::kSphere:
      shape = std::make_unique<btSphereShape>(s.x());
      break;
    case objects::PrimitiveKind::kCapsule:
      shape = std::make_unique<btCapsuleShapeZ>(s.x(), s.z());
      break;
    case objects::PrimitiveKind::kCone: {
      auto hull = std::make_unique<btConvexHullShape>();
      constexpr int kN = 32;
      for (int i = 0; i < kN; ++i) {
        const double a = 2 * M_PI * i / kN;
        for (int e = 0; e < 2; ++e) {
          const double r = e == 0 ? s.x() : s.y();
          const double z = e == 0 ? -s.z() / 2 : s.z() / 2;
          hull->addPoint(btVector3(r * std::cos(a), r * std::sin(a), z), false);
        }
      }
      hull->recalcLocalAabb();
      hull->setMargin(0.0005);
      shape = std::move(hull);
      break;
    }
  }
  return shape;
}

// The support points of Bullet's 42 sample directions of a piece's hull
// (btShapeHull), so that GJK support queries stay cheap.
std::unique_ptr<btConvexShape> ReducedHull(const std::vector<Eigen::Vector3d>& points_B) {
  btConvexHullShape raw;
  for (const auto& p : points_B) raw.addPoint(Bt(p), false);
  raw.recalcLocalAabb();
  raw.setMargin(0.0);
  btShapeHull reduced(&raw);
  reduced.buildHull(0.0);
  auto hull = std::make_unique<btConvexHullShape>();
  for (int i = 0; i < reduced.numVertices(); ++i)
    hull->addPoint(reduced.getVertexPointer()[i], false);
  if (reduced.numVertices() == 0)
    for (const auto& p : points_B) hull->addPoint(Bt(p), false);
  hull->recalcLocalAabb();
  hull->setMargin(0.0005);
  return hull;
}

}  // namespace

std::vector<PlacedShape> ObjectShapes(const objects::Object& object,
                                      const Eigen::Isometry3d& X_BO) {
  std::vector<PlacedShape> shapes;
  if (!object.is_mesh()) {
    for (const auto& pr : object.primitives()) shapes.push_back({PrimitiveShape(pr), X_BO * pr.X_OP});
    return shapes;
  }
  const Eigen::Vector3d ext = object.bbox_max() - object.bbox_min();
  for (const auto& piece : ConvexPieces(object.mesh(), DefaultCellSize(ext.maxCoeff()))) {
    std::vector<Eigen::Vector3d> points_B;
    points_B.reserve(piece.size());
    for (const auto& p : piece) points_B.push_back(X_BO * p);
    shapes.push_back({ReducedHull(points_B), Eigen::Isometry3d::Identity()});
  }
  return shapes;
}

std::unique_ptr<btConvexShape> HandShape(const hands::Shape& sh) {
  std::unique_ptr<btConvexShape> s;
  const Eigen::Vector3d z = sh.size;
  switch (sh.kind) {
    case hands::Shape::kBox:
      s = std::make_unique<btBoxShape>(btVector3(z.x() / 2, z.y() / 2, z.z() / 2));
      s->setMargin(std::min(0.001, 0.2 * z.minCoeff()));
      break;
    case hands::Shape::kCylinder:
      s = std::make_unique<btCylinderShapeZ>(btVector3(z.x(), z.x(), z.z() / 2));
      s->setMargin(std::min(0.001, 0.2 * std::min(z.x(), z.z())));
      break;
    case hands::Shape::kSphere:
      s = std::make_unique<btSphereShape>(z.x());
      break;
    case hands::Shape::kCapsule:
      s = std::make_unique<btCapsuleShapeZ>(z.x(), z.z());
      break;
  }
  return s;
}

}  // namespace graspx::dynamics
