// `graspx quality`: JSON contract of quality.md, batches, metric selection,
// degenerate sets and input errors.
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../test_util.h"
#include "graspx/planner/quality.h"

namespace {

using graspx::test::RunGraspx;
using graspx::test::ScratchDir;
using graspx::test::WriteFile;
using nlohmann::json;
namespace gp = graspx::planner;

const char* kFiveContacts = R"({"mu": 0.5, "cone_edges": 8, "center": [0.001, 0, 0],
  "torque_scale": 0.05, "contacts": [
  {"position": [0.05, 0, 0], "normal": [-2, 0, 0]}, {"position": [-0.05, 0, 0], "normal": [1, 0, 0]},
  {"position": [0, 0.05, 0], "normal": [0, -1, 0]}, {"position": [0, -0.05, 0], "normal": [0, 1, 0.1]},
  {"position": [0, 0, 0.05], "normal": [0, 0, -1], "mu": 0.3}]})";

struct QRun {
  int code;
  json doc;
  std::string err;
};

QRun Quality(const std::string& text, const std::string& flags = "--json") {
  ScratchDir dir;
  WriteFile(dir / "in.json", text);
  const auto r = RunGraspx("quality --input '" + (dir / "in.json").string() + "' " + flags);
  QRun out{r.exit_code, json(), r.err};
  if (r.exit_code == 0 && flags.find("--json") != std::string::npos) out.doc = json::parse(r.out);
  return out;
}

TEST(QualityCli, ContactSetMatchesLibrary) {
  const QRun r = Quality(kFiveContacts);
  ASSERT_EQ(r.code, 0) << r.err;
  // Same set through the library (normals normalised, per-contact mu).
  std::vector<gp::Contact> cs(5);
  const double p[5][3] = {{0.05, 0, 0}, {-0.05, 0, 0}, {0, 0.05, 0}, {0, -0.05, 0}, {0, 0, 0.05}};
  const double n[5][3] = {{-2, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0.1}, {0, 0, -1}};
  for (int i = 0; i < 5; ++i) {
    cs[i].p_OC = Eigen::Vector3d(p[i][0], p[i][1], p[i][2]);
    cs[i].n_OC = Eigen::Vector3d(n[i][0], n[i][1], n[i][2]);
    cs[i].mu = i == 4 ? 0.3 : 0.5;
  }
  gp::WrenchSpaceParams params;
  params.p_OCenter = Eigen::Vector3d(0.001, 0, 0);
  params.torque_scale = 0.05;
  const gp::QualityResult ref =
      gp::EvaluateGrasp(cs, params, gp::Metrics::kBoth, gp::Method::kQhull);
  ASSERT_TRUE(ref.force_closure);
  EXPECT_EQ(r.doc["force_closure"], true);
  const double eps = r.doc["epsilon_l1"];
  const double vol = r.doc["volume_l1"];
  EXPECT_NEAR(eps, ref.epsilon_l1, 1e-9 * ref.epsilon_l1 + 1e-15);
  EXPECT_NEAR(vol, ref.volume_l1, 1e-12 * ref.volume_l1);
  EXPECT_GT(eps, 0.01);
  // --method qhull gives the same numbers; --metrics epsilon_l1 leaves volume out.
  const QRun q = Quality(kFiveContacts, "--json --method qhull");
  ASSERT_EQ(q.code, 0) << q.err;
  EXPECT_NEAR(q.doc["epsilon_l1"].get<double>(), eps, 1e-9 * eps);
  const QRun e = Quality(kFiveContacts, "--json --metrics epsilon_l1");
  ASSERT_EQ(e.code, 0) << e.err;
  EXPECT_TRUE(e.doc.contains("epsilon_l1"));
  EXPECT_FALSE(e.doc.contains("volume_l1"));
  EXPECT_EQ(e.doc["epsilon_l1"].get<double>(), eps);
  const QRun v = Quality(kFiveContacts, "--json --metrics volume_l1");
  ASSERT_EQ(v.code, 0) << v.err;
  EXPECT_FALSE(v.doc.contains("epsilon_l1"));
  EXPECT_EQ(v.doc["volume_l1"].get<double>(), vol);
  // Human-readable table.
  const auto t = Quality(kFiveContacts, "");
  EXPECT_EQ(t.code, 0);
}

TEST(QualityCli, BatchOfMixedFormsAndDegenerateSets) {
  // Cross-polytope +-a e_i: epsilon = a / sqrt(6), volume 2^6 a^6 / 6!.
  json cross = json::array();
  for (int i = 0; i < 6; ++i) {
    for (double s : {0.5, -0.5}) {
      json w = json::array({0, 0, 0, 0, 0, 0});
      w[i] = s;
      cross.push_back(w);
    }
  }
  json batch;
  batch["sets"] = json::array();
  batch["sets"].push_back({{"mu", 0.5}, {"contacts", json::array()}});
  batch["sets"].push_back({{"wrenches", cross}});
  batch["sets"].push_back({{"wrenches", json::array()}});
  batch["sets"].push_back(json::parse(kFiveContacts));
  // Two opposite contacts: no closure (rotation about their axis is free).
  batch["sets"].push_back(json::parse(R"({"mu": 1.0, "contacts": [
      {"position": [0.05, 0, 0], "normal": [-1, 0, 0]}, {"position": [-0.05, 0, 0], "normal": [1, 0, 0]}]})"));
  // mu = 0 single contact repeated.
  batch["sets"].push_back(json::parse(R"({"mu": 0.0, "contacts": [
      {"position": [0.05, 0, 0], "normal": [-1, 0, 0]}, {"position": [0.05, 0, 0], "normal": [-1, 0, 0]}]})"));
  const QRun r = Quality(batch.dump());
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(r.doc["results"].size(), 6u);
  const json& res = r.doc["results"];
  for (int k : {0, 2, 4, 5}) {
    EXPECT_EQ(res[k]["force_closure"], false) << k;
    EXPECT_EQ(res[k]["epsilon_l1"].get<double>(), 0.0) << k;
    EXPECT_EQ(res[k]["volume_l1"].get<double>(), 0.0) << k;
  }
  EXPECT_EQ(res[1]["force_closure"], true);
  EXPECT_NEAR(res[1]["epsilon_l1"].get<double>(), 0.5 / std::sqrt(6.0), 1e-14);
  EXPECT_NEAR(res[1]["volume_l1"].get<double>(), 64 * std::pow(0.5, 6) / 720, 1e-14);
  EXPECT_EQ(res[3]["force_closure"], true);
  const QRun single = Quality(kFiveContacts);
  EXPECT_EQ(res[3]["epsilon_l1"], single.doc["epsilon_l1"]);
  EXPECT_EQ(res[4]["wrenches"], 16);
}

TEST(QualityCli, InvalidInputExitsTwoNamingTheField) {
  auto expect_error = [](const std::string& text, const std::string& field,
                         const std::string& flags = "--json") {
    const QRun r = Quality(text, flags);
    EXPECT_EQ(r.code, 2) << text;
    EXPECT_NE(r.err.find("graspx: error:"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(field), std::string::npos) << "expected '" << field << "' in " << r.err;
  };
  const std::string ok = R"({"position": [0.05, 0, 0], "normal": [-1, 0, 0]})";
  expect_error(R"({"sets": [{"wrenches": []}, {"wrenches": []}, {"mu": 0.5, "contacts": [)" + ok +
                   R"(, {"position": [0, 0, 0], "normal": [0, 0, 0]}]}]})",
               "sets[2].contacts[1].normal");
  expect_error(R"({"mu": -0.5, "contacts": [)" + ok + "]}", "mu");
  expect_error(R"({"mu": 0.5, "cone_edges": 2, "contacts": [)" + ok + "]}", "cone_edges");
  expect_error(R"({"mu": 0.5, "contacts": [{"position": [0.05, 0], "normal": [-1, 0, 0]}]})",
               "contacts[0].position");
  expect_error(R"({"mu": 0.5, "contacts": [{"position": [1e999, 0, 0], "normal": [-1, 0, 0]}]})",
               "1e999");  // the parser rejects it (number overflow)
  expect_error(R"({"mu": "high", "contacts": [)" + ok + "]}", "mu");
  expect_error(R"({"mu": 0.5, "contacts": [)" + ok +
                   R"(, {"position": [0,0,0], "normal": [1,0,0], "mu": -1}]})",
               "contacts[1].mu");
  expect_error(R"({"wrenches": [[1, 0, 0, 0, 0, 0], [1, 2, 3, 4, 5]]})", "wrenches[1]");
  expect_error(R"({"wrenches": [[1, 0, 0, 0, "x", 0]]})", "wrenches[0][4]");
  expect_error(R"({"wrenches": {"a": 1}})", "wrenches");
  expect_error(R"({"sets": {"a": 1}})", "sets");
  expect_error(R"({"sets": [3]})", "sets[0]");
  expect_error(R"({"mu": 0.5})", "contacts");
  expect_error(R"({"contacts": [)" + ok + "]}", "mu");
  expect_error("{\"mu\": 0.5, \"contacts\": [", "malformed JSON");
  expect_error(R"({"mu": 0.5, "contacts": [)" + ok + "]}", "--metrics", "--metrics bogus");
  expect_error(R"({"mu": 0.5, "contacts": [)" + ok + "]}", "--method", "--method exact");
  const auto missing = RunGraspx("quality --input /nonexistent/q.json --json");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("/nonexistent/q.json"), std::string::npos);
}

}  // namespace
