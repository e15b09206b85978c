// `graspx build` under MPI (issue 11): one writer (rank 0 alone opens the
// database, even when the ranks run in other working directories), rows equal
// to one process, and a worker rank killed mid-build ends the job with an
// error and leaves a consistent database that a rerun completes with no
// duplicate. Skipped when mpirun is missing. (The repeated kill rounds of
// stage 40 are tests/hostile/machine_test.cpp's.)
#include <gtest/gtest.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "../test_util.h"
#include "sql_reader.h"

namespace {

namespace fs = std::filesystem;
using graspx::test::ReadFile;
using graspx::test::RunGraspx;
using graspx::test::ScratchDir;
using graspx::test::SqlInt;
using graspx::test::SqlText;
using nlohmann::json;

#ifdef GRASPX_TEST_MPI
bool HaveMpirun() { return std::system("command -v mpirun >/dev/null 2>&1") == 0; }
#else
bool HaveMpirun() { return false; }  // graspx was built without MPI
#endif

// As root, Open MPI needs both flags; they are harmless otherwise.
const std::string kMpirun = "mpirun --allow-run-as-root --oversubscribe";

std::string Exe() { return std::string("'") + GRASPX_EXE + "'"; }

/// Rows stored so far while a build runs: -1 while the file or the table
/// does not exist yet or the writer holds a lock.
long long StoredSoFar(const fs::path& db) {
  long long n = -1;
  sqlite3* h = nullptr;
  if (fs::exists(db) &&
      sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_busy_timeout(h, 100);
    sqlite3_stmt* st = nullptr;
    if (sqlite3_prepare_v2(h, "SELECT count(*) FROM grasps", -1, &st, nullptr) == SQLITE_OK &&
        sqlite3_step(st) == SQLITE_ROW) {
      n = sqlite3_column_int64(st, 0);
    }
    sqlite3_finalize(st);
  }
  sqlite3_close(h);
  return n;
}

// The outcome columns of every grasp, in key order (no timings, no ids).
const char* kOutcomes =
    "SELECT object, model, hand, grasp, mode, i_theta, i_phi, i_psi, i_retract, theta, phi, psi, "
    "retract, status, force_closure, epsilon_l1, volume_l1, px, py, pz, qw, qx, qy, qz, "
    "joint_names, hex(joint_values), n_contacts FROM grasps ORDER BY object, model, hand, grasp, "
    "mode, i_theta, i_phi, i_psi, i_retract";
// The order of the rows in the file.
const char* kRowOrder = "SELECT grasp, i_theta, i_phi, i_psi, i_retract FROM grasps ORDER BY id";

std::vector<std::string> Entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// The MPMD case of issue 11: ranks that share no working directory (as on
// nodes with local disks) and a relative --db.
TEST(BuildMpi, RanksInOtherDirectoriesLeaveOneDatabaseWhereRankZeroRuns) {
  if (!HaveMpirun())
    GTEST_SKIP() << "no mpirun, or graspx built without MPI: the MPI build is not tested";
  ScratchDir dir;
  fs::create_directories(dir / "A");
  fs::create_directories(dir / "B");
  const std::string build =
      " build --object bottle --hand barrett --grasp all --grid 4x6x3x2 --threads 1 --quiet "
      "--json";
  const std::string cmd = kMpirun + " -np 1 -wdir '" + (dir / "A").string() + "' " + Exe() + build +
                          " --db exp.db : -np 1 -wdir '" + (dir / "B").string() + "' " + Exe() +
                          build + " --db exp.db > '" + (dir / "out.json").string() + "' 2> '" +
                          (dir / "err.txt").string() + "'";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << ReadFile(dir / "err.txt");
  const json doc = json::parse(ReadFile(dir / "out.json"));  // rank 0 alone prints
  EXPECT_EQ(doc["ranks"], 2);
  const long long points = 4 * 6 * 3 + 2 * (4 * 6 * 3 * 2);  // wrap + two precision types
  EXPECT_EQ(doc["evaluated"], points);
  EXPECT_EQ(doc["added"], points);
  EXPECT_EQ(Entries(dir / "A"), std::vector<std::string>{"exp.db"});
  EXPECT_EQ(Entries(dir / "B"), std::vector<std::string>{}) << "rank 1 wrote in its directory";

  const auto single = RunGraspx(build + " --db '" + (dir / "single.db").string() + "'");
  ASSERT_EQ(single.exit_code, 0) << single.err;
  const fs::path db = dir / "A" / "exp.db";
  EXPECT_EQ(SqlInt(db, "SELECT count(*) FROM grasps"), points);
  EXPECT_EQ(SqlText(db, "SELECT count(*) FROM builds WHERE state = 'complete'"), "3|\n");
  const std::string rows = SqlText(db, kOutcomes);
  EXPECT_GT(rows.size(), 10000u);
  EXPECT_EQ(rows, SqlText(dir / "single.db", kOutcomes));
  EXPECT_EQ(SqlText(db, kRowOrder), SqlText(dir / "single.db", kRowOrder));
}

/// The pid of the process of MPI rank `rank` whose command line mentions
/// `marker` (not mpirun itself), or -1.
pid_t FindRank(int rank, const std::string& marker) {
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string cmdline = ReadFile(e.path() / "cmdline");
    if (cmdline.find(marker) == std::string::npos || cmdline.find("mpirun") != std::string::npos) {
      continue;
    }
    const std::string env = ReadFile(e.path() / "environ");
    if (env.find(std::string("OMPI_COMM_WORLD_RANK=") + std::to_string(rank) + '\0') !=
        std::string::npos) {
      return static_cast<pid_t>(std::stol(name));
    }
  }
  return -1;
}

// A worker rank dies mid-build: it is stopped once rank 0 has stored rows (so
// the chunks it holds are certainly missing) and then SIGKILLed. mpirun ends
// the job; rank 0 stops on its SIGTERM, leaves whole batches and says so.
// The grid (2304 points, about 2 s on two ranks) is large enough that rank 1
// still holds chunks when the test's polling first sees stored rows.
TEST(BuildMpi, KilledWorkerRankEndsTheJobAndTheRerunCompletesWithoutDuplicates) {
  if (!HaveMpirun())
    GTEST_SKIP() << "no mpirun, or graspx built without MPI: the MPI build is not tested";
  ScratchDir dir;
  const fs::path db = dir / "kill.db";
  const std::string build =
      " build --object mug --model primitive --hand robonaut --grasp four_finger_thumb --grid "
      "8x16x6x3 --threads 1 --chunk 4 --batch 8 --quiet";
  const long long points = 8 * 16 * 6 * 3;
  const pid_t mpirun = fork();
  ASSERT_GE(mpirun, 0);
  if (mpirun == 0) {
    // Rank 0 gets SIGTERM when rank 1 dies and SIGKILL only 10 s later (Open
    // MPI's default is 1 s): the test sees rank 0's own report, not a race.
    const std::string cmd = "exec " + kMpirun + " --mca odls_base_sigkill_timeout 10 -np 2 " +
                            Exe() + build + " --db '" + db.string() + "' > '" +
                            (dir / "out.txt").string() + "' 2> '" + (dir / "err.txt").string() +
                            "'";
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  pid_t rank1 = -1;
  long long stored = -1;
  for (int i = 0; i < 1500 && stored <= 0; ++i) {  // up to 30 s on a loaded machine
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (rank1 < 0) rank1 = FindRank(1, db.string());
    if (rank1 > 0) stored = StoredSoFar(db);
  }
  ASSERT_GT(rank1, 0) << ReadFile(dir / "err.txt");
  ASSERT_GT(stored, 0) << ReadFile(dir / "err.txt");
  ASSERT_EQ(kill(rank1, SIGSTOP), 0);  // it holds chunks that rank 0 now cannot write
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_EQ(kill(rank1, SIGKILL), 0);
  int status = 0;
  waitpid(mpirun, &status, 0);
  const std::string err = ReadFile(dir / "err.txt");
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) != 0) << "the job must fail:\n" << err;
  // mpirun names the dead rank; rank 0 says what is stored and what to do.
  EXPECT_NE(err.find("rank 1"), std::string::npos) << err;
  EXPECT_NE(err.find("graspx: error: build of " + db.string() + " stopped by SIGTERM"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("run the same command again to resume"), std::string::npos) << err;
  EXPECT_EQ(ReadFile(dir / "out.txt"), "");

  // What was written is consistent: whole transactions of 8 rows, the sweep
  // not complete.
  EXPECT_EQ(SqlText(db, "PRAGMA integrity_check"), "ok|\n");
  const long long after_kill = SqlInt(db, "SELECT count(*) FROM grasps");
  EXPECT_GT(after_kill, 0);
  EXPECT_LT(after_kill, points);
  EXPECT_EQ(after_kill % 8, 0);
  EXPECT_EQ(SqlText(db, "SELECT state FROM builds"), "running|\n");

  // The rerun (two ranks again) completes the grid with no duplicate.
  const std::string rerun = kMpirun + " -np 2 " + Exe() + build + " --json --db '" + db.string() +
                            "' > '" + (dir / "rerun.json").string() + "' 2> '" +
                            (dir / "err2.txt").string() + "'";
  ASSERT_EQ(std::system(rerun.c_str()), 0) << ReadFile(dir / "err2.txt");
  const json doc = json::parse(ReadFile(dir / "rerun.json"));
  EXPECT_EQ(doc["skipped_existing"], after_kill);
  EXPECT_EQ(doc["added"], points - after_kill);
  EXPECT_EQ(SqlInt(db, "SELECT count(*) FROM grasps"), points);
  EXPECT_EQ(SqlInt(db,
                   "SELECT count(*) FROM (SELECT DISTINCT i_theta, i_phi, i_psi, i_retract FROM "
                   "grasps)"),
            points);
  EXPECT_EQ(SqlInt(db,
                   "SELECT count(*) FROM grasps g WHERE n_contacts != (SELECT count(*) FROM "
                   "contacts c WHERE c.grasp_id = g.id)"),
            0);
  EXPECT_EQ(SqlText(db, "SELECT state FROM builds"), "complete|\n");
  const auto clean = RunGraspx(build + " --db '" + (dir / "clean.db").string() + "'");
  ASSERT_EQ(clean.exit_code, 0) << clean.err;
  EXPECT_EQ(SqlText(db, kOutcomes), SqlText(dir / "clean.db", kOutcomes));
}

// Every rank resolves the build from its own arguments; rank 0 refuses to
// start when they differ, before anything is written.
TEST(BuildMpi, RanksThatDisagreeRefuseToStart) {
  if (!HaveMpirun())
    GTEST_SKIP() << "no mpirun, or graspx built without MPI: the MPI build is not tested";
  ScratchDir dir;
  const std::string db = (dir / "d.db").string();
  const std::string cmd = kMpirun + " -np 1 " + Exe() + " build --db '" + db +
                          "' --object bottle --hand barrett --grasp wrap --grid 3x4x2 --quiet : "
                          "-np 1 " +
                          Exe() + " build --db '" + db +
                          "' --object mug --hand barrett --grasp wrap --grid 3x4x2 --quiet 2> '" +
                          (dir / "err.txt").string() + "'";
  const int status = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << status;
  const std::string err = ReadFile(dir / "err.txt");
  EXPECT_NE(err.find("graspx: error: rank 1 resolved another build than rank 0"), std::string::npos)
      << err;
  EXPECT_FALSE(fs::exists(db));
}

#ifndef GRASPX_TEST_MPI
// Built without MPI, a build that a launcher started as one of several ranks
// would run alone in each: refused, nothing written.
TEST(BuildMpi, WithoutMpiSeveralRanksAreRefused) {
  ScratchDir dir;
  const std::string db = (dir / "n.db").string();
  const std::string args =
      "build --db '" + db + "' --object bottle --hand barrett --grasp wrap --grid 3x4x2 --quiet";
  for (const char* variable : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    setenv(variable, "2", 1);
    const auto r = RunGraspx(args);
    unsetenv(variable);
    EXPECT_EQ(r.exit_code, 2) << variable << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("graspx: error: started as one of 2 MPI ranks (" + std::string(variable) +
                              "), but this graspx was built without MPI",
                          0),
              0u)
        << r.err;
    EXPECT_FALSE(fs::exists(db));
  }
  setenv("OMPI_COMM_WORLD_SIZE", "1", 1);  // one rank: a plain build
  const auto one = RunGraspx(args);
  unsetenv("OMPI_COMM_WORLD_SIZE");
  EXPECT_EQ(one.exit_code, 0) << one.err;
  EXPECT_TRUE(fs::exists(db));
}
#endif

}  // namespace
