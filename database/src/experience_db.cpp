// The SQLite grasp-experience database (schema documented in docs/database.md).
#include "graspx/database/experience_db.h"

#include <sqlite3.h>

#include <chrono>
#include <thread>

#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <unordered_map>
#include <unordered_set>

#include <nlohmann/json.hpp>

#include "graspx/core/input_error.h"
#include "sqlite_util.h"

namespace graspx::database {

using internal::Stmt;
using internal::ThrowSqlite;

namespace {

constexpr const char* kNow = "strftime('%Y-%m-%dT%H:%M:%SZ','now')";

// The schema, version kSchemaVersion. Keep docs/database.md in sync.
constexpr const char* kSchemaSql = R"sql(
CREATE TABLE meta (
  key   TEXT PRIMARY KEY,
  value TEXT NOT NULL
);
CREATE TABLE objects (
  name         TEXT NOT NULL,
  model        TEXT NOT NULL,
  source       TEXT,
  content_hash TEXT,
  description  TEXT,
  PRIMARY KEY (name, model)
);
CREATE TABLE hands (
  name         TEXT PRIMARY KEY,
  source       TEXT,
  content_hash TEXT,
  dofs         INTEGER,
  description  TEXT
);
CREATE TABLE builds (
  id             INTEGER PRIMARY KEY,
  object         TEXT NOT NULL,
  model          TEXT NOT NULL,
  hand           TEXT NOT NULL,
  grasp          TEXT NOT NULL,
  mode           TEXT NOT NULL,
  grid           TEXT,
  cone_edges     INTEGER,
  materials      TEXT,
  parameters     TEXT,
  graspx_version TEXT,
  max_radius     REAL,
  com_x          REAL,
  com_y          REAL,
  com_z          REAL,
  started_at     TEXT,
  finished_at    TEXT,
  state          TEXT NOT NULL DEFAULT 'running',
  expected       INTEGER NOT NULL DEFAULT 0,
  UNIQUE (object, model, hand, grasp, mode)
);
CREATE TABLE grasps (
  id            INTEGER PRIMARY KEY,
  object        TEXT NOT NULL,
  model         TEXT NOT NULL,
  hand          TEXT NOT NULL,
  grasp         TEXT NOT NULL,
  mode          TEXT NOT NULL CHECK (mode IN ('kinematic', 'dynamic')),
  i_theta       INTEGER NOT NULL,
  i_phi         INTEGER NOT NULL,
  i_psi         INTEGER NOT NULL,
  i_retract     INTEGER NOT NULL,
  theta         REAL NOT NULL,
  phi           REAL NOT NULL,
  psi           REAL NOT NULL,
  retract       REAL NOT NULL,
  status        TEXT NOT NULL,
  force_closure INTEGER NOT NULL CHECK (force_closure IN (0, 1)),
  epsilon_l1    REAL,
  volume_l1     REAL,
  px REAL, py REAL, pz REAL, qw REAL, qx REAL, qy REAL, qz REAL,
  pre_px REAL, pre_py REAL, pre_pz REAL, pre_qw REAL, pre_qx REAL, pre_qy REAL, pre_qz REAL,
  joints        TEXT NOT NULL DEFAULT '{}',
  n_contacts    INTEGER NOT NULL DEFAULT 0,
  sim_seconds   REAL,
  robustness    REAL,
  extra         TEXT,
  build_id      INTEGER REFERENCES builds (id),
  created_at    TEXT,
  UNIQUE (object, model, hand, grasp, mode, i_theta, i_phi, i_psi, i_retract)
);
CREATE TABLE contacts (
  grasp_id INTEGER NOT NULL REFERENCES grasps (id) ON DELETE CASCADE,
  idx      INTEGER NOT NULL,
  link     TEXT NOT NULL,
  px REAL NOT NULL, py REAL NOT NULL, pz REAL NOT NULL,
  nx REAL NOT NULL, ny REAL NOT NULL, nz REAL NOT NULL,
  mu REAL NOT NULL,
  PRIMARY KEY (grasp_id, idx)
) WITHOUT ROWID;
-- Best-first retrieval per (object, hand, grasp, mode), fully ordered by the
-- index (ties broken by the rest of the key).
CREATE INDEX grasps_by_epsilon ON grasps
  (object, hand, grasp, mode, epsilon_l1 DESC, model, i_theta, i_phi, i_psi, i_retract);
CREATE INDEX grasps_by_volume ON grasps
  (object, hand, grasp, mode, volume_l1 DESC, model, i_theta, i_phi, i_psi, i_retract);
CREATE INDEX grasps_by_robustness ON grasps
  (object, hand, grasp, mode, robustness DESC, model, i_theta, i_phi, i_psi, i_retract);
)sql";

constexpr const char* kKeyOrder =
    "object, model, hand, grasp, mode, i_theta, i_phi, i_psi, i_retract";

constexpr const char* kGraspColumns =
    "id, object, model, hand, grasp, mode, i_theta, i_phi, i_psi, i_retract, theta, phi, psi, "
    "retract, status, force_closure, epsilon_l1, volume_l1, px, py, pz, qw, qx, qy, qz, pre_px, "
    "pre_py, pre_pz, pre_qw, pre_qx, pre_qy, pre_qz, joints, n_contacts, sim_seconds, robustness, "
    "extra";

constexpr const char* kBuildColumns =
    "object, model, hand, grasp, mode, grid, cone_edges, materials, parameters, graspx_version, "
    "max_radius, com_x, com_y, com_z, started_at, finished_at, state, expected";

std::string Quoted(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

void CheckJsonText(const std::string& text, const std::string& field) {
  if (text.empty()) return;
  if (!nlohmann::json::accept(text)) {
    throw std::invalid_argument(field + ": not valid JSON text: '" + text.substr(0, 80) + "'");
  }
}

void CheckMode(const std::string& mode, const std::string& where) {
  if (mode != "kinematic" && mode != "dynamic") {
    throw std::invalid_argument(where + ": mode must be 'kinematic' or 'dynamic', got '" + mode +
                                "'");
  }
}

std::string KeyText(const GraspKey& k) {
  std::ostringstream s;
  s << k.object << "/" << k.model << "/" << k.hand << "/" << k.grasp << "/" << k.mode << "["
    << k.i_theta << "," << k.i_phi << "," << k.i_psi << "," << k.i_retract << "]";
  return s.str();
}

void ValidateRecord(const GraspRecord& r) {
  const GraspKey& k = r.key;
  const std::string where = "grasp record " + KeyText(k);
  if (k.object.empty() || k.model.empty() || k.hand.empty() || k.grasp.empty()) {
    throw std::invalid_argument(where + ": object, model, hand and grasp must not be empty");
  }
  CheckMode(k.mode, where);
  if (k.i_theta < 0 || k.i_phi < 0 || k.i_psi < 0 || k.i_retract < 0) {
    throw std::invalid_argument(where + ": grid indices must be >= 0");
  }
  if (r.status.empty()) throw std::invalid_argument(where + ": empty status");
  for (double v : {r.theta, r.phi, r.psi, r.retract}) {
    if (!std::isfinite(v)) {
      throw std::invalid_argument(where + ": approach parameters must be finite");
    }
  }
  if (!r.X_OH.matrix().allFinite() || !r.X_OH_pregrasp.matrix().allFinite()) {
    throw std::invalid_argument(where + ": hand poses must be finite");
  }
  for (const Eigen::Isometry3d* X : {&r.X_OH, &r.X_OH_pregrasp}) {
    const Eigen::Matrix3d R = X->linear();
    if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 || R.determinant() < 0) {
      throw std::invalid_argument(where + ": hand pose rotation is not a rotation matrix");
    }
  }
  if (r.robustness && !(*r.robustness >= 0.0 && *r.robustness <= 1.0)) {
    throw std::invalid_argument(where + ": robustness must be in [0, 1]");
  }
  std::unordered_set<std::string> names;
  for (const auto& [name, value] : r.joints) {
    if (!names.insert(name).second) {
      throw std::invalid_argument(where + ": duplicate joint name '" + name + "'");
    }
  }
  for (const auto& c : r.contacts) {
    if (!c.p_OC.allFinite() || !c.n_OC.allFinite() || !std::isfinite(c.mu)) {
      throw std::invalid_argument(where + ": contact on link '" + c.link + "' is not finite");
    }
  }
  CheckJsonText(r.extra_json, where + ": extra_json");
}

std::string JointsJson(const GraspRecord& r) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& [name, value] : r.joints) j[name] = value;
  return j.dump();
}

std::vector<std::pair<std::string, double>> ParseJoints(const std::string& text) {
  std::vector<std::pair<std::string, double>> joints;
  if (text.empty()) return joints;
  const auto j = nlohmann::ordered_json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) throw std::runtime_error("stored joints are not a JSON object: " + text);
  for (const auto& [name, value] : j.items()) {
    joints.emplace_back(
        name, value.is_number() ? value.get<double>() : std::numeric_limits<double>::quiet_NaN());
  }
  return joints;
}

/// The grasp key stored in columns col .. col + 8 (object, model, hand, grasp,
/// mode, i_theta, i_phi, i_psi, i_retract).
GraspKey KeyFromColumns(const Stmt& s, int col) {
  GraspKey k;
  k.object = s.Text(col);
  k.model = s.Text(col + 1);
  k.hand = s.Text(col + 2);
  k.grasp = s.Text(col + 3);
  k.mode = s.Text(col + 4);
  k.i_theta = s.Int(col + 5);
  k.i_phi = s.Int(col + 6);
  k.i_psi = s.Int(col + 7);
  k.i_retract = s.Int(col + 8);
  return k;
}

Eigen::Isometry3d PoseFromColumns(const Stmt& s, int col) {
  Eigen::Quaterniond q(s.Double(col + 3), s.Double(col + 4), s.Double(col + 5), s.Double(col + 6));
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const double n = q.norm();
  if (std::isfinite(n) && n > 0) X.linear() = q.normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(s.Double(col), s.Double(col + 1), s.Double(col + 2));
  return X;
}

// Binds pose X at parameters first..first+6 (x, y, z, qw, qx, qy, qz).
void BindPose(Stmt& s, int first, const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::Matrix3d(X.linear())).normalized();
  const Eigen::Vector3d p = X.translation();
  s.Bind(first, p.x()).Bind(first + 1, p.y()).Bind(first + 2, p.z());
  s.Bind(first + 3, q.w()).Bind(first + 4, q.x()).Bind(first + 5, q.y()).Bind(first + 6, q.z());
}

BuildInfo ReadBuild(const Stmt& s) {
  BuildInfo b;
  b.object = s.Text(0);
  b.model = s.Text(1);
  b.hand = s.Text(2);
  b.grasp = s.Text(3);
  b.mode = s.Text(4);
  b.grid = s.Text(5);
  b.cone_edges = s.Int(6);
  b.materials_json = s.Text(7);
  b.parameters_json = s.Text(8);
  b.graspx_version = s.Text(9);
  b.max_radius = s.IsNull(10) ? 0.0 : s.Double(10);
  b.center_of_mass =
      Eigen::Vector3d(s.IsNull(11) ? 0.0 : s.Double(11), s.IsNull(12) ? 0.0 : s.Double(12),
                      s.IsNull(13) ? 0.0 : s.Double(13));
  b.started_at = s.Text(14);
  b.finished_at = s.Text(15);
  b.state = s.Text(16);
  b.expected = s.Int64(17);
  return b;
}

}  // namespace

// ---------------------------------------------------------------------------
struct ExperienceDb::Impl {
  sqlite3* db = nullptr;
  std::filesystem::path path;
  bool read_only = false;
  std::unordered_map<std::string, sqlite3_stmt*> cache;
  int transaction_depth = 0;

  ~Impl() {
    for (auto& [sql, stmt] : cache) sqlite3_finalize(stmt);
    if (db && !read_only) {
      // Leave the database in rollback-journal mode at rest, so that a reader
      // (opened read-only) creates no -wal and -shm files beside it. This
      // checkpoints and needs the only connection: while another one is open
      // it fails at once (no busy wait) and the database stays in WAL mode
      // for the last writer to convert.
      sqlite3_busy_timeout(db, 0);
      sqlite3_exec(db, "PRAGMA journal_mode = DELETE", nullptr, nullptr, nullptr);
    }
    if (db) sqlite3_close_v2(db);
  }

  /// A cached prepared statement.
  Stmt Prepare(const std::string& sql) {
    auto it = cache.find(sql);
    if (it == cache.end()) {
      sqlite3_stmt* stmt = nullptr;
      if (sqlite3_prepare_v3(db, sql.c_str(), -1, SQLITE_PREPARE_PERSISTENT, &stmt, nullptr) !=
          SQLITE_OK) {
        ThrowSqlite(db, "SQLite prepare failed (" + sql + ")");
      }
      it = cache.emplace(sql, stmt).first;
    }
    return Stmt(db, it->second);
  }

  /// An uncached statement (for iterations that may outlive a cached one).
  Stmt PrepareOwned(const std::string& sql) {
    sqlite3_stmt* stmt = nullptr;
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt, nullptr) != SQLITE_OK) {
      ThrowSqlite(db, "SQLite prepare failed (" + sql + ")");
    }
    return Stmt(db, stmt, /*owned=*/true);
  }

  void Exec(const std::string& sql) {
    char* err = nullptr;
    if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err) != SQLITE_OK) {
      std::string msg = err ? err : sqlite3_errmsg(db);
      sqlite3_free(err);
      throw std::runtime_error("SQLite failed on " + Quoted(path) + " (" + sql.substr(0, 60) +
                               "): " + msg);
    }
  }

  void RequireWritable(const char* what) const {
    if (read_only) {
      throw std::invalid_argument(std::string(what) + ": experience database " + Quoted(path) +
                                  " is opened read-only");
    }
  }

  /// Inserts one validated record (inside an open transaction); true if new.
  bool InsertOne(const GraspRecord& r) {
    static const std::string sql =
        std::string(
            "INSERT INTO grasps (object, model, hand, grasp, mode, i_theta, "
            "i_phi, i_psi, i_retract, theta, phi, psi, retract, status, "
            "force_closure, epsilon_l1, volume_l1, px, py, pz, qw, qx, qy, "
            "qz, pre_px, pre_py, pre_pz, pre_qw, pre_qx, pre_qy, pre_qz, "
            "joints, n_contacts, sim_seconds, robustness, extra, build_id, "
            "created_at) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, "
            "?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19, ?20, ?21, ?22, "
            "?23, ?24, ?25, ?26, ?27, ?28, ?29, ?30, ?31, ?32, ?33, ?34, "
            "?35, ?36, (SELECT id FROM builds WHERE object = ?1 AND model = "
            "?2 AND hand = ?3 AND grasp = ?4 AND mode = ?5), ") +
        kNow + ") ON CONFLICT (" + kKeyOrder + ") DO NOTHING";
    bool is_new = false;
    {
      Stmt s = Prepare(sql);
      const GraspKey& k = r.key;
      s.Bind(1, k.object).Bind(2, k.model).Bind(3, k.hand).Bind(4, k.grasp).Bind(5, k.mode);
      s.Bind(6, k.i_theta).Bind(7, k.i_phi).Bind(8, k.i_psi).Bind(9, k.i_retract);
      s.Bind(10, r.theta).Bind(11, r.phi).Bind(12, r.psi).Bind(13, r.retract);
      s.Bind(14, r.status).Bind(15, r.force_closure ? 1 : 0);
      s.Bind(16, r.epsilon_l1).Bind(17, r.volume_l1);
      BindPose(s, 18, r.X_OH);
      BindPose(s, 25, r.X_OH_pregrasp);
      s.Bind(32, JointsJson(r)).Bind(33, static_cast<int>(r.contacts.size()));
      s.Bind(34, r.sim_seconds).Bind(35, r.robustness).BindTextOrNull(36, r.extra_json);
      s.Run();
      is_new = sqlite3_changes(db) == 1;
    }
    if (is_new) {
      const long long id = sqlite3_last_insert_rowid(db);
      Stmt c = Prepare(
          "INSERT INTO contacts (grasp_id, idx, link, px, py, pz, nx, ny, nz, mu) "
          "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10)");
      for (size_t i = 0; i < r.contacts.size(); ++i) {
        const ContactRecord& ct = r.contacts[i];
        c.Reset();
        c.Bind(1, id).Bind(2, static_cast<int>(i)).Bind(3, ct.link);
        c.Bind(4, ct.p_OC.x()).Bind(5, ct.p_OC.y()).Bind(6, ct.p_OC.z());
        c.Bind(7, ct.n_OC.x()).Bind(8, ct.n_OC.y()).Bind(9, ct.n_OC.z()).Bind(10, ct.mu);
        c.Run();
      }
    }
    return is_new;
  }

  std::vector<ContactRecord> LoadContacts(long long grasp_id) {
    std::vector<ContactRecord> out;
    Stmt s = Prepare(
        "SELECT link, px, py, pz, nx, ny, nz, mu FROM contacts WHERE grasp_id = ?1 ORDER BY idx");
    s.Bind(1, grasp_id);
    while (s.Step()) {
      ContactRecord c;
      c.link = s.Text(0);
      c.p_OC = Eigen::Vector3d(s.Double(1), s.Double(2), s.Double(3));
      c.n_OC = Eigen::Vector3d(s.Double(4), s.Double(5), s.Double(6));
      c.mu = s.Double(7);
      out.push_back(std::move(c));
    }
    return out;
  }

  /// Reads the grasp row at the current step of `s` (columns kGraspColumns).
  static GraspRecord ReadGrasp(const Stmt& s, long long* id) {
    GraspRecord r;
    *id = s.Int64(0);
    r.key = KeyFromColumns(s, 1);
    r.theta = s.Double(10);
    r.phi = s.Double(11);
    r.psi = s.Double(12);
    r.retract = s.Double(13);
    r.status = s.Text(14);
    r.force_closure = s.Int(15) != 0;
    r.epsilon_l1 = s.Double(16);
    r.volume_l1 = s.Double(17);
    r.X_OH = PoseFromColumns(s, 18);
    r.X_OH_pregrasp = PoseFromColumns(s, 25);
    r.joints = ParseJoints(s.Text(32));
    // column 33: n_contacts (the contacts themselves are loaded on demand)
    r.sim_seconds = s.IsNull(34) ? 0.0 : s.Double(34);
    r.robustness = s.OptDouble(35);
    r.extra_json = s.Text(36);
    return r;
  }

  /// SELECT over grasps for a filter; `params` receives the bound texts.
  static std::string FilterSql(const GraspFilter& f, std::vector<std::string>* params,
                               bool with_order) {
    std::string where = " WHERE 1";
    auto add = [&](const char* col, const std::optional<std::string>& v) {
      if (!v) return;
      params->push_back(*v);
      where += std::string(" AND ") + col + " = ?" + std::to_string(params->size());
    };
    add("object", f.object);
    add("model", f.model);
    add("hand", f.hand);
    add("grasp", f.grasp);
    add("mode", f.mode);
    add("status", f.status);
    if (f.force_closure_only) where += " AND force_closure = 1";
    std::string order;
    if (with_order) {
      if (f.order_by == "epsilon_l1" || f.order_by == "volume_l1" || f.order_by == "robustness") {
        // SQLite sorts NULL before any value, so DESC puts NULL last (and
        // "NULLS LAST" would keep the planner from using the index order).
        order = " ORDER BY " + f.order_by + " DESC, " + kKeyOrder;
      } else if (f.order_by == "key" || f.order_by.empty()) {
        order = std::string(" ORDER BY ") + kKeyOrder;
      } else {
        throw std::invalid_argument("grasp filter: unknown order_by '" + f.order_by +
                                    "' (expected epsilon_l1, volume_l1, robustness or key)");
      }
    }
    if (f.limit >= 0) order += " LIMIT " + std::to_string(f.limit);
    return where + order;
  }
};

// ---------------------------------------------------------------------------
namespace {

/// Commits on Commit(), rolls back otherwise.
class Transaction {
 public:
  explicit Transaction(ExperienceDb::Impl& impl) : impl_(impl) { impl_.Exec("BEGIN IMMEDIATE"); }
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void Commit() {
    impl_.Exec("COMMIT");
    done_ = true;
  }
  ~Transaction() {
    if (!done_) sqlite3_exec(impl_.db, "ROLLBACK", nullptr, nullptr, nullptr);
  }

 private:
  ExperienceDb::Impl& impl_;
  bool done_ = false;
};

struct HeaderInfo {
  long long application_id = 0;
  long long user_version = 0;
  long long tables = 0;
};

HeaderInfo ReadHeader(ExperienceDb::Impl& impl) {
  HeaderInfo h;
  auto scalar = [&](const char* sql) -> long long {
    sqlite3_stmt* stmt = nullptr;
    int rc = sqlite3_prepare_v2(impl.db, sql, -1, &stmt, nullptr);
    long long value = 0;
    if (rc == SQLITE_OK) {
      rc = sqlite3_step(stmt);
      if (rc == SQLITE_ROW) {
        value = sqlite3_column_int64(stmt, 0);
        rc = SQLITE_OK;
      }
    }
    const std::string msg = sqlite3_errmsg(impl.db);
    const int code = sqlite3_errcode(impl.db) & 0xff;
    sqlite3_finalize(stmt);
    if (rc != SQLITE_OK && rc != SQLITE_DONE) {
      if (code == SQLITE_NOTADB || code == SQLITE_CORRUPT) {
        throw core::InputError(Quoted(impl.path) +
                               " is not a graspx experience database: not an SQLite "
                               "database (" +
                               msg + ")");
      }
      if (sqlite3_extended_errcode(impl.db) == SQLITE_READONLY_ROLLBACK) {
        throw core::InputError("experience database " + Quoted(impl.path) +
                               " has the journal of an interrupted write (" + impl.path.string() +
                               "-journal) and cannot be recovered without write access");
      }
      throw core::InputError("cannot read experience database " + Quoted(impl.path) + ": " + msg);
    }
    return value;
  };
  // One read transaction, so that the three values come from one snapshot
  // even while another process is creating the schema.
  const bool own_tx = sqlite3_get_autocommit(impl.db) != 0;
  if (own_tx) sqlite3_exec(impl.db, "BEGIN", nullptr, nullptr, nullptr);
  try {
    h.application_id = scalar("PRAGMA application_id");
    h.user_version = scalar("PRAGMA user_version");
    h.tables = scalar("SELECT count(*) FROM sqlite_schema");
  } catch (...) {
    if (own_tx) sqlite3_exec(impl.db, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  if (own_tx) sqlite3_exec(impl.db, "COMMIT", nullptr, nullptr, nullptr);
  return h;
}

/// A writer killed while it switched journal modes (WAL at work, rollback at
/// rest) leaves a hot rollback journal that a read-only connection cannot
/// roll back (SQLITE_READONLY_ROLLBACK). Roll it back first, as any writer
/// would, with a read-write connection that only reads; without write access
/// the read-only open then reports it.
void RecoverHotJournal(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path.string() + "-journal", ec)) return;
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr) == SQLITE_OK) {
    sqlite3_busy_timeout(db, 30000);
    sqlite3_exec(db, "SELECT count(*) FROM sqlite_schema", nullptr, nullptr, nullptr);
  }
  sqlite3_close(db);
}

/// `PRAGMA journal_mode = WAL` needs an exclusive lock and does not wait on
/// SQLite's busy handler: retry for up to 30 s while other processes (MPI
/// ranks) hold the file.
void SetWalMode(ExperienceDb::Impl& impl) {
  for (int attempt = 0;; ++attempt) {
    try {
      impl.Exec("PRAGMA journal_mode = WAL");
      return;
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      const bool busy =
          what.find("locked") != std::string::npos || what.find("busy") != std::string::npos;
      if (!busy || attempt >= 6000) throw;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
}

void CheckHeader(ExperienceDb::Impl& impl, const HeaderInfo& h) {
  if (h.application_id != kApplicationId) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "0x%08llx", static_cast<unsigned long long>(h.application_id));
    throw core::InputError(Quoted(impl.path) +
                           " is not a graspx experience database: an SQLite database of "
                           "another application (application_id " +
                           buf + ")");
  }
  if (h.user_version != kSchemaVersion) {
    throw core::InputError("experience database " + Quoted(impl.path) + " has schema version " +
                           std::to_string(h.user_version) + "; this graspx reads version " +
                           std::to_string(kSchemaVersion));
  }
  // The meta table must agree with the header.
  sqlite3_stmt* stmt = nullptr;
  std::string version;
  if (sqlite3_prepare_v2(impl.db, "SELECT value FROM meta WHERE key = 'schema_version'", -1, &stmt,
                         nullptr) == SQLITE_OK &&
      sqlite3_step(stmt) == SQLITE_ROW) {
    const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt, 0));
    version = p ? p : "";
  }
  sqlite3_finalize(stmt);
  if (version != std::to_string(kSchemaVersion)) {
    throw core::InputError("experience database " + Quoted(impl.path) +
                           ": table meta is missing or disagrees with the schema version");
  }
  // Every table of the schema must be there (a file whose header is right
  // but whose tables were dropped is not a database of this schema).
  for (const char* table : {"objects", "hands", "builds", "grasps", "contacts"}) {
    stmt = nullptr;
    bool found = false;
    if (sqlite3_prepare_v2(impl.db,
                           "SELECT 1 FROM sqlite_schema WHERE type = 'table' AND name = ?1", -1,
                           &stmt, nullptr) == SQLITE_OK) {
      sqlite3_bind_text(stmt, 1, table, -1, SQLITE_STATIC);
      found = sqlite3_step(stmt) == SQLITE_ROW;
    }
    sqlite3_finalize(stmt);
    if (!found) {
      throw core::InputError("experience database " + Quoted(impl.path) + ": table " + table +
                             " is missing");
    }
  }
}

}  // namespace

// ---------------------------------------------------------------------------
ExperienceDb::ExperienceDb(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ExperienceDb::ExperienceDb(ExperienceDb&&) noexcept = default;
ExperienceDb& ExperienceDb::operator=(ExperienceDb&&) noexcept = default;
ExperienceDb::~ExperienceDb() = default;

const std::filesystem::path& ExperienceDb::path() const { return impl_->path; }
bool ExperienceDb::read_only() const { return impl_->read_only; }

ExperienceDb ExperienceDb::Open(const std::filesystem::path& path, OpenMode mode) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const bool exists = fs::exists(path, ec);
  if (!exists && mode == OpenMode::kReadOnly) {
    throw core::InputError("experience database " + Quoted(path) + ": no such file");
  }
  if (exists && fs::is_directory(path, ec)) {
    throw core::InputError("experience database " + Quoted(path) + " is a directory");
  }
  auto impl = std::make_unique<Impl>();
  impl->path = path;
  impl->read_only = mode == OpenMode::kReadOnly;
  if (impl->read_only) RecoverHotJournal(path);
  const int flags =
      impl->read_only ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  if (sqlite3_open_v2(path.c_str(), &impl->db, flags, nullptr) != SQLITE_OK) {
    const std::string msg = impl->db ? sqlite3_errmsg(impl->db) : "out of memory";
    throw core::InputError("cannot open experience database " + Quoted(path) + ": " + msg);
  }
  if (!impl->read_only && sqlite3_db_readonly(impl->db, "main") == 1) {
    throw core::InputError("experience database " + Quoted(path) +
                           " is not writable (permission denied)");
  }
  sqlite3_extended_result_codes(impl->db, 1);
  sqlite3_busy_timeout(impl->db, 30000);

  HeaderInfo h = ReadHeader(*impl);
  if (h.application_id == 0 && h.user_version == 0 && h.tables == 0) {
    if (impl->read_only) {
      throw core::InputError(Quoted(path) +
                             " is not a graspx experience database: an empty SQLite file");
    }
    // A new database: create the schema (re-checked inside the write lock, in
    // case another process created it meanwhile).
    SetWalMode(*impl);
    Transaction tx(*impl);
    h = ReadHeader(*impl);
    if (h.application_id == 0 && h.user_version == 0 && h.tables == 0) {
      impl->Exec(kSchemaSql);
      impl->Exec("PRAGMA application_id = " + std::to_string(kApplicationId));
      impl->Exec("PRAGMA user_version = " + std::to_string(kSchemaVersion));
      impl->Exec(std::string("INSERT INTO meta (key, value) VALUES ('application', 'graspx'), "
                             "('schema_version', '") +
                 std::to_string(kSchemaVersion) +
                 "'), ('graspx_version', '" GRASPX_VERSION "'), ('created_at', " + kNow + ")");
    }
    tx.Commit();
    h = ReadHeader(*impl);
  }
  CheckHeader(*impl, h);
  if (impl->read_only) {
    impl->Exec("PRAGMA query_only = 1");
  } else {
    SetWalMode(*impl);
    impl->Exec("PRAGMA synchronous = NORMAL");
  }
  impl->Exec("PRAGMA foreign_keys = ON");
  impl->Exec("PRAGMA cache_size = -65536");  // 64 MiB page cache per connection
  return ExperienceDb(std::move(impl));
}

// --- Metadata ----------------------------------------------------------------
void ExperienceDb::RecordBuild(const BuildInfo& b) {
  impl_->RequireWritable("RecordBuild");
  const std::string where = "build " + b.object + "/" + b.model + "/" + b.hand + "/" + b.grasp;
  if (b.object.empty() || b.model.empty() || b.hand.empty() || b.grasp.empty()) {
    throw std::invalid_argument(where + ": object, model, hand and grasp must not be empty");
  }
  CheckMode(b.mode, where);
  CheckJsonText(b.materials_json, where + ": materials_json");
  CheckJsonText(b.parameters_json, where + ": parameters_json");
  Transaction tx(*impl_);
  {
    Stmt s = impl_->Prepare(
        std::string("INSERT INTO builds (") + kBuildColumns +
        ") VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, "
        "COALESCE(?15, " +
        kNow +
        "), ?16, COALESCE(?17, 'running'), ?18) "
        "ON CONFLICT (object, model, hand, grasp, mode) DO UPDATE SET grid = excluded.grid, "
        "cone_edges = excluded.cone_edges, materials = excluded.materials, parameters = "
        "excluded.parameters, graspx_version = excluded.graspx_version, max_radius = "
        "excluded.max_radius, com_x = excluded.com_x, com_y = excluded.com_y, com_z = "
        "excluded.com_z, started_at = COALESCE(?15, builds.started_at), finished_at = "
        "excluded.finished_at, state = excluded.state, expected = excluded.expected");
    s.Bind(1, b.object).Bind(2, b.model).Bind(3, b.hand).Bind(4, b.grasp).Bind(5, b.mode);
    s.Bind(6, b.grid).Bind(7, b.cone_edges).BindTextOrNull(8, b.materials_json);
    s.BindTextOrNull(9, b.parameters_json).Bind(10, b.graspx_version).Bind(11, b.max_radius);
    s.Bind(12, b.center_of_mass.x()).Bind(13, b.center_of_mass.y()).Bind(14, b.center_of_mass.z());
    s.BindTextOrNull(15, b.started_at).BindTextOrNull(16, b.finished_at);
    s.BindTextOrNull(17, b.state).Bind(18, b.expected);
    s.Run();
  }
  {
    // Link grasps stored before their build was recorded.
    Stmt s = impl_->Prepare(
        "UPDATE grasps SET build_id = (SELECT id FROM builds WHERE object = ?1 AND model = ?2 AND "
        "hand = ?3 AND grasp = ?4 AND mode = ?5) WHERE build_id IS NULL AND object = ?1 AND "
        "model = ?2 AND hand = ?3 AND grasp = ?4 AND mode = ?5");
    s.Bind(1, b.object).Bind(2, b.model).Bind(3, b.hand).Bind(4, b.grasp).Bind(5, b.mode);
    s.Run();
  }
  tx.Commit();
}

bool ExperienceDb::SetBuildState(const std::string& object, const std::string& model,
                                 const std::string& hand, const std::string& grasp,
                                 const std::string& mode, const std::string& state) {
  impl_->RequireWritable("SetBuildState");
  if (state.empty()) throw std::invalid_argument("SetBuildState: empty state");
  Stmt s = impl_->Prepare(std::string("UPDATE builds SET state = ?6, finished_at = CASE WHEN ?6 "
                                      "IN ('complete', 'failed') THEN ") +
                          kNow +
                          " ELSE NULL END WHERE object = ?1 AND model = ?2 AND hand = ?3 AND "
                          "grasp = ?4 AND mode = ?5");
  s.Bind(1, object).Bind(2, model).Bind(3, hand).Bind(4, grasp).Bind(5, mode).Bind(6, state);
  s.Run();
  return sqlite3_changes(impl_->db) > 0;
}

std::vector<BuildInfo> ExperienceDb::Builds() const {
  std::vector<BuildInfo> out;
  Stmt s = impl_->Prepare(std::string("SELECT ") + kBuildColumns +
                          " FROM builds ORDER BY object, model, hand, grasp, mode");
  while (s.Step()) out.push_back(ReadBuild(s));
  return out;
}

std::optional<BuildInfo> ExperienceDb::FindBuild(const std::string& object,
                                                 const std::string& model, const std::string& hand,
                                                 const std::string& grasp,
                                                 const std::string& mode) const {
  Stmt s = impl_->Prepare(std::string("SELECT ") + kBuildColumns +
                          " FROM builds WHERE object = ?1 AND model = ?2 AND hand = ?3 AND "
                          "grasp = ?4 AND mode = ?5");
  s.Bind(1, object).Bind(2, model).Bind(3, hand).Bind(4, grasp).Bind(5, mode);
  if (!s.Step()) return std::nullopt;
  return ReadBuild(s);
}

void ExperienceDb::RecordObject(const ObjectInfo& o) {
  impl_->RequireWritable("RecordObject");
  if (o.name.empty() || o.model.empty()) {
    throw std::invalid_argument("object record: name and model must not be empty");
  }
  CheckJsonText(o.description_json, "object " + o.name + ": description_json");
  Stmt s = impl_->Prepare(
      "INSERT INTO objects (name, model, source, content_hash, description) VALUES (?1, ?2, ?3, "
      "?4, ?5) ON CONFLICT (name, model) DO UPDATE SET source = excluded.source, content_hash = "
      "excluded.content_hash, description = excluded.description");
  s.Bind(1, o.name).Bind(2, o.model).Bind(3, o.source).Bind(4, o.content_hash);
  s.BindTextOrNull(5, o.description_json);
  s.Run();
}

void ExperienceDb::RecordHand(const HandInfo& h) {
  impl_->RequireWritable("RecordHand");
  if (h.name.empty()) throw std::invalid_argument("hand record: empty name");
  CheckJsonText(h.description_json, "hand " + h.name + ": description_json");
  Stmt s = impl_->Prepare(
      "INSERT INTO hands (name, source, content_hash, dofs, description) VALUES (?1, ?2, ?3, ?4, "
      "?5) ON CONFLICT (name) DO UPDATE SET source = excluded.source, content_hash = "
      "excluded.content_hash, dofs = excluded.dofs, description = excluded.description");
  s.Bind(1, h.name).Bind(2, h.source).Bind(3, h.content_hash).Bind(4, h.dofs);
  s.BindTextOrNull(5, h.description_json);
  s.Run();
}

std::vector<ObjectInfo> ExperienceDb::Objects() const {
  std::vector<ObjectInfo> out;
  Stmt s = impl_->Prepare(
      "SELECT name, model, source, content_hash, description FROM objects ORDER BY name, model");
  while (s.Step()) {
    out.push_back({s.Text(0), s.Text(1), s.Text(2), s.Text(3), s.Text(4)});
  }
  return out;
}

std::vector<HandInfo> ExperienceDb::Hands() const {
  std::vector<HandInfo> out;
  Stmt s = impl_->Prepare(
      "SELECT name, source, content_hash, dofs, description FROM hands ORDER BY name");
  while (s.Step()) {
    out.push_back({s.Text(0), s.Text(1), s.Text(2), s.Int(3), s.Text(4)});
  }
  return out;
}

// --- Grasps --------------------------------------------------------------------
std::set<std::tuple<int, int, int, int>> ExperienceDb::ExistingKeys(const std::string& object,
                                                                    const std::string& model,
                                                                    const std::string& hand,
                                                                    const std::string& grasp,
                                                                    const std::string& mode) const {
  std::set<std::tuple<int, int, int, int>> keys;
  Stmt s = impl_->Prepare(
      "SELECT i_theta, i_phi, i_psi, i_retract FROM grasps WHERE object = ?1 AND model = ?2 AND "
      "hand = ?3 AND grasp = ?4 AND mode = ?5");
  s.Bind(1, object).Bind(2, model).Bind(3, hand).Bind(4, grasp).Bind(5, mode);
  while (s.Step()) keys.emplace(s.Int(0), s.Int(1), s.Int(2), s.Int(3));
  return keys;
}

int ExperienceDb::InsertBatch(const std::vector<GraspRecord>& records) {
  impl_->RequireWritable("InsertBatch");
  for (const auto& r : records) ValidateRecord(r);
  if (records.empty()) return 0;
  Transaction tx(*impl_);
  int added = 0;
  for (const auto& r : records) added += impl_->InsertOne(r) ? 1 : 0;
  tx.Commit();
  return added;
}

void ExperienceDb::ForEachGrasp(const GraspFilter& filter,
                                const std::function<void(const GraspRecord&)>& visit) const {
  std::vector<std::string> params;
  const std::string tail = Impl::FilterSql(filter, &params, /*with_order=*/true);
  Stmt s = impl_->PrepareOwned(std::string("SELECT ") + kGraspColumns + " FROM grasps" + tail);
  for (size_t i = 0; i < params.size(); ++i) s.Bind(static_cast<int>(i + 1), params[i]);
  while (s.Step()) {
    long long id = 0;
    GraspRecord r = Impl::ReadGrasp(s, &id);
    if (filter.with_contacts) r.contacts = impl_->LoadContacts(id);
    visit(r);
  }
}

void ExperienceDb::ForEachGraspSummary(
    const GraspFilter& filter, const std::function<bool(const GraspSummary&)>& visit) const {
  std::vector<std::string> params;
  const std::string tail = Impl::FilterSql(filter, &params, /*with_order=*/true);
  Stmt s = impl_->PrepareOwned(
      "SELECT object, model, hand, grasp, mode, i_theta, i_phi, i_psi, i_retract, theta, phi, "
      "psi, retract, force_closure, epsilon_l1, volume_l1, robustness, px, py, pz, qw, qx, qy, "
      "qz, pre_px, pre_py, pre_pz, pre_qw, pre_qx, pre_qy, pre_qz, joints FROM grasps" +
      tail);
  for (size_t i = 0; i < params.size(); ++i) s.Bind(static_cast<int>(i + 1), params[i]);
  GraspSummary g;
  while (s.Step()) {
    g.key = KeyFromColumns(s, 0);
    g.theta = s.Double(9);
    g.phi = s.Double(10);
    g.psi = s.Double(11);
    g.retract = s.Double(12);
    g.force_closure = s.Int(13) != 0;
    g.epsilon_l1 = s.Double(14);
    g.volume_l1 = s.Double(15);
    g.robustness = s.OptDouble(16);
    g.X_OH = PoseFromColumns(s, 17);
    g.X_OH_pregrasp = PoseFromColumns(s, 24);
    g.joints_json = s.Text(31);
    if (!visit(g)) return;
  }
}

std::vector<std::pair<std::string, double>> ParseJointsJson(const std::string& text) {
  try {
    return ParseJoints(text);
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(e.what());
  }
}

std::vector<GraspRecord> ExperienceDb::LoadGrasps(const GraspFilter& filter) const {
  std::vector<GraspRecord> out;
  ForEachGrasp(filter, [&](const GraspRecord& r) { out.push_back(r); });
  return out;
}

std::optional<GraspRecord> ExperienceDb::FindGrasp(const GraspKey& key, bool with_contacts) const {
  Stmt s = impl_->Prepare(std::string("SELECT ") + kGraspColumns +
                          " FROM grasps WHERE object = ?1 AND model = ?2 AND hand = ?3 AND "
                          "grasp = ?4 AND mode = ?5 AND i_theta = ?6 AND i_phi = ?7 AND i_psi = "
                          "?8 AND i_retract = ?9");
  s.Bind(1, key.object).Bind(2, key.model).Bind(3, key.hand).Bind(4, key.grasp).Bind(5, key.mode);
  s.Bind(6, key.i_theta).Bind(7, key.i_phi).Bind(8, key.i_psi).Bind(9, key.i_retract);
  if (!s.Step()) return std::nullopt;
  long long id = 0;
  GraspRecord r = Impl::ReadGrasp(s, &id);
  if (with_contacts) r.contacts = impl_->LoadContacts(id);
  return r;
}

long long ExperienceDb::CountGrasps(const GraspFilter& filter) const {
  std::vector<std::string> params;
  const std::string tail = Impl::FilterSql(filter, &params, /*with_order=*/false);
  Stmt s = impl_->Prepare("SELECT count(*) FROM (SELECT 1 FROM grasps" + tail + ")");
  for (size_t i = 0; i < params.size(); ++i) s.Bind(static_cast<int>(i + 1), params[i]);
  s.Step();
  return s.Int64(0);
}

bool ExperienceDb::UpdateRobustness(const GraspKey& key, double value) {
  return UpdateRobustness(std::vector<std::pair<GraspKey, double>>{{key, value}}) > 0;
}

int ExperienceDb::UpdateRobustness(const std::vector<std::pair<GraspKey, double>>& values) {
  impl_->RequireWritable("UpdateRobustness");
  for (const auto& [key, value] : values) {
    if (!(value >= 0.0 && value <= 1.0)) {
      throw std::invalid_argument("robustness of " + KeyText(key) + " must be in [0, 1], got " +
                                  std::to_string(value));
    }
  }
  Transaction tx(*impl_);
  int updated = 0;
  for (const auto& [key, value] : values) {
    Stmt s = impl_->Prepare(
        "UPDATE grasps SET robustness = ?10 WHERE object = ?1 AND model = ?2 AND hand = ?3 AND "
        "grasp = ?4 AND mode = ?5 AND i_theta = ?6 AND i_phi = ?7 AND i_psi = ?8 AND "
        "i_retract = ?9");
    s.Bind(1, key.object).Bind(2, key.model).Bind(3, key.hand).Bind(4, key.grasp);
    s.Bind(5, key.mode).Bind(6, key.i_theta).Bind(7, key.i_phi).Bind(8, key.i_psi);
    s.Bind(9, key.i_retract).Bind(10, value);
    s.Run();
    updated += sqlite3_changes(impl_->db);
  }
  tx.Commit();
  return updated;
}

// --- Merging -------------------------------------------------------------------
int ExperienceDb::MergeFrom(const std::filesystem::path& other) {
  return MergeFrom(std::vector<std::filesystem::path>{other}).at(0);
}

std::vector<int> ExperienceDb::MergeFrom(const std::vector<std::filesystem::path>& others) {
  impl_->RequireWritable("MergeFrom");
  // Open (and so validate) every input before writing anything.
  std::vector<ExperienceDb> sources;
  for (const auto& other : others) {
    std::error_code ec;
    if (std::filesystem::exists(other, ec) && std::filesystem::equivalent(other, impl_->path, ec)) {
      throw core::InputError("merge input " + Quoted(other) + " is the output database itself");
    }
    sources.push_back(Open(other, OpenMode::kReadOnly));
  }
  std::vector<int> added;
  Transaction tx(*impl_);
  for (const auto& src : sources) {
    for (const ObjectInfo& o : src.Objects()) {
      Stmt s = impl_->Prepare(
          "INSERT INTO objects (name, model, source, content_hash, description) VALUES (?1, ?2, "
          "?3, ?4, ?5) ON CONFLICT DO NOTHING");
      s.Bind(1, o.name).Bind(2, o.model).Bind(3, o.source).Bind(4, o.content_hash);
      s.BindTextOrNull(5, o.description_json);
      s.Run();
    }
    for (const HandInfo& h : src.Hands()) {
      Stmt s = impl_->Prepare(
          "INSERT INTO hands (name, source, content_hash, dofs, description) VALUES (?1, ?2, ?3, "
          "?4, ?5) ON CONFLICT DO NOTHING");
      s.Bind(1, h.name).Bind(2, h.source).Bind(3, h.content_hash).Bind(4, h.dofs);
      s.BindTextOrNull(5, h.description_json);
      s.Run();
    }
    for (const BuildInfo& b : src.Builds()) {
      Stmt s = impl_->Prepare(std::string("INSERT INTO builds (") + kBuildColumns +
                              ") VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, "
                              "?14, ?15, ?16, COALESCE(?17, 'running'), ?18) ON CONFLICT DO "
                              "NOTHING");
      s.Bind(1, b.object).Bind(2, b.model).Bind(3, b.hand).Bind(4, b.grasp).Bind(5, b.mode);
      s.Bind(6, b.grid).Bind(7, b.cone_edges).BindTextOrNull(8, b.materials_json);
      s.BindTextOrNull(9, b.parameters_json).Bind(10, b.graspx_version).Bind(11, b.max_radius);
      s.Bind(12, b.center_of_mass.x()).Bind(13, b.center_of_mass.y());
      s.Bind(14, b.center_of_mass.z()).BindTextOrNull(15, b.started_at);
      s.BindTextOrNull(16, b.finished_at).BindTextOrNull(17, b.state).Bind(18, b.expected);
      s.Run();
    }
    int n = 0;
    GraspFilter all;
    all.order_by = "key";
    all.with_contacts = true;
    src.ForEachGrasp(all, [&](const GraspRecord& r) { n += impl_->InsertOne(r) ? 1 : 0; });
    added.push_back(n);
  }
  tx.Commit();
  return added;
}

std::string ExperienceDb::IntegrityCheck() const {
  std::string out;
  Stmt s = impl_->PrepareOwned("PRAGMA integrity_check");
  while (s.Step()) {
    if (!out.empty()) out += '\n';
    out += s.Text(0);
  }
  return out;
}

}  // namespace graspx::database
