// `graspx objects` and `graspx object-info`: JSON contract, tables, and bad
// input (exit 2, `graspx: error:` naming the file or value, never a crash).
#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../test_util.h"

namespace {

using graspx::test::RunGraspx;
using graspx::test::ScratchDir;
using graspx::test::WriteFile;
using graspx::test::YcbDir;
using nlohmann::json;

TEST(ObjectsCliTest, ListsBuiltinObjects) {
  const auto r = RunGraspx("objects --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  ASSERT_EQ(doc["objects"].size(), 5u);
  std::vector<std::string> names;
  for (const auto& o : doc["objects"]) {
    names.push_back(o["name"]);
    EXPECT_EQ(o["models"], json::array({"full", "primitive"}));
  }
  EXPECT_EQ(names,
            (std::vector<std::string>{"bottle", "mug", "orange", "rice_box", "zip_disc_box"}));
  const auto table = RunGraspx("objects");
  EXPECT_EQ(table.exit_code, 0);
  EXPECT_NE(table.out.find("zip_disc_box"), std::string::npos);
  EXPECT_THROW(json::parse(table.out), json::parse_error);  // a table, not JSON
}

TEST(ObjectsCliTest, ObjectInfoJsonFields) {
  const auto r = RunGraspx("object-info --object orange --model primitive --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json d = json::parse(r.out);
  EXPECT_EQ(d["name"], "orange");
  EXPECT_EQ(d["model"], "primitive");
  EXPECT_GT(d["triangles"].get<int>(), 100);
  const double r3 = std::pow(0.037, 3);
  EXPECT_NEAR(d["volume"].get<double>(), 4.0 / 3.0 * M_PI * r3, 1e-12);
  EXPECT_NEAR(d["max_radius"].get<double>(), 0.037, 1e-12);
  EXPECT_NEAR(d["mass"].get<double>(), 0.2, 1e-12);
  EXPECT_EQ(d["center_of_mass"].size(), 3u);
  EXPECT_NEAR(d["center_of_mass"][2].get<double>(), 0.037, 1e-12);
  EXPECT_EQ(d["watertight"], true);
  EXPECT_NEAR(d["bbox_min"][2].get<double>(), 0.0, 1e-15);
  EXPECT_NEAR(d["bbox_max"][2].get<double>(), 0.074, 1e-12);
  EXPECT_EQ(d["inertia"].size(), 3u);
  EXPECT_TRUE(d["material"].is_string());
  EXPECT_TRUE(d["density"].is_number());
  EXPECT_TRUE(d["warnings"].is_array());
}

TEST(ObjectsCliTest, MeshFileInMillimetres) {
  const std::string mug = (YcbDir() / "mug/025_mug_google_16k_textured.obj").string();
  const auto m = RunGraspx("object-info --object '" + mug + "' --json");
  ASSERT_EQ(m.exit_code, 0) << m.err;
  const json d = json::parse(m.out);
  EXPECT_EQ(d["triangles"], 16384);
  EXPECT_EQ(d["watertight"], true);
  EXPECT_EQ(d["model"], "mesh");
  EXPECT_NEAR(d["volume"].get<double>(), 138.1e-6, 0.06e-6);
  const auto mm = RunGraspx("object-info --object '" + mug + "' --units mm --json");
  ASSERT_EQ(mm.exit_code, 0) << mm.err;
  EXPECT_NEAR(json::parse(mm.out)["volume"].get<double>(), 1e-9 * d["volume"].get<double>(), 1e-15);
  const auto table = RunGraspx("object-info --object mug");
  EXPECT_EQ(table.exit_code, 0);
  EXPECT_NE(table.out.find("max_radius"), std::string::npos);
}

TEST(ObjectsCliTest, BadInputExitsTwoNamingTheCulprit) {
  ScratchDir dir;
  WriteFile(dir / "empty.obj", "");
  std::string garbage;
  for (int i = 0; i < 3000; ++i) garbage.push_back(static_cast<char>((i * 131 + 7) % 256));
  WriteFile(dir / "garbage.stl", garbage);
  WriteFile(dir / "garbage.obj", garbage);
  WriteFile(dir / "truncated.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2");
  WriteFile(dir / "nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  WriteFile(dir / "inf.obj", "v inf 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  WriteFile(dir / "notris.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  WriteFile(dir / "bad.json", "{\"name\": \"x\", \"primitives\": [");
  WriteFile(dir / "badtype.json", R"({"primitives": [{"type": "torus", "radius": 1}]})");
  struct Case {
    std::string args, culprit;
  };
  const std::vector<Case> cases = {
      {"--object '" + (dir / "missing.obj").string() + "'", "missing.obj"},
      {"--object '" + (dir / "empty.obj").string() + "'", "empty.obj"},
      {"--object '" + (dir / "garbage.stl").string() + "'", "garbage.stl"},
      {"--object '" + (dir / "garbage.obj").string() + "'", "garbage.obj"},
      {"--object '" + (dir / "truncated.obj").string() + "'", "truncated.obj"},
      {"--object '" + (dir / "nan.obj").string() + "'", "nan.obj"},
      {"--object '" + (dir / "inf.obj").string() + "'", "inf.obj"},
      {"--object '" + (dir / "notris.obj").string() + "'", "notris.obj"},
      {"--object '" + (dir / "bad.json").string() + "'", "bad.json"},
      {"--object '" + (dir / "badtype.json").string() + "'", "torus"},
      {"--object teapot", "teapot"},
      {"--object mug --model detailed", "detailed"},
      {"--object mug --units inch", "inch"},
  };
  for (const Case& c : cases) {
    for (const char* json_flag : {"", " --json"}) {
      SCOPED_TRACE(c.args + json_flag);
      const auto r = RunGraspx("object-info " + c.args + json_flag);
      EXPECT_EQ(r.exit_code, 2);
      EXPECT_EQ(r.err.rfind("graspx: error:", 0), 0u) << r.err;
      EXPECT_NE(r.err.find(c.culprit), std::string::npos) << r.err;
      EXPECT_TRUE(r.out.empty()) << r.out;
    }
  }
  EXPECT_EQ(RunGraspx("object-info").exit_code, 2);  // --object is required
}

}  // namespace
