// The query use case on a small database: alone on the table the answer is
// the best stored rows; obstacles reject; documents and errors.
#include "graspx/experience/query.h"

#include <cmath>

#include <gtest/gtest.h>

#include "../test_util.h"
#include "graspx/database/experience_db.h"
#include "graspx/experience/build.h"
#include "graspx/planner/scene.h"

namespace graspx::experience {
namespace {

using nlohmann::json;

class Query : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::ScratchDir;
    BuildRequest b;
    b.db = Db();
    b.jobs = {{"rice_box", "primitive", "m", "barrett", "wrap", "5x8x4"}};
    RunBuild(b);
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string Db() { return (*dir_ / "q.db").string(); }
  static json Scene(double x, double y, double yaw) {
    return {{"objects", {{{"name", "rice_box"}, {"model", "primitive"}, {"pose", {x, y, yaw}}}}},
            {"target", "rice_box"},
            {"hand", "barrett"},
            {"grasp", "wrap"}};
  }
  static QueryRequest Request(const json& scene) {
    QueryRequest q;
    q.db = Db();
    q.scene_json = scene;
    return q;
  }
  static test::ScratchDir* dir_;
};
test::ScratchDir* Query::dir_ = nullptr;

TEST_F(Query, AloneTheAnswersAreTheBestStoredRows) {
  QueryRequest q = Request(Scene(0.6, 0.1, 0.4));
  q.top = 3;
  const QueryResult r = RunQuery(q);
  // Independent: the best force-closure rows straight from the database.
  const auto db = database::ExperienceDb::Open(Db(), database::OpenMode::kReadOnly);
  database::GraspFilter f;
  f.force_closure_only = true;
  f.order_by = "epsilon_l1";
  f.limit = 3;
  const auto best = db.LoadGrasps(f);
  ASSERT_EQ(r.grasps.size(), best.size());
  for (std::size_t i = 0; i < best.size(); ++i) {
    EXPECT_EQ(r.grasps[i].record.key, best[i].key);
    EXPECT_EQ(r.grasps[i].quality, best[i].epsilon_l1);
    const Eigen::Isometry3d X_WO = planner::PlanarObjectPose(0.6, 0.1, 0.4, 0.0);
    EXPECT_TRUE(r.grasps[i].X_WH.isApprox(X_WO * best[i].X_OH, 1e-12));
  }
  EXPECT_EQ(r.metric, "epsilon_l1");
  EXPECT_EQ(r.collision, 0);
  EXPECT_EQ(r.stored, db.CountGrasps());
  const json doc = ToJson(r);
  EXPECT_EQ(doc["grasps"].size(), best.size());
  EXPECT_EQ(doc["grasps"][0]["grid_index"][0], best[0].key.i_theta);
  EXPECT_EQ(doc["rejected"]["not_force_closure"], r.not_force_closure);
  EXPECT_EQ(doc["searched"][0]["stored"], r.stored);
  EXPECT_FALSE(doc.contains("export"));
}

TEST_F(Query, AWallRejectsGraspsAndEveryCandidateIsCountedWithAll) {
  json scene = Scene(0.6, 0.0, 0.0);
  scene["obstacles"] = {{{"box", {0.3, 0.3, 0.02}}, {"position", {0.6, 0.0, 0.3}}}};  // a lid
  QueryRequest q = Request(scene);
  q.all = true;
  q.top = 1000000;  // every applicable grasp is returned
  const QueryResult r = RunQuery(q);
  EXPECT_TRUE(r.exhaustive);
  EXPECT_EQ(r.considered, r.candidates);
  EXPECT_GT(r.collision, 0);
  const long long applicable = static_cast<long long>(r.grasps.size());
  EXPECT_EQ(r.collision + r.out_of_reach + applicable, r.candidates);
  ASSERT_EQ(r.collisions_by_obstacle.size(), 1u);
  EXPECT_EQ(r.collisions_by_obstacle[0].second, r.collision);
  // With --top 5 and --all: the same exact counts, the five best of them.
  q.top = 5;
  const QueryResult five = RunQuery(q);
  EXPECT_EQ(five.collision, r.collision);
  EXPECT_EQ(five.considered, r.candidates);
  ASSERT_EQ(five.grasps.size(), std::min<std::size_t>(5, r.grasps.size()));
  for (std::size_t i = 0; i < five.grasps.size(); ++i) {
    EXPECT_EQ(five.grasps[i].record.key, r.grasps[i].record.key);
  }
}

TEST_F(Query, ErrorsAndWarnings) {
  json s = Scene(0.6, 0, 0);
  s["grasp"] = "pinch";
  EXPECT_INPUT_ERROR(RunQuery(Request(s)), "grasp", "pinch");
  QueryRequest q = Request(Scene(0.6, 0, 0));
  q.rank = "fast";
  EXPECT_INPUT_ERROR(RunQuery(q), "--rank");
  q = Request(Scene(0.6, 0, 0));
  q.human = "Sixth Finger";
  EXPECT_INPUT_ERROR(RunQuery(q), "Sixth Finger");
  q = Request(Scene(0.6, 0, 0));
  q.db = (*dir_ / "none.db").string();
  EXPECT_INPUT_ERROR(RunQuery(q), "none.db");
  // A target with no rows: an empty answer and a warning.
  json mug = Scene(0.6, 0, 0);
  mug["objects"][0]["name"] = "mug";
  mug["target"] = "mug";
  std::vector<std::string> warnings;
  Reporter reporter;
  reporter.warn = [&](const std::string& w) { warnings.push_back(w); };
  const QueryResult r = RunQuery(Request(mug), reporter);
  EXPECT_TRUE(r.grasps.empty());
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("no kinematic grasps of 'mug'"), std::string::npos);
}

}  // namespace
}  // namespace graspx::experience
