// The executable's top level: help, version, unknown commands.
#include <gtest/gtest.h>

#include "../test_util.h"

using graspx::test::RunGraspx;

TEST(CliMain, HelpExitsZero) {
  const auto r = RunGraspx("--help");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("graspx"), std::string::npos);
}

TEST(CliMain, VersionExitsZero) {
  const auto r = RunGraspx("--version");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(r.out.empty());
}

TEST(CliMain, UnknownCommandIsUsageError) {
  const auto r = RunGraspx("no-such-command");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("graspx: error:", 0), 0u) << r.err;
}

TEST(CliMain, NoCommandIsUsageError) {
  const auto r = RunGraspx("");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("graspx: error:", 0), 0u) << r.err;
}
