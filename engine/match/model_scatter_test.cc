#include "engine/match/model_scatter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace bdx {
namespace {

// Rows of two features; feature 0 carries the positions, feature 1 is unweighted noise.
struct Rows {
  std::vector<double> features;
  std::vector<Location> location;
  void Add(Location l, double f0, double f1 = 0) {
    features.push_back(f0);
    features.push_back(f1);
    location.push_back(l);
  }
};

constexpr double kWeights[2] = {1.0, 0.0};

TEST(ModelScatter, QuantileOfTheNearestOtherRowDistances) {
  Rows r;
  // Gaps 1, 2, 3, 4: nearest-other distances 1, 1, 2, 3, 4.
  for (double x : {0.0, 1.0, 3.0, 6.0, 10.0}) r.Add(Location::kInnerRace, x);
  ModelScatterOptions o;
  o.quantile = 0.5;  // the 3rd of 5 sorted
  EXPECT_DOUBLE_EQ(
      NearestOtherRowQuantile(r.features, 2, 2, kWeights, r.location, Location::kInnerRace, o),
      2.0);
  o.quantile = 0.95;  // the largest
  EXPECT_DOUBLE_EQ(
      NearestOtherRowQuantile(r.features, 2, 2, kWeights, r.location, Location::kInnerRace, o),
      4.0);
}

TEST(ModelScatter, CountsOnlyTheLocationsRowsAndTheWeightedFeatures) {
  Rows r;
  r.Add(Location::kOuterRace, 0.0, 5.0);
  r.Add(Location::kOuterRace, 3.0, -7.0);  // feature 1 differs but is unweighted
  r.Add(Location::kBall, 1.0);             // nearer, but of another location
  EXPECT_DOUBLE_EQ(
      NearestOtherRowQuantile(r.features, 2, 2, kWeights, r.location, Location::kOuterRace), 3.0);
  // Both features weighted: the RMS over the two, sqrt((9 + 144) / 2).
  const double both[2] = {1.0, 1.0};
  EXPECT_DOUBLE_EQ(
      NearestOtherRowQuantile(r.features, 2, 2, both, r.location, Location::kOuterRace),
      std::sqrt(153.0 / 2));
  // Only the first `used` features count.
  EXPECT_DOUBLE_EQ(
      NearestOtherRowQuantile(r.features, 2, 1, both, r.location, Location::kOuterRace), 3.0);
}

TEST(ModelScatter, IsNotMeasuredWithFewerThanTwoRowsOrNoWeightedFeature) {
  Rows r;
  r.Add(Location::kInnerRace, 0.0);
  r.Add(Location::kBall, 1.0);
  EXPECT_TRUE(std::isnan(
      NearestOtherRowQuantile(r.features, 2, 2, kWeights, r.location, Location::kInnerRace)));
  r.Add(Location::kInnerRace, 2.0);
  const double none[2] = {0.0, 0.0};
  EXPECT_TRUE(std::isnan(
      NearestOtherRowQuantile(r.features, 2, 2, none, r.location, Location::kInnerRace)));
}

TEST(ModelScatter, ProbesAnEvenSpreadOfTheRows) {
  Rows r;
  // 100 rows 1 apart, then one 50 away: probing 10 of 101 evenly (rows 0, 10, ... 90) never
  // reaches the outlier, so the largest probed distance is 1.
  for (int i = 0; i < 100; ++i) r.Add(Location::kBall, i);
  r.Add(Location::kBall, 149.0);
  ModelScatterOptions o;
  o.quantile = 0.995;  // of 101 probes: the largest
  o.max_probes = 10;
  EXPECT_DOUBLE_EQ(
      NearestOtherRowQuantile(r.features, 2, 2, kWeights, r.location, Location::kBall, o), 1.0);
  o.max_probes = 1000;  // all of them: the outlier's 50
  EXPECT_DOUBLE_EQ(
      NearestOtherRowQuantile(r.features, 2, 2, kWeights, r.location, Location::kBall, o), 50.0);
}

}  // namespace
}  // namespace bdx
