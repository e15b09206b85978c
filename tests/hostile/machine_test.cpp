// The machine's failures during `graspx build` (interface.md: an interrupted
// build resumes where it stopped and loses nothing; docs/reliability.md):
// SIGKILL at random moments (threads, MPI ranks), two builds of one grid into
// one database at once, a full disk, a read-only database or directory.
//
// Long-running: skipped unless GRASPX_MACHINE_TESTS=1 (scripts/ci/40-machine.sh
// sets it; the default suite keeps BuildCli.KillNineAndResume... and
// BuildSignals, which takes seconds).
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

#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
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
/// the SQLite error. A read-write connection, as the next build's would be:
/// it rolls back a hot journal of a killed writer (graspx's readers do that
/// too, ExperienceDb::Open; a read-only connection cannot).
std::string Query(const fs::path& db, const std::string& sql) {
  sqlite3* h = nullptr;
  std::string out;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) {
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
        if (c > 0) out += '|';
        out.append(t ? reinterpret_cast<const char*>(t) : "NULL");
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
  /// Runs `args` with stdout discarded and stderr into `err`.
  explicit Process(const std::vector<std::string>& args, const fs::path& err = "/dev/null") {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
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
    if (waited_) return code_;
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    waited_ = true;
    code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return code_;
  }
  /// True once the process has ended (then Wait() returns at once).
  bool Done() {
    if (waited_) return true;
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

/// The processes whose parent is `parent` (from /proc/<pid>/stat).
std::vector<pid_t> Children(pid_t parent) {
  std::vector<pid_t> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const std::string name = e.path().filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(e.path() / "stat");
    std::string line;
    std::getline(in, line);
    const auto close = line.rfind(')');  // "pid (comm) state ppid ..."
    if (close == std::string::npos || close + 2 >= line.size()) continue;
    std::istringstream fields(line.substr(close + 2));
    char state = 0;
    long ppid = 0;
    if (fields >> state >> ppid && ppid == parent) out.push_back(std::stoi(name));
  }
  return out;
}

/// The processes whose command line names `file` (a rank that lost its
/// mpirun would still be writing it).
std::vector<pid_t> ProcessesNaming(const fs::path& file) {
  std::vector<pid_t> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const std::string name = e.path().filename().string();
    if (name.empty() || name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string cmdline = ReadFile(e.path() / "cmdline");
    if (cmdline.find(file.string()) != std::string::npos) out.push_back(std::stoi(name));
  }
  return out;
}

long Rows(const fs::path& db) {
  return std::atol(Query(db, "SELECT count(*) FROM grasps").c_str());  // 0 on an error
}

/// How Rounds() kills of builds of `args` (which write `db`) went.
struct KillStats {
  int killed = 0;        ///< runs killed before they finished
  int mid_sweep = 0;     ///< of those, killed after they had stored rows
  int hot_journals = 0;  ///< kills that left a hot rollback journal
  int completed = 0;     ///< sweeps completed by resumed runs (then restarted)
};

/// Kills builds of `args` Rounds() times, then resumes to completion. Even
/// rounds kill at a random moment in [0, `startup`] seconds after the start
/// (loading, schema, journal-mode switch), odd rounds at a random moment in
/// [0, 50 ms] after the run stored its first rows, so that a kill lands in
/// the sweep even when starting takes long (mpirun) and every round leaves
/// work for the next. With `mpi` (args run mpirun), odd rounds SIGKILL one
/// rank (mpirun must then end the job) and even rounds mpirun and every rank
/// (a dead node); no rank may outlive its round. After each kill, a reader
/// (graspx export) must read the database and the database must pass
/// `PRAGMA integrity_check`.
KillStats KillAndResume(std::vector<std::string> args, const fs::path& db, double startup, bool mpi,
                        const fs::path& reference, long expected, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> moment(0.0, 1.0);
  KillStats stats;
  for (int round = 0; round < Rounds(); ++round) {
    if (Rows(db) == expected) {
      // The resumed runs completed the sweep: check it and start afresh, so
      // that every round kills a run with work left.
      ExpectComplete(db, reference, expected);
      for (const char* suffix : {"", "-wal", "-shm", "-journal"}) fs::remove(db.string() + suffix);
      ++stats.completed;
    }
    const long before = Rows(db);
    Process p(args);
    bool wrote = false;
    if (round % 2 == 0) {
      std::this_thread::sleep_for(std::chrono::duration<double>(startup * moment(rng)));
    } else {
      const auto t0 = std::chrono::steady_clock::now();
      while (!p.Done() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
        if (Rows(db) > before) {
          wrote = true;
          break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
      std::this_thread::sleep_for(std::chrono::duration<double>(0.05 * moment(rng)));
    }
    if (!p.Done()) {
      if (mpi) ::kill(p.pid(), SIGSTOP);  // mpirun forks no rank while they are listed
      const std::vector<pid_t> ranks = mpi ? Children(p.pid()) : std::vector<pid_t>{};
      if (mpi) ::kill(p.pid(), SIGCONT);
      if (mpi && round % 2 == 1 && !ranks.empty()) {
        // One rank dies (SIGKILL); mpirun must end the job.
        ::kill(ranks[rng() % ranks.size()], SIGKILL);
        const auto t0 = std::chrono::steady_clock::now();
        while (!p.Done() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
          std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        EXPECT_TRUE(p.Done()) << "round " << round << ": mpirun did not end after a rank died";
        if (!p.Done()) p.Kill();
        const int code = p.Wait();
        EXPECT_NE(code, 0) << "round " << round << ": a killed rank, yet mpirun exited 0";
        ++stats.killed;
        if (wrote) ++stats.mid_sweep;
      } else {
        // The node dies: mpirun (or graspx) and every rank at once.
        for (pid_t r : ranks) ::kill(r, SIGKILL);
        p.Kill();
        if (p.Wait() == 128 + SIGKILL) {
          ++stats.killed;
          if (wrote) ++stats.mid_sweep;
        }
      }
      // No rank may outlive the round (up to 10 s for mpirun to end them).
      for (pid_t r : ranks) {
        for (int i = 0; i < 1000 && ::kill(r, 0) == 0; ++i) {
          std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        if (::kill(r, 0) == 0) {
          ADD_FAILURE() << "round " << round << ": rank " << r << " outlived mpirun";
          ::kill(r, SIGKILL);
        }
      }
      for (pid_t stray : ProcessesNaming(db)) {
        ADD_FAILURE() << "round " << round << ": process " << stray << " still runs on " << db;
        ::kill(stray, SIGKILL);
      }
    }
    if (fs::exists(db.string() + "-journal")) ++stats.hot_journals;
    if (fs::exists(db)) {
      // A reader (graspx export) copes with whatever the kill left (a hot
      // WAL or rollback journal) before any writer recovers it.
      const auto read = RunGraspx("export --db '" + db.string() + "' --output '" +
                                  (db.parent_path() / "read.csv").string() + "'");
      const bool has_schema =
          Query(db, "SELECT count(*) FROM sqlite_schema WHERE name = 'grasps'") == "1\n";
      if (has_schema) {
        EXPECT_EQ(read.exit_code, 0) << "after round " << round << ": " << read.err;
      }
      EXPECT_EQ(Query(db, "PRAGMA integrity_check"), "ok\n") << "after round " << round;
    }
  }
  std::cout << "killed " << stats.killed << " of " << Rounds() << " runs (" << stats.mid_sweep
            << " after they stored rows); " << stats.hot_journals
            << " left a hot rollback journal; resumed runs completed " << stats.completed
            << " sweep(s)\n";
  Process last(args);
  EXPECT_EQ(last.Wait(), 0) << "the resumed build failed";
  return stats;
}

TEST_F(MachineFailures, KilledThreadedBuildsResumeToTheSameRows) {
  ScratchDir dir;
  const std::string grid = "9x17x9";
  ASSERT_EQ(Process(BuildArgs(dir / "reference.db", grid, 2)).Wait(), 0);
  const KillStats s = KillAndResume(BuildArgs(dir / "k.db", grid, 2), dir / "k.db", 0.3, false,
                                    dir / "reference.db", 9 * 17 * 9, 13);
  EXPECT_GT(s.mid_sweep, 0) << "no build was killed in its sweep";
  ExpectComplete(dir / "k.db", dir / "reference.db", 9 * 17 * 9);
}

// Today's MPI build (every rank writes its own batches; issue 11 may move to
// one writer). mpirun puts each rank in a process group of its own, so the
// ranks are found as mpirun's children and killed one by one.
TEST_F(MachineFailures, KilledMpiBuildsResumeToTheSameRows) {
  if (std::system("command -v mpirun >/dev/null 2>&1") != 0) GTEST_SKIP() << "no mpirun";
  ScratchDir dir;
  const std::string grid = "12x24x12";  // ~1 s of sweep for 2 ranks
  ASSERT_EQ(Process(BuildArgs(dir / "reference.db", grid, 2)).Wait(), 0);
  std::vector<std::string> args = {"/usr/bin/env",    "mpirun", "--allow-run-as-root",
                                   "--oversubscribe", "-np",    "2"};
  for (const auto& a : BuildArgs(dir / "k.db", grid, 1)) args.push_back(a);
  const KillStats s = KillAndResume(args, dir / "k.db", 2.0, true,  // mpirun starts in ~1 s
                                    dir / "reference.db", 12 * 24 * 12, 17);
  EXPECT_GT(s.mid_sweep, 0) << "no MPI build was killed in its sweep";
  ExpectComplete(dir / "k.db", dir / "reference.db", 12 * 24 * 12);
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

// SIGINT and SIGTERM (in the default suite: a few seconds): the build stops
// after the batch it is computing, says so, exits 128 + the signal, keeps
// every committed batch, and a rerun completes the sweep.
TEST(BuildSignals, StopAfterTheCurrentBatchAndResume) {
  ScratchDir dir;
  const std::string grid = "9x17x9";
  const long total = 9 * 17 * 9;
  ASSERT_EQ(Process(BuildArgs(dir / "reference.db", grid, 2)).Wait(), 0);
  for (const int sig : {SIGINT, SIGTERM}) {
    const std::string name = sig == SIGINT ? "SIGINT" : "SIGTERM";
    SCOPED_TRACE(name);
    const fs::path db = dir / (name + ".db");
    Process p(BuildArgs(db, grid, 2), dir / "err.txt");
    const auto t0 = std::chrono::steady_clock::now();
    while (Rows(db) == 0 && !p.Done() &&
           std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    ASSERT_FALSE(p.Done()) << "the build ended before it could be signalled";
    ::kill(p.pid(), sig);
    EXPECT_EQ(p.Wait(), 128 + sig);
    const std::string err = ReadFile(dir / "err.txt");
    EXPECT_NE(err.find("graspx: error: build of " + db.string() + " stopped by " + name),
              std::string::npos)
        << err;
    EXPECT_NE(err.find("run the same command again to resume"), std::string::npos) << err;
    EXPECT_EQ(Query(db, "PRAGMA integrity_check"), "ok\n");
    const long rows = Rows(db);
    EXPECT_GT(rows, 0);
    EXPECT_LT(rows, total) << "the build should have stopped early";
    EXPECT_EQ(rows % 7, 0) << "whole batches of --batch 7 only";
    EXPECT_EQ(Query(db, "SELECT state FROM builds"), "running\n") << "not complete";
    EXPECT_EQ(Process(BuildArgs(db, grid, 2)).Wait(), 0) << "the rerun failed";
    ExpectComplete(db, dir / "reference.db", total);
    EXPECT_EQ(Query(db, "SELECT state FROM builds"), "complete\n");
  }
}

/// A closed UV sphere of radius 5 cm with `n` x `n` quads (2 n (n - 1)
/// triangles) as a binary STL (normals left zero: readers recompute them).
void WriteSphereStl(const fs::path& path, int n) {
  using P = std::array<float, 3>;
  auto at = [&](int i, int j) {  // i: latitude 0..n, j: longitude
    const double theta = M_PI * i / n, phi = 2 * M_PI * (j % n) / n;
    return P{static_cast<float>(0.05 * std::sin(theta) * std::cos(phi)),
             static_cast<float>(0.05 * std::sin(theta) * std::sin(phi)),
             static_cast<float>(0.05 * std::cos(theta))};
  };
  std::string bytes(84, '\0');
  std::uint32_t count = 0;
  auto add = [&](const P& a, const P& b, const P& c) {
    bytes.append(12, '\0');
    for (const P* p : {&a, &b, &c}) bytes.append(reinterpret_cast<const char*>(p->data()), 12);
    bytes.append(2, '\0');
    ++count;
  };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i > 0) add(at(i, j), at(i + 1, j), at(i, j + 1));
      if (i < n - 1) add(at(i, j + 1), at(i + 1, j), at(i + 1, j + 1));
    }
  }
  std::memcpy(&bytes[80], &count, 4);
  std::ofstream(path, std::ios::binary) << bytes;
}

// Resource limits (docs/reliability.md): a mesh of a million triangles is
// handled, or refused with a message, never an out-of-memory kill; with a
// small import memory limit it is refused naming the file.
TEST_F(MachineFailures, MillionTriangleMeshIsHandledOrRefused) {
  ScratchDir dir;
  const fs::path mesh = dir / "sphere.stl";
  WriteSphereStl(mesh, 708);  // 1,001,112 triangles, 50 MB
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = RunGraspx("object-info --object '" + mesh.string() + "' --json");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 2) << "exit " << r.exit_code << ":\n" << r.err;
  if (r.exit_code == 2) {
    EXPECT_NE(r.err.find("sphere.stl"), std::string::npos) << r.err;
  }
  std::cout << "1,001,112 triangles: exit " << r.exit_code << " in " << seconds << " s\n";
  ::setenv("GRASPX_IMPORT_MEMORY_MB", "64", 1);
  const auto small = RunGraspx("object-info --object '" + mesh.string() + "' --json");
  ::unsetenv("GRASPX_IMPORT_MEMORY_MB");
  EXPECT_EQ(small.exit_code, 2) << small.err;
  EXPECT_NE(small.err.find("graspx: error: "), std::string::npos) << small.err;
  EXPECT_NE(small.err.find("sphere.stl"), std::string::npos) << small.err;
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
  // Reading needs no write access (the database at rest has no -wal/-shm).
  const auto read =
      RunGraspx("export --db '" + db.string() + "' --output '" + (dir / "read.csv").string() + "'");
  EXPECT_EQ(read.exit_code, 0) << read.err;
  EXPECT_EQ(ReadFile(db), before);
}

}  // namespace
