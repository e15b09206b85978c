#pragma once
// Shared helpers for the test suite: run the graspx executable, make scratch
// files, find the repository's YCB meshes, check input errors.
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <typeinfo>
#include <vector>

#include <gtest/gtest.h>

#include "graspx/core/input_error.h"

namespace graspx::test {

struct RunResult {
  int exit_code = -1;  ///< exit status; 128 + signal if killed by a signal
  std::string out;     ///< stdout
  std::string err;     ///< stderr
};

/// A fresh directory under the system temp dir, removed by the destructor.
class ScratchDir {
 public:
  ScratchDir() {
    std::string templ = (std::filesystem::temp_directory_path() / "graspx_test_XXXXXX").string();
    path_ = mkdtemp(templ.data());
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

inline void WriteFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

/// Runs `graspx <args>` through the shell (args are passed verbatim, so quote
/// them as a shell would), capturing stdout and stderr.
inline RunResult RunGraspx(const std::string& args) {
  ScratchDir dir;
  const auto out = dir / "out.txt";
  const auto err = dir / "err.txt";
  const std::string cmd = std::string("'") + GRASPX_EXE + "' " + args + " >'" + out.string() +
                          "' 2>'" + err.string() + "' </dev/null";
  const int status = std::system(cmd.c_str());
  RunResult r;
  if (WIFEXITED(status)) {
    r.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    r.exit_code = 128 + WTERMSIG(status);
  }
  r.out = ReadFile(out);
  r.err = ReadFile(err);
  return r;
}

/// The repository's copy of the YCB meshes (data/ycb, CC BY 4.0, see its
/// README.md): <object>/<ycb id>_google_16k_textured.obj.
inline std::filesystem::path YcbDir() { return GRASPX_YCB_DIR; }

/// Checks that `message` contains every one of `needles` (the parts of
/// EXPECT_INPUT_ERROR's check that are not macro work).
inline ::testing::AssertionResult MessageContains(const std::string& message,
                                                  const std::vector<std::string>& needles) {
  for (const std::string& n : needles) {
    if (message.find(n) == std::string::npos) {
      return ::testing::AssertionFailure() << "message \"" << message << "\" lacks \"" << n << "\"";
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace graspx::test

/// EXPECT_INPUT_ERROR(statement, "substring", ...): `statement` throws
/// graspx::core::InputError whose message contains every substring. Any other
/// exception, or none, fails the test.
#define EXPECT_INPUT_ERROR(statement, ...)                                                       \
  do {                                                                                           \
    try {                                                                                        \
      statement;                                                                                 \
      ADD_FAILURE() << "expected graspx::core::InputError from: " #statement;                    \
    } catch (const ::graspx::core::InputError& graspx_input_error_) {                            \
      EXPECT_TRUE(::graspx::test::MessageContains(graspx_input_error_.what(),                    \
                                                  std::vector<std::string>{__VA_ARGS__}))        \
          << "from: " #statement;                                                                \
    } catch (const std::exception& graspx_other_error_) {                                        \
      ADD_FAILURE() << "expected graspx::core::InputError from: " #statement ", got "            \
                    << typeid(graspx_other_error_).name() << ": " << graspx_other_error_.what(); \
    }                                                                                            \
  } while (false)
