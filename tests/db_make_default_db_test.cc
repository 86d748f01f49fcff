// The default-database tool and the database it shipped (deploy/default.db).
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "engine/db/build.h"
#include "engine/db/database.h"

#ifndef BDX_MAKE_DEFAULT_DB_BIN
#error "BDX_MAKE_DEFAULT_DB_BIN must name the bdx_make_default_db binary"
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
            ("bdx_mkdb_" +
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

TEST(MakeDefaultDb, BuildsASelfContainedActiveDatabase) {
  TempFolder dir;
  const std::string out = dir.File("tiny.db");
  const std::string cmd = std::string(BDX_MAKE_DEFAULT_DB_BIN) + " --out " + out +
                          " --widths 0.2 --rpm 1797 --locations outer --healthy 1"
                          " --duration-s 0.3 --threads 1 --version tiny 2>/dev/null >/dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  EXPECT_FALSE(fs::exists(out + "-wal"));
  EXPECT_FALSE(fs::exists(out + ".building"));
  EXPECT_EQ(JournalMode(out), "delete");
  // A second run refuses to replace it without --force.
  EXPECT_NE(std::system(cmd.c_str()), 0);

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

TEST(MakeDefaultDb, ShippedDefaultDatabaseOpensWithAnActiveBuild) {
  const fs::path shipped = fs::path(BDX_SOURCE_DIR) / "deploy" / "default.db";
  ASSERT_TRUE(fs::exists(shipped)) << shipped << " is missing: run bdx_make_default_db";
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

}  // namespace
}  // namespace bdx
