// `graspx build`, `graspx simulate`: row counts of the seed's grids,
// idempotence, kill -9 and resume, thread-count independence, bad input.
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "../test_util.h"
#include "sql_reader.h"

namespace {

using graspx::test::ReadFile;
using graspx::test::RunGraspx;
using graspx::test::ScratchDir;
using graspx::test::SqlInt;
using graspx::test::SqlText;
using graspx::test::WriteFile;
using nlohmann::json;

// The outcome columns of every grasp, in key order (no timings, no ids).
const char* kOutcomes =
    "SELECT object, model, hand, grasp, mode, i_theta, i_phi, i_psi, i_retract, theta, phi, psi, "
    "retract, status, force_closure, epsilon_l1, volume_l1, px, py, pz, qw, qx, qy, qz, "
    "joint_names, hex(joint_values), n_contacts FROM grasps ORDER BY object, model, hand, grasp, "
    "mode, i_theta, i_phi, i_psi, "
    "i_retract";

TEST(BuildCli, SeedGridsGiveTheirRowCounts) {
  ScratchDir dir;
  const std::string db = (dir / "rice.db").string();
  auto r = RunGraspx("build --db " + db +
                     " --object rice_box --hand barrett --grasp wrap --json --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  EXPECT_EQ(doc["evaluated"], 1377);
  EXPECT_EQ(doc["added"], 1377);
  long long sum = 0;
  for (const auto& [status, n] : doc["status"].items()) sum += n.get<long long>();
  EXPECT_EQ(sum, 1377);
  EXPECT_GT(doc["force_closure"].get<long long>(), 0);
  EXPECT_EQ(SqlInt(db, "SELECT count(*) FROM grasps WHERE grasp = 'wrap'"), 1377);
  // Power grasps: epsilon stored, no retract.
  EXPECT_EQ(SqlInt(db, "SELECT count(*) FROM grasps WHERE retract != 0"), 0);
  EXPECT_EQ(SqlInt(db,
                   "SELECT count(*) FROM grasps WHERE force_closure = 1 AND "
                   "(epsilon_l1 IS NULL OR epsilon_l1 <= 0)"),
            0);
  // Approaches from below the table are never force closure.
  EXPECT_EQ(SqlInt(db,
                   "SELECT count(*) FROM grasps WHERE cos(theta) < -1e-9 AND "
                   "status != 'unreachable'"),
            0);

  r = RunGraspx("build --db " + db +
                " --object rice_box --hand barrett --grasp precision_disc --metrics epsilon_l1 "
                "--json --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["evaluated"], 8262);
  EXPECT_EQ(SqlInt(db, "SELECT count(*) FROM grasps WHERE grasp = 'precision_disc'"), 8262);
  EXPECT_EQ(SqlInt(db,
                   "SELECT count(DISTINCT retract) FROM grasps WHERE grasp = "
                   "'precision_disc'"),
            6);
}

TEST(BuildCli, RepeatedBuildAddsNothing) {
  ScratchDir dir;
  const std::string db = (dir / "g.db").string();
  const std::string args = "build --db " + db +
                           " --object orange --model primitive --hand barrett --grasp wrap "
                           "--grid 5x6x3 --json --quiet";
  auto r = RunGraspx(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["added"], 90);
  r = RunGraspx(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json again = json::parse(r.out);
  EXPECT_EQ(again["added"], 0);
  EXPECT_EQ(again["evaluated"], 0);
  EXPECT_EQ(again["skipped_existing"], 90);
  EXPECT_EQ(SqlInt(db, "SELECT count(*) FROM grasps"), 90);
}

TEST(BuildCli, ResultsDoNotDependOnTheThreadCount) {
  ScratchDir dir;
  const std::string one = (dir / "one.db").string(), two = (dir / "two.db").string();
  const std::string common =
      " --object mug --hand barrett --grasp all --grid 4x5x3x2 --batch 7 --quiet";
  ASSERT_EQ(RunGraspx("build --db " + one + common + " --threads 1").exit_code, 0);
  ASSERT_EQ(RunGraspx("build --db " + two + common + " --threads 3").exit_code, 0);
  const std::string a = SqlText(one, kOutcomes), b = SqlText(two, kOutcomes);
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, b);
  // Row order in the file is the same too (grid order per batch).
  EXPECT_EQ(SqlText(one, "SELECT i_theta, i_phi, i_psi, i_retract, grasp FROM grasps ORDER BY id"),
            SqlText(two, "SELECT i_theta, i_phi, i_psi, i_retract, grasp FROM grasps ORDER BY id"));
}

TEST(BuildCli, MpiRanksProduceTheSameRowsAsOneProcess) {
#ifndef GRASPX_TEST_MPI
  GTEST_SKIP() << "graspx built without MPI";
#endif
  if (std::system("command -v mpirun >/dev/null 2>&1") != 0) GTEST_SKIP() << "no mpirun";
  ScratchDir dir;
  const std::string ranks = (dir / "ranks.db").string(), single = (dir / "single.db").string();
  const std::string args =
      " build --object bottle --hand barrett --grasp all --grid 4x6x3x2 --quiet --json";
  const std::string cmd = "mpirun --allow-run-as-root --oversubscribe -np 2 '" +
                          std::string(GRASPX_EXE) + "'" + args + " --db " + ranks + " > " +
                          (dir / "out.json").string() + " 2>" + (dir / "err.txt").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << ReadFile(dir / "err.txt");
  // Rank 0 alone prints the summary, with the totals of both ranks.
  const json doc = json::parse(ReadFile(dir / "out.json"));
  EXPECT_EQ(doc["ranks"], 2);
  EXPECT_EQ(doc["evaluated"], 4 * 6 * 3 + 2 * 4 * 6 * 3 * 2);
  ASSERT_EQ(RunGraspx(args + " --db " + single).exit_code, 0);
  EXPECT_EQ(SqlText(ranks, kOutcomes), SqlText(single, kOutcomes));
}

TEST(BuildCli, KillNineAndResumeCompletesWithoutDuplicates) {
  ScratchDir dir;
  const std::string db = (dir / "k.db").string();
  const std::string args = " build --db " + db +
                           " --object mug --hand robonaut --grasp four_finger_thumb --grid "
                           "6x9x5x3 --batch 16 --threads 2 --quiet";
  bool killed_midway = false;
  for (int attempt = 0; attempt < 4; ++attempt) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      execl(GRASPX_EXE, GRASPX_EXE, "build", "--db", db.c_str(), "--object", "mug", "--hand",
            "robonaut", "--grasp", "four_finger_thumb", "--grid", "6x9x5x3", "--batch", "16",
            "--threads", "2", "--quiet", static_cast<char*>(nullptr));
      _exit(127);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(150 + 120 * attempt));
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    if (WIFSIGNALED(status)) killed_midway = true;
    if (std::filesystem::exists(db)) {
      EXPECT_EQ(SqlText(db, "PRAGMA integrity_check"), "ok|\n");
    }
  }
  auto r = RunGraspx(args + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(killed_midway);
  EXPECT_EQ(SqlText(db, "PRAGMA integrity_check"), "ok|\n");
  EXPECT_EQ(SqlInt(db, "SELECT count(*) FROM grasps"), 6 * 9 * 5 * 3);
  EXPECT_EQ(SqlInt(db,
                   "SELECT count(*) FROM (SELECT DISTINCT i_theta, i_phi, i_psi, i_retract "
                   "FROM grasps)"),
            6 * 9 * 5 * 3);
  // Every stored contact belongs to a stored grasp, and counts agree.
  EXPECT_EQ(SqlInt(db,
                   "SELECT count(*) FROM grasps g WHERE n_contacts != (SELECT count(*) FROM "
                   "contacts c WHERE c.grasp_id = g.id)"),
            0);
  // The resumed database equals a clean single build.
  const std::string clean = (dir / "clean.db").string();
  ASSERT_EQ(RunGraspx(" build --db " + clean +
                      " --object mug --hand robonaut --grasp four_finger_thumb --grid 6x9x5x3 "
                      "--quiet")
                .exit_code,
            0);
  EXPECT_EQ(SqlText(db, kOutcomes), SqlText(clean, kOutcomes));
}

TEST(BuildCli, EveryHandGraspTypeObjectAndModelBuilds) {
  ScratchDir dir;
  const std::string manifest = (dir / "all.csv").string();
  std::string csv = "object,model,hand,grasp,grid\n";
  for (const char* object : {"bottle", "mug", "rice_box", "zip_disc_box", "orange"}) {
    for (const char* model : {"full", "primitive"}) {
      for (const char* hand : {"barrett", "robonaut"}) {
        csv += std::string(object) + "," + model + "," + hand + ",all,3x4x2x2\n";
      }
    }
  }
  WriteFile(manifest, csv);
  const std::string db = (dir / "all.db").string();
  auto r = RunGraspx("build --db " + db + " --manifest " + manifest + " --json --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  // 5 objects x 2 models x (3 Barrett + 5 Robonaut grasp types) builds.
  EXPECT_EQ(doc["builds"].size(), 5u * 2 * 8);
  EXPECT_EQ(doc["initial_collision"], 0);
  EXPECT_GT(doc["force_closure"].get<long long>(), 0);
  EXPECT_EQ(SqlInt(db, "SELECT count(DISTINCT object || model || hand || grasp) FROM grasps"), 80);
}

TEST(BuildCli, BadInputIsExitTwoAndWritesNothing) {
  ScratchDir dir;
  const std::string db = (dir / "bad.db").string();
  WriteFile(dir / "garbage.json", "{not json");
  WriteFile(dir / "empty.csv", "");
  WriteFile(dir / "badcol.csv", "object,hand,colour\nmug,barrett,red\n");
  const std::vector<std::string> cases = {
      "--object no_such_object --hand barrett --grasp wrap",
      "--object mug --hand no_such_hand --grasp wrap",
      "--object mug --hand barrett --grasp no_such_grasp",
      "--object mug --hand barrett --grasp wrap --grid 9x17",
      "--object mug --hand barrett --grasp wrap --grid 9x17x9x6x2",
      "--object mug --hand barrett --grasp wrap --grid 0x1x1",
      "--object mug --hand barrett --grasp wrap --threads -1",
      "--object mug --hand barrett --grasp wrap --metrics fancy",
      "--object mug --model no_such_model --hand barrett --grasp wrap",
      "--object " + (dir / "missing.obj").string() + " --hand barrett --grasp wrap",
      "--manifest " + (dir / "garbage.json").string(),
      "--manifest " + (dir / "empty.csv").string(),
      "--manifest " + (dir / "badcol.csv").string(),
      "--manifest " + (dir / "missing.csv").string(),
      "--hand barrett --grasp wrap",
  };
  for (const auto& c : cases) {
    const auto r = RunGraspx("build --db " + db + " " + c + " --quiet");
    EXPECT_EQ(r.exit_code, 2) << c << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("graspx: error:", 0), 0u) << c << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(db)) << c;
  }
  // A file that is not a database is refused and left as it was.
  WriteFile(db, "this is not sqlite");
  const auto r =
      RunGraspx("build --db " + db + " --object mug --hand barrett --grasp wrap --quiet");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(db), std::string::npos) << r.err;
  EXPECT_EQ(ReadFile(db), "this is not sqlite");
}

TEST(SimulateCli, PrintsTheContractAndRecomputesWithQuality) {
  ScratchDir dir;
  auto r = RunGraspx(
      "simulate --object rice_box --model primitive --hand barrett --grasp wrap "
      "--approach 1.5707963267948966,0,0 --pose 0.5,0.1,0.3 --json --export " +
      (dir / "scene.ply").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  for (const char* key :
       {"status", "force_closure", "epsilon_l1", "volume_l1", "contacts", "joints", "hand_pose"}) {
    EXPECT_TRUE(doc.contains(key)) << key;
  }
  EXPECT_EQ(doc["hand_pose"]["quaternion"].size(), 4u);
  EXPECT_GT(std::filesystem::file_size(dir / "scene.ply"), 1000u);
  // The printed contacts reproduce the metrics through `graspx quality`.
  const auto info =
      json::parse(RunGraspx("object-info --object rice_box --model primitive --json").out);
  json input;
  input["mu"] = 0.5;
  input["cone_edges"] = 8;
  input["center"] = info["center_of_mass"];
  input["torque_scale"] = info["max_radius"];
  input["contacts"] = json::array();
  for (const auto& c : doc["contacts"]) {
    input["contacts"].push_back(
        {{"position", c["position"]}, {"normal", c["normal"]}, {"mu", c["mu"]}});
  }
  WriteFile(dir / "q.json", input.dump());
  r = RunGraspx("quality --input " + (dir / "q.json").string() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json q = json::parse(r.out);
  EXPECT_EQ(q["force_closure"], doc["force_closure"]);
  EXPECT_NEAR(q["epsilon_l1"].get<double>(), doc["epsilon_l1"].get<double>(), 1e-9);
}

TEST(SimulateCli, BadInputIsExitTwo) {
  for (const std::string c :
       {"--object rice_box --hand barrett --grasp wrap --approach 1,2",
        "--object rice_box --hand barrett --grasp wrap --approach a,b,c",
        "--object rice_box --hand barrett --grasp wrap --approach 1,nan,0",
        "--object rice_box --hand barrett --grasp wrap --approach 0,0,0 --pose 1,2",
        "--object rice_box --hand barrett --grasp nope --approach 0,0,0",
        "--object rice_box --hand barrett --grasp precision_disc --approach 0,0,0,-0.1",
        "--object rice_box --hand barrett --grasp wrap --approach 0,0,0 --export /tmp/x.docx"}) {
    const auto r = RunGraspx("simulate " + c + " --json");
    EXPECT_EQ(r.exit_code, 2) << c << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("graspx: error:", 0), 0u) << c << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << c;
  }
}

}  // namespace
