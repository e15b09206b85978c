// Tests of the CSV / JSON export: RFC 4180 quoting (checked by an independent
// parser), column layout, values against the records, JSON structure.
#include "graspx/database/export.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "../test_util.h"
#include "db_test_util.h"

namespace graspx::database {
namespace {

using graspx::test::ScratchDir;
using test::MakeRecord;
using test::MakeRecords;

// Minimal RFC 4180 reader: records separated by CRLF (or LF), fields by
// commas, quoted fields may contain commas, CR, LF and doubled quotes.
std::vector<std::vector<std::string>> ParseCsv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> row;
  std::string field;
  bool quoted = false, in_row = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < text.size() && text[i + 1] == '"') {
          field += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        field += c;
      }
      continue;
    }
    in_row = true;
    if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      row.push_back(field);
      field.clear();
    } else if (c == '\r' || c == '\n') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      row.push_back(field);
      field.clear();
      rows.push_back(row);
      row.clear();
      in_row = false;
    } else {
      field += c;
    }
  }
  if (in_row) {
    row.push_back(field);
    rows.push_back(row);
  }
  return rows;
}

TEST(Export, CsvFieldQuoting) {
  EXPECT_EQ(CsvField("plain"), "plain");
  EXPECT_EQ(CsvField(""), "");
  EXPECT_EQ(CsvField("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvField("line\nbreak"), "\"line\nbreak\"");
  EXPECT_EQ(CsvField("cr\rx"), "\"cr\rx\"");
  EXPECT_EQ(CsvField("{\"a\": 1, \"b\": 2}"), "\"{\"\"a\"\": 1, \"\"b\"\": 2}\"");
  // Round trip through the independent parser.
  for (const std::string s : {"x", "a,b", "\"", "\"\"", "a\r\nb", ",,,", "q\"q,\n"}) {
    const auto rows = ParseCsv(CsvField(s) + "," + CsvField(s) + "\r\n");
    ASSERT_EQ(rows.size(), 1u) << s;
    ASSERT_EQ(rows[0].size(), 2u) << s;
    EXPECT_EQ(rows[0][0], s);
    EXPECT_EQ(rows[0][1], s);
  }
}

TEST(Export, ParseFormat) {
  EXPECT_EQ(ParseExportFormat("csv"), ExportFormat::kCsv);
  EXPECT_EQ(ParseExportFormat("JSON"), ExportFormat::kJson);
  EXPECT_INPUT_ERROR(ParseExportFormat("xml"), "--format", "'xml'");
}

std::map<std::string, std::string> RowMap(const std::vector<std::string>& header,
                                          const std::vector<std::string>& row) {
  std::map<std::string, std::string> m;
  for (size_t i = 0; i < header.size(); ++i) m[header[i]] = row.at(i);
  return m;
}

TEST(Export, CsvRowsMatchRecords) {
  ScratchDir dir;
  auto db = ExperienceDb::Open(dir / "x.db", OpenMode::kReadWrite);
  auto records = MakeRecords(0, 25);
  records[0].key.object = "odd, \"name\"";  // needs quoting
  records[0].status = "multi\nline";
  records[1].epsilon_l1 = std::numeric_limits<double>::quiet_NaN();
  records[2].epsilon_l1 = 0.1 + 0.2;  // needs 17 digits to round-trip
  db.InsertBatch(records);
  std::ostringstream out;
  const long long n = ExportGrasps(db, out, {});
  EXPECT_EQ(n, 25);
  const auto rows = ParseCsv(out.str());
  ASSERT_EQ(rows.size(), 26u);
  EXPECT_EQ(rows[0], ExportColumns());
  for (size_t i = 1; i < rows.size(); ++i) ASSERT_EQ(rows[i].size(), ExportColumns().size());
  // Key order: the object "mug" sorts after "odd...". Look rows up by key.
  std::map<std::tuple<std::string, int, int, int, int>, std::map<std::string, std::string>> by_key;
  for (size_t i = 1; i < rows.size(); ++i) {
    auto m = RowMap(rows[0], rows[i]);
    by_key[{m["object"], std::stoi(m["i_theta"]), std::stoi(m["i_phi"]), std::stoi(m["i_psi"]),
            std::stoi(m["i_retract"])}] = m;
  }
  ASSERT_EQ(by_key.size(), 25u);
  for (const auto& r : records) {
    const auto& m =
        by_key.at({r.key.object, r.key.i_theta, r.key.i_phi, r.key.i_psi, r.key.i_retract});
    EXPECT_EQ(m.at("status"), r.status);
    EXPECT_EQ(m.at("hand"), "barrett");
    EXPECT_EQ(m.at("mode"), "kinematic");
    EXPECT_EQ(m.at("force_closure"), r.force_closure ? "1" : "0");
    if (std::isnan(r.epsilon_l1)) {
      EXPECT_EQ(m.at("epsilon_l1"), "");
    } else {
      EXPECT_EQ(std::stod(m.at("epsilon_l1")), r.epsilon_l1);  // exact round trip
    }
    EXPECT_EQ(std::stod(m.at("theta")), r.theta);
    EXPECT_EQ(std::stod(m.at("px")), r.X_OH.translation().x());
    EXPECT_NEAR(std::stod(m.at("pre_pz")), r.X_OH_pregrasp.translation().z(), 1e-15);
    EXPECT_EQ(std::stoul(m.at("n_contacts")), r.contacts.size());
    if (r.robustness) {
      EXPECT_EQ(std::stod(m.at("robustness")), *r.robustness);
    } else {
      EXPECT_EQ(m.at("robustness"), "");
    }
    EXPECT_EQ(m.at("extra"), r.extra_json);
    const auto joints = nlohmann::json::parse(m.at("joints"));
    EXPECT_EQ(joints.at("f1").get<double>(), r.joints[0].second);
    // The quaternion reproduces the rotation.
    const Eigen::Quaterniond q(std::stod(m.at("qw")), std::stod(m.at("qx")), std::stod(m.at("qy")),
                               std::stod(m.at("qz")));
    EXPECT_TRUE(q.toRotationMatrix().isApprox(r.X_OH.linear(), 1e-12));
  }
}

TEST(Export, JsonDocument) {
  ScratchDir dir;
  auto db = ExperienceDb::Open(dir / "x.db", OpenMode::kReadWrite);
  auto records = MakeRecords(0, 12);
  records[1].epsilon_l1 = std::numeric_limits<double>::quiet_NaN();
  db.InsertBatch(records);
  db.InsertBatch(MakeRecords(0, 3, "orange"));
  std::ostringstream out;
  ExportOptions options;
  options.format = ExportFormat::kJson;
  EXPECT_EQ(ExportGrasps(db, out, options), 15);
  const auto doc = nlohmann::json::parse(out.str());
  ASSERT_TRUE(doc.at("grasps").is_array());
  EXPECT_EQ(doc.at("grasps").size(), 15u);
  EXPECT_EQ(doc.at("count"), 15);
  // Key order: mug before orange.
  EXPECT_EQ(doc["grasps"][0]["object"], "mug");
  EXPECT_EQ(doc["grasps"][14]["object"], "orange");
  for (const auto& g : doc["grasps"]) {
    for (const char* field : {"object", "model", "hand", "grasp", "theta", "phi", "psi", "retract",
                              "mode", "status", "force_closure", "epsilon_l1", "volume_l1",
                              "hand_pose", "joints", "contacts", "robustness"}) {
      EXPECT_TRUE(g.contains(field)) << field;
    }
    EXPECT_TRUE(g["force_closure"].is_boolean());
    EXPECT_EQ(g["contacts"].size(), g["n_contacts"].get<size_t>());
  }
  // Find record 1 (NaN epsilon -> null) and record 0 (extra is JSON, not text).
  int nulls = 0;
  for (const auto& g : doc["grasps"]) {
    if (g["epsilon_l1"].is_null()) ++nulls;
    if (g["object"] == "mug" && g["i_theta"] == 0 && g["i_phi"] == 0 && g["i_psi"] == 0) {
      EXPECT_EQ(g["extra"]["final_grasp_force"], 12.5);
      EXPECT_EQ(g["contacts"].size(), MakeRecord(0).contacts.size());
    }
  }
  EXPECT_EQ(nulls, 1);
  // Filter: only oranges.
  options.filter.object = "orange";
  std::ostringstream out2;
  EXPECT_EQ(ExportGrasps(db, out2, options), 3);
  EXPECT_EQ(nlohmann::json::parse(out2.str())["grasps"].size(), 3u);
}

TEST(Export, EmptyDatabase) {
  ScratchDir dir;
  auto db = ExperienceDb::Open(dir / "x.db", OpenMode::kReadWrite);
  std::ostringstream csv;
  EXPECT_EQ(ExportGrasps(db, csv, {}), 0);
  const auto rows = ParseCsv(csv.str());
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0], ExportColumns());
  std::ostringstream json;
  ExportOptions options;
  options.format = ExportFormat::kJson;
  EXPECT_EQ(ExportGrasps(db, json, options), 0);
  EXPECT_EQ(nlohmann::json::parse(json.str())["grasps"].size(), 0u);
}

}  // namespace
}  // namespace graspx::database
