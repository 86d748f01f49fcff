// The history writer never blocks an answer and never loses one silently: a full queue drops
// and counts, a failed write counts its batch, everything accepted is written by Flush.
#include "server/asset_history_writer.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "engine/store/asset_test_util.h"

namespace bdx {
namespace {

class AssetHistoryWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    DatabaseOptions o;
    o.busy_timeout_ms = 300;
    ASSERT_TRUE(Database::Open(scratch_.path(), o, &db_).ok());
    ASSERT_TRUE(db_->RegisterAsset(testing::TestBaseline("pump-7")).ok());
  }
  void TearDown() override { db_.reset(); }
  // Another process's write transaction on the file, held until Release.
  void Lock() {
    ASSERT_EQ(sqlite3_open(scratch_.path().c_str(), &other_), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(other_, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr), SQLITE_OK);
  }
  void Release() {
    sqlite3_exec(other_, "COMMIT", nullptr, nullptr, nullptr);
    sqlite3_close(other_);
    other_ = nullptr;
  }
  AssetHistoryEntry Entry() {
    Diagnosis d;
    d.match.location = Location::kInnerRace;
    const std::vector<float> window(1200, 0.5f);
    return HistoryEntryFor("pump-7", d, window.data(), window.size(), "v1");
  }
  size_t Stored() {
    std::vector<AssetHistoryEntry> h;
    EXPECT_TRUE(db_->ReadAssetHistory("pump-7", 0, &h).ok());
    return h.size();
  }

  testing::ScratchDatabasePath scratch_{
      ::testing::TempDir(), std::string("bdx_history_writer_") +
                                ::testing::UnitTest::GetInstance()->current_test_info()->name()};
  std::unique_ptr<Database> db_;
  sqlite3* other_ = nullptr;
};

TEST_F(AssetHistoryWriterTest, EveryAcceptedAnswerIsWrittenByFlush) {
  AssetHistoryWriter writer(db_.get(), AssetHistoryWriterOptions());
  for (int i = 0; i < 50; ++i) EXPECT_TRUE(writer.Append(Entry()));
  writer.Flush();
  EXPECT_EQ(Stored(), 50u);
  EXPECT_EQ(writer.dropped(), 0);
  std::vector<AssetHistoryEntry> h;
  ASSERT_TRUE(db_->ReadAssetHistory("pump-7", 1, &h).ok());
  EXPECT_EQ(h[0].location, Location::kInnerRace);
  EXPECT_DOUBLE_EQ(h[0].rms_g, 0.5);
  EXPECT_EQ(h[0].time_utc.size(), std::string("2026-12-15T05:30:00.125Z").size());
}

TEST_F(AssetHistoryWriterTest, AFullQueueDropsAndCountsWithoutBlocking) {
  AssetHistoryWriterOptions o;
  o.max_queue = 2;
  o.max_batch = 1;
  AssetHistoryWriter writer(db_.get(), o);
  ASSERT_NO_FATAL_FAILURE(Lock());  // the writer's first batch waits on the lock
  int accepted = 0, refused = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < 6; ++i) (writer.Append(Entry()) ? accepted : refused)++;
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(100));
  Release();
  writer.Flush();
  EXPECT_GE(refused, 3);  // at most one batch in flight and two queued
  EXPECT_EQ(writer.dropped(), refused);
  EXPECT_EQ(Stored() + static_cast<size_t>(writer.dropped()), 6u);
}

TEST_F(AssetHistoryWriterTest, AFailedWriteIsCountedAsDropped) {
  AssetHistoryWriter writer(db_.get(), AssetHistoryWriterOptions());
  ASSERT_NO_FATAL_FAILURE(Lock());
  ASSERT_TRUE(writer.Append(Entry()));
  writer.Flush();  // the write gives up after the busy timeout
  Release();
  EXPECT_EQ(writer.dropped(), 1);
  EXPECT_EQ(Stored(), 0u);
}

TEST_F(AssetHistoryWriterTest, ShutdownWritesWhatIsQueuedThenRefuses) {
  AssetHistoryWriter writer(db_.get(), AssetHistoryWriterOptions());
  for (int i = 0; i < 20; ++i) writer.Append(Entry());
  writer.Shutdown();
  EXPECT_EQ(Stored(), 20u);
  EXPECT_FALSE(writer.Append(Entry()));
  EXPECT_EQ(writer.dropped(), 1);
}

TEST(AssetHistoryWriterOptions, NameTheFieldThatIsInvalid) {
  AssetHistoryWriterOptions o;
  o.max_queue = 0;
  std::string error;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("max_queue"), std::string::npos);
}

}  // namespace
}  // namespace bdx
