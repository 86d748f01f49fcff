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

constexpr const char* kBuildColumns =
    "b.id, b.version, b.simulator_version, b.simulator_params_json, b.calibration_json, "
    "b.spec_json, b.created_utc, b.updated_utc, b.state, b.active, b.error, "
    "g.designation, g.num_balls, g.ball_diameter_mm, g.pitch_diameter_mm, "
    "g.contact_angle_rad, g.bore_mm, g.outside_diameter_mm, g.width_mm, "
    "(SELECT count(*) FROM operating_conditions c WHERE c.build_id = b.id), "
    "(SELECT count(*) FROM rows r JOIN operating_conditions c ON r.condition_id = c.id "
    " WHERE c.build_id = b.id), "
    "b.shard_index, b.shard_count, b.rows_checksum, b.description "
    "FROM builds b JOIN bearings g ON b.bearing_id = g.id ";

void ReadBuildRow(const Stmt& st, BuildInfo* out) {
  out->id = st.Int(0);
  out->version = st.Text(1);
  out->simulator_version = st.Text(2);
  out->simulator_params_json = st.Text(3);
  out->calibration_json = st.Text(4);
  out->spec_json = st.Text(5);
  out->created_utc = st.Text(6);
  out->updated_utc = st.Text(7);
  if (!BuildStateFromString(st.Text(8), &out->state)) out->state = BuildState::kFailed;
  out->active = st.Int(9) != 0;
  out->error = st.Text(10);
  out->bearing.designation = st.Text(11);
  out->bearing.num_balls = static_cast<int>(st.Int(12));
  out->bearing.ball_diameter_mm = st.Real(13);
  out->bearing.pitch_diameter_mm = st.Real(14);
  out->bearing.contact_angle_rad = st.Real(15);
  out->bearing.bore_mm = st.Real(16);
  out->bearing.outside_diameter_mm = st.Real(17);
  out->bearing.width_mm = st.Real(18);
  out->condition_count = st.Int(19);
  out->row_count = st.Int(20);
  out->shard_index = static_cast<int>(st.Int(21));
  out->shard_count = static_cast<int>(st.Int(22));
  out->rows_checksum = st.Text(23);
  out->description = st.Text(24);
}

constexpr const char* kJobColumns =
    "id, spec_json, state, progress_done, progress_total, error, build_id, created_utc, "
    "updated_utc FROM jobs ";

void ReadJobRow(const Stmt& st, JobRecord* out) {
  out->id = st.Int(0);
  out->spec_json = st.Text(1);
  if (!JobStateFromString(st.Text(2), &out->state)) out->state = JobState::kFailed;
  out->progress_done = st.Int(3);
  out->progress_total = st.Int(4);
  out->error = st.Text(5);
  out->build_id = st.IsNull(6) ? 0 : st.Int(6);
  out->created_utc = st.Text(7);
  out->updated_utc = st.Text(8);
}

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

Status Database::CreateBuild(const NewBuild& build, int64_t* build_id) {
  std::string error;
  if (build.version.empty()) return Status::InvalidArgument("build version is empty");
  if (build.shard_count < 1 || build.shard_index < 0 || build.shard_index >= build.shard_count) {
    return Status::InvalidArgument("shard_index must be in [0, shard_count), got " +
                                   std::to_string(build.shard_index) + " of " +
                                   std::to_string(build.shard_count));
  }
  if (!build.bearing.IsValid(&error)) return Status::InvalidArgument("bearing: " + error);
  if (build.bearing.designation.empty()) {
    return Status::InvalidArgument("bearing.designation is empty");
  }
  if (!build.range_table.IsValid(&error)) return Status::InvalidArgument(error);

  std::lock_guard<std::mutex> lock(mu_);
  Transaction tx(db_);
  BDX_RETURN_IF_ERROR(tx.status());
  {
    Stmt dup(db_, "SELECT 1 FROM builds WHERE version = ?");
    dup.Bind(1, build.version);
    bool row = false;
    BDX_RETURN_IF_ERROR(dup.Step(&row, "looking up build version"));
    if (row) {
      return Status::InvalidArgument("a build with version '" + build.version + "' already exists");
    }
  }
  int64_t bearing_id = 0;
  {
    Stmt find(db_,
              "SELECT id, num_balls, ball_diameter_mm, pitch_diameter_mm, contact_angle_rad, "
              "bore_mm, outside_diameter_mm, width_mm FROM bearings WHERE designation = ?");
    find.Bind(1, build.bearing.designation);
    bool row = false;
    BDX_RETURN_IF_ERROR(find.Step(&row, "looking up bearing"));
    if (row) {
      BearingGeometry stored = build.bearing;
      stored.num_balls = static_cast<int>(find.Int(1));
      stored.ball_diameter_mm = find.Real(2);
      stored.pitch_diameter_mm = find.Real(3);
      stored.contact_angle_rad = find.Real(4);
      stored.bore_mm = find.Real(5);
      stored.outside_diameter_mm = find.Real(6);
      stored.width_mm = find.Real(7);
      if (!stored.SameGeometry(build.bearing)) {
        return Status::InvalidArgument("bearing '" + build.bearing.designation +
                                       "' is already stored with a different geometry; give a "
                                       "custom geometry its own designation");
      }
      bearing_id = find.Int(0);
    }
  }
  if (bearing_id == 0) {
    Stmt ins(db_,
             "INSERT INTO bearings (designation, num_balls, ball_diameter_mm, pitch_diameter_mm, "
             "contact_angle_rad, bore_mm, outside_diameter_mm, width_mm) "
             "VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
    const BearingGeometry& g = build.bearing;
    ins.Bind(1, g.designation);
    ins.Bind(2, g.num_balls);
    ins.Bind(3, g.ball_diameter_mm);
    ins.Bind(4, g.pitch_diameter_mm);
    ins.Bind(5, g.contact_angle_rad);
    ins.Bind(6, g.bore_mm);
    ins.Bind(7, g.outside_diameter_mm);
    ins.Bind(8, g.width_mm);
    BDX_RETURN_IF_ERROR(ins.Run("storing bearing " + g.designation));
    bearing_id = sqlite3_last_insert_rowid(db_);
  }
  const std::string now = UtcNowIso8601();
  {
    Stmt ins(db_,
             "INSERT INTO builds (version, bearing_id, simulator_version, simulator_params_json, "
             "calibration_json, spec_json, created_utc, updated_utc, state, active, "
             "shard_index, shard_count, description) "
             "VALUES (?, ?, ?, ?, ?, ?, ?, ?, 'building', 0, ?, ?, ?)");
    ins.Bind(1, build.version);
    ins.Bind(2, bearing_id);
    ins.Bind(3, build.simulator_version);
    ins.Bind(4, build.simulator_params_json);
    ins.Bind(5, build.calibration_json);
    ins.Bind(6, build.spec_json);
    ins.Bind(7, now);
    ins.Bind(8, now);
    ins.Bind(9, build.shard_index);
    ins.Bind(10, build.shard_count);
    ins.Bind(11, build.description);
    BDX_RETURN_IF_ERROR(ins.Run("creating build " + build.version));
  }
  const int64_t id = sqlite3_last_insert_rowid(db_);
  {
    Stmt ins(db_,
             "INSERT INTO range_codes (build_id, code, lower_mm, upper_mm, upper_inclusive) "
             "VALUES (?, ?, ?, ?, ?)");
    for (const RangeCode& c : build.range_table.codes()) {
      ins.Reset();
      ins.Bind(1, id);
      ins.Bind(2, c.code);
      ins.Bind(3, c.lower_mm);
      ins.Bind(4, c.upper_mm);
      ins.Bind(5, c.upper_inclusive ? 1 : 0);
      BDX_RETURN_IF_ERROR(ins.Run("storing range code " + std::to_string(c.code)));
    }
  }
  BDX_RETURN_IF_ERROR(tx.Commit());
  *build_id = id;
  return Status::Ok();
}

Status Database::AddCondition(int64_t build_id, double shaft_speed_rpm, double radial_load_n,
                              int64_t* condition_id) {
  if (!std::isfinite(shaft_speed_rpm) || shaft_speed_rpm <= 0) {
    return Status::InvalidArgument("shaft_speed_rpm must be finite and > 0");
  }
  if (!std::isfinite(radial_load_n) || radial_load_n < 0) {
    return Status::InvalidArgument("radial_load_n must be finite and >= 0");
  }
  std::lock_guard<std::mutex> lock(mu_);
  Transaction tx(db_);
  BDX_RETURN_IF_ERROR(tx.status());
  BuildInfo info;
  BDX_RETURN_IF_ERROR(GetBuildLocked(build_id, &info));
  if (info.state != BuildState::kBuilding) {
    return Status::FailedPrecondition("build " + info.version + " is " +
                                      std::string(BuildStateToString(info.state)) +
                                      "; conditions can only be added while building");
  }
  Stmt ins(db_,
           "INSERT INTO operating_conditions (build_id, shaft_speed_rpm, radial_load_n) "
           "VALUES (?, ?, ?)");
  ins.Bind(1, build_id);
  ins.Bind(2, shaft_speed_rpm);
  ins.Bind(3, radial_load_n);
  BDX_RETURN_IF_ERROR(ins.Run("adding a condition to build " + info.version));
  *condition_id = sqlite3_last_insert_rowid(db_);
  return tx.Commit();
}

Status Database::ListConditions(int64_t build_id, std::vector<ConditionInfo>* out) {
  std::lock_guard<std::mutex> lock(mu_);
  return ListConditionsLocked(build_id, out);
}

Status Database::ListConditionsLocked(int64_t build_id, std::vector<ConditionInfo>* out) {
  out->clear();
  Stmt st(db_,
          "SELECT c.id, c.shaft_speed_rpm, c.radial_load_n, "
          "(SELECT count(*) FROM rows r WHERE r.condition_id = c.id) "
          "FROM operating_conditions c WHERE c.build_id = ? "
          "ORDER BY c.shaft_speed_rpm, c.radial_load_n");
  st.Bind(1, build_id);
  return st.ForEachRow("listing conditions", [&] {
    out->push_back({st.Int(0), build_id, st.Real(1), st.Real(2), st.Int(3)});
  });
}

Status Database::InsertRows(int64_t condition_id, const std::vector<RowRecord>& rows) {
  for (size_t i = 0; i < rows.size(); ++i) {
    const RowRecord& r = rows[i];
    const auto idx = r.indices.AsArray();
    const auto env = r.envelope.AsArray();
    for (int k = 0; k < Indices::kCount; ++k) {
      if (!std::isfinite(idx[k]) || !std::isfinite(env[k])) {
        return Status::InvalidArgument("rows[" + std::to_string(i) + "] (grid_index " +
                                       std::to_string(r.grid_index) + ") has a non-finite feature");
      }
    }
    if (!std::isfinite(r.width_mm) || !std::isfinite(r.depth_mm) || r.width_mm < 0 ||
        r.depth_mm < 0) {
      return Status::InvalidArgument("rows[" + std::to_string(i) +
                                     "]: width_mm and depth_mm must be finite and >= 0");
    }
  }
  std::lock_guard<std::mutex> lock(mu_);
  Transaction tx(db_);
  BDX_RETURN_IF_ERROR(tx.status());
  int64_t build_id = 0;
  {
    Stmt st(db_, "SELECT build_id FROM operating_conditions WHERE id = ?");
    st.Bind(1, condition_id);
    bool row = false;
    BDX_RETURN_IF_ERROR(st.Step(&row, "looking up condition"));
    if (!row) return Status::NotFound("condition " + std::to_string(condition_id));
    build_id = st.Int(0);
  }
  BuildInfo info;
  BDX_RETURN_IF_ERROR(GetBuildLocked(build_id, &info));
  if (info.state != BuildState::kBuilding) {
    return Status::FailedPrecondition("build " + info.version + " is " +
                                      std::string(BuildStateToString(info.state)) +
                                      "; rows can only be added while building");
  }
  RangeTable table;
  BDX_RETURN_IF_ERROR(ReadRangeTableLocked(build_id, &table));
  Stmt ins(db_,
           "INSERT INTO rows (condition_id, grid_index, location, width_mm, depth_mm, "
           "range_code, seed, impulse_factor, margin_factor, mean_frequency, "
           "spectral_skewness, spectral_kurtosis, rms_ratio, env_bpfo, env_bpfi, "
           "env_bpfi_sidebands, env_bsf2, env_ftf, env_shaft) "
           "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  BDX_RETURN_IF_ERROR(ins.status());
  for (size_t i = 0; i < rows.size(); ++i) {
    const RowRecord& r = rows[i];
    RangeCode rc;
    if (!table.Find(r.range_code, &rc).ok()) {
      return Status::InvalidArgument("rows[" + std::to_string(i) + "]: range_code " +
                                     std::to_string(r.range_code) +
                                     " is not in the build's range table");
    }
    ins.Reset();
    ins.Bind(1, condition_id);
    ins.Bind(2, r.grid_index);
    ins.Bind(3, LocationToString(r.location));
    ins.Bind(4, r.width_mm);
    ins.Bind(5, r.depth_mm);
    ins.Bind(6, r.range_code);
    ins.Bind(7, static_cast<int64_t>(r.seed));  // bit pattern kept; read back as uint64
    const auto idx = r.indices.AsArray();
    const auto env = r.envelope.AsArray();
    for (int k = 0; k < Indices::kCount; ++k) ins.Bind(8 + k, idx[k]);
    for (int k = 0; k < EnvelopeEvidence::kCount; ++k) ins.Bind(14 + k, env[k]);
    BDX_RETURN_IF_ERROR(ins.Run("inserting rows[" + std::to_string(i) + "] (grid_index " +
                                std::to_string(r.grid_index) + ")"));
  }
  {
    Stmt touch(db_, "UPDATE builds SET updated_utc = ? WHERE id = ?");
    touch.Bind(1, UtcNowIso8601());
    touch.Bind(2, build_id);
    BDX_RETURN_IF_ERROR(touch.Run("updating build"));
  }
  return tx.Commit();
}

Status Database::ReadRows(int64_t condition_id, std::vector<RowRecord>* out) {
  std::lock_guard<std::mutex> lock(mu_);
  return ReadRowsLocked(condition_id, out);
}

Status Database::ReadRowsLocked(int64_t condition_id, std::vector<RowRecord>* out) {
  out->clear();
  Stmt st(db_,
          "SELECT grid_index, location, width_mm, depth_mm, range_code, seed, impulse_factor, "
          "margin_factor, mean_frequency, spectral_skewness, spectral_kurtosis, rms_ratio, "
          "env_bpfo, env_bpfi, env_bpfi_sidebands, env_bsf2, env_ftf, env_shaft "
          "FROM rows WHERE condition_id = ? ORDER BY grid_index");
  st.Bind(1, condition_id);
  return st.ForEachRow("reading rows", [&] {
    RowRecord r;
    r.grid_index = st.Int(0);
    if (!LocationFromString(st.Text(1), &r.location)) {
      return Status::Corruption("row with unknown location '" + st.Text(1) + "'");
    }
    r.width_mm = st.Real(2);
    r.depth_mm = st.Real(3);
    r.range_code = static_cast<int>(st.Int(4));
    r.seed = static_cast<uint64_t>(st.Int(5));
    Indices& x = r.indices;
    x.impulse_factor = st.Real(6);
    x.margin_factor = st.Real(7);
    x.mean_frequency = st.Real(8);
    x.spectral_skewness = st.Real(9);
    x.spectral_kurtosis = st.Real(10);
    x.rms_ratio = st.Real(11);
    EnvelopeEvidence& e = r.envelope;
    e.bpfo = st.Real(12);
    e.bpfi = st.Real(13);
    e.bpfi_sidebands = st.Real(14);
    e.bsf2 = st.Real(15);
    e.ftf = st.Real(16);
    e.shaft = st.Real(17);
    out->push_back(r);
    return Status::Ok();
  });
}

Status Database::ListGridIndices(int64_t condition_id, std::vector<int64_t>* out) {
  std::lock_guard<std::mutex> lock(mu_);
  out->clear();
  Stmt st(db_, "SELECT grid_index FROM rows WHERE condition_id = ? ORDER BY grid_index");
  st.Bind(1, condition_id);
  return st.ForEachRow("listing grid indices", [&] { out->push_back(st.Int(0)); });
}

Status Database::CompleteAndActivate(int64_t build_id) {
  std::lock_guard<std::mutex> lock(mu_);
  return CompleteLocked(build_id, /*activate=*/true);
}

Status Database::Complete(int64_t build_id) {
  std::lock_guard<std::mutex> lock(mu_);
  return CompleteLocked(build_id, /*activate=*/false);
}

Status Database::CompleteLocked(int64_t build_id, bool activate) {
  Transaction tx(db_);
  BDX_RETURN_IF_ERROR(tx.status());
  BuildInfo info;
  BDX_RETURN_IF_ERROR(GetBuildLocked(build_id, &info));
  if (info.state != BuildState::kBuilding && info.state != BuildState::kComplete) {
    return Status::FailedPrecondition("build " + info.version + " is " +
                                      std::string(BuildStateToString(info.state)) +
                                      " and cannot be completed");
  }
  if (info.row_count == 0 && info.shard_count == 1) {  // a shard of a small grid may be empty
    return Status::FailedPrecondition("build " + info.version + " has no rows");
  }
  const std::string now = UtcNowIso8601();
  if (info.state == BuildState::kBuilding) {
    // Sealed in the same transaction as the state change: a complete build always has one.
    std::string checksum;
    BDX_RETURN_IF_ERROR(ComputeRowsChecksumLocked(build_id, &checksum));
    Stmt done(db_,
              "UPDATE builds SET state = 'complete', rows_checksum = ?, updated_utc = ? "
              "WHERE id = ?");
    done.Bind(1, checksum);
    done.Bind(2, now);
    done.Bind(3, build_id);
    BDX_RETURN_IF_ERROR(done.Run("completing build " + info.version));
  }
  if (!activate || info.shard_count > 1) return tx.Commit();  // a shard is never served
  Stmt off(db_,
           "UPDATE builds SET active = 0, updated_utc = ? WHERE active = 1 AND bearing_id = "
           "(SELECT bearing_id FROM builds WHERE id = ?) AND id <> ?");
  off.Bind(1, now);
  off.Bind(2, build_id);
  off.Bind(3, build_id);
  BDX_RETURN_IF_ERROR(off.Run("deactivating the previous build"));
  Stmt on(db_, "UPDATE builds SET active = 1, updated_utc = ? WHERE id = ?");
  on.Bind(1, now);
  on.Bind(2, build_id);
  BDX_RETURN_IF_ERROR(on.Run("activating build " + info.version));
  return tx.Commit();
}

Status Database::Activate(int64_t build_id) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    BuildInfo info;
    BDX_RETURN_IF_ERROR(GetBuildLocked(build_id, &info));
    if (info.state != BuildState::kComplete) {
      return Status::FailedPrecondition("build " + info.version + " is " +
                                        std::string(BuildStateToString(info.state)) +
                                        "; only a complete build can be activated");
    }
    if (info.shard_count > 1) {
      return Status::FailedPrecondition("build " + info.version +
                                        " is a shard; merge the shards (bdxtool merge-shards) and "
                                        "activate the merged build");
    }
  }
  // Complete builds are never modified again, so the check above cannot go stale.
  return CompleteAndActivate(build_id);
}

Status Database::FinishBuild(int64_t build_id, BuildState state, const std::string& error) {
  if (state != BuildState::kFailed && state != BuildState::kCancelled) {
    return Status::InvalidArgument("FinishBuild takes failed or cancelled, not " +
                                   std::string(BuildStateToString(state)));
  }
  std::lock_guard<std::mutex> lock(mu_);
  Transaction tx(db_);
  BDX_RETURN_IF_ERROR(tx.status());
  BuildInfo info;
  BDX_RETURN_IF_ERROR(GetBuildLocked(build_id, &info));
  if (info.state != BuildState::kBuilding) {
    return Status::FailedPrecondition("build " + info.version + " is already " +
                                      std::string(BuildStateToString(info.state)));
  }
  Stmt st(db_, "UPDATE builds SET state = ?, error = ?, updated_utc = ? WHERE id = ?");
  st.Bind(1, BuildStateToString(state));
  st.Bind(2, error);
  st.Bind(3, UtcNowIso8601());
  st.Bind(4, build_id);
  BDX_RETURN_IF_ERROR(st.Run("ending build " + info.version));
  return tx.Commit();
}

Status Database::GetBuildLocked(int64_t build_id, BuildInfo* out) {
  Stmt st(db_, (std::string("SELECT ") + kBuildColumns + "WHERE b.id = ?").c_str());
  st.Bind(1, build_id);
  bool row = false;
  BDX_RETURN_IF_ERROR(st.Step(&row, "reading build"));
  if (!row) return Status::NotFound("build id " + std::to_string(build_id) + " does not exist");
  ReadBuildRow(st, out);
  return Status::Ok();
}

Status Database::GetBuild(int64_t build_id, BuildInfo* out) {
  std::lock_guard<std::mutex> lock(mu_);
  return GetBuildLocked(build_id, out);
}

Status Database::GetBuildByVersion(const std::string& version, BuildInfo* out) {
  std::lock_guard<std::mutex> lock(mu_);
  Stmt st(db_, (std::string("SELECT ") + kBuildColumns + "WHERE b.version = ?").c_str());
  st.Bind(1, version);
  bool row = false;
  BDX_RETURN_IF_ERROR(st.Step(&row, "reading build"));
  if (row) {
    ReadBuildRow(st, out);
    return Status::Ok();
  }
  std::string known;
  Stmt all(db_, "SELECT version FROM builds ORDER BY id DESC LIMIT 20");
  BDX_RETURN_IF_ERROR(all.ForEachRow("listing builds", [&] {
    known += known.empty() ? "" : ", ";
    known += all.Text(0);
  }));
  return Status::NotFound("database version '" + version + "' does not exist (known: " +
                          (known.empty() ? std::string("none") : known) + ")");
}

Status Database::GetActiveBuild(const std::string& designation, BuildInfo* out) {
  const std::string d = designation.empty() ? "6205-2RS" : designation;
  std::lock_guard<std::mutex> lock(mu_);
  Stmt st(db_, (std::string("SELECT ") + kBuildColumns +
                "WHERE b.active = 1 AND g.designation = ? COLLATE NOCASE")
                   .c_str());
  st.Bind(1, d);
  bool row = false;
  BDX_RETURN_IF_ERROR(st.Step(&row, "reading the active build"));
  if (!row) return Status::FailedPrecondition("bearing " + d + " has no active build");
  ReadBuildRow(st, out);
  return Status::Ok();
}

Status Database::ListBuilds(std::vector<BuildInfo>* out) {
  std::lock_guard<std::mutex> lock(mu_);
  out->clear();
  Stmt st(db_, (std::string("SELECT ") + kBuildColumns + "ORDER BY b.id DESC").c_str());
  return st.ForEachRow("listing builds", [&] { ReadBuildRow(st, &out->emplace_back()); });
}

Status Database::ReadRangeTableLocked(int64_t build_id, RangeTable* out) {
  Stmt st(db_,
          "SELECT code, lower_mm, upper_mm, upper_inclusive FROM range_codes "
          "WHERE build_id = ? ORDER BY code");
  st.Bind(1, build_id);
  std::vector<RangeCode> codes;
  BDX_RETURN_IF_ERROR(st.ForEachRow("reading range codes", [&] {
    codes.push_back({static_cast<int>(st.Int(0)), st.Real(1), st.Real(2), st.Int(3) != 0});
  }));
  *out = RangeTable(std::move(codes));
  std::string error;
  if (!out->IsValid(&error)) {
    return Status::Corruption("build id " + std::to_string(build_id) + ": " + error);
  }
  return Status::Ok();
}

Status Database::ReadRangeTable(int64_t build_id, RangeTable* out) {
  std::lock_guard<std::mutex> lock(mu_);
  return ReadRangeTableLocked(build_id, out);
}

// ---- Jobs -----------------------------------------------------------------------------------

Status Database::CreateJob(const std::string& spec_json, int64_t* job_id) {
  std::lock_guard<std::mutex> lock(mu_);
  Transaction tx(db_);
  BDX_RETURN_IF_ERROR(tx.status());
  const std::string now = UtcNowIso8601();
  Stmt st(db_,
          "INSERT INTO jobs (spec_json, state, created_utc, updated_utc) "
          "VALUES (?, 'queued', ?, ?)");
  st.Bind(1, spec_json);
  st.Bind(2, now);
  st.Bind(3, now);
  BDX_RETURN_IF_ERROR(st.Run("creating a job"));
  *job_id = sqlite3_last_insert_rowid(db_);
  return tx.Commit();
}

Status Database::UpdateJob(int64_t job_id, JobState state, int64_t progress_done,
                           int64_t progress_total, const std::string& error) {
  if (progress_done < 0 || progress_total < 0) {
    return Status::InvalidArgument("job progress must be >= 0");
  }
  std::lock_guard<std::mutex> lock(mu_);
  Transaction tx(db_);
  BDX_RETURN_IF_ERROR(tx.status());
  Stmt st(db_,
          "UPDATE jobs SET state = ?, progress_done = ?, progress_total = ?, error = ?, "
          "updated_utc = ? WHERE id = ?");
  st.Bind(1, JobStateToString(state));
  st.Bind(2, progress_done);
  st.Bind(3, progress_total);
  st.Bind(4, error);
  st.Bind(5, UtcNowIso8601());
  st.Bind(6, job_id);
  BDX_RETURN_IF_ERROR(st.Run("updating job"));
  if (sqlite3_changes(db_) == 0) {
    return Status::NotFound("job " + std::to_string(job_id) + " does not exist");
  }
  return tx.Commit();
}

Status Database::SetJobBuild(int64_t job_id, int64_t build_id) {
  std::lock_guard<std::mutex> lock(mu_);
  Transaction tx(db_);
  BDX_RETURN_IF_ERROR(tx.status());
  Stmt st(db_, "UPDATE jobs SET build_id = ?, updated_utc = ? WHERE id = ?");
  st.Bind(1, build_id);
  st.Bind(2, UtcNowIso8601());
  st.Bind(3, job_id);
  BDX_RETURN_IF_ERROR(st.Run("linking job to build"));
  if (sqlite3_changes(db_) == 0) {
    return Status::NotFound("job " + std::to_string(job_id) + " does not exist");
  }
  return tx.Commit();
}

Status Database::GetJob(int64_t job_id, JobRecord* out) {
  std::lock_guard<std::mutex> lock(mu_);
  Stmt st(db_, (std::string("SELECT ") + kJobColumns + "WHERE id = ?").c_str());
  st.Bind(1, job_id);
  bool row = false;
  BDX_RETURN_IF_ERROR(st.Step(&row, "reading job"));
  if (!row) return Status::NotFound("job " + std::to_string(job_id) + " does not exist");
  ReadJobRow(st, out);
  return Status::Ok();
}

Status Database::ListJobs(std::vector<JobRecord>* out) {
  std::lock_guard<std::mutex> lock(mu_);
  out->clear();
  Stmt st(db_, (std::string("SELECT ") + kJobColumns + "ORDER BY id DESC").c_str());
  return st.ForEachRow("listing jobs", [&] { ReadJobRow(st, &out->emplace_back()); });
}

}  // namespace bdx
