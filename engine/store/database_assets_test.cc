// The assets tables: baselines round-trip exactly, ids are unique, history is bounded.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "engine/store/asset_test_util.h"
#include "engine/store/database.h"

namespace bdx {
namespace {

// A database file of its own per test.
class AssetStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(Database::Open(scratch_.path(), DatabaseOptions(), &db_).ok());
  }
  void TearDown() override { db_.reset(); }

  static AssetBaseline Baseline(const std::string& id) { return testing::TestBaseline(id); }
  static AssetHistoryEntry Entry(const std::string& id, int k) {
    AssetHistoryEntry e;
    e.asset_id = id;
    e.time_utc = "2026-12-15T05:00:00.000Z";
    e.location = k % 2 ? Location::kOuterRace : Location::kNone;
    e.range_code = k;
    e.confidence = 0.5;
    e.rms_g = 0.01 * k;
    e.database_version = "v1";
    return e;
  }

  testing::ScratchDatabasePath scratch_{
      ::testing::TempDir(),
      std::string("bdx_assets_") + ::testing::UnitTest::GetInstance()->current_test_info()->name()};
  std::unique_ptr<Database> db_;
};

TEST_F(AssetStoreTest, ABaselineReadsBackExactly) {
  ASSERT_TRUE(db_->RegisterAsset(Baseline("pump-7")).ok());
  AssetBaseline b;
  ASSERT_TRUE(db_->GetAsset("pump-7", &b).ok());
  EXPECT_EQ(b.ar_coefficients, Baseline("pump-7").ar_coefficients);  // bit for bit
  EXPECT_EQ(b.features[kBaselineFeatureCount - 1].p99, kBaselineFeatureCount);
  EXPECT_EQ(b.bearing, "6205-2RS");
  EXPECT_EQ(b.windows, 10);
  EXPECT_EQ(b.flagged_windows, 2);
  EXPECT_FALSE(b.created_utc.empty());
  std::vector<AssetBaseline> all;
  ASSERT_TRUE(db_->ListAssets(&all).ok());
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].asset_id, "pump-7");
}

TEST_F(AssetStoreTest, ASecondRegistrationOfAnIdIsAlreadyExistsAndChangesNothing) {
  ASSERT_TRUE(db_->RegisterAsset(Baseline("pump-7")).ok());
  AssetBaseline other = Baseline("pump-7");
  other.detection_kurtosis = 9;
  const Status s = db_->RegisterAsset(other);
  EXPECT_EQ(s.code(), Status::Code::kAlreadyExists);
  EXPECT_NE(s.message().find("pump-7"), std::string::npos);
  AssetBaseline b;
  ASSERT_TRUE(db_->GetAsset("pump-7", &b).ok());
  EXPECT_EQ(b.detection_kurtosis, 3.5);
}

TEST_F(AssetStoreTest, AnUnknownAssetIsNotFoundNamingIt) {
  AssetBaseline b;
  std::vector<AssetHistoryEntry> h;
  for (const Status& s : {db_->GetAsset("fan-3", &b), db_->ReadAssetHistory("fan-3", 0, &h)}) {
    EXPECT_EQ(s.code(), Status::Code::kNotFound);
    EXPECT_NE(s.message().find("'fan-3'"), std::string::npos) << s.message();
  }
}

TEST_F(AssetStoreTest, ANonFiniteBaselineIsRefusedNamingTheField) {
  AssetBaseline b = Baseline("pump-7");
  b.features[1].mad = NAN;
  const Status s = db_->RegisterAsset(b);
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_NE(s.message().find("margin_factor"), std::string::npos) << s.message();
  AssetBaseline read;
  EXPECT_EQ(db_->GetAsset("pump-7", &read).code(), Status::Code::kNotFound);
}

TEST_F(AssetStoreTest, HistoryKeepsTheNewestEntriesPerAssetOldestFirst) {
  ASSERT_TRUE(db_->RegisterAsset(Baseline("pump-7")).ok());
  ASSERT_TRUE(db_->RegisterAsset(Baseline("fan-3")).ok());
  for (int batch = 0; batch < 3; ++batch) {
    std::vector<AssetHistoryEntry> entries;
    for (int k = 0; k < 4; ++k) entries.push_back(Entry("pump-7", 4 * batch + k));
    entries.push_back(Entry("fan-3", batch));
    ASSERT_TRUE(db_->AppendAssetHistory(entries, /*keep_per_asset=*/5).ok());
  }
  std::vector<AssetHistoryEntry> h;
  ASSERT_TRUE(db_->ReadAssetHistory("pump-7", 0, &h).ok());
  ASSERT_EQ(h.size(), 5u);  // 12 appended, the newest 5 kept
  for (size_t i = 0; i < h.size(); ++i) EXPECT_EQ(h[i].range_code, 7 + static_cast<int>(i));
  EXPECT_EQ(h.back().location, Location::kOuterRace);
  ASSERT_TRUE(db_->ReadAssetHistory("fan-3", 0, &h).ok());
  EXPECT_EQ(h.size(), 3u);  // another asset's pruning leaves it alone
  ASSERT_TRUE(db_->ReadAssetHistory("pump-7", 2, &h).ok());
  ASSERT_EQ(h.size(), 2u);
  EXPECT_EQ(h[0].range_code, 10);
  EXPECT_EQ(h[1].range_code, 11);
}

}  // namespace
}  // namespace bdx
