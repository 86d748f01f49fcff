#include "engine/sim/bisect.h"

#include <gtest/gtest.h>

#include <cmath>

namespace bdx {
namespace {

TEST(BisectIncreasing, FindsWhereTheFunctionReachesTheTarget) {
  int calls = 0;
  auto square = [&calls](double x) {
    ++calls;
    return x * x;
  };
  EXPECT_NEAR(BisectIncreasing(square, 2.0, 0.0, 2.0, 1e-15, 0), std::sqrt(2.0), 1e-15);
  EXPECT_LE(calls, 60) << "about log2(2 / 1e-15) halvings";
  // A relative tolerance: x^1.5 = 1e-9 at x = 1e-6, found to 1e-12 of it.
  auto pow15 = [](double x) { return std::pow(x, 1.5); };
  EXPECT_NEAR(BisectIncreasing(pow15, 1e-9, 0.0, 1.0, 0, 1e-12), 1e-6, 1e-17);
}

TEST(BisectIncreasing, StopsAtTheIterationCapAndAtTheBracketsEnds) {
  auto identity = [](double x) { return x; };
  // One halving of [0, 1] towards 0.9: [0.5, 1], midpoint 0.75.
  EXPECT_DOUBLE_EQ(BisectIncreasing(identity, 0.9, 0.0, 1.0, 0, 0, 1), 0.75);
  // A target beyond the bracket ends at its nearer end.
  EXPECT_NEAR(BisectIncreasing(identity, 5.0, 0.0, 1.0, 1e-12, 0), 1.0, 1e-12);
  EXPECT_NEAR(BisectIncreasing(identity, -5.0, 0.0, 1.0, 1e-12, 0), 0.0, 1e-12);
}

}  // namespace
}  // namespace bdx
