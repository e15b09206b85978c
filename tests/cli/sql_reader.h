#pragma once
// Reading the databases the CLI tests build, with sqlite3 itself (an
// independent reader of what graspx wrote).
#include <sqlite3.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace graspx::test {

/// Rows of `sql` as text ('|' after every column, a line per row); "" when
/// the file does not exist. Read-write (it writes nothing): after a SIGKILL
/// the database may carry a hot rollback journal, which only a connection
/// that may write can roll back; a read-only one gets SQLITE_READONLY
/// (graspx's own read-only open rolls it back first, database/).
inline std::string SqlText(const std::filesystem::path& db, const std::string& sql) {
  std::string out;
  if (!std::filesystem::exists(db)) return out;
  sqlite3* h = nullptr;
  EXPECT_EQ(sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READWRITE, nullptr), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(h, sql.c_str(), -1, &st, nullptr), SQLITE_OK) << sql;
  while (st && sqlite3_step(st) == SQLITE_ROW) {
    for (int c = 0; c < sqlite3_column_count(st); ++c) {
      const unsigned char* t = sqlite3_column_text(st, c);
      out += t ? reinterpret_cast<const char*>(t) : "NULL";
      out += '|';
    }
    out += '\n';
  }
  sqlite3_finalize(st);
  sqlite3_close(h);
  return out;
}

/// The one integer of `sql`, or -1.
inline long long SqlInt(const std::filesystem::path& db, const std::string& sql) {
  const std::string t = SqlText(db, sql);
  return t.empty() ? -1 : std::stoll(t);
}

}  // namespace graspx::test
