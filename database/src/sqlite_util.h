#pragma once
// Internal helpers over the SQLite C API: error checking, RAII statements.
#include <sqlite3.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace graspx::database::internal {

/// Failure of SQLite on a valid database (I/O, full disk, ...): an internal error.
[[noreturn]] inline void ThrowSqlite(sqlite3* db, const std::string& what) {
  throw std::runtime_error(what + ": " + (db ? sqlite3_errmsg(db) : "out of memory"));
}

/// A prepared statement, reset and unbound when the Stmt handle goes out of
/// scope (statements are cached by the connection and reused).
class Stmt {
 public:
  /// `owned`: finalize (instead of reset) on destruction.
  Stmt(sqlite3* db, sqlite3_stmt* stmt, bool owned = false) : db_(db), stmt_(stmt), owned_(owned) {}
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;
  ~Stmt() {
    if (owned_) {
      sqlite3_finalize(stmt_);
    } else {
      sqlite3_reset(stmt_);
      sqlite3_clear_bindings(stmt_);
    }
  }

  Stmt& Bind(int i, std::string_view text) {
    Check(
        sqlite3_bind_text(stmt_, i, text.data(), static_cast<int>(text.size()), SQLITE_TRANSIENT));
    return *this;
  }
  Stmt& Bind(int i, const std::string& text) { return Bind(i, std::string_view(text)); }
  Stmt& Bind(int i, const char* text) { return Bind(i, std::string_view(text)); }
  Stmt& Bind(int i, int value) {
    Check(sqlite3_bind_int(stmt_, i, value));
    return *this;
  }
  Stmt& Bind(int i, long long value) {
    Check(sqlite3_bind_int64(stmt_, i, value));
    return *this;
  }
  /// NaN is bound as NULL (SQLite has no NaN).
  Stmt& Bind(int i, double value) {
    if (std::isnan(value)) {
      Check(sqlite3_bind_null(stmt_, i));
    } else {
      Check(sqlite3_bind_double(stmt_, i, value));
    }
    return *this;
  }
  Stmt& Bind(int i, std::optional<double> value) {
    if (value) return Bind(i, *value);
    Check(sqlite3_bind_null(stmt_, i));
    return *this;
  }
  Stmt& BindNull(int i) {
    Check(sqlite3_bind_null(stmt_, i));
    return *this;
  }
  /// Bytes as a BLOB; empty is bound as NULL.
  Stmt& BindBlobOrNull(int i, std::string_view bytes) {
    if (bytes.empty()) return BindNull(i);
    Check(sqlite3_bind_blob(stmt_, i, bytes.data(), static_cast<int>(bytes.size()),
                            SQLITE_TRANSIENT));
    return *this;
  }
  /// Bytes as a BLOB (empty: a zero-length BLOB, not NULL).
  Stmt& BindBlob(int i, std::string_view bytes) {
    Check(bytes.empty() ? sqlite3_bind_zeroblob(stmt_, i, 0)
                        : sqlite3_bind_blob(stmt_, i, bytes.data(), static_cast<int>(bytes.size()),
                                            SQLITE_TRANSIENT));
    return *this;
  }
  /// Empty text is bound as NULL.
  Stmt& BindTextOrNull(int i, const std::string& text) {
    if (text.empty()) return BindNull(i);
    return Bind(i, text);
  }

  /// Steps once; true when a row is available, false when done.
  bool Step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    ThrowSqlite(db_, std::string("SQLite statement failed (") + sqlite3_sql(stmt_) + ")");
  }
  /// Resets the statement for another execution (bindings are kept).
  void Reset() { sqlite3_reset(stmt_); }
  void Run() {
    while (Step()) {
    }
  }

  bool IsNull(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }
  bool IsInteger(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_INTEGER; }
  std::string Text(int col) const {
    const auto* p = reinterpret_cast<const char*>(sqlite3_column_text(stmt_, col));
    if (!p) return {};
    return std::string(p, static_cast<size_t>(sqlite3_column_bytes(stmt_, col)));
  }
  /// The bytes of a BLOB (empty for NULL), valid until the next step.
  std::string_view Blob(int col) const {
    const void* p = sqlite3_column_blob(stmt_, col);
    if (!p) return {};
    return {static_cast<const char*>(p), static_cast<size_t>(sqlite3_column_bytes(stmt_, col))};
  }
  int Int(int col) const { return sqlite3_column_int(stmt_, col); }
  long long Int64(int col) const { return sqlite3_column_int64(stmt_, col); }
  /// NULL reads as NaN.
  double Double(int col) const {
    if (IsNull(col)) return std::numeric_limits<double>::quiet_NaN();
    return sqlite3_column_double(stmt_, col);
  }
  std::optional<double> OptDouble(int col) const {
    if (IsNull(col)) return std::nullopt;
    return sqlite3_column_double(stmt_, col);
  }

 private:
  void Check(int rc) {
    if (rc != SQLITE_OK) ThrowSqlite(db_, "SQLite bind failed");
  }
  sqlite3* db_;
  sqlite3_stmt* stmt_;
  bool owned_;
};

}  // namespace graspx::database::internal
