// Convex decomposition of surface meshes by spatial partitioning.
#include "graspx/dynamics/decomposition.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <stdexcept>

namespace graspx::dynamics {

std::vector<std::vector<Eigen::Vector3d>> ConvexPieces(const geometry::TriangleMesh& mesh,
                                                       double cell) {
  if (!(cell > 0) || !std::isfinite(cell))
    throw std::invalid_argument("ConvexPieces: cell size must be finite and > 0");
  std::map<std::array<long, 3>, std::vector<int>> bins;
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
    const auto& tri = mesh.triangles[t];
    const Eigen::Vector3d c =
        (mesh.vertices[tri[0]] + mesh.vertices[tri[1]] + mesh.vertices[tri[2]]) / 3.0;
    const std::array<long, 3> key = {static_cast<long>(std::floor(c.x() / cell)),
                                     static_cast<long>(std::floor(c.y() / cell)),
                                     static_cast<long>(std::floor(c.z() / cell))};
    bins[key].push_back(t);
  }
  std::vector<std::vector<Eigen::Vector3d>> pieces;
  pieces.reserve(bins.size());
  for (const auto& [key, tris] : bins) {
    std::vector<int> ids;
    ids.reserve(3 * tris.size());
    for (int t : tris)
      for (int k = 0; k < 3; ++k) ids.push_back(mesh.triangles[t][k]);
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    std::vector<Eigen::Vector3d> pts;
    pts.reserve(ids.size());
    for (int i : ids) pts.push_back(mesh.vertices[i]);
    pieces.push_back(std::move(pts));
  }
  return pieces;
}

double DefaultCellSize(double max_extent) {
  return std::max(std::min(max_extent / 3.5, 0.035), 1e-3);
}

}  // namespace graspx::dynamics
