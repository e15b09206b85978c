// The data dir lookup: the environment override, the build tree, and an
// installed prefix wherever it is moved (a copy of the built library in a
// fresh <prefix>/lib, loaded with dlopen, must find <prefix>/share/graspx).
#include "graspx/core/data_dir.h"

#include <dlfcn.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <string>

#include "../test_util.h"

namespace graspx::core {
namespace {

namespace fs = std::filesystem;

class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value != nullptr) {
      ::setenv(name, value, 1);
    } else {
      ::unsetenv(name);
    }
  }
  ~ScopedEnv() {
    if (old_.empty()) {
      ::unsetenv(name_);
    } else {
      ::setenv(name_, old_.c_str(), 1);
    }
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::string old_;
};

bool Same(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  return fs::equivalent(a, b, ec);
}

TEST(DataDir, EnvironmentOverridesEverything) {
  const ScopedEnv env("GRASPX_DATA_DIR", "/no/such/graspx/data");
  EXPECT_EQ(DataDir(), fs::path("/no/such/graspx/data"));
}

TEST(DataDir, EmptyEnvironmentIsIgnored) {
  const ScopedEnv env("GRASPX_DATA_DIR", "");
  EXPECT_TRUE(Same(DataDir(), GRASPX_SOURCE_DIR));
}

TEST(DataDir, BuildTreeUsesTheSourceTree) {
  const ScopedEnv env("GRASPX_DATA_DIR", nullptr);
  const fs::path dir = DataDir();
  EXPECT_TRUE(Same(dir, GRASPX_SOURCE_DIR)) << dir;
  EXPECT_TRUE(fs::exists(dir / "objects/models/mug.json"));
  EXPECT_TRUE(fs::exists(dir / "hands/models/barrett/barrett.hand.json"));
}

using DataDirFn = fs::path (*)();

// Loads a copy of the built library from <prefix>/lib and calls its DataDir.
class MovedInstall : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(prefix_.path() / "lib");
    const fs::path copy = prefix_.path() / "lib" / fs::path(GRASPX_CORE_LIBRARY).filename();
    fs::copy_file(GRASPX_CORE_LIBRARY, copy);
    handle_ = dlopen(copy.c_str(), RTLD_NOW | RTLD_LOCAL);
    ASSERT_NE(handle_, nullptr) << dlerror();
    // The mangled name of graspx::core::DataDir, as the loader knows it.
    Dl_info info{};
    ASSERT_NE(dladdr(reinterpret_cast<void*>(&DataDir), &info), 0);
    ASSERT_NE(info.dli_sname, nullptr);
    fn_ = reinterpret_cast<DataDirFn>(dlsym(handle_, info.dli_sname));
    ASSERT_NE(fn_, nullptr) << dlerror();
    ASSERT_NE(reinterpret_cast<void*>(fn_), reinterpret_cast<void*>(&DataDir))
        << "dlopen returned the library already loaded, not the copy";
  }
  void TearDown() override {
    if (handle_ != nullptr) dlclose(handle_);
  }
  test::ScratchDir prefix_;
  void* handle_ = nullptr;
  DataDirFn fn_ = nullptr;
};

TEST_F(MovedInstall, FindsTheModelsRelativeToThePrefix) {
  const ScopedEnv env("GRASPX_DATA_DIR", nullptr);
  const fs::path share = prefix_.path() / "share" / "graspx";
  fs::create_directories(share);
  EXPECT_TRUE(Same(fn_(), share)) << fn_();
}

TEST_F(MovedInstall, NeverFallsBackToTheSourceTree) {
  const ScopedEnv env("GRASPX_DATA_DIR", nullptr);
  // No share/graspx in the prefix: the answer is where the models should be.
  const fs::path dir = fn_();
  EXPECT_FALSE(Same(dir, GRASPX_SOURCE_DIR)) << dir;
  EXPECT_EQ(dir.lexically_normal(),
            (fs::canonical(prefix_.path()) / "share" / "graspx").lexically_normal());
}

TEST_F(MovedInstall, EnvironmentStillOverrides) {
  const ScopedEnv env("GRASPX_DATA_DIR", "/elsewhere");
  EXPECT_EQ(fn_(), fs::path("/elsewhere"));
}

}  // namespace
}  // namespace graspx::core
