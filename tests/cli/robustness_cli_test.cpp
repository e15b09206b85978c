// `graspx robustness`: JSON contract, zero-error reproduction of the stored
// grasps, failure at large errors, determinism across thread counts, seeds,
// rotation tolerance of a symmetric object, plan-on-primitive/execute-on-full,
// robustness stored in the database, CSV/SVG files and bad input.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "../test_util.h"
#include "graspx/database/experience_db.h"

namespace graspx {
namespace {

using nlohmann::json;
using test::RunGraspx;
using test::ScratchDir;

/// One coarse kinematic build per (object, model, hand, grasp) in a shared
/// scratch database, made once for the whole suite with `graspx build`.
class RobustnessCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir();
    db_ = (*dir_ / "exp.db").string();
    for (const char* spec : {"--object orange --model primitive --hand barrett --grasp wrap",
                             "--object rice_box --model primitive --hand barrett --grasp wrap",
                             "--object bottle --model primitive --hand barrett --grasp wrap"}) {
      const auto r = RunGraspx("build --db " + db_ + " " + spec + " --grid 9x6x3 --quiet");
      ASSERT_EQ(r.exit_code, 0) << spec << "\n" << r.err;
    }
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static json RunJson(const std::string& args) {
    const auto r = RunGraspx("robustness --db " + db_ + " " + args + " --json");
    EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.err;
    if (r.exit_code != 0) return json();
    return json::parse(r.out);
  }
  static ScratchDir* dir_;
  static std::string db_;
};
ScratchDir* RobustnessCli::dir_ = nullptr;
std::string RobustnessCli::db_;

long long ForceClosureCount(const std::string& db, const std::string& object,
                            const std::string& model) {
  const auto d = database::ExperienceDb::Open(db, database::OpenMode::kReadOnly);
  database::GraspFilter f;
  f.object = object;
  f.model = model;
  f.hand = "barrett";
  f.grasp = "wrap";
  f.mode = "kinematic";
  f.force_closure_only = true;
  return d.CountGrasps(f);
}

TEST_F(RobustnessCli, LevelsZeroErrorReproducesAndLargeErrorFails) {
  const json doc = RunJson(
      "--object rice_box --model primitive --hand barrett --grasp wrap --top 5 "
      "--errors 0,0.01,0.2 --trials 10 --no-store");
  ASSERT_TRUE(doc.is_object());
  ASSERT_EQ(doc["levels"].size(), 3u);
  const long long fc = ForceClosureCount(db_, "rice_box", "primitive");
  ASSERT_GT(fc, 0);
  EXPECT_EQ(doc["tested_grasps"].get<long long>(), std::min<long long>(fc, 5));
  for (const auto& l : doc["levels"]) {
    EXPECT_EQ(l["trials"], 10);
    EXPECT_NEAR(l["success_rate"].get<double>(), l["successes"].get<int>() / 10.0, 1e-12);
  }
  EXPECT_EQ(doc["levels"][0]["error"].get<double>(), 0.0);
  EXPECT_EQ(doc["levels"][0]["success_rate"].get<double>(), 1.0);  // same simulator
  EXPECT_EQ(doc["levels"][2]["success_rate"].get<double>(), 0.0);  // 20 cm off
  EXPECT_FALSE(doc.contains("rotation_tolerance"));
  EXPECT_FALSE(doc.contains("trial_details"));
  for (const auto& l : doc["levels"]) {
    int sum = 0;
    for (const auto& [status, n] : l["statuses"].items()) sum += n.get<int>();
    EXPECT_EQ(sum, 10);
    EXPECT_EQ(l["statuses"].value("force_closure", 0), l["successes"].get<int>());
  }
  // --details lists every trial: round-robin ranks, offsets of the level's
  // length in the same direction at every level.
  const json det = RunJson(
      "--object rice_box --model primitive --hand barrett --grasp wrap --top 5 "
      "--errors 0,0.01,0.2 --trials 10 --no-store --details");
  ASSERT_EQ(det["trial_details"].size(), 30u);
  EXPECT_EQ(det["levels"], doc["levels"]);
  for (const auto& t : det["trial_details"]) {
    const int k = doc["tested_grasps"].get<int>();
    EXPECT_EQ(t["rank"].get<int>(), t["trial"].get<int>() % k);
    EXPECT_NEAR(std::hypot(t["dx"].get<double>(), t["dy"].get<double>()), t["error"].get<double>(),
                1e-12);
    const json& same = det["trial_details"][t["trial"].get<int>()];  // level 0
    EXPECT_EQ(t["direction"], same["direction"]);
  }
  // Per-grasp details: trials round-robin, ranked best first.
  int total = 0;
  double prev = 1e300;
  for (const auto& g : doc["grasps"]) {
    total += g["trials"].get<int>();
    EXPECT_LE(g["quality"].get<double>(), prev);
    prev = g["quality"].get<double>();
  }
  EXPECT_EQ(total, 30);
}

TEST_F(RobustnessCli, DeterministicAcrossThreadsAndSeedsMatter) {
  const std::string base =
      "--object bottle --model primitive --hand barrett --grasp wrap --top 6 "
      "--errors 0.01,0.02,0.03,0.5 --trials 24 --rotations --rotation-step 0.05 --no-store";
  const json a = RunJson(base + " --threads 1");
  const json b = RunJson(base + " --threads 3");
  ASSERT_TRUE(a.is_object() && b.is_object());
  EXPECT_EQ(a["levels"], b["levels"]);
  EXPECT_EQ(a["grasps"], b["grasps"]);  // rotation tolerances included
  EXPECT_EQ(a["rotation_tolerance"], b["rotation_tolerance"]);
  // The bottle is symmetric about its axis: any rotation is tolerated.
  EXPECT_NEAR(a["rotation_tolerance"].get<double>(), M_PI, 1e-12);
  // 50 cm off (beyond the flat hand's 30 cm span): no grasp holds.
  EXPECT_EQ(a["levels"][3]["successes"], 0);
  EXPECT_LE(a["levels"][3]["success_rate"].get<double>(),
            a["levels"][2]["success_rate"].get<double>());
  const json c = RunJson(base + " --threads 2 --seed 1");
  EXPECT_EQ(a["levels"], c["levels"]);  // the default seed is 1
  // Another seed changes the drawn directions and so, in general, the
  // per-grasp outcomes; the counts stay within [0, trials].
  const json d = RunJson(base + " --seed 99");
  ASSERT_TRUE(d.is_object());
  EXPECT_EQ(d["seed"], 99);
  for (const auto& l : d["levels"]) {
    EXPECT_GE(l["successes"].get<int>(), 0);
    EXPECT_LE(l["successes"].get<int>(), 24);
  }
}

TEST_F(RobustnessCli, OrangeToleratesAnyRotation) {
  const json doc = RunJson(
      "--object orange --model primitive --hand barrett --grasp wrap --top 2 --errors 0 "
      "--trials 2 --rotations --rotation-step 0.1745329251994 --no-store");
  ASSERT_TRUE(doc.is_object());
  EXPECT_NEAR(doc["rotation_tolerance"].get<double>(), M_PI, 1e-12);
  for (const auto& g : doc["grasps"]) {
    EXPECT_NEAR(g["rotation_tolerance"].get<double>(), M_PI, 1e-12);
    EXPECT_TRUE(g["success_at_zero_rotation"].get<bool>());
  }
}

TEST_F(RobustnessCli, StoresRobustnessWritesCsvAndSvg) {
  ScratchDir out;
  const std::string db = (out / "copy.db").string();
  std::filesystem::copy_file(db_, db);
  const std::string csv = (out / "levels.csv").string();
  const std::string svg = (out / "chart.svg").string();
  const auto r = RunGraspx("robustness --db " + db +
                           " --object bottle --model primitive --hand barrett --grasp wrap "
                           "--top 3 --errors 0,0.02 --trials 6 --rotations --rotation-step 0.2 "
                           "--csv " +
                           csv + " --svg " + svg + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  EXPECT_TRUE(doc.contains("rotation_tolerance"));
  EXPECT_EQ(doc["stored"], 3);
  // The database ranks these grasps by their stored success rate now.
  const auto d = database::ExperienceDb::Open(db, database::OpenMode::kReadOnly);
  database::GraspFilter f;
  f.object = "bottle";
  f.model = "primitive";
  f.hand = "barrett";
  f.grasp = "wrap";
  f.order_by = "robustness";
  f.limit = 3;
  const auto rows = d.LoadGrasps(f);
  ASSERT_EQ(rows.size(), 3u);
  for (const auto& row : rows) {
    ASSERT_TRUE(row.robustness.has_value());
    bool found = false;
    for (const auto& g : doc["grasps"]) {
      if (g["i_theta"] == row.key.i_theta && g["i_phi"] == row.key.i_phi &&
          g["i_psi"] == row.key.i_psi) {
        EXPECT_DOUBLE_EQ(*row.robustness, g["success_rate"].get<double>());
        found = true;
      }
    }
    EXPECT_TRUE(found);
  }
  // CSV: a header, one row per level, one per grasp.
  const std::string text = test::ReadFile(csv);
  EXPECT_EQ(text.rfind("row,error,", 0), 0u);
  int level_rows = 0, grasp_rows = 0;
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line)) {
    level_rows += line.rfind("level,", 0) == 0;
    grasp_rows += line.rfind("grasp,", 0) == 0;
  }
  EXPECT_EQ(level_rows, 2);
  EXPECT_EQ(grasp_rows, 3);
  const std::string chart = test::ReadFile(svg);
  EXPECT_NE(chart.find("<svg"), std::string::npos);
  EXPECT_NE(chart.find("</svg>"), std::string::npos);
  EXPECT_NE(chart.find("<polyline"), std::string::npos);
  EXPECT_NE(chart.find("success rate"), std::string::npos);
  // No temporary files left behind.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(out.path())) {
    files += 1;
    EXPECT_EQ(e.path().filename().string().find(".graspx_tmp"), std::string::npos);
  }
  EXPECT_GE(files, 3);
  // A write-protected database: the sweep runs, nothing is stored, a warning.
  std::filesystem::permissions(db, std::filesystem::perms::owner_read |
                                       std::filesystem::perms::group_read |
                                       std::filesystem::perms::others_read);
  if (::access(db.c_str(), W_OK) != 0) {  // (root can write anyway)
    const auto ro = RunGraspx("robustness --db " + db +
                              " --object bottle --model primitive --hand barrett --grasp wrap "
                              "--top 2 --errors 0 --trials 2 --json");
    ASSERT_EQ(ro.exit_code, 0) << ro.err;
    EXPECT_EQ(json::parse(ro.out)["stored"], 0);
    EXPECT_NE(ro.err.find("not writable"), std::string::npos);
  }
  std::filesystem::permissions(db, std::filesystem::perms::owner_write,
                               std::filesystem::perm_options::add);
  // The human-readable table.
  const auto h = RunGraspx("robustness --db " + db +
                           " --object bottle --model primitive --hand barrett --grasp wrap "
                           "--top 2 --errors 0,0.01 --trials 4 --no-store");
  ASSERT_EQ(h.exit_code, 0) << h.err;
  EXPECT_NE(h.out.find("success rate"), std::string::npos);
  EXPECT_NE(h.out.find("0.0100"), std::string::npos);
}

TEST_F(RobustnessCli, PlanOnPrimitiveExecuteOnFull) {
  const json doc = RunJson(
      "--object bottle --model primitive --execute-model full --hand barrett --grasp wrap "
      "--top 4 --errors 0,0.01 --trials 8 --no-store");
  ASSERT_TRUE(doc.is_object());
  EXPECT_EQ(doc["model"], "primitive");
  EXPECT_EQ(doc["execute_model"], "full");
  for (const auto& l : doc["levels"]) {
    EXPECT_GE(l["success_rate"].get<double>(), 0.0);
    EXPECT_LE(l["success_rate"].get<double>(), 1.0);
  }
}

TEST_F(RobustnessCli, DynamicExecution) {
  const json doc = RunJson(
      "--object rice_box --model primitive --hand barrett --grasp wrap --top 2 --errors 0,0.2 "
      "--trials 2 --dynamic --no-store");
  ASSERT_TRUE(doc.is_object());
  EXPECT_EQ(doc["mode"], "dynamic");
  ASSERT_EQ(doc["levels"].size(), 2u);
  EXPECT_EQ(doc["levels"][0]["trials"], 2);
  // 20 cm off the box the hand closes on nothing.
  EXPECT_EQ(doc["levels"][1]["successes"], 0);
  EXPECT_EQ(doc["controller"], "graspx");
  EXPECT_EQ(doc["step"].get<double>(), 0.001);
  // GraspIt!'s step: the same trials, echoed.
  const json fast = RunJson(
      "--object rice_box --model primitive --hand barrett --grasp wrap --top 2 --errors 0,0.2 "
      "--trials 2 --dynamic --step 0.0025 --no-store");
  ASSERT_TRUE(fast.is_object());
  EXPECT_EQ(fast["step"].get<double>(), 0.0025);
  EXPECT_EQ(fast["levels"][0]["trials"], 2);
  EXPECT_EQ(fast["levels"][1]["successes"], 0);
}

TEST_F(RobustnessCli, BadInputExitsTwoNamingTheValue) {
  ScratchDir out;
  const std::string common = " --hand barrett --grasp wrap --errors 0,0.01 --trials 4";
  struct Case {
    std::string args, needle;
  };
  const std::vector<Case> cases = {
      {"--db " + db_ + " --object no_such_object" + common, "no_such_object"},
      {"--db " + db_ + " --object orange --hand no_hand --grasp wrap --errors 0", "no_hand"},
      {"--db " + db_ + " --object orange --hand barrett --grasp fist --errors 0", "fist"},
      {"--db " + db_ + " --object orange --hand barrett --grasp wrap --errors 0,abc", "--errors"},
      {"--db " + db_ + " --object orange --hand barrett --grasp wrap --errors 0,", "--errors"},
      {"--db " + db_ + " --object orange --hand barrett --grasp wrap --errors 0,-0.01", "--errors"},
      {"--db " + db_ + " --object orange --hand barrett --grasp wrap --errors 0 --trials 0",
       "--trials"},
      {"--db " + db_ + " --object orange --hand barrett --grasp wrap --errors 0 --top 0", "--top"},
      {"--db " + (out / "missing.db").string() + " --object orange" + common, "missing.db"},
      // The bottle's full model has no grasps in this database.
      {"--db " + db_ + " --object bottle --model full" + common, "no stored"},
      {"--db " + db_ + " --object mug --model primitive" + common, "mug"},
      // The Robonaut hand has no stored orange grasps (only the Barrett's).
      {"--db " + db_ +
           " --object orange --model primitive --hand robonaut --grasp thumb_wrap --errors 0",
       "no stored"},
      {"--db " + db_ + " --object rice_box --model primitive" + common + " --lift", "--lift"},
      {"--db " + db_ + " --object rice_box --model primitive" + common +
           " --rotations --rotation-step 1e-9",
       "--rotation-step"},
      {"--db " + db_ + " --object rice_box --model primitive" + common + " --max-rotation 4",
       "--max-rotation"},
      {"--db " + db_ +
           " --object rice_box --model primitive --hand barrett --grasp wrap "
           "--errors 0,1,2,3,4,5,6,7,8,9,10 --trials 1000000",
       "10 million"},
      {"--db " + db_ +
           " --object rice_box --model primitive --hand barrett --grasp wrap "
           "--errors 0,nan",
       "--errors"},
      {"--db " + db_ +
           " --object rice_box --model primitive --hand barrett --grasp wrap "
           "--errors 0,1e400",
       "--errors"},
      {"--db " + db_ + " --object rice_box --model primitive" + common +
           " --rotations --rotation-step 0",
       "--rotation-step"},
      {"--db " + db_ + " --object rice_box --model primitive" + common + " --csv " +
           (out / "no_dir" / "x.csv").string(),
       "--csv"},
  };
  for (const auto& c : cases) {
    const auto r = RunGraspx("robustness " + c.args + " --no-store");
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("graspx: error:", 0), 0u) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args;
  }
  EXPECT_FALSE(std::filesystem::exists(out / "missing.db"));
}

}  // namespace
}  // namespace graspx
