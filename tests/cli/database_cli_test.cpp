// End-to-end tests of `graspx export` and `graspx merge` (the real executable).
#include <gtest/gtest.h>

#include <algorithm>

#include <nlohmann/json.hpp>

#include "../database/db_test_util.h"
#include "../test_util.h"
#include "graspx/database/experience_db.h"

namespace {

namespace db = graspx::database;
using graspx::test::ReadFile;
using graspx::test::RunGraspx;
using graspx::test::ScratchDir;
using graspx::test::WriteFile;

// Shell-quoted path. (Built with append rather than operator+: GCC 12 issues a
// false -Wrestrict warning for "'" + std::string&&.)
std::string Q(const std::filesystem::path& p) {
  std::string quoted = "'";
  quoted.append(p.string()).append("'");
  return quoted;
}

void MakeDb(const std::filesystem::path& path, int first, int count,
            const std::string& object = "mug") {
  auto d = db::ExperienceDb::Open(path, db::OpenMode::kReadWrite);
  d.InsertBatch(db::test::MakeRecords(first, count, object));
}

void ExpectUsageError(const graspx::test::RunResult& r, const std::string& names) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err.rfind("graspx: error:", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(names), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(ExportCli, CsvAndJson) {
  ScratchDir dir;
  MakeDb(dir / "a.db", 0, 20);
  auto r = RunGraspx("export --db " + Q(dir / "a.db"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.rfind("object,model,hand,grasp,mode,", 0), 0u) << r.out.substr(0, 200);
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 21);  // header + 20 (no quoted LF)

  r = RunGraspx("export --db " + Q(dir / "a.db") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  ASSERT_EQ(doc.at("grasps").size(), 20u);
  EXPECT_EQ(doc["grasps"][0]["object"], "mug");
  const auto same =
      nlohmann::json::parse(RunGraspx("export --db " + Q(dir / "a.db") + " --format json").out);
  EXPECT_EQ(doc, same);

  r = RunGraspx("export --db " + Q(dir / "a.db") + " --format csv --output " + Q(dir / "o.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string csv = ReadFile(dir / "o.csv");
  EXPECT_EQ(csv, RunGraspx("export --db " + Q(dir / "a.db")).out);
  EXPECT_FALSE(std::filesystem::exists(dir / "o.csv.tmp"));

  r = RunGraspx("export --db " + Q(dir / "a.db") + " --json --output " + Q(dir / "o.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out);
  EXPECT_EQ(summary["rows"], 20);
  EXPECT_EQ(nlohmann::json::parse(ReadFile(dir / "o.json"))["grasps"].size(), 20u);

  r = RunGraspx("export --db " + Q(dir / "a.db") + " --json --hand robonaut");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["grasps"].size(), 0u);
}

TEST(ExportCli, BadInput) {
  ScratchDir dir;
  ExpectUsageError(RunGraspx("export --db " + Q(dir / "missing.db")), "missing.db");
  EXPECT_FALSE(std::filesystem::exists(dir / "missing.db"));
  WriteFile(dir / "junk.db", "definitely not sqlite");
  ExpectUsageError(RunGraspx("export --db " + Q(dir / "junk.db")), "junk.db");
  MakeDb(dir / "a.db", 0, 3);
  ExpectUsageError(RunGraspx("export --db " + Q(dir / "a.db") + " --format xml"), "xml");
  ExpectUsageError(RunGraspx("export --db " + Q(dir / "a.db") + " --output " +
                             Q(dir / "no" / "such" / "dir.csv")),
                   "dir.csv");
  EXPECT_EQ(RunGraspx("export").exit_code, 2);  // --db is required
}

TEST(MergeCli, MergesWithoutDuplicates) {
  ScratchDir dir;
  MakeDb(dir / "in1.db", 0, 30);
  MakeDb(dir / "in2.db", 20, 30);  // 10 shared keys with in1
  MakeDb(dir / "in3.db", 0, 5, "orange");
  auto r = RunGraspx("merge --json --db " + Q(dir / "out.db") + " " + Q(dir / "in1.db") + " " +
                     Q(dir / "in2.db") + " " + Q(dir / "in3.db"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto doc = nlohmann::json::parse(r.out);
  ASSERT_EQ(doc.at("inputs").size(), 3u);
  EXPECT_EQ(doc["inputs"][0]["added"], 30);
  EXPECT_EQ(doc["inputs"][1]["added"], 20);
  EXPECT_EQ(doc["inputs"][2]["added"], 5);
  EXPECT_EQ(doc["added"], 55);
  EXPECT_EQ(doc["rows"], 55);
  // Again: nothing added.
  r = RunGraspx("merge --json --db " + Q(dir / "out.db") + " " + Q(dir / "in1.db") + " " +
                Q(dir / "in2.db"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["added"], 0);
  EXPECT_EQ(doc["rows"], 55);
  // Independent check through raw SQL.
  db::test::RawDb raw(dir / "out.db");
  EXPECT_EQ(raw.Scalar("SELECT count(*) FROM grasps"), 55);
  EXPECT_EQ(raw.Scalar("SELECT count(*) FROM (SELECT DISTINCT object, model, hand, grasp, mode, "
                       "i_theta, i_phi, i_psi, i_retract FROM grasps)"),
            55);
  // Human-readable output names the inputs.
  r = RunGraspx("merge --db " + Q(dir / "out.db") + " " + Q(dir / "in3.db"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("in3.db"), std::string::npos);
}

TEST(MergeCli, InvalidInputLeavesOutUnchanged) {
  ScratchDir dir;
  MakeDb(dir / "out.db", 0, 10);
  MakeDb(dir / "good.db", 10, 10);
  WriteFile(dir / "bad.db", "not a database at all");
  const std::string before = RunGraspx("export --db " + Q(dir / "out.db")).out;
  ExpectUsageError(RunGraspx("merge --db " + Q(dir / "out.db") + " " + Q(dir / "good.db") + " " +
                             Q(dir / "bad.db")),
                   "bad.db");
  ExpectUsageError(RunGraspx("merge --db " + Q(dir / "out.db") + " " + Q(dir / "good.db") + " " +
                             Q(dir / "absent.db")),
                   "absent.db");
  EXPECT_EQ(RunGraspx("export --db " + Q(dir / "out.db")).out, before);
  // A new OUT is not even created when an input is invalid.
  ExpectUsageError(RunGraspx("merge --db " + Q(dir / "new.db") + " " + Q(dir / "bad.db")),
                   "bad.db");
  EXPECT_FALSE(std::filesystem::exists(dir / "new.db"));
  // OUT itself invalid.
  ExpectUsageError(RunGraspx("merge --db " + Q(dir / "bad.db") + " " + Q(dir / "good.db")),
                   "bad.db");
  EXPECT_EQ(ReadFile(dir / "bad.db"), "not a database at all");
  // Merging OUT into itself is refused.
  ExpectUsageError(RunGraspx("merge --db " + Q(dir / "out.db") + " " + Q(dir / "out.db")),
                   "out.db");
  EXPECT_EQ(RunGraspx("merge --db " + Q(dir / "out.db")).exit_code, 2);  // no inputs
}

}  // namespace
