#pragma once
/// @file
/// The SQLite grasp-experience database (schema: docs/database.md).
///
/// Thread safety: an ExperienceDb is one SQLite connection with a cache of
/// prepared statements; it must be used from one thread at a time (no
/// internal locking). Use one ExperienceDb per thread, or, as `graspx build`
/// does, let worker threads compute records and a single thread own the
/// database and call InsertBatch. Several processes may open the same file
/// (WAL mode, busy timeout of 30 s); writes are serialised by SQLite.
///
/// Durability: every writing call is one transaction. A process killed at any
/// moment leaves the database with whole batches only; because of the UNIQUE
/// key and INSERT OR IGNORE, re-running a build (after ExistingKeys, or not)
/// completes it with no duplicate rows.

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "graspx/database/records.h"

namespace graspx::database {

/// Schema version stored in `PRAGMA user_version` and table `meta`.
inline constexpr int kSchemaVersion = 3;
/// `PRAGMA application_id` of graspx databases ("GRSP").
inline constexpr int kApplicationId = 0x47525350;

enum class OpenMode {
  kReadOnly,   ///< the file must exist and be a graspx database
  kReadWrite,  ///< created (with the schema) when missing
};

/// Selection and order of LoadGrasps / CountGrasps / ForEachGrasp.
struct GraspFilter {
  std::optional<std::string> object, model, hand, grasp, mode, status;
  bool force_closure_only = false;
  /// "epsilon_l1", "volume_l1", "robustness" (best first, NULL last) or
  /// "key" (grid order). Ties are always broken by the key, ascending.
  std::string order_by = "epsilon_l1";
  int limit = -1;              ///< maximum number of rows; negative = all
  bool with_contacts = false;  ///< also load each grasp's contacts
};

/// Parses a joints JSON object text ({name: value}, as `export` writes it)
/// into (name, value) pairs in order (non-numbers become NaN).
/// @throws std::invalid_argument when the text is not a JSON object.
std::vector<std::pair<std::string, double>> ParseJointsJson(const std::string& text);

class ExperienceDb {
 public:
  /// Opens (or in kReadWrite mode creates) the database at `path`. A
  /// kReadOnly open creates and changes no file (a database at rest is in
  /// rollback-journal mode), except that it first rolls back the hot journal
  /// of a writer killed while it switched journal modes, as a writer would.
  /// @throws core::InputError naming the file when it is missing
  ///   (kReadOnly), a directory, cannot be opened or written, is not an
  ///   SQLite database, or is an SQLite database of another application or
  ///   another schema version (user input at fault: exit 2).
  static ExperienceDb Open(const std::filesystem::path& path, OpenMode mode);

  ExperienceDb(ExperienceDb&&) noexcept;
  ExperienceDb& operator=(ExperienceDb&&) noexcept;
  ExperienceDb(const ExperienceDb&) = delete;
  ExperienceDb& operator=(const ExperienceDb&) = delete;
  ~ExperienceDb();

  const std::filesystem::path& path() const;
  bool read_only() const;

  // --- Metadata ------------------------------------------------------------
  /// Inserts or updates the build with the same (object, model, hand, grasp,
  /// mode). Empty `started_at` keeps the stored value (or now, when new).
  /// @throws std::invalid_argument on a read-only database or invalid JSON text.
  void RecordBuild(const BuildInfo& build);
  /// Sets the state (and, for "complete"/"failed", finished_at = now) of a build.
  /// @returns false when no such build exists.
  bool SetBuildState(const std::string& object, const std::string& model, const std::string& hand,
                     const std::string& grasp, const std::string& mode, const std::string& state);
  /// All builds, ordered by (object, model, hand, grasp, mode).
  std::vector<BuildInfo> Builds() const;
  std::optional<BuildInfo> FindBuild(const std::string& object, const std::string& model,
                                     const std::string& hand, const std::string& grasp,
                                     const std::string& mode) const;
  void RecordObject(const ObjectInfo& object);  ///< upsert on (name, model)
  void RecordHand(const HandInfo& hand);        ///< upsert on name
  std::vector<ObjectInfo> Objects() const;      ///< ordered by (name, model)
  std::vector<HandInfo> Hands() const;          ///< ordered by name

  // --- Grasps --------------------------------------------------------------
  /// Grid indices (i_theta, i_phi, i_psi, i_retract) already stored for one
  /// build, for resuming.
  std::set<std::tuple<int, int, int, int>> ExistingKeys(const std::string& object,
                                                        const std::string& model,
                                                        const std::string& hand,
                                                        const std::string& grasp,
                                                        const std::string& mode) const;
  /// Inserts the records in one transaction with INSERT OR IGNORE semantics;
  /// a grasp's contacts are inserted only when its row is new. The grasp row
  /// is linked to the build of the same key, if RecordBuild was called.
  /// @returns the number of new rows.
  /// @throws std::invalid_argument on a read-only database, an empty key
  ///   field, a mode other than "kinematic"/"dynamic", a grid index outside
  ///   0..1023 (the packed key of schema 3), or invalid extra_json; nothing
  ///   is written then.
  int InsertBatch(const std::vector<GraspRecord>& records);
  /// Grasps matching `filter`, best first.
  /// @throws std::invalid_argument for an unknown filter.order_by.
  std::vector<GraspRecord> LoadGrasps(const GraspFilter& filter) const;
  /// Streams the grasps matching `filter` one at a time (constant memory).
  /// The database must not be modified from `visit`.
  void ForEachGrasp(const GraspFilter& filter,
                    const std::function<void(const GraspRecord&)>& visit) const;
  /// Streams the retrieval fields of the grasps matching `filter` (one
  /// indexed SELECT of the numeric columns; `with_contacts` is ignored) in
  /// the filter's order, until `visit` returns false.
  void ForEachGraspSummary(const GraspFilter& filter,
                           const std::function<bool(const GraspSummary&)>& visit) const;
  std::optional<GraspRecord> FindGrasp(const GraspKey& key, bool with_contacts = true) const;
  /// Number of grasps matching `filter` (limit is honoured, order ignored).
  long long CountGrasps(const GraspFilter& filter = {}) const;
  /// Sets the robustness (success rate in [0, 1]) of a stored grasp.
  /// @returns false when no such grasp exists.
  /// @throws std::invalid_argument when value is not in [0, 1] or read-only.
  bool UpdateRobustness(const GraspKey& key, double value);
  /// Batched UpdateRobustness in one transaction; returns rows updated.
  int UpdateRobustness(const std::vector<std::pair<GraspKey, double>>& values);

  // --- Merging ---------------------------------------------------------------
  /// Inserts all grasps (with their contacts), builds, objects and hands of
  /// the graspx database at `other`; grasps already present (same key) are
  /// not added twice, metadata of existing keys is kept. One transaction: on
  /// failure nothing is changed.
  /// @returns the number of new grasp rows.
  /// @throws core::InputError when `other` is missing or not a graspx
  ///   database of this schema version, or when it is this database's file.
  int MergeFrom(const std::filesystem::path& other);
  /// MergeFrom for several inputs in one transaction: every input is
  /// validated before anything is written; returns new rows per input.
  std::vector<int> MergeFrom(const std::vector<std::filesystem::path>& others);

  /// `PRAGMA integrity_check` result ("ok" when healthy).
  std::string IntegrityCheck() const;

  /// Implementation detail (connection and statement cache), defined in
  /// experience_db.cpp; not part of the API.
  struct Impl;

 private:
  explicit ExperienceDb(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspx::database
