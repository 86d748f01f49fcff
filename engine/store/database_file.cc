#include "engine/store/database_file.h"

#include <sqlite3.h>

#include <filesystem>
#include <memory>
#include <system_error>

namespace bdx {

namespace fs = std::filesystem;

namespace {

void RemoveWithSidecars(const std::string& path) {
  std::error_code ec;
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) fs::remove(path + suffix, ec);
}

// Rollback-journal mode and VACUUM: the WAL is already checkpointed when the last connection
// closed; this leaves one compact file.
Status Finalise(const std::string& path) {
  sqlite3* raw = nullptr;
  int rc = sqlite3_open_v2(path.c_str(), &raw, SQLITE_OPEN_READWRITE, nullptr);
  if (rc == SQLITE_OK) {
    rc = sqlite3_exec(raw, "PRAGMA journal_mode = DELETE; VACUUM;", nullptr, nullptr, nullptr);
  }
  const std::string message = raw ? sqlite3_errmsg(raw) : sqlite3_errstr(rc);
  sqlite3_close(raw);
  if (rc != SQLITE_OK) return Status::IoError("cannot finalise " + path + ": " + message);
  return Status::Ok();
}

}  // namespace

Status WriteDatabaseFile(const std::string& path, bool replace, PartialFile partial,
                         const std::function<Status(Database*)>& fill) {
  if (path.empty()) return Status::InvalidArgument("output path is empty");
  std::error_code ec;
  if (fs::exists(path, ec) && !replace) {
    return Status::FailedPrecondition(path + " exists; pass --force to replace it");
  }
  const std::string tmp = path + ".building";
  if (partial == PartialFile::kDiscard) RemoveWithSidecars(tmp);
  Status s;
  {
    std::unique_ptr<Database> db;
    s = Database::Open(tmp, DatabaseOptions(), &db);
    if (s.ok()) s = fill(db.get());
  }  // closing the last connection checkpoints the WAL into the main file
  if (s.ok()) s = Finalise(tmp);
  if (!s.ok()) {
    if (partial == PartialFile::kDiscard) RemoveWithSidecars(tmp);
    return s;
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    RemoveWithSidecars(tmp);
    return Status::IoError("cannot rename " + tmp + " to " + path + ": " + ec.message());
  }
  for (const char* suffix : {"-wal", "-shm"}) fs::remove(path + suffix, ec);
  return Status::Ok();
}

}  // namespace bdx
