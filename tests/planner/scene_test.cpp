// Tests of the scene applicability checker (planner/scene.h), against stored
// grasps produced by the real kinematic simulator and against brute-force
// point sampling of the hand's collision shapes.
#include "graspx/planner/scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "graspx/hands/kinematics.h"
#include "graspx/hands/library.h"
#include "graspx/objects/library.h"
#include "graspx/planner/approach.h"
#include "graspx/planner/grasp_simulator.h"

namespace graspx::planner {
namespace {

using namespace graspx::geometry;  // NOLINT: shapes and meshes

using Eigen::Isometry3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

/// Stored force-closure grasps of an object, best epsilon first (a small
/// in-memory "database" from the real simulator over a coarse grid).
struct Experience {
  objects::Object object;
  const hands::HandModel* hand = nullptr;
  const hands::GraspType* grasp = nullptr;
  std::vector<StoredGrasp> grasps;
  std::vector<double> epsilon;
  std::vector<Approach> approaches;
};

Experience MakeExperience(const std::string& object, const std::string& hand_name,
                          const std::string& grasp_name, const std::string& grid_spec) {
  Experience e{objects::LoadObject(object), &hands::BuiltinHand(hand_name), nullptr, {}, {}, {}};
  e.grasp = &e.hand->FindGraspType(grasp_name);
  const GraspSimulator sim(e.object, *e.hand);
  const bool precision = e.grasp->kind == hands::GraspType::Kind::kPrecision;
  const ApproachGrid grid = ApproachGrid::Parse(grid_spec, precision);
  const VectorXd q_pre =
      hands::JointPositions(*e.hand, hands::ClampDofs(*e.hand, e.grasp->preshape));
  struct Row {
    double eps;
    StoredGrasp g;
    Approach a;
  };
  std::vector<Row> rows;
  for (const Approach& a : grid.All()) {
    const GraspOutcome out = sim.Simulate(*e.grasp, a);
    if (out.status != GraspStatus::kForceClosure) continue;
    rows.push_back(
        {out.quality.epsilon_l1, {out.X_OH_pregrasp, out.X_OH, a.retract, q_pre, out.joints}, a});
  }
  std::stable_sort(rows.begin(), rows.end(),
                   [](const Row& a, const Row& b) { return a.eps > b.eps; });
  for (const auto& r : rows) {
    e.grasps.push_back(r.g);
    e.epsilon.push_back(r.eps);
    e.approaches.push_back(r.a);
  }
  return e;
}

const Experience& RiceBoxWrap() {
  static const Experience e = MakeExperience("rice_box", "barrett", "wrap", "5x8x3");
  return e;
}

Scene TargetOnly(const Experience& e, double x, double y, double yaw) {
  Scene s;
  s.objects.push_back({"target", e.object, PlanarObjectPose(x, y, yaw, 0.0)});
  s.target = 0;
  return s;
}

std::vector<RankedGrasp> Ranked(const SceneChecker& checker, const Experience& e) {
  std::vector<RankedGrasp> r;
  for (const auto& g : e.grasps) r.push_back({&checker, g});
  return r;
}

// --- Brute force: points sampled inside every hand collision shape. --------
std::vector<std::pair<int, Vector3d>> HandSamples(const hands::HandModel& hand, double step) {
  std::vector<std::pair<int, Vector3d>> pts;  // (link, p_L)
  for (int l = 0; l < hand.num_links(); ++l) {
    for (const auto& s : hand.link(l).collision) {
      Vector3d half = Vector3d::Zero();
      switch (s.kind) {
        case geometry::ShapeKind::kBox:
          half = 0.5 * s.size;
          break;
        case geometry::ShapeKind::kCylinder:
          half = Vector3d(s.size.x(), s.size.x(), 0.5 * s.size.z());
          break;
        case geometry::ShapeKind::kSphere:
          half = Vector3d::Constant(s.size.x());
          break;
        case geometry::ShapeKind::kCapsule:
          half = Vector3d(s.size.x(), s.size.x(), 0.5 * s.size.z() + s.size.x());
          break;
        case geometry::ShapeKind::kCone:
        case geometry::ShapeKind::kTube:
          ADD_FAILURE() << "hand links have no cones or tubes";
          break;
      }
      const Eigen::Vector3i n = (2 * half / step).array().ceil().cast<int>().max(1);
      for (int i = 0; i <= n.x(); ++i) {
        for (int j = 0; j <= n.y(); ++j) {
          for (int k = 0; k <= n.z(); ++k) {
            const Vector3d p = -half + Vector3d(2 * half.x() * i / n.x(), 2 * half.y() * j / n.y(),
                                                2 * half.z() * k / n.z());
            // Depth of p inside the shape (negative outside). Only points of
            // a shell one step thick are kept: a convex link meets a box
            // deeper than a step only if some of its surface does.
            double depth = (half - p.cwiseAbs()).minCoeff();
            const double r = s.size.x();
            switch (s.kind) {
              case geometry::ShapeKind::kBox:
                break;
              case geometry::ShapeKind::kCylinder:
                depth = std::min(r - std::hypot(p.x(), p.y()), half.z() - std::abs(p.z()));
                break;
              case geometry::ShapeKind::kSphere:
                depth = r - p.norm();
                break;
              case geometry::ShapeKind::kCapsule: {
                const double h = 0.5 * s.size.z();
                depth = r - (p - Vector3d(0, 0, std::clamp(p.z(), -h, h))).norm();
                break;
              }
              default:
                break;
            }
            if (depth >= -1e-12 && depth <= step) pts.emplace_back(l, s.X_FS * p);
          }
        }
      }
    }
  }
  return pts;
}

/// Signed distance of p to an axis-aligned box of half extents h centred at c (negative inside).
double BoxSignedDistance(const Vector3d& p_B, const Vector3d& half) {
  const Vector3d q = p_B.cwiseAbs() - half;
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

/// Smallest signed distance between the sampled hand and a box along the
/// whole motion of a stored grasp (translation sampled every `dt`, closing
/// on a grid of step `ds` of the joint box between preshape and final).
double BruteForceMotionDistance(const Experience& e, const Scene& scene, const StoredGrasp& g,
                                const SceneBox& box, double dt, double ds) {
  static const auto samples = HandSamples(*e.hand, 0.002);
  const Isometry3d X_WO = scene.objects[scene.target].X_WO;
  const Isometry3d X_WH = X_WO * g.X_OH;
  const Isometry3d X_WH_pre = X_WO * g.X_OH_pregrasp;
  const Vector3d dir = (X_WH * e.hand->X_HP()).linear().col(2);
  const Isometry3d X_BW = box.X_WB.inverse();
  const Vector3d half = 0.5 * box.size;
  double best = std::numeric_limits<double>::infinity();
  auto at = [&](const Isometry3d& X_WHt, const VectorXd& q) {
    const auto X_HL = hands::ForwardKinematics(*e.hand, q);
    for (const auto& [l, p_L] : samples) {
      best = std::min(best, BoxSignedDistance(X_BW * (X_WHt * X_HL[l] * p_L), half));
    }
  };
  const double t_final = (X_WH.translation() - X_WH_pre.translation()).dot(dir);
  const double t_contact = t_final + g.retract;
  for (double t = 0; t <= t_contact + 1e-12; t += dt) {
    Isometry3d X = X_WH_pre;
    X.translation() += t * dir;
    at(X, g.q_preshape);
  }
  // Closing: every joint anywhere between its preshape and final value
  // (any timing between joints), per link over a grid of its moving
  // ancestor joints with `1 / ds` intervals each.
  const int n = static_cast<int>(std::lround(1.0 / ds));
  for (int l = 0; l < e.hand->num_links(); ++l) {
    std::vector<int> moving;
    for (int j = e.hand->link(l).parent_joint; j >= 0;
         j = e.hand->link(e.hand->joint(j).parent_link).parent_joint) {
      if (g.q_final(j) != g.q_preshape(j)) moving.push_back(j);
    }
    std::vector<int> idx(moving.size(), 0);
    for (;;) {
      VectorXd q = g.q_preshape;
      for (std::size_t m = 0; m < moving.size(); ++m) {
        const int j = moving[m];
        q(j) += (g.q_final(j) - g.q_preshape(j)) * idx[m] / n;
      }
      const Isometry3d X_WL = X_WH * hands::ForwardKinematics(*e.hand, q)[l];
      for (const auto& [link, p_L] : samples) {
        if (link == l) best = std::min(best, BoxSignedDistance(X_BW * (X_WL * p_L), half));
      }
      std::size_t m = 0;
      while (m < idx.size() && ++idx[m] > n) idx[m++] = 0;
      if (m == idx.size()) break;
    }
  }
  return best;
}

TEST(Scene, PlanarObjectPose) {
  const Isometry3d X = PlanarObjectPose(0.5, -0.2, M_PI / 2, 0.7);
  EXPECT_NEAR((X * Vector3d(1, 0, 0) - Vector3d(0.5, 0.8, 0.7)).norm(), 0, 1e-12);
}

TEST(Scene, AloneTheBestStoredGraspIsApplicable) {
  const Experience& e = RiceBoxWrap();
  ASSERT_GT(e.grasps.size(), 5u);
  Scene scene = TargetOnly(e, 0.6, 0.0, 0.3);
  // Far away objects (2 m) do not matter either.
  scene.objects.push_back({"far", objects::LoadObject("mug"), PlanarObjectPose(2.6, 0, 0, 0)});
  scene.boxes.push_back({Vector3d(0.1, 0.1, 0.1), Isometry3d(Eigen::Translation3d(0, -2, 0.05))});
  const SceneChecker checker(scene, *e.hand);
  EXPECT_EQ(checker.num_obstacles(), 2);
  const Selection sel = SelectApplicable(Ranked(checker, e), 3, false);
  ASSERT_EQ(sel.chosen.size(), 3u);
  EXPECT_EQ(sel.chosen[0], 0);
  EXPECT_EQ(sel.chosen[1], 1);
  EXPECT_EQ(sel.chosen[2], 2);
  EXPECT_EQ(sel.considered, 3);
  EXPECT_EQ(sel.collision, 0);
  // Screening everything: every stored grasp is applicable.
  const Selection all = SelectApplicable(Ranked(checker, e), -1, true);
  EXPECT_EQ(all.chosen.size(), e.grasps.size());
  EXPECT_EQ(all.considered, static_cast<long long>(e.grasps.size()));
}

/// Every grasp accepted beside `wall` keeps the brute-force sampled hand out
/// of it; every rejected one really comes within a few millimetres.
void ExpectWallRespected(const Experience& e, const Scene& scene, const SceneBox& wall, double ds) {
  const SceneChecker checker(scene, *e.hand);
  const Selection sel = SelectApplicable(Ranked(checker, e), -1, true);
  EXPECT_GT(sel.collision, 0);
  EXPECT_GT(sel.chosen.size(), 0u);
  EXPECT_EQ(sel.collision + static_cast<long long>(sel.chosen.size()),
            static_cast<long long>(e.grasps.size()));
  std::vector<bool> applicable(e.grasps.size(), false);
  for (int i : sel.chosen) applicable[i] = true;
  for (std::size_t i = 0; i < e.grasps.size(); ++i) {
    const double d = BruteForceMotionDistance(e, scene, e.grasps[i], wall, 0.002, ds);
    if (applicable[i]) {
      EXPECT_GE(d, 0.0) << "grasp " << i << " passes through the wall";
    } else {
      // Rejected: the sampled hand really comes close (sampling resolution
      // 2 mm in space, so within a few mm) or into the wall.
      EXPECT_LT(d, 0.004) << "grasp " << i << " rejected but clear by " << d;
    }
  }
}

TEST(Scene, NoGraspComesThroughAWall) {
  const Experience& e = RiceBoxWrap();
  Scene scene = TargetOnly(e, 0.6, 0.0, 0.0);
  // A 4 cm wall 3 cm beside the box's +y face.
  const double y_face = e.object.bbox_max().y();
  SceneBox wall{Vector3d(0.6, 0.04, 0.4),
                Isometry3d(Eigen::Translation3d(0.6, y_face + 0.03 + 0.02, 0.2))};
  scene.boxes.push_back(wall);
  ExpectWallRespected(e, scene, wall, 0.05);
  // The grasps from the wall's side (approach direction towards -y) are gone.
  const SceneChecker checker(scene, *e.hand);
  for (int i : SelectApplicable(Ranked(checker, e), -1, true).chosen) {
    const Approach& a = e.approaches[i];
    const Vector3d u = ApproachDirection(a.theta, a.phi);
    EXPECT_LT(u.y(), 0.9) << "an approach straight through the wall was accepted";
  }
}

TEST(Scene, RobonautBesideAWall) {
  static const Experience e = MakeExperience("bottle", "robonaut", "thumb_wrap", "5x8x3");
  ASSERT_GT(e.grasps.size(), 3u);
  Scene scene = TargetOnly(e, 0.5, 0.0, 0.0);
  SceneBox wall{Vector3d(0.5, 0.04, 0.4), Isometry3d(Eigen::Translation3d(0.5, -0.18, 0.2))};
  scene.boxes.push_back(wall);
  ExpectWallRespected(e, scene, wall, 0.125);  // 4 moving joints per finger: 9^4 configurations
}

TEST(Scene, ObstacleDistanceIsACertifiedLowerBound) {
  const Experience& e = RiceBoxWrap();
  Scene scene = TargetOnly(e, 0.0, 0.0, 0.0);
  const SceneBox box{Vector3d(0.1, 0.2, 0.3), PlanarObjectPose(0.3, 0.05, 0.4, 0.15)};
  scene.boxes.push_back(box);
  const SceneChecker checker(scene, *e.hand);
  const auto samples = HandSamples(*e.hand, 0.002);
  for (std::size_t i = 0; i < std::min<std::size_t>(e.grasps.size(), 8); ++i) {
    const StoredGrasp& g = e.grasps[i];
    const Isometry3d X_WH = scene.objects[0].X_WO * g.X_OH;
    const double d = checker.ObstacleDistance(X_WH, g.q_final);
    const auto X_HL = hands::ForwardKinematics(*e.hand, g.q_final);
    double brute = std::numeric_limits<double>::infinity();
    for (const auto& [l, p_L] : samples) {
      brute = std::min(
          brute, BoxSignedDistance(box.X_WB.inverse() * (X_WH * X_HL[l] * p_L), 0.5 * box.size));
    }
    ASSERT_GT(brute, 0.0);
    EXPECT_LE(d, brute + 1e-9);
    EXPECT_GE(d, brute - 0.003);  // samples are 2 mm apart
  }
}

TEST(Scene, RotatingTheTargetRotatesTheAnswer) {
  const Experience& e = RiceBoxWrap();
  const Vector3d c(0.6, 0.0, 0.0);
  auto solve = [&](double yaw) {
    Scene scene = TargetOnly(e, c.x(), c.y(), yaw);
    // A wall fixed to the target's frame (it turns with the target).
    const Isometry3d X_WO = scene.objects[0].X_WO;
    scene.boxes.push_back(
        {Vector3d(0.5, 0.04, 0.4),
         X_WO * Isometry3d(Eigen::Translation3d(0, e.object.bbox_max().y() + 0.05, 0.2))});
    const SceneChecker checker(scene, *e.hand);
    const Selection sel = SelectApplicable(Ranked(checker, e), 3, false);
    std::vector<Isometry3d> X;
    for (int i : sel.chosen) X.push_back(X_WO * e.grasps[i].X_OH);
    return std::make_pair(sel.chosen, X);
  };
  const auto [idx0, X0] = solve(0.0);
  ASSERT_EQ(idx0.size(), 3u);
  EXPECT_NE(idx0, (std::vector<int>{0, 1, 2})) << "the wall should remove some best grasps";
  for (double yaw : {0.7, 2.0, -2.5}) {
    const auto [idx, X] = solve(yaw);
    EXPECT_EQ(idx, idx0) << "yaw " << yaw;
    ASSERT_EQ(X.size(), X0.size());
    const Isometry3d R = Eigen::Translation3d(c) * Eigen::AngleAxisd(yaw, Vector3d::UnitZ()) *
                         Eigen::Translation3d(-c);
    for (std::size_t k = 0; k < X.size(); ++k) {
      EXPECT_LT(((R * X0[k]).matrix() - X[k].matrix()).norm(), 1e-9);
    }
  }
}

TEST(Scene, ReachIsTheWristDistanceFromTheBase) {
  const Experience& e = RiceBoxWrap();
  Scene scene = TargetOnly(e, 0.6, 0.0, 0.0);
  const StoredGrasp& g = e.grasps[0];
  const Isometry3d X_WO = scene.objects[0].X_WO;
  const double d_pre = (X_WO * g.X_OH_pregrasp).translation().norm();
  const double d_fin = (X_WO * g.X_OH).translation().norm();
  const double need = std::max(d_pre, d_fin);
  scene.robot = RobotReach{Vector3d::Zero(), need + 1e-6};
  EXPECT_EQ(SceneChecker(scene, *e.hand).Check(g).verdict, SweepVerdict::kApplicable);
  scene.robot = RobotReach{Vector3d::Zero(), need - 1e-6};
  EXPECT_EQ(SceneChecker(scene, *e.hand).Check(g).verdict, SweepVerdict::kOutOfReach);
  scene.robot = RobotReach{Vector3d::Zero(), 0.1};
  const Selection sel = SelectApplicable(Ranked(SceneChecker(scene, *e.hand), e), 5, false);
  EXPECT_TRUE(sel.chosen.empty());
  EXPECT_EQ(sel.out_of_reach, static_cast<long long>(e.grasps.size()));
}

TEST(Scene, NeighbourObjectBlocksAndTargetIsIgnored) {
  const Experience& e = RiceBoxWrap();
  Scene scene = TargetOnly(e, 0.6, 0.0, 0.0);
  // The same box again, right beside the target along +x (4 cm gap).
  const double dx = e.object.bbox_max().x() - e.object.bbox_min().x() + 0.04;
  scene.objects.push_back({"neighbour", e.object, PlanarObjectPose(0.6 + dx, 0.0, 0.0, 0.0)});
  const SceneChecker checker(scene, *e.hand);
  EXPECT_EQ(checker.num_obstacles(), 1);
  EXPECT_EQ(checker.obstacle_name(0), "objects[1] neighbour");
  const Selection sel = SelectApplicable(Ranked(checker, e), -1, true);
  EXPECT_GT(sel.collision, 0);
  EXPECT_EQ(sel.collisions_by_obstacle.at(0), sel.collision);
  for (int i : sel.chosen) {
    const Vector3d u = ApproachDirection(e.approaches[i].theta, e.approaches[i].phi);
    EXPECT_LT(u.x(), 0.95) << "approach from the neighbour's side accepted";
  }
}

TEST(Scene, BadInputThrows) {
  const Experience& e = RiceBoxWrap();
  Scene scene = TargetOnly(e, 0, 0, 0);
  scene.target = 3;
  EXPECT_THROW(SceneChecker(scene, *e.hand), std::invalid_argument);
  scene.target = 0;
  scene.boxes.push_back({Vector3d(0.1, -0.1, 0.1), Isometry3d::Identity()});
  EXPECT_THROW(SceneChecker(scene, *e.hand), std::invalid_argument);
  scene.boxes.clear();
  const SceneChecker checker(scene, *e.hand);
  StoredGrasp g = e.grasps[0];
  g.q_final.resize(2);
  EXPECT_THROW(checker.Check(g), std::invalid_argument);
  g = e.grasps[0];
  g.retract = -1;
  EXPECT_THROW(checker.Check(g), std::invalid_argument);
  EXPECT_THROW(SelectApplicable({RankedGrasp{nullptr, e.grasps[0]}}, 1, false),
               std::invalid_argument);
}

}  // namespace
}  // namespace graspx::planner
