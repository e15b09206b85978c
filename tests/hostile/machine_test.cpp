// The machine's failures during `graspx build` (interface.md: an interrupted
// build resumes where it stopped and loses nothing; docs/reliability.md):
// SIGKILL at random moments (threads, MPI ranks), two builds of one grid into
// one database at once, a full disk, a read-only database or directory.
//
// Long-running: skipped unless GRASPX_MACHINE_TESTS=1 (scripts/ci/40-machine.sh
// sets it; the default suite keeps BuildCli.KillNineAndResume...).
// GRASPX_KILL_ROUNDS (default 6) sets how many kills each kill test makes;
// the CI stage makes 30. The full-disk and read-only tests
// mount a small tmpfs and are skipped (with the reason) where mounting is not
// possible (not root, no CAP_SYS_ADMIN).
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <sqlite3.h>

#include "../test_util.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using graspx::test::ReadFile;
using graspx::test::RunGraspx;
using graspx::test::ScratchDir;

/// Skips the long-running tests outside their CI stage.
class MachineFailures : public ::testing::Test {
 protected:
  void SetUp() override {
    const char* env = std::getenv("GRASPX_MACHINE_TESTS");
    if (env == nullptr || std::string(env) != "1") {
      GTEST_SKIP() << "long-running: set GRASPX_MACHINE_TESTS=1 (scripts/ci/40-machine.sh)";
    }
  }
};

int Rounds() {
  const char* env = std::getenv("GRASPX_KILL_ROUNDS");
  return env != nullptr ? std::max(1, std::atoi(env)) : 6;
}

/// Result rows of a database as text (one line per grasp, in key order), or
/// the SQLite error.
std::string Query(const fs::path& db, const std::string& sql) {
  sqlite3* h = nullptr;
  std::string out;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    out = std::string("open failed: ") + sqlite3_errmsg(h);
    sqlite3_close(h);
    return out;
  }
  sqlite3_busy_timeout(h, 30000);
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(h, sql.c_str(), -1, &s, nullptr) != SQLITE_OK) {
    out = std::string("prepare failed: ") + sqlite3_errmsg(h);
  } else {
    while (sqlite3_step(s) == SQLITE_ROW) {
      for (int c = 0; c < sqlite3_column_count(s); ++c) {
        const unsigned char* t = sqlite3_column_text(s, c);
        out += (c ? "|" : "") + std::string(t ? reinterpret_cast<const char*>(t) : "NULL");
      }
      out += '\n';
    }
  }
  sqlite3_finalize(s);
  sqlite3_close(h);
  return out;
}

const char kOutcomes[] =
    "SELECT object, model, hand, grasp, mode, i_theta, i_phi, i_psi, i_retract, status, "
    "force_closure, epsilon_l1, volume_l1 FROM grasps ORDER BY object, model, hand, grasp, mode, "
    "i_theta, i_phi, i_psi, i_retract";

/// Checks a finished database: integrity, `expected` distinct rows, no
/// duplicate key, and the same outcomes as `reference`.
void ExpectComplete(const fs::path& db, const fs::path& reference, long expected) {
  EXPECT_EQ(Query(db, "PRAGMA integrity_check"), "ok\n");
  EXPECT_EQ(Query(db, "SELECT count(*) FROM grasps"), std::to_string(expected) + "\n");
  EXPECT_EQ(Query(db,
                  "SELECT count(*) FROM (SELECT DISTINCT object, model, hand, grasp, mode, "
                  "i_theta, i_phi, i_psi, i_retract FROM grasps)"),
            std::to_string(expected) + "\n");
  EXPECT_EQ(Query(db, kOutcomes), Query(reference, kOutcomes));
}

/// A running graspx process (posix_spawn; output discarded) in a process
/// group of its own, so that a kill reaches mpirun's ranks too.
class Process {
 public:
  explicit Process(const std::vector<std::string>& args) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
    posix_spawnattr_setpgroup(&attr, 0);
    if (posix_spawn(&pid_, argv[0], &actions, &attr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawnattr_destroy(&attr);
    posix_spawn_file_actions_destroy(&actions);
  }
  ~Process() {
    if (pid_ > 0 && !waited_) {
      Kill();
      Wait();
    }
  }
  pid_t pid() const { return pid_; }
  /// SIGKILL to the whole process group (a crashed node).
  void Kill() { ::kill(-pid_, SIGKILL); }
  /// Exit code, or 128 + signal.
  int Wait() {
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    waited_ = true;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  /// True once the process has ended (then Wait() returns at once).
  bool Done() {
    int status = 0;
    const pid_t r = ::waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      waited_ = true;
      code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      return true;
    }
    return false;
  }
  int code() const { return code_; }

 private:
  pid_t pid_ = -1;
  bool waited_ = false;
  int code_ = -1;
};

std::vector<std::string> BuildArgs(const fs::path& db, const std::string& grid, int threads) {
  return {GRASPX_EXE, "build", "--db",      db.string(),
          "--object", "mug",   "--hand",    "barrett",
          "--grasp",  "wrap",  "--grid",    grid,
          "--batch",  "7",     "--threads", std::to_string(threads),
          "--quiet"};
}

/// Seconds a clean build of `args` takes, and its database as `reference`.
double TimedReference(const std::vector<std::string>& args) {
  const auto t0 = std::chrono::steady_clock::now();
  Process p(args);
  EXPECT_EQ(p.Wait(), 0);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Kills builds of `args` (which write `db`) at random moments in [0,
/// `seconds`], Rounds() times, checking integrity after each, then resumes
/// to completion. Returns how many runs were killed before they finished.
int KillAndResume(std::vector<std::string> args, const fs::path& db, double seconds,
                  unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> moment(0.0, seconds);
  int killed = 0;
  for (int round = 0; round < Rounds(); ++round) {
    Process p(args);
    std::this_thread::sleep_for(std::chrono::duration<double>(moment(rng)));
    if (!p.Done()) {
      p.Kill();
      if (p.Wait() == 128 + SIGKILL) ++killed;
      // mpirun's ranks are in its group: wait (up to 10 s) until none is left.
      for (int i = 0; i < 1000 && ::kill(-p.pid(), 0) == 0; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    }
    if (fs::exists(db)) {
      EXPECT_EQ(Query(db, "PRAGMA integrity_check"), "ok\n") << "after round " << round;
    }
  }
  Process last(args);
  EXPECT_EQ(last.Wait(), 0) << "the resumed build failed";
  return killed;
}

TEST_F(MachineFailures, KilledThreadedBuildsResumeToTheSameRows) {
  ScratchDir dir;
  const std::string grid = "5x8x6";
  const double seconds = TimedReference(BuildArgs(dir / "reference.db", grid, 1));
  const int killed = KillAndResume(BuildArgs(dir / "k.db", grid, 2), dir / "k.db", seconds, 13);
  EXPECT_GT(killed, 0) << "no build was killed before it finished";
  ExpectComplete(dir / "k.db", dir / "reference.db", 5 * 8 * 6);
}

TEST_F(MachineFailures, KilledMpiBuildsResumeToTheSameRows) {
  if (std::system("command -v mpirun >/dev/null 2>&1") != 0) GTEST_SKIP() << "no mpirun";
  ScratchDir dir;
  const std::string grid = "5x8x6";
  const double seconds = TimedReference(BuildArgs(dir / "reference.db", grid, 1));
  std::vector<std::string> args = {"/usr/bin/env",    "mpirun", "--allow-run-as-root",
                                   "--oversubscribe", "-np",    "2"};
  for (const auto& a : BuildArgs(dir / "k.db", grid, 1)) args.push_back(a);
  KillAndResume(args, dir / "k.db", 2 * seconds, 17);
  ExpectComplete(dir / "k.db", dir / "reference.db", 5 * 8 * 6);
}

TEST_F(MachineFailures, TwoBuildsOfOneGridAtOnceGiveTheRowsOfOne) {
  ScratchDir dir;
  const std::string grid = "4x6x5";
  ASSERT_EQ(Process(BuildArgs(dir / "reference.db", grid, 1)).Wait(), 0);
  for (int round = 0; round < std::max(1, Rounds() / 3); ++round) {
    const fs::path db = dir / ("both" + std::to_string(round) + ".db");
    Process a(BuildArgs(db, grid, 2));
    Process b(BuildArgs(db, grid, 1));
    EXPECT_EQ(a.Wait(), 0);
    EXPECT_EQ(b.Wait(), 0);
    ExpectComplete(db, dir / "reference.db", 4 * 6 * 5);
  }
}

/// A size-limited tmpfs mounted on a fresh directory (unmounted on exit).
class SmallDisk {
 public:
  explicit SmallDisk(const fs::path& dir, const std::string& size) : dir_(dir) {
    fs::create_directories(dir);
    const std::string options = "size=" + size;
    if (::mount("graspx-test", dir.c_str(), "tmpfs", 0, options.c_str()) == 0) {
      mounted_ = true;
    } else {
      why_ = std::string("cannot mount a tmpfs (") + std::strerror(errno) +
             "): needs root or CAP_SYS_ADMIN";
    }
  }
  ~SmallDisk() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }
  const std::string& why() const { return why_; }
  /// Remounts with new options ("ro", "size=64m").
  bool Remount(const std::string& options) {
    unsigned long flags = MS_REMOUNT;
    std::string data = options;
    if (options == "ro") {
      flags |= MS_RDONLY;
      data.clear();
    }
    return ::mount("graspx-test", dir_.c_str(), "tmpfs", flags, data.c_str()) == 0;
  }

 private:
  fs::path dir_;
  bool mounted_ = false;
  std::string why_;
};

TEST_F(MachineFailures, FullDiskEndsWithAClearErrorAndResumes) {
  ScratchDir dir;
  SmallDisk disk(dir / "disk", "160k");
  if (!disk.mounted()) GTEST_SKIP() << disk.why();
  const fs::path db = dir / "disk" / "full.db";
  const std::string grid = "9x17x9";
  const auto r = RunGraspx("build --db '" + db.string() +
                           "' --object mug --hand barrett --grasp wrap --grid " + grid +
                           " --batch 64 --threads 2 --quiet");
  EXPECT_NE(r.exit_code, 0) << "the build should not fit in 160 kB";
  EXPECT_LT(r.exit_code, 128) << "killed by a signal:\n" << r.err;
  ASSERT_NE(r.err.find("graspx: error: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("full"), std::string::npos) << "the message should say the disk is full:\n"
                                                   << r.err;
  ASSERT_TRUE(fs::exists(db));
  EXPECT_EQ(Query(db, "PRAGMA integrity_check"), "ok\n");
  // More room: the same build resumes and completes.
  ASSERT_TRUE(disk.Remount("size=64m"));
  const auto resumed = RunGraspx("build --db '" + db.string() +
                                 "' --object mug --hand barrett --grasp wrap --grid " + grid +
                                 " --threads 2 --quiet");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  ASSERT_EQ(Process(BuildArgs(dir / "reference.db", grid, 2)).Wait(), 0);
  ExpectComplete(db, dir / "reference.db", 9 * 17 * 9);
}

TEST_F(MachineFailures, ReadOnlyDatabaseOrDirectoryFailsBeforeAnyWork) {
  ScratchDir dir;
  SmallDisk disk(dir / "disk", "8m");
  if (!disk.mounted()) GTEST_SKIP() << disk.why();
  const fs::path db = dir / "disk" / "ro.db";
  ASSERT_EQ(RunGraspx("build --db '" + db.string() +
                      "' --object orange --hand barrett --grasp wrap --grid 2x2x2 --quiet")
                .exit_code,
            0);
  const std::string before = ReadFile(db);
  ASSERT_TRUE(disk.Remount("ro"));
  for (const std::string& target : {db.string(), (dir / "disk" / "new.db").string()}) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = RunGraspx("build --db '" + target +
                             "' --object orange --hand barrett --grasp wrap --grid 9x17x9 "
                             "--threads 1 --quiet");
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(r.exit_code, 2) << target << ":\n" << r.err;
    EXPECT_NE(r.err.find("graspx: error: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(target), std::string::npos) << "should name the database:\n" << r.err;
    // Before any work: a 1377-approach sweep takes far longer than this.
    EXPECT_LT(seconds, 15.0) << r.err;
  }
  EXPECT_EQ(ReadFile(db), before);
}

}  // namespace
