#include "engine/dsp/stats.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace bdx {
namespace {

TEST(Median, SkipsNaNButKeepsInfinities) {
  EXPECT_DOUBLE_EQ(Median({3, std::nan(""), 1, 2}), 2);
  EXPECT_TRUE(std::isinf(Median({1, INFINITY, INFINITY})));
  EXPECT_DOUBLE_EQ(Median({1, 2, INFINITY}), 2);
  EXPECT_DOUBLE_EQ(FiniteMedian({1, INFINITY, INFINITY}), 1);
  EXPECT_TRUE(std::isnan(Median({std::nan("")})));
}

TEST(FiniteMedian, SkipsNonFiniteValuesAndAveragesTheMiddlePair) {
  EXPECT_DOUBLE_EQ(FiniteMedian({3, std::nan(""), 1, 2}), 2);
  EXPECT_DOUBLE_EQ(FiniteMedian({4, 1, 3, 2}), 2.5);
  EXPECT_TRUE(std::isnan(FiniteMedian({std::nan("")})));
}

TEST(RunningMedian, RemovesALineNarrowerThanTheWindowAndKeepsASlope) {
  // A ramp 1, 2, …, 21 with a tone of 1000 at index 10: a ±3 window keeps the ramp exactly
  // (the median of an arithmetic run is its centre) and drops the tone.
  std::vector<double> x(21);
  for (size_t i = 0; i < x.size(); ++i) x[i] = static_cast<double>(i + 1);
  x[10] = 1000;
  const std::vector<double> m = RunningMedian(x, 3);
  ASSERT_EQ(m.size(), x.size());
  for (size_t i = 3; i + 3 < x.size(); ++i) {
    // The window around i holds the ramp's 7 values (one replaced by 1000 when it covers 10,
    // which moves the median by at most one step).
    const double ramp = static_cast<double>(i + 1);
    EXPECT_NEAR(m[i], ramp, i >= 7 && i <= 13 ? 1.0 : 0.0) << i;
  }
  EXPECT_LT(m[10], 13);
}

TEST(RunningMedian, CutsTheWindowAtTheEnds) {
  const std::vector<double> m = RunningMedian({5, 1, 9, 7}, 1);
  EXPECT_DOUBLE_EQ(m[0], 3);  // median of {5, 1}
  EXPECT_DOUBLE_EQ(m[1], 5);  // {5, 1, 9}
  EXPECT_DOUBLE_EQ(m[2], 7);  // {1, 9, 7}
  EXPECT_DOUBLE_EQ(m[3], 8);  // {9, 7}
  EXPECT_EQ(RunningMedian({2, 4}, 0), (std::vector<double>{2, 4}));
  EXPECT_TRUE(RunningMedian({}, 5).empty());
}

}  // namespace
}  // namespace bdx
