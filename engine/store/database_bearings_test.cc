// The bearings table as the catalog: the schema's built-in rows equal the compiled catalog,
// users add geometries that never change, and lookups name what is known.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "engine/store/database.h"

namespace bdx {
namespace {

std::unique_ptr<Database> OpenFresh() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string path = ::testing::TempDir() + "bdx_bearings_" + info->name() + "_" +
                           std::to_string(::getpid()) + ".db";
  for (const char* suffix : {"", "-wal", "-shm"}) std::remove((path + suffix).c_str());
  std::unique_ptr<Database> db;
  EXPECT_TRUE(Database::Open(path, DatabaseOptions(), &db).ok());
  return db;
}

BearingRecord EightBall() {
  BearingRecord r;
  r.geometry.designation = "NICE-8";
  r.geometry.num_balls = 8;
  r.geometry.ball_diameter_mm = 5.969;
  r.geometry.pitch_diameter_mm = 31.623;
  EstimateRingDimensions(&r.geometry);
  r.ring_dimensions_estimated = true;
  return r;
}

TEST(DatabaseBearings, SchemaSeedsEqualTheCompiledCatalog) {
  std::unique_ptr<Database> db = OpenFresh();
  ASSERT_NE(db, nullptr);
  std::vector<BearingRecord> all;
  ASSERT_TRUE(db->ListBearings(&all).ok());
  ASSERT_EQ(all.size(), CatalogDesignations().size());
  for (const std::string& name : CatalogDesignations()) {
    BearingGeometry compiled;
    ASSERT_TRUE(FindBearing(name, &compiled).ok());
    BearingRecord stored;
    ASSERT_TRUE(db->GetBearing(name, &stored).ok()) << name;
    EXPECT_EQ(stored.geometry.designation, compiled.designation);
    EXPECT_TRUE(stored.geometry.SameGeometry(compiled)) << name;
    EXPECT_TRUE(stored.builtin) << name;
    EXPECT_FALSE(stored.ring_dimensions_estimated);
  }
}

TEST(DatabaseBearings, EmptyDesignationMeansTheDefaultBearing) {
  std::unique_ptr<Database> db = OpenFresh();
  BearingRecord r;
  ASSERT_TRUE(db->GetBearing("", &r).ok());
  EXPECT_EQ(r.geometry.designation, "6205-2RS");
}

TEST(DatabaseBearings, AddedBearingReadsBackCaseInsensitively) {
  std::unique_ptr<Database> db = OpenFresh();
  ASSERT_TRUE(db->AddBearing(EightBall()).ok());
  BearingRecord r;
  ASSERT_TRUE(db->GetBearing("nice-8", &r).ok());
  EXPECT_EQ(r.geometry.designation, "NICE-8");
  EXPECT_TRUE(r.geometry.SameGeometry(EightBall().geometry));
  EXPECT_FALSE(r.builtin);
  EXPECT_TRUE(r.ring_dimensions_estimated);
  EXPECT_FALSE(r.added_utc.empty());
  std::vector<BearingRecord> all;
  ASSERT_TRUE(db->ListBearings(&all).ok());
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all.back().geometry.designation, "NICE-8");  // built-in entries first
}

TEST(DatabaseBearings, DuplicateDesignationIsAlreadyExistsAndKeepsTheStoredGeometry) {
  std::unique_ptr<Database> db = OpenFresh();
  ASSERT_TRUE(db->AddBearing(EightBall()).ok());
  BearingRecord other = EightBall();
  other.geometry.designation = "nice-8";
  other.geometry.num_balls = 9;
  EXPECT_EQ(db->AddBearing(other).code(), Status::Code::kAlreadyExists);
  BearingRecord builtin = EightBall();
  builtin.geometry.designation = "6205-2rs";
  const Status s = db->AddBearing(builtin);
  EXPECT_EQ(s.code(), Status::Code::kAlreadyExists);
  EXPECT_NE(s.message().find("built in"), std::string::npos) << s.message();
  BearingRecord r;
  ASSERT_TRUE(db->GetBearing("NICE-8", &r).ok());
  EXPECT_EQ(r.geometry.num_balls, 8);
}

TEST(DatabaseBearings, EnsureAddsOnceKeepsTheRecordAndRefusesAnotherGeometry) {
  std::unique_ptr<Database> db = OpenFresh();
  ASSERT_NE(db, nullptr);
  ASSERT_TRUE(db->EnsureBearing(EightBall()).ok());
  ASSERT_TRUE(db->EnsureBearing(EightBall()).ok()) << "the same geometry again: a rerun";
  BearingRecord got;
  ASSERT_TRUE(db->GetBearing("NICE-8", &got).ok());
  EXPECT_TRUE(got.ring_dimensions_estimated) << "the record, not the bare geometry";
  BearingRecord other = EightBall();
  other.geometry.num_balls = 9;
  const Status s = db->EnsureBearing(other);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(s.message().find("different geometry"), std::string::npos) << s.ToString();
  ASSERT_TRUE(db->GetBearing("NICE-8", &got).ok());
  EXPECT_EQ(got.geometry.num_balls, 8);
}

TEST(DatabaseBearings, InvalidGeometryIsRefusedNamingTheField) {
  std::unique_ptr<Database> db = OpenFresh();
  BearingRecord r = EightBall();
  r.geometry.pitch_diameter_mm = 5.0;  // smaller than the ball
  const Status s = db->AddBearing(r);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(s.message().find("pitch_diameter_mm"), std::string::npos) << s.message();
  EXPECT_EQ(db->GetBearing("NICE-8", &r).code(), Status::Code::kNotFound);
}

TEST(DatabaseBearings, UnknownDesignationListsTheKnownOnesAndHowToAdd) {
  std::unique_ptr<Database> db = OpenFresh();
  BearingRecord r;
  const Status s = db->GetBearing("7210", &r);
  EXPECT_EQ(s.code(), Status::Code::kNotFound);
  EXPECT_NE(s.message().find("6203-2RS"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("bearing add"), std::string::npos) << s.message();
}

TEST(DatabaseBearings, BuildOfAnAddedBearingUsesItsStoredRow) {
  std::unique_ptr<Database> db = OpenFresh();
  ASSERT_TRUE(db->AddBearing(EightBall()).ok());
  NewBuild nb;
  nb.version = "nice-1";
  nb.bearing = EightBall().geometry;
  nb.simulator_version = "test";
  int64_t id = 0;
  ASSERT_TRUE(db->CreateBuild(nb, &id).ok());
  BuildInfo info;
  ASSERT_TRUE(db->GetBuild(id, &info).ok());
  EXPECT_TRUE(info.bearing.SameGeometry(EightBall().geometry));
  nb.version = "nice-2";
  nb.bearing.num_balls = 9;  // same name, other geometry
  EXPECT_EQ(db->CreateBuild(nb, &id).code(), Status::Code::kInvalidArgument);
}

}  // namespace
}  // namespace bdx
