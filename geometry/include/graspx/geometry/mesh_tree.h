#pragma once
/// @file
/// Distances between a convex shape and a static triangle mesh: an AABB tree
/// over the triangles, pruned by exact box distances, with GJK per triangle.
#include <array>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspx/geometry/convex.h"

namespace graspx::geometry {

/// A static triangle mesh with an AABB tree, for distance queries. The mesh
/// frame is M; queries place the convex shape in M.
class MeshTree {
 public:
  MeshTree(const std::vector<Eigen::Vector3d>& vertices_M,
           const std::vector<Eigen::Vector3i>& triangles);
  /// Distance from a convex shape placed in M to the mesh surface (results
  /// in M). Only candidates closer than `cutoff` (m) are examined; the
  /// result's distance is +inf when nothing is closer. With `slack` in
  /// [0, 1), subtrees whose bounding-box distance exceeds (1 - slack) times
  /// the best distance found are skipped: the result's lower_bound is then
  /// still certified and at least (1 - slack) times the true distance, which
  /// is all conservative advancement needs far from contact, at a fraction
  /// of the cost of the exact answer (slack = 0).
  Distance Query(const PlacedConvex& a, double cutoff = 1e300, double slack = 0.0) const;
  /// Indices of the triangles within `distance` (m) of the convex shape
  /// placed in M (certified: every triangle closer than `distance` is listed;
  /// triangles slightly farther may be, by GJK's tolerance of 1e-9 m).
  std::vector<int> TrianglesWithin(const PlacedConvex& a, double distance) const;
  int num_triangles() const { return static_cast<int>(tris_.size()); }

 private:
  struct Node {
    Eigen::Vector3d lo, hi;
    int left = -1, right = -1;  // children; -1 for a leaf
    int begin = 0, end = 0;     // leaf: range in order_
  };
  int Build(int begin, int end);
  std::vector<std::array<Eigen::Vector3d, 3>> tris_;  // vertices, in M
  std::vector<Eigen::Vector3d> tri_lo_, tri_hi_;
  struct Slab {
    Eigen::Vector3d n;  // unit normal of the triangle's plane (zero if degenerate)
    double lo, hi;      // the vertices' range of n . x (m)
  };
  std::vector<Slab> tri_slab_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

}  // namespace graspx::geometry
