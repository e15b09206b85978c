#include "graspx/geometry/mesh_tree.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace graspx::geometry {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

constexpr double kInf = std::numeric_limits<double>::infinity();

double AabbDistance(const Vector3d& lo1, const Vector3d& hi1, const Vector3d& lo2,
                    const Vector3d& hi2) {
  double d2 = 0;
  for (int i = 0; i < 3; ++i) {
    const double g = std::max({0.0, lo1(i) - hi2(i), lo2(i) - hi1(i)});
    d2 += g * g;
  }
  return std::sqrt(d2);
}
}  // namespace

MeshTree::MeshTree(const std::vector<Vector3d>& vertices,
                   const std::vector<Eigen::Vector3i>& triangles) {
  tris_.reserve(triangles.size());
  for (const auto& t : triangles) {
    tris_.push_back(Convex::Triangle(vertices[t(0)], vertices[t(1)], vertices[t(2)]));
    tri_lo_.push_back(vertices[t(0)].cwiseMin(vertices[t(1)]).cwiseMin(vertices[t(2)]));
    tri_hi_.push_back(vertices[t(0)].cwiseMax(vertices[t(1)]).cwiseMax(vertices[t(2)]));
  }
  order_.resize(tris_.size());
  std::iota(order_.begin(), order_.end(), 0);
  nodes_.reserve(2 * tris_.size() / 2 + 1);
  if (!tris_.empty()) Build(0, static_cast<int>(tris_.size()));
}

int MeshTree::Build(int begin, int end) {
  Node node;
  node.lo = Vector3d::Constant(kInf);
  node.hi = Vector3d::Constant(-kInf);
  for (int i = begin; i < end; ++i) {
    node.lo = node.lo.cwiseMin(tri_lo_[order_[i]]);
    node.hi = node.hi.cwiseMax(tri_hi_[order_[i]]);
  }
  const int index = static_cast<int>(nodes_.size());
  nodes_.push_back(node);
  if (end - begin <= 4) {
    nodes_[index].begin = begin;
    nodes_[index].end = end;
    return index;
  }
  int axis = 0;
  (node.hi - node.lo).maxCoeff(&axis);
  const int mid = (begin + end) / 2;
  std::nth_element(
      order_.begin() + begin, order_.begin() + mid, order_.begin() + end, [&](int x, int y) {
        return tri_lo_[x](axis) + tri_hi_[x](axis) < tri_lo_[y](axis) + tri_hi_[y](axis);
      });
  const int left = Build(begin, mid);
  const int right = Build(mid, end);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

Distance MeshTree::Query(const PlacedConvex& a, double cutoff, double slack) const {
  Distance best;
  best.distance = kInf;
  best.lower_bound = cutoff;
  if (nodes_.empty()) return best;
  Vector3d lo, hi;
  Bounds(a, &lo, &hi);
  double best_upper = cutoff;
  double best_lower = cutoff;
  const double keep = 1.0 - slack;
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    double dn = AabbDistance(lo, hi, node.lo, node.hi);
    if (dn < keep * best_upper && node.left >= 0 && std::isfinite(best_upper)) {
      // The shape's axis-aligned box is loose for rotated shapes: bound the
      // node by the exact distance between the shape and the node's box.
      Convex box;
      box.kind = Convex::kBox;
      box.half = 0.5 * (node.hi - node.lo);
      Isometry3d X = Isometry3d::Identity();
      X.translation() = 0.5 * (node.hi + node.lo);
      const Distance db = ConvexDistance(a, PlacedConvex{&box, X}, 1e-6);
      if (!db.intersecting) dn = std::max(dn, db.lower_bound);
    }
    if (dn >= keep * best_upper) {
      best_lower = std::min(best_lower, dn);
      continue;
    }
    if (node.left < 0) {
      for (int i = node.begin; i < node.end; ++i) {
        const int t = order_[i];
        const double dt = AabbDistance(lo, hi, tri_lo_[t], tri_hi_[t]);
        if (dt >= keep * best_upper) {
          best_lower = std::min(best_lower, dt);
          continue;
        }
        const Distance d = ConvexDistance(a, PlacedConvex{&tris_[t], Isometry3d::Identity()});
        best_lower = std::min(best_lower, d.lower_bound);
        if (d.distance < best_upper || (d.intersecting && !best.intersecting)) {
          best_upper = d.distance;
          best = d;
          best.triangle = t;
        }
      }
      continue;
    }
    // Visit the nearer child first.
    const Node& l = nodes_[node.left];
    const Node& r = nodes_[node.right];
    const double dl = AabbDistance(lo, hi, l.lo, l.hi);
    const double dr = AabbDistance(lo, hi, r.lo, r.hi);
    if (top + 2 > 128) continue;  // cannot happen for a balanced tree of < 2^60 leaves
    if (dl <= dr) {
      stack[top++] = node.right;
      stack[top++] = node.left;
    } else {
      stack[top++] = node.left;
      stack[top++] = node.right;
    }
  }
  best.lower_bound = std::min(best_lower, best.distance);
  return best;
}

std::vector<int> MeshTree::TrianglesWithin(const PlacedConvex& a, double distance) const {
  std::vector<int> out;
  if (nodes_.empty()) return out;
  Vector3d lo, hi;
  Bounds(a, &lo, &hi);
  std::vector<int> stack = {0};
  while (!stack.empty()) {
    const Node& node = nodes_[stack.back()];
    stack.pop_back();
    if (AabbDistance(lo, hi, node.lo, node.hi) > distance) continue;
    if (node.left >= 0) {
      stack.push_back(node.left);
      stack.push_back(node.right);
      continue;
    }
    for (int i = node.begin; i < node.end; ++i) {
      const int t = order_[i];
      if (AabbDistance(lo, hi, tri_lo_[t], tri_hi_[t]) > distance) continue;
      const Distance d = ConvexDistance(a, PlacedConvex{&tris_[t], Isometry3d::Identity()});
      if (d.intersecting || d.lower_bound <= distance) out.push_back(t);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace graspx::geometry
