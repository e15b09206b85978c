// Tests of graspx::database::ExperienceDb: round trips, idempotence, resume,
// retrieval order (against a brute-force sort), file validation, merge, and a
// real kill -9 during inserts.
#include "graspx/database/experience_db.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <thread>

#include "../test_util.h"
#include "db_test_util.h"

namespace graspx::database {
namespace {

using graspx::test::ReadFile;
using graspx::test::ScratchDir;
using graspx::test::WriteFile;
using test::MakeRecord;
using test::MakeRecords;
using test::RawDb;

void ExpectPoseNear(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  EXPECT_TRUE(a.matrix().isApprox(b.matrix(), 1e-12)) << a.matrix() << "\nvs\n" << b.matrix();
}

void ExpectSameRecord(const GraspRecord& a, const GraspRecord& b, bool with_contacts = true) {
  EXPECT_EQ(a.key, b.key);
  EXPECT_DOUBLE_EQ(a.theta, b.theta);
  EXPECT_DOUBLE_EQ(a.phi, b.phi);
  EXPECT_DOUBLE_EQ(a.psi, b.psi);
  EXPECT_DOUBLE_EQ(a.retract, b.retract);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.force_closure, b.force_closure);
  if (std::isnan(a.epsilon_l1)) {
    EXPECT_TRUE(std::isnan(b.epsilon_l1));
  } else {
    EXPECT_EQ(a.epsilon_l1, b.epsilon_l1);  // exact: REAL is a binary64
  }
  if (std::isnan(a.volume_l1)) {
    EXPECT_TRUE(std::isnan(b.volume_l1));
  } else {
    EXPECT_EQ(a.volume_l1, b.volume_l1);
  }
  ExpectPoseNear(a.X_OH, b.X_OH);
  ExpectPoseNear(a.X_OH_pregrasp, b.X_OH_pregrasp);
  ASSERT_EQ(a.joints.size(), b.joints.size());
  for (size_t i = 0; i < a.joints.size(); ++i) {
    EXPECT_EQ(a.joints[i].first, b.joints[i].first);
    EXPECT_EQ(a.joints[i].second, b.joints[i].second);
  }
  EXPECT_EQ(a.sim_seconds, b.sim_seconds);
  EXPECT_EQ(a.robustness, b.robustness);
  if (a.extra_json.empty()) {
    EXPECT_TRUE(b.extra_json.empty());
  } else {
    EXPECT_EQ(a.extra_json, b.extra_json);
  }
  if (!with_contacts) return;
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  for (size_t i = 0; i < a.contacts.size(); ++i) {
    EXPECT_EQ(a.contacts[i].link, b.contacts[i].link);
    EXPECT_EQ(a.contacts[i].p_OC, b.contacts[i].p_OC);
    EXPECT_EQ(a.contacts[i].n_OC, b.contacts[i].n_OC);
    EXPECT_EQ(a.contacts[i].mu, b.contacts[i].mu);
  }
}

TEST(ExperienceDb, ReadingLeavesTheDirectoryByteIdentical) {
  ScratchDir dir;
  const auto path = dir / "x.db";
  {
    ExperienceDb db = ExperienceDb::Open(path, OpenMode::kReadWrite);
    db.InsertBatch(MakeRecords(0, 20));
  }
  auto listing = [&] {
    std::map<std::string, std::string> files;
    for (const auto& e : std::filesystem::directory_iterator(dir.path())) {
      files[e.path().filename().string()] = ReadFile(e.path());
    }
    return files;
  };
  const auto before = listing();
  ASSERT_EQ(before.size(), 1u) << "a closed database is one file";
  {
    const ExperienceDb db = ExperienceDb::Open(path, OpenMode::kReadOnly);
    EXPECT_EQ(db.CountGrasps(), 20);
    EXPECT_EQ(listing(), before) << "a read-only connection created or changed a file";
  }
  EXPECT_EQ(listing(), before);
}

TEST(ExperienceDb, CreatesSchemaWithDocumentedColumns) {
  ScratchDir dir;
  const auto path = dir / "x.db";
  {
    const ExperienceDb open = ExperienceDb::Open(path, OpenMode::kReadWrite);
    EXPECT_EQ(RawDb(path).Rows("PRAGMA journal_mode")[0][0], "wal") << "WAL while written";
  }
  RawDb raw(path);
  std::set<std::string> columns;
  for (const auto& row : raw.Rows("SELECT name FROM pragma_table_info('grasps')")) {
    columns.insert(row[0]);
  }
  for (const char* c :
       {"object",    "model",    "hand",       "grasp",       "theta",         "phi",
        "psi",       "retract",  "mode",       "status",      "force_closure", "epsilon_l1",
        "volume_l1", "i_theta",  "i_phi",      "i_psi",       "i_retract",     "px",
        "qw",        "pre_px",   "pre_qz",     "joint_names", "joint_values",  "robustness",
        "extra",     "build_id", "created_at", "n_contacts"}) {
    EXPECT_TRUE(columns.count(c)) << c;
  }
  for (const char* t :
       {"grasp_data", "grasp_sets", "statuses", "joint_lists", "approaches", "retracts",
        "contact_links", "contact_data", "objects", "hands", "builds", "meta"}) {
    EXPECT_EQ(raw.Scalar(std::string("SELECT count(*) FROM sqlite_schema WHERE type='table' AND "
                                     "name='") +
                         t + "'"),
              1)
        << t;
  }
  EXPECT_EQ(raw.Scalar("SELECT count(*) FROM sqlite_schema WHERE type='view' AND name='grasps'"),
            1);
  EXPECT_EQ(raw.Scalar("SELECT count(*) FROM sqlite_schema WHERE type='view' AND name='contacts'"),
            1);
  std::set<std::string> contact_columns;
  for (const auto& row : raw.Rows("SELECT name FROM pragma_table_info('contacts')")) {
    contact_columns.insert(row[0]);
  }
  EXPECT_EQ(contact_columns, (std::set<std::string>{"grasp_id", "idx", "link", "px", "py", "pz",
                                                    "nx", "ny", "nz", "mu"}));
  // At rest (the last writer closed it) in rollback-journal mode: readers
  // create no -wal and -shm files.
  EXPECT_EQ(raw.Rows("PRAGMA journal_mode")[0][0], "delete");
  EXPECT_FALSE(std::filesystem::exists(path.string() + "-wal"));
  EXPECT_FALSE(std::filesystem::exists(path.string() + "-shm"));
  EXPECT_EQ(raw.Scalar("PRAGMA application_id"), kApplicationId);
  EXPECT_EQ(raw.Scalar("PRAGMA user_version"), kSchemaVersion);
  EXPECT_EQ(raw.Rows("SELECT value FROM meta WHERE key='schema_version'")[0][0],
            std::to_string(kSchemaVersion));
  // Re-opening an existing database works in both modes.
  EXPECT_NO_THROW(ExperienceDb::Open(path, OpenMode::kReadWrite));
  EXPECT_NO_THROW(ExperienceDb::Open(path, OpenMode::kReadOnly));
}

TEST(ExperienceDb, RoundTripsAllFields) {
  ScratchDir dir;
  auto db = ExperienceDb::Open(dir / "x.db", OpenMode::kReadWrite);
  std::vector<GraspRecord> records = MakeRecords(0, 30);
  // Special values: NaN qualities are stored as NULL and come back as NaN.
  records[1].epsilon_l1 = std::numeric_limits<double>::quiet_NaN();
  records[1].volume_l1 = std::numeric_limits<double>::quiet_NaN();
  records[2].joints.clear();
  records[3].key.mode = "dynamic";
  records[3].extra_json = R"({"displacement": [0.001, 0.0, -0.002], "final_grasp_force": 9.5})";
  ASSERT_TRUE(records[4].robustness.has_value());
  ASSERT_FALSE(records[5].robustness.has_value());
  // Compact storage: a hand that never moved (final pose = pre-grasp pose,
  // joints = the rest values of the joint list), all-zero joints.
  records[6].X_OH = records[6].X_OH_pregrasp;
  records[7].X_OH = records[7].X_OH_pregrasp;
  for (auto& [name, value] : records[8].joints) value = 0.0;
  EXPECT_EQ(db.InsertBatch(records), 30);
  for (const auto& r : records) {
    const auto found = db.FindGrasp(r.key);
    ASSERT_TRUE(found.has_value()) << r.key.i_theta;
    ExpectSameRecord(r, *found);
    const auto no_contacts = db.FindGrasp(r.key, /*with_contacts=*/false);
    ASSERT_TRUE(no_contacts.has_value());
    EXPECT_TRUE(no_contacts->contacts.empty());
  }
  GraspKey missing = records[0].key;
  missing.i_theta = 99;
  EXPECT_FALSE(db.FindGrasp(missing).has_value());
  // Same rows through the raw SQL schema (independent of the reader).
  RawDb raw(dir / "x.db");
  long long n_contacts = 0;
  for (const auto& r : records) n_contacts += static_cast<long long>(r.contacts.size());
  EXPECT_EQ(raw.Scalar("SELECT count(*) FROM contacts"), n_contacts);
  EXPECT_EQ(raw.Scalar("SELECT count(*) FROM grasps WHERE epsilon_l1 IS NULL"), 1);
  EXPECT_EQ(raw.Scalar("SELECT count(*) FROM grasps WHERE mode = 'dynamic'"), 1);
  // Joints: the names once per list, the values as little-endian doubles
  // (0.5 = 0x3FE0000000000000).
  EXPECT_EQ(raw.Rows("SELECT json_extract(joint_names, '$[1]'), hex(substr(joint_values, 9, 8)) "
                     "FROM grasps WHERE i_theta = 0 AND i_phi = 0 AND i_psi = 0 AND "
                     "i_retract = 0")[0],
            (std::vector<std::string>{"f2", "000000000000E03F"}));
  // Three lists of the same names: the moved rows' (no rest values), and
  // the rest values of records 6 and of 7, whose final pose and joints are
  // not stored again. NULL joint_values: 2 (no joints), 6, 7, 8 (all 0).
  EXPECT_EQ(raw.Scalar("SELECT count(*) FROM joint_lists"), 3);
  EXPECT_EQ(raw.Scalar("SELECT count(*) FROM grasp_data WHERE px IS NULL"), 2);
  EXPECT_EQ(raw.Scalar("SELECT count(*) FROM grasp_data WHERE joint_values IS NULL"), 4);
  EXPECT_EQ(raw.Scalar("SELECT count(*) FROM grasps WHERE joint_values IS NULL"), 2);
  EXPECT_EQ(raw.Scalar("SELECT count(*) FROM grasps WHERE px = pre_px AND qz = pre_qz"), 2);
  // created_at reads as ISO-8601 UTC.
  EXPECT_EQ(raw.Rows("SELECT created_at FROM grasps LIMIT 1")[0][0].size(), 20u);
  // The stored quaternion is unit and gives back the rotation.
  const auto q = raw.Rows(
      "SELECT qw, qx, qy, qz FROM grasps WHERE i_theta = 1 AND i_phi = 0 "
      "AND i_psi = 0 AND i_retract = 0")[0];
  const Eigen::Quaterniond quat(std::stod(q[0]), std::stod(q[1]), std::stod(q[2]), std::stod(q[3]));
  EXPECT_NEAR(quat.norm(), 1.0, 1e-12);
  EXPECT_TRUE(quat.toRotationMatrix().isApprox(records[1].X_OH.linear(), 1e-12));
}

// Schema 3 stores an approach (angles, pre-grasp pose) once per grid indices
// (i_theta, i_phi, i_psi) and a retract once per i_retract; records of the
// same indices with other values get another variant, and all read back
// bitwise.
TEST(ExperienceDb, SharesApproachesAndKeepsVariantsExact) {
  ScratchDir dir;
  auto db = ExperienceDb::Open(dir / "x.db", OpenMode::kReadWrite);
  std::vector<GraspRecord> records;
  GraspRecord base = MakeRecord(7);
  for (int i_retract = 0; i_retract < 4; ++i_retract) {
    GraspRecord r = base;
    r.key.i_retract = i_retract;
    r.retract = 0.01 + 0.005 * i_retract;
    // A steady_clock duration in seconds: nanoseconds / 1e9.
    r.sim_seconds = static_cast<double>(123456 + i_retract) / 1e9;
    records.push_back(r);
  }
  // The same indices as records[1] in another set: shares nothing.
  records.push_back(records[1]);
  records.back().key.grasp = "precision";
  // Same approach indices, other pre-grasp pose, and an unstorable-as-ns time.
  GraspRecord other = base;
  other.key.i_retract = 9;
  other.retract = 0.01;  // the value of i_retract 0, not of 9: a new retract row
  other.X_OH_pregrasp.translation().x() += 1e-15;
  other.sim_seconds = 0.1 + 1e-17 * 3;
  records.push_back(other);
  GraspRecord negative = base;
  negative.key.i_retract = 10;
  negative.theta = -0.0;
  negative.sim_seconds = 1.0 / 3.0;
  records.push_back(negative);
  EXPECT_EQ(db.InsertBatch(records), 7);
  for (const auto& r : records) {
    const auto found = db.FindGrasp(r.key);
    ASSERT_TRUE(found.has_value()) << r.key.i_retract;
    ExpectSameRecord(r, *found);
  }
  RawDb raw(dir / "x.db");
  // mug/wrap: variant 0 (records 0-3), 1 (record 5), 2 (record 6);
  // mug/precision: variant 0 (record 4).
  EXPECT_EQ(raw.Scalar("SELECT count(*) FROM approaches WHERE variant = 0"), 2);
  EXPECT_EQ(raw.Scalar("SELECT count(*) FROM approaches WHERE variant = 1"), 1);
  EXPECT_EQ(raw.Scalar("SELECT count(*) FROM approaches WHERE variant = 2"), 1);
  EXPECT_EQ(raw.Scalar("SELECT count(*) FROM retracts"), 4 + 1 + 1 + 1);
  EXPECT_EQ(raw.Scalar("SELECT count(*) FROM grasp_data WHERE typeof(sim_time) = 'integer'"), 5);
  // The view presents every value as stored (read as doubles, not as text).
  sqlite3_stmt* stmt = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(raw.get(),
                               "SELECT theta, retract, pre_px, sim_seconds FROM grasps WHERE "
                               "grasp = ?1 AND i_theta = ?2 AND i_phi = ?3 AND i_psi = ?4 AND "
                               "i_retract = ?5",
                               -1, &stmt, nullptr),
            SQLITE_OK);
  for (const auto& r : records) {
    sqlite3_reset(stmt);
    sqlite3_bind_text(stmt, 1, r.key.grasp.c_str(), -1, SQLITE_TRANSIENT);
    const int indices[4] = {r.key.i_theta, r.key.i_phi, r.key.i_psi, r.key.i_retract};
    for (int k = 0; k < 4; ++k) sqlite3_bind_int(stmt, 2 + k, indices[k]);
    ASSERT_EQ(sqlite3_step(stmt), SQLITE_ROW) << r.key.i_retract;
    EXPECT_EQ(sqlite3_column_double(stmt, 0), r.theta);
    EXPECT_EQ(sqlite3_column_double(stmt, 1), r.retract);
    EXPECT_EQ(sqlite3_column_double(stmt, 2), r.X_OH_pregrasp.translation().x());
    EXPECT_EQ(sqlite3_column_double(stmt, 3), r.sim_seconds) << r.key.i_retract;
  }
  sqlite3_finalize(stmt);
}

TEST(ExperienceDb, InsertBatchIsIdempotentAndAtomic) {
  ScratchDir dir;
  auto db = ExperienceDb::Open(dir / "x.db", OpenMode::kReadWrite);
  EXPECT_EQ(db.InsertBatch(MakeRecords(0, 50)), 50);
  EXPECT_EQ(db.InsertBatch(MakeRecords(0, 50)), 0);
  EXPECT_EQ(db.CountGrasps(), 50);
  // Overlap: 25 old + 25 new. The old ones, although their content differs,
  // are not changed (first write wins), and their contacts are not doubled.
  auto overlap = MakeRecords(25, 50);
  for (auto& r : overlap) {
    r.status = "changed";
    r.contacts.push_back({"extra_link", Eigen::Vector3d::Ones(), Eigen::Vector3d::UnitX(), 0.9});
  }
  EXPECT_EQ(db.InsertBatch(overlap), 25);
  EXPECT_EQ(db.CountGrasps(), 75);
  const auto old = db.FindGrasp(MakeRecord(30).key);
  ASSERT_TRUE(old);
  ExpectSameRecord(MakeRecord(30), *old);
  const auto fresh = db.FindGrasp(MakeRecord(60).key);
  ASSERT_TRUE(fresh);
  EXPECT_EQ(fresh->status, "changed");
  EXPECT_EQ(fresh->contacts.size(), MakeRecord(60).contacts.size() + 1);
  // Duplicates inside one batch count once.
  EXPECT_EQ(db.InsertBatch({MakeRecord(200), MakeRecord(200), MakeRecord(201)}), 2);
  // n_contacts of every row equals its contact rows.
  RawDb raw(dir / "x.db");
  EXPECT_EQ(raw.Scalar("SELECT count(*) FROM grasps g WHERE n_contacts != (SELECT count(*) FROM "
                       "contacts c WHERE c.grasp_id = g.id)"),
            0);
  // An invalid record anywhere rejects the whole batch.
  const long long before = db.CountGrasps();
  for (auto bad :
       {std::string("mode"), std::string("object"), std::string("extra"), std::string("robustness"),
        std::string("joints"), std::string("pose"), std::string("index")}) {
    auto batch = MakeRecords(300, 5);
    if (bad == "mode") batch[3].key.mode = "kinematics";
    if (bad == "object") batch[3].key.object = "";
    if (bad == "extra") batch[3].extra_json = "{not json";
    if (bad == "robustness") batch[3].robustness = 1.5;
    if (bad == "joints") batch[3].joints.push_back(batch[3].joints[0]);
    if (bad == "pose") batch[3].X_OH.linear() *= 2.0;  // a scaling is not a pose
    if (bad == "index") batch[3].key.i_psi = 1024;     // beyond the packed key's 10 bits
    EXPECT_THROW(db.InsertBatch(batch), std::invalid_argument) << bad;
    EXPECT_EQ(db.CountGrasps(), before) << bad;
  }
  try {
    auto batch = MakeRecords(300, 1);
    batch[0].key.mode = "fast";
    db.InsertBatch(batch);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'fast'"), std::string::npos) << e.what();
  }
  EXPECT_EQ(db.InsertBatch({}), 0);
}

TEST(ExperienceDb, ExistingKeysAreThoseOfOneBuild) {
  ScratchDir dir;
  auto db = ExperienceDb::Open(dir / "x.db", OpenMode::kReadWrite);
  db.InsertBatch(MakeRecords(0, 40));
  db.InsertBatch(MakeRecords(0, 10, "mug", "barrett", "wrap", "dynamic"));
  db.InsertBatch(MakeRecords(0, 7, "bottle"));
  db.InsertBatch(MakeRecords(0, 5, "mug", "robonaut"));
  std::set<std::tuple<int, int, int, int>> expected;
  for (int i = 0; i < 40; ++i) {
    const auto k = test::KeyOf(i);
    expected.emplace(k.i_theta, k.i_phi, k.i_psi, k.i_retract);
  }
  EXPECT_EQ(db.ExistingKeys("mug", "full", "barrett", "wrap", "kinematic"), expected);
  EXPECT_EQ(db.ExistingKeys("mug", "full", "barrett", "wrap", "dynamic").size(), 10u);
  EXPECT_EQ(db.ExistingKeys("bottle", "full", "barrett", "wrap", "kinematic").size(), 7u);
  EXPECT_EQ(db.ExistingKeys("mug", "primitive", "barrett", "wrap", "kinematic").size(), 0u);
}

// Brute-force reference of LoadGrasps: filter then sort in C++.
std::vector<GraspRecord> Reference(std::vector<GraspRecord> all, const GraspFilter& f) {
  std::vector<GraspRecord> out;
  for (auto& r : all) {
    if (f.object && r.key.object != *f.object) continue;
    if (f.hand && r.key.hand != *f.hand) continue;
    if (f.mode && r.key.mode != *f.mode) continue;
    if (f.grasp && r.key.grasp != *f.grasp) continue;
    if (f.force_closure_only && !r.force_closure) continue;
    out.push_back(r);
  }
  auto metric = [&](const GraspRecord& r) -> std::optional<double> {
    double v;
    if (f.order_by == "epsilon_l1") {
      v = r.epsilon_l1;
    } else if (f.order_by == "volume_l1") {
      v = r.volume_l1;
    } else {
      if (!r.robustness) return std::nullopt;
      v = *r.robustness;
    }
    if (std::isnan(v)) return std::nullopt;
    return v;
  };
  std::stable_sort(out.begin(), out.end(), [&](const GraspRecord& a, const GraspRecord& b) {
    if (f.order_by != "key") {
      const auto ma = metric(a), mb = metric(b);
      if (ma.has_value() != mb.has_value()) return ma.has_value();
      if (ma && *ma != *mb) return *ma > *mb;
    }
    return a.key < b.key;
  });
  if (f.limit >= 0 && static_cast<int>(out.size()) > f.limit) out.resize(f.limit);
  return out;
}

TEST(ExperienceDb, LoadGraspsMatchesBruteForceOrderAndFilters) {
  ScratchDir dir;
  auto db = ExperienceDb::Open(dir / "x.db", OpenMode::kReadWrite);
  std::vector<GraspRecord> all;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> pick(0, 4);
  for (const char* object : {"mug", "bottle"}) {
    for (const char* hand : {"barrett", "robonaut"}) {
      for (const char* mode : {"kinematic", "dynamic"}) {
        auto batch = MakeRecords(0, 60, object, hand, "wrap", mode);
        for (auto& r : batch) {
          // Coarse random qualities: many ties, some NULL.
          r.epsilon_l1 =
              pick(rng) == 0 ? std::numeric_limits<double>::quiet_NaN() : 0.1 * pick(rng);
          r.volume_l1 = 0.01 * pick(rng);
          if (pick(rng) < 2) r.robustness = 0.25 * pick(rng);
        }
        // Insert in shuffled order so row ids do not follow the key.
        std::shuffle(batch.begin(), batch.end(), rng);
        db.InsertBatch(batch);
        all.insert(all.end(), batch.begin(), batch.end());
      }
    }
  }
  std::vector<GraspFilter> filters;
  for (const char* order : {"epsilon_l1", "volume_l1", "robustness", "key"}) {
    GraspFilter f;
    f.order_by = order;
    filters.push_back(f);
    f.object = "mug";
    f.hand = "robonaut";
    filters.push_back(f);
    f.mode = "dynamic";
    f.force_closure_only = true;
    filters.push_back(f);
    f.limit = 5;
    filters.push_back(f);
    f.limit = 0;
    filters.push_back(f);
  }
  for (const auto& f : filters) {
    const auto expected = Reference(all, f);
    const auto got = db.LoadGrasps(f);
    ASSERT_EQ(got.size(), expected.size()) << f.order_by;
    for (size_t k = 0; k < got.size(); ++k) {
      EXPECT_EQ(got[k].key, expected[k].key) << f.order_by << " row " << k;
    }
    EXPECT_EQ(db.CountGrasps(f), static_cast<long long>(expected.size()));
  }
  GraspFilter bad;
  bad.order_by = "speed";
  EXPECT_THROW(db.LoadGrasps(bad), std::invalid_argument);
  // with_contacts loads the contacts of each row.
  GraspFilter fc;
  fc.force_closure_only = true;
  fc.limit = 3;
  fc.with_contacts = true;
  for (const auto& r : db.LoadGrasps(fc)) EXPECT_FALSE(r.contacts.empty());
  // A plain SQL query (as a user would type in sqlite3) agrees with the API.
  RawDb raw(dir / "x.db");
  const auto best = raw.Rows(
      "SELECT object, model, hand, grasp, theta, phi, psi, retract, mode, status, force_closure, "
      "epsilon_l1, volume_l1 FROM grasps WHERE object = 'mug' AND hand = 'barrett' AND grasp = "
      "'wrap' AND mode = 'kinematic' AND force_closure = 1 ORDER BY epsilon_l1 DESC, i_theta, "
      "i_phi, i_psi, i_retract LIMIT 1");
  GraspFilter f;
  f.object = "mug";
  f.hand = "barrett";
  f.grasp = "wrap";
  f.mode = "kinematic";
  f.force_closure_only = true;
  f.limit = 1;
  const auto api = db.LoadGrasps(f);
  ASSERT_EQ(best.size(), 1u);
  ASSERT_EQ(api.size(), 1u);
  EXPECT_EQ(best[0][0], "mug");
  EXPECT_EQ(best[0][8], "kinematic");
  EXPECT_EQ(best[0][10], "1");
  EXPECT_DOUBLE_EQ(std::stod(best[0][4]), api[0].theta);
  EXPECT_DOUBLE_EQ(std::stod(best[0][5]), api[0].phi);
  EXPECT_DOUBLE_EQ(std::stod(best[0][11]), api[0].epsilon_l1);
  EXPECT_EQ(raw.Scalar("SELECT count(*) FROM grasps WHERE force_closure = 1"), db.CountGrasps([] {
    GraspFilter g;
    g.force_closure_only = true;
    return g;
  }()));
}

TEST(ExperienceDb, BuildsObjectsHandsMetadata) {
  ScratchDir dir;
  auto db = ExperienceDb::Open(dir / "x.db", OpenMode::kReadWrite);
  // Grasps written before their build row get linked when the build is recorded.
  db.InsertBatch(MakeRecords(0, 5));
  BuildInfo b;
  b.object = "mug";
  b.model = "full";
  b.hand = "barrett";
  b.grasp = "wrap";
  b.mode = "kinematic";
  b.grid = "9x17x9";
  b.cone_edges = 8;
  b.materials_json = R"({"mu": 0.5})";
  b.parameters_json = R"({"standoff": 0.1})";
  b.graspx_version = "0.1.0";
  b.max_radius = 0.07;
  b.center_of_mass = Eigen::Vector3d(0.001, -0.002, 0.05);
  b.expected = 1377;
  db.RecordBuild(b);
  db.InsertBatch(MakeRecords(5, 5));
  RawDb raw(dir / "x.db");
  EXPECT_EQ(raw.Scalar("SELECT count(*) FROM grasps WHERE build_id IS NULL"), 0);
  EXPECT_EQ(raw.Scalar("SELECT count(DISTINCT build_id) FROM grasps"), 1);
  auto builds = db.Builds();
  ASSERT_EQ(builds.size(), 1u);
  EXPECT_EQ(builds[0].grid, "9x17x9");
  EXPECT_EQ(builds[0].cone_edges, 8);
  EXPECT_EQ(builds[0].materials_json, b.materials_json);
  EXPECT_EQ(builds[0].parameters_json, b.parameters_json);
  EXPECT_EQ(builds[0].center_of_mass, b.center_of_mass);
  EXPECT_EQ(builds[0].max_radius, 0.07);
  EXPECT_EQ(builds[0].state, "running");
  EXPECT_EQ(builds[0].expected, 1377);
  EXPECT_FALSE(builds[0].started_at.empty());
  EXPECT_TRUE(builds[0].finished_at.empty());
  const std::string started = builds[0].started_at;
  // Upsert: same key updates, keeps started_at.
  b.grid = "3x3x3";
  db.RecordBuild(b);
  builds = db.Builds();
  ASSERT_EQ(builds.size(), 1u);
  EXPECT_EQ(builds[0].grid, "3x3x3");
  EXPECT_EQ(builds[0].started_at, started);
  EXPECT_TRUE(db.SetBuildState("mug", "full", "barrett", "wrap", "kinematic", "complete"));
  EXPECT_FALSE(db.SetBuildState("mug", "full", "barrett", "wrap", "dynamic", "complete"));
  const auto found = db.FindBuild("mug", "full", "barrett", "wrap", "kinematic");
  ASSERT_TRUE(found);
  EXPECT_EQ(found->state, "complete");
  EXPECT_FALSE(found->finished_at.empty());
  b.mode = "quasi";
  EXPECT_THROW(db.RecordBuild(b), std::invalid_argument);
  b.mode = "dynamic";
  b.parameters_json = "{oops";
  EXPECT_THROW(db.RecordBuild(b), std::invalid_argument);

  db.RecordObject({"mug", "full", "builtin", "abc123", R"({"volume": 0.0003})"});
  db.RecordObject({"mug", "full", "builtin", "def456", ""});  // upsert
  db.RecordObject({"cup", "full", "/data/cup.stl", "0f", ""});
  db.RecordHand({"barrett", "builtin", "feed", 4, ""});
  const auto objects = db.Objects();
  ASSERT_EQ(objects.size(), 2u);
  EXPECT_EQ(objects[0].name, "cup");
  EXPECT_EQ(objects[1].content_hash, "def456");
  const auto hands = db.Hands();
  ASSERT_EQ(hands.size(), 1u);
  EXPECT_EQ(hands[0].dofs, 4);
}

TEST(ExperienceDb, UpdateRobustness) {
  ScratchDir dir;
  auto db = ExperienceDb::Open(dir / "x.db", OpenMode::kReadWrite);
  db.InsertBatch(MakeRecords(0, 10));
  const GraspKey k = MakeRecord(3).key;
  EXPECT_TRUE(db.UpdateRobustness(k, 0.75));
  EXPECT_EQ(db.FindGrasp(k)->robustness, 0.75);
  GraspKey missing = k;
  missing.object = "orange";
  EXPECT_FALSE(db.UpdateRobustness(missing, 0.5));
  EXPECT_THROW(db.UpdateRobustness(k, 1.01), std::invalid_argument);
  EXPECT_THROW(db.UpdateRobustness(k, std::numeric_limits<double>::quiet_NaN()),
               std::invalid_argument);
  EXPECT_EQ(
      db.UpdateRobustness({{MakeRecord(1).key, 0.0}, {MakeRecord(2).key, 1.0}, {missing, 0.1}}), 2);
  EXPECT_EQ(db.FindGrasp(MakeRecord(2).key)->robustness, 1.0);
}

void ExpectInvalid(const std::filesystem::path& path, OpenMode mode, const std::string& phrase) {
  try {
    ExperienceDb::Open(path, mode);
    ADD_FAILURE() << "opened " << path;
  } catch (const graspx::core::InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find(phrase), std::string::npos) << msg;
  }
}

TEST(ExperienceDb, RejectsForeignAndBrokenFiles) {
  ScratchDir dir;
  // Missing file, read-only.
  ExpectInvalid(dir / "missing.db", OpenMode::kReadOnly, "no such file");
  EXPECT_FALSE(std::filesystem::exists(dir / "missing.db"));
  // Missing directory, read-write.
  ExpectInvalid(dir / "nodir" / "x.db", OpenMode::kReadWrite, "cannot open");
  // Garbage text and garbage binary, in both modes; the file is left untouched.
  const std::string text = "this is not a database, just text\n";
  WriteFile(dir / "text.db", text);
  std::string binary(4096, '\0');
  for (size_t i = 0; i < binary.size(); ++i) binary[i] = static_cast<char>((i * 131 + 7) % 256);
  WriteFile(dir / "bin.db", binary);
  // A truncated SQLite header is garbage too.
  WriteFile(dir / "header.db", std::string("SQLite format 3\0", 16) + "xxxx");
  for (auto mode : {OpenMode::kReadOnly, OpenMode::kReadWrite}) {
    ExpectInvalid(dir / "text.db", mode, "not an SQLite database");
    ExpectInvalid(dir / "bin.db", mode, "not an SQLite database");
    ExpectInvalid(dir / "header.db", mode, "not a graspx experience database");
  }
  EXPECT_EQ(ReadFile(dir / "text.db"), text);
  EXPECT_EQ(ReadFile(dir / "bin.db"), binary);
  // A directory.
  ExpectInvalid(dir.path(), OpenMode::kReadWrite, "directory");
  // An SQLite database of another application.
  {
    RawDb other(dir / "other.db", /*create=*/true);
    other.Exec("CREATE TABLE grasps (a INTEGER); INSERT INTO grasps VALUES (1)");
  }
  ExpectInvalid(dir / "other.db", OpenMode::kReadOnly, "another application");
  ExpectInvalid(dir / "other.db", OpenMode::kReadWrite, "another application");
  {
    RawDb other(dir / "other.db");
    EXPECT_EQ(other.Scalar("SELECT count(*) FROM sqlite_schema"), 1);  // untouched
  }
  // A graspx database of another schema version.
  { ExperienceDb::Open(dir / "v9.db", OpenMode::kReadWrite).InsertBatch(MakeRecords(0, 3)); }
  {
    RawDb raw(dir / "v9.db");
    raw.Exec("PRAGMA user_version = 9");
  }
  ExpectInvalid(dir / "v9.db", OpenMode::kReadOnly, "schema version 9");
  ExpectInvalid(dir / "v9.db", OpenMode::kReadWrite, "schema version 9");
  // A database of schema 1 (text keys and JSON joints in every row) is
  // refused, not read or changed.
  {
    RawDb raw(dir / "v1.db", /*create=*/true);
    raw.Exec(
        "CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL); INSERT INTO meta VALUES "
        "('application', 'graspx'), ('schema_version', '1'); CREATE TABLE grasps (id INTEGER "
        "PRIMARY KEY, object TEXT, joints TEXT); INSERT INTO grasps VALUES (1, 'mug', '{}'); "
        "PRAGMA application_id = 1196577616; PRAGMA user_version = 1");
  }
  const std::string v1 = ReadFile(dir / "v1.db");
  ExpectInvalid(dir / "v1.db", OpenMode::kReadOnly,
                "schema version 1; this graspx reads version 3 (an older layout: rebuild it");
  ExpectInvalid(dir / "v1.db", OpenMode::kReadWrite, "schema version 1");
  EXPECT_EQ(ReadFile(dir / "v1.db"), v1);
  // Header right but meta table missing.
  { ExperienceDb::Open(dir / "nometa.db", OpenMode::kReadWrite); }
  {
    RawDb raw(dir / "nometa.db");
    raw.Exec("DROP TABLE meta");
  }
  ExpectInvalid(dir / "nometa.db", OpenMode::kReadOnly, "meta");
  // A write-protected database cannot be opened for writing (root ignores
  // permissions, so the check only runs for other users).
  { ExperienceDb::Open(dir / "ro.db", OpenMode::kReadWrite).InsertBatch(MakeRecords(0, 2)); }
  std::filesystem::permissions(
      dir / "ro.db", std::filesystem::perms::owner_read | std::filesystem::perms::group_read);
  if (geteuid() != 0) ExpectInvalid(dir / "ro.db", OpenMode::kReadWrite, "not writable");
  EXPECT_EQ(ExperienceDb::Open(dir / "ro.db", OpenMode::kReadOnly).CountGrasps(), 2);
  // An empty (zero-byte) file: not a graspx database when reading, a new one
  // when writing.
  WriteFile(dir / "empty.db", "");
  ExpectInvalid(dir / "empty.db", OpenMode::kReadOnly, "empty");
  EXPECT_NO_THROW(ExperienceDb::Open(dir / "empty.db", OpenMode::kReadWrite));
  EXPECT_NO_THROW(ExperienceDb::Open(dir / "empty.db", OpenMode::kReadOnly));
}

TEST(ExperienceDb, ReadOnlyRefusesWrites) {
  ScratchDir dir;
  { ExperienceDb::Open(dir / "x.db", OpenMode::kReadWrite).InsertBatch(MakeRecords(0, 4)); }
  auto db = ExperienceDb::Open(dir / "x.db", OpenMode::kReadOnly);
  EXPECT_TRUE(db.read_only());
  EXPECT_EQ(db.CountGrasps(), 4);
  EXPECT_THROW(db.InsertBatch(MakeRecords(4, 1)), std::invalid_argument);
  EXPECT_THROW(db.UpdateRobustness(MakeRecord(0).key, 0.5), std::invalid_argument);
  EXPECT_THROW(db.RecordHand({"barrett", "builtin", "x", 4, ""}), std::invalid_argument);
  EXPECT_EQ(db.CountGrasps(), 4);
}

TEST(ExperienceDb, MoveOnly) {
  static_assert(!std::is_copy_constructible_v<ExperienceDb>);
  static_assert(std::is_nothrow_move_constructible_v<ExperienceDb>);
  ScratchDir dir;
  auto a = ExperienceDb::Open(dir / "x.db", OpenMode::kReadWrite);
  a.InsertBatch(MakeRecords(0, 2));
  ExperienceDb b = std::move(a);
  EXPECT_EQ(b.CountGrasps(), 2);
  auto c = ExperienceDb::Open(dir / "y.db", OpenMode::kReadWrite);
  c = std::move(b);
  EXPECT_EQ(c.CountGrasps(), 2);
  EXPECT_EQ(c.path(), dir / "x.db");
}

// Content digest of a database's grasps and contacts, through raw SQL.
std::vector<std::vector<std::string>> Digest(const std::filesystem::path& path) {
  RawDb raw(path);
  auto rows = raw.Rows(
      "SELECT object, model, hand, grasp, mode, i_theta, i_phi, i_psi, i_retract, status, "
      "epsilon_l1, robustness, extra, (SELECT group_concat(link || ':' || px || ',' || nx, ';') "
      "FROM (SELECT * FROM contacts c WHERE c.grasp_id = g.id ORDER BY idx)) FROM grasps g ORDER "
      "BY object, model, hand, grasp, mode, i_theta, i_phi, i_psi, i_retract");
  return rows;
}

TEST(ExperienceDb, MergeAddsOnlyNewRowsAndFailsAtomically) {
  ScratchDir dir;
  const auto a_path = dir / "a.db", b_path = dir / "b.db", c_path = dir / "c.db";
  {
    auto a = ExperienceDb::Open(a_path, OpenMode::kReadWrite);
    a.InsertBatch(MakeRecords(0, 60));
    auto b = ExperienceDb::Open(b_path, OpenMode::kReadWrite);
    auto overlap = MakeRecords(40, 60);  // keys 40..99, 40..59 shared with a
    for (auto& r : overlap) r.status = "from_b";
    b.InsertBatch(overlap);
    BuildInfo info;
    info.object = "mug";
    info.model = "full";
    info.hand = "barrett";
    info.grasp = "wrap";
    info.mode = "kinematic";
    info.grid = "4x5x3";
    b.RecordBuild(info);
    b.RecordObject({"mug", "full", "builtin", "h1", ""});
    b.RecordHand({"barrett", "builtin", "h2", 4, ""});
    auto c = ExperienceDb::Open(c_path, OpenMode::kReadWrite);
    c.InsertBatch(MakeRecords(0, 10, "orange"));
  }
  auto a = ExperienceDb::Open(a_path, OpenMode::kReadWrite);
  EXPECT_EQ(a.MergeFrom(b_path), 40);
  EXPECT_EQ(a.CountGrasps(), 100);
  EXPECT_EQ(a.MergeFrom(b_path), 0);  // twice: nothing new
  EXPECT_EQ(a.CountGrasps(), 100);
  // Rows already in a keep a's content; merged ones carry b's, contacts included.
  EXPECT_NE(a.FindGrasp(MakeRecord(45).key)->status, "from_b");
  const auto merged = a.FindGrasp(MakeRecord(70).key);
  ASSERT_TRUE(merged);
  EXPECT_EQ(merged->status, "from_b");
  auto expected70 = MakeRecord(70);
  expected70.status = "from_b";
  ExpectSameRecord(expected70, *merged);
  EXPECT_EQ(a.Builds().size(), 1u);
  EXPECT_EQ(a.Objects().size(), 1u);
  EXPECT_EQ(a.Hands().size(), 1u);
  {
    RawDb raw(a_path);
    EXPECT_EQ(raw.Scalar("SELECT count(*) FROM grasps g WHERE n_contacts != (SELECT count(*) "
                         "FROM contacts c WHERE c.grasp_id = g.id)"),
              0);
    EXPECT_EQ(raw.Scalar("SELECT count(*) FROM (SELECT DISTINCT object, model, hand, grasp, mode, "
                         "i_theta, i_phi, i_psi, i_retract FROM grasps)"),
              100);
  }
  // A failed merge (second input is garbage) leaves a untouched, even though
  // the first input is valid.
  WriteFile(dir / "garbage.db", "garbage garbage garbage");
  const auto before = Digest(a_path);
  EXPECT_INPUT_ERROR(a.MergeFrom(std::vector<std::filesystem::path>{c_path, dir / "garbage.db"}),
                     "garbage.db", "not a graspx experience database");
  EXPECT_INPUT_ERROR(a.MergeFrom(dir / "nonexistent.db"), "nonexistent.db", "no such file");
  EXPECT_INPUT_ERROR(a.MergeFrom(a_path), "is the output database itself");
  EXPECT_EQ(Digest(a_path), before);
  // Several inputs in one call.
  const auto added = a.MergeFrom(std::vector<std::filesystem::path>{c_path, b_path});
  EXPECT_EQ(added, (std::vector<int>{10, 0}));
  EXPECT_EQ(a.CountGrasps(), 110);
  EXPECT_EQ(a.IntegrityCheck(), "ok");
}

// --- kill -9 during inserts, then resume --------------------------------------
constexpr int kKillTotal = 6000;
constexpr int kKillBatch = 100;

// The child's build loop: resume from ExistingKeys, insert the missing records
// in batches of kKillBatch, in index order.
[[noreturn]] void ChildBuild(const std::filesystem::path& path) {
  int code = 0;
  try {
    auto db = ExperienceDb::Open(path, OpenMode::kReadWrite);
    const auto existing = db.ExistingKeys("mug", "full", "barrett", "wrap", "kinematic");
    std::vector<GraspRecord> batch;
    for (int i = 0; i < kKillTotal; ++i) {
      const GraspKey k = test::KeyOf(i);
      if (existing.count({k.i_theta, k.i_phi, k.i_psi, k.i_retract})) continue;
      batch.push_back(MakeRecord(i));
      if (static_cast<int>(batch.size()) == kKillBatch) {
        db.InsertBatch(batch);
        batch.clear();
      }
    }
    db.InsertBatch(batch);
  } catch (...) {
    code = 3;
  }
  _exit(code);
}

TEST(ExperienceDb, SurvivesKill9DuringInsertsAndResumes) {
  ScratchDir dir;
  const auto path = dir / "killed.db";
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> delay_us(2000, 40000);
  int interrupted = 0;
  long long last_count = 0;
  for (int round = 0; round < 12; ++round) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) ChildBuild(path);
    std::this_thread::sleep_for(std::chrono::microseconds(delay_us(rng)));
    kill(pid, SIGKILL);
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    if (WIFSIGNALED(status)) {
      ++interrupted;
    } else {
      ASSERT_TRUE(WIFEXITED(status));
      ASSERT_EQ(WEXITSTATUS(status), 0);
    }
    if (!std::filesystem::exists(path)) continue;  // killed before creating it
    // After each kill: a healthy database holding whole batches only, never
    // fewer rows than before.
    try {
      auto db = ExperienceDb::Open(path, OpenMode::kReadWrite);
      ASSERT_EQ(db.IntegrityCheck(), "ok") << "round " << round;
      const long long n = db.CountGrasps();
      EXPECT_GE(n, last_count);
      EXPECT_TRUE(n % kKillBatch == 0 || n == kKillTotal) << n;
      last_count = n;
    } catch (const graspx::core::InputError& e) {
      // Killed while the schema was being created: the file is empty.
      RawDb raw(path);
      EXPECT_EQ(raw.Scalar("SELECT count(*) FROM sqlite_schema"), 0) << e.what();
    }
  }
  EXPECT_GT(interrupted, 0);
  std::cout << "kill -9 rounds: " << interrupted << " of 12 interrupted; rows before resume "
            << last_count << " of " << kKillTotal << "\n";
  // Resume to completion in a child that is not killed.
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) ChildBuild(path);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);

  auto db = ExperienceDb::Open(path, OpenMode::kReadOnly);
  EXPECT_EQ(db.IntegrityCheck(), "ok");
  EXPECT_EQ(db.CountGrasps(), kKillTotal);
  RawDb raw(path);
  EXPECT_EQ(raw.Scalar("SELECT count(*) FROM (SELECT DISTINCT object, model, hand, grasp, mode, "
                       "i_theta, i_phi, i_psi, i_retract FROM grasps)"),
            kKillTotal);
  EXPECT_EQ(raw.Scalar("SELECT count(*) FROM grasps g WHERE n_contacts != (SELECT count(*) FROM "
                       "contacts c WHERE c.grasp_id = g.id)"),
            0);
  long long contacts = 0;
  for (int i = 0; i < kKillTotal; ++i) contacts += MakeRecord(i).contacts.size();
  EXPECT_EQ(raw.Scalar("SELECT count(*) FROM contacts"), contacts);
  // Every row is the record of its key.
  GraspFilter all;
  all.order_by = "key";
  all.with_contacts = true;
  std::map<GraspKey, int> index;
  for (int i = 0; i < kKillTotal; ++i) index[test::KeyOf(i)] = i;
  int checked = 0;
  db.ForEachGrasp(all, [&](const GraspRecord& r) {
    ASSERT_TRUE(index.count(r.key));
    if (checked++ % 97 == 0) ExpectSameRecord(MakeRecord(index[r.key]), r);
  });
  EXPECT_EQ(checked, kKillTotal);
}

// Several processes (e.g. MPI ranks) creating and filling the same new file at
// once: no "database is locked" failure, no duplicate, nothing lost.
TEST(ExperienceDb, ConcurrentWriterProcesses) {
  ScratchDir dir;
  const auto path = dir / "shared.db";
  constexpr int kWriters = 4;
  constexpr int kPerWriter = 1200;
  std::vector<pid_t> pids;
  for (int w = 0; w < kWriters; ++w) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      int code = 0;
      try {
        auto db = ExperienceDb::Open(path, OpenMode::kReadWrite);
        // Writer w covers [w * 600, w * 600 + 1200): half overlaps its neighbour.
        for (int b = 0; b < kPerWriter; b += 50) db.InsertBatch(MakeRecords(w * 600 + b, 50));
      } catch (...) {
        code = 3;
      }
      _exit(code);
    }
    pids.push_back(pid);
  }
  for (pid_t pid : pids) {
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0);
  }
  auto db = ExperienceDb::Open(path, OpenMode::kReadOnly);
  EXPECT_EQ(db.IntegrityCheck(), "ok");
  const int expected = (kWriters - 1) * 600 + kPerWriter;
  EXPECT_EQ(db.CountGrasps(), expected);
  RawDb raw(path);
  EXPECT_EQ(raw.Scalar("SELECT count(*) FROM grasps g WHERE n_contacts != (SELECT count(*) FROM "
                       "contacts c WHERE c.grasp_id = g.id)"),
            0);
  for (int i : {0, 599, 600, 1799, expected - 1}) {
    const auto r = db.FindGrasp(MakeRecord(i).key);
    ASSERT_TRUE(r) << i;
    ExpectSameRecord(MakeRecord(i), *r);
  }
}

}  // namespace
}  // namespace graspx::database
