#pragma once
/// @file
/// Approximate convex decomposition of a (possibly concave or hollow)
/// triangle surface for the dynamic simulation: never one convex hull of a
/// hollow mug. Pure function, no Bullet.
#include <vector>

#include <Eigen/Core>

#include "graspx/objects/mesh.h"

namespace graspx::dynamics {

/// Decomposes `mesh` (frame F, metres) by spatial partitioning: every
/// triangle goes to the cubic cell of side `cell` (m) that contains its
/// centroid (cells aligned with F's axes, origin at F's origin), and each
/// non-empty cell gives one piece: the vertices of its triangles, whose
/// convex hull is the piece. Pieces of neighbouring cells overlap along
/// shared triangles, so their union covers the whole surface without gaps;
/// a cavity wider than two cells (the inside of a mug) stays empty.
/// Pieces are ordered by cell index (x, then y, then z), points by mesh
/// vertex index: deterministic.
/// @throws std::invalid_argument if `cell` is not finite and > 0.
std::vector<std::vector<Eigen::Vector3d>> ConvexPieces(const geometry::TriangleMesh& mesh,
                                                       double cell);

/// The cell size ExecuteGrasp uses for a mesh object whose bounding box has
/// largest extent `max_extent` (m): min(max_extent / 3.5, 0.035), at least
/// 1 mm.
double DefaultCellSize(double max_extent);

}  // namespace graspx::dynamics
