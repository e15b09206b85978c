// The atomic file writer: complete or absent, an existing file untouched on
// failure, no temporary left behind.
#include "graspx/core/atomic_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <stdexcept>

#include <gtest/gtest.h>

#include "../test_util.h"
#include "graspx/core/input_error.h"

namespace graspx::core {
namespace {

namespace fs = std::filesystem;
using test::ReadFile;
using test::ScratchDir;

/// Files in `dir` (names), to check that nothing temporary is left.
std::vector<std::string> Names(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(AtomicFile, WritesAndReplaces) {
  ScratchDir dir;
  WriteFileAtomically(dir / "a.csv", "x,y\n1,2\n");
  EXPECT_EQ(ReadFile(dir / "a.csv"), "x,y\n1,2\n");
  WriteFileAtomically(dir / "a.csv", [](std::ostream& out) { out << "new\n"; });
  EXPECT_EQ(ReadFile(dir / "a.csv"), "new\n");
  EXPECT_EQ(Names(dir.path()), (std::vector<std::string>{"a.csv"}));
}

TEST(AtomicFile, RelativePathInTheWorkingDirectory) {
  ScratchDir dir;
  const fs::path cwd = fs::current_path();
  fs::current_path(dir.path());
  WriteFileAtomically("rel.txt", "hello");
  fs::current_path(cwd);
  EXPECT_EQ(ReadFile(dir / "rel.txt"), "hello");
}

TEST(AtomicFile, FailingWriterLeavesTheOldFileAndNoTemporary) {
  ScratchDir dir;
  test::WriteFile(dir / "keep.txt", "old");
  EXPECT_THROW(WriteFileAtomically(dir / "keep.txt",
                                   [](std::ostream& out) {
                                     out << "half";
                                     throw std::runtime_error("writer failed");
                                   }),
               std::runtime_error);
  EXPECT_EQ(ReadFile(dir / "keep.txt"), "old");
  EXPECT_EQ(Names(dir.path()), (std::vector<std::string>{"keep.txt"}));
}

TEST(AtomicFile, BadPathsNameThePath) {
  ScratchDir dir;
  const fs::path missing = dir / "no_such_dir" / "x.csv";
  EXPECT_INPUT_ERROR(WriteFileAtomically(missing, "x"), missing.string(), "does not exist");
  EXPECT_INPUT_ERROR(WriteFileAtomically(dir.path(), "x"), "is a directory");
  EXPECT_INPUT_ERROR(CheckWritablePath(missing), "does not exist");
  EXPECT_INPUT_ERROR(CheckWritablePath(""), "empty");
  EXPECT_NO_THROW(CheckWritablePath(dir / "fine.csv"));
}

TEST(AtomicFile, UnwritableDirectoryIsAnInputError) {
  if (::geteuid() == 0) GTEST_SKIP() << "root writes into read-only directories";
  ScratchDir dir;
  fs::create_directory(dir / "ro");
  ::chmod((dir / "ro").c_str(), 0555);
  EXPECT_INPUT_ERROR(WriteFileAtomically(dir / "ro" / "x.csv", "x"), "x.csv", "temporary");
  ::chmod((dir / "ro").c_str(), 0755);
}

TEST(AtomicFile, WriterThatNamesTheFileMovesSideFilesToo) {
  ScratchDir dir;
  WriteFileAtomicallyVia(dir / "scene.obj", [&](const fs::path& temp) {
    EXPECT_EQ(temp.filename(), "scene.obj");
    EXPECT_EQ(temp.parent_path().parent_path(), dir.path());  // beside the target
    test::WriteFile(temp, "mtllib scene.mtl\n");
    test::WriteFile(temp.parent_path() / "scene.mtl", "newmtl a\n");
  });
  EXPECT_EQ(Names(dir.path()), (std::vector<std::string>{"scene.mtl", "scene.obj"}));
  EXPECT_EQ(ReadFile(dir / "scene.mtl"), "newmtl a\n");
  // A writer that creates nothing is an error, and nothing appears.
  EXPECT_INPUT_ERROR(WriteFileAtomicallyVia(dir / "none.obj", [](const fs::path&) {}), "none.obj",
                     "not written");
  EXPECT_EQ(Names(dir.path()), (std::vector<std::string>{"scene.mtl", "scene.obj"}));
}

}  // namespace
}  // namespace graspx::core
