// The build use case: rows independent of threads and chunks and equal to
// the planner's own simulation, resume and idempotence, stop requests, and
// nothing written for bad input.
#include "graspx/experience/build.h"

#include <atomic>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "../test_util.h"
#include "graspx/database/experience_db.h"
#include "graspx/hands/library.h"
#include "graspx/objects/library.h"
#include "graspx/planner/grasp_simulator.h"

namespace graspx::experience {
namespace {

namespace fs = std::filesystem;
using test::ScratchDir;

BuildRequest SmallBuild(const fs::path& db) {
  BuildRequest r;
  r.db = db.string();
  r.jobs = {{"bottle", "primitive", "m", "barrett", "all", "3x4x2x2"}};
  r.threads = 1;
  return r;
}

std::vector<database::GraspRecord> Rows(const fs::path& db) {
  const auto d = database::ExperienceDb::Open(db, database::OpenMode::kReadOnly);
  database::GraspFilter f;
  f.order_by = "key";
  f.with_contacts = true;
  return d.LoadGrasps(f);
}

/// Everything but the compute time.
void ExpectSameRows(const std::vector<database::GraspRecord>& a,
                    const std::vector<database::GraspRecord>& b) {
  ASSERT_EQ(a.size(), b.size());
  auto same = [](double x, double y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
  for (std::size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(a[i].key, b[i].key);
    EXPECT_EQ(a[i].status, b[i].status);
    EXPECT_TRUE(same(a[i].epsilon_l1, b[i].epsilon_l1));
    EXPECT_TRUE(same(a[i].volume_l1, b[i].volume_l1));
    EXPECT_TRUE(a[i].X_OH.matrix() == b[i].X_OH.matrix());
    EXPECT_EQ(a[i].joints, b[i].joints);
    EXPECT_EQ(a[i].contacts.size(), b[i].contacts.size());
  }
}

TEST(Build, RowsDoNotDependOnThreadsChunksOrBatches) {
  ScratchDir dir;
  BuildRequest one = SmallBuild(dir / "one.db");
  const BuildSummary s1 = RunBuild(one);
  BuildRequest many = SmallBuild(dir / "many.db");
  many.threads = 3;
  many.chunk = 1;
  many.batch = 3;
  const BuildSummary s2 = RunBuild(many);
  const long long n = 3 * 4 * 2 + 2 * (3 * 4 * 2 * 2);  // wrap + two precision types
  EXPECT_EQ(s1.evaluated, n);
  EXPECT_EQ(s1.added, n);
  EXPECT_EQ(s1.rows, n);
  EXPECT_EQ(s2.evaluated, n);
  EXPECT_EQ(s1.status, s2.status);
  EXPECT_FALSE(s1.stopped);
  ExpectSameRows(Rows(dir / "one.db"), Rows(dir / "many.db"));
  const nlohmann::json doc = ToJson(s2);
  EXPECT_EQ(doc["evaluated"], n);
  EXPECT_EQ(doc["builds"].size(), 3u);
  EXPECT_EQ(doc["builds"][0]["approaches"], 24);
  long long sum = 0;
  for (const auto& [name, count] : doc["status"].items()) {
    EXPECT_EQ(doc[name], count);
    sum += count.get<long long>();
  }
  EXPECT_EQ(sum, n);
}

TEST(Build, RowsAreThePlannersOwnSimulation) {
  ScratchDir dir;
  BuildRequest r = SmallBuild(dir / "g.db");
  r.jobs[0].grasp = "wrap";
  r.metrics = "both";
  RunBuild(r);
  const objects::Object object = objects::LoadObject("bottle", "primitive");
  const hands::HandModel& hand = hands::BuiltinHand("barrett");
  const planner::GraspSimulator sim(object, hand);
  const planner::ApproachGrid grid = planner::ApproachGrid::Parse("3x4x2", false);
  const auto rows = Rows(dir / "g.db");
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(grid.size()));
  for (const auto& row : rows) {
    const planner::Approach a =
        grid.at(row.key.i_theta, row.key.i_phi, row.key.i_psi, row.key.i_retract);
    const planner::GraspOutcome out = sim.Simulate(hand.FindGraspType("wrap"), a);
    EXPECT_EQ(row.status, planner::StatusName(out.status));
    EXPECT_EQ(row.contacts.size(), out.contacts.size());
    if (!row.contacts.empty() && row.status != "table_collision") {
      EXPECT_DOUBLE_EQ(row.epsilon_l1, out.quality.epsilon_l1);
    }
  }
}

TEST(Build, SecondRunAddsNothing) {
  ScratchDir dir;
  const BuildRequest r = SmallBuild(dir / "g.db");
  const BuildSummary first = RunBuild(r);
  const BuildSummary again = RunBuild(r);
  EXPECT_EQ(again.evaluated, 0);
  EXPECT_EQ(again.added, 0);
  EXPECT_EQ(again.skipped, first.added);
  EXPECT_EQ(again.rows, first.rows);
}

TEST(Build, StopRequestEndsBetweenChunksAndTheRerunCompletes) {
  ScratchDir dir;
  // Barrett, grid 3x4x2x2: wrap (power) 3 * 4 * 2, two_finger_thumb and
  // precision_disc (precision) 3 * 4 * 2 * 2 each.
  const long long total = 3 * 4 * 2 + 2 * (3 * 4 * 2 * 2);
  BuildRequest r = SmallBuild(dir / "stop.db");
  r.threads = 2;
  r.chunk = 1;
  r.batch = 1;
  std::atomic<bool> stop{false};
  r.stop = &stop;
  Reporter reporter;
  reporter.progress = [&](const Progress&) { stop = true; };  // after the first chunk
  const BuildSummary stopped = RunBuild(r, reporter);
  EXPECT_TRUE(stopped.stopped);
  EXPECT_TRUE(ToJson(stopped)["stopped"].get<bool>());
  EXPECT_GT(stopped.rows, 0);
  EXPECT_LT(stopped.rows, total);
  EXPECT_EQ(stopped.rows, stopped.added);
  stop = false;
  const BuildSummary rest = RunBuild(r);
  EXPECT_FALSE(rest.stopped);
  EXPECT_EQ(rest.skipped, stopped.rows);
  EXPECT_EQ(rest.rows, total);
  EXPECT_EQ(RunBuild(SmallBuild(dir / "clean.db")).rows, total);
  ExpectSameRows(Rows(dir / "stop.db"), Rows(dir / "clean.db"));
}

// The retract variants of a precision direction share one approach and its
// compute time, in whole nanoseconds (stored as an integer, as a single
// row's steady_clock time is).
TEST(Build, SharedComputeTimesAreWholeNanoseconds) {
  ScratchDir dir;
  BuildRequest r = SmallBuild(dir / "precision.db");
  r.jobs = {{"bottle", "primitive", "m", "barrett", "precision_disc", "3x4x2x4"}};
  RunBuild(r);
  const auto rows = Rows(dir / "precision.db");
  ASSERT_EQ(rows.size(), 3u * 4 * 2 * 4);
  for (const auto& row : rows) {
    EXPECT_GT(row.sim_seconds, 0.0);
    EXPECT_EQ(static_cast<double>(std::llround(row.sim_seconds * 1e9)) / 1e9, row.sim_seconds);
  }
}

/// An open box (no top), 60 x 60 x 80 mm: its load warns.
std::string OpenBoxObj() {
  std::string s;
  for (double z : {0.0, 0.08})
    for (auto [x, y] : {std::pair{-0.03, -0.03}, {0.03, -0.03}, {0.03, 0.03}, {-0.03, 0.03}})
      s += "v " + std::to_string(x) + " " + std::to_string(y) + " " + std::to_string(z) + "\n";
  return s +
         "f 1 3 2\nf 1 4 3\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\n"
         "f 4 1 5\nf 4 5 8\n";
}

TEST(Build, AnObjectNamedForTwoHandsIsLoadedOnceAndActsAsTwoLoads) {
  ScratchDir dir;
  const std::string mesh = (dir / "open.obj").string();
  test::WriteFile(mesh, OpenBoxObj());
  BuildRequest both = SmallBuild(dir / "both.db");
  both.jobs = {{mesh, "full", "m", "barrett", "wrap", "2x3x2"},
               {mesh, "full", "m", "robonaut", "thumb_wrap", "2x3x2"}};
  std::vector<std::string> warnings;
  Reporter reporter;
  reporter.warn = [&](const std::string& w) { warnings.push_back(w); };
  EXPECT_EQ(RunBuild(both, reporter).rows, 2 * 2 * 3 * 2);
  // One load's warnings (the mesh is open), not two loads'.
  ASSERT_FALSE(warnings.empty());
  std::vector<std::string> once;
  BuildRequest alone = SmallBuild(dir / "alone.db");
  alone.jobs = {both.jobs[1]};
  reporter.warn = [&](const std::string& w) { once.push_back(w); };
  RunBuild(alone, reporter);
  EXPECT_EQ(warnings, once);
  // The second job's rows are those of a build of it alone.
  std::vector<database::GraspRecord> robonaut;
  for (const auto& r : Rows(dir / "both.db"))
    if (r.key.hand == "robonaut") robonaut.push_back(r);
  ExpectSameRows(robonaut, Rows(dir / "alone.db"));
}

TEST(Build, BadInputThrowsInputErrorAndWritesNothing) {
  ScratchDir dir;
  const fs::path db = dir / "bad.db";
  struct Case {
    std::function<void(BuildRequest*)> edit;
    std::string message;
  };
  const std::vector<Case> cases = {
      {[](BuildRequest* r) { r->jobs[0].grasp = "pinch"; }, "pinch"},
      {[](BuildRequest* r) { r->jobs[0].object = "teapot"; }, "teapot"},
      {[](BuildRequest* r) { r->jobs[0].hand = "octopus"; }, "octopus"},
      {[](BuildRequest* r) { r->jobs[0].grid = "3x4"; }, "--grid"},
      {[](BuildRequest* r) { r->threads = -1; }, "--threads"},
      {[](BuildRequest* r) { r->batch = 0; }, "--batch"},
      {[](BuildRequest* r) { r->tolerance = 0; }, "--tolerance"},
      {[](BuildRequest* r) { r->cone_edges = 2; }, "--cone-edges"},
      {[](BuildRequest* r) { r->metrics = "fancy"; }, "--metrics"},
      {[](BuildRequest* r) { r->chunk = -1; }, "--chunk"},
      {[](BuildRequest* r) { r->jobs.clear(); }, "nothing to build"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.message);
    BuildRequest r = SmallBuild(db);
    c.edit(&r);
    EXPECT_INPUT_ERROR(RunBuild(r), c.message);
    EXPECT_FALSE(fs::exists(db));
  }
}

}  // namespace
}  // namespace graspx::experience
