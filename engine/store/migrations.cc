#include "engine/store/migrations.h"

#include <cstdlib>
#include <string>

#include "engine/store/database.h"
#include "engine/store/sqlite_util.h"

namespace bdx::internal {
namespace {

Status ReadUserVersion(sqlite3* db, int* version) {
  Stmt st(db, "PRAGMA user_version");
  bool row = false;
  BDX_RETURN_IF_ERROR(st.Step(&row, "reading the schema version"));
  *version = row ? static_cast<int>(st.Int(0)) : 0;
  return Status::Ok();
}

}  // namespace

Status CheckMigrationNumbering() {
  const auto& all = EmbeddedMigrations();
  for (size_t i = 0; i < all.size(); ++i) {
    const std::string name = all[i].name;
    const int number = std::atoi(name.substr(0, 4).c_str());
    if (name.size() < 6 || name[4] != '_' || number != static_cast<int>(i) + 1) {
      return Status::Internal("embedded migration " + name + " is out of sequence: expected " +
                              std::to_string(i + 1) + " (names must be NNNN_description)");
    }
  }
  return Status::Ok();
}

Status ApplyMigrations(sqlite3* db, const std::string& path, int* version) {
  BDX_RETURN_IF_ERROR(CheckMigrationNumbering());
  const auto& all = EmbeddedMigrations();
  for (size_t i = 0; i < all.size(); ++i) {
    const int target = static_cast<int>(i) + 1;
    if (*version >= target) continue;
    Transaction tx(db);
    BDX_RETURN_IF_ERROR(tx.status());
    // Another process may have migrated between our read and our lock.
    int now = 0;
    BDX_RETURN_IF_ERROR(ReadUserVersion(db, &now));
    if (now >= target) {
      *version = now;
      continue;
    }
    const std::string what = "applying migration " + std::string(all[i].name) + " to " + path;
    BDX_RETURN_IF_ERROR(Exec(db, all[i].sql, what));
    {
      Stmt ins(db, "INSERT INTO schema_migrations (version, name, applied_utc) VALUES (?, ?, ?)");
      ins.Bind(1, target);
      ins.Bind(2, std::string_view(all[i].name));
      ins.Bind(3, UtcNowIso8601());
      BDX_RETURN_IF_ERROR(ins.Run(what));
    }
    // PRAGMA takes no bound parameters; the value is our own integer.
    BDX_RETURN_IF_ERROR(
        Exec(db, ("PRAGMA user_version = " + std::to_string(target)).c_str(), what));
    BDX_RETURN_IF_ERROR(tx.Commit());
    *version = target;
  }
  return Status::Ok();
}

}  // namespace bdx::internal
