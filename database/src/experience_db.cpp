// The SQLite grasp-experience database (schema documented in docs/database.md).
#include "graspx/database/experience_db.h"

#include <sqlite3.h>

#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <thread>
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
-- The storage of the grasps (schema 3): the repeated text of a row is an
-- integer key (set_id, status_id, joint_list_id, link_id); what a row shares
-- with the rows of the same grid indices (the approach angles and the
-- pre-grasp pose: approaches; the retract distance: retracts) is stored once;
-- the rowid is the packed grid key. The views grasps and contacts below
-- present the rows with the columns of schema 2.
CREATE TABLE grasp_sets (
  id     INTEGER PRIMARY KEY,
  object TEXT NOT NULL,
  model  TEXT NOT NULL,
  hand   TEXT NOT NULL,
  grasp  TEXT NOT NULL,
  mode   TEXT NOT NULL CHECK (mode IN ('kinematic', 'dynamic')),
  created_at INTEGER NOT NULL DEFAULT (CAST(strftime('%s', 'now') AS INTEGER)),  -- Unix time (s)
  UNIQUE (object, model, hand, grasp, mode)
);
CREATE TABLE statuses (
  id   INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE
);
CREATE TABLE joint_lists (
  id    INTEGER PRIMARY KEY,
  names TEXT NOT NULL,  -- JSON array of the joint names, in order
  rest  BLOB NOT NULL,  -- the values of the rows whose joint_values is NULL (empty: all 0)
  UNIQUE (names, rest)
);
-- The approach of the grasps of a set with grid indices (i_theta, i_phi,
-- i_psi): variant 0 holds the values of the first such grasp stored; a grasp
-- with other values (another grid or standoff) gets the next variant.
CREATE TABLE approaches (
  set_id  INTEGER NOT NULL REFERENCES grasp_sets (id),
  i_theta INTEGER NOT NULL,
  i_phi   INTEGER NOT NULL,
  i_psi   INTEGER NOT NULL,
  variant INTEGER NOT NULL,
  theta REAL NOT NULL, phi REAL NOT NULL, psi REAL NOT NULL,
  pre_px REAL NOT NULL, pre_py REAL NOT NULL, pre_pz REAL NOT NULL, pre_qw REAL NOT NULL,
  pre_qx REAL NOT NULL, pre_qy REAL NOT NULL, pre_qz REAL NOT NULL,
  PRIMARY KEY (set_id, i_theta, i_phi, i_psi, variant)
) WITHOUT ROWID;
CREATE TABLE retracts (
  set_id    INTEGER NOT NULL REFERENCES grasp_sets (id),
  i_retract INTEGER NOT NULL,
  variant   INTEGER NOT NULL,
  retract   REAL NOT NULL,
  PRIMARY KEY (set_id, i_retract, variant)
) WITHOUT ROWID;
CREATE TABLE grasp_data (
  -- the grasp key packed: set_id << 40 | i_theta << 30 | i_phi << 20 |
  -- i_psi << 10 | i_retract (grid indices 0 .. 1023)
  id            INTEGER PRIMARY KEY,
  set_id        INTEGER NOT NULL REFERENCES grasp_sets (id),
  variant       INTEGER NOT NULL,  -- of approaches and retracts
  status_id     INTEGER NOT NULL REFERENCES statuses (id),
  force_closure INTEGER NOT NULL CHECK (force_closure IN (0, 1)),
  epsilon_l1    REAL,
  volume_l1     REAL,
  -- the final pose; a number bitwise equal to the pre-grasp pose's is NULL
  -- (all of them when the hand never moved, the quaternion of a kinematic
  -- approach, which only translates the hand)
  px REAL, py REAL, pz REAL, qw REAL, qx REAL, qy REAL, qz REAL,
  joint_list_id INTEGER REFERENCES joint_lists (id),  -- NULL: no joints
  -- little-endian IEEE-754 doubles, one per name of joint_list_id; NULL: the
  -- list's rest values (the hand never moved, or all 0)
  joint_values  BLOB,
  n_contacts    INTEGER NOT NULL DEFAULT 0,
  -- no type affinity: INTEGER = nanoseconds (when sim_time / 1e9 is the
  -- stored seconds exactly), REAL = seconds
  sim_time,
  robustness    REAL,
  extra         TEXT,
  created_after INTEGER  -- insertion time: seconds after grasp_sets.created_at
);
CREATE TABLE contact_links (
  id   INTEGER PRIMARY KEY,
  link TEXT NOT NULL,
  mu   REAL NOT NULL,
  UNIQUE (link, mu)
);
CREATE TABLE contact_data (
  grasp_id INTEGER NOT NULL REFERENCES grasp_data (id) ON DELETE CASCADE,
  idx      INTEGER NOT NULL,
  link_id  INTEGER NOT NULL REFERENCES contact_links (id),
  px REAL NOT NULL, py REAL NOT NULL, pz REAL NOT NULL,
  nx REAL NOT NULL, ny REAL NOT NULL, nz REAL NOT NULL,
  PRIMARY KEY (grasp_id, idx)
) WITHOUT ROWID;
-- Best-first retrieval of the force-closure grasps of a set (what query and
-- robustness read), fully ordered by the index (ties broken by the rowid,
-- the packed key).
CREATE INDEX grasp_data_by_epsilon ON grasp_data (set_id, epsilon_l1 DESC)
  WHERE force_closure = 1;
CREATE INDEX grasp_data_by_volume ON grasp_data (set_id, volume_l1 DESC)
  WHERE force_closure = 1;
CREATE INDEX grasp_data_by_robustness ON grasp_data (set_id, robustness DESC)
  WHERE force_closure = 1;
-- The rows as schema 2 presented them.
CREATE VIEW grasps AS SELECT
  g.id AS id, s.object AS object, s.model AS model, s.hand AS hand, s.grasp AS grasp,
  s.mode AS mode, a.i_theta AS i_theta, a.i_phi AS i_phi, a.i_psi AS i_psi,
  r.i_retract AS i_retract, a.theta AS theta, a.phi AS phi, a.psi AS psi, r.retract AS retract,
  st.name AS status, g.force_closure AS force_closure, g.epsilon_l1 AS epsilon_l1,
  g.volume_l1 AS volume_l1,
  coalesce(g.px, a.pre_px) AS px, coalesce(g.py, a.pre_py) AS py,
  coalesce(g.pz, a.pre_pz) AS pz, coalesce(g.qw, a.pre_qw) AS qw,
  coalesce(g.qx, a.pre_qx) AS qx, coalesce(g.qy, a.pre_qy) AS qy,
  coalesce(g.qz, a.pre_qz) AS qz,
  a.pre_px AS pre_px, a.pre_py AS pre_py, a.pre_pz AS pre_pz, a.pre_qw AS pre_qw,
  a.pre_qx AS pre_qx, a.pre_qy AS pre_qy, a.pre_qz AS pre_qz,
  j.names AS joint_names,
  CASE WHEN g.joint_values IS NOT NULL THEN g.joint_values WHEN length(j.rest) > 0 THEN j.rest
    END AS joint_values, g.n_contacts AS n_contacts,
  CASE WHEN typeof(g.sim_time) = 'integer' THEN g.sim_time / 1e9 ELSE g.sim_time END
    AS sim_seconds,
  g.robustness AS robustness, g.extra AS extra,
  (SELECT b.id FROM builds b WHERE b.object = s.object AND b.model = s.model AND
     b.hand = s.hand AND b.grasp = s.grasp AND b.mode = s.mode) AS build_id,
  strftime('%Y-%m-%dT%H:%M:%SZ', s.created_at + g.created_after, 'unixepoch') AS created_at
FROM grasp_sets s JOIN grasp_data g ON g.set_id = s.id AND
    g.id BETWEEN s.id << 40 AND (s.id << 40) + 1099511627775
  JOIN statuses st ON st.id = g.status_id
  JOIN approaches a ON a.set_id = g.set_id AND a.i_theta = (g.id >> 30) & 1023 AND
    a.i_phi = (g.id >> 20) & 1023 AND a.i_psi = (g.id >> 10) & 1023 AND a.variant = g.variant
  JOIN retracts r ON r.set_id = g.set_id AND r.i_retract = g.id & 1023 AND
    r.variant = g.variant
  LEFT JOIN joint_lists j ON j.id = g.joint_list_id;
CREATE VIEW contacts AS SELECT
  c.grasp_id AS grasp_id, c.idx AS idx, l.link AS link, c.px AS px, c.py AS py, c.pz AS pz,
  c.nx AS nx, c.ny AS ny, c.nz AS nz, l.mu AS mu
FROM contact_data c JOIN contact_links l ON l.id = c.link_id;
)sql";

// Within a set the packed key (the rowid) is the grid order.
constexpr const char* kKeyOrder = "s.object, s.model, s.hand, s.grasp, s.mode, g.id";

// The storage tables joined as the view `grasps` joins them: the rows of a
// set are the rowid range of its packed keys.
constexpr const char* kGraspFrom =
    " FROM grasp_sets s JOIN grasp_data g ON g.set_id = s.id AND g.id BETWEEN s.id << 40 AND "
    "(s.id << 40) + 1099511627775 JOIN statuses st ON st.id = g.status_id JOIN approaches a ON "
    "a.set_id = g.set_id AND a.i_theta = (g.id >> 30) & 1023 AND a.i_phi = (g.id >> 20) & 1023 "
    "AND a.i_psi = (g.id >> 10) & 1023 AND a.variant = g.variant JOIN retracts r ON r.set_id = "
    "g.set_id AND r.i_retract = g.id & 1023 AND r.variant = g.variant";

// The columns that Impl::ReadGrasp reads, in its order.
constexpr const char* kGraspColumns =
    "SELECT g.id, s.object, s.model, s.hand, s.grasp, s.mode, a.i_theta, a.i_phi, a.i_psi, "
    "r.i_retract, a.theta, a.phi, a.psi, r.retract, st.name, g.force_closure, g.epsilon_l1, "
    "g.volume_l1, a.pre_px, a.pre_py, a.pre_pz, a.pre_qw, a.pre_qx, a.pre_qy, a.pre_qz, "
    "coalesce(g.px, a.pre_px), coalesce(g.py, a.pre_py), coalesce(g.pz, a.pre_pz), "
    "coalesce(g.qw, a.pre_qw), coalesce(g.qx, a.pre_qx), coalesce(g.qy, a.pre_qy), "
    "coalesce(g.qz, a.pre_qz), g.joint_list_id, g.joint_values, g.n_contacts, g.sim_time, "
    "g.robustness, g.extra";

/// Grid indices are packed in 10 bits each, grasp sets in the bits above.
constexpr int kIndexBits = 10;
constexpr int kMaxIndex = (1 << kIndexBits) - 1;

/// The rowid of a grasp: its set and grid indices packed.
long long PackedKey(long long set_id, const GraspKey& k) {
  return set_id << (4 * kIndexBits) | static_cast<long long>(k.i_theta) << (3 * kIndexBits) |
         static_cast<long long>(k.i_phi) << (2 * kIndexBits) |
         static_cast<long long>(k.i_psi) << kIndexBits | k.i_retract;
}

/// Whether the key's grid indices fit the packed key (stored keys always do).
bool PackableKey(const GraspKey& k) {
  for (int i : {k.i_theta, k.i_phi, k.i_psi, k.i_retract}) {
    if (i < 0 || i > kMaxIndex) return false;
  }
  return true;
}

/// sim_seconds as stored in sim_time: integer nanoseconds when that reads
/// back bitwise (a steady_clock duration in seconds does), else the double.
std::optional<long long> SimNanoseconds(double seconds) {
  if (!(std::abs(seconds) < 9e9)) return std::nullopt;
  const long long ns = std::llround(seconds * 1e9);
  if (static_cast<double>(ns) / 1e9 != seconds || std::signbit(seconds)) return std::nullopt;
  return ns;
}

// The grasp set of a key bound at ?1 .. ?5.
constexpr const char* kSetOfKey =
    "(SELECT id FROM grasp_sets WHERE object = ?1 AND model = ?2 AND hand = ?3 AND grasp = ?4 "
    "AND mode = ?5)";

static_assert(std::endian::native == std::endian::little,
              "joint_values are stored as little-endian doubles");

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
  for (int i : {k.i_theta, k.i_phi, k.i_psi, k.i_retract}) {
    if (i < 0 || i > kMaxIndex) {
      throw std::invalid_argument(where + ": grid indices must be in 0.." +
                                  std::to_string(kMaxIndex));
    }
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

/// The JSON array of the record's joint names (the key of joint_lists).
std::string JointNamesJson(const GraspRecord& r) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& [name, value] : r.joints) j.push_back(name);
  return j.dump();
}

/// The joint values as stored in joint_values: the doubles' bytes, or empty
/// (stored as NULL) when every value is +0.
std::string JointValuesBlob(const GraspRecord& r) {
  bool all_zero = true;
  for (const auto& [name, value] : r.joints)
    all_zero = all_zero && value == 0.0 && !std::signbit(value);
  if (all_zero) return {};
  std::string blob(8 * r.joints.size(), '\0');
  for (size_t i = 0; i < r.joints.size(); ++i) {
    std::memcpy(blob.data() + 8 * i, &r.joints[i].second, 8);
  }
  return blob;
}

/// The 7 stored numbers of a pose (x, y, z, qw, qx, qy, qz).
std::array<double, 7> PoseNumbers(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q = Eigen::Quaterniond(Eigen::Matrix3d(X.linear())).normalized();
  const Eigen::Vector3d p = X.translation();
  return {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()};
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
  /// A joint_lists row.
  struct JointList {
    std::vector<std::string> names;
    std::string rest;  ///< bytes of the rest values (empty: all 0)
  };
  std::unordered_map<long long, JointList> joint_lists;  ///< joint_lists cache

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

  /// Integer keys of the repeated text (grasp sets, statuses, joint lists)
  /// looked up or created in the current transaction; valid only within it
  /// (a rolled-back transaction takes its new keys with it).
  struct KeyCache {
    std::map<std::string, long long> sets, statuses, joint_lists;
    std::map<std::pair<std::string, double>, long long> links;
    /// The stored variants of an approach (or of a retract: element 0).
    struct Variants {
      bool loaded = false;
      std::map<long long, std::array<double, 10>> values;
    };
    std::map<std::array<long long, 4>, Variants> approaches;
    std::map<std::array<long long, 3>, Variants> retracts;
  };

  /// The id of the row of `table` whose `columns` hold `values` (created
  /// when missing), memoised in `memo` under `memo_key`.
  /// The id of the row of `table` whose key `columns` hold the values that
  /// `bind` binds to ?1, ?2, ... (in order), inserted when missing; memoised
  /// under `memo_key` (rows are never changed).
  template <class Memo>
  long long InsertOrSelectId(const char* table, const std::vector<const char*>& columns,
                             const std::function<void(Stmt&)>& bind, Memo& memo,
                             const typename Memo::key_type& memo_key) {
    const auto it = memo.find(memo_key);
    if (it != memo.end()) return it->second;
    std::string cols, params, where;
    for (size_t i = 0; i < columns.size(); ++i) {
      const std::string n = "?" + std::to_string(i + 1);
      cols += (i ? ", " : "") + std::string(columns[i]);
      params += (i ? ", " : "") + n;
      where += (i ? " AND " : "") + std::string(columns[i]) + " = " + n;
    }
    {
      Stmt ins = Prepare(std::string("INSERT INTO ") + table + " (" + cols + ") VALUES (" + params +
                         ") ON CONFLICT DO NOTHING");
      bind(ins);
      ins.Run();
    }
    Stmt sel = Prepare(std::string("SELECT id FROM ") + table + " WHERE " + where);
    bind(sel);
    if (!sel.Step()) throw std::runtime_error(std::string("no id in table ") + table);
    const long long id = sel.Int64(0);
    memo.emplace(memo_key, id);
    return id;
  }

  /// InsertOrSelectId for a key of text columns.
  long long KeyId(const char* table, const std::vector<const char*>& columns,
                  const std::vector<std::string>& values, std::map<std::string, long long>& memo,
                  const std::string& memo_key) {
    const auto bind = [&values](Stmt& s) {
      for (size_t i = 0; i < values.size(); ++i) s.Bind(static_cast<int>(i + 1), values[i]);
    };
    return InsertOrSelectId(table, columns, bind, memo, memo_key);
  }

  /// The variant (approaches, retracts) holding the record's approach
  /// values, created when missing: the first one whose stored values equal
  /// the record's (==) or that is free in both tables.
  long long VariantOf(const GraspRecord& r, long long set_id, const std::array<double, 7>& pre,
                      KeyCache& keys) {
    const GraspKey& k = r.key;
    const std::array<double, 10> approach = {r.theta, r.phi,  r.psi,  pre[0], pre[1],
                                             pre[2],  pre[3], pre[4], pre[5], pre[6]};
    auto& a_variants = keys.approaches[{set_id, k.i_theta, k.i_phi, k.i_psi}];
    if (!a_variants.loaded) {
      Stmt s = Prepare(
          "SELECT variant, theta, phi, psi, pre_px, pre_py, pre_pz, pre_qw, pre_qx, pre_qy, "
          "pre_qz FROM approaches WHERE set_id = ?1 AND i_theta = ?2 AND i_phi = ?3 AND i_psi = "
          "?4 ORDER BY variant");
      s.Bind(1, set_id).Bind(2, k.i_theta).Bind(3, k.i_phi).Bind(4, k.i_psi);
      while (s.Step()) {
        std::array<double, 10> v;
        for (int c = 0; c < 10; ++c) v[c] = s.Double(c + 1);
        a_variants.values.emplace(s.Int64(0), v);
      }
      a_variants.loaded = true;
    }
    auto& r_variants = keys.retracts[{set_id, k.i_retract, 0}];
    if (!r_variants.loaded) {
      Stmt s = Prepare(
          "SELECT variant, retract FROM retracts WHERE set_id = ?1 AND i_retract = ?2 ORDER BY "
          "variant");
      s.Bind(1, set_id).Bind(2, k.i_retract);
      while (s.Step()) r_variants.values.emplace(s.Int64(0), std::array<double, 10>{s.Double(1)});
      r_variants.loaded = true;
    }
    for (long long v = 0;; ++v) {
      const auto a = a_variants.values.find(v);
      const auto t = r_variants.values.find(v);
      const bool a_free = a == a_variants.values.end();
      const bool t_free = t == r_variants.values.end();
      if ((!a_free && a->second != approach) || (!t_free && t->second[0] != r.retract)) continue;
      if (a_free) {
        Stmt s = Prepare(
            "INSERT INTO approaches (set_id, i_theta, i_phi, i_psi, variant, theta, phi, psi, "
            "pre_px, pre_py, pre_pz, pre_qw, pre_qx, pre_qy, pre_qz) VALUES (?1, ?2, ?3, ?4, ?5, "
            "?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15)");
        s.Bind(1, set_id).Bind(2, k.i_theta).Bind(3, k.i_phi).Bind(4, k.i_psi).Bind(5, v);
        for (int c = 0; c < 10; ++c) s.Bind(6 + c, approach[c]);
        s.Run();
        a_variants.values.emplace(v, approach);
      }
      if (t_free) {
        Stmt s = Prepare(
            "INSERT INTO retracts (set_id, i_retract, variant, retract) VALUES (?1, ?2, ?3, ?4)");
        s.Bind(1, set_id).Bind(2, k.i_retract).Bind(3, v).Bind(4, r.retract);
        s.Run();
        r_variants.values.emplace(v, std::array<double, 10>{r.retract});
      }
      return v;
    }
  }

  /// Inserts one validated record (inside an open transaction); true if new.
  bool InsertOne(const GraspRecord& r, KeyCache& keys) {
    static const std::string sql = std::string(
        "INSERT INTO grasp_data (id, set_id, variant, status_id, force_closure, epsilon_l1, "
        "volume_l1, px, py, pz, qw, qx, qy, qz, joint_list_id, joint_values, n_contacts, "
        "sim_time, robustness, extra, created_after) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, "
        "?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19, ?20, CAST(strftime('%s', 'now') "
        "AS INTEGER) - (SELECT created_at FROM grasp_sets WHERE id = ?2)) ON CONFLICT (id) DO "
        "NOTHING");
    const GraspKey& k = r.key;
    const long long set_id =
        KeyId("grasp_sets", {"object", "model", "hand", "grasp", "mode"},
              {k.object, k.model, k.hand, k.grasp, k.mode}, keys.sets,
              k.object + '\0' + k.model + '\0' + k.hand + '\0' + k.grasp + '\0' + k.mode);
    const long long id = PackedKey(set_id, k);
    {  // A key already stored is skipped before its approach is looked at.
      Stmt e = Prepare("SELECT 1 FROM grasp_data WHERE id = ?1");
      e.Bind(1, id);
      if (e.Step()) return false;
    }
    const long long status_id = KeyId("statuses", {"name"}, {r.status}, keys.statuses, r.status);
    const std::array<double, 7> pre = PoseNumbers(r.X_OH_pregrasp);
    const std::array<double, 7> fin = PoseNumbers(r.X_OH);
    const long long variant = VariantOf(r, set_id, pre, keys);
    bool is_new = false;
    {
      Stmt s = Prepare(sql);
      s.Bind(1, id).Bind(2, set_id).Bind(3, variant);
      s.Bind(4, status_id).Bind(5, r.force_closure ? 1 : 0);
      s.Bind(6, r.epsilon_l1).Bind(7, r.volume_l1);
      // A number of the final pose bitwise equal to the pre-grasp pose's is
      // stored as NULL (all of them when the hand never moved: unreachable
      // approaches; the quaternion when it only translated); the joint
      // values of a hand that never moved (the preshape, the same in every
      // such row of a grasp type) as the rest values of its joint list.
      const bool moved = std::memcmp(pre.data(), fin.data(), sizeof pre) != 0;
      for (int c = 0; c < 7; ++c) {
        if (std::memcmp(&pre[c], &fin[c], sizeof(double)) != 0) s.Bind(8 + c, fin[c]);
      }
      if (!r.joints.empty()) {
        std::string values = JointValuesBlob(r);
        std::string rest;
        if (!moved) std::swap(values, rest);
        s.Bind(15, JointListId(JointNamesJson(r), rest, keys));
        s.BindBlobOrNull(16, values);
      }
      s.Bind(17, static_cast<int>(r.contacts.size()));
      const std::optional<long long> ns = SimNanoseconds(r.sim_seconds);
      if (ns) {
        s.Bind(18, *ns);
      } else {
        s.Bind(18, r.sim_seconds);
      }
      s.Bind(19, r.robustness).BindTextOrNull(20, r.extra_json);
      s.Run();
      is_new = sqlite3_changes(db) == 1;
    }
    if (is_new) {
      Stmt c = Prepare(
          "INSERT INTO contact_data (grasp_id, idx, link_id, px, py, pz, nx, ny, nz) "
          "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)");
      for (size_t i = 0; i < r.contacts.size(); ++i) {
        const ContactRecord& ct = r.contacts[i];
        const long long link_id = ContactLinkId(ct, keys);
        c.Reset();
        c.Bind(1, id).Bind(2, static_cast<int>(i)).Bind(3, link_id);
        c.Bind(4, ct.p_OC.x()).Bind(5, ct.p_OC.y()).Bind(6, ct.p_OC.z());
        c.Bind(7, ct.n_OC.x()).Bind(8, ct.n_OC.y()).Bind(9, ct.n_OC.z());
        c.Run();
      }
    }
    return is_new;
  }

  /// The id of the contact_links row (link, mu), created when missing.
  long long ContactLinkId(const ContactRecord& c, KeyCache& keys) {
    const auto bind = [&c](Stmt& s) { s.Bind(1, c.link).Bind(2, c.mu); };
    return InsertOrSelectId("contact_links", {"link", "mu"}, bind, keys.links,
                            std::make_pair(c.link, c.mu));
  }

  /// The id of the joint_lists row (names, rest), created when missing.
  long long JointListId(const std::string& names, const std::string& rest, KeyCache& keys) {
    const auto bind = [&](Stmt& s) {
      s.Bind(1, names);
      s.BindBlob(2, rest);
    };
    return InsertOrSelectId("joint_lists", {"names", "rest"}, bind, keys.joint_lists,
                            names + '\0' + rest);
  }

  /// A joint_lists row (cached: rows are never changed).
  const JointList& JointListOf(long long id) {
    auto it = joint_lists.find(id);
    if (it != joint_lists.end()) return it->second;
    Stmt s = Prepare("SELECT names, rest FROM joint_lists WHERE id = ?1");
    s.Bind(1, id);
    JointList list;
    std::vector<std::string>& names = list.names;
    if (!s.Step()) throw std::runtime_error("joint_lists has no row " + std::to_string(id));
    list.rest = std::string(s.Blob(1));
    const auto j = nlohmann::json::parse(s.Text(0), nullptr, /*allow_exceptions=*/false);
    if (!j.is_array())
      throw std::runtime_error("joint_lists row " + std::to_string(id) + " is not a JSON array");
    for (const auto& name : j) {
      if (!name.is_string())
        throw std::runtime_error("joint_lists row " + std::to_string(id) + " has a non-text name");
      names.push_back(name.get<std::string>());
    }
    if (!list.rest.empty() && list.rest.size() != 8 * names.size()) {
      throw std::runtime_error("joint_lists row " + std::to_string(id) + " has " +
                               std::to_string(list.rest.size()) + " rest bytes for " +
                               std::to_string(names.size()) + " joints");
    }
    return joint_lists.emplace(id, std::move(list)).first->second;
  }

  /// The joints stored in columns col (joint_list_id) and col + 1 (joint_values).
  std::vector<std::pair<std::string, double>> ReadJoints(const Stmt& s, int col) {
    std::vector<std::pair<std::string, double>> joints;
    if (s.IsNull(col)) return joints;
    const JointList& list = JointListOf(s.Int64(col));
    const std::vector<std::string>& names = list.names;
    const std::string_view blob = s.IsNull(col + 1) ? std::string_view(list.rest) : s.Blob(col + 1);
    if (!s.IsNull(col + 1) && blob.size() != 8 * names.size()) {
      throw std::runtime_error("stored joint_values have " + std::to_string(blob.size()) +
                               " bytes for " + std::to_string(names.size()) + " joints");
    }
    joints.reserve(names.size());
    for (size_t i = 0; i < names.size(); ++i) {
      double v = 0.0;
      if (!blob.empty()) std::memcpy(&v, blob.data() + 8 * i, 8);
      joints.emplace_back(names[i], v);
    }
    return joints;
  }

  std::vector<ContactRecord> LoadContacts(long long grasp_id) {
    std::vector<ContactRecord> out;
    Stmt s = Prepare(
        "SELECT l.link, c.px, c.py, c.pz, c.nx, c.ny, c.nz, l.mu FROM contact_data c JOIN "
        "contact_links l ON l.id = c.link_id WHERE c.grasp_id = ?1 ORDER BY c.idx");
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
  GraspRecord ReadGrasp(const Stmt& s, long long* id) {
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
    r.X_OH_pregrasp = PoseFromColumns(s, 18);
    r.X_OH = PoseFromColumns(s, 25);
    r.joints = ReadJoints(s, 32);
    // column 34: n_contacts (the contacts themselves are loaded on demand)
    // sim_time: nanoseconds (INTEGER) or seconds (REAL); see SimNanoseconds.
    r.sim_seconds = s.IsNull(35)      ? 0.0
                    : s.IsInteger(35) ? static_cast<double>(s.Int64(35)) / 1e9
                                      : s.Double(35);
    r.robustness = s.OptDouble(36);
    r.extra_json = s.Text(37);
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
    add("s.object", f.object);
    add("s.model", f.model);
    add("s.hand", f.hand);
    add("s.grasp", f.grasp);
    add("s.mode", f.mode);
    add("st.name", f.status);
    // The literal term lets the planner use the partial (force-closure) indices.
    if (f.force_closure_only) where += " AND g.force_closure = 1";
    std::string order;
    if (with_order) {
      if (f.order_by == "epsilon_l1" || f.order_by == "volume_l1" || f.order_by == "robustness") {
        // SQLite sorts NULL before any value, so DESC puts NULL last (and
        // "NULLS LAST" would keep the planner from using the index order).
        order = " ORDER BY g." + f.order_by + " DESC, " + kKeyOrder;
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
                           std::to_string(kSchemaVersion) +
                           (h.user_version > 0 && h.user_version < kSchemaVersion
                                ? " (an older layout: rebuild it, graspx build with the same "
                                  "grids gives the same rows)"
                                : ""));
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
  const std::pair<const char*, const char*> parts[] = {
      {"table", "objects"},       {"table", "hands"},        {"table", "builds"},
      {"table", "grasp_sets"},    {"table", "statuses"},     {"table", "joint_lists"},
      {"table", "approaches"},    {"table", "retracts"},     {"table", "grasp_data"},
      {"table", "contact_links"}, {"table", "contact_data"}, {"view", "grasps"},
      {"view", "contacts"}};
  for (const auto& [type, name] : parts) {
    stmt = nullptr;
    bool found = false;
    if (sqlite3_prepare_v2(impl.db, "SELECT 1 FROM sqlite_schema WHERE type = ?1 AND name = ?2", -1,
                           &stmt, nullptr) == SQLITE_OK) {
      sqlite3_bind_text(stmt, 1, type, -1, SQLITE_STATIC);
      sqlite3_bind_text(stmt, 2, name, -1, SQLITE_STATIC);
      found = sqlite3_step(stmt) == SQLITE_ROW;
    }
    sqlite3_finalize(stmt);
    if (!found) {
      throw core::InputError("experience database " + Quoted(impl.path) + ": " + type + " " + name +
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
  // Grasps stored before their build was recorded are linked by the view
  // (build_id joins on the five key columns), nothing to update.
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
  Stmt s = impl_->Prepare(std::string("SELECT g.id FROM grasp_sets s JOIN grasp_data g ON g.id "
                                      "BETWEEN s.id << 40 AND (s.id << 40) + 1099511627775 "
                                      "WHERE s.id = ") +
                          kSetOfKey);
  s.Bind(1, object).Bind(2, model).Bind(3, hand).Bind(4, grasp).Bind(5, mode);
  while (s.Step()) {
    const long long id = s.Int64(0);
    auto index = [id](int k) { return static_cast<int>(id >> (k * kIndexBits)) & kMaxIndex; };
    keys.emplace(index(3), index(2), index(1), index(0));
  }
  return keys;
}

int ExperienceDb::InsertBatch(const std::vector<GraspRecord>& records) {
  impl_->RequireWritable("InsertBatch");
  for (const auto& r : records) ValidateRecord(r);
  if (records.empty()) return 0;
  Transaction tx(*impl_);
  Impl::KeyCache keys;
  int added = 0;
  for (const auto& r : records) added += impl_->InsertOne(r, keys) ? 1 : 0;
  tx.Commit();
  return added;
}

void ExperienceDb::ForEachGrasp(const GraspFilter& filter,
                                const std::function<void(const GraspRecord&)>& visit) const {
  std::vector<std::string> params;
  const std::string tail = Impl::FilterSql(filter, &params, /*with_order=*/true);
  Stmt s = impl_->PrepareOwned(std::string(kGraspColumns) + kGraspFrom + tail);
  for (size_t i = 0; i < params.size(); ++i) s.Bind(static_cast<int>(i + 1), params[i]);
  while (s.Step()) {
    long long id = 0;
    GraspRecord r = impl_->ReadGrasp(s, &id);
    if (filter.with_contacts) r.contacts = impl_->LoadContacts(id);
    visit(r);
  }
}

void ExperienceDb::ForEachGraspSummary(
    const GraspFilter& filter, const std::function<bool(const GraspSummary&)>& visit) const {
  std::vector<std::string> params;
  const std::string tail = Impl::FilterSql(filter, &params, /*with_order=*/true);
  Stmt s = impl_->PrepareOwned(
      std::string("SELECT s.object, s.model, s.hand, s.grasp, s.mode, a.i_theta, a.i_phi, "
                  "a.i_psi, r.i_retract, a.theta, a.phi, a.psi, r.retract, g.force_closure, "
                  "g.epsilon_l1, g.volume_l1, g.robustness, coalesce(g.px, a.pre_px), "
                  "coalesce(g.py, a.pre_py), coalesce(g.pz, a.pre_pz), coalesce(g.qw, a.pre_qw), "
                  "coalesce(g.qx, a.pre_qx), coalesce(g.qy, a.pre_qy), coalesce(g.qz, a.pre_qz), "
                  "a.pre_px, a.pre_py, a.pre_pz, a.pre_qw, a.pre_qx, a.pre_qy, a.pre_qz, "
                  "g.joint_list_id, g.joint_values") +
      kGraspFrom + tail);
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
    g.X_OH_pregrasp = PoseFromColumns(s, 24);
    g.X_OH = PoseFromColumns(s, 17);
    g.joints = impl_->ReadJoints(s, 31);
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
  if (!PackableKey(key)) return std::nullopt;
  Stmt s = impl_->Prepare(std::string(kGraspColumns) + kGraspFrom + " WHERE g.id = (" + kSetOfKey +
                          " << 40) + ?6");
  s.Bind(1, key.object).Bind(2, key.model).Bind(3, key.hand).Bind(4, key.grasp).Bind(5, key.mode);
  s.Bind(6, PackedKey(0, key));
  if (!s.Step()) return std::nullopt;
  long long id = 0;
  GraspRecord r = impl_->ReadGrasp(s, &id);
  if (with_contacts) r.contacts = impl_->LoadContacts(id);
  return r;
}

long long ExperienceDb::CountGrasps(const GraspFilter& filter) const {
  std::vector<std::string> params;
  const std::string tail = Impl::FilterSql(filter, &params, /*with_order=*/false);
  Stmt s = impl_->Prepare(
      std::string("SELECT count(*) FROM (SELECT 1 FROM grasp_sets s JOIN grasp_data g ON "
                  "g.set_id = s.id AND g.id BETWEEN s.id << 40 AND (s.id << 40) + "
                  "1099511627775 JOIN statuses st ON st.id = g.status_id") +
      tail + ")");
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
    if (!PackableKey(key)) continue;
    Stmt s = impl_->Prepare(std::string("UPDATE grasp_data SET robustness = ?7 WHERE id = (") +
                            kSetOfKey + " << 40) + ?6");
    s.Bind(1, key.object).Bind(2, key.model).Bind(3, key.hand).Bind(4, key.grasp);
    s.Bind(5, key.mode).Bind(6, PackedKey(0, key)).Bind(7, value);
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
  Impl::KeyCache keys;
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
    src.ForEachGrasp(all, [&](const GraspRecord& r) { n += impl_->InsertOne(r, keys) ? 1 : 0; });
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
