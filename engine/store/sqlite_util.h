// Thin RAII helpers over the SQLite C API and the mapping of SQLite errors to Status.
// Internal to engine/store.
#ifndef BEARINGDX_ENGINE_STORE_SQLITE_UTIL_H_
#define BEARINGDX_ENGINE_STORE_SQLITE_UTIL_H_

#include <sqlite3.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>

#include "engine/core/status.h"

namespace bdx::internal {

// Maps an SQLite result code to a Status: CORRUPT/NOTADB → Corruption, CONSTRAINT →
// InvalidArgument, BUSY/LOCKED → ResourceExhausted, CANTOPEN/IOERR/FULL/READONLY/PERM →
// IoError, anything else → Internal. `what` says what was being done.
Status SqliteError(sqlite3* db, int rc, std::string_view what);

// Runs one or more statements without results.
Status Exec(sqlite3* db, const char* sql, std::string_view what);

// A prepared statement; finalized on destruction.
class Stmt {
 public:
  Stmt(sqlite3* db, const char* sql);
  ~Stmt();
  Stmt(const Stmt&) = delete;
  Stmt& operator=(const Stmt&) = delete;

  // The prepare result; check before use.
  const Status& status() const { return status_; }

  // Binders, 1-based like SQLite.
  void Bind(int i, int64_t v) { sqlite3_bind_int64(stmt_, i, v); }
  void Bind(int i, int v) { sqlite3_bind_int64(stmt_, i, v); }
  void Bind(int i, double v) { sqlite3_bind_double(stmt_, i, v); }
  void Bind(int i, std::string_view v) {
    sqlite3_bind_text(stmt_, i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
  }
  void BindNull(int i) { sqlite3_bind_null(stmt_, i); }

  // Steps once. *row = true when a result row is available.
  Status Step(bool* row, std::string_view what);
  // Steps to completion (statements without results).
  Status Run(std::string_view what);
  // Steps to completion, calling per_row() on each result row. per_row returns void, or a
  // Status whose failure stops the walk and is returned.
  template <typename F>
  Status ForEachRow(std::string_view what, F&& per_row) {
    for (;;) {
      bool row = false;
      BDX_RETURN_IF_ERROR(Step(&row, what));
      if (!row) return Status::Ok();
      if constexpr (std::is_void_v<std::invoke_result_t<F&>>) {
        per_row();
      } else {
        BDX_RETURN_IF_ERROR(per_row());
      }
    }
  }
  // Ready for re-execution with new bindings.
  void Reset() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }

  int64_t Int(int col) const { return sqlite3_column_int64(stmt_, col); }
  double Real(int col) const { return sqlite3_column_double(stmt_, col); }
  std::string Text(int col) const;
  bool IsNull(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
  Status status_;
};

// BEGIN IMMEDIATE ... COMMIT, rolled back on destruction unless Commit succeeded.
class Transaction {
 public:
  explicit Transaction(sqlite3* db);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  const Status& status() const { return status_; }
  Status Commit();

 private:
  sqlite3* db_;
  Status status_;
  bool open_ = false;
};

}  // namespace bdx::internal

#endif  // BEARINGDX_ENGINE_STORE_SQLITE_UTIL_H_
