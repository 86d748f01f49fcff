#include "client/windowing.h"

#include <gtest/gtest.h>

namespace bdx {
namespace {

TEST(CutWindows, NonOverlappingFullWindowsAndTheRestDropped) {
  auto w = CutWindows(121265, 12000, 1.0);
  ASSERT_EQ(w.size(), 10u);  // 121265 / 12000 = 10.1
  for (size_t i = 0; i < w.size(); ++i) {
    EXPECT_EQ(w[i].start, i * 12000);
    EXPECT_EQ(w[i].length, 12000u);
  }
}

TEST(CutWindows, ShortRecordingIsOneWindowAndEmptyIsNone) {
  auto w = CutWindows(5000, 12000, 1.0);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].length, 5000u);
  EXPECT_TRUE(CutWindows(0, 12000, 1.0).empty());
}

TEST(MajorityVote, MostFrequentWithTiesToTheSmallerValue) {
  EXPECT_EQ(MajorityVote({2, 2, 1, 3}, 4), 2);
  EXPECT_EQ(MajorityVote({3, 1}, 4), 1);
  EXPECT_EQ(MajorityVote({}, 4), -1);
}

}  // namespace
}  // namespace bdx
