#pragma once
// Helpers of the database tests: deterministic synthetic grasp records and
// raw SQL access through the sqlite3 C API (independent of ExperienceDb).
#include <sqlite3.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "graspx/database/records.h"

namespace graspx::database::test {

/// Grid 4 x 5 x 3 x 2 = 120 keys; record `i` of a build is a pure function of i.
inline GraspKey KeyOf(int i, const std::string& object = "mug", const std::string& hand = "barrett",
                      const std::string& grasp = "wrap", const std::string& mode = "kinematic") {
  GraspKey k;
  k.object = object;
  k.model = "full";
  k.hand = hand;
  k.grasp = grasp;
  k.mode = mode;
  k.i_theta = i % 4;
  k.i_phi = (i / 4) % 5;
  k.i_psi = (i / 20) % 3;
  k.i_retract = (i / 60) % 2 + 2 * (i / 120);  // unique for any i >= 0
  return k;
}

inline GraspRecord MakeRecord(int i, const std::string& object = "mug",
                              const std::string& hand = "barrett",
                              const std::string& grasp = "wrap",
                              const std::string& mode = "kinematic") {
  GraspRecord r;
  r.key = KeyOf(i, object, hand, grasp, mode);
  r.theta = 0.1 * r.key.i_theta;
  r.phi = 0.2 * r.key.i_phi - 1.0;
  r.psi = 0.3 * r.key.i_psi;
  r.retract = 0.01 * r.key.i_retract;
  r.force_closure = (i % 3) != 0;
  r.status = r.force_closure ? "force_closure" : (i % 2 ? "no_force_closure" : "no_contact");
  // Ties on purpose: epsilon takes 7 distinct values.
  r.epsilon_l1 = r.force_closure ? 0.01 * ((i * 7) % 7 + (i % 7)) : 0.0;
  r.volume_l1 = r.force_closure ? 1e-6 * ((i * 13) % 11) : 0.0;
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, 0.5 * i, -0.3).normalized();
  r.X_OH = Eigen::Isometry3d::Identity();
  r.X_OH.linear() = Eigen::AngleAxisd(0.05 * i + 0.1, axis).toRotationMatrix();
  r.X_OH.translation() = Eigen::Vector3d(0.1 + 0.001 * i, -0.2, 0.3);
  r.X_OH_pregrasp = r.X_OH;
  r.X_OH_pregrasp.translation() += r.X_OH.linear() * Eigen::Vector3d(0, 0, -0.1);
  r.joints = {{"f1", 0.01 * i}, {"f2", 0.5}, {"f3", -0.25}, {"spread", 0.1}};
  const int n_contacts = r.force_closure ? 2 + i % 3 : 0;
  for (int c = 0; c < n_contacts; ++c) {
    ContactRecord ct;
    ct.link = "finger" + std::to_string(c) + "_tip";
    ct.p_OC = Eigen::Vector3d(0.01 * c, 0.02 * i, -0.03);
    ct.n_OC = Eigen::Vector3d(std::cos(c + i), std::sin(c + i), 0.0);
    ct.mu = 0.5 + 0.1 * c;
    r.contacts.push_back(ct);
  }
  r.sim_seconds = 0.001 * (i % 10);
  if (i % 4 == 0) r.robustness = 0.125 * (i % 9);
  if (i % 5 == 0) r.extra_json = R"({"final_grasp_force": 12.5, "note": "a,\"b\""})";
  return r;
}

inline std::vector<GraspRecord> MakeRecords(int first, int count, const std::string& object = "mug",
                                            const std::string& hand = "barrett",
                                            const std::string& grasp = "wrap",
                                            const std::string& mode = "kinematic") {
  std::vector<GraspRecord> out;
  for (int i = first; i < first + count; ++i)
    out.push_back(MakeRecord(i, object, hand, grasp, mode));
  return out;
}

/// A raw sqlite3 connection (read-write, no create) for checks.
class RawDb {
 public:
  explicit RawDb(const std::filesystem::path& path, bool create = false) {
    const int flags = SQLITE_OPEN_READWRITE | (create ? SQLITE_OPEN_CREATE : 0);
    if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
      throw std::runtime_error("cannot open " + path.string());
    }
  }
  ~RawDb() { sqlite3_close(db_); }
  RawDb(const RawDb&) = delete;
  RawDb& operator=(const RawDb&) = delete;
  sqlite3* get() { return db_; }

  void Exec(const std::string& sql) {
    char* err = nullptr;
    if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
      std::string msg = err ? err : "?";
      sqlite3_free(err);
      throw std::runtime_error(sql + ": " + msg);
    }
  }
  /// All rows of a query, each column as text ("NULL" for NULL).
  std::vector<std::vector<std::string>> Rows(const std::string& sql) {
    sqlite3_stmt* stmt = nullptr;
    if (sqlite3_prepare_v2(db_, sql.c_str(), -1, &stmt, nullptr) != SQLITE_OK) {
      throw std::runtime_error(sql + ": " + sqlite3_errmsg(db_));
    }
    std::vector<std::vector<std::string>> rows;
    while (sqlite3_step(stmt) == SQLITE_ROW) {
      std::vector<std::string> row;
      for (int c = 0; c < sqlite3_column_count(stmt); ++c) {
        const auto* t = reinterpret_cast<const char*>(sqlite3_column_text(stmt, c));
        row.push_back(t ? t : "NULL");
      }
      rows.push_back(row);
    }
    sqlite3_finalize(stmt);
    return rows;
  }
  long long Scalar(const std::string& sql) {
    const auto rows = Rows(sql);
    if (rows.empty() || rows[0].empty()) throw std::runtime_error(sql + ": no row");
    return std::stoll(rows[0][0]);
  }

 private:
  sqlite3* db_ = nullptr;
};

}  // namespace graspx::database::test
