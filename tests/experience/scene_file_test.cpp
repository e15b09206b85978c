// Scene files: parsing into the planner's scene, one error format naming the
// field, warnings for unknown fields and interpenetrating objects.
#include "graspx/experience/scene_file.h"

#include <gtest/gtest.h>

#include "../test_util.h"

namespace graspx::experience {
namespace {

using nlohmann::json;

json Scene() {
  return json::parse(R"({
    "table": {"height": 0.1},
    "objects": [{"name": "rice_box", "model": "primitive", "pose": [0.6, 0.0, 0.3]},
                {"name": "mug", "pose": [0.6, 0.3, 0.0]}],
    "target": "mug", "hand": "barrett", "grasp": "wrap",
    "obstacles": [{"box": [0.05, 0.6, 0.4], "position": [0.9, 0.0, 0.2], "yaw": 0.5}],
    "robot": {"base": [0.1, 0.0, 0.0], "reach": 0.9}})");
}

SceneFile Read(const json& doc, std::vector<std::string>* warnings = nullptr) {
  Reporter r;
  if (warnings) r.warn = [warnings](const std::string& w) { warnings->push_back(w); };
  return ReadScene(core::JsonDocument(doc, "scene.json"), "", r);
}

TEST(SceneFile, ParsesEveryField) {
  std::vector<std::string> warnings;
  const SceneFile sf = Read(Scene(), &warnings);
  EXPECT_TRUE(warnings.empty());
  const planner::Scene& s = sf.scene;
  EXPECT_EQ(s.table_height, 0.1);
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.target, 1);
  EXPECT_EQ(sf.models, (std::vector<std::string>{"primitive", "full"}));
  const Eigen::Isometry3d expect = planner::PlanarObjectPose(0.6, 0.0, 0.3, 0.1);
  EXPECT_TRUE(s.objects[0].X_WO.isApprox(expect));
  EXPECT_EQ(*sf.hand, "barrett");
  EXPECT_EQ(*sf.grasp, "wrap");
  ASSERT_EQ(s.boxes.size(), 1u);
  EXPECT_EQ(s.boxes[0].size, Eigen::Vector3d(0.05, 0.6, 0.4));
  EXPECT_NEAR(Eigen::AngleAxisd(s.boxes[0].X_WB.linear()).angle(), 0.5, 1e-12);
  ASSERT_TRUE(s.robot.has_value());
  EXPECT_EQ(s.robot->reach, 0.9);
  EXPECT_EQ(s.robot->p_WBase, Eigen::Vector3d(0.1, 0, 0));
}

TEST(SceneFile, ErrorsNameTheField) {
  struct Case {
    std::function<void(json*)> edit;
    std::string message;
  };
  const std::vector<Case> cases = {
      {[](json* s) {
         (*s)["objects"][1]["pose"] = {0, 0};
       },
       "scene.json: objects[1].pose: expected 3 finite numbers, got [0,0]"},
      {[](json* s) { (*s)["objects"][1].erase("pose"); }, "scene.json: objects[1].pose: missing"},
      {[](json* s) { (*s)["objects"][1]["name"] = "rice_box"; },
       "objects[1].name: duplicate object name 'rice_box'"},
      {[](json* s) { (*s)["objects"][1]["name"] = "teapot"; }, "scene.json: objects[1]: "},
      {[](json* s) { (*s)["target"] = "cup"; }, "target: unknown target 'cup'"},
      {[](json* s) { s->erase("target"); }, "scene.json: target: missing"},
      {[](json* s) { (*s)["objects"] = json::array(); }, "objects: expected a non-empty list"},
      {[](json* s) {
         (*s)["obstacles"][0]["box"] = {0.1, -1, 0.1};
       },
       "obstacles[0].box: sizes must be positive"},
      {[](json* s) { (*s)["robot"]["reach"] = "far"; }, "robot.reach: expected a number"},
      {[](json* s) { (*s)["robot"]["reach"] = -1; }, "robot.reach: expected a positive length"},
      {[](json* s) { (*s)["table"] = 3; }, "table: expected an object"},
      {[](json* s) { (*s)["hand"] = ""; }, "hand: expected a non-empty string"},
      {[](json* s) { *s = json::array(); }, "scene.json: top level: expected an object"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.message);
    json s = Scene();
    c.edit(&s);
    EXPECT_INPUT_ERROR(Read(s), c.message);
  }
}

TEST(SceneFile, UnknownFieldsAndOverlapsAreWarnings) {
  json s = Scene();
  s["colour"] = "red";
  s["objects"][0]["weight"] = 1;
  s["objects"][1]["pose"] = {0.6, 0.02, 0.0};  // inside the rice box
  std::vector<std::string> warnings;
  Read(s, &warnings);
  ASSERT_EQ(warnings.size(), 3u);
  EXPECT_EQ(warnings[0], "scene.json: colour: unknown field ignored");
  EXPECT_EQ(warnings[1], "scene.json: objects[0].weight: unknown field ignored");
  EXPECT_EQ(warnings[2], "scene.json: objects[0] rice_box intersects objects[1] mug");
}

TEST(SceneFile, FilesRelativeToTheSceneAndMalformedFiles) {
  test::ScratchDir dir;
  std::filesystem::create_directories(dir / "meshes");
  test::WriteFile(dir / "meshes" / "tet.obj",
                  "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 0.1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  json s = Scene();
  s["objects"].push_back({{"name", "t"}, {"file", "meshes/tet.obj"}, {"pose", {0, -0.5, 0}}});
  test::WriteFile(dir / "scene.json", s.dump());
  const SceneFile sf = ReadSceneFile(dir / "scene.json");
  EXPECT_EQ(sf.stems.back(), "tet");
  EXPECT_EQ(sf.models.back(), "mesh");
  test::WriteFile(dir / "broken.json", "{\"objects\": [");
  EXPECT_INPUT_ERROR(ReadSceneFile(dir / "broken.json"), "broken.json", "malformed JSON");
  EXPECT_INPUT_ERROR(ReadSceneFile(dir / "none.json"), "none.json", "cannot open");
}

}  // namespace
}  // namespace graspx::experience
