// The hostile-input corpus (tests/hostile/, written by make_corpus.py, and
// the broken databases made below) through every command that reads each
// kind of input. interface.md: bad input ends with exit 2 and one
// `graspx: error:` line naming the file, field or value at fault, within
// seconds, and never damages a file: every file of the run's directory (the
// existing database, the output files named on the command line, the broken
// database itself) is byte-for-byte the same afterwards, and no file appears.
//
// expected.tsv lists every input with its outcome: `error` (every command
// exits 2; the error line contains the third column) or `warning` (usable
// input: object-info exits 0 with a `graspx: warning:` line containing the
// third column; the other commands must still end with 0 or 2 and a message).
// GRASPX_HOSTILE_TIMEOUT (seconds, default 20) bounds each run.
#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <sqlite3.h>

#include "../test_util.h"

namespace {

namespace fs = std::filesystem;
using graspx::test::ReadFile;
using graspx::test::ScratchDir;
using graspx::test::WriteFile;

const fs::path kCorpus = fs::path(GRASPX_SOURCE_DIR) / "tests" / "hostile";

double TimeoutSeconds() {
  const char* env = std::getenv("GRASPX_HOSTILE_TIMEOUT");
  return env != nullptr ? std::atof(env) : 20.0;
}

std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

struct Outcome {
  int exit_code = -1;
  double seconds = 0;
  std::string out, err;
};

/// Runs `graspx <args>` in `cwd` under a watchdog (`timeout -s KILL`).
Outcome RunIn(const fs::path& cwd, const std::string& args) {
  ScratchDir logs;
  // A 3 s import limit (instead of 10 s) keeps the PLY/GLB files that make
  // assimp loop quick to refuse; the limit itself is what they test.
  const std::string cmd =
      "cd " + Quote(cwd.string()) + " && GRASPX_IMPORT_TIMEOUT=3 timeout -s KILL " +
      std::to_string(TimeoutSeconds()) + " " + Quote(GRASPX_EXE) + " " + args + " >" +
      Quote((logs / "out").string()) + " 2>" + Quote((logs / "err").string()) + " </dev/null";
  const auto t0 = std::chrono::steady_clock::now();
  const int status = std::system(cmd.c_str());
  Outcome r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = ReadFile(logs / "out");
  r.err = ReadFile(logs / "err");
  return r;
}

/// Every file under `dir` with its contents (a directory maps to "<dir>").
std::map<std::string, std::string> Snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    files[fs::relative(e.path(), dir).string()] =
        e.is_directory() ? std::string("<dir>") : ReadFile(e.path());
  }
  return files;
}

/// What differs between two snapshots ("" if nothing): file names and
/// sizes, never the contents (databases are binary and large).
std::string Changes(const std::map<std::string, std::string>& before,
                    const std::map<std::string, std::string>& after) {
  std::string out;
  for (const auto& [name, bytes] : before) {
    auto it = after.find(name);
    if (it == after.end()) {
      out += "  removed " + name + "\n";
    } else if (it->second != bytes) {
      std::size_t at = 0;
      while (at < bytes.size() && at < it->second.size() && bytes[at] == it->second[at]) ++at;
      out += "  changed " + name + " (" + std::to_string(bytes.size()) + " -> " +
             std::to_string(it->second.size()) + " bytes, first difference at byte " +
             std::to_string(at) + ")\n";
    }
  }
  for (const auto& [name, bytes] : after) {
    if (before.count(name) == 0) {
      out += "  created " + name + " (" + std::to_string(bytes.size()) + " bytes)\n";
    }
  }
  return out;
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream ss(text);
  for (std::string line; std::getline(ss, line);) lines.push_back(line);
  return lines;
}

/// The run's `graspx: error:` lines.
std::vector<std::string> ErrorLines(const Outcome& r) {
  std::vector<std::string> out;
  for (const auto& l : Lines(r.err)) {
    if (l.rfind("graspx: error: ", 0) == 0) out.push_back(l);
  }
  return out;
}

/// A small valid database and scene, made once per test process.
struct Fixtures {
  fs::path dir;
  fs::path db;     ///< kinematic orange x barrett wrap, 2x2x2 grid
  fs::path scene;  ///< orange alone on the table
};

const Fixtures& GetFixtures() {
  static ScratchDir scratch;
  static const Fixtures f = [] {
    Fixtures x{scratch.path(), scratch / "good.db", scratch / "good.scene.json"};
    const Outcome r = RunIn(x.dir,
                            "build --db good.db --object orange --hand barrett --grasp wrap "
                            "--grid 2x2x2 --threads 1 --quiet");
    if (r.exit_code != 0) {
      ADD_FAILURE() << "cannot build the fixture database: " << r.err;
    }
    WriteFile(x.scene,
              R"({"objects": [{"name": "orange", "pose": [0.6, 0.0, 0.0]}], "target": "orange",
                  "hand": "barrett", "grasp": "wrap"})");
    return x;
  }();
  return f;
}

// --- The table of expectations ---------------------------------------------

struct Expectation {
  std::string input;    ///< path relative to tests/hostile
  std::string outcome;  ///< "error" or "warning"
  std::string names;    ///< what the message line must contain
};

std::map<std::string, Expectation> ReadExpectations() {
  std::map<std::string, Expectation> table;
  std::ifstream in(kCorpus / "expected.tsv");
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::stringstream ss(line);
    Expectation e;
    std::getline(ss, e.input, '\t');
    std::getline(ss, e.outcome, '\t');
    std::getline(ss, e.names);
    table[e.input] = e;
  }
  return table;
}

/// Kind of an input file by its place and name ("" = not a command input:
/// a URDF is read through the .hand.json next to it).
std::string KindOf(const fs::path& rel) {
  const std::string dir = rel.begin()->string();
  const std::string name = rel.filename().string();
  auto ends = [&](const std::string& s) {
    return name.size() >= s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0;
  };
  if (dir == "mesh") return "mesh";
  if (dir == "object" && ends(".object.json")) return "mesh";  // read like a mesh
  if (dir == "hand" && ends(".hand.json")) return "hand";
  if (dir == "scene") return "scene";
  if (dir == "manifest") return "manifest";
  if (dir == "quality") return "quality";
  return "";
}

// --- Commands by kind of input ---------------------------------------------

/// One command line; {in} is the input, {db} a copy of the valid database,
/// {scene} a scene whose target is the input, {dir} the run's directory.
struct Command {
  std::string kind;
  std::string name;
  std::string args;
};

const std::vector<Command>& FileCommands() {
  static const std::vector<Command> commands = {
      {"mesh", "object_info", "object-info --object {in} --json"},
      {"mesh", "simulate",
       "simulate --object {in} --hand barrett --grasp wrap --approach 0.5,0,0 "
       "--export existing.obj"},
      {"mesh", "build",
       "build --db {db} --object {in} --hand barrett --grasp wrap --grid 1x1x1 --threads 1"},
      {"mesh", "query", "query --db {db} --scene {scene} --export existing.obj"},
      {"hand", "hands", "hands --hand {in}"},
      {"hand", "map", "map --human 'Large Diameter' --hand {in}"},
      {"hand", "simulate",
       "simulate --object orange --hand {in} --grasp wrap --approach 0.5,0,0 "
       "--export existing.obj"},
      {"hand", "build",
       "build --db {db} --object orange --hand {in} --grasp all --grid 1x1x1 --threads 1"},
      {"scene", "query", "query --db {db} --scene {in} --export existing.obj"},
      {"manifest", "build", "build --db {db} --manifest {in} --threads 1"},
      {"quality", "quality", "quality --input {in}"},
  };
  return commands;
}

std::string Substitute(std::string s, const std::map<std::string, std::string>& vars) {
  for (const auto& [k, v] : vars) {
    for (std::size_t at; (at = s.find(k)) != std::string::npos;) s.replace(at, k.size(), v);
  }
  return s;
}

/// Checks one run of a hostile input; `expect_clean_error` false allows a
/// success (exit 0) but still no crash, hang or damage.
void CheckRun(const std::string& what, const Outcome& r, bool expect_clean_error,
              const std::string& names, const std::map<std::string, std::string>& before,
              const std::map<std::string, std::string>& after) {
  SCOPED_TRACE(what);
  EXPECT_LT(r.seconds, TimeoutSeconds()) << "took " << r.seconds << " s (hang?)";
  const auto errors = ErrorLines(r);
  if (expect_clean_error || r.exit_code != 0) {
    EXPECT_EQ(r.exit_code, 2) << r.err;
    ASSERT_EQ(errors.size(), 1u) << "expected one graspx: error: line in:\n" << r.err;
    EXPECT_NE(errors[0].find(names), std::string::npos)
        << "the error line should name '" << names << "':\n"
        << errors[0];
    EXPECT_EQ(Lines(r.err).back(), errors[0]) << "the error line should come last:\n" << r.err;
    const std::string changes = Changes(before, after);
    EXPECT_TRUE(changes.empty()) << "a failed command changed or created a file:\n" << changes;
  }
}

class HostileFiles : public ::testing::TestWithParam<Command> {};

TEST_P(HostileFiles, EndsCleanly) {
  const Command& cmd = GetParam();
  const auto table = ReadExpectations();
  int inputs = 0;
  for (const auto& entry : fs::recursive_directory_iterator(kCorpus)) {
    if (!entry.is_regular_file()) continue;
    const fs::path rel = fs::relative(entry.path(), kCorpus);
    if (KindOf(rel) != cmd.kind) continue;
    ++inputs;
    auto it = table.find(rel.string());
    if (it == table.end()) {
      ADD_FAILURE() << rel << " is not listed in tests/hostile/expected.tsv";
      continue;
    }
    const Expectation& e = it->second;
    ScratchDir run;
    fs::copy_file(GetFixtures().db, run / "existing.db");
    WriteFile(run / "existing.obj", "# an existing file that a failed command must not touch\n");
    const std::string input = entry.path().string();
    WriteFile(run / "target.scene.json",
              R"({"objects": [{"name": "target", "file": ")" + input +
                  R"(", "pose": [0.6, 0.0, 0.0]}], "target": "target", "hand": "barrett"})");
    const std::string args = Substitute(
        cmd.args,
        {{"{in}", Quote(input)}, {"{db}", "existing.db"}, {"{scene}", "target.scene.json"}});
    const std::string input_before = ReadFile(entry.path());
    const auto before = Snapshot(run.path());
    const Outcome r = RunIn(run.path(), args);
    const auto after = Snapshot(run.path());
    EXPECT_EQ(ReadFile(entry.path()), input_before) << rel << " was changed";
    const bool error = e.outcome == "error";
    if (e.outcome == "warning" && cmd.name == "object_info") {
      SCOPED_TRACE(rel.string() + ": graspx " + args);
      EXPECT_EQ(r.exit_code, 0) << r.err;
      EXPECT_NE(r.err.find("graspx: warning: "), std::string::npos) << r.err;
      EXPECT_NE(r.err.find(e.names), std::string::npos) << r.err;
      continue;
    }
    CheckRun(rel.string() + ": graspx " + args, r, error, e.names, before, after);
  }
  EXPECT_GT(inputs, 0) << "no " << cmd.kind << " input in " << kCorpus;
}

INSTANTIATE_TEST_SUITE_P(Corpus, HostileFiles, ::testing::ValuesIn(FileCommands()),
                         [](const auto& info) { return info.param.kind + "_" + info.param.name; });

TEST(HostileCorpus, EveryListedInputExists) {
  for (const auto& [input, e] : ReadExpectations()) {
    EXPECT_TRUE(fs::is_regular_file(kCorpus / input)) << input << " is listed but missing";
    EXPECT_TRUE(e.outcome == "error" || e.outcome == "warning") << input << ": " << e.outcome;
    EXPECT_FALSE(e.names.empty()) << input << ": say what the message must name";
  }
}

// --- Broken databases ------------------------------------------------------

void Sql(const fs::path& db, const std::string& sql) {
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  char* msg = nullptr;
  const int rc = sqlite3_exec(h, sql.c_str(), nullptr, nullptr, &msg);
  const std::string error = msg != nullptr ? msg : "";
  sqlite3_free(msg);
  sqlite3_close(h);
  ASSERT_EQ(rc, SQLITE_OK) << error;
}

/// A broken database: how to make it at `path` (a copy of the valid
/// database is given), and whether commands that create a missing database
/// (build, merge's output) may accept it.
struct BrokenDb {
  std::string name;
  std::function<void(const fs::path& path, const fs::path& good)> make;
  std::string names;       ///< what the error line must contain
  bool creatable = false;  ///< build/merge --db may create or adopt it
};

std::string Head(const fs::path& p, double fraction) {
  const std::string bytes = ReadFile(p);
  return bytes.substr(0, static_cast<std::size_t>(fraction * bytes.size()));
}

const std::vector<BrokenDb>& BrokenDbs() {
  static const std::vector<BrokenDb> dbs = {
      {"directory", [](const fs::path& p, const fs::path&) { fs::create_directory(p); },
       "is a directory"},
      {"missing", [](const fs::path&, const fs::path&) {}, "no such file", true},
      {"empty_file", [](const fs::path& p, const fs::path&) { WriteFile(p, ""); },
       "an empty SQLite file", true},
      {"not_sqlite",
       [](const fs::path& p, const fs::path&) { WriteFile(p, "object,hand\norange,barrett\n"); },
       "broken.db"},
      {"truncated", [](const fs::path& p, const fs::path& good) { WriteFile(p, Head(good, 0.5)); },
       "broken.db"},
      {"header_only",
       [](const fs::path& p, const fs::path& good) { WriteFile(p, ReadFile(good).substr(0, 100)); },
       "broken.db"},
      {"other_schema",
       [](const fs::path& p, const fs::path&) {
         Sql(p, "CREATE TABLE grasps (id INTEGER, note TEXT); INSERT INTO grasps VALUES (1, 'x');");
       },
       "broken.db"},
      {"newer_schema",
       [](const fs::path& p, const fs::path& good) {
         fs::copy_file(good, p);
         Sql(p, "PRAGMA user_version = 999");
       },
       "schema version 999"},
      {"meta_disagrees",
       [](const fs::path& p, const fs::path& good) {
         fs::copy_file(good, p);
         Sql(p, "UPDATE meta SET value = '999' WHERE key = 'schema_version'");
       },
       "broken.db"},
      {"grasps_table_dropped",
       [](const fs::path& p, const fs::path& good) {
         fs::copy_file(good, p);
         Sql(p, "DROP VIEW grasps");
       },
       "broken.db"},
      {"pages_zeroed",
       [](const fs::path& p, const fs::path& good) {
         std::string bytes = ReadFile(good);
         for (std::size_t i = 4096; i < bytes.size(); ++i) bytes[i] = '\0';
         WriteFile(p, bytes);
       },
       "broken.db"},
  };
  return dbs;
}

struct DbCommand {
  std::string name;
  std::string args;  ///< {in}: the broken database
  bool creates;      ///< creates a missing database
};

const std::vector<DbCommand>& DbCommands() {
  static const std::vector<DbCommand> commands = {
      {"query", "query --db {in} --scene {scene} --export existing.obj", false},
      {"export", "export --db {in} --output existing.csv", false},
      {"robustness",
       "robustness --db {in} --object orange --hand barrett --grasp wrap --errors 0.01 "
       "--trials 1 --csv existing.csv",
       false},
      {"merge_input", "merge --db existing.db {in}", false},
      {"merge_output", "merge --db {in} existing.db", true},
      {"build",
       "build --db {in} --object orange --hand barrett --grasp wrap --grid 1x1x1 --threads 1",
       true},
  };
  return commands;
}

class HostileDatabases : public ::testing::TestWithParam<DbCommand> {};

TEST_P(HostileDatabases, EndCleanly) {
  const DbCommand& cmd = GetParam();
  for (const BrokenDb& b : BrokenDbs()) {
    if (b.creatable && cmd.creates) continue;  // e.g. build creates a missing database
    ScratchDir run;
    fs::copy_file(GetFixtures().db, run / "existing.db");
    WriteFile(run / "existing.obj", "# an existing file that a failed command must not touch\n");
    WriteFile(run / "existing.csv", "an existing file that a failed command must not touch\n");
    fs::copy_file(GetFixtures().scene, run / "good.scene.json");
    b.make(run / "broken.db", GetFixtures().db);
    const std::string args =
        Substitute(cmd.args, {{"{in}", "broken.db"}, {"{scene}", "good.scene.json"}});
    const auto before = Snapshot(run.path());
    const Outcome r = RunIn(run.path(), args);
    CheckRun(b.name + " database: graspx " + args, r, true, b.names, before, Snapshot(run.path()));
  }
}

INSTANTIATE_TEST_SUITE_P(Corpus, HostileDatabases, ::testing::ValuesIn(DbCommands()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
