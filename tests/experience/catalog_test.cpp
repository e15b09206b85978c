// The catalogue use cases: objects, object-info, hands, map and their
// documents, against the libraries they present.
#include "graspx/experience/catalog.h"

#include <gtest/gtest.h>

#include "../test_util.h"
#include "graspx/hands/library.h"
#include "graspx/objects/library.h"

namespace graspx::experience {
namespace {

TEST(Catalog, ObjectListMatchesTheLibrary) {
  const nlohmann::json doc = ToJson(ListObjects());
  ASSERT_EQ(doc["objects"].size(), objects::BuiltinObjectNames().size());
  for (const auto& o : doc["objects"]) {
    EXPECT_EQ(o["models"], nlohmann::json(objects::BuiltinModels(o["name"])));
  }
}

TEST(Catalog, ObjectDescriptionDocument) {
  const nlohmann::json doc = ToJson(DescribeObject({"rice_box", "primitive", "m"}));
  const objects::Object o = objects::LoadObject("rice_box", "primitive");
  EXPECT_EQ(doc["name"], "rice_box");
  EXPECT_EQ(doc["model"], "primitive");
  EXPECT_DOUBLE_EQ(doc["volume"].get<double>(), o.mass_properties().volume);
  EXPECT_DOUBLE_EQ(doc["max_radius"].get<double>(), o.max_radius());
  EXPECT_EQ(doc["bbox_max"][2].get<double>(), o.bbox_max().z());
  EXPECT_EQ(doc["inertia"].size(), 3u);
  EXPECT_INPUT_ERROR(DescribeObject({"teapot", "full", "m"}), "teapot");
  EXPECT_INPUT_ERROR(DescribeObject({"mug", "full", "inch"}), "--units", "inch");
}

TEST(Catalog, WarningsGoToTheReporter) {
  test::ScratchDir dir;
  // A tetrahedron with every face clockwise loads, flipped, with a warning.
  test::WriteFile(dir / "inside_out.obj",
                  "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 0.1\nf 1 2 3\nf 1 4 2\nf 1 3 4\n"
                  "f 2 4 3\n");
  std::vector<std::string> warnings;
  Reporter reporter;
  reporter.warn = [&](const std::string& w) { warnings.push_back(w); };
  const ObjectDescription d =
      DescribeObject({(dir / "inside_out.obj").string(), "full", "m"}, reporter);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("inside out"), std::string::npos) << warnings[0];
  EXPECT_EQ(ToJson(d)["warnings"], nlohmann::json(warnings));
  // assimp reads the vertices as floats: the edge is 0.1f, not 0.1.
  const double a = static_cast<float>(0.1);
  EXPECT_NEAR(ToJson(d)["volume"].get<double>(), a * a * a / 6, 1e-15);
}

TEST(Catalog, HandsAndMapping) {
  const nlohmann::json hands = ToJson(ListHands());
  ASSERT_EQ(hands["hands"].size(), 2u);
  EXPECT_EQ(hands["hands"][0]["name"], "barrett");
  EXPECT_EQ(hands["hands"][0]["dofs"], hands::BuiltinHand("barrett").num_dofs());
  EXPECT_EQ(ToJson(ListHands("robonaut"))["hands"].size(), 1u);
  EXPECT_INPUT_ERROR(ListHands("octopus"), "octopus");

  // One human grasp on one hand: a flat document; otherwise a list.
  const nlohmann::json one = ToJson(MapGrasps({"power_sphere", "barrett"}));
  EXPECT_EQ(one["human"], "Power Sphere");
  EXPECT_EQ(one["grasp"], hands::MapHumanGrasp("Power Sphere", "barrett").grasp);
  const nlohmann::json all = ToJson(MapGrasps({}));
  EXPECT_EQ(all["mappings"].size(), hands::HumanGraspNames().size() * 2);
  EXPECT_FALSE(all.contains("human"));
  EXPECT_EQ(ToJson(MapGrasps({"Platform", ""}))["human"], "Platform");
  EXPECT_INPUT_ERROR(MapGrasps({"karate chop", ""}), "karate chop");
}

}  // namespace
}  // namespace graspx::experience
