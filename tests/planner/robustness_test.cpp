// Pose-error robustness sweeps: error convention, random draws, round-robin
// bookkeeping and rotation tolerance (against synthetic executors with closed
// forms), and real kinematic sweeps over grasps simulated on a coarse grid.
#include "graspx/planner/robustness.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "graspx/geometry/shape.h"
#include "graspx/hands/library.h"
#include "graspx/objects/library.h"

namespace graspx::planner {
namespace {

using namespace graspx::geometry;  // NOLINT: shapes and meshes

using Eigen::Isometry3d;
using Eigen::Vector3d;

Isometry3d SomePregrasp(double x, double y, double z, double angle) {
  Isometry3d X = Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(angle, Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  X.translation() = Vector3d(x, y, z);
  return X;
}

// The yaw (rad) and planar offset of a start pose relative to the pregrasp
// pose it came from: X_start = E^-1 X_pre, so E = X_pre X_start^-1.
PlanarPoseError RecoverError(const Isometry3d& X_pre, const Isometry3d& X_start) {
  const Isometry3d E = X_pre * X_start.inverse();
  PlanarPoseError e;
  e.dx = E.translation().x();
  e.dy = E.translation().y();
  e.yaw = std::atan2(E.linear()(1, 0), E.linear()(0, 0));
  return e;
}

TEST(PoseError, TranslationMovesTheHandAgainstTheOffset) {
  const Isometry3d X_BH = SomePregrasp(0.1, -0.2, 0.3, 0.7);
  PlanarPoseError e;
  e.dx = 0.02;
  e.dy = -0.01;
  const Isometry3d X_OH = TrueStartPose(X_BH, e);
  // The object really stands (dx, dy) further: relative to it the hand is
  // (dx, dy) short, with the same orientation and height.
  EXPECT_NEAR((X_OH.translation() - (X_BH.translation() - Vector3d(0.02, -0.01, 0))).norm(), 0,
              1e-15);
  EXPECT_TRUE(X_OH.linear().isApprox(X_BH.linear(), 1e-15));
}

TEST(PoseError, RotationIsAboutTheVerticalAxisOfTheObject) {
  const Isometry3d X_BH = SomePregrasp(0.2, 0.0, 0.15, -1.1);
  PlanarPoseError e;
  e.yaw = 0.4;
  const Isometry3d X_OH = TrueStartPose(X_BH, e);
  // Closed form: the hand turns by -yaw about z_O through the origin of O.
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(-0.4, Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_TRUE(X_OH.linear().isApprox(Rz * X_BH.linear(), 1e-14));
  EXPECT_NEAR((X_OH.translation() - Rz * X_BH.translation()).norm(), 0, 1e-15);
  EXPECT_NEAR(X_OH.translation().z(), 0.15, 1e-15);  // height above the table kept
  EXPECT_NEAR(X_OH.translation().norm(), X_BH.translation().norm(), 1e-15);
  // E X_OH_start = X_BH for a combined error.
  e.dx = -0.03;
  e.dy = 0.05;
  EXPECT_TRUE((PoseErrorTransform(e) * TrueStartPose(X_BH, e)).isApprox(X_BH, 1e-14));
  const PlanarPoseError back = RecoverError(X_BH, TrueStartPose(X_BH, e));
  EXPECT_NEAR(back.dx, e.dx, 1e-14);
  EXPECT_NEAR(back.dy, e.dy, 1e-14);
  EXPECT_NEAR(back.yaw, e.yaw, 1e-14);
}

TEST(DrawDirections, FollowsTheStandardGeneratorAndMapping) {
  // The C++ standard fixes the 10000th output of a default-seeded
  // std::mt19937_64 (seed 5489): 9981545732273789042.
  const std::vector<double> a = DrawDirections(5489, 10000);
  ASSERT_EQ(a.size(), 10000u);
  const double expect =
      2 * M_PI * static_cast<double>(9981545732273789042ull >> 11) * std::ldexp(1.0, -53);
  EXPECT_EQ(a[9999], expect);
  for (double v : a) {
    EXPECT_GE(v, 0.0);
    EXPECT_LT(v, 2 * M_PI);
  }
  // Same seed, same draws; prefix property; another seed differs.
  EXPECT_EQ(DrawDirections(7, 50), DrawDirections(7, 50));
  const auto longer = DrawDirections(7, 80);
  EXPECT_TRUE(std::equal(longer.begin(), longer.begin() + 50, DrawDirections(7, 50).begin()));
  EXPECT_NE(DrawDirections(7, 50), DrawDirections(8, 50));
  // Roughly uniform: the mean direction of 10000 draws is near the origin.
  double c = 0, s = 0;
  for (double v : a) {
    c += std::cos(v);
    s += std::sin(v);
  }
  EXPECT_LT(std::hypot(c, s) / a.size(), 0.03);
}

// Synthetic executor: grasp g succeeds iff the hand's planar offset from its
// pregrasp is at most radius[g] and the yaw error within [-neg[g], pos[g]].
struct SyntheticExecutor {
  std::vector<RobustGrasp> grasps;
  std::vector<double> radius, pos, neg;
  ExecutionResult operator()(int g, const Isometry3d& X_start) const {
    const PlanarPoseError e = RecoverError(grasps[g].X_BH_pregrasp, X_start);
    const bool ok = std::hypot(e.dx, e.dy) <= radius[g] + 1e-12 && e.yaw <= pos[g] + 1e-12 &&
                    e.yaw >= -neg[g] - 1e-12;
    return {ok, ok ? "force_closure" : "no_force_closure"};
  }
};

SyntheticExecutor ThreeGrasps() {
  SyntheticExecutor s;
  for (int g = 0; g < 3; ++g) s.grasps.push_back({SomePregrasp(0.1 * g, 0.2, 0.1, g), 0.0});
  s.radius = {0.015, 0.025, 0.5};
  s.pos = {0.30, 0.5, M_PI};
  s.neg = {0.30, 0.1, M_PI};
  return s;
}

TEST(EvaluateRobustness, CountsMatchAClosedFormExecutor) {
  const SyntheticExecutor s = ThreeGrasps();
  RobustnessOptions o;
  o.errors = {0.0, 0.01, 0.02, 0.03};
  o.trials = 10;
  const RobustnessReport r = EvaluateRobustness(s.grasps, s, o);
  ASSERT_EQ(r.levels.size(), 4u);
  ASSERT_EQ(r.trials.size(), 40u);
  // Round robin: trials 0..9 use grasps 0,1,2,0,1,2,... -> 4, 3, 3 trials per level.
  const int per_grasp[3] = {4, 3, 3};
  // Grasp 0 holds up to 1.5 cm, grasp 1 up to 2.5 cm, grasp 2 always.
  const int expect[4] = {10, 10, 6, 3};
  for (int l = 0; l < 4; ++l) {
    EXPECT_EQ(r.levels[l].error, o.errors[l]);
    EXPECT_EQ(r.levels[l].trials, 10);
    EXPECT_EQ(r.levels[l].successes, expect[l]) << l;
    EXPECT_DOUBLE_EQ(r.levels[l].success_rate, expect[l] / 10.0);
  }
  for (int g = 0; g < 3; ++g) EXPECT_EQ(r.grasps[g].trials, 4 * per_grasp[g]);
  EXPECT_EQ(r.grasps[0].successes, 8);
  EXPECT_EQ(r.grasps[1].successes, 9);
  EXPECT_EQ(r.grasps[2].successes, 12);
  EXPECT_DOUBLE_EQ(r.grasps[1].success_rate, 0.75);
  // Every trial: its error has the level's length in the drawn direction,
  // the same direction for trial t at every level.
  const auto alpha = DrawDirections(o.seed, o.trials);
  for (const TrialResult& t : r.trials) {
    EXPECT_EQ(t.grasp, t.trial % 3);
    EXPECT_EQ(t.direction, alpha[t.trial]);
    EXPECT_NEAR(std::hypot(t.error.dx, t.error.dy), o.errors[t.level], 1e-15);
    if (o.errors[t.level] > 0) {
      EXPECT_NEAR(std::atan2(t.error.dy, t.error.dx), std::remainder(alpha[t.trial], 2 * M_PI),
                  1e-12);
    }
    EXPECT_EQ(t.error.yaw, 0.0);
  }
  EXPECT_FALSE(r.grasps[0].rotation_tested);
}

TEST(EvaluateRobustness, RotationToleranceIsTheFirstFailureOnEachSide) {
  const SyntheticExecutor s = ThreeGrasps();
  RobustnessOptions o;
  o.errors = {0.0};
  o.trials = 3;
  o.rotations = true;
  o.rotation_step = M_PI / 180;
  for (int threads : {1, 3}) {
    o.threads = threads;
    const RobustnessReport r = EvaluateRobustness(s.grasps, s, o);
    const double step = o.rotation_step;
    // Grasp 0: +-0.30 rad -> 17 steps (17 deg = 0.2967 rad; 18 deg = 0.314 fails).
    EXPECT_NEAR(r.grasps[0].rotation.positive, 17 * step, 1e-12);
    EXPECT_NEAR(r.grasps[0].rotation.negative, 17 * step, 1e-12);
    EXPECT_NEAR(r.grasps[0].rotation.tolerance, 17 * step, 1e-12);
    // Grasp 1: asymmetric, +0.5 (28 deg) and -0.1 (5 deg): tolerance the smaller.
    EXPECT_NEAR(r.grasps[1].rotation.positive, 28 * step, 1e-12);
    EXPECT_NEAR(r.grasps[1].rotation.negative, 5 * step, 1e-12);
    EXPECT_NEAR(r.grasps[1].rotation.tolerance, 5 * step, 1e-12);
    // Grasp 2 tolerates any rotation: exactly pi.
    EXPECT_EQ(r.grasps[2].rotation.tolerance, M_PI);
    for (int g = 0; g < 3; ++g) {
      EXPECT_TRUE(r.grasps[g].rotation_tested);
      EXPECT_TRUE(r.grasps[g].rotation.success_at_zero);
      // Same as the sequential search, evaluations included.
      const RotationTolerance seq =
          RotationErrorTolerance(g, s.grasps[g], s, o.rotation_step, o.max_rotation);
      EXPECT_EQ(seq.positive, r.grasps[g].rotation.positive);
      EXPECT_EQ(seq.negative, r.grasps[g].rotation.negative);
      EXPECT_EQ(seq.evaluations, r.grasps[g].rotation.evaluations);
    }
    // Sequential evaluation count of grasp 0: 1 at zero + (17 + 1) per side.
    EXPECT_EQ(r.grasps[0].rotation.evaluations, 1 + 2 * 18);
    EXPECT_EQ(r.grasps[2].rotation.evaluations, 1 + 2 * 180);
  }
}

TEST(EvaluateRobustness, RotationSearchStopsAtTheFirstFailureEvenIfLaterAnglesHold) {
  // Fails only in a yaw window [0.195, 0.25]: the tolerance stops below it.
  auto execute = [](int, const Isometry3d& X) {
    const double yaw = RecoverError(Isometry3d::Identity(), X).yaw;
    const bool ok = !(yaw >= 0.195 && yaw <= 0.25);
    return ExecutionResult{ok, ok ? "force_closure" : "no_force_closure"};
  };
  const RotationTolerance r = RotationErrorTolerance(0, {}, execute, 0.01, M_PI);
  EXPECT_NEAR(r.positive, 0.19, 1e-12);
  EXPECT_EQ(r.negative, M_PI);
  EXPECT_NEAR(r.tolerance, 0.19, 1e-12);
  // A grasp that fails at zero has tolerance 0.
  auto never = [](int, const Isometry3d&) { return ExecutionResult{false, "no_contact"}; };
  const RotationTolerance z = RotationErrorTolerance(0, {}, never, 0.01, M_PI);
  EXPECT_FALSE(z.success_at_zero);
  EXPECT_EQ(z.tolerance, 0.0);
  EXPECT_EQ(z.evaluations, 1);
  // A step that does not divide the maximum: the last angle is the maximum.
  auto always = [](int, const Isometry3d&) { return ExecutionResult{true, "force_closure"}; };
  EXPECT_EQ(RotationErrorTolerance(0, {}, always, 0.3, 1.0).tolerance, 1.0);
}

TEST(EvaluateRobustness, RejectsBadOptions) {
  const SyntheticExecutor s = ThreeGrasps();
  RobustnessOptions o;
  o.errors = {0.0, 0.01};
  o.trials = 5;
  EXPECT_NO_THROW(EvaluateRobustness(s.grasps, s, o));
  EXPECT_THROW(EvaluateRobustness({}, s, o), std::invalid_argument);
  auto bad = o;
  bad.errors = {};
  EXPECT_THROW(EvaluateRobustness(s.grasps, s, bad), std::invalid_argument);
  bad = o;
  bad.errors = {0.01, -0.01};
  EXPECT_THROW(EvaluateRobustness(s.grasps, s, bad), std::invalid_argument);
  bad.errors = {NAN};
  EXPECT_THROW(EvaluateRobustness(s.grasps, s, bad), std::invalid_argument);
  bad = o;
  bad.trials = 0;
  EXPECT_THROW(EvaluateRobustness(s.grasps, s, bad), std::invalid_argument);
  bad = o;
  bad.threads = 0;
  EXPECT_THROW(EvaluateRobustness(s.grasps, s, bad), std::invalid_argument);
  bad = o;
  bad.rotations = true;
  bad.rotation_step = 0;
  EXPECT_THROW(EvaluateRobustness(s.grasps, s, bad), std::invalid_argument);
  bad.rotation_step = 0.1;
  bad.max_rotation = 4.0;
  EXPECT_THROW(EvaluateRobustness(s.grasps, s, bad), std::invalid_argument);
  // An executor's exception reaches the caller, from any thread.
  auto throwing = [](int g, const Isometry3d&) -> ExecutionResult {
    if (g == 1) throw std::runtime_error("boom");
    return {true, "force_closure"};
  };
  o.threads = 2;
  EXPECT_THROW(EvaluateRobustness(s.grasps, throwing, o), std::runtime_error);
}

// --- Real kinematic sweeps --------------------------------------------------

objects::Object MakeObject(const std::vector<geometry::Shape>& prims, const std::string& name) {
  objects::Object::Spec spec;
  spec.name = name;
  spec.model = "primitive";
  spec.density = 500;
  spec.material = "plastic";
  return objects::Object::FromPrimitives(prims, spec);
}

// The force-closure grasps of a coarse grid, as a database would store them
// (pre-grasp pose and retract), best epsilon first.
std::vector<RobustGrasp> ForceClosureGrasps(const GraspSimulator& sim, const std::string& type,
                                            const std::string& grid, int max_count) {
  const auto& gt = sim.hand().FindGraspType(type);
  const bool precision = gt.kind == hands::GraspType::Kind::kPrecision;
  std::vector<std::pair<double, RobustGrasp>> found;
  for (const Approach& a : ApproachGrid::Parse(grid, precision).All()) {
    const GraspOutcome out = sim.Simulate(gt, a);
    if (out.status == GraspStatus::kForceClosure) {
      found.push_back({out.quality.epsilon_l1, {out.X_OH_pregrasp, a.retract}});
    }
  }
  std::stable_sort(found.begin(), found.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<RobustGrasp> grasps;
  for (int i = 0; i < static_cast<int>(found.size()) && i < max_count; ++i) {
    grasps.push_back(found[i].second);
  }
  return grasps;
}

class KinematicSweep : public ::testing::Test {
 protected:
  const hands::HandModel& barrett = hands::BuiltinHand("barrett");
  const hands::GraspType& wrap = barrett.FindGraspType("wrap");
};

TEST_F(KinematicSweep, CylinderZeroErrorReproducesLargeErrorFailsAndThreadsAgree) {
  const objects::Object can = MakeObject(
      {geometry::Cylinder(0.035, 0.20, Isometry3d(Eigen::Translation3d(0, 0, 0.10)))}, "can");
  const GraspSimulator sim(can, barrett);
  const std::vector<RobustGrasp> grasps = ForceClosureGrasps(sim, "wrap", "5x6x3", 6);
  ASSERT_GE(grasps.size(), 3u);
  const GraspExecutor execute = KinematicExecutor(sim, wrap, grasps);
  RobustnessOptions o;
  o.errors = {0.0, 0.01, 0.03, 0.20};
  o.trials = 12;
  o.seed = 3;
  const RobustnessReport r1 = EvaluateRobustness(grasps, execute, o);
  // Error 0: the same simulator from the stored pre-grasp pose reproduces
  // every stored force-closure grasp.
  EXPECT_EQ(r1.levels[0].successes, 12);
  EXPECT_EQ(r1.levels[0].success_rate, 1.0);
  // 20 cm off a 3.5 cm can: the hand misses it every time.
  EXPECT_EQ(r1.levels[3].successes, 0);
  EXPECT_LE(r1.levels[3].success_rate, r1.levels[2].success_rate);
  // Trial outcomes cross-checked against direct simulation.
  for (const TrialResult& t : r1.trials) {
    if (t.trial % 4 != 0) continue;
    const GraspOutcome out = sim.SimulateFrom(
        wrap, TrueStartPose(grasps[t.grasp].X_BH_pregrasp, t.error), grasps[t.grasp].retract);
    EXPECT_EQ(out.status == GraspStatus::kForceClosure, t.result.success);
    EXPECT_EQ(StatusName(out.status), t.result.status);
  }
  // Determinism across thread counts.
  o.threads = 3;
  const RobustnessReport r3 = EvaluateRobustness(grasps, execute, o);
  ASSERT_EQ(r1.trials.size(), r3.trials.size());
  for (std::size_t i = 0; i < r1.trials.size(); ++i) {
    EXPECT_EQ(r1.trials[i].result.status, r3.trials[i].result.status);
    EXPECT_EQ(r1.trials[i].direction, r3.trials[i].direction);
  }
  for (std::size_t l = 0; l < r1.levels.size(); ++l) {
    EXPECT_EQ(r1.levels[l].successes, r3.levels[l].successes);
  }
  // Another seed draws other directions.
  o.seed = 4;
  const RobustnessReport r4 = EvaluateRobustness(grasps, execute, o);
  int differ = 0;
  for (std::size_t i = 0; i < r1.trials.size(); ++i) {
    differ += r1.trials[i].direction != r4.trials[i].direction;
  }
  EXPECT_EQ(differ, static_cast<int>(r1.trials.size()));
}

TEST_F(KinematicSweep, SymmetricObjectsTolerateAnyRotation) {
  // A cylinder standing on its axis and the orange's primitive, a sphere
  // (both Barrett wrap; fingers that touch the table while closing stop there,
  // as in GraspIt!'s autoGrasp): a yaw error about the vertical axis
  // through the object's centre changes nothing, so a grasp holds at every
  // angle up to pi.
  const objects::Object can = MakeObject(
      {geometry::Cylinder(0.035, 0.20, Isometry3d(Eigen::Translation3d(0, 0, 0.10)))}, "can");
  const objects::Object orange = objects::LoadObject("orange", "primitive");
  struct Case {
    const objects::Object* object;
    std::string hand, grasp, grid;
  };
  for (const Case& c :
       {Case{&can, "barrett", "wrap", "5x4x3"}, Case{&orange, "barrett", "wrap", "9x6x3"}}) {
    const hands::HandModel& hand = hands::BuiltinHand(c.hand);
    const GraspSimulator sim(*c.object, hand);
    std::vector<RobustGrasp> grasps = ForceClosureGrasps(sim, c.grasp, c.grid, 2);
    ASSERT_EQ(grasps.size(), 2u) << c.object->name();
    const GraspExecutor execute = KinematicExecutor(sim, hand.FindGraspType(c.grasp), grasps);
    RobustnessOptions o;
    o.errors = {0.0};
    o.trials = 2;
    o.rotations = true;
    o.rotation_step = M_PI / 36;  // 5 degrees keeps the test short
    o.threads = 2;
    const RobustnessReport r = EvaluateRobustness(grasps, execute, o);
    for (int g = 0; g < 2; ++g) {
      EXPECT_TRUE(r.grasps[g].rotation.success_at_zero) << c.object->name();
      EXPECT_EQ(r.grasps[g].rotation.tolerance, M_PI) << c.object->name();
    }
    EXPECT_EQ(r.levels[0].success_rate, 1.0);
  }
}

TEST_F(KinematicSweep, BoxRotationToleranceIsWhereTheSimulatorFirstFails) {
  // Not symmetric: the tolerance found must agree with direct simulation at
  // the tolerance and one step beyond.
  const objects::Object box = MakeObject(
      {geometry::Box(0.05, 0.16, 0.20, Isometry3d(Eigen::Translation3d(0, 0, 0.10)))}, "box");
  const GraspSimulator sim(box, barrett);
  std::vector<RobustGrasp> grasps = ForceClosureGrasps(sim, "wrap", "5x4x3", 3);
  ASSERT_FALSE(grasps.empty());
  const GraspExecutor execute = KinematicExecutor(sim, wrap, grasps);
  const double step = M_PI / 18;
  for (int g = 0; g < static_cast<int>(grasps.size()); ++g) {
    const RotationTolerance t = RotationErrorTolerance(g, grasps[g], execute, step, M_PI);
    for (int sign : {+1, -1}) {
      const double tol = sign > 0 ? t.positive : t.negative;
      for (double yaw = step; yaw <= tol + 1e-9; yaw += step) {
        PlanarPoseError e;
        e.yaw = sign * yaw;
        EXPECT_EQ(sim.SimulateFrom(wrap, TrueStartPose(grasps[g].X_BH_pregrasp, e), 0).status,
                  GraspStatus::kForceClosure);
      }
      if (tol < M_PI - 1e-9) {
        PlanarPoseError e;
        e.yaw = sign * (tol + step);
        EXPECT_NE(sim.SimulateFrom(wrap, TrueStartPose(grasps[g].X_BH_pregrasp, e), 0).status,
                  GraspStatus::kForceClosure);
      }
    }
  }
}

}  // namespace
}  // namespace graspx::planner
