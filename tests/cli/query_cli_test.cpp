// End-to-end tests of `graspx query` on a database made by the real
// `graspx build` (kinematic simulation over a coarse grid).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "../test_util.h"
#include "graspx/database/experience_db.h"

namespace {

using graspx::test::RunGraspx;
using graspx::test::RunResult;
using graspx::test::ScratchDir;
using graspx::test::WriteFile;
using nlohmann::json;

std::string Q(const std::filesystem::path& p) {
  std::string q = "'";  // (built by appends: GCC 12 warns falsely on "'" + s + "'")
  q += p.string();
  q += '\'';
  return q;
}
bool IsTrue(const json& v) { return v.is_boolean() ? v.get<bool>() : v.get<double>() != 0; }

class QueryCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ScratchDir;
    const std::string db = Q(*dir_ / "exp.db");
    for (const char* args : {"--object rice_box --hand barrett --grasp wrap --grid 5x8x3",
                             "--object rice_box --hand barrett --grasp two_finger_thumb --grid "
                             "5x8x3x2"}) {
      const RunResult r = RunGraspx("build --db " + db + " " + args + " --quiet --json");
      ASSERT_EQ(r.exit_code, 0) << r.err;
    }
    const RunResult e = RunGraspx("export --db " + db + " --format json");
    ASSERT_EQ(e.exit_code, 0) << e.err;
    rows_ = new json(json::parse(e.out).at("grasps"));
  }
  static void TearDownTestSuite() {
    delete rows_;
    delete dir_;
  }
  static std::string Db() { return Q(*dir_ / "exp.db"); }

  /// Writes a scene file and runs `graspx query` on it.
  static RunResult Query(const json& scene, const std::string& extra = "--json",
                         const std::string& name = "scene.json") {
    WriteFile(*dir_ / name, scene.dump());
    return RunGraspx("query --db " + Db() + " --scene " + Q(*dir_ / name) + " " + extra);
  }
  static json Scene(double x, double y, double yaw) {
    return {{"table", {{"height", 0.0}}},
            {"objects", json::array({{{"name", "rice_box"}, {"pose", {x, y, yaw}}}})},
            {"target", "rice_box"},
            {"hand", "barrett"},
            {"grasp", "wrap"}};
  }
  /// The database's best force-closure row of a grasp type (metric desc, key asc).
  static json BestRow(const std::string& grasp, const std::string& metric) {
    json best;
    for (const auto& r : *rows_) {
      if (r["grasp"] != grasp || !IsTrue(r["force_closure"]) || !r[metric].is_number()) continue;
      if (best.is_null() || r[metric].get<double>() > best[metric].get<double>()) best = r;
    }
    return best;
  }
  static ScratchDir* dir_;
  static json* rows_;
};
ScratchDir* QueryCli::dir_ = nullptr;
json* QueryCli::rows_ = nullptr;

void ExpectUsageError(const RunResult& r, const std::string& names) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err.rfind("graspx: error:", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(names), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

Eigen::Isometry3d Pose(const json& p) {
  const auto& q = p.at("quaternion");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(p["position"][0], p["position"][1], p["position"][2]);
  return X;
}

TEST_F(QueryCli, AloneTheAnswerIsTheBestStoredRow) {
  for (const auto& [grasp, metric] : {std::pair<std::string, std::string>{"wrap", "epsilon_l1"},
                                      {"two_finger_thumb", "volume_l1"}}) {
    json scene = Scene(0.6, 0.1, 0.4);
    scene["grasp"] = grasp;
    const RunResult r = Query(scene, "--json --top 1");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json doc = json::parse(r.out);
    const json best = BestRow(grasp, metric);
    ASSERT_FALSE(best.is_null());
    ASSERT_EQ(doc["grasps"].size(), 1u);
    const json& g = doc["grasps"][0];
    EXPECT_EQ(doc["target"], "rice_box");
    EXPECT_EQ(g["hand"], "barrett");
    EXPECT_EQ(g["grasp"], grasp);
    EXPECT_EQ(g["metric"], metric);
    EXPECT_DOUBLE_EQ(g["quality"].get<double>(), best[metric].get<double>());
    EXPECT_EQ(g["grid_index"],
              json({best["i_theta"], best["i_phi"], best["i_psi"], best["i_retract"]}));
    EXPECT_DOUBLE_EQ(g["theta"].get<double>(), best["theta"].get<double>());
    EXPECT_DOUBLE_EQ(g["retract"].get<double>(), best["retract"].get<double>());
    // hand_pose = X_WO * X_OH * X_HP: its inverse-composed base pose is the stored X_OH.
    const Eigen::Isometry3d X_WO =
        Eigen::Translation3d(0.6, 0.1, 0.0) * Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ());
    const Eigen::Isometry3d X_OH = X_WO.inverse() * Pose(g["hand_base_pose"]);
    const Eigen::Isometry3d X_OH_stored = Pose(best["hand_pose"]);  // export: X_OH
    EXPECT_LT((X_OH.matrix() - X_OH_stored.matrix()).norm(), 1e-9);
    ASSERT_EQ(g["joints"].size(), best["joints"].size());
    for (const auto& [name, value] : best["joints"].items()) {
      EXPECT_DOUBLE_EQ(g["joints"].at(name).get<double>(), value.get<double>()) << name;
    }
    long long fc = 0, n = 0;
    for (const auto& row : *rows_) {
      if (row["grasp"] != grasp) continue;
      ++n;
      fc += IsTrue(row["force_closure"]) ? 1 : 0;
    }
    EXPECT_EQ(doc["stored"], n);
    EXPECT_EQ(doc["candidates"], fc);
    EXPECT_EQ(doc["rejected"]["not_force_closure"], n - fc);
    EXPECT_EQ(doc["rejected"]["collision"], 0);
    EXPECT_EQ(doc["considered"], 1);
  }
}

TEST_F(QueryCli, WallBesideTheTarget) {
  json scene = Scene(0.6, 0.0, 0.0);
  // rice_box's extent along y is below 0.1 m from its centre; a wall at y = 0.1..0.14.
  scene["obstacles"] = json::array({{{"box", {0.8, 0.04, 0.5}}, {"position", {0.6, 0.12, 0.25}}}});
  const RunResult r = Query(scene, "--json --all --top 100");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  EXPECT_GT(doc["rejected"]["collision"].get<int>(), 0);
  EXPECT_EQ(doc["collisions_by_obstacle"]["obstacles[0]"], doc["rejected"]["collision"]);
  EXPECT_EQ(doc["considered"], doc["candidates"]);
  ASSERT_GT(doc["grasps"].size(), 0u);
  for (const auto& g : doc["grasps"]) {
    // A pre-grasp beyond the wall would have to pass through it.
    EXPECT_LT(g["pregrasp_pose"]["position"][1].get<double>(), 0.10) << g.dump();
    EXPECT_LT(g["hand_pose"]["position"][1].get<double>(), 0.10) << g.dump();
  }
  // Without the wall those grasps exist.
  const json free = json::parse(Query(Scene(0.6, 0.0, 0.0), "--json --all --top 100").out);
  int beyond = 0;
  for (const auto& g : free["grasps"]) {
    beyond += g["pregrasp_pose"]["position"][1].get<double>() > 0.14 ? 1 : 0;
  }
  EXPECT_GT(beyond, 0);
  EXPECT_EQ(free["grasps"].size(), free["candidates"].get<std::size_t>());
}

TEST_F(QueryCli, InterpenetratingObjectsAndObstaclesWarn) {
  // The rice box spans |y| <= 0.06 at (0.6, 0); the mug (r 40 mm) at y 0.08
  // and a wall at x 0.62 cut into it; the orange at y -0.3 touches nothing.
  json scene = Scene(0.6, 0.0, 0.0);
  scene["objects"].push_back({{"name", "mug"}, {"pose", {0.6, 0.08, 0.0}}});
  scene["objects"].push_back({{"name", "orange"}, {"pose", {0.6, -0.3, 0.0}}});
  scene["obstacles"] = {{{"box", {0.02, 0.3, 0.3}}, {"position", {0.62, -0.1, 0.15}}}};
  const auto r = Query(scene);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("scene.json: objects[0] rice_box intersects objects[1] mug"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("scene.json: objects[0] rice_box intersects obstacles[0]"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("orange"), std::string::npos) << r.err;
  scene["objects"][1]["pose"] = {0.6, 0.2, 0.0};
  scene["obstacles"][0]["position"] = {0.8, -0.1, 0.15};
  const auto clear = Query(scene);
  ASSERT_EQ(clear.exit_code, 0) << clear.err;
  EXPECT_EQ(clear.err.find("intersects"), std::string::npos) << clear.err;
}

TEST_F(QueryCli, ObjectsWithoutRowsAreObstacles) {
  json scene = Scene(0.6, 0.0, 0.0);
  scene["objects"].push_back({{"name", "mug"}, {"pose", {0.6, 0.13, 0.0}}});
  const json doc = json::parse(Query(scene, "--json --all").out);
  EXPECT_GT(doc["collisions_by_obstacle"]["objects[1] mug"].get<int>(), 0) << doc.dump();
  // A mesh file (YCB mug) as the neighbour: the same kind of answer.
  const auto mesh = graspx::test::YcbDir() / "mug/025_mug_google_16k_textured.obj";
  ASSERT_TRUE(std::filesystem::exists(mesh));
  scene["objects"][1] = {{"file", mesh.string()}, {"name", "ycb_mug"}, {"pose", {0.6, 0.14, 0.0}}};
  const json m = json::parse(Query(scene, "--json --all --top 1000").out);
  EXPECT_GT(m["collisions_by_obstacle"]["objects[1] ycb_mug"].get<int>(), 0) << m.dump();
  EXPECT_EQ(m["rejected"]["collision"].get<int>() + static_cast<int>(m["grasps"].size()),
            m["candidates"].get<int>());
  // A relative "file" is found next to the scene file.
  std::filesystem::create_directories(*dir_ / "meshes");
  std::filesystem::copy_file(mesh, *dir_ / "meshes/cup.obj",
                             std::filesystem::copy_options::overwrite_existing);
  scene["objects"][1] = {{"file", "meshes/cup.obj"}, {"name", "cup"}, {"pose", {0.6, 0.14, 0.0}}};
  const json rel = json::parse(Query(scene, "--json --all --top 1000").out);
  EXPECT_EQ(rel["collisions_by_obstacle"]["objects[1] cup"],
            m["collisions_by_obstacle"]["objects[1] ycb_mug"]);
  // Far away, it blocks nothing.
  scene["objects"][1]["pose"] = {1.6, 1.0, 0.0};
  const json far = json::parse(Query(scene, "--json --all").out);
  EXPECT_EQ(far["rejected"]["collision"], 0);
}

TEST_F(QueryCli, YawRotatesTheHandPoseAndKeepsTheGrasp) {
  const json a = json::parse(Query(Scene(0.5, -0.1, 0.0), "--json --top 3").out);
  ASSERT_EQ(a["grasps"].size(), 3u);
  for (double yaw : {0.8, -2.2}) {
    const json b = json::parse(Query(Scene(0.5, -0.1, yaw), "--json --top 3").out);
    ASSERT_EQ(b["grasps"].size(), 3u);
    const Eigen::Isometry3d R = Eigen::Translation3d(0.5, -0.1, 0) *
                                Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                                Eigen::Translation3d(-0.5, 0.1, 0);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(a["grasps"][k]["grid_index"], b["grasps"][k]["grid_index"]);
      EXPECT_EQ(a["grasps"][k]["quality"], b["grasps"][k]["quality"]);
      for (const char* pose : {"hand_pose", "pregrasp_pose"}) {
        const Eigen::Isometry3d Xa = Pose(a["grasps"][k][pose]);
        const Eigen::Isometry3d Xb = Pose(b["grasps"][k][pose]);
        EXPECT_LT(((R * Xa).matrix() - Xb.matrix()).norm(), 1e-9) << pose;
      }
    }
  }
}

TEST_F(QueryCli, EmptyAnswerIsNormal) {
  json scene = Scene(0.6, 0.0, 0.0);
  scene["robot"] = {{"base", {0.0, 0.0, 0.0}}, {"reach", 0.2}};
  const RunResult r = Query(scene, "--json --all");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  EXPECT_TRUE(doc["grasps"].empty());
  EXPECT_EQ(doc["rejected"]["out_of_reach"], doc["candidates"]);
  EXPECT_GT(doc["candidates"].get<int>(), 0);
  const RunResult t = Query(scene, "");
  EXPECT_EQ(t.exit_code, 0);
  EXPECT_NE(t.out.find("no applicable grasp"), std::string::npos) << t.out;
}

TEST_F(QueryCli, HumanGraspAndAllTypes) {
  json scene = Scene(0.6, 0.0, 0.0);
  scene.erase("grasp");
  const json mapped =
      json::parse(RunGraspx("map --human 'Precision Disc' --hand barrett --json").out);
  const json doc = json::parse(Query(scene, "--json --human 'precision_disc'").out);
  // precision_disc was not built: an empty but valid answer for that type.
  EXPECT_EQ(doc["human"], "Precision Disc");
  EXPECT_TRUE(doc["grasps"].empty());
  EXPECT_EQ(doc["searched"][0]["grasp"], mapped["grasp"]);
  const json fm = json::parse(Query(scene, "--json --human 'Four-finger Thumb' --top 3").out);
  const json m4 =
      json::parse(RunGraspx("map --human 'Four-finger Thumb' --hand barrett --json").out);
  ASSERT_FALSE(fm["grasps"].empty());
  for (const auto& g : fm["grasps"]) EXPECT_EQ(g["grasp"], m4["grasp"]);
  // No grasp type: every stored type of the hand, one common metric.
  const json all = json::parse(Query(scene, "--json --top 50").out);
  ASSERT_EQ(all["searched"].size(), 3u);  // the hand's three types, one never built
  EXPECT_EQ(all["searched"][2]["grasp"], "precision_disc");
  EXPECT_EQ(all["searched"][2]["stored"], 0);
  EXPECT_EQ(all["metric"], "epsilon_l1");
  for (std::size_t k = 1; k < all["grasps"].size(); ++k) {
    EXPECT_GE(all["grasps"][k - 1]["quality"].get<double>(),
              all["grasps"][k]["quality"].get<double>());
  }
}

TEST_F(QueryCli, RankByRobustness) {
  // Give a mediocre force-closure wrap grasp the best robustness (on a copy).
  const auto copy = *dir_ / "robust.db";
  std::filesystem::copy_file(*dir_ / "exp.db", copy,
                             std::filesystem::copy_options::overwrite_existing);
  json pick;
  int fc_seen = 0;
  for (const auto& r : *rows_) {
    if (r["grasp"] == "wrap" && IsTrue(r["force_closure"]) && ++fc_seen == 4) pick = r;
  }
  ASSERT_FALSE(pick.is_null());
  {
    auto db = graspx::database::ExperienceDb::Open(copy, graspx::database::OpenMode::kReadWrite);
    graspx::database::GraspKey key{"rice_box",    "full",        "barrett",
                                   "wrap",        "kinematic",   pick["i_theta"],
                                   pick["i_phi"], pick["i_psi"], pick["i_retract"]};
    ASSERT_TRUE(db.UpdateRobustness(key, 0.9));
  }
  WriteFile(*dir_ / "robust.json", Scene(0.6, 0, 0).dump());
  const RunResult r = RunGraspx("query --db " + Q(copy) + " --scene " + Q(*dir_ / "robust.json") +
                                " --json --rank robust --top 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("no stored robustness"), std::string::npos) << r.err;
  const json doc = json::parse(r.out);
  ASSERT_EQ(doc["grasps"].size(), 2u);
  EXPECT_EQ(doc["grasps"][0]["grid_index"],
            json({pick["i_theta"], pick["i_phi"], pick["i_psi"], pick["i_retract"]}));
  EXPECT_EQ(doc["grasps"][0]["robustness"], 0.9);
  EXPECT_TRUE(doc["grasps"][1]["robustness"].is_null());
  // The rest follow the metric: the second is the best by quality.
  const json best = BestRow("wrap", "epsilon_l1");
  if (best != pick) {  // (else the second best; the pick is not the best in this grid)
    EXPECT_EQ(doc["grasps"][1]["grid_index"],
              json({best["i_theta"], best["i_phi"], best["i_psi"], best["i_retract"]}));
  }
  ExpectUsageError(
      RunGraspx("query --db " + Q(copy) + " --scene " + Q(*dir_ / "robust.json") + " --rank luck"),
      "--rank");
}

TEST_F(QueryCli, WithoutHandEveryStoredHandIsSearched) {
  json scene = Scene(0.6, 0, 0);
  scene.erase("hand");
  scene.erase("grasp");
  const json doc = json::parse(Query(scene, "--json --top 3").out);
  ASSERT_EQ(doc["searched"].size(), 2u);  // robonaut has no rows; barrett's two built types
  for (const auto& s : doc["searched"]) EXPECT_EQ(s["hand"], "barrett");
  EXPECT_EQ(doc["grasps"].size(), 3u);
}

TEST_F(QueryCli, TableAndExport) {
  const RunResult r = Query(Scene(0.6, 0.0, 0.0), "--top 2 --export " + Q(*dir_ / "scene.obj"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("theta"), std::string::npos);
  EXPECT_NE(r.out.find("rejected"), std::string::npos);
  EXPECT_GT(std::filesystem::file_size(*dir_ / "scene.obj"), 1000u);
}

TEST_F(QueryCli, BadInputIsExitTwo) {
  json s = Scene(0.6, 0, 0);
  s["target"] = "teapot";
  ExpectUsageError(Query(s), "target");
  s = Scene(0.6, 0, 0);
  s["objects"].push_back({{"name", "no_such_object"}, {"pose", {0, 0, 0}}});
  ExpectUsageError(Query(s), "objects[1]");
  s = Scene(0.6, 0, 0);
  s["grasp"] = "pinch";
  ExpectUsageError(Query(s), "grasp");
  s = Scene(0.6, 0, 0);
  s["objects"].push_back({{"name", "mug"}, {"pose", {0, 0}}});
  ExpectUsageError(Query(s), "objects[1].pose: expected 3 finite numbers, got [0,0]");
  s = Scene(0.6, 0, 0);
  s["obstacles"] = json::array({{{"box", {0.1, -1, 0.1}}, {"position", {0, 0, 0}}}});
  ExpectUsageError(Query(s), "obstacles[0].box");
  s = Scene(0.6, 0, 0);
  s["robot"] = {{"reach", "far"}};
  ExpectUsageError(Query(s), "robot.reach");
  s = Scene(0.6, 0, 0);
  s["hand"] = "octopus";
  ExpectUsageError(Query(s), "hand");
  WriteFile(*dir_ / "broken.json", "{\"objects\": [");
  ExpectUsageError(RunGraspx("query --db " + Db() + " --scene " + Q(*dir_ / "broken.json")),
                   "broken.json");
  ExpectUsageError(Query(Scene(0.6, 0, 0), "--human 'Sixth Finger'"), "Sixth Finger");
  ExpectUsageError(
      RunGraspx("query --db " + Q(*dir_ / "none.db") + " --scene " + Q(*dir_ / "scene.json")),
      "none.db");
}

}  // namespace
