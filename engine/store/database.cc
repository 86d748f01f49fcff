#include "engine/store/database.h"

#include <spdlog/spdlog.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <system_error>

#include "engine/store/migrations.h"
#include "engine/store/sqlite_util.h"

namespace bdx {

using internal::Exec;
using internal::SqliteError;
using internal::Stmt;
using internal::Transaction;

namespace {

// Closes the handle when an Open fails half-way.
struct HandleCloser {
  sqlite3* db;
  ~HandleCloser() {
    if (db != nullptr) sqlite3_close_v2(db);
  }
};

// True when this process may create files in the folder holding `path`.
bool FolderWritable(const std::string& path) {
  std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (dir.empty()) dir = ".";
  return access(dir.c_str(), W_OK) == 0;
}

// `path` for an SQLite URI: '%', '?' and '#' percent-encoded.
std::string UriEscape(const std::string& path) {
  std::string out;
  for (char c : path) {
    if (c == '%' || c == '?' || c == '#') {
      char hex[4];
      std::snprintf(hex, sizeof hex, "%%%02X", static_cast<unsigned char>(c));
      out += hex;
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace

std::string ShardVersionSuffix(int shard_index, int shard_count) {
  return ".shard-" + std::to_string(shard_index) + "-of-" + std::to_string(shard_count);
}

std::string UtcNowIso8601() {
  std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

bool DatabaseOptions::IsValid(std::string* error) const {
  if (busy_timeout_ms < 0) {
    *error = "busy_timeout_ms must be >= 0, got " + std::to_string(busy_timeout_ms);
    return false;
  }
  return true;
}

std::string_view BuildStateToString(BuildState s) {
  switch (s) {
    case BuildState::kBuilding:
      return "building";
    case BuildState::kComplete:
      return "complete";
    case BuildState::kFailed:
      return "failed";
    case BuildState::kCancelled:
      return "cancelled";
  }
  return "failed";
}

bool BuildStateFromString(std::string_view s, BuildState* out) {
  for (BuildState v : {BuildState::kBuilding, BuildState::kComplete, BuildState::kFailed,
                       BuildState::kCancelled}) {
    if (s == BuildStateToString(v)) {
      *out = v;
      return true;
    }
  }
  return false;
}

std::string_view JobStateToString(JobState s) {
  switch (s) {
    case JobState::kQueued:
      return "queued";
    case JobState::kRunning:
      return "running";
    case JobState::kSucceeded:
      return "succeeded";
    case JobState::kFailed:
      return "failed";
    case JobState::kCancelled:
      return "cancelled";
  }
  return "failed";
}

bool JobStateFromString(std::string_view s, JobState* out) {
  for (JobState v : {JobState::kQueued, JobState::kRunning, JobState::kSucceeded, JobState::kFailed,
                     JobState::kCancelled}) {
    if (s == JobStateToString(v)) {
      *out = v;
      return true;
    }
  }
  return false;
}

int Database::LatestSchemaVersion() {
  return static_cast<int>(internal::EmbeddedMigrations().size());
}

Database::Database(sqlite3* db, std::string path, int version)
    : db_(db), path_(std::move(path)), schema_version_(version) {}

Database::~Database() { sqlite3_close_v2(db_); }

Status Database::Open(const std::string& path, const DatabaseOptions& options,
                      std::unique_ptr<Database>* out) {
  std::string error;
  if (!options.IsValid(&error)) return Status::InvalidArgument("DatabaseOptions: " + error);
  if (path.empty()) return Status::InvalidArgument("database path is empty");
  BDX_RETURN_IF_ERROR(internal::CheckMigrationNumbering());

  std::error_code ec;
  const bool exists = std::filesystem::exists(path, ec);
  if (exists && std::filesystem::is_directory(path, ec)) {
    return Status::InvalidArgument("database path " + path + " is a directory");
  }
  if (!exists && (!options.create_if_missing || options.read_only)) {
    return Status::NotFound("database file " + path + " does not exist");
  }

  int flags = SQLITE_OPEN_FULLMUTEX;
  flags |= options.read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE;
  if (!options.read_only && options.create_if_missing) flags |= SQLITE_OPEN_CREATE;
  // A WAL-mode reader needs the -shm file, which SQLite creates beside the database. In a
  // folder we may not write to and without one, the file can only be read as immutable.
  std::string target = path;
  if (options.read_only && !FolderWritable(path) && !std::filesystem::exists(path + "-shm", ec)) {
    flags |= SQLITE_OPEN_URI;
    target = "file:" + UriEscape(std::filesystem::absolute(path, ec).string()) + "?immutable=1";
    spdlog::warn(
        "database {}: its folder is read-only, so it is read as immutable: a build activated "
        "in the file later is seen only after a restart",
        path);
  }
  sqlite3* raw = nullptr;
  int rc = sqlite3_open_v2(target.c_str(), &raw, flags, nullptr);
  HandleCloser closer{raw};
  if (rc != SQLITE_OK) return SqliteError(raw, rc, "opening database " + path);
  sqlite3_extended_result_codes(raw, 1);
  sqlite3_busy_timeout(raw, options.busy_timeout_ms);

  // Everything up to the version check only reads, so a file we refuse is left untouched.
  int64_t objects = 0;
  {
    Stmt probe(raw, "SELECT count(*) FROM sqlite_master");
    bool row = false;
    Status s = probe.status().ok() ? probe.Step(&row, "reading " + path) : probe.status();
    if (!s.ok()) {
      if (s.code() == Status::Code::kCorruption || s.code() == Status::Code::kInternal) {
        return Status::Corruption("database file " + path + " is not a valid SQLite database (" +
                                  s.message() + ")");
      }
      return s;
    }
    objects = row ? probe.Int(0) : 0;
  }
  if (options.verify_on_open && objects > 0) {
    Stmt check(raw, "PRAGMA quick_check(1)");
    bool row = false;
    Status s = check.status().ok() ? check.Step(&row, "checking " + path) : check.status();
    if (!s.ok()) {
      return Status::Corruption("database file " + path + " is damaged (" + s.message() + ")");
    }
    const std::string verdict = row ? check.Text(0) : "no result";
    if (verdict != "ok") {
      return Status::Corruption("database file " + path + " is damaged: " + verdict);
    }
  }
  int version = 0;
  {
    Stmt st(raw, "PRAGMA user_version");
    bool row = false;
    BDX_RETURN_IF_ERROR(st.Step(&row, "reading the schema version of " + path));
    version = row ? static_cast<int>(st.Int(0)) : 0;
  }
  const int latest = LatestSchemaVersion();
  if (version > latest) {
    return Status::FailedPrecondition(
        "database " + path + " has schema version " + std::to_string(version) +
        ", newer than version " + std::to_string(latest) +
        " that this binary knows; it was not modified (use a newer bearingdx)");
  }
  if (version < 0) {
    return Status::Corruption("database " + path + " has a negative schema version " +
                              std::to_string(version));
  }
  if (version == 0 && objects > 0) {
    return Status::Corruption("database file " + path +
                              " is an SQLite database but not a bearingdx one (schema version 0 "
                              "with " +
                              std::to_string(objects) + " objects); not modified");
  }
  if (options.read_only) {
    if (version < latest) {
      return Status::FailedPrecondition("database " + path + " has schema version " +
                                        std::to_string(version) + " but this binary needs " +
                                        std::to_string(latest) +
                                        "; open it read-write once to migrate it");
    }
  } else {
    {
      Stmt wal(raw, "PRAGMA journal_mode = WAL");
      bool row = false;
      BDX_RETURN_IF_ERROR(wal.Step(&row, "switching " + path + " to WAL mode"));
      if (!row || wal.Text(0) != "wal") {
        spdlog::warn("database {}: WAL mode unavailable, journal mode is {}", path,
                     row ? wal.Text(0) : std::string("unknown"));
      }
    }
    // NORMAL is durable across application crashes in WAL mode (only an OS crash can lose the
    // last transactions, never corrupt the file).
    BDX_RETURN_IF_ERROR(Exec(raw, "PRAGMA synchronous = NORMAL", "configuring " + path));
    const int before = version;
    BDX_RETURN_IF_ERROR(internal::ApplyMigrations(raw, path, &version));
    if (version != before) {
      spdlog::info("database {}: migrated schema from version {} to {}", path, before, version);
    }
  }
  BDX_RETURN_IF_ERROR(Exec(raw, "PRAGMA foreign_keys = ON", "configuring " + path));

  closer.db = nullptr;
  std::unique_ptr<Database> opened(new Database(raw, path, version));
  if (!options.read_only) BDX_RETURN_IF_ERROR(opened->SealUnsealedBuilds());
  *out = std::move(opened);
  return Status::Ok();
}

// ---- Builds ---------------------------------------------------------------------------------

}  // namespace bdx
