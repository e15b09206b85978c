// CLI tests of `simulate --dynamic [--log]` and `build --dynamic`.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../test_util.h"
#include "sql_reader.h"

namespace graspx::test {
namespace {

using nlohmann::json;

// A side wrap of the rice box (approach (pi/2, 10 * 2 pi / 17, 0)).
const char* kWrap =
    "simulate --object rice_box --hand barrett --grasp wrap --approach "
    "1.5707963,3.69599135716446,0 --dynamic";

TEST(DynamicsCli, SimulateDynamicJsonHasTheInterfaceFields) {
  ScratchDir dir;
  const std::string log = (dir / "log.csv").string();
  const RunResult r = RunGraspx(std::string(kWrap) + " --json --log " + log);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  EXPECT_EQ(doc["mode"], "dynamic");
  EXPECT_EQ(doc["status"], "force_closure");
  EXPECT_TRUE(doc["force_closure"].get<bool>());
  for (const char* k : {"epsilon_l1", "volume_l1", "contacts", "joints", "hand_pose", "sim_time",
                        "wall_time", "final_grasp_force"})
    EXPECT_TRUE(doc.contains(k)) << k;
  EXPECT_GT(doc["sim_time"].get<double>(), 3.0);
  EXPECT_GT(doc["wall_time"].get<double>(), 0.0);
  EXPECT_NEAR(doc["final_grasp_force"].get<double>(), 5.0, 0.5);
  ASSERT_GE(doc["contacts"].size(), 3u);
  for (const auto& c : doc["contacts"]) {
    EXPECT_TRUE(c.contains("mu"));
    EXPECT_EQ(c["position"].size(), 3u);
    EXPECT_EQ(c["normal"].size(), 3u);
  }
  // The log: a header with t, grasp_force, x2, x3, x4 and every joint angle.
  std::ifstream f(log);
  ASSERT_TRUE(f.good());
  std::string header;
  std::getline(f, header);
  for (const char* col :
       {"t", "grasp_force", "x2", "x3", "x4", "q_f1_spread", "q_f1_prox", "q_f1_dist",
        "q_f2_spread", "q_f2_prox", "q_f2_dist", "q_f3_prox", "q_f3_dist"}) {
    std::stringstream ss(header);
    std::string cell;
    bool found = false;
    while (std::getline(ss, cell, ',')) found = found || cell == col;
    EXPECT_TRUE(found) << col;
  }
  int rows = 0;
  std::string line, last;
  while (std::getline(f, line)) {
    ++rows;
    last = line;
  }
  EXPECT_NEAR(rows, doc["sim_time"].get<double>() * 1000, 2);
  // The last row's grasp force is the printed final grasp force.
  std::stringstream ss(last);
  std::string cell;
  std::getline(ss, cell, ',');  // t
  std::getline(ss, cell, ',');  // phase
  std::getline(ss, cell, ',');  // grasp_force
  EXPECT_NEAR(std::stod(cell), doc["final_grasp_force"].get<double>(), 0.2);
}

TEST(DynamicsCli, SimulateDynamicHumanReadableAndBadInput) {
  const RunResult r = RunGraspx(kWrap);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("sim_time"), std::string::npos);
  EXPECT_NE(r.out.find("final_grasp_force"), std::string::npos);
  // --log without --dynamic, a bad force, an unwritable log: exit 2 with a message.
  RunResult bad = RunGraspx(
      "simulate --object rice_box --hand barrett --grasp wrap --approach 1.57,0,0 --log x.csv");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--log"), std::string::npos);
  bad = RunGraspx(std::string(kWrap) + " --force -3");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--force"), std::string::npos);
  bad = RunGraspx(std::string(kWrap) + " --log /nonexistent-dir/log.csv");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("/nonexistent-dir/log.csv"), std::string::npos);
}

TEST(DynamicsCli, ControllerSeedIsThePurePLaw) {
  // The seed's pure P law settles with a steady force error (kp e2 = f2);
  // graspx's feed-forward and integral reach the 5 N target.
  const RunResult seed = RunGraspx(std::string(kWrap) + " --controller seed --json");
  ASSERT_EQ(seed.exit_code, 0) << seed.err;
  const double f_seed = json::parse(seed.out)["final_grasp_force"].get<double>();
  EXPECT_GT(f_seed, 2.0);
  EXPECT_LT(f_seed, 4.5);
  RunResult bad = RunGraspx(std::string(kWrap) + " --controller pid");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--controller 'pid'"), std::string::npos);
  bad = RunGraspx(
      "simulate --object rice_box --hand barrett --grasp wrap --approach 1.57,0,0 "
      "--controller seed");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--controller needs --dynamic"), std::string::npos);
}

// Data rows of a controller log (after its header).
int LogRows(const std::string& path) {
  std::ifstream f(path);
  std::string line;
  int rows = -1;
  while (std::getline(f, line)) ++rows;
  return rows;
}

TEST(DynamicsCli, StepIsTheSimulationAndControlPeriod) {
  ScratchDir dir;
  const std::string log = (dir / "log.csv").string();
  // GraspIt!'s 2.5 ms step: one log row (one control step) per 2.5 ms.
  const RunResult r = RunGraspx(std::string(kWrap) + " --step 0.0025 --json --log " + log);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  EXPECT_EQ(doc["status"], "force_closure");
  EXPECT_EQ(doc["step"].get<double>(), 0.0025);
  EXPECT_EQ(doc["controller"], "graspx");
  EXPECT_NEAR(LogRows(log), doc["sim_time"].get<double>() / 0.0025, 2);
  // A step out of range, or without --dynamic, in each command that takes it.
  RunResult bad = RunGraspx(std::string(kWrap) + " --step 0");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("graspx: error: --step 0: must be in [0.0001, 0.01] s"), std::string::npos)
      << bad.err;
  bad = RunGraspx(
      "simulate --object rice_box --hand barrett --grasp wrap --approach 1.57,0,0 --step 0.0025");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--step needs --dynamic"), std::string::npos) << bad.err;
  bad = RunGraspx("build --db " + (dir / "x.db").string() +
                  " --object rice_box --hand barrett --grasp wrap --dynamic --step 0.5");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--step 0.5: must be"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.db"));
  bad = RunGraspx("robustness --db " + (dir / "x.db").string() +
                  " --object rice_box --hand barrett --grasp wrap --step 0.0025");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--step needs --dynamic"), std::string::npos) << bad.err;
}

TEST(DynamicsCli, BuildDynamicRecordsItsStep) {
  ScratchDir dir;
  const std::string db = (dir / "x.db").string();
  const RunResult r = RunGraspx("build --db " + db +
                                " --object rice_box --hand barrett --grasp wrap --grid 1x2x1 "
                                "--dynamic --step 0.0025 --quiet --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["evaluated"], 2);
  const std::string text = SqlText(db, "SELECT parameters FROM builds");
  ASSERT_FALSE(text.empty());
  const json parameters = json::parse(text.substr(0, text.find('|')));
  EXPECT_EQ(parameters["dynamic"]["step"].get<double>(), 0.0025);
  EXPECT_EQ(parameters["dynamic"]["controller"], "graspx");
}

TEST(DynamicsCli, BuildDynamicStoresDynamicRowsBesideKinematicOnes) {
  ScratchDir dir;
  const std::string db = (dir / "x.db").string();
  const std::string base =
      "build --db " + db + " --object rice_box --hand barrett --grasp wrap --grid 2x2x2 --quiet";
  RunResult r = RunGraspx(base + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunGraspx(base + " --dynamic --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  EXPECT_EQ(doc["evaluated"], 8);
  // Same again: nothing added (resume keys include the mode).
  r = RunGraspx(base + " --dynamic --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["evaluated"], 0);
  r = RunGraspx("export --db " + db + " --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json rows = json::parse(r.out);
  const json& grasps = rows.is_array() ? rows : rows["grasps"];
  int kin = 0, dyn = 0;
  for (const auto& g : grasps) {
    if (g["mode"] == "kinematic") ++kin;
    if (g["mode"] == "dynamic") ++dyn;
  }
  EXPECT_EQ(kin, 8);
  EXPECT_EQ(dyn, 8);
}

}  // namespace
}  // namespace graspx::test
