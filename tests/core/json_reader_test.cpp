// The JSON field reader: typed access and one error format
// "<source>: <field path>: <what>".
#include "graspx/core/json_reader.h"

#include <cmath>
#include <functional>

#include <gtest/gtest.h>

#include "../test_util.h"
#include "graspx/core/input_error.h"

namespace graspx::core {
namespace {

using test::ScratchDir;

JsonDocument Doc(const std::string& text) { return JsonDocument::Parse(text, "scene.json"); }

TEST(JsonReader, ReadsTypedFields) {
  const JsonDocument doc = Doc(R"({"objects": [{"pose": [1, 2.5, -3]}, {"name": "mug"}],
                                   "table": {"height": 0.25}, "flag": true, "n": 7})");
  const JsonField root = doc.root().Object();
  EXPECT_EQ(root.path(), "");
  const JsonField objects = root.Get("objects");
  ASSERT_EQ(objects.Size(), 2u);
  EXPECT_EQ(objects.At(0).Get("pose").Numbers(3), (std::vector<double>{1, 2.5, -3}));
  EXPECT_EQ(objects.At(1).Get("name").String(), "mug");
  EXPECT_EQ(objects.At(1).Get("name").path(), "objects[1].name");
  EXPECT_DOUBLE_EQ(root.Get("table").NumberOr("height", 0.0), 0.25);
  EXPECT_DOUBLE_EQ(root.Get("table").NumberOr("width", 0.5), 0.5);
  EXPECT_TRUE(root.Get("flag").Bool());
  EXPECT_EQ(root.Get("n").Integer(0, 10), 7);
  EXPECT_TRUE(root.Has("table"));
  EXPECT_FALSE(root.Has("robot"));
  EXPECT_FALSE(root.Find("robot").has_value());
  EXPECT_EQ(root.StringOr("hand", "barrett"), "barrett");
  EXPECT_EQ(root.UnknownKeys({"objects", "table"}), (std::vector<std::string>{"flag", "n"}));
  EXPECT_EQ(root.Get("table").UnknownKeys({}), (std::vector<std::string>{"table.height"}));
}

// Table: every malformed field gives "<file>: <path>: <what>".
TEST(JsonReader, OneErrorFormatNamingFileAndField) {
  const JsonDocument doc = Doc(R"({"objects": [{}, {}, {"pose": ["x", 1, 2], "name": 3,
                                    "r": -1, "i": 2.5, "b": "yes", "e": ""}]})");
  const JsonField o = doc.root().Get("objects").At(2);
  struct Case {
    std::function<void()> read;
    std::string message;
  };
  const std::vector<Case> cases = {
      {[&] { o.Get("pose").Numbers(3); },
       R"(scene.json: objects[2].pose: expected 3 finite numbers, got ["x",1,2])"},
      {[&] { o.Get("pose").Numbers(2); }, "scene.json: objects[2].pose: expected 2 finite"},
      {[&] { o.Get("name").String(); }, "scene.json: objects[2].name: expected a string, got 3"},
      {[&] { o.Get("missing"); }, "scene.json: objects[2].missing: missing"},
      {[&] { o.Get("r").PositiveNumber(); }, "scene.json: objects[2].r: must be > 0, got -1"},
      {[&] { o.Get("r").NonNegativeNumber(); }, "scene.json: objects[2].r: must be >= 0"},
      {[&] { o.Get("r").NumberIn(0, 1); }, "scene.json: objects[2].r: must be in [0, 1], got -1"},
      {[&] { o.Get("i").Integer(0, 9); }, "objects[2].i: expected an integer in [0, 9], got 2.5"},
      {[&] { o.Get("b").Bool(); }, R"(objects[2].b: expected true or false, got "yes")"},
      {[&] { o.Get("e").NonEmptyString(); }, "objects[2].e: expected a non-empty string"},
      {[&] { o.Get("b").Number(); }, R"(objects[2].b: expected a number, got "yes")"},
      {[&] { o.Get("pose").At(0).Number(); }, R"(objects[2].pose[0]: expected a number, got "x")"},
      {[&] { o.Get("pose").At(3); }, "objects[2].pose: has 3 elements"},
      {[&] { o.Get("name").Object(); }, "objects[2].name: expected an object, got 3"},
      {[&] { o.Array(); }, "scene.json: objects[2]: expected an array, got {"},
      {[&] { o.Get("pose").Get("x"); }, "objects[2].pose: expected an object"},
      {[&] { doc.root().Get("objects").At(0).Fail("custom"); }, "scene.json: objects[0]: custom"},
  };
  for (const Case& c : cases) {
    try {
      c.read();
      ADD_FAILURE() << "no error, expected: " << c.message;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos)
          << e.what() << "\nexpected: " << c.message;
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line";
    }
  }
}

TEST(JsonReader, TopLevelErrorsSayTopLevel) {
  const JsonDocument doc = Doc("[1, 2]");
  EXPECT_INPUT_ERROR(doc.root().Object(), "scene.json: top level: expected an object, got [1,2]");
  EXPECT_INPUT_ERROR(doc.root().Get("x"), "scene.json: top level: expected an object");
  EXPECT_INPUT_ERROR(Doc("{}").root().Get("objects"), "scene.json: objects: missing");
}

TEST(JsonReader, LongValuesAreCutInMessages) {
  const std::string big = "\"" + std::string(500, 'a') + "\"";
  const JsonDocument doc = Doc("{\"v\": " + big + "}");
  try {
    doc.root().Get("v").Number();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_LT(std::string(e.what()).size(), 120u) << e.what();
    EXPECT_NE(std::string(e.what()).find("..."), std::string::npos);
  }
}

TEST(JsonReader, FilesAndMalformedJson) {
  ScratchDir dir;
  test::WriteFile(dir / "ok.json", R"({"a": 1})");
  test::WriteFile(dir / "bad.json", R"({"a": )");
  test::WriteFile(dir / "huge.json", R"({"a": 1e999})");
  const JsonDocument ok = JsonDocument::Load(dir / "ok.json");
  EXPECT_EQ(ok.source(), (dir / "ok.json").string());
  EXPECT_DOUBLE_EQ(ok.root().Get("a").Number(), 1.0);
  EXPECT_INPUT_ERROR(JsonDocument::Load(dir / "bad.json"), (dir / "bad.json").string(),
                     "malformed JSON");
  EXPECT_INPUT_ERROR(JsonDocument::Load(dir / "huge.json"), "huge.json", "malformed JSON");
  EXPECT_INPUT_ERROR(JsonDocument::Load(dir / "none.json"), "none.json", "cannot open file");
  EXPECT_INPUT_ERROR(JsonDocument::Load(dir.path()), "cannot open file");
}

TEST(JsonReader, NonFiniteValuesFromMemoryAreRejected) {
  nlohmann::json v = {{"x", std::nan("")}, {"v", {1.0, INFINITY}}};
  const JsonDocument doc(v, "dict");
  EXPECT_INPUT_ERROR(doc.root().Get("x").Number(), "dict: x: expected a finite number");
  EXPECT_INPUT_ERROR(doc.root().Get("v").Numbers(2), "dict: v: expected 2 finite numbers");
}

TEST(InputErrorTest, IsNotAnInvalidArgumentAndTakesContext) {
  const InputError e("mesh.obj: no triangles");
  EXPECT_EQ(dynamic_cast<const std::invalid_argument*>(static_cast<const std::exception*>(&e)),
            nullptr);
  EXPECT_STREQ(e.WithContext("scene.json: objects[1]").what(),
               "scene.json: objects[1]: mesh.obj: no triangles");
}

}  // namespace
}  // namespace graspx::core
