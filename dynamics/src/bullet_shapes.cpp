// Bullet shapes of objects and hand links.
#include "bullet_shapes.h"

#include <algorithm>
#include <cmath>

#include <BulletCollision/CollisionShapes/btShapeHull.h>

#include "bullet_scene.h"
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

constexpr double kHullMargin = 0.0005;  // m, outside a hull's points

/// The convex hull of `points` (in the child frame) with a 0.5 mm margin.
std::unique_ptr<btConvexHullShape> HullShape(const std::vector<btVector3>& points) {
  auto hull = std::make_unique<btConvexHullShape>();
  for (const auto& p : points) hull->addPoint(p, false);
  hull->recalcLocalAabb();
  hull->setMargin(kHullMargin);  // never Bullet's 4 cm default
  return hull;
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
  hull->setMargin(kHullMargin);
  return hull;
}

}  // namespace

std::vector<std::unique_ptr<btConvexShape>> BulletPieces(const geometry::Shape& shape,
                                                         double max_margin) {
  const Eigen::Vector3d s = shape.size;
  std::vector<std::unique_ptr<btConvexShape>> pieces;
  switch (shape.kind) {
    case geometry::ShapeKind::kBox:
      pieces.push_back(std::make_unique<btBoxShape>(btVector3(s.x() / 2, s.y() / 2, s.z() / 2)));
      pieces.back()->setMargin(std::min(max_margin, 0.2 * s.minCoeff()));
      break;
    case geometry::ShapeKind::kCylinder:
      pieces.push_back(std::make_unique<btCylinderShapeZ>(btVector3(s.x(), s.x(), s.z() / 2)));
      pieces.back()->setMargin(std::min(max_margin, 0.2 * std::min(s.x(), s.z())));
      break;
    case geometry::ShapeKind::kSphere:
      pieces.push_back(std::make_unique<btSphereShape>(s.x()));
      break;
    case geometry::ShapeKind::kCapsule:
      pieces.push_back(std::make_unique<btCapsuleShapeZ>(s.x(), s.z()));
      break;
    case geometry::ShapeKind::kCone: {
      constexpr int kN = 32;
      std::vector<btVector3> points;
      for (int i = 0; i < kN; ++i) {
        const double a = 2 * M_PI * i / kN;
        points.emplace_back(s.x() * std::cos(a), s.x() * std::sin(a), -s.z() / 2);
        points.emplace_back(s.y() * std::cos(a), s.y() * std::sin(a), s.z() / 2);
      }
      pieces.push_back(HullShape(points));
      break;
    }
    case geometry::ShapeKind::kTube: {
      constexpr int kSectors = 48;
      for (int i = 0; i < kSectors; ++i) {
        std::vector<btVector3> points;
        for (int e = 0; e < 2; ++e) {
          const double a = 2 * M_PI * (i + e) / kSectors;
          for (double r : {s.x(), s.y()}) {
            for (double z : {-s.z() / 2, s.z() / 2})
              points.emplace_back(r * std::cos(a), r * std::sin(a), z);
          }
        }
        pieces.push_back(HullShape(points));
      }
      break;
    }
  }
  return pieces;
}

double ObjectOutsideMargin(const objects::Object& object) {
  if (object.is_mesh()) return kHullMargin;
  for (const auto& pr : object.primitives())
    if (pr.kind == geometry::ShapeKind::kCone || pr.kind == geometry::ShapeKind::kTube)
      return kHullMargin;
  return 0.0;
}

std::vector<PlacedShape> ObjectShapes(const objects::Object& object,
                                      const Eigen::Isometry3d& X_BO) {
  std::vector<PlacedShape> shapes;
  if (!object.is_mesh()) {
    for (const auto& pr : object.primitives()) {
      for (auto& piece : BulletPieces(pr, 0.0005))
        shapes.push_back({std::move(piece), X_BO * pr.X_FS});
    }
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

}  // namespace graspx::dynamics
