// The damage-index database: one SQLite file holding bearings, builds (complete damage-index
// databases), their operating conditions and rows, the per-build range-code tables, the
// regeneration jobs (DESIGN §1.3), and the assets' healthy baselines with their diagnosis
// history (database_assets.cc).
//
// Open applies the numbered migrations embedded in the binary (migrations/NNNN_*.sql), each
// in its own transaction, and records the schema version in PRAGMA user_version (plus a
// schema_migrations table for humans). A file whose version is newer than this binary knows
// is refused and left untouched. Every write is a transaction; WAL mode; a busy timeout.
//
// Thread-safety: a Database may be shared by threads; every method runs under an internal
// mutex on one connection, and each method is one transaction, so a reader never sees half a
// write. Concurrent processes are serialised by SQLite's locking (busy timeout below).
#ifndef BEARINGDX_ENGINE_STORE_DATABASE_H_
#define BEARINGDX_ENGINE_STORE_DATABASE_H_

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "engine/core/asset_baseline.h"
#include "engine/core/bearing.h"
#include "engine/core/location.h"
#include "engine/core/range_table.h"
#include "engine/core/signature.h"
#include "engine/core/status.h"

struct sqlite3;

namespace bdx {

struct DatabaseOptions {
  // Create the file (and apply every migration) when it does not exist. When false a missing
  // file is NotFound.
  bool create_if_missing = true;
  // Open read-only: no migrations are applied; a file whose schema is older than this binary
  // is refused with FailedPrecondition (it would need migrating).
  bool read_only = false;
  // How long a statement waits for another process's lock before giving up, ms.
  int busy_timeout_ms = 5000;
  // Run PRAGMA quick_check at open so a truncated or damaged file is reported as Corruption
  // at once rather than on some later query. Cost is linear in the file size (ms for the
  // default database).
  bool verify_on_open = true;

  bool IsValid(std::string* error) const;
};

// A bearing of the catalog table (schema 5): the built-in entries and those users added.
struct BearingRecord {
  BearingGeometry geometry;  // designation and every dimension
  bool builtin = false;      // seeded by the schema (engine/core/bearing.cc), not user-added
  // Bore, outside diameter and width were not given: EstimateRingDimensions filled them.
  bool ring_dimensions_estimated = false;
  std::string added_utc;  // when a user added it (ISO 8601); empty for built-in entries
};

// Life of a build. Only a complete build may be active.
enum class BuildState { kBuilding, kComplete, kFailed, kCancelled };
// "building", "complete", "failed", "cancelled" (the spelling stored in the database).
std::string_view BuildStateToString(BuildState s);
bool BuildStateFromString(std::string_view s, BuildState* out);

// Everything a caller supplies to create a build (state starts as kBuilding, inactive).
struct NewBuild {
  std::string version;            // unique name, e.g. "6205-2RS-20261214T1130Z"; required
  BearingGeometry bearing;        // stored (or matched by designation) in the bearings table
  std::string simulator_version;  // which simulator produced the rows
  std::string simulator_params_json = "{}";  // simulator parameters (JSON object text)
  std::string calibration_json = "{}";       // calibration used (JSON object text)
  std::string spec_json = "{}";              // the generator spec (used to check a resume matches)
  RangeTable range_table = RangeTable::PaperDefault();  // stored with the build
  // A shard build holds the grid points with grid_index % shard_count == shard_index and is
  // never activated (bdxtool merge-shards joins the shards). A whole build is shard 0 of 1.
  int shard_index = 0;
  int shard_count = 1;
  std::string description;  // free text from whoever asked for the build
};

// A build as stored.
struct BuildInfo {
  int64_t id = 0;
  std::string version;
  BearingGeometry bearing;
  std::string simulator_version;
  std::string simulator_params_json;
  std::string calibration_json;
  std::string spec_json;
  std::string created_utc;  // ISO 8601, e.g. "2026-12-14T11:30:00Z"
  std::string updated_utc;
  BuildState state = BuildState::kBuilding;
  bool active = false;
  std::string error;    // why a build failed; empty otherwise
  int shard_index = 0;  // see NewBuild
  int shard_count = 1;
  int64_t condition_count = 0;
  int64_t row_count = 0;  // rows committed so far
  // RowsChecksum of the rows, sealed when the build completed; empty while building.
  std::string rows_checksum;
  std::string description;
};

// One operating condition of a build.
struct ConditionInfo {
  int64_t id = 0;
  int64_t build_id = 0;
  double shaft_speed_rpm = 0;
  double radial_load_n = 0;  // extra radial load, N (as given to the simulator)
  int64_t row_count = 0;     // rows committed for it
};

// One row: the features of one simulated (condition, location, width) point.
struct RowRecord {
  int64_t grid_index = 0;  // position in the generator's task list for this condition;
                           // unique per condition (lets a resumed build skip done points)
  Location location = Location::kNone;
  double width_mm = 0;  // 0 for healthy rows
  double depth_mm = 0;  // 0 for healthy rows
  int range_code = 0;   // from the build's range table (0 for healthy)
  uint64_t seed = 0;    // simulator noise seed used
  // Outer rows: the pit's position from the load centre, degrees (0 = 6:00 under gravity,
  // 90 = 3:00, 180 = 12:00); 0 for other rows.
  double angle_deg = 0;
  Indices indices;
  EnvelopeEvidence envelope;
};

// Regeneration jobs (the server's job manager persists them here).
enum class JobState { kQueued, kRunning, kSucceeded, kFailed, kCancelled };
// "queued", "running", "succeeded", "failed", "cancelled".
std::string_view JobStateToString(JobState s);
bool JobStateFromString(std::string_view s, JobState* out);

struct JobRecord {
  int64_t id = 0;
  std::string spec_json;  // the request as JSON object text
  JobState state = JobState::kQueued;
  int64_t progress_done = 0;   // rows done
  int64_t progress_total = 0;  // rows in the build (0 until known)
  std::string error;           // why a job failed; empty otherwise
  int64_t build_id = 0;        // the build the job writes (0 until created)
  std::string created_utc;
  std::string updated_utc;
};

// One past diagnosis of an asset (its severity trend, Database::AppendAssetHistory).
struct AssetHistoryEntry {
  int64_t id = 0;        // set by the store: ascending in the order of appending
  std::string asset_id;  // a registered asset
  std::string time_utc;  // when the answer was given, ISO 8601 with ms ("...T05:30:00.125Z")
  Location location = Location::kNone;
  int range_code = 0;
  double width_mm = 0;
  double confidence = 0;
  double rms_g = 0;              // RMS of the window's samples, g
  std::string database_version;  // the build that answered
};

class Database {
 public:
  // Opens (creating when allowed) and migrates the file at `path`.
  // Errors: InvalidArgument (options), NotFound (missing and !create_if_missing),
  // Corruption (not an SQLite file, truncated, damaged, or an SQLite file that is not a
  // bearingdx database), FailedPrecondition (schema newer than this binary: the message names
  // both versions; read-only and older), IoError (cannot open/create).
  static Status Open(const std::string& path, const DatabaseOptions& options,
                     std::unique_ptr<Database>* out);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  // The newest schema version this binary knows (number of embedded migrations).
  static int LatestSchemaVersion();
  // The file's schema version after Open.
  int schema_version() const { return schema_version_; }
  const std::string& path() const { return path_; }

  // ---- Bearings (database_bearings.cc) ---------------------------------------------------
  // Adds a user bearing. InvalidArgument naming the field for an invalid geometry or an empty
  // designation; AlreadyExists when the designation is taken (case-insensitive): a stored
  // geometry never changes, because builds refer to it.
  Status AddBearing(const BearingRecord& bearing);
  // Adds a user bearing unless its designation already holds the same geometry (a shard
  // rerun, a merge): the record, and so whether its ring dimensions were estimated, is kept.
  // InvalidArgument when the designation holds another geometry, or as AddBearing.
  Status EnsureBearing(const BearingRecord& bearing);
  // Looks a designation up, case-insensitively ("" means "6205-2RS"). NotFound listing the
  // known designations.
  Status GetBearing(std::string_view designation, BearingRecord* out);
  // Every bearing, built-in entries first, then by designation.
  Status ListBearings(std::vector<BearingRecord>* out);

  // ---- Builds ----------------------------------------------------------------------------
  // Creates a build in state building (inactive) with its range table; the bearing row is
  // reused when one with the same designation and geometry exists. InvalidArgument for an
  // empty/duplicate version, invalid bearing or range table.
  Status CreateBuild(const NewBuild& build, int64_t* build_id);
  // Adds an operating condition to a build in state building.
  Status AddCondition(int64_t build_id, double shaft_speed_rpm, double radial_load_n,
                      int64_t* condition_id);
  Status ListConditions(int64_t build_id, std::vector<ConditionInfo>* out);
  // Inserts rows of one condition in ONE transaction (all or none). The build must be in
  // state building. InvalidArgument for a non-finite feature, a duplicate grid_index or a
  // range code absent from the build's table.
  Status InsertRows(int64_t condition_id, const std::vector<RowRecord>& rows);
  // Rows of one condition, ordered by grid_index.
  Status ReadRows(int64_t condition_id, std::vector<RowRecord>* out);
  // The grid indices already committed for a condition, ascending (for resume).
  Status ListGridIndices(int64_t condition_id, std::vector<int64_t>* out);

  // Marks a building build complete, sealing its rows' checksum, and makes it the active build
  // of its bearing, in one transaction (the previous active build of that bearing is
  // deactivated). A shard build (shard_count > 1) is marked complete and stays inactive.
  Status CompleteAndActivate(int64_t build_id);
  // The same without activating it: the bearing's active build stays as it is.
  Status Complete(int64_t build_id);
  // Makes a complete build the active one of its bearing (one transaction).
  // FailedPrecondition when the build is not complete.
  Status Activate(int64_t build_id);
  // Ends a building build as failed or cancelled (never touches a complete build).
  Status FinishBuild(int64_t build_id, BuildState state, const std::string& error);
  // Deletes a build with its conditions, rows and range table; with `reclaim`, then gives the
  // space back to the file system (VACUUM, which needs free disk space of the file's size;
  // without it the pages are only free for reuse inside the file). FailedPrecondition for
  // the active build of its bearing and for a build still building (cancel its job first).
  // *bytes_reclaimed: how much the file shrank (may be null).
  Status DeleteBuild(int64_t build_id, bool reclaim, int64_t* bytes_reclaimed);
  // Moves the write-ahead log into the file and truncates it (frees the disk space the log
  // held; a full disk often has its last bytes there).
  Status CheckpointWal();
  // Recomputes a build's RowsChecksum from the file (what loading it compares with the
  // sealed one).
  Status ComputeRowsChecksum(int64_t build_id, std::string* hex);

  Status GetBuild(int64_t build_id, BuildInfo* out);
  // NotFound naming the version (and the versions that exist) when absent.
  Status GetBuildByVersion(const std::string& version, BuildInfo* out);
  // The active build of a bearing ("" means "6205-2RS"); FailedPrecondition when the bearing
  // has none.
  Status GetActiveBuild(const std::string& designation, BuildInfo* out);
  // Every build, newest first.
  Status ListBuilds(std::vector<BuildInfo>* out);
  Status ReadRangeTable(int64_t build_id, RangeTable* out);

  // ---- Assets (database_assets.cc) -------------------------------------------------------
  // How many history entries per asset AppendAssetHistory keeps by default (the newest).
  static constexpr int kAssetHistoryKeep = 1000;
  // Stores a baseline (its features and thresholds), created_utc set to now, in one
  // transaction. AlreadyExists naming the id when it is registered; InvalidArgument for an
  // empty id or AR model, or a non-finite value (naming the field).
  Status RegisterAsset(const AssetBaseline& baseline);
  // NotFound naming the id when absent.
  Status GetAsset(const std::string& asset_id, AssetBaseline* out);
  // Every asset, by id.
  Status ListAssets(std::vector<AssetBaseline>* out);
  // Appends the entries in one transaction and, in it, deletes all but the newest
  // `keep_per_asset` (≥ 1) entries of every asset they touch.
  Status AppendAssetHistory(const std::vector<AssetHistoryEntry>& entries,
                            int keep_per_asset = kAssetHistoryKeep);
  // The newest `limit` entries of an asset (all when limit ≤ 0), oldest first. NotFound
  // naming the id when the asset is not registered.
  Status ReadAssetHistory(const std::string& asset_id, int limit,
                          std::vector<AssetHistoryEntry>* out);

  // ---- Jobs ------------------------------------------------------------------------------
  Status CreateJob(const std::string& spec_json, int64_t* job_id);
  // Updates state, progress and error (updated_utc is set to now).
  Status UpdateJob(int64_t job_id, JobState state, int64_t progress_done, int64_t progress_total,
                   const std::string& error);
  Status SetJobBuild(int64_t job_id, int64_t build_id);
  Status GetJob(int64_t job_id, JobRecord* out);
  // Every job, newest first.
  Status ListJobs(std::vector<JobRecord>* out);

 private:
  Database(sqlite3* db, std::string path, int version);
  Status GetBuildLocked(int64_t build_id, BuildInfo* out);
  // `bearing_id` (may be null) gets the row id.
  Status GetBearingLocked(std::string_view designation, BearingRecord* out, int64_t* bearing_id);
  Status InsertBearingLocked(const BearingRecord& bearing, int64_t* bearing_id);
  // The row of a build's bearing: the stored one when the designation exists with the same
  // geometry (InvalidArgument when it differs), else a new user row.
  Status BearingIdForBuildLocked(const BearingGeometry& geometry, int64_t* bearing_id);
  // EnsureBearing under mu_ and a transaction; *bearing_id (may be null) gets the row's id.
  Status EnsureBearingLocked(const BearingRecord& bearing, int64_t* bearing_id);
  Status ReadRangeTableLocked(int64_t build_id, RangeTable* out);
  Status ListConditionsLocked(int64_t build_id, std::vector<ConditionInfo>* out);
  Status ReadRowsLocked(int64_t condition_id, std::vector<RowRecord>* out);
  Status ComputeRowsChecksumLocked(int64_t build_id, std::string* hex);
  // Complete (and with `activate`, activate) under mu_.
  Status CompleteLocked(int64_t build_id, bool activate);
  // Seals the complete builds of a file from before schema 4 (no checksum yet).
  Status SealUnsealedBuilds();
  Status GetAssetLocked(const std::string& asset_id, AssetBaseline* out);

  sqlite3* db_;
  std::string path_;
  int schema_version_;
  std::mutex mu_;
};

// ".shard-<index>-of-<count>": what a shard build's version adds to the whole build's.
std::string ShardVersionSuffix(int shard_index, int shard_count);

// Current UTC time as "YYYY-MM-DDTHH:MM:SSZ".
std::string UtcNowIso8601();

}  // namespace bdx

#endif  // BEARINGDX_ENGINE_STORE_DATABASE_H_
