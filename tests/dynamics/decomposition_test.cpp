// Tests of the convex decomposition used for concave meshes.
#include "graspx/dynamics/decomposition.h"

#include <set>
#include <stdexcept>
#include <tuple>

#include <gtest/gtest.h>

#include "graspx/geometry/shape.h"
#include "graspx/objects/library.h"
#include "graspx/objects/mass_properties.h"

namespace graspx::dynamics {
namespace {

using namespace graspx::geometry;  // NOLINT: shapes and meshes

// True when p lies inside the convex hull of `points` (qhull, outward faces).
bool InsideHull(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& p) {
  geometry::TriangleMesh hull;
  try {
    hull = objects::ConvexHull(points);
  } catch (const std::invalid_argument&) {
    return false;  // flat piece: no interior
  }
  for (const auto& t : hull.triangles) {
    const Eigen::Vector3d a = hull.vertices[t[0]], b = hull.vertices[t[1]], c = hull.vertices[t[2]];
    const Eigen::Vector3d n = (b - a).cross(c - a);
    if (n.dot(p - a) > 0) return false;
  }
  return true;
}

TEST(ConvexPieces, MugCavityStaysEmptyAndSurfaceIsCovered) {
  const objects::Object mug =
      objects::LoadObject(std::string(GRASPX_YCB_DIR) + "/mug/025_mug_google_16k_textured.obj");
  const auto& mesh = mug.mesh();
  const Eigen::Vector3d ext = mug.bbox_max() - mug.bbox_min();
  const double cell = DefaultCellSize(ext.maxCoeff());
  EXPECT_GT(cell, 0.02);
  EXPECT_LE(cell, 0.035);
  const auto pieces = ConvexPieces(mesh, cell);
  EXPECT_GT(pieces.size(), 10u);
  EXPECT_LT(pieces.size(), 200u);
  // Coverage: every vertex of every triangle is in some piece.
  std::set<std::tuple<double, double, double>> in_pieces;
  for (const auto& piece : pieces)
    for (const auto& p : piece) in_pieces.insert({p.x(), p.y(), p.z()});
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const auto& v = mesh.vertices[t[k]];
      ASSERT_TRUE(in_pieces.count({v.x(), v.y(), v.z()}));
    }
  // A point in the cup's cavity (on the vertical through the COM, half-way
  // up) is inside the single convex hull of the mug but in no piece.
  const Eigen::Vector3d com = mug.mass_properties().p_OScm;
  const Eigen::Vector3d cavity(com.x(), com.y(), 0.6 * mug.bbox_max().z());
  EXPECT_TRUE(InsideHull(mesh.vertices, cavity));
  for (const auto& piece : pieces) EXPECT_FALSE(InsideHull(piece, cavity));
}

TEST(ConvexPieces, ConvexBoxInOneCellIsOnePiece) {
  const geometry::TriangleMesh box = geometry::Triangulate(geometry::Box(0.1, 0.2, 0.3));
  // The box is centred at the origin: shift it into one cell.
  geometry::TriangleMesh shifted = box;
  for (auto& v : shifted.vertices) v += Eigen::Vector3d(0.5, 0.5, 0.5);
  const auto pieces = ConvexPieces(shifted, 1.0);
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_EQ(pieces[0].size(), shifted.vertices.size());
  // Smaller cells: several pieces, same vertices overall, deterministic.
  const auto a = ConvexPieces(shifted, 0.05), b = ConvexPieces(shifted, 0.05);
  EXPECT_GT(a.size(), 1u);
  EXPECT_EQ(a, b);
  EXPECT_THROW(ConvexPieces(shifted, 0.0), std::invalid_argument);
  EXPECT_THROW(ConvexPieces(shifted, std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace graspx::dynamics
