#include "client/fidelity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "engine/match/synthetic_build.h"

namespace bdx {
namespace {

FidelityVector Filled(double v) {
  FidelityVector out;
  out.fill(v);
  return out;
}

// A condition at `rpm` whose row i has every feature equal to `value[i]`.
ConditionRows Condition(double rpm, const std::vector<Location>& loc,
                        const std::vector<double>& width, const std::vector<double>& value) {
  ConditionRows c;
  c.condition.shaft_speed_rpm = rpm;
  c.condition.radial_load_n = 10;
  for (size_t i = 0; i < loc.size(); ++i) {
    c.location.push_back(loc[i]);
    c.width_mm.push_back(width[i]);
    c.depth_mm.push_back(0.28);
    c.range_code.push_back(1);
    c.grid_index.push_back(static_cast<int64_t>(i));
    for (int f = 0; f < kRowFeatureCount; ++f) c.features.push_back(value[i]);
  }
  return c;
}

TEST(FiniteMedianTest, OddEvenEmptyAndNonFinite) {
  EXPECT_DOUBLE_EQ(FiniteMedian({3, 1, 2}), 2);
  EXPECT_DOUBLE_EQ(FiniteMedian({4, 1, 3, 2}), 2.5);
  EXPECT_DOUBLE_EQ(FiniteMedian({NAN, 5, INFINITY, 1}), 3);
  EXPECT_TRUE(std::isnan(FiniteMedian({})));
  EXPECT_TRUE(std::isnan(FiniteMedian({NAN})));
}

TEST(FeatureMediansTest, MedianPerFeature) {
  FidelityVector a = Filled(1), b = Filled(2), c = Filled(10);
  a[3] = 7;
  const FidelityVector m = FeatureMedians({a, b, c});
  EXPECT_DOUBLE_EQ(m[0], 2);
  EXPECT_DOUBLE_EQ(m[3], 7);
  EXPECT_TRUE(std::isnan(FeatureMedians({})[0]));
}

TEST(FidelityFeaturesTest, TakesIndicesThenFirstFourEnvelopeRatios) {
  Indices ix{1, 2, 3, 4, 5, 6};
  EnvelopeEvidence env{7, 8, 9, 10, 11, 12};
  const FeatureVector row = ToFeatureVector(ix, env);
  const FidelityVector v = FidelityFeatures(row.data());
  for (int f = 0; f < kFidelityFeatureCount; ++f) EXPECT_DOUBLE_EQ(v[f], f + 1.0);
  EXPECT_STREQ(kFidelityFeatureNames[6], "bpfo");
  EXPECT_STREQ(kFidelityFeatureNames[9], "bsf2");
}

TEST(FindSimulatedReferenceTest, NearestSpeedLocationAndKNearestWidths) {
  const auto I = Location::kInnerRace, B = Location::kBall, N = Location::kNone;
  std::vector<ConditionRows> conds;
  conds.push_back(Condition(1730, {I, I}, {0.2, 0.3}, {1000, 1000}));
  conds.push_back(
      Condition(1797, {N, I, I, I, I, B}, {0, 0.05, 0.2, 0.35, 0.5, 0.2}, {1, 10, 20, 30, 40, 99}));
  SimulatedReference ref;
  ASSERT_TRUE(FindSimulatedReference(conds, I, 0.3, 0, 1790, 3, &ref).ok());
  // Nearest widths to 0.3: 0.35, 0.2, 0.5 -> values 30, 20, 40 -> median 30.
  EXPECT_DOUBLE_EQ(ref.condition_rpm, 1797);
  EXPECT_EQ(ref.rows, 3);
  EXPECT_DOUBLE_EQ(ref.median[0], 30);
  EXPECT_DOUBLE_EQ(ref.width_min_mm, 0.2);
  EXPECT_DOUBLE_EQ(ref.width_max_mm, 0.5);
  // k larger than the rows at the location: all of them (even count: mean of the middle two).
  ASSERT_TRUE(FindSimulatedReference(conds, I, 0.3, 0, 1790, 10, &ref).ok());
  EXPECT_EQ(ref.rows, 4);
  EXPECT_DOUBLE_EQ(ref.median[5], 25);
  // Healthy recordings compare with healthy rows.
  ASSERT_TRUE(FindSimulatedReference(conds, N, 0, 0, 1800, 5, &ref).ok());
  EXPECT_EQ(ref.rows, 1);
  EXPECT_DOUBLE_EQ(ref.median[0], 1);
  // The slower condition when it is nearer.
  ASSERT_TRUE(FindSimulatedReference(conds, I, 0.2, 0, 1740, 1, &ref).ok());
  EXPECT_DOUBLE_EQ(ref.condition_rpm, 1730);
  EXPECT_DOUBLE_EQ(ref.median[0], 1000);
}

TEST(FindSimulatedReferenceTest, AnOuterRecordingIsComparedWithTheRowsAtItsPosition) {
  const auto O = Location::kOuterRace;
  // Outer rows at 0 (6:00), 90 (3:00) and 180 degrees (12:00), two widths each; the value
  // says which row.
  ConditionRows c =
      Condition(1797, {O, O, O, O, O, O}, {0.2, 0.3, 0.2, 0.3, 0.2, 0.3}, {1, 2, 10, 20, 100, 200});
  c.angle_deg = {0, 0, 90, 90, 180, 180};
  const std::vector<ConditionRows> conds = {c};
  SimulatedReference ref;
  ASSERT_TRUE(FindSimulatedReference(conds, O, 0.3, 90, 1797, 5, &ref).ok());
  EXPECT_EQ(ref.rows, 2);  // the 3:00 rows only, although five were asked for
  EXPECT_DOUBLE_EQ(ref.median[0], 15);
  // 9:00 (270) lies as far from 6:00 as from 12:00 around the circle; 330 is nearest 6:00.
  ASSERT_TRUE(FindSimulatedReference(conds, O, 0.2, 330, 1797, 1, &ref).ok());
  EXPECT_DOUBLE_EQ(ref.median[0], 1);
  ASSERT_TRUE(FindSimulatedReference(conds, O, 0.2, 200, 1797, 1, &ref).ok());
  EXPECT_DOUBLE_EQ(ref.median[0], 100);
  // A build without positions (angle_deg left empty) serves every outer recording.
  c.angle_deg.clear();
  ASSERT_TRUE(FindSimulatedReference({c}, O, 0.3, 90, 1797, 6, &ref).ok());
  EXPECT_EQ(ref.rows, 6);
}

TEST(FindSimulatedReferenceTest, LocationMissingFromConditionIsNotFound) {
  std::vector<ConditionRows> conds = {Condition(1797, {Location::kInnerRace}, {0.2}, {1})};
  SimulatedReference ref;
  const Status s = FindSimulatedReference(conds, Location::kOuterRace, 0.2, 0, 1797, 5, &ref);
  EXPECT_EQ(s.code(), Status::Code::kNotFound);
  EXPECT_NE(s.message().find("outer"), std::string::npos) << s.message();
  EXPECT_FALSE(FindSimulatedReference({}, Location::kInnerRace, 0.2, 0, 1797, 5, &ref).ok());
  EXPECT_FALSE(FindSimulatedReference(conds, Location::kInnerRace, 0.2, 0, 1797, 0, &ref).ok());
}

TEST(ComputeRatiosTest, RatioAndAbsLogRatioWithUndefinedCases) {
  FidelityRecord r;
  r.real = Filled(2);
  r.sim.median = Filled(8);
  r.sim.median[1] = 0;  // division by zero -> NaN
  r.real[2] = -1;       // opposite signs -> as far apart as can be: +inf
  r.real[3] = 8;        // equal -> log 0
  ComputeRatios(&r);
  EXPECT_DOUBLE_EQ(r.ratio[0], 0.25);
  EXPECT_NEAR(r.abs_log_ratio[0], std::log(4.0), 1e-12);
  EXPECT_TRUE(std::isnan(r.ratio[1]));
  EXPECT_TRUE(std::isnan(r.abs_log_ratio[1]));
  EXPECT_DOUBLE_EQ(r.ratio[2], -0.125);
  EXPECT_TRUE(std::isinf(r.abs_log_ratio[2]) && r.abs_log_ratio[2] > 0);
  EXPECT_DOUBLE_EQ(r.abs_log_ratio[3], 0);
}

FidelityRecord Rec(Location loc, double ratio) {
  FidelityRecord r;
  r.location = loc;
  r.real = Filled(ratio);
  r.sim.median = Filled(1);
  ComputeRatios(&r);
  return r;
}

TEST(SummariseTest, PerClassMediansInOrderThenAllFaults) {
  const std::vector<FidelityRecord> records = {
      Rec(Location::kBall, 4),        Rec(Location::kInnerRace, 0.25), Rec(Location::kNone, 1),
      Rec(Location::kInnerRace, 0.5), Rec(Location::kInnerRace, 2),    Rec(Location::kBall, 1)};
  const std::vector<FidelitySummary> s = Summarise(records);
  ASSERT_EQ(s.size(), 4u);  // normal, inner, ball (no outer), all_faults
  EXPECT_EQ(s[0].name, "normal");
  EXPECT_EQ(s[1].name, "inner");
  EXPECT_EQ(s[2].name, "ball");
  EXPECT_EQ(s[3].name, "all_faults");
  EXPECT_EQ(s[1].recordings, 3);
  EXPECT_DOUBLE_EQ(s[1].median_ratio[0], 0.5);
  EXPECT_NEAR(s[1].median_abs_log_ratio[0], std::log(2.0), 1e-12);  // of ln4, ln2, ln2
  EXPECT_NEAR(s[2].median_ratio[4], 2.5, 1e-12);
  EXPECT_EQ(s[3].recordings, 5);
  EXPECT_DOUBLE_EQ(s[3].median_ratio[0], 1);                        // 0.25 0.5 1 2 4
  EXPECT_NEAR(s[3].median_abs_log_ratio[0], std::log(2.0), 1e-12);  // 0 ln2 ln2 ln4 ln4
  EXPECT_FALSE(IndicesWithinTarget(s[3]));
}

// Rows whose six indices all equal v (the envelope ratios 1, so they carry no weight): the
// matcher's distance between two of them is |v − v'| / σ, σ the indices' spread.
FeatureVector IndicesAt(double v) {
  FeatureVector f{};
  f.fill(1.0);
  for (int k = 0; k < kIndexFeatureCount; ++k) f[k] = v;
  return f;
}

TEST(MedianFitRatioAtTest, NearestRowOfTheLocationOverItsScatter) {
  const RangeTable t = RangeTable::PaperDefault();
  ConditionRows c;
  c.condition.shaft_speed_rpm = 1797;
  for (double v : {1.0, 2.0, 3.0, 4.0}) AddRow(&c, Location::kInnerRace, 0.1 * v, t, IndicesAt(v));
  for (double v : {10.0, 11.0}) AddRow(&c, Location::kOuterRace, 0.1 * v, t, IndicesAt(v));
  const Matcher m(MakeBuild({c}));
  // Scatter 1 (in v) at both locations. Windows 2, 2.5, 6: inner 0, 0.5, 2; outer 8, 7.5, 4.
  const std::vector<FeatureVector> windows = {IndicesAt(2), IndicesAt(2.5), IndicesAt(6)};
  EXPECT_NEAR(MedianFitRatioAt(m, Location::kInnerRace, 1797, windows), 0.5, 1e-9);
  EXPECT_NEAR(MedianFitRatioAt(m, Location::kOuterRace, 1797, windows), 7.5, 1e-9);
  EXPECT_TRUE(std::isnan(MedianFitRatioAt(m, Location::kBall, 1797, windows))) << "no ball rows";
  EXPECT_TRUE(std::isnan(MedianFitRatioAt(m, Location::kInnerRace, 1797, {})));
}

TEST(SummariseTest, MedianFitFloorAndLevelRatiosPerClassOverItsRecordings) {
  std::vector<FidelityRecord> records(3);
  for (FidelityRecord& r : records) r.location = Location::kOuterRace;
  records[0].fit_ratio = 2;
  records[1].fit_ratio = 5;  // records[2] not computed: left out
  records[0].floor_ratio = 0.5;
  records[2].floor_ratio = 1.5;  // records[1] not computed: left out
  records[0].level_ratio = 0.2;
  records[1].level_ratio = 0.4;
  records[2].level_ratio = 3.0;
  const std::vector<FidelitySummary> s = Summarise(records);
  ASSERT_EQ(s.size(), 2u);  // outer, all_faults
  EXPECT_DOUBLE_EQ(s[0].median_fit_ratio, 3.5);
  EXPECT_DOUBLE_EQ(s[1].median_fit_ratio, 3.5);
  EXPECT_DOUBLE_EQ(s[0].median_floor_ratio, 1.0);
  EXPECT_DOUBLE_EQ(s[0].median_level_ratio, 0.4);
  const std::string json = SummaryJson(s[0]);
  EXPECT_NE(json.find("\"median_floor_ratio\":1"), std::string::npos) << json;
  EXPECT_NE(json.find("\"median_level_ratio\":0.4"), std::string::npos) << json;
}

TEST(SummariseTest, IndicesWithinTargetIgnoresEnvelopeRatios) {
  FidelityRecord r = Rec(Location::kOuterRace, 1.2);
  r.real[7] = 100;  // BPFI far off: not an index
  ComputeRatios(&r);
  const std::vector<FidelitySummary> s = Summarise({r});
  ASSERT_EQ(s.back().name, "all_faults");
  EXPECT_TRUE(IndicesWithinTarget(s.back()));
}

TEST(SummariseTest, ARecordingWhoseSignsDifferCountsAsFarthestNotLeftOut) {
  // Spectral skewness (feature 3) of opposite signs in two of three recordings: the median
  // |ln| is +inf, where leaving those out would give the third recording's 0.
  std::vector<FidelityRecord> records(3, Rec(Location::kBall, 1.0));
  records[0].real[3] = -0.5;
  records[1].real[3] = -2.0;
  for (FidelityRecord& r : records) ComputeRatios(&r);
  EXPECT_TRUE(std::isinf(records[0].abs_log_ratio[3]));
  EXPECT_DOUBLE_EQ(records[2].abs_log_ratio[3], 0.0);
  const std::vector<FidelitySummary> s = Summarise(records);
  ASSERT_EQ(s.back().name, "all_faults");
  EXPECT_EQ(s.back().sign_differs[3], 2);
  EXPECT_TRUE(std::isinf(s.back().median_abs_log_ratio[3]));
  EXPECT_FALSE(IndicesWithinTarget(s.back()));
  EXPECT_NE(FidelityText(records, s)
                .find("differ in sign (|ln| +inf) over the fault recordings: "
                      "spectral_skewness in 2 of 3"),
            std::string::npos)
      << FidelityText(records, s);
  // One of three: the median is the others' middle value.
  records[1].real[3] = 2.0;
  ComputeRatios(&records[1]);
  EXPECT_LT(Summarise(records).back().median_abs_log_ratio[3], 1.0);
}

TEST(FidelityJsonTest, KeysNameTheirMeaning) {
  FidelityRecord r = Rec(Location::kInnerRace, 0.5);
  r.file = "x.mat";
  const std::string j = RecordJson(r);
  for (const char* key : {"\"type\":\"recording\"", "\"file\":\"x.mat\"", "\"class\":\"inner\"",
                          "\"impulse_factor_real\":0.5", "\"impulse_factor_sim\":1",
                          "\"impulse_factor_ratio\":0.5", "\"bsf2_abs_log_ratio\""}) {
    EXPECT_NE(j.find(key), std::string::npos) << key << " in " << j;
  }
  const std::string sj = SummaryJson(Summarise({r}).back());
  EXPECT_NE(sj.find("\"class\":\"all_faults\""), std::string::npos) << sj;
  EXPECT_NE(sj.find("\"impulse_factor_median_ratio\":0.5"), std::string::npos) << sj;
  EXPECT_NE(sj.find("\"indices_within_target\":false"), std::string::npos) << sj;
  const std::string text = FidelityText({r}, Summarise({r}));
  EXPECT_NE(text.find("all_faults (1)"), std::string::npos) << text;
}

TEST(SummariseTest, BandSharesMedianPerClassAndNaNWhenNotComputed) {
  std::vector<FidelityRecord> records = {Rec(Location::kInnerRace, 1), Rec(Location::kInnerRace, 1),
                                         Rec(Location::kInnerRace, 1), Rec(Location::kBall, 1)};
  const BandShares sim = {0, 1, 0, 0, 0};
  for (int i = 0; i < 3; ++i) {
    records[i].band_real = {0, 0.25 * i, 0, 1 - 0.25 * i, 0};
    records[i].band_sim = sim;
    records[i].band_overlap = BandOverlap(records[i].band_real, sim);
  }
  const std::vector<FidelitySummary> s = Summarise(records);
  ASSERT_EQ(s[0].name, "inner");
  EXPECT_DOUBLE_EQ(s[0].median_band_real[1], 0.25);
  EXPECT_DOUBLE_EQ(s[0].median_band_real[3], 0.75);
  EXPECT_DOUBLE_EQ(s[0].median_band_sim[1], 1);
  EXPECT_DOUBLE_EQ(s[0].median_band_overlap, 0.25);  // of 0, 0.25, 0.5
  ASSERT_EQ(s[1].name, "ball");                      // no band shares computed
  EXPECT_TRUE(std::isnan(s[1].median_band_overlap));
  const std::string j = RecordJson(records[1]);
  for (const char* key : {"\"band_share_real_1000_2000\":0.25", "\"band_share_sim_1000_2000\":1",
                          "\"band_overlap\":0.25"}) {
    EXPECT_NE(j.find(key), std::string::npos) << key << " in " << j;
  }
  const std::string sj = SummaryJson(s[0]);
  EXPECT_NE(sj.find("\"band_share_median_real_3000_4000\":0.75"), std::string::npos) << sj;
  EXPECT_NE(sj.find("\"median_band_overlap\":0.25"), std::string::npos) << sj;
  const std::string text = FidelityText(records, s);
  EXPECT_NE(text.find("power by band, % (overlap 0.25)"), std::string::npos) << text;
  EXPECT_NE(text.find("where the raw signal's power lies"), std::string::npos) << text;
}

}  // namespace
}  // namespace bdx
