#include "engine/store/database.h"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>

#include "engine/store/build.h"

namespace bdx {
namespace {

namespace fs = std::filesystem;

// A fresh folder per test, removed at the end.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::path(::testing::TempDir()) /
            ("bdx_db_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string File(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}

// Runs SQL on a plain connection (outside Database), returning the SQLite result code.
int RawExec(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  int rc = sqlite3_open(path.c_str(), &db);
  if (rc == SQLITE_OK) rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr);
  sqlite3_close(db);
  return rc;
}

int64_t RawCount(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  sqlite3_open(path.c_str(), &db);
  sqlite3_stmt* st = nullptr;
  int64_t n = -1;
  if (sqlite3_prepare_v2(db, sql.c_str(), -1, &st, nullptr) == SQLITE_OK &&
      sqlite3_step(st) == SQLITE_ROW) {
    n = sqlite3_column_int64(st, 0);
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  return n;
}

std::unique_ptr<Database> OpenOrDie(const std::string& path) {
  std::unique_ptr<Database> db;
  Status s = Database::Open(path, DatabaseOptions(), &db);
  EXPECT_TRUE(s.ok()) << s.ToString();
  return db;
}

NewBuild MakeNewBuild(const std::string& version) {
  NewBuild b;
  b.version = version;
  EXPECT_TRUE(FindBearing("6205-2RS", &b.bearing).ok());
  b.simulator_version = "test-sim/1";
  b.simulator_params_json = R"({"duration_s":1})";
  b.calibration_json = R"({"alpha_r":0.5})";
  return b;
}

// A row whose features are distinct functions of `i` (so read-back is checked per value).
RowRecord MakeRow(int64_t i, Location loc, double width_mm) {
  RowRecord r;
  r.grid_index = i;
  r.location = loc;
  r.width_mm = loc == Location::kNone ? 0 : width_mm;
  r.depth_mm = loc == Location::kNone ? 0 : 0.2794;
  RangeCode rc;
  r.range_code = 0;
  if (loc != Location::kNone && RangeTable::PaperDefault().CodeForWidth(width_mm, &rc).ok()) {
    r.range_code = rc.code;
  }
  r.seed = 0xF000000000000000ull + static_cast<uint64_t>(i);  // needs all 64 bits
  r.indices = {1.0 + i, 2.0 + i / 3.0, 0.1 + i * 1e-3, -0.5 + i, 3.0 + i * i, 1.25 + i};
  r.envelope = {1.0 + i, 2.0 * i + 1, 3.0, 4.0 + i, 0.5, 1.0 / (i + 1)};
  return r;
}

void ExpectSameRow(const RowRecord& a, const RowRecord& b) {
  EXPECT_EQ(a.grid_index, b.grid_index);
  EXPECT_EQ(a.location, b.location);
  EXPECT_EQ(a.width_mm, b.width_mm);
  EXPECT_EQ(a.depth_mm, b.depth_mm);
  EXPECT_EQ(a.range_code, b.range_code);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.indices.AsArray(), b.indices.AsArray());
  EXPECT_EQ(a.envelope.AsArray(), b.envelope.AsArray());
}

TEST(DatabaseMigrations, ApplyOnEmptyFile) {
  TempDir dir;
  const std::string path = dir.File("new.db");
  auto db = OpenOrDie(path);
  ASSERT_NE(db, nullptr);
  EXPECT_GE(Database::LatestSchemaVersion(), 2);
  EXPECT_EQ(db->schema_version(), Database::LatestSchemaVersion());
  db.reset();
  EXPECT_EQ(RawCount(path, "PRAGMA user_version"), Database::LatestSchemaVersion());
  EXPECT_EQ(RawCount(path, "SELECT count(*) FROM schema_migrations"),
            Database::LatestSchemaVersion());
  for (const char* table :
       {"bearings", "builds", "operating_conditions", "rows", "range_codes", "jobs"}) {
    EXPECT_EQ(RawCount(path, std::string("SELECT count(*) FROM sqlite_master WHERE name = '") +
                                 table + "'"),
              1)
        << table;
  }
}

TEST(DatabaseMigrations, ReopenIsNoOp) {
  TempDir dir;
  const std::string path = dir.File("db.db");
  OpenOrDie(path).reset();
  const int64_t applied = RawCount(path, "SELECT count(*) FROM schema_migrations");
  const int64_t stamp = RawCount(path,
                                 "SELECT sum(length(applied_utc) + version) FROM "
                                 "schema_migrations");
  auto db = OpenOrDie(path);
  ASSERT_NE(db, nullptr);
  EXPECT_EQ(db->schema_version(), Database::LatestSchemaVersion());
  db.reset();
  EXPECT_EQ(RawCount(path, "SELECT count(*) FROM schema_migrations"), applied);
  EXPECT_EQ(RawCount(path, "SELECT sum(length(applied_utc) + version) FROM schema_migrations"),
            stamp);
}

TEST(DatabaseMigrations, AppliesOnlyTheMissingOnes) {
  TempDir dir;
  const std::string path = dir.File("old.db");
  OpenOrDie(path).reset();
  // Roll the file back to schema 1 by hand, as if written by an older binary.
  ASSERT_EQ(RawExec(path,
                    "DROP TRIGGER shard_builds_are_never_active; "
                    "ALTER TABLE rows DROP COLUMN defect_angle_deg; "
                    "ALTER TABLE builds DROP COLUMN rows_checksum; "
                    "ALTER TABLE builds DROP COLUMN description; "
                    "ALTER TABLE builds DROP COLUMN shard_index; "
                    "ALTER TABLE builds DROP COLUMN shard_count; "
                    "DROP TABLE asset_history; DROP TABLE asset_features; DROP TABLE assets; "
                    "DROP TABLE jobs; ALTER TABLE bearings DROP COLUMN origin; "
                    "ALTER TABLE bearings DROP COLUMN ring_dimensions_estimated; "
                    "ALTER TABLE bearings DROP COLUMN added_utc; DELETE FROM bearings; "
                    "DELETE FROM schema_migrations WHERE version > 1; "
                    "PRAGMA user_version = 1;"),
            SQLITE_OK);
  auto db = OpenOrDie(path);
  ASSERT_NE(db, nullptr);
  EXPECT_EQ(db->schema_version(), Database::LatestSchemaVersion());
  int64_t job = 0;
  EXPECT_TRUE(db->CreateJob("{}", &job).ok());
  BearingRecord seeded;  // schema 5 seeds the catalog
  ASSERT_TRUE(db->GetBearing("6203-2RS", &seeded).ok());
  EXPECT_TRUE(seeded.builtin);
}

TEST(DatabaseMigrations, NewerVersionIsRefusedAndFileUntouched) {
  TempDir dir;
  const std::string path = dir.File("future.db");
  OpenOrDie(path).reset();
  const int future = Database::LatestSchemaVersion() + 5;
  ASSERT_EQ(RawExec(path, "PRAGMA journal_mode = DELETE; PRAGMA user_version = " +
                              std::to_string(future)),
            SQLITE_OK);
  const std::string before = ReadBytes(path);
  std::unique_ptr<Database> db;
  Status s = Database::Open(path, DatabaseOptions(), &db);
  EXPECT_EQ(s.code(), Status::Code::kFailedPrecondition) << s.ToString();
  EXPECT_NE(s.message().find(std::to_string(future)), std::string::npos) << s.message();
  EXPECT_NE(s.message().find(std::to_string(Database::LatestSchemaVersion())), std::string::npos)
      << s.message();
  EXPECT_EQ(db, nullptr);
  EXPECT_EQ(ReadBytes(path), before);
  EXPECT_FALSE(fs::exists(path + "-wal"));
}

TEST(DatabaseMigrations, GarbageFileIsCorruptionAndNotOverwritten) {
  TempDir dir;
  const std::string path = dir.File("garbage.db");
  std::string junk;
  for (int i = 0; i < 8192; ++i) junk.push_back(static_cast<char>((i * 7919 + 13) & 0xff));
  WriteBytes(path, junk);
  std::unique_ptr<Database> db;
  Status s = Database::Open(path, DatabaseOptions(), &db);
  EXPECT_EQ(s.code(), Status::Code::kCorruption) << s.ToString();
  EXPECT_NE(s.message().find(path), std::string::npos);
  EXPECT_EQ(ReadBytes(path), junk);
}

TEST(DatabaseMigrations, TruncatedFileIsCorruptionAndNotOverwritten) {
  TempDir dir;
  const std::string path = dir.File("truncated.db");
  {
    auto db = OpenOrDie(path);
    int64_t build = 0, cond = 0;
    ASSERT_TRUE(db->CreateBuild(MakeNewBuild("v1"), &build).ok());
    ASSERT_TRUE(db->AddCondition(build, 1797, 0, &cond).ok());
    std::vector<RowRecord> rows;
    for (int i = 0; i < 400; ++i) rows.push_back(MakeRow(i, Location::kInnerRace, 0.15));
    ASSERT_TRUE(db->InsertRows(cond, rows).ok());
  }
  ASSERT_EQ(RawExec(path, "PRAGMA journal_mode = DELETE"), SQLITE_OK);
  std::string bytes = ReadBytes(path);
  ASSERT_GT(bytes.size(), 8u * 4096u);
  bytes.resize(bytes.size() / 2);
  WriteBytes(path, bytes);
  std::unique_ptr<Database> db;
  Status s = Database::Open(path, DatabaseOptions(), &db);
  EXPECT_EQ(s.code(), Status::Code::kCorruption) << s.ToString();
  EXPECT_EQ(ReadBytes(path), bytes);
}

TEST(DatabaseMigrations, ForeignSqliteFileIsRefused) {
  TempDir dir;
  const std::string path = dir.File("other.db");
  ASSERT_EQ(RawExec(path, "CREATE TABLE customers (id INTEGER PRIMARY KEY)"), SQLITE_OK);
  const std::string before = ReadBytes(path);
  std::unique_ptr<Database> db;
  Status s = Database::Open(path, DatabaseOptions(), &db);
  EXPECT_EQ(s.code(), Status::Code::kCorruption) << s.ToString();
  EXPECT_EQ(ReadBytes(path), before);
}

TEST(DatabaseOpen, MissingFileWithoutCreateIsNotFound) {
  TempDir dir;
  DatabaseOptions options;
  options.create_if_missing = false;
  std::unique_ptr<Database> db;
  EXPECT_EQ(Database::Open(dir.File("absent.db"), options, &db).code(), Status::Code::kNotFound);
  EXPECT_FALSE(fs::exists(dir.File("absent.db")));
}

TEST(DatabaseOpen, UsesWalMode) {
  TempDir dir;
  const std::string path = dir.File("wal.db");
  auto db = OpenOrDie(path);
  sqlite3* raw = nullptr;
  sqlite3_open(path.c_str(), &raw);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(raw, "PRAGMA journal_mode", -1, &st, nullptr);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)), "wal");
  sqlite3_finalize(st);
  sqlite3_close(raw);
}

TEST(DatabaseBuilds, LifecycleCreateInsertActivateReadBack) {
  TempDir dir;
  auto db = OpenOrDie(dir.File("life.db"));
  int64_t build = 0;
  ASSERT_TRUE(db->CreateBuild(MakeNewBuild("b1"), &build).ok());
  int64_t c1 = 0, c2 = 0;
  ASSERT_TRUE(db->AddCondition(build, 1797, 0, &c1).ok());
  ASSERT_TRUE(db->AddCondition(build, 1750, 100, &c2).ok());

  std::vector<RowRecord> written;
  for (int i = 0; i < 10; ++i) {
    const Location loc = i < 2 ? Location::kNone : Location::kOuterRace;
    written.push_back(MakeRow(i, loc, 0.05 * i));
  }
  // Two batches, out of order.
  std::vector<RowRecord> b1(written.begin() + 5, written.end());
  std::vector<RowRecord> b2(written.begin(), written.begin() + 5);
  ASSERT_TRUE(db->InsertRows(c1, b1).ok());
  ASSERT_TRUE(db->InsertRows(c1, b2).ok());
  ASSERT_TRUE(db->InsertRows(c2, {MakeRow(0, Location::kBall, 0.3)}).ok());

  BuildInfo info;
  ASSERT_TRUE(db->GetBuild(build, &info).ok());
  EXPECT_EQ(info.state, BuildState::kBuilding);
  EXPECT_FALSE(info.active);
  EXPECT_EQ(info.row_count, 11);
  EXPECT_EQ(info.condition_count, 2);
  EXPECT_EQ(info.calibration_json, R"({"alpha_r":0.5})");
  EXPECT_EQ(info.bearing.num_balls, 9);

  // Incomplete: can't be activated, served, or be the active build.
  EXPECT_EQ(db->Activate(build).code(), Status::Code::kFailedPrecondition);
  EXPECT_EQ(db->GetActiveBuild("6205-2RS", &info).code(), Status::Code::kFailedPrecondition);
  std::shared_ptr<const Build> loaded;
  EXPECT_EQ(Build::LoadVersion(db.get(), "b1", &loaded).code(), Status::Code::kFailedPrecondition);

  ASSERT_TRUE(db->CompleteAndActivate(build).ok());
  ASSERT_TRUE(db->GetActiveBuild("", &info).ok());
  EXPECT_EQ(info.version, "b1");
  EXPECT_EQ(info.state, BuildState::kComplete);
  EXPECT_TRUE(info.active);

  std::vector<RowRecord> back;
  ASSERT_TRUE(db->ReadRows(c1, &back).ok());
  ASSERT_EQ(back.size(), written.size());
  for (size_t i = 0; i < back.size(); ++i) ExpectSameRow(back[i], written[i]);

  // A complete build takes no more rows.
  EXPECT_EQ(db->InsertRows(c1, {MakeRow(99, Location::kBall, 0.1)}).code(),
            Status::Code::kFailedPrecondition);

  ASSERT_TRUE(Build::LoadActive(db.get(), "6205-2rs", &loaded).ok());
  EXPECT_EQ(loaded->version(), "b1");
  EXPECT_EQ(loaded->row_count(), 11u);
  ASSERT_EQ(loaded->conditions().size(), 2u);
  EXPECT_EQ(loaded->conditions()[0].condition.shaft_speed_rpm, 1750);  // sorted by rpm
  EXPECT_EQ(loaded->conditions()[0].condition.radial_load_n, 100);
  const ConditionRows& cr = loaded->conditions()[1];
  for (size_t i = 0; i < written.size(); ++i) {
    const FeatureVector v = ToFeatureVector(written[i].indices, written[i].envelope);
    for (int k = 0; k < kRowFeatureCount; ++k) EXPECT_EQ(cr.row(i)[k], v[k]);
    EXPECT_EQ(cr.location[i], written[i].location);
    EXPECT_EQ(cr.width_mm[i], written[i].width_mm);
  }
  EXPECT_EQ(loaded->range_table().codes().size(), RangeTable::PaperDefault().codes().size());
}

TEST(DatabaseBuilds, OnlyOneActivePerBearing) {
  TempDir dir;
  const std::string path = dir.File("one.db");
  auto db = OpenOrDie(path);
  int64_t ids[2];
  for (int b = 0; b < 2; ++b) {
    int64_t cond = 0;
    ASSERT_TRUE(db->CreateBuild(MakeNewBuild("v" + std::to_string(b)), &ids[b]).ok());
    ASSERT_TRUE(db->AddCondition(ids[b], 1797, 0, &cond).ok());
    ASSERT_TRUE(db->InsertRows(cond, {MakeRow(0, Location::kNone, 0)}).ok());
    ASSERT_TRUE(db->CompleteAndActivate(ids[b]).ok());
  }
  BuildInfo info;
  ASSERT_TRUE(db->GetActiveBuild("6205-2RS", &info).ok());
  EXPECT_EQ(info.id, ids[1]);
  ASSERT_TRUE(db->GetBuild(ids[0], &info).ok());
  EXPECT_FALSE(info.active);
  EXPECT_EQ(info.state, BuildState::kComplete);
  // Back to the first: a complete build can be re-activated.
  ASSERT_TRUE(db->Activate(ids[0]).ok());
  ASSERT_TRUE(db->GetActiveBuild("6205-2RS", &info).ok());
  EXPECT_EQ(info.id, ids[0]);
  db.reset();
  // The schema itself refuses a second active build, or an active incomplete one.
  EXPECT_NE(RawExec(path, "UPDATE builds SET active = 1"), SQLITE_OK);
  EXPECT_EQ(RawCount(path, "SELECT count(*) FROM builds WHERE active = 1"), 1);
  EXPECT_NE(RawExec(path, "UPDATE builds SET state = 'building' WHERE active = 1"), SQLITE_OK);
}

TEST(DatabaseBuilds, FailedBuildCannotBeActivatedOrExtended) {
  TempDir dir;
  auto db = OpenOrDie(dir.File("failed.db"));
  int64_t build = 0, cond = 0;
  ASSERT_TRUE(db->CreateBuild(MakeNewBuild("f"), &build).ok());
  ASSERT_TRUE(db->AddCondition(build, 1797, 0, &cond).ok());
  ASSERT_TRUE(db->InsertRows(cond, {MakeRow(0, Location::kNone, 0)}).ok());
  ASSERT_TRUE(db->FinishBuild(build, BuildState::kFailed, "simulator diverged").ok());
  EXPECT_EQ(db->CompleteAndActivate(build).code(), Status::Code::kFailedPrecondition);
  EXPECT_EQ(db->Activate(build).code(), Status::Code::kFailedPrecondition);
  EXPECT_EQ(db->InsertRows(cond, {MakeRow(1, Location::kNone, 0)}).code(),
            Status::Code::kFailedPrecondition);
  BuildInfo info;
  ASSERT_TRUE(db->GetBuildByVersion("f", &info).ok());
  EXPECT_EQ(info.state, BuildState::kFailed);
  EXPECT_EQ(info.error, "simulator diverged");
}

TEST(DatabaseBuilds, BatchIsAllOrNothing) {
  TempDir dir;
  auto db = OpenOrDie(dir.File("batch.db"));
  int64_t build = 0, cond = 0;
  ASSERT_TRUE(db->CreateBuild(MakeNewBuild("v"), &build).ok());
  ASSERT_TRUE(db->AddCondition(build, 1797, 0, &cond).ok());
  ASSERT_TRUE(db->InsertRows(cond, {MakeRow(3, Location::kBall, 0.2)}).ok());
  // The third row repeats grid index 3: the whole batch must roll back.
  Status s =
      db->InsertRows(cond, {MakeRow(4, Location::kBall, 0.2), MakeRow(5, Location::kBall, 0.2),
                            MakeRow(3, Location::kBall, 0.2)});
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument) << s.ToString();
  std::vector<int64_t> grid;
  ASSERT_TRUE(db->ListGridIndices(cond, &grid).ok());
  EXPECT_EQ(grid, std::vector<int64_t>{3});

  RowRecord bad = MakeRow(6, Location::kBall, 0.2);
  bad.indices.spectral_kurtosis = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(db->InsertRows(cond, {bad}).code(), Status::Code::kInvalidArgument);
  RowRecord unknown_code = MakeRow(7, Location::kBall, 0.2);
  unknown_code.range_code = 42;
  EXPECT_EQ(db->InsertRows(cond, {unknown_code}).code(), Status::Code::kInvalidArgument);
}

TEST(DatabaseBuilds, DuplicateVersionAndConflictingBearingRejected) {
  TempDir dir;
  auto db = OpenOrDie(dir.File("dup.db"));
  int64_t id = 0;
  ASSERT_TRUE(db->CreateBuild(MakeNewBuild("same"), &id).ok());
  EXPECT_EQ(db->CreateBuild(MakeNewBuild("same"), &id).code(), Status::Code::kInvalidArgument);
  NewBuild other = MakeNewBuild("other");
  other.bearing.num_balls = 10;
  EXPECT_EQ(db->CreateBuild(other, &id).code(), Status::Code::kInvalidArgument);
  BuildInfo info;
  Status s = db->GetBuildByVersion("nope", &info);
  EXPECT_EQ(s.code(), Status::Code::kNotFound);
  EXPECT_NE(s.message().find("same"), std::string::npos) << s.message();
}

TEST(DatabaseJobs, CreateUpdateList) {
  TempDir dir;
  auto db = OpenOrDie(dir.File("jobs.db"));
  int64_t a = 0, b = 0;
  ASSERT_TRUE(db->CreateJob(R"({"bearing":"6205-2RS"})", &a).ok());
  ASSERT_TRUE(db->CreateJob("{}", &b).ok());
  ASSERT_TRUE(db->UpdateJob(a, JobState::kRunning, 5, 20, "").ok());
  JobRecord job;
  ASSERT_TRUE(db->GetJob(a, &job).ok());
  EXPECT_EQ(job.state, JobState::kRunning);
  EXPECT_EQ(job.progress_done, 5);
  EXPECT_EQ(job.progress_total, 20);
  EXPECT_EQ(job.spec_json, R"({"bearing":"6205-2RS"})");
  EXPECT_EQ(job.build_id, 0);
  std::vector<JobRecord> all;
  ASSERT_TRUE(db->ListJobs(&all).ok());
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0].id, b);  // newest first
  EXPECT_EQ(db->UpdateJob(999, JobState::kFailed, 0, 0, "x").code(), Status::Code::kNotFound);
  EXPECT_EQ(db->GetJob(999, &job).code(), Status::Code::kNotFound);
}

}  // namespace
}  // namespace bdx
