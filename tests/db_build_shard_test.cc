// bdxtool build-shard / merge-shards (offline/build_commands.h) with the real simulator and
// feature chain, and the database they shipped (deploy/default.db).
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "engine/store/build.h"
#include "engine/store/database.h"

#ifndef BDX_BDXTOOL_PATH
#error "BDX_BDXTOOL_PATH must name the bdxtool binary"
#endif
#ifndef BDX_SOURCE_DIR
#error "BDX_SOURCE_DIR must name the repository root"
#endif

namespace bdx {
namespace {

namespace fs = std::filesystem;

class TempFolder {
 public:
  TempFolder() {
    path_ = fs::path(::testing::TempDir()) /
            ("bdx_shard_" +
             std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
             std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempFolder() { fs::remove_all(path_); }
  std::string File(const std::string& n) const { return (path_ / n).string(); }

 private:
  fs::path path_;
};

// Runs bdxtool with `args` (output discarded); its exit code.
int Bdxtool(const std::string& args, const std::string& env = "") {
  const std::string cmd = env + " " + BDX_BDXTOOL_PATH + " " + args + " >/dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string JournalMode(const std::string& path) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
  sqlite3_stmt* st = nullptr;
  std::string mode;
  if (sqlite3_prepare_v2(db, "PRAGMA journal_mode", -1, &st, nullptr) == SQLITE_OK &&
      sqlite3_step(st) == SQLITE_ROW) {
    mode = reinterpret_cast<const char*>(sqlite3_column_text(st, 0));
  }
  sqlite3_finalize(st);
  sqlite3_close(db);
  return mode;
}

// Every row of a database's active build, keyed by (rpm, grid index).
struct Rows {
  BuildInfo build;
  std::map<std::pair<double, int64_t>, RowRecord> rows;
};

// The active build's rows; with `newest_any`, the newest build's (a shard file's only build).
Rows ReadActive(const std::string& path, bool newest_any = false) {
  Rows out;
  DatabaseOptions o;
  o.create_if_missing = false;
  std::unique_ptr<Database> db;
  Status s = Database::Open(path, o, &db);
  EXPECT_TRUE(s.ok()) << path << ": " << s.ToString();
  if (!s.ok()) return out;
  if (newest_any) {
    std::vector<BuildInfo> builds;
    s = db->ListBuilds(&builds);
    if (s.ok() && builds.empty()) s = Status::NotFound(path + " holds no build");
    if (s.ok()) out.build = builds.front();
  } else {
    s = db->GetActiveBuild("6205-2RS", &out.build);
  }
  EXPECT_TRUE(s.ok()) << path << ": " << s.ToString();
  if (!s.ok()) return out;
  std::vector<ConditionInfo> conds;
  EXPECT_TRUE(db->ListConditions(out.build.id, &conds).ok());
  for (const ConditionInfo& c : conds) {
    std::vector<RowRecord> rows;
    EXPECT_TRUE(db->ReadRows(c.id, &rows).ok());
    for (const RowRecord& r : rows) out.rows[{c.shaft_speed_rpm, r.grid_index}] = r;
  }
  return out;
}

// The features as one vector (indices then envelope ratios).
std::vector<double> FeatureVector(const RowRecord& r) {
  std::vector<double> v;
  for (double x : r.indices.AsArray()) v.push_back(x);
  for (double x : r.envelope.AsArray()) v.push_back(x);
  return v;
}

void ExpectSameRow(const RowRecord& a, const RowRecord& b, double rel_tol,
                   const std::string& what) {
  EXPECT_EQ(a.location, b.location) << what;
  EXPECT_EQ(a.width_mm, b.width_mm) << what;
  EXPECT_EQ(a.depth_mm, b.depth_mm) << what;
  EXPECT_EQ(a.range_code, b.range_code) << what;
  EXPECT_EQ(a.seed, b.seed) << what;
  const std::vector<double> x = FeatureVector(a), y = FeatureVector(b);
  for (size_t k = 0; k < x.size(); ++k) {
    EXPECT_NEAR(x[k], y[k], rel_tol * std::max(1.0, std::abs(y[k]))) << what << " feature " << k;
  }
}

const std::string kSmallGrid =
    "--bearing 6205-2RS --widths 0.1:0.3:0.1 --rpm 1797,1750 --locations outer,inner "
    "--healthy-rows 1 --duration 0.2 --threads 1 --quiet";

TEST(BuildShard, WritesASelfContainedActiveDatabase) {
  TempFolder dir;
  const std::string out = dir.File("tiny.db");
  const std::string args = "build-shard --out " + out +
                           " --bearing 6205-2RS --widths 0.2 --rpm 1797 --locations outer"
                           " --healthy-rows 1 --duration 0.3 --threads 1 --version tiny --quiet";
  ASSERT_EQ(Bdxtool(args), 0);
  EXPECT_FALSE(fs::exists(out + "-wal"));
  EXPECT_FALSE(fs::exists(out + ".building"));
  EXPECT_EQ(JournalMode(out), "delete");
  // A second run refuses to replace it without --force.
  EXPECT_EQ(Bdxtool(args), 1);

  std::unique_ptr<Database> db;
  ASSERT_TRUE(Database::Open(out, DatabaseOptions(), &db).ok());
  std::shared_ptr<const Build> build;
  ASSERT_TRUE(Build::LoadActive(db.get(), "6205-2RS", &build).ok());
  EXPECT_EQ(build->version(), "tiny");
  ASSERT_EQ(build->conditions().size(), 1u);
  ASSERT_EQ(build->row_count(), 2u);
  EXPECT_EQ(build->conditions()[0].location[1], Location::kOuterRace);
  EXPECT_EQ(build->conditions()[0].range_code[1], 3);  // 0.2 mm: [0.2, 0.4)
}

TEST(BuildShard, RejectsAShardIndexOutsideTheCount) {
  TempFolder dir;
  EXPECT_EQ(Bdxtool("build-shard --out " + dir.File("x.db") + " " + kSmallGrid +
                    " --shard-count 3 --shard-index 3"),
            2);
  EXPECT_EQ(Bdxtool("build-shard --out " + dir.File("x.db") + " " + kSmallGrid + " --shard-count 3",
                    "JOB_COMPLETION_INDEX=5"),
            2);
  EXPECT_FALSE(fs::exists(dir.File("x.db")));
}

TEST(Bdxtool, HelpListsTheOfflineCommandsAndUnknownOnesAreUsageErrors) {
  EXPECT_EQ(Bdxtool("--help"), 0);
  EXPECT_EQ(Bdxtool(""), 2);
  EXPECT_EQ(Bdxtool("serve"), 2);
  for (const char* command : {"simulate", "calibrate", "build-shard", "merge-shards"}) {
    EXPECT_EQ(Bdxtool(std::string(command) + " --help"), 0) << command;
  }
  // Unknown bearing: a usage error naming it, before anything is written.
  TempFolder dir;
  EXPECT_EQ(Bdxtool("build-shard --out " + dir.File("x.db") +
                    " --bearing NO-SUCH --widths 0.1:0.2:0.1 --rpm 1797"),
            2);
  EXPECT_FALSE(fs::exists(dir.File("x.db")));
}

TEST(MergeShards, MergedShardsEqualASingleBuildRowForRow) {
  TempFolder dir;
  ASSERT_EQ(Bdxtool("build-shard --out " + dir.File("whole.db") + " --version grid " + kSmallGrid),
            0);
  // Three shards; shard 2 takes its index from the Indexed-Job variable.
  ASSERT_EQ(Bdxtool("build-shard --out " + dir.File("s0.db") + " --version grid --shard-count 3 " +
                    "--shard-index 0 " + kSmallGrid),
            0);
  ASSERT_EQ(Bdxtool("build-shard --out " + dir.File("s1.db") + " --version grid --shard-count 3 " +
                    "--shard-index 1 " + kSmallGrid),
            0);
  ASSERT_EQ(Bdxtool("build-shard --out " + dir.File("s2.db") + " --version grid --shard-count 3 " +
                        kSmallGrid,
                    "JOB_COMPLETION_INDEX=2"),
            0);
  // A shard alone is never served.
  {
    std::unique_ptr<Database> db;
    ASSERT_TRUE(Database::Open(dir.File("s1.db"), DatabaseOptions(), &db).ok());
    BuildInfo b;
    EXPECT_FALSE(db->GetActiveBuild("6205-2RS", &b).ok());
  }
  ASSERT_EQ(Bdxtool("merge-shards --out " + dir.File("merged.db") + " " + dir.File("s2.db") + " " +
                    dir.File("s0.db") + " " + dir.File("s1.db")),
            0);
  const Rows whole = ReadActive(dir.File("whole.db"));
  const Rows merged = ReadActive(dir.File("merged.db"));
  EXPECT_EQ(merged.build.version, "grid");
  EXPECT_EQ(merged.build.spec_json, whole.build.spec_json);
  EXPECT_EQ(merged.build.calibration_json, whole.build.calibration_json);
  EXPECT_EQ(merged.build.shard_count, 1);
  ASSERT_EQ(whole.rows.size(), 14u);  // 2 speeds × (1 healthy + 2 locations × 3 widths)
  ASSERT_EQ(merged.rows.size(), whole.rows.size());
  for (const auto& [key, row] : whole.rows) {
    auto it = merged.rows.find(key);
    ASSERT_NE(it, merged.rows.end()) << key.first << " rpm, grid " << key.second;
    // Same process, same inputs: bit-identical.
    ExpectSameRow(it->second, row, 0.0,
                  std::to_string(key.first) + " rpm, grid " + std::to_string(key.second));
  }
}

TEST(BuildShard, BuildsAUserBearingGivenByItsGeometryAndMergesItsShards) {
  // The bearing of README "Another bearing", not in the catalog: its geometry flags are those
  // of `diagctl bearing add`, and the merged file serves it as diagd would a user bearing.
  TempFolder dir;
  const std::string grid =
      "--bearing EIGHT-BALL --balls 8 --ball-diameter-mm 5.969 --pitch-diameter-mm 31.623 "
      "--widths 0.2:0.6:0.2 --rpm 1500 --locations inner,outer --healthy-rows 1 --duration 0.3 "
      "--threads 1 --quiet --version eight --shard-count 2";
  ASSERT_EQ(Bdxtool("build-shard --out " + dir.File("s0.db") + " --shard-index 0 " + grid), 0);
  ASSERT_EQ(Bdxtool("build-shard --out " + dir.File("s1.db") + " --shard-index 1 " + grid), 0);
  ASSERT_EQ(Bdxtool("merge-shards --out " + dir.File("m.db") + " " + dir.File("s0.db") + " " +
                    dir.File("s1.db")),
            0);
  std::unique_ptr<Database> db;
  ASSERT_TRUE(Database::Open(dir.File("m.db"), DatabaseOptions(), &db).ok());
  BearingRecord b;
  ASSERT_TRUE(db->GetBearing("EIGHT-BALL", &b).ok());
  EXPECT_FALSE(b.builtin);
  EXPECT_TRUE(b.ring_dimensions_estimated);
  EXPECT_EQ(b.geometry.num_balls, 8);
  EXPECT_DOUBLE_EQ(b.geometry.pitch_diameter_mm, 31.623);
  std::shared_ptr<const Build> build;
  ASSERT_TRUE(Build::LoadActive(db.get(), "EIGHT-BALL", &build).ok());
  EXPECT_EQ(build->version(), "eight");
  EXPECT_EQ(build->row_count(), 7u);  // 3 widths x 2 locations + 1 healthy row
  // The 6205's build is untouched by it (none in this file), and a built-in name with
  // geometry flags, or an unknown name without them, is a usage error.
  BuildInfo none;
  EXPECT_FALSE(db->GetActiveBuild("6205-2RS", &none).ok());
  EXPECT_EQ(Bdxtool("build-shard --out " + dir.File("x.db") +
                    " --bearing 6205-2RS --balls 8 --ball-diameter-mm 5.969 "
                    "--pitch-diameter-mm 31.623 --widths 0.2 --rpm 1500"),
            2);
  EXPECT_EQ(Bdxtool("build-shard --out " + dir.File("x.db") +
                    " --bearing EIGHT-BALL --balls 8 --ball-diameter-mm 5.969 --widths 0.2 "
                    "--rpm 1500"),
            2);  // --pitch-diameter-mm missing
  EXPECT_FALSE(fs::exists(dir.File("x.db")));
}

TEST(MergeShards, RefusesAMissingShardOrShardsOfDifferentSpecs) {
  TempFolder dir;
  const std::string grid = " --version g --shard-count 2 " + kSmallGrid;
  ASSERT_EQ(Bdxtool("build-shard --out " + dir.File("s0.db") + " --shard-index 0" + grid), 0);
  ASSERT_EQ(
      Bdxtool("build-shard --out " + dir.File("s1.db") + " --shard-index 1" + grid + " --seed 7"),
      0);
  EXPECT_EQ(Bdxtool("merge-shards --out " + dir.File("m.db") + " " + dir.File("s0.db")), 1);
  EXPECT_EQ(Bdxtool("merge-shards --out " + dir.File("m.db") + " " + dir.File("s0.db") + " " +
                    dir.File("s1.db")),
            1);
  EXPECT_EQ(Bdxtool("merge-shards --out " + dir.File("m.db") + " " + dir.File("s0.db") + " " +
                    dir.File("s0.db")),
            1);
  EXPECT_FALSE(fs::exists(dir.File("m.db")));
  EXPECT_FALSE(fs::exists(dir.File("m.db.building")));
}

TEST(DefaultDatabase, ShippedDatabaseOpensWithAnActiveBuildOfEveryClass) {
  const fs::path shipped = fs::path(BDX_SOURCE_DIR) / "deploy" / "default.db";
  ASSERT_TRUE(fs::exists(shipped)) << shipped << " is missing: see README, 'The database'";
  // Work on a copy, as diagd does: opening migrates and switches to WAL.
  TempFolder dir;
  const std::string copy = dir.File("default.db");
  fs::copy_file(shipped, copy);
  std::unique_ptr<Database> db;
  Status s = Database::Open(copy, DatabaseOptions(), &db);
  ASSERT_TRUE(s.ok()) << s.ToString();
  std::shared_ptr<const Build> build;
  s = Build::LoadActive(db.get(), "", &build);
  ASSERT_TRUE(s.ok()) << s.ToString();
  EXPECT_GE(build->conditions().size(), 1u);
  EXPECT_GT(build->row_count(), 0u);
  std::string error;
  EXPECT_TRUE(build->range_table().IsValid(&error)) << error;
  bool have[5] = {false, false, false, false, false};
  for (const ConditionRows& c : build->conditions()) {
    for (Location l : c.location) have[static_cast<int>(l)] = true;
  }
  EXPECT_TRUE(have[static_cast<int>(Location::kNone)]);
  EXPECT_TRUE(have[static_cast<int>(Location::kInnerRace)]);
  EXPECT_TRUE(have[static_cast<int>(Location::kOuterRace)]);
  EXPECT_TRUE(have[static_cast<int>(Location::kBall)]);
}

// The shipped database is what deploy/default-db.args builds: a sample of its rows (one per
// class and speed) is simulated again and must match.
TEST(DefaultDatabase, ASampleOfTheShippedRowsSimulatesAgainToTheSameFeatures) {
  const fs::path root(BDX_SOURCE_DIR);
  std::ifstream in(root / "deploy" / "default-db.args");
  ASSERT_TRUE(in) << "deploy/default-db.args is missing";
  std::string args, line;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != '#') args += " " + line;
  }
  TempFolder dir;
  const std::string copy = dir.File("default.db");
  fs::copy_file(root / "deploy" / "default.db", copy);
  const Rows shipped = ReadActive(copy);
  ASSERT_FALSE(shipped.rows.empty());
  // Grid points per condition G (healthy rows, then inner, outer at each of its positions,
  // ball): every ceil(G/6)-th point from the 7th samples the healthy rows and each location
  // (with three outer positions, each of them) at least once.
  const size_t per_condition =
      shipped.rows.size() / static_cast<size_t>(shipped.build.condition_count);
  const size_t count = (per_condition + 5) / 6;
  const std::string sample = dir.File("sample.db");
  ASSERT_EQ(Bdxtool("build-shard --out " + sample + " --shard-count " + std::to_string(count) +
                        " --shard-index 7 --threads 2 --quiet" + args,
                    "cd " + root.string() + " &&"),
            0);
  const Rows again = ReadActive(sample, /*newest_any=*/true);
  EXPECT_EQ(again.build.spec_json, shipped.build.spec_json)
      << "deploy/default.db was not built from deploy/default-db.args";
  EXPECT_EQ(again.build.calibration_json, shipped.build.calibration_json);
  ASSERT_GE(again.rows.size(), 12u);
  std::set<Location> classes;
  for (const auto& [key, row] : again.rows) {
    auto it = shipped.rows.find(key);
    ASSERT_NE(it, shipped.rows.end()) << key.first << " rpm, grid " << key.second;
    // Same model and inputs. EVA's iteration carries a last-bit difference (another
    // machine's FFT or vector units, a reordered sum in the chain) into the features at up
    // to ~1e-7 relative on these rows; any change of the model moves them by far more.
    ExpectSameRow(row, it->second, 1e-6,
                  std::to_string(key.first) + " rpm, grid " + std::to_string(key.second));
    classes.insert(row.location);
  }
  EXPECT_EQ(classes.size(), 4u) << "the sample should hold every class";
}

}  // namespace
}  // namespace bdx
