#include "graspx/geometry/mesh_tree.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "gjk.h"

namespace graspx::geometry {
namespace {

using Eigen::Vector3d;

constexpr double kInf = std::numeric_limits<double>::infinity();
/// A margin (m) far above GJK's tolerance (1e-9 m) and rounding: a shape
/// certified this much farther than the best distance has a GJK lower bound
/// above it too.
constexpr double kCertain = 1e-6;

double AabbDistance(const Vector3d& lo1, const Vector3d& hi1, const Vector3d& lo2,
                    const Vector3d& hi2) {
  double d2 = 0;
  for (int i = 0; i < 3; ++i) {
    const double g = std::max({0.0, lo1(i) - hi2(i), lo2(i) - hi1(i)});
    d2 += g * g;
  }
  return std::sqrt(d2);
}

/// Distance from the point p to the box [lo, hi].
double PointBoxDistance(const Vector3d& p, const Vector3d& lo, const Vector3d& hi) {
  return (p - p.cwiseMax(lo).cwiseMin(hi)).norm();
}

/// True when a point of the shape `a` is certainly closer than `threshold`
/// to the box [lo, hi], so that the box's certified lower bound (at most the
/// true distance) is below the threshold too and would not prune the node:
/// the best witness found so far (a point of a's surface), a capsule's
/// surface point over its axis point nearest the box's centre, or a's
/// support point towards the box's centre. 1e-12 m covers the rounding of both the
/// bound and the lower bound it stands for.
bool SurelyCloser(const PlacedConvex& a, const Distance& best, const Vector3d& lo,
                  const Vector3d& hi, double threshold) {
  constexpr double kRounding = 1e-12;
  if (threshold >= 1e299) return true;  // nothing found yet (cutoff 1e300): nothing prunes
  if (std::isfinite(best.distance) && PointBoxDistance(best.p_a, lo, hi) < threshold - kRounding)
    return true;
  const Vector3d centre = 0.5 * (lo + hi);
  if (a.shape->kind == Convex::kSegment) {
    // The axis point c nearest the box's centre: the capsule's surface
    // point margin from c towards the box is |c - box| - margin from it.
    const auto axis = a.X.linear().col(2);
    const double h = a.shape->half.z();
    const Vector3d c =
        a.X.translation() + std::clamp(axis.dot(centre - a.X.translation()), -h, h) * axis;
    if (PointBoxDistance(c, lo, hi) - a.shape->margin < threshold - kRounding) return true;
  }
  const Vector3d d = centre - a.X.translation();
  const double dn = d.norm();
  if (!(dn > 0)) return false;
  const Vector3d p = a.X * internal::CoreSupport(*a.shape, a.X.linear().transpose() * d) +
                     (a.shape->margin / dn) * d;
  return PointBoxDistance(p, lo, hi) < threshold - kRounding;
}
/// A certified lower bound on the distance between the placed shape `a` and
/// a triangle lying in the slab lo <= n . x <= hi (n unit, or zero): how far
/// the shape lies beyond the slab on either side (the plane is a
/// separating axis); at most 0 when it meets the slab.
double SlabGap(const PlacedConvex& a, const Vector3d& n, double lo, double hi) {
  const Vector3d n_S = a.X.linear().transpose() * n;
  const double offset = n.dot(a.X.translation());
  const double above =
      n_S.dot(internal::CoreSupport(*a.shape, -n_S)) + offset - hi;  // min of n . x - hi
  const double below =
      lo - n_S.dot(internal::CoreSupport(*a.shape, n_S)) - offset;  // lo - max of n . x
  return std::max(above, below) - a.shape->margin;
}

/// The placed shape `a` seen from its own frame S, for certified lower
/// bounds on its distance to boxes given in S: its core is contained in the
/// box of half extents `half` (point, segment, box) or the cylinder of
/// radius `radius` and half height half.z() (cylinder; a frustum within its
/// larger radius), swept by `margin`. Other cores give no bound.
struct LocalCore {
  explicit LocalCore(const PlacedConvex& a) : R_T(a.X.linear().transpose()), t(a.X.translation()) {
    const Convex& c = *a.shape;
    margin = c.margin;
    half = c.half;
    switch (c.kind) {
      case Convex::kPoint:
      case Convex::kSegment:
      case Convex::kBox:
        bounded = true;
        break;
      case Convex::kCylinder:
      case Convex::kFrustum:
        bounded = true;
        radius = std::max(c.half.x(), c.half.y());
        half.x() = half.y() = 0.0;
        break;
      case Convex::kTriangle:
      case Convex::kPolytope:
        break;
    }
  }
  /// True when a lower bound on the distance between the shape and the
  /// triangle (vertices in M) is at least `threshold` (m): the distance
  /// between the core's bounding box or cylinder and the triangle's bounds
  /// in S, minus the margin, compared squared (the roots' rounding is far
  /// below the callers' 1 um margin). False when there is no bound.
  bool TriangleBeyond(const std::array<Vector3d, 3>& tri, double threshold) const {
    if (!bounded) return false;
    const double reach = threshold + margin;
    if (reach <= 0) return true;
    const Vector3d p0 = R_T * (tri[0] - t), p1 = R_T * (tri[1] - t), p2 = R_T * (tri[2] - t);
    const Vector3d lo = p0.cwiseMin(p1).cwiseMin(p2), hi = p0.cwiseMax(p1).cwiseMax(p2);
    Vector3d g;
    for (int i = 0; i < 3; ++i) g(i) = std::max({0.0, lo(i) - half(i), -half(i) - hi(i)});
    double radial2 = g.x() * g.x() + g.y() * g.y();
    if (radius > 0) {
      const double radial = std::max(0.0, std::sqrt(radial2) - radius);
      radial2 = radial * radial;
    }
    return radial2 + g.z() * g.z() >= reach * reach;
  }
  Eigen::Matrix3d R_T;
  Vector3d t;
  Vector3d half = Vector3d::Zero();
  double radius = 0.0;
  double margin = 0.0;
  bool bounded = false;
};

/// TriangleDistance (below) with the shape's support `support_a`.
template <class SupportA, class Stop>
Distance TriangleDistance(const PlacedConvex& a, const SupportA& support_a,
                          const std::array<Vector3d, 3>& tri, const Stop& stop, bool* stopped) {
  const Vector3d zero = Vector3d::Zero();
  return internal::GjkDistance(
      a.X.translation(), a.shape->margin, support_a, zero, 0.0,
      [&](const Vector3d& d) {
        // Convex::CoreSupport of a triangle, then the identity placement.
        int best = 0;
        double best_dot = -kInf;
        for (int i = 0; i < 3; ++i) {
          const double v = d.dot(tri[i]);
          if (v > best_dot) {
            best_dot = v;
            best = i;
          }
        }
        return Vector3d(tri[best] + zero);
      },
      1e-9, stop, stopped);
}

/// The exact distance between the placed shape `a` and a triangle of the
/// mesh (ConvexDistance with the triangle placed at the identity), unless
/// `stop` ends the iteration (internal::GjkDistance). A segment's support
/// comes from its axis alone (internal::SegmentSupport).
template <class Stop = internal::NeverStop>
Distance TriangleDistance(const PlacedConvex& a, const std::array<Vector3d, 3>& tri,
                          const Stop& stop = {}, bool* stopped = nullptr) {
  if (a.shape->kind == Convex::kSegment) {
    return TriangleDistance(
        a, [&](const Vector3d& d) { return internal::SegmentSupport(a, d); }, tri, stop, stopped);
  }
  return TriangleDistance(
      a, [&](const Vector3d& d) { return internal::PlacedSupport(a, d); }, tri, stop, stopped);
}

/// BoxDistance (below) with the shape's support `support_a`.
template <class SupportA, class Stop>
Distance BoxDistance(const PlacedConvex& a, const SupportA& support_a, const Vector3d& half,
                     const Vector3d& centre, const Stop& stop, bool* stopped) {
  return internal::GjkDistance(
      a.X.translation(), a.shape->margin, support_a, centre, 0.0,
      [&](const Vector3d& d) {
        // Convex::CoreSupport of a box, then the translation.
        return Vector3d(Vector3d(d.x() >= 0 ? half.x() : -half.x(),
                                 d.y() >= 0 ? half.y() : -half.y(),
                                 d.z() >= 0 ? half.z() : -half.z()) +
                        centre);
      },
      1e-6, stop, stopped);
}

/// The certified lower bound of ConvexDistance(a, box, 1e-6) for the
/// axis-aligned box of half extents `half` centred at `centre`, unless
/// `stop` ends the iteration (internal::GjkDistance). A segment's support
/// comes from its axis alone (internal::SegmentSupport).
template <class Stop>
Distance BoxDistance(const PlacedConvex& a, const Vector3d& half, const Vector3d& centre,
                     const Stop& stop, bool* stopped) {
  if (a.shape->kind == Convex::kSegment) {
    return BoxDistance(
        a, [&](const Vector3d& d) { return internal::SegmentSupport(a, d); }, half, centre, stop,
        stopped);
  }
  return BoxDistance(
      a, [&](const Vector3d& d) { return internal::PlacedSupport(a, d); }, half, centre, stop,
      stopped);
}

}  // namespace

MeshTree::MeshTree(const std::vector<Vector3d>& vertices,
                   const std::vector<Eigen::Vector3i>& triangles) {
  tris_.reserve(triangles.size());
  for (const auto& t : triangles) {
    tris_.push_back({vertices[t(0)], vertices[t(1)], vertices[t(2)]});
    tri_lo_.push_back(vertices[t(0)].cwiseMin(vertices[t(1)]).cwiseMin(vertices[t(2)]));
    tri_hi_.push_back(vertices[t(0)].cwiseMax(vertices[t(1)]).cwiseMax(vertices[t(2)]));
    // The slab of the triangle's plane that holds its three vertices.
    Vector3d n = (vertices[t(1)] - vertices[t(0)]).cross(vertices[t(2)] - vertices[t(0)]);
    const double len = n.norm();
    n = len > 0 ? Vector3d(n / len) : Vector3d::Zero();
    const double c0 = n.dot(vertices[t(0)]), c1 = n.dot(vertices[t(1)]), c2 = n.dot(vertices[t(2)]);
    tri_slab_.push_back({n, std::min({c0, c1, c2}), std::max({c0, c1, c2})});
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
  const double margin = a.shape->margin;
  const LocalCore core(a);
  // A capsule's plane bound skips few of the triangles that its core-box
  // bound lets through (about 1 in 50 near the YCB mug): not worth its cost.
  const bool segment = a.shape->kind == Convex::kSegment;
  // Nodes to visit with their box distance from the shape's bounds.
  struct Pending {
    int node;
    double dn;
  };
  Pending stack[128];
  int top = 0;
  stack[top++] = {0, AabbDistance(lo, hi, nodes_[0].lo, nodes_[0].hi)};
  while (top > 0) {
    const Pending next = stack[--top];
    const Node& node = nodes_[next.node];
    double dn = next.dn;
    if (dn < keep * best_upper && node.left >= 0 && std::isfinite(best_upper) &&
        !SurelyCloser(a, best, node.lo, node.hi, keep * best_upper)) {
      // The shape's axis-aligned box is loose for rotated shapes: bound the
      // node by the exact distance between the shape and the node's box.
      // Its iteration stops once its bounds decide the pruning: a lower
      // bound certainly beyond the best distance prunes the node as the
      // converged one would (and neither can be the result's lower bound);
      // a distance certainly below the threshold cannot prune it.
      const double prune_above = std::max(best_upper, 0.0) + kCertain;
      const double descend_below = keep * best_upper - kCertain;
      double stop_lower = -kInf;
      bool stopped = false;
      const Distance db = BoxDistance(
          a, 0.5 * (node.hi - node.lo), 0.5 * (node.hi + node.lo),
          [&](double lower, double vn) {
            if (lower - margin >= prune_above) {
              stop_lower = lower - margin;
              return true;
            }
            return vn - margin < descend_below;
          },
          &stopped);
      if (stopped)
        dn = std::max(dn, stop_lower);
      else if (!db.intersecting)
        dn = std::max(dn, db.lower_bound);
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
        // A triangle certainly farther than the best (by more than GJK's
        // tolerance, so that its lower bound would not be below the best
        // distance either) changes nothing: skip its GJK.
        const Slab& slab = tri_slab_[t];
        if (core.TriangleBeyond(tris_[t], best_upper + kCertain) ||
            (!segment && SlabGap(a, slab.n, slab.lo, slab.hi) >= best_upper + kCertain)) {
          continue;
        }
        // Nor does one whose GJK certifies that on the way.
        const double lose_above = std::max(best_upper, 0.0) + kCertain;
        bool stopped = false;
        const Distance d = TriangleDistance(
            a, tris_[t], [&](double lower, double) { return lower - margin >= lose_above; },
            &stopped);
        if (stopped) continue;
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
      stack[top++] = {node.right, dr};
      stack[top++] = {node.left, dl};
    } else {
      stack[top++] = {node.left, dl};
      stack[top++] = {node.right, dr};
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
  const double margin = a.shape->margin;
  const double far = std::max(distance, 0.0) + kCertain;
  const LocalCore core(a);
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
      // Certainly farther (by more than GJK's tolerance): its GJK lower
      // bound would be above `distance` too.
      const Slab& slab = tri_slab_[t];
      if (core.TriangleBeyond(tris_[t], far) || SlabGap(a, slab.n, slab.lo, slab.hi) >= far)
        continue;
      // The GJK stops once its bounds decide the answer: a lower bound
      // certainly above `distance`, or a distance certainly below it (the
      // converged lower bound is at most the distance).
      bool stopped = false, within = false;
      const Distance d = TriangleDistance(
          a, tris_[t],
          [&](double lower, double vn) {
            if (lower - margin >= far) return true;
            within = vn - margin <= distance - kCertain;
            return within;
          },
          &stopped);
      if (stopped ? within : (d.intersecting || d.lower_bound <= distance)) out.push_back(t);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace graspx::geometry
