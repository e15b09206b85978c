// The quality use case: the JSON forms of contact and wrench sets, checked
// against the planner's metric computed directly.
#include "graspx/experience/quality.h"

#include <gtest/gtest.h>

#include "../test_util.h"

namespace graspx::experience {
namespace {

using nlohmann::json;

core::JsonDocument Doc(const std::string& text) {
  return core::JsonDocument::Parse(text, "q.json");
}

const char* kContacts = R"({"mu": 0.5, "center": [0, 0, 0], "torque_scale": 0.05,
  "contacts": [{"position": [0.05, 0, 0], "normal": [-1, 0, 0]},
               {"position": [-0.05, 0, 0], "normal": [1, 0, 0], "mu": 0.8},
               {"position": [0, 0.05, 0], "normal": [0, -1, 0]}]})";

TEST(Quality, ContactSetEqualsThePlannersMetric) {
  const QualityReport report = EvaluateQuality(Doc(kContacts), {});
  ASSERT_EQ(report.results.size(), 1u);
  EXPECT_FALSE(report.batch);
  std::vector<planner::Contact> contacts(3);
  contacts[0].p_OC = {0.05, 0, 0};
  contacts[0].n_OC = {-1, 0, 0};
  contacts[0].mu = 0.5;
  contacts[1].p_OC = {-0.05, 0, 0};
  contacts[1].n_OC = {1, 0, 0};
  contacts[1].mu = 0.8;
  contacts[2].p_OC = {0, 0.05, 0};
  contacts[2].n_OC = {0, -1, 0};
  contacts[2].mu = 0.5;
  planner::WrenchSpaceParams params;
  params.torque_scale = 0.05;
  const planner::QualityResult direct = planner::EvaluateGrasp(contacts, params);
  EXPECT_EQ(report.results[0].force_closure, direct.force_closure);
  EXPECT_DOUBLE_EQ(report.results[0].epsilon_l1, direct.epsilon_l1);
  EXPECT_DOUBLE_EQ(report.results[0].volume_l1, direct.volume_l1);
  EXPECT_EQ(report.wrenches[0], 3u * 8);
  const json doc = ToJson(report);
  EXPECT_EQ(doc["wrenches"], 24);
  EXPECT_EQ(doc["method"], "fast");
  EXPECT_DOUBLE_EQ(doc["epsilon_l1"].get<double>(), direct.epsilon_l1);
}

TEST(Quality, BatchesAndMetricSelection) {
  const std::string batch = std::string(R"({"sets": [)") + kContacts +
                            R"(, {"wrenches": [[1,0,0,0,0,0], [-1,0,0,0,0,0]]}]})";
  QualityRequest eps_only;
  eps_only.metrics = "epsilon_l1";
  const QualityReport report = EvaluateQuality(Doc(batch), eps_only);
  EXPECT_TRUE(report.batch);
  ASSERT_EQ(report.results.size(), 2u);
  EXPECT_FALSE(report.results[1].force_closure);
  const json doc = ToJson(report);
  ASSERT_EQ(doc["results"].size(), 2u);
  EXPECT_TRUE(doc["results"][0].contains("epsilon_l1"));
  EXPECT_FALSE(doc["results"][0].contains("volume_l1"));
  EXPECT_EQ(doc["results"][1]["wrenches"], 2);
}

TEST(Quality, ErrorsNameTheField) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"mu": -0.5, "contacts": []})", "q.json: mu: must be >= 0"},
      {R"({"mu": 0.5, "cone_edges": 2, "contacts": []})",
       "q.json: cone_edges: expected an integer"},
      {R"({"contacts": [{"position": [0,0,0], "normal": [1,0,0]}]})", "q.json: mu: missing"},
      {R"({"mu": 1, "contacts": [{"position": [0,0], "normal": [1,0,0]}]})",
       "q.json: contacts[0].position: expected an array of 3 numbers"},
      {R"({"mu": 1, "contacts": [{"position": [0,0,0], "normal": [0,0,0]}]})",
       "contacts[0].normal: zero vector"},
      {R"({"wrenches": [[1, 0, 0, 0, "x", 0]]})", "q.json: wrenches[0][4]: expected a number"},
      {R"({"sets": [3]})", "q.json: sets[0]: expected an object"},
      {R"({"sets": [{"mu": 1}]})", R"(sets[0]: has neither "contacts" nor "wrenches")"},
      {R"([1])", "q.json: top level: expected an object"},
  };
  for (const auto& [text, message] : cases) {
    EXPECT_INPUT_ERROR(EvaluateQuality(Doc(text), {}), message);
  }
  QualityRequest bad;
  bad.metrics = "bogus";
  EXPECT_INPUT_ERROR(EvaluateQuality(Doc(kContacts), bad), "--metrics", "bogus");
  bad = {};
  bad.method = "exact";
  EXPECT_INPUT_ERROR(EvaluateQuality(Doc(kContacts), bad), "--method", "exact");
  EXPECT_INPUT_ERROR(EvaluateQuality(std::filesystem::path("/nonexistent/q.json"), {}),
                     "/nonexistent/q.json");
}

}  // namespace
}  // namespace graspx::experience
