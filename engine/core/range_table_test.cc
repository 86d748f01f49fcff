#include "engine/core/range_table.h"

#include <gtest/gtest.h>

namespace bdx {
namespace {

int CodeOf(const RangeTable& t, double w) {
  RangeCode c;
  Status s = t.CodeForWidth(w, &c);
  return s.ok() ? c.code : -1;
}

TEST(RangeTable, PaperDefaultMapsWidthsToThePapersIntervals) {
  const RangeTable t = RangeTable::PaperDefault();
  std::string error;
  ASSERT_TRUE(t.IsValid(&error)) << error;
  EXPECT_EQ(CodeOf(t, 0.0), 1);
  EXPECT_EQ(CodeOf(t, 0.0999), 1);
  EXPECT_EQ(CodeOf(t, 0.1), 2);
  EXPECT_EQ(CodeOf(t, 0.1778), 2);  // CWRU 7 mil
  EXPECT_EQ(CodeOf(t, 0.3556), 3);  // 14 mil
  EXPECT_EQ(CodeOf(t, 0.4), 4);
  EXPECT_EQ(CodeOf(t, 0.5334), 5);  // 21 mil
  EXPECT_EQ(CodeOf(t, 0.65), 6);
  EXPECT_EQ(CodeOf(t, 0.7), 7);
  EXPECT_EQ(CodeOf(t, 2.0), 7);  // last interval is closed
  EXPECT_EQ(CodeOf(t, 2.0001), -1);
  EXPECT_EQ(CodeOf(t, -0.01), -1);
}

TEST(RangeTable, InvalidTablesAreRejectedWithAReason) {
  std::string error;
  EXPECT_FALSE(RangeTable({{1, 0, 0.1, false}}).IsValid(&error));  // no healthy code
  EXPECT_NE(error.find("healthy"), std::string::npos);
  EXPECT_FALSE(RangeTable({{0, 0, 0, false}, {1, 0, 0.1, false}, {2, 0.2, 0.3, false}})
                   .IsValid(&error));  // gap
  EXPECT_NE(error.find("contiguous"), std::string::npos);
  EXPECT_FALSE(RangeTable({{0, 0, 0, false}, {1, 0, 0.1, false}, {1, 0.1, 0.3, false}})
                   .IsValid(&error));  // duplicate
  EXPECT_FALSE(RangeTable({{0, 0, 0, false}, {1, 0.2, 0.1, false}}).IsValid(&error));
}

TEST(RangeTable, CustomTableIsUsedAsGiven) {
  const RangeTable t({{0, 0, 0, false}, {10, 0.0, 0.3, false}, {20, 0.3, 1.0, true}});
  std::string error;
  ASSERT_TRUE(t.IsValid(&error)) << error;
  EXPECT_EQ(CodeOf(t, 0.25), 10);
  EXPECT_EQ(CodeOf(t, 0.3), 20);
  EXPECT_EQ(CodeOf(t, 1.0), 20);
}

}  // namespace
}  // namespace bdx
