// The simulate use case against the planner's simulator, its document, the
// mesh export and the checks of its request.
#include "graspx/experience/simulate.h"

#include <gtest/gtest.h>

#include "../test_util.h"
#include "graspx/hands/library.h"
#include "graspx/objects/library.h"
#include "graspx/planner/robustness.h"
#include "graspx/planner/scene.h"

namespace graspx::experience {
namespace {

SimulateRequest Side() {
  SimulateRequest r;
  r.object = {"rice_box", "primitive", "m"};
  r.hand = "barrett";
  r.grasp = "wrap";
  r.approach = {1.5707963267948966, 0, 0};
  r.pose = {0.5, 0.1, 0.3};
  return r;
}

TEST(Simulate, IsThePlannersSimulationPlacedOnTheTable) {
  const SimulateResult r = Simulate(Side());
  const objects::Object object = objects::LoadObject("rice_box", "primitive");
  const hands::HandModel& hand = hands::BuiltinHand("barrett");
  const planner::GraspSimulator sim(object, hand);
  planner::Approach a;
  a.theta = 1.5707963267948966;
  const planner::GraspOutcome direct = sim.Simulate(hand.FindGraspType("wrap"), a);
  EXPECT_EQ(r.outcome.status, direct.status);
  EXPECT_EQ(r.outcome.quality.epsilon_l1, direct.quality.epsilon_l1);
  const nlohmann::json doc = ToJson(r);
  EXPECT_EQ(doc["status"], planner::StatusName(direct.status));
  EXPECT_EQ(doc["mode"], "kinematic");
  EXPECT_EQ(doc["contacts"].size(), direct.contacts.size());
  // hand_pose is the palm frame in the world: X_WO * X_OH * X_HP.
  const Eigen::Isometry3d X_WP =
      planner::PlanarObjectPose(0.5, 0.1, 0.3, 0.0) * direct.X_OH * hand.X_HP();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(doc["hand_pose"]["position"][i].get<double>(), X_WP.translation()[i], 1e-12);
  }
  EXPECT_FALSE(doc.contains("sim_time"));
}

// A pose error is one trial of the robustness sweep: at the rotation
// tolerance that the planner's search finds (an independent path: its own
// executor and start poses) the grasp still holds, one step beyond it fails,
// and the translation part moves the start pose as E^-1 * X_BH.
TEST(Simulate, APoseErrorIsOneRobustnessTrial) {
  SimulateRequest q = Side();
  q.pose = {0.0, 0.0, 0.0};
  q.approach = {1.5707963267948966, 1.5707963267948966, 0.0};  // a force-closure side wrap
  const objects::Object object = objects::LoadObject("rice_box", "primitive");
  const hands::HandModel& hand = hands::BuiltinHand("barrett");
  const hands::GraspType& wrap = hand.FindGraspType("wrap");
  const planner::GraspSimulator sim(object, hand);
  planner::Approach a;
  a.theta = q.approach[0];
  a.phi = q.approach[1];
  planner::RobustGrasp tested;
  tested.X_BH_pregrasp = sim.PregraspPose(wrap, a);
  const std::vector<planner::RobustGrasp> grasps = {tested};
  const planner::GraspExecutor execute = planner::KinematicExecutor(sim, wrap, grasps);
  const double step = 0.02;
  const planner::RotationTolerance tol =
      planner::RotationErrorTolerance(0, tested, execute, step, 3.141592653589793);
  ASSERT_TRUE(tol.success_at_zero);
  ASSERT_LT(tol.positive, 3.0) << "the side wrap of the box must have a finite tolerance";
  q.pose_error = {0.0, 0.0, tol.positive};
  EXPECT_EQ(Simulate(q).outcome.status, planner::GraspStatus::kForceClosure);
  q.pose_error = {0.0, 0.0, tol.positive + step};
  const SimulateResult beyond = Simulate(q);
  EXPECT_NE(beyond.outcome.status, planner::GraspStatus::kForceClosure);
  EXPECT_EQ(ToJson(beyond)["pose_error"]["yaw"].get<double>(), tol.positive + step);
  // Zero error is the planned grasp; a translation shifts the start pose.
  q.pose_error = {0.0, 0.0, 0.0};
  EXPECT_EQ(Simulate(q).outcome.quality.epsilon_l1, sim.Simulate(wrap, a).quality.epsilon_l1);
  q.pose_error = {0.01, -0.02, 0.0};
  const planner::GraspOutcome shifted =
      sim.SimulateFrom(wrap, Eigen::Translation3d(-0.01, 0.02, 0.0) * tested.X_BH_pregrasp, 0.0);
  EXPECT_EQ(Simulate(q).outcome.quality.epsilon_l1, shifted.quality.epsilon_l1);
}

TEST(Simulate, PowerGraspsIgnoreTheRetractWithAWarning) {
  SimulateRequest q = Side();
  q.approach.push_back(0.01);
  std::vector<std::string> warnings;
  Reporter reporter;
  reporter.warn = [&](const std::string& w) { warnings.push_back(w); };
  const SimulateResult r = Simulate(q, reporter);
  EXPECT_EQ(r.approach.retract, 0.0);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("retract"), std::string::npos);
}

TEST(Simulate, ExportsTheSceneAtomically) {
  test::ScratchDir dir;
  SimulateRequest q = Side();
  q.export_path = (dir / "scene.obj").string();
  Simulate(q);
  EXPECT_GT(std::filesystem::file_size(dir / "scene.obj"), 1000u);
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
    EXPECT_EQ(e.path().filename().string().find(".graspx_tmp"), std::string::npos);
  }
  q.export_path = (dir / "scene.docx").string();
  EXPECT_INPUT_ERROR(Simulate(q), "--export", "unsupported format");
  q.export_path = (dir / "missing" / "scene.ply").string();
  EXPECT_INPUT_ERROR(Simulate(q), "--export", "does not exist");
}

TEST(Simulate, BadRequestsNameTheFlag) {
  struct Case {
    std::function<void(SimulateRequest*)> edit;
    std::string message;
  };
  const std::vector<Case> cases = {
      {[](SimulateRequest* r) {
         r->approach = {1, 2};
       },
       "--approach"},
      {[](SimulateRequest* r) {
         r->approach = {1, NAN, 0};
       },
       "--approach"},
      {[](SimulateRequest* r) {
         r->grasp = "precision_disc";
         r->approach = {0, 0, 0, -0.1};
       },
       "retract D must be >= 0"},
      {[](SimulateRequest* r) { r->grasp = "nope"; }, "nope"},
      {[](SimulateRequest* r) { r->log_path = "x.csv"; }, "--log needs --dynamic"},
      {[](SimulateRequest* r) { r->lift = true; }, "--lift needs --dynamic"},
      {[](SimulateRequest* r) { r->step = 0.0025; }, "--step needs --dynamic"},
      {[](SimulateRequest* r) {
         r->dynamic = true;
         r->step = 0.02;
       },
       "--step 0.02: must be in [0.0001, 0.01] s"},
      {[](SimulateRequest* r) { r->force = 0; }, "--force"},
      {[](SimulateRequest* r) { r->tolerance = 1; }, "--tolerance"},
      {[](SimulateRequest* r) { r->cone_edges = 100; }, "--cone-edges"},
      {[](SimulateRequest* r) { r->pose[1] = INFINITY; }, "--pose"},
      {[](SimulateRequest* r) { r->pose_error[2] = NAN; }, "--pose-error"},
      {[](SimulateRequest* r) { r->pose_error[0] = 11.0; }, "--pose-error"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.message);
    SimulateRequest q = Side();
    c.edit(&q);
    EXPECT_INPUT_ERROR(Simulate(q), c.message);
  }
}

TEST(Simulate, BadObjectFilesAreInputErrors) {
  test::ScratchDir dir;
  // An unknown material: the planner's friction table has no entry for it.
  const std::string wood = (dir / "wood.json").string();
  test::WriteFile(wood, R"({"name": "block", "material": "unobtainium", "primitives": [
      {"type": "box", "size": [0.06, 0.06, 0.1], "position": [0, 0, 0.05]}]})");
  SimulateRequest q = Side();
  q.object = {wood, "full", "m"};
  EXPECT_INPUT_ERROR(Simulate(q), "object 'block'", "unknown material 'unobtainium'");
  // A mesh file that is not a mesh.
  const std::string broken = (dir / "broken.stl").string();
  test::WriteFile(broken, "solid nothing\nendsolid nothing\n");
  q.object = {broken, "full", "m"};
  EXPECT_INPUT_ERROR(Simulate(q), "broken.stl");
}

}  // namespace
}  // namespace graspx::experience
