// `graspx hands` and `graspx map`: JSON contract and bad input.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../test_util.h"

namespace {

using graspx::test::RunGraspx;
using graspx::test::ScratchDir;
using graspx::test::WriteFile;
using nlohmann::json;

void ExpectUsageError(const graspx::test::RunResult& r, const std::string& needle) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err.rfind("graspx: error:", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(CliHands, ListsHandsAsJson) {
  const auto r = RunGraspx("hands --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  ASSERT_EQ(doc["hands"].size(), 2u);
  EXPECT_EQ(doc["hands"][0]["name"], "barrett");
  EXPECT_EQ(doc["hands"][0]["dofs"], 4);
  EXPECT_EQ(doc["hands"][1]["name"], "robonaut");
  EXPECT_EQ(doc["hands"][1]["dofs"], 12);
  EXPECT_EQ(doc["hands"][1]["dof_names"].size(), 12u);
  const json& types = doc["hands"][0]["grasp_types"];
  ASSERT_EQ(types.size(), 3u);
  EXPECT_EQ(types[0]["name"], "wrap");
  EXPECT_EQ(types[0]["kind"], "power");
  EXPECT_EQ(types[1]["name"], "two_finger_thumb");
  EXPECT_EQ(types[1]["kind"], "precision");
  EXPECT_EQ(doc["hands"][1]["grasp_types"].size(), 5u);
  EXPECT_EQ(doc["hands"][1]["grasp_types"][2]["name"], "platform");
  EXPECT_EQ(doc["hands"][1]["grasp_types"][2]["kind"], "power");
}

TEST(CliHands, TableAndSingleHand) {
  const auto r = RunGraspx("hands");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("robonaut"), std::string::npos);
  EXPECT_NE(r.out.find("precision_disc (precision)"), std::string::npos);
  const auto one = RunGraspx("hands --hand robonaut --json");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(json::parse(one.out)["hands"].size(), 1u);
  ExpectUsageError(RunGraspx("hands --hand shadow"), "shadow");
}

TEST(CliMap, SingleMappingJson) {
  const auto r = RunGraspx("map --human 'Large Diameter' --hand robonaut --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  EXPECT_EQ(doc["human"], "Large Diameter");
  EXPECT_EQ(doc["hand"], "robonaut");
  EXPECT_EQ(doc["grasp"], "thumb_wrap");
  EXPECT_EQ(doc["kind"], "power");
  const auto r2 = RunGraspx("map --human three_finger_thumb --hand barrett --json");
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_EQ(json::parse(r2.out)["grasp"], "two_finger_thumb");
  EXPECT_EQ(json::parse(r2.out)["kind"], "precision");
}

TEST(CliMap, WholeTableHasTwentyCells) {
  const auto r = RunGraspx("map --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  ASSERT_EQ(doc["mappings"].size(), 20u);
  int platform = 0;
  for (const json& m : doc["mappings"])
    if (m["human"] == "Platform")
      platform += m["grasp"] == (m["hand"] == "barrett" ? "wrap" : "platform");
  EXPECT_EQ(platform, 2);
  const auto both = RunGraspx("map --human 'precision disc' --json");
  ASSERT_EQ(both.exit_code, 0) << both.err;
  EXPECT_EQ(json::parse(both.out)["mappings"].size(), 2u);
  const auto table = RunGraspx("map --human platform");
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("platform"), std::string::npos);
}

TEST(CliMap, BadInput) {
  ExpectUsageError(RunGraspx("map --human 'karate chop' --hand barrett"), "karate chop");
  ExpectUsageError(RunGraspx("map --human large_diameter --hand shadow --json"), "shadow");
  ExpectUsageError(RunGraspx("map --human large_diameter --hand /nonexistent/x.hand.json"),
                   "/nonexistent/x.hand.json");
}

TEST(CliHands, MalformedFilesExitTwo) {
  ScratchDir dir;
  const auto bad_json = dir / "bad.hand.json";
  WriteFile(bad_json, "{ not json");
  ExpectUsageError(RunGraspx("hands --hand '" + bad_json.string() + "'"), bad_json.string());
  const auto no_urdf = dir / "nourdf.hand.json";
  WriteFile(no_urdf, R"({"name": "x", "urdf": "missing.urdf", "palm_frame": {}, "dofs": []})");
  ExpectUsageError(RunGraspx("map --human platform --hand '" + no_urdf.string() + "'"),
                   "missing.urdf");
  const auto bad_urdf = dir / "badurdf.hand.json";
  WriteFile(dir / "bad.urdf", "<robot name='x'><link name='a'>");
  WriteFile(bad_urdf, R"({"name": "x", "urdf": "bad.urdf", "palm_frame": {}, "dofs": []})");
  ExpectUsageError(RunGraspx("hands --json --hand '" + bad_urdf.string() + "'"), "bad.urdf");
}

}  // namespace
