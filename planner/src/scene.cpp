// Applicability of stored grasps in a scene (see scene.h): cheap bounding
// volumes first, then conservative advancement on certified GJK distances.
#include "graspx/planner/scene.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "graspx/geometry/collider.h"
#include "graspx/geometry/convex.h"
#include "graspx/geometry/mesh_tree.h"
#include "graspx/hands/kinematics.h"

namespace graspx::planner {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kFar = 0.01;  // m: beyond this, bounding balls bound distances

/// Distance from point p to the segment [a, b].
double PointSegmentDistance(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
  const Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

}  // namespace

Isometry3d PlanarObjectPose(double x, double y, double yaw, double table_height) {
  Isometry3d X = Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Vector3d(x, y, table_height);
  return X;
}

std::string VerdictName(SweepVerdict verdict) {
  switch (verdict) {
    case SweepVerdict::kApplicable:
      return "applicable";
    case SweepVerdict::kCollision:
      return "collision";
    case SweepVerdict::kOutOfReach:
      return "out_of_reach";
  }
  return "unknown";
}

namespace internal {

/// One obstacle in W.
struct Obstacle {
  std::string name;
  Vector3d centre_W = Vector3d::Zero();  // bounding sphere
  double radius = 0.0;
  Isometry3d X_WO = Isometry3d::Identity();  // frame of the geometry below
  Isometry3d X_OW = Isometry3d::Identity();
  std::shared_ptr<geometry::MeshTree> mesh;  // in O
  std::vector<geometry::Collider> parts;     // in O, placed by part_X_OS
  std::vector<Isometry3d> part_X_OS;
  std::vector<double> part_radius;  // bounding ball about the part's origin
};

struct HandLink {
  std::vector<geometry::Convex> shapes;
  std::vector<Isometry3d> X_LS;
  std::vector<double> radius;  // bounding ball of each shape about its origin
  double extent = 0.0;         // radius of a ball about the link origin holding its shapes
};

struct SceneCheckerData {
  Scene scene;
  hands::HandModel hand;
  SweepOptions options;
  std::vector<Obstacle> obstacles;
  std::vector<HandLink> links;
  std::vector<std::vector<int>> ancestors;  // joints upstream of each link, nearest first
  std::vector<std::vector<double>> rho;     // rho[j][l] as in grasp_simulator.cpp
  double hand_radius = 0.0;

  /// Certified lower bound on the distance between link l at X_WL and obstacle o.
  /// With `exact` false, far parts (> kFar) may answer with the looser
  /// (still certified) gap between bounding balls.
  double LinkDistance(int l, const Isometry3d& X_WL, int o, int* queries,
                      bool exact = false) const {
    const Obstacle& ob = obstacles[o];
    const HandLink& link = links[l];
    double best = kInf;
    const Isometry3d X_OL = ob.X_OW * X_WL;
    for (std::size_t s = 0; s < link.shapes.size(); ++s) {
      const geometry::PlacedConvex shape{&link.shapes[s], X_OL * link.X_LS[s]};
      if (ob.mesh) {
        const geometry::Distance d = ob.mesh->Query(shape, kInf, exact ? 0.0 : 0.25);
        ++*queries;
        best = std::min(best, d.intersecting ? -1.0 : d.lower_bound);
      }
      for (std::size_t p = 0; p < ob.parts.size(); ++p) {
        // Far apart, the bounding balls' gap is a certified lower bound good
        // enough for conservative advancement (steps of at least kFar).
        const double ball_gap = (shape.X.translation() - ob.part_X_OS[p].translation()).norm() -
                                link.radius[s] - ob.part_radius[p];
        if (!exact && ball_gap > kFar) {
          best = std::min(best, ball_gap);
          continue;
        }
        const geometry::Distance d =
            ob.parts[p].Query(shape, ob.part_X_OS[p], exact ? 0.0 : 0.25, 1e-6);
        ++*queries;
        best = std::min(best, d.intersecting ? -1.0 : d.lower_bound);
      }
    }
    return best;
  }

  /// Link l translating from X_WL0 by t * dir_W, t in [t0, t1], against
  /// obstacle o: true when it stays `clearance` away.
  bool TranslationClear(int l, const Isometry3d& X_WL0, const Vector3d& dir_W, double t0, double t1,
                        int o, int* queries) const {
    const Obstacle& ob = obstacles[o];
    const Vector3d c0 = X_WL0.translation() + t0 * dir_W;
    const Vector3d c1 = X_WL0.translation() + t1 * dir_W;
    if (PointSegmentDistance(ob.centre_W, c0, c1) > links[l].extent + ob.radius) return true;
    const double tol = options.clearance;
    double t = t0;
    for (;;) {
      Isometry3d X = X_WL0;
      X.translation() += t * dir_W;
      const double d = LinkDistance(l, X, o, queries);
      if (d < tol) return false;
      if (t >= t1) return true;
      t = std::min(t1, t + d);  // every point moves by at most the step
    }
  }

  /// Link l of the hand at X_WH while its joints move from q0 to q1, each
  /// monotonically and with any timing between joints: certified for the
  /// whole box of configurations between q0 and q1 (over the link's
  /// ancestors) by subdivision. A sub-box with centre c and half widths h
  /// moves every link point by at most sum_j h_j rho_jl from its place at c.
  bool ClosingClear(int l, const Isometry3d& X_WH, const VectorXd& q0, const VectorXd& q1, int o,
                    int* queries) const {
    double reach = 0.0;  // bound on a link point's motion over the whole box
    for (int j : ancestors[l]) reach += std::abs(q1(j) - q0(j)) * rho[j][l];
    if (reach <= 0) return true;  // the link does not move (its pose is checked by the translation)
    const Obstacle& ob = obstacles[o];
    const Vector3d c1 = (X_WH * hands::ForwardKinematics(hand, q1)[l]).translation();
    if ((ob.centre_W - c1).norm() > links[l].extent + reach + ob.radius) return true;
    const double tol = options.clearance;
    struct Box {
      VectorXd lo, hi;
    };
    std::vector<Box> stack{{q0.cwiseMin(q1), q0.cwiseMax(q1)}};
    int budget = 4000;  // sub-boxes; beyond it the motion counts as a collision
    while (!stack.empty()) {
      if (--budget < 0) return false;
      const Box box = std::move(stack.back());
      stack.pop_back();
      const VectorXd c = 0.5 * (box.lo + box.hi);
      double bound = 0.0;
      int split = -1;
      double widest = 0.0;
      for (int j : ancestors[l]) {
        const double w = 0.5 * (box.hi(j) - box.lo(j)) * rho[j][l];
        bound += w;
        if (w > widest) {
          widest = w;
          split = j;
        }
      }
      const double d = LinkDistance(l, X_WH * hands::ForwardKinematics(hand, c)[l], o, queries);
      if (d < tol) return false;  // a configuration of the box within clearance
      if (d - bound >= tol || split < 0) continue;
      Box left = box, right = box;
      left.hi(split) = c(split);
      right.lo(split) = c(split);
      stack.push_back(std::move(left));
      stack.push_back(std::move(right));
    }
    return true;
  }
};

}  // namespace internal

SceneChecker::SceneChecker(const Scene& scene, const hands::HandModel& hand,
                           const SweepOptions& options)
    : data_(std::make_unique<internal::SceneCheckerData>()) {
  auto& d = *data_;
  d.scene = scene;
  d.hand = hand;
  d.options = options;
  if (!(options.clearance > 0) || !std::isfinite(options.clearance)) {
    throw std::invalid_argument("sweep clearance must be a positive finite length (m)");
  }
  if (scene.target < 0 || scene.target >= static_cast<int>(scene.objects.size())) {
    throw std::invalid_argument("scene target index " + std::to_string(scene.target) +
                                " is not one of the " + std::to_string(scene.objects.size()) +
                                " scene objects");
  }
  if (scene.robot && (!(scene.robot->reach >= 0) || !std::isfinite(scene.robot->reach) ||
                      !scene.robot->p_WBase.allFinite())) {
    throw std::invalid_argument("robot reach must be finite and >= 0 and the base finite");
  }
  for (int i = 0; i < static_cast<int>(scene.objects.size()); ++i) {
    if (i == scene.target) continue;
    const SceneObject& so = scene.objects[i];
    if (!so.X_WO.matrix().allFinite()) {
      throw std::invalid_argument("scene object '" + so.name + "': pose is not finite");
    }
    internal::Obstacle ob;
    ob.name = "objects[" + std::to_string(i) + "] " + so.name;
    ob.X_WO = so.X_WO;
    ob.X_OW = so.X_WO.inverse();
    const objects::Object& obj = so.object;
    ob.centre_W = so.X_WO * (0.5 * (obj.bbox_min() + obj.bbox_max()));
    ob.radius = 0.5 * (obj.bbox_max() - obj.bbox_min()).norm();
    if (obj.is_mesh()) {
      ob.mesh = std::make_shared<geometry::MeshTree>(obj.mesh().vertices, obj.mesh().triangles);
    } else {
      for (const auto& p : obj.primitives()) {
        ob.parts.emplace_back(p);
        ob.part_X_OS.push_back(p.X_FS);
        ob.part_radius.push_back(ob.parts.back().bounding_radius());
      }
    }
    d.obstacles.push_back(std::move(ob));
  }
  for (std::size_t b = 0; b < scene.boxes.size(); ++b) {
    const SceneBox& box = scene.boxes[b];
    const std::string name = "obstacles[" + std::to_string(b) + "]";
    if (!box.size.allFinite() || !(box.size.minCoeff() > 0)) {
      throw std::invalid_argument(name + ": box sizes must be positive and finite (m)");
    }
    if (!box.X_WB.matrix().allFinite()) throw std::invalid_argument(name + ": pose not finite");
    internal::Obstacle ob;
    ob.name = name;
    ob.X_WO = box.X_WB;
    ob.X_OW = box.X_WB.inverse();
    ob.centre_W = box.X_WB.translation();
    ob.radius = 0.5 * box.size.norm();
    ob.parts.emplace_back(geometry::Box(box.size.x(), box.size.y(), box.size.z()));
    ob.part_X_OS.push_back(Isometry3d::Identity());
    ob.part_radius.push_back(ob.parts.back().bounding_radius());
    d.obstacles.push_back(std::move(ob));
  }

  // Hand geometry and motion bounds (as grasp_simulator.cpp computes them).
  const int n_links = hand.num_links();
  const int n_joints = hand.num_joints();
  d.links.resize(n_links);
  for (int l = 0; l < n_links; ++l) {
    auto& hl = d.links[l];
    for (const auto& s : hand.link(l).collision) {
      hl.shapes.push_back(geometry::ConvexOf(s));
      hl.X_LS.push_back(s.X_FS);
      hl.radius.push_back(hl.shapes.back().BoundingRadius());
      hl.extent =
          std::max(hl.extent, s.X_FS.translation().norm() + hl.shapes.back().BoundingRadius());
    }
  }
  d.ancestors.assign(n_links, {});
  for (int l = 0; l < n_links; ++l) {
    int j = hand.link(l).parent_joint;
    while (j >= 0) {
      d.ancestors[l].push_back(j);
      j = hand.link(hand.joint(j).parent_link).parent_joint;
    }
  }
  d.rho.assign(n_joints, std::vector<double>(n_links, 0.0));
  for (int l = 0; l < n_links; ++l) {
    const auto& anc = d.ancestors[l];
    double chain = d.links[l].extent;
    for (std::size_t i = 0; i < anc.size(); ++i) {
      if (i > 0) chain += hand.joint(anc[i - 1]).X_PJ.translation().norm();
      d.rho[anc[i]][l] = chain;
    }
    // Bound about H: the root joint's origin is fixed in H (its parent link is
    // fixed to the base, by induction over fixed chains of the link tree).
    double r = d.links[l].extent;
    if (!anc.empty()) {
      const int root = anc.back();
      const Isometry3d X_HJ =
          hands::ForwardKinematics(hand, VectorXd::Zero(n_joints))[hand.joint(root).parent_link] *
          hand.joint(root).X_PJ;
      r = X_HJ.translation().norm() + d.rho[root][l];
    } else {
      r = hands::ForwardKinematics(hand, VectorXd::Zero(n_joints))[l].translation().norm() +
          d.links[l].extent;
    }
    d.hand_radius = std::max(d.hand_radius, r);
  }
}

SceneChecker::~SceneChecker() = default;
SceneChecker::SceneChecker(SceneChecker&&) noexcept = default;
SceneChecker& SceneChecker::operator=(SceneChecker&&) noexcept = default;

const Scene& SceneChecker::scene() const { return data_->scene; }
const hands::HandModel& SceneChecker::hand() const { return data_->hand; }
int SceneChecker::num_obstacles() const { return static_cast<int>(data_->obstacles.size()); }
const std::string& SceneChecker::obstacle_name(int i) const { return data_->obstacles.at(i).name; }
double SceneChecker::hand_radius() const { return data_->hand_radius; }

double SceneChecker::ObstacleDistance(const Isometry3d& X_WH, const VectorXd& q) const {
  const auto& d = *data_;
  if (q.size() != d.hand.num_joints()) {
    throw std::invalid_argument("joint vector has " + std::to_string(q.size()) +
                                " entries, hand '" + d.hand.name() + "' has " +
                                std::to_string(d.hand.num_joints()) + " joints");
  }
  const auto X_HL = hands::ForwardKinematics(d.hand, q);
  int queries = 0;
  double best = kInf;
  for (int l = 0; l < d.hand.num_links(); ++l) {
    if (d.links[l].shapes.empty()) continue;
    for (int o = 0; o < num_obstacles(); ++o) {
      best = std::min(best, d.LinkDistance(l, X_WH * X_HL[l], o, &queries, /*exact=*/true));
    }
  }
  return best;
}

SweepResult SceneChecker::Check(const StoredGrasp& g) const {
  const auto& d = *data_;
  const int n_joints = d.hand.num_joints();
  if (g.q_preshape.size() != n_joints || g.q_final.size() != n_joints) {
    throw std::invalid_argument("stored grasp joint vectors must have " + std::to_string(n_joints) +
                                " entries (hand '" + d.hand.name() + "')");
  }
  if (!g.X_OH.matrix().allFinite() || !g.X_OH_pregrasp.matrix().allFinite() ||
      !g.q_preshape.allFinite() || !g.q_final.allFinite()) {
    throw std::invalid_argument("stored grasp pose or joints are not finite");
  }
  if (!(g.retract >= 0) || !std::isfinite(g.retract)) {
    throw std::invalid_argument("stored grasp retract must be finite and >= 0");
  }
  SweepResult result;
  const Isometry3d& X_WO = d.scene.objects[d.scene.target].X_WO;
  const Isometry3d X_WH_pre = X_WO * g.X_OH_pregrasp;
  const Isometry3d X_WH = X_WO * g.X_OH;
  const Vector3d dir_W = (X_WH * d.hand.X_HP()).linear().col(2);  // approach direction z_P
  // The wrist's path: p(t) = p_pre + t dir, from t = 0 to first contact.
  const Vector3d p_pre = X_WH_pre.translation();
  const double t_final = (X_WH.translation() - p_pre).dot(dir_W);
  const double t_contact = t_final + g.retract;
  const double t0 = std::min(0.0, t_final);
  const double t1 = std::max(t_contact, 0.0);
  // The translation starts from the pre-grasp pose with the final rotation
  // (the stored poses differ by a translation along z_P).
  Isometry3d X_WH_start = X_WH;
  X_WH_start.translation() = p_pre + (X_WH.translation() - p_pre - t_final * dir_W);

  if (d.scene.robot) {
    const auto& robot = *d.scene.robot;
    for (double t : {t0, t1, t_final}) {
      if ((X_WH_start.translation() + t * dir_W - robot.p_WBase).norm() > robot.reach) {
        result.verdict = SweepVerdict::kOutOfReach;
        return result;
      }
    }
  }
  // Broad phase: the whole hand in any configuration along the path.
  const Vector3d a = X_WH_start.translation() + t0 * dir_W;
  const Vector3d b = X_WH_start.translation() + t1 * dir_W;
  std::vector<int> near;
  for (int o = 0; o < num_obstacles(); ++o) {
    const auto& ob = d.obstacles[o];
    if (PointSegmentDistance(ob.centre_W, a, b) <= d.hand_radius + ob.radius) near.push_back(o);
  }
  if (near.empty()) return result;

  const auto X_HL_pre = hands::ForwardKinematics(d.hand, g.q_preshape);
  for (int o : near) {
    for (int l = 0; l < d.hand.num_links(); ++l) {
      if (d.links[l].shapes.empty()) continue;
      if (!d.TranslationClear(l, X_WH_start * X_HL_pre[l], dir_W, t0, t1, o,
                              &result.exact_queries)) {
        result.verdict = SweepVerdict::kCollision;
        result.obstacle = o;
        return result;
      }
    }
  }
  for (int o : near) {
    for (int l = 0; l < d.hand.num_links(); ++l) {
      if (d.links[l].shapes.empty()) continue;
      if (!d.ClosingClear(l, X_WH, g.q_preshape, g.q_final, o, &result.exact_queries)) {
        result.verdict = SweepVerdict::kCollision;
        result.obstacle = o;
        result.in_closing = true;
        return result;
      }
    }
  }
  return result;
}

Selection SelectApplicable(const std::vector<RankedGrasp>& ranked, int top, bool screen_all) {
  return SelectApplicable(
      static_cast<int>(ranked.size()),
      [&](int i, StoredGrasp* g) {
        *g = ranked[i].grasp;
        return ranked[i].checker;
      },
      top, screen_all);
}

SweepVerdict ApplicableSelector::Offer(const SceneChecker& checker, const StoredGrasp& grasp,
                                       int index) {
  if (sel_.collisions_by_obstacle.empty()) {
    sel_.collisions_by_obstacle.assign(checker.num_obstacles(), 0);
  }
  const SweepResult res = checker.Check(grasp);
  ++sel_.considered;
  switch (res.verdict) {
    case SweepVerdict::kApplicable:
      if (top_ < 0 || static_cast<int>(sel_.chosen.size()) < top_) sel_.chosen.push_back(index);
      break;
    case SweepVerdict::kCollision:
      ++sel_.collision;
      if (res.obstacle >= 0 &&
          res.obstacle < static_cast<int>(sel_.collisions_by_obstacle.size())) {
        ++sel_.collisions_by_obstacle[res.obstacle];
      }
      break;
    case SweepVerdict::kOutOfReach:
      ++sel_.out_of_reach;
      break;
  }
  return res.verdict;
}

Selection SelectApplicable(int count,
                           const std::function<const SceneChecker*(int, StoredGrasp*)>& candidate,
                           int top, bool screen_all) {
  ApplicableSelector selector(top, screen_all);
  StoredGrasp g;
  for (int i = 0; i < count && !selector.done(); ++i) {
    const SceneChecker* checker = candidate(i, &g);
    if (checker == nullptr) {
      throw std::invalid_argument("candidate " + std::to_string(i) + " has no scene checker");
    }
    selector.Offer(*checker, g, i);
  }
  return selector.selection();
}

}  // namespace graspx::planner
