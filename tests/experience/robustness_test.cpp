// The robustness use case on a small database: zero error reproduces the
// stored grasps, stored robustness, CSV and SVG reports, request checks.
#include "graspx/experience/robustness.h"

#include <gtest/gtest.h>

#include "../test_util.h"
#include "graspx/database/experience_db.h"
#include "graspx/experience/build.h"

namespace graspx::experience {
namespace {

class Robustness : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::ScratchDir;
    BuildRequest b;
    b.db = (*dir_ / "r.db").string();
    b.jobs = {{"rice_box", "primitive", "m", "barrett", "wrap", "5x8x4"}};
    RunBuild(b);
  }
  static void TearDownTestSuite() { delete dir_; }
  static RobustnessRequest Request() {
    RobustnessRequest q;
    q.db = (*dir_ / "r.db").string();
    q.object = {"rice_box", "primitive", "m"};
    q.hand = "barrett";
    q.grasp = "wrap";
    q.top = 4;
    q.errors = {0.0, 0.05};
    q.trials = 8;
    q.threads = 2;
    return q;
  }
  static test::ScratchDir* dir_;
};
test::ScratchDir* Robustness::dir_ = nullptr;

TEST_F(Robustness, ZeroErrorReproducesTheStoredGraspsAndRatesAreStored) {
  RobustnessRequest q = Request();
  q.csv = (*dir_ / "r.csv").string();
  q.svg = (*dir_ / "r.svg").string();
  const RobustnessResult r = RunRobustness(q);
  ASSERT_EQ(r.records.size(), 4u);
  ASSERT_EQ(r.report.levels.size(), 2u);
  EXPECT_EQ(r.report.levels[0].successes, r.report.levels[0].trials);  // stored force closures
  EXPECT_EQ(r.stored, 4);
  const auto db = database::ExperienceDb::Open(q.db, database::OpenMode::kReadOnly);
  for (std::size_t g = 0; g < r.records.size(); ++g) {
    EXPECT_EQ(db.FindGrasp(r.records[g].key)->robustness, r.report.grasps[g].success_rate);
  }
  const nlohmann::json doc = ToJson(r);
  EXPECT_EQ(doc["tested_grasps"], 4);
  EXPECT_EQ(doc["levels"][0]["statuses"]["force_closure"], 8);
  EXPECT_EQ(doc["metric"], "epsilon_l1");
  EXPECT_FALSE(doc.contains("rotation_tolerance"));
  const std::string csv = test::ReadFile(q.csv);
  EXPECT_EQ(csv, RobustnessCsv(r));
  EXPECT_EQ(csv.rfind("row,error,", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 2 + 4);
  EXPECT_NE(test::ReadFile(q.svg).find("<polyline"), std::string::npos);
}

TEST_F(Robustness, SameResultForAnyThreadCountAndNoStore) {
  RobustnessRequest q = Request();
  q.store = false;
  q.threads = 1;
  q.rotations = true;
  q.rotation_step = 0.1;
  const RobustnessResult one = RunRobustness(q);
  q.threads = 3;
  const RobustnessResult three = RunRobustness(q);
  EXPECT_EQ(one.stored, 0);
  nlohmann::json a = ToJson(one), b = ToJson(three);
  for (auto* d : {&a, &b}) {
    d->erase("seconds");
    d->erase("threads");
  }
  EXPECT_EQ(a, b);
  EXPECT_TRUE(a.contains("rotation_tolerance"));
}

TEST_F(Robustness, RequestsAreChecked) {
  struct Case {
    std::function<void(RobustnessRequest*)> edit;
    std::string message;
  };
  const std::vector<Case> cases = {
      {[](RobustnessRequest* r) { r->errors = {}; }, "--errors: empty list"},
      {[](RobustnessRequest* r) {
         r->errors = {0, -0.01};
       },
       "is negative"},
      {[](RobustnessRequest* r) { r->errors = {11}; }, "larger than 10 m"},
      {[](RobustnessRequest* r) { r->trials = 0; }, "--trials 0"},
      {[](RobustnessRequest* r) { r->top = 0; }, "--top 0"},
      {[](RobustnessRequest* r) { r->threads = 2000; }, "--threads 2000"},
      {[](RobustnessRequest* r) { r->seed = -1; }, "--seed"},
      {[](RobustnessRequest* r) { r->max_rotation = 4; }, "--max-rotation"},
      {[](RobustnessRequest* r) { r->rotation_step = 0; }, "--rotation-step"},
      {[](RobustnessRequest* r) { r->lift = true; }, "--lift needs --dynamic"},
      {[](RobustnessRequest* r) { r->csv = "/no/such/dir/x.csv"; }, "--csv"},
      {[](RobustnessRequest* r) { r->db = "/no/such.db"; }, "--db '/no/such.db': no such file"},
      {[](RobustnessRequest* r) { r->object.object = "mug"; }, "no stored force-closure"},
      {[](RobustnessRequest* r) { r->grasp = "pinch"; }, "pinch"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.message);
    RobustnessRequest q = Request();
    q.store = false;
    c.edit(&q);
    EXPECT_INPUT_ERROR(RunRobustness(q), c.message);
  }
}

}  // namespace
}  // namespace graspx::experience
